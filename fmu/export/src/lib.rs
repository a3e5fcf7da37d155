//! Exporter for FMI 2.0 and FMI 3.0 co-simulation FMUs written as safe Rust plants.
//!
//! A plant crate implements [`Plant`], declares its variables once as [`Var`] constants and calls
//! [`export_fmu!`] (FMI 2.0) and [`export_fmi3!`] (FMI 3.0), each under a feature of its own, so
//! one library holds one version's symbols. This crate holds all `unsafe` and `extern "C"` code;
//! plant crates hold physics. `unsafe` is denied here except in the raw C ABIs (`abi`, generic
//! over the version trait [`Fmi`] where FMI 2.0 and 3.0 agree, with `abi::fmi2` and `abi3` for
//! what only one has) and the call of the importer's logger (`logger`); the code the macros
//! generate carries its own allow, so a plant crate can deny `unsafe` for all of its own code.
//!
//! The macros: `__export_module!` (here) generates a plant's export module for either version,
//! with the entry points both define alike; [`export_fmu!`] (here) and [`export_fmi3!`]
//! (`export3`) add each version's own.
#![deny(unsafe_code)]

#[doc(hidden)]
#[allow(unsafe_code)]
pub mod abi;
#[doc(hidden)]
#[allow(unsafe_code)]
pub mod abi3;
mod description;
mod description2;
mod description3;
mod export3;
#[doc(hidden)]
pub mod ffi;
/// The FMI 3.0 C types, declared once in `fmi3-types`, for the generated entry points and tests.
#[doc(hidden)]
pub mod fmi3 {
    pub use fmi3_types::*;
}
mod instance;
pub mod integrate;
mod io;
mod layout3;
#[allow(unsafe_code)]
mod logger;
pub mod parameters;
mod plant;
mod resources;
pub mod snapshot;
mod variable;
mod version;

pub use description::Description;
#[doc(hidden)]
pub use instance::Call;
pub use io::Io;
pub use layout3::Layout3;
pub use plant::{DefaultExperiment, ModelInfo, Plant};
pub use variable::{Causality, Initial, Var, VarType, Variability, check_declaration};
#[doc(hidden)]
pub use version::{Fmi, Fmi2, Fmi3};

