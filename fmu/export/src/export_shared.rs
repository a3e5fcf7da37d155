//! The module both [`export_fmu!`](crate::export_fmu) and [`export_fmi3!`](crate::export_fmi3)
//! generate (`__export_module!`), with the entry points FMI 2.0 and 3.0 define alike: one table
//! gives each of them its 2.0 and its 3.0 C name and signature type; each calls the generic
//! `abi` function of the same purpose.

/// Generates `pub mod $module` in a plant crate: the FMI version's C types, `described()`,
/// `fmu_export_model_description`, the entry points both versions share (the version, debug
/// logging, freeing, the experiment, leaving initialization, terminating, resetting, the six
/// FMU-state functions), checked against their signature types, and `$items`, the version's own.
/// It is the only place in a plant crate where `unsafe` is allowed.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_module {
    ($version:ident, $module:ident, $plant:ty, $types:ident, { $($items:item)* }) => {
        $crate::__export_module! { @pick $version, $module, $plant, $types, { $($items)* },
            // types: instance, status, boolean, string, FMU state, byte
            ([Fmi2Component Fmi3Instance] [Fmi2Status Fmi3Status] [Fmi2Boolean Fmi3Boolean]
            [Fmi2String Fmi3String] [Fmi2FmuState Fmi3FmuState] [Fmi2Byte Fmi3Byte])
            // functions: FMI 2.0 name and signature, FMI 3.0 name and signature
            (            [fmi2GetVersion Fmi2GetVersionFn fmi3GetVersion Fmi3GetVersionFn]
            [fmi2SetDebugLogging Fmi2SetDebugLoggingFn fmi3SetDebugLogging Fmi3SetDebugLoggingFn]
            [fmi2FreeInstance Fmi2FreeInstanceFn fmi3FreeInstance Fmi3FreeInstanceFn]
            [fmi2SetupExperiment Fmi2SetupExperimentFn fmi3EnterInitializationMode Fmi3EnterInitializationModeFn]
            [fmi2ExitInitializationMode Fmi2ExitInitializationModeFn fmi3ExitInitializationMode Fmi3InstanceFn]
            [fmi2Terminate Fmi2TerminateFn fmi3Terminate Fmi3InstanceFn]
            [fmi2Reset Fmi2ResetFn fmi3Reset Fmi3InstanceFn]
            [fmi2GetFMUstate Fmi2GetFmuStateFn fmi3GetFMUState Fmi3GetFmuStateFn]
            [fmi2SetFMUstate Fmi2SetFmuStateFn fmi3SetFMUState Fmi3SetFmuStateFn]
            [fmi2FreeFMUstate Fmi2FreeFmuStateFn fmi3FreeFMUState Fmi3FreeFmuStateFn]
            [fmi2SerializedFMUstateSize Fmi2SerializedFmuStateSizeFn fmi3SerializedFMUStateSize Fmi3SerializedFmuStateSizeFn]
            [fmi2SerializeFMUstate Fmi2SerializeFmuStateFn fmi3SerializeFMUState Fmi3SerializeFmuStateFn]
            [fmi2DeSerializeFMUstate Fmi2DeSerializeFmuStateFn fmi3DeserializeFMUState Fmi3DeserializeFmuStateFn])
        }
    };
    (@pick Fmi2, $module:ident, $plant:ty, $types:ident, $items:tt,
        ($([$t2:ident $t3:ident])*) ($([$f2:ident $s2:ident $f3:ident $s3:ident])*)) => {
        $crate::__export_module! { @emit Fmi2, $module, $plant, $types, $items, $($t2)* $($f2 $s2)* }
    };
    (@pick Fmi3, $module:ident, $plant:ty, $types:ident, $items:tt,
        ($([$t2:ident $t3:ident])*) ($([$f2:ident $s2:ident $f3:ident $s3:ident])*)) => {
        $crate::__export_module! { @emit Fmi3, $module, $plant, $types, $items, $($t3)* $($f3 $s3)* }
    };
    (@emit $version:ident, $module:ident, $plant:ty, $types:ident, { $($items:item)* },
        $Instance:ident $Status:ident $Boolean:ident $String:ident $FmuState:ident $Byte:ident
        $get_version:ident $GetVersion:ident
        $set_debug_logging:ident $SetDebugLogging:ident
        $free_instance:ident $FreeInstance:ident
        $setup_experiment:ident $SetupExperiment:ident
        $exit_initialization_mode:ident $ExitInitializationMode:ident
        $terminate:ident $Terminate:ident
        $reset:ident $Reset:ident
        $get_fmu_state:ident $GetFmuState:ident
        $set_fmu_state:ident $SetFmuState:ident
        $free_fmu_state:ident $FreeFmuState:ident
        $serialized_fmu_state_size:ident $SerializedFmuStateSize:ident
        $serialize_fmu_state:ident $SerializeFmuState:ident
        $deserialize_fmu_state:ident $DeserializeFmuState:ident
    ) => {
        /// The generated FMI entry points and the C types they take (callable from Rust for
        /// in-process tests). The only place in a plant crate where `unsafe` is allowed.
        #[doc(hidden)]
        #[allow(unsafe_code)]
        #[allow(clippy::too_many_arguments)]
        pub mod $module {
            use super::*;
            pub use $crate::$types::*;
            use $crate::$version as V;
            type P = $plant;

            fn described() -> &'static $crate::abi::Described {
                static D: std::sync::OnceLock<$crate::abi::Described> = std::sync::OnceLock::new();
                D.get_or_init($crate::abi::describe::<V, P>)
            }

            #[unsafe(no_mangle)]
            pub extern "C" fn fmu_export_model_description() -> *const std::ffi::c_char {
                $crate::abi::model_description(described())
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn $get_version() -> *const std::ffi::c_char {
                $crate::abi::version::<V>()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $set_debug_logging(
                c: $Instance,
                on: $Boolean,
                n: usize,
                cats: *const $String,
            ) -> $Status {
                unsafe { $crate::abi::set_debug_logging::<V, P>(stringify!($set_debug_logging), c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $free_instance(c: $Instance) {
                unsafe { $crate::abi::free_instance::<P>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $setup_experiment(
                c: $Instance,
                tol_def: $Boolean,
                tol: f64,
                start: f64,
                stop_def: $Boolean,
                stop: f64,
            ) -> $Status {
                let name = stringify!($setup_experiment);
                unsafe { $crate::abi::setup_experiment::<V, P>(name, c, tol_def, tol, start, stop_def, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $exit_initialization_mode(c: $Instance) -> $Status {
                unsafe { $crate::abi::exit_initialization_mode::<V, P>(stringify!($exit_initialization_mode), c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $terminate(c: $Instance) -> $Status {
                unsafe { $crate::abi::terminate::<V, P>(stringify!($terminate), c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $reset(c: $Instance) -> $Status {
                unsafe { $crate::abi::reset::<V, P>(stringify!($reset), c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $get_fmu_state(c: $Instance, s: *mut $FmuState) -> $Status {
                unsafe { $crate::abi::get_fmu_state::<V, P>(stringify!($get_fmu_state), c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $set_fmu_state(c: $Instance, s: $FmuState) -> $Status {
                unsafe { $crate::abi::set_fmu_state::<V, P>(stringify!($set_fmu_state), c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $free_fmu_state(c: $Instance, s: *mut $FmuState) -> $Status {
                unsafe { $crate::abi::free_fmu_state::<V, P>(stringify!($free_fmu_state), c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $serialized_fmu_state_size(c: $Instance, s: $FmuState, size: *mut usize) -> $Status {
                let name = stringify!($serialized_fmu_state_size);
                unsafe { $crate::abi::serialized_fmu_state_size::<V, P>(name, described(), c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $serialize_fmu_state(
                c: $Instance,
                s: $FmuState,
                bytes: *mut $Byte,
                size: usize,
            ) -> $Status {
                let name = stringify!($serialize_fmu_state);
                unsafe { $crate::abi::serialize_fmu_state::<V, P>(name, described(), c, s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $deserialize_fmu_state(
                c: $Instance,
                bytes: *const $Byte,
                size: usize,
                s: *mut $FmuState,
            ) -> $Status {
                let name = stringify!($deserialize_fmu_state);
                unsafe { $crate::abi::de_serialize_fmu_state::<V, P>(name, described(), c, bytes, size, s) }
            }

            // Each definition above has the signature the importer binds (fmi2-types, fmi3-types).
            const _: () = {
                let _: $GetVersion = $get_version;
                let _: $SetDebugLogging = $set_debug_logging;
                let _: $FreeInstance = $free_instance;
                let _: $SetupExperiment = $setup_experiment;
                let _: $ExitInitializationMode = $exit_initialization_mode;
                let _: $Terminate = $terminate;
                let _: $Reset = $reset;
                let _: $GetFmuState = $get_fmu_state;
                let _: $SetFmuState = $set_fmu_state;
                let _: $FreeFmuState = $free_fmu_state;
                let _: $SerializedFmuStateSize = $serialized_fmu_state_size;
                let _: $SerializeFmuState = $serialize_fmu_state;
                let _: $DeserializeFmuState = $deserialize_fmu_state;
            };

            $($items)*
        }
    };
}
