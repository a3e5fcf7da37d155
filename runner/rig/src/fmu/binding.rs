//! Binds all 34 FMI 2.0 co-simulation functions of a shared library at load time.
//!
//! The `fmi` crate resolves symbols lazily and panics on a missing one at call time; a vendor
//! FMU that lacks a function must instead be rejected when it is loaded, with every missing
//! name listed at once.

use std::path::Path;

use libloading::Library;

use super::ffi;

macro_rules! functions {
    ($($field:ident: $ty:ty = $symbol:literal,)*) => {
        /// The resolved entry points. Copies of the function pointers stay valid as long as
        /// `_library` is loaded, which is as long as this struct lives. All 34 are bound so that
        /// a non-conforming library is rejected at load time, even those the runner never calls.
        #[allow(dead_code)]
        pub struct Functions {
            $(pub $field: $ty,)*
            _library: Library,
        }

        /// Every function an FMI 2.0 co-simulation FMU must export (25 common + 9 CS).
        pub const REQUIRED: &[&str] = &[$($symbol),*];

        impl Functions {
            /// Loads `path` and resolves every function; the error lists all missing symbols.
            pub fn load(path: &Path) -> Result<Functions, String> {
                // SAFETY: loading a shared library runs its initialisers; that is the point of
                // importing an FMU and cannot be made safe by the importer.
                let library = unsafe { Library::new(path) }.map_err(|e| {
                    let hint = if e.to_string().contains("undefined symbol: _Py") || e.to_string().contains("undefined symbol: Py") {
                        " (the library expects the host to provide Python, as pythonfmu FMUs do: \
                         run with LD_PRELOAD set to the matching libpython3.X.so)"
                    } else {
                        ""
                    };
                    format!("cannot load {}: {e}{hint}", path.display())
                })?;
                let mut missing: Vec<&str> = Vec::new();
                $(
                    // SAFETY: the symbol is declared with its fmi2FunctionTypes.h signature.
                    let $field: Option<$ty> = unsafe { library.get::<$ty>(concat!($symbol, "\0").as_bytes()) }
                        .ok()
                        .map(|s| *s);
                    if $field.is_none() {
                        missing.push($symbol);
                    }
                )*
                if !missing.is_empty() {
                    return Err(format!(
                        "{} does not export {} of the {} required FMI 2.0 co-simulation functions: {}",
                        path.display(),
                        missing.len(),
                        REQUIRED.len(),
                        missing.join(", ")
                    ));
                }
                let functions = Functions { $($field: $field.expect("checked above"),)* _library: library };
                functions.check_version()?;
                Ok(functions)
            }
        }
    };
}

impl Functions {
    /// fmi2GetVersion must say "2.0" and fmi2GetTypesPlatform "default" (the standard's types).
    fn check_version(&self) -> Result<(), String> {
        let read = |p: ffi::Str| {
            if p.is_null() {
                "(NULL)".to_owned()
            } else {
                // SAFETY: a non-NULL return is a NUL-terminated static string per the standard.
                unsafe { std::ffi::CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        // SAFETY: both functions take no arguments and return a static string.
        let (version, platform) = unsafe { (read((self.get_version)()), read((self.get_types_platform)())) };
        if version != "2.0" {
            return Err(format!("fmi2GetVersion returns \"{version}\", not \"2.0\""));
        }
        if platform != "default" {
            return Err(format!("fmi2GetTypesPlatform returns \"{platform}\", not \"default\""));
        }
        Ok(())
    }
}

functions! {
    get_types_platform: ffi::GetTypesPlatform = "fmi2GetTypesPlatform",
    get_version: ffi::GetVersion = "fmi2GetVersion",
    set_debug_logging: ffi::SetDebugLogging = "fmi2SetDebugLogging",
    instantiate: ffi::Instantiate = "fmi2Instantiate",
    free_instance: ffi::FreeInstance = "fmi2FreeInstance",
    setup_experiment: ffi::SetupExperiment = "fmi2SetupExperiment",
    enter_initialization_mode: ffi::ComponentFn = "fmi2EnterInitializationMode",
    exit_initialization_mode: ffi::ComponentFn = "fmi2ExitInitializationMode",
    terminate: ffi::ComponentFn = "fmi2Terminate",
    reset: ffi::ComponentFn = "fmi2Reset",
    get_real: ffi::GetReal = "fmi2GetReal",
    get_integer: ffi::GetInteger = "fmi2GetInteger",
    get_boolean: ffi::GetBoolean = "fmi2GetBoolean",
    get_string: ffi::GetString = "fmi2GetString",
    set_real: ffi::SetReal = "fmi2SetReal",
    set_integer: ffi::SetInteger = "fmi2SetInteger",
    set_boolean: ffi::SetBoolean = "fmi2SetBoolean",
    set_string: ffi::SetString = "fmi2SetString",
    get_fmu_state: ffi::GetFmuState = "fmi2GetFMUstate",
    set_fmu_state: ffi::SetFmuState = "fmi2SetFMUstate",
    free_fmu_state: ffi::FreeFmuState = "fmi2FreeFMUstate",
    serialized_fmu_state_size: ffi::SerializedFmuStateSize = "fmi2SerializedFMUstateSize",
    serialize_fmu_state: ffi::SerializeFmuState = "fmi2SerializeFMUstate",
    de_serialize_fmu_state: ffi::DeSerializeFmuState = "fmi2DeSerializeFMUstate",
    get_directional_derivative: ffi::GetDirectionalDerivative = "fmi2GetDirectionalDerivative",
    set_real_input_derivatives: ffi::SetRealInputDerivatives = "fmi2SetRealInputDerivatives",
    get_real_output_derivatives: ffi::GetRealOutputDerivatives = "fmi2GetRealOutputDerivatives",
    do_step: ffi::DoStep = "fmi2DoStep",
    cancel_step: ffi::ComponentFn = "fmi2CancelStep",
    get_status: ffi::GetStatus = "fmi2GetStatus",
    get_real_status: ffi::GetRealStatus = "fmi2GetRealStatus",
    get_integer_status: ffi::GetIntegerStatus = "fmi2GetIntegerStatus",
    get_boolean_status: ffi::GetBooleanStatus = "fmi2GetBooleanStatus",
    get_string_status: ffi::GetStringStatus = "fmi2GetStringStatus",
}

#[cfg(test)]
mod tests {
    #[test]
    fn all_34_functions_are_required() {
        assert_eq!(super::REQUIRED.len(), 34);
        let mut names = super::REQUIRED.to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), 34);
    }
}