/// Name of the extra exported symbol that returns `modelDescription.xml` (NUL-terminated,
/// or NULL if the declaration is invalid). The packaging tool reads the XML through it, so the
/// archive's description always comes from the built library.
pub const MODEL_DESCRIPTION_SYMBOL: &str = "fmu_export_model_description";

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
            ([fmi2GetVersion Fmi2GetVersionFn fmi3GetVersion Fmi3GetVersionFn]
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

/// Generates the 34 FMI 2.0 co-simulation functions (25 common, 9 co-simulation) for a
/// [`Plant`](crate::Plant) type, plus `fmu_export_model_description`.
#[macro_export]
macro_rules! export_fmu {
    ($plant:ty) => {
        $crate::__export_module! { Fmi2, __fmi2_exports, $plant, ffi, {
            use std::ffi::c_char;
            use $crate::abi::{self, fmi2};
            use $crate::{Call, Fmi2, VarType};

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                fmi2::types_platform()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: Fmi2String,
                ty: Fmi2Type,
                guid: Fmi2String,
                res: Fmi2String,
                f: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging: Fmi2Boolean,
            ) -> Fmi2Component {
                unsafe { fmi2::instantiate::<P>(described(), name, ty, guid, res, f, visible, logging) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { fmi2::enter_initialization_mode::<P>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::get::<Fmi2, P, Fmi2Real>(c, "fmi2GetReal", VarType::Real, vr, n, v, n, |x| x) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe {
                    abi::get::<Fmi2, P, Fmi2Integer>(c, "fmi2GetInteger", VarType::Integer, vr, n, v, n, |x| {
                        x as Fmi2Integer
                    })
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    abi::get::<Fmi2, P, Fmi2Boolean>(c, "fmi2GetBoolean", VarType::Boolean, vr, n, v, n, |x| {
                        (x != 0.0) as Fmi2Boolean
                    })
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                _v: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe { abi::no_variables::<Fmi2, P>(c, "fmi2GetString", Call::Get, "String", vr, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe { abi::set::<Fmi2, P, Fmi2Real>(c, "fmi2SetReal", VarType::Real, vr, n, v, n, |x| x) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Integer,
            ) -> Fmi2Status {
                unsafe {
                    abi::set::<Fmi2, P, Fmi2Integer>(c, "fmi2SetInteger", VarType::Integer, vr, n, v, n, |x| x as f64)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    abi::set::<Fmi2, P, Fmi2Boolean>(c, "fmi2SetBoolean", VarType::Boolean, vr, n, v, n, |x| {
                        (x != FMI2_FALSE) as i32 as f64
                    })
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                _v: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { abi::no_variables::<Fmi2, P>(c, "fmi2SetString", Call::Set, "String", vr, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                _u: *const Fmi2ValueReference,
                _nu: usize,
                _k: *const Fmi2ValueReference,
                _nk: usize,
                _dk: *const Fmi2Real,
                _du: *mut Fmi2Real,
            ) -> Fmi2Status {
                let why = "directional derivatives are not provided (providesDirectionalDerivative=\"false\")";
                unsafe {
                    abi::unsupported::<Fmi2, P>(c, "fmi2GetDirectionalDerivative", Call::DirectionalDerivative, why)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                order: *const Fmi2Integer,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe { fmi2::set_real_input_derivatives::<P>(c, vr, n, order, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _n: usize,
                _order: *const Fmi2Integer,
                _v: *mut Fmi2Real,
            ) -> Fmi2Status {
                let why = "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")";
                unsafe {
                    abi::unsupported::<Fmi2, P>(c, "fmi2GetRealOutputDerivatives", Call::GetOutputDerivatives, why)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: Fmi2Real,
                h: Fmi2Real,
                no_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { fmi2::do_step::<P>(c, t, h, no_prior) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                unsafe { fmi2::cancel_step::<P>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Status,
            ) -> Fmi2Status {
                unsafe { fmi2::get_status::<P, Fmi2Status>(c, "fmi2GetStatus", k, v, fmi2::no_status::<P, Fmi2Status>) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { fmi2::get_status::<P, Fmi2Real>(c, "fmi2GetRealStatus", k, v, fmi2::real_status::<P>) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe {
                    fmi2::get_status::<P, Fmi2Integer>(
                        c,
                        "fmi2GetIntegerStatus",
                        k,
                        v,
                        fmi2::no_status::<P, Fmi2Integer>,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    fmi2::get_status::<P, Fmi2Boolean>(c, "fmi2GetBooleanStatus", k, v, fmi2::boolean_status::<P>)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                k: Fmi2StatusKind,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe {
                    fmi2::get_status::<P, Fmi2String>(c, "fmi2GetStringStatus", k, v, fmi2::no_status::<P, Fmi2String>)
                }
            }

            // Each definition here has the signature the importer binds (fmi2-types).
            const _: () = {
                let _: Fmi2GetTypesPlatformFn = fmi2GetTypesPlatform;
                let _: Fmi2InstantiateFn = fmi2Instantiate;
                let _: Fmi2EnterInitializationModeFn = fmi2EnterInitializationMode;
                let _: Fmi2GetRealFn = fmi2GetReal;
                let _: Fmi2GetIntegerFn = fmi2GetInteger;
                let _: Fmi2GetBooleanFn = fmi2GetBoolean;
                let _: Fmi2GetStringFn = fmi2GetString;
                let _: Fmi2SetRealFn = fmi2SetReal;
                let _: Fmi2SetIntegerFn = fmi2SetInteger;
                let _: Fmi2SetBooleanFn = fmi2SetBoolean;
                let _: Fmi2SetStringFn = fmi2SetString;
                let _: Fmi2GetDirectionalDerivativeFn = fmi2GetDirectionalDerivative;
                let _: Fmi2SetRealInputDerivativesFn = fmi2SetRealInputDerivatives;
                let _: Fmi2GetRealOutputDerivativesFn = fmi2GetRealOutputDerivatives;
                let _: Fmi2DoStepFn = fmi2DoStep;
                let _: Fmi2CancelStepFn = fmi2CancelStep;
                let _: Fmi2GetStatusFn = fmi2GetStatus;
                let _: Fmi2GetRealStatusFn = fmi2GetRealStatus;
                let _: Fmi2GetIntegerStatusFn = fmi2GetIntegerStatus;
                let _: Fmi2GetBooleanStatusFn = fmi2GetBooleanStatus;
                let _: Fmi2GetStringStatusFn = fmi2GetStringStatus;
            };
        }}
    };
}
