//! Binds an FMI 3.0 co-simulation library at load time: every one of the 62 functions the
//! standard requires of a co-simulation FMU must be present (all missing names are listed at
//! once), and the ones the runner calls are kept as typed pointers.

use std::path::Path;

use fmi3_types::*;
use libloading::Library;

macro_rules! bound {
    ($($field:ident: $ty:ty = $symbol:literal,)*) => {
        /// The entry points the runner calls. Copies of the pointers stay valid as long as
        /// `_library` is loaded, which is as long as this struct lives.
        pub struct Functions3 {
            $(pub $field: $ty,)*
            _library: Library,
        }

        impl Functions3 {
            /// Loads `path`, checks that every required function is exported, and binds.
            pub fn load(path: &Path) -> Result<Functions3, String> {
                // SAFETY: loading a shared library runs its initialisers; that is the point of
                // importing an FMU and cannot be made safe by the importer.
                let library = unsafe { Library::new(path) }.map_err(|e| format!("cannot load {}: {e}", path.display()))?;
                let missing: Vec<&str> = CO_SIMULATION_FUNCTIONS
                    .iter()
                    .copied()
                    .filter(|name| {
                        let symbol = format!("{name}\0");
                        // SAFETY: only the symbol's presence is checked; nothing is called.
                        unsafe { library.get::<*const std::ffi::c_void>(symbol.as_bytes()) }.is_err()
                    })
                    .collect();
                if !missing.is_empty() {
                    return Err(format!(
                        "{} does not export {} of the {} required FMI 3.0 co-simulation functions: {}",
                        path.display(),
                        missing.len(),
                        CO_SIMULATION_FUNCTIONS.len(),
                        missing.join(", ")
                    ));
                }
                $(
                    // SAFETY: the symbol exists (checked above) and is declared with its
                    // fmi3FunctionTypes.h signature.
                    let $field: $ty = unsafe { *library.get::<$ty>(concat!($symbol, "\0").as_bytes()).map_err(|e| e.to_string())? };
                )*
                let functions = Functions3 { $($field,)* _library: library };
                functions.check_version()?;
                Ok(functions)
            }
        }
    };
}

impl Functions3 {
    /// fmi3GetVersion must say "3.0" (or a later 3.x).
    fn check_version(&self) -> Result<(), String> {
        // SAFETY: no arguments; a static string or NULL.
        let p = unsafe { (self.get_version)() };
        let version = if p.is_null() {
            "(NULL)".to_owned()
        } else {
            // SAFETY: a non-NULL return is a NUL-terminated static string per the standard.
            unsafe { std::ffi::CStr::from_ptr(p) }.to_string_lossy().into_owned()
        };
        if !version.starts_with("3.") {
            return Err(format!("fmi3GetVersion returns \"{version}\", not \"3.0\""));
        }
        Ok(())
    }
}

bound! {
    get_version: Fmi3GetVersionFn = "fmi3GetVersion",
    instantiate: Fmi3InstantiateCoSimulationFn = "fmi3InstantiateCoSimulation",
    free_instance: Fmi3FreeInstanceFn = "fmi3FreeInstance",
    enter_initialization_mode: Fmi3EnterInitializationModeFn = "fmi3EnterInitializationMode",
    exit_initialization_mode: Fmi3InstanceFn = "fmi3ExitInitializationMode",
    terminate: Fmi3InstanceFn = "fmi3Terminate",
    reset: Fmi3InstanceFn = "fmi3Reset",
    get_float64: Fmi3GetFn<Fmi3Float64> = "fmi3GetFloat64",
    set_float64: Fmi3SetFn<Fmi3Float64> = "fmi3SetFloat64",
    set_int32: Fmi3SetFn<Fmi3Int32> = "fmi3SetInt32",
    set_boolean: Fmi3SetFn<Fmi3Boolean> = "fmi3SetBoolean",
    do_step: Fmi3DoStepFn = "fmi3DoStep",
}
