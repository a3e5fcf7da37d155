//! The entry points FMI 2.0 and 3.0 share (`__export_shared!`), generated once for both
//! [`export_fmu!`](crate::export_fmu) and [`export_fmi3!`](crate::export_fmi3) from the
//! version's C names and types; each calls the generic `abi` function of the same name.

/// Generates, inside a plant's export module (where `P` is the plant type), `described()`,
/// `fmu_export_model_description`, and the functions that FMI 2.0 and 3.0 define alike: the
/// version, debug logging, freeing, leaving initialization, terminating, resetting, and the six
/// FMU-state functions.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_shared {
    (
        version: $version:ty,
        types: (instance: $Instance:ty, status: $Status:ty, boolean: $Boolean:ty, string: $String:ty,
            fmu_state: $FmuState:ty, byte: $Byte:ty),
        get_version: $get_version:ident,
        set_debug_logging: $set_debug_logging:ident,
        free_instance: $free_instance:ident,
        exit_initialization_mode: $exit_initialization_mode:ident,
        terminate: $terminate:ident,
        reset: $reset:ident,
        get_fmu_state: $get_fmu_state:ident,
        set_fmu_state: $set_fmu_state:ident,
        free_fmu_state: $free_fmu_state:ident,
        serialized_fmu_state_size: $serialized_fmu_state_size:ident,
        serialize_fmu_state: $serialize_fmu_state:ident,
        deserialize_fmu_state: $deserialize_fmu_state:ident $(,)?
    ) => {
        fn described() -> &'static $crate::abi::Described {
            static D: std::sync::OnceLock<$crate::abi::Described> = std::sync::OnceLock::new();
            D.get_or_init($crate::abi::describe::<$version, P>)
        }

        #[unsafe(no_mangle)]
        pub extern "C" fn fmu_export_model_description() -> *const std::ffi::c_char {
            $crate::abi::model_description(described())
        }
        #[unsafe(no_mangle)]
        pub extern "C" fn $get_version() -> *const std::ffi::c_char {
            $crate::abi::version::<$version>()
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set_debug_logging(
            c: $Instance,
            on: $Boolean,
            n: usize,
            cats: *const $String,
        ) -> $Status {
            unsafe { $crate::abi::set_debug_logging::<$version, P>(stringify!($set_debug_logging), c, on, n, cats) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $free_instance(c: $Instance) {
            unsafe { $crate::abi::free_instance::<P>(c) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $exit_initialization_mode(c: $Instance) -> $Status {
            unsafe { $crate::abi::exit_initialization_mode::<$version, P>(stringify!($exit_initialization_mode), c) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $terminate(c: $Instance) -> $Status {
            unsafe { $crate::abi::terminate::<$version, P>(stringify!($terminate), c) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $reset(c: $Instance) -> $Status {
            unsafe { $crate::abi::reset::<$version, P>(stringify!($reset), c) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get_fmu_state(c: $Instance, s: *mut $FmuState) -> $Status {
            unsafe { $crate::abi::get_fmu_state::<$version, P>(stringify!($get_fmu_state), c, s) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set_fmu_state(c: $Instance, s: $FmuState) -> $Status {
            unsafe { $crate::abi::set_fmu_state::<$version, P>(stringify!($set_fmu_state), c, s) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $free_fmu_state(c: $Instance, s: *mut $FmuState) -> $Status {
            unsafe { $crate::abi::free_fmu_state::<$version, P>(stringify!($free_fmu_state), c, s) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $serialized_fmu_state_size(c: $Instance, s: $FmuState, size: *mut usize) -> $Status {
            let name = stringify!($serialized_fmu_state_size);
            unsafe { $crate::abi::serialized_fmu_state_size::<$version, P>(name, described(), c, s, size) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $serialize_fmu_state(
            c: $Instance,
            s: $FmuState,
            bytes: *mut $Byte,
            size: usize,
        ) -> $Status {
            let name = stringify!($serialize_fmu_state);
            unsafe { $crate::abi::serialize_fmu_state::<$version, P>(name, described(), c, s, bytes, size) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $deserialize_fmu_state(
            c: $Instance,
            bytes: *const $Byte,
            size: usize,
            s: *mut $FmuState,
        ) -> $Status {
            let name = stringify!($deserialize_fmu_state);
            unsafe { $crate::abi::de_serialize_fmu_state::<$version, P>(name, described(), c, bytes, size, s) }
        }
    };
}
