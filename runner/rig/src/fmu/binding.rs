//! Binds the functions of an FMU's shared library at load time, for either FMI version
//! ([`bind!`]), and FMI 2.0's 34 co-simulation functions with the calls an instance makes on them.
//!
//! The `fmi` crate resolves symbols lazily and panics on a missing one at call time; a vendor
//! FMU that lacks a function must instead be rejected when it is loaded, with every missing
//! name listed at once.

use std::ffi::c_void;
use std::path::Path;

use libloading::Library;

use super::callbacks::text;
use super::ffi;
use super::instance::{CoSimulation, Instantiation, Slopes};

/// Declares `$name`, the entry points bound from a library, and its `load`: every function in
/// `required` must be exported (the error lists all missing), and the listed ones are bound.
/// Copies of the pointers stay valid as long as `_library` is loaded, which is as long as the
/// struct lives.
macro_rules! bind {
    ($(#[$doc:meta])* $name:ident, $version:literal, required: $required:expr, {
        $($field:ident: $ty:ty = $symbol:literal,)*
    }) => {
        $(#[$doc])*
        pub struct $name {
            $(pub $field: $ty,)*
            _library: libloading::Library,
        }

        impl $name {
            /// The functions bound, as the library exports them (FMI 3.0 binds fewer than it
            /// requires, and checks the list only in a test).
            #[allow(dead_code)]
            pub const BOUND: &[&str] = &[$($symbol),*];

            /// Loads `path`, checks that every required function is exported, and binds.
            pub fn load(path: &std::path::Path) -> Result<$name, String> {
                let library = super::binding::open(path, $version, $required)?;
                $(
                    // SAFETY: the symbol is declared with its signature in the standard's
                    // FunctionTypes.h.
                    let $field: $ty = unsafe { super::binding::resolve(&library, $symbol) }?;
                )*
                let functions = $name { $($field,)* _library: library };
                functions.check_version()?;
                Ok(functions)
            }
        }
    };
}
pub(super) use bind;

/// pythonfmu exports FMI 2.0 FMUs only, so only their loading errors get the hint about Python.
const PYTHONFMU_VERSION: &str = "FMI 2.0";

/// Loads the library at `path` and checks that it exports every one of `required`.
pub(super) fn open(path: &Path, version: &str, required: &[&str]) -> Result<Library, String> {
    // SAFETY: loading a shared library runs its initialisers; that is the point of importing an
    // FMU and cannot be made safe by the importer.
    let library = unsafe { Library::new(path) }.map_err(|e| {
        let python = ["undefined symbol: _Py", "undefined symbol: Py"].iter().any(|s| e.to_string().contains(s));
        let hint = if python && version == PYTHONFMU_VERSION {
            " (the library expects the host to provide Python, as pythonfmu FMUs do: \
             run with LD_PRELOAD set to the matching libpython3.X.so)"
        } else {
            ""
        };
        format!("cannot load {}: {e}{hint}", path.display())
    })?;
    let missing: Vec<&str> = required
        .iter()
        .copied()
        .filter(|name| {
            let symbol = format!("{name}\0");
            // SAFETY: only the symbol's presence is checked; nothing is called.
            unsafe { library.get::<*const c_void>(symbol.as_bytes()) }.is_err()
        })
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "{} does not export {} of the {} required {version} co-simulation functions: {}",
            path.display(),
            missing.len(),
            required.len(),
            missing.join(", ")
        ));
    }
    Ok(library)
}

/// The function `symbol` of `library`, as a pointer of type `T`.
///
/// # Safety
/// `T` is the function's signature in the standard.
pub(super) unsafe fn resolve<T: Copy>(library: &Library, symbol: &str) -> Result<T, String> {
    let name = format!("{symbol}\0");
    // SAFETY: the caller vouches for the type.
    unsafe { library.get::<T>(name.as_bytes()) }.map(|s| *s).map_err(|e| e.to_string())
}

bind! {
    /// FMI 2.0's functions. All 34 are bound so that a non-conforming library is rejected at
    /// load time, even those the runner never calls.
    #[allow(dead_code)]
    Functions, "FMI 2.0", required: Functions::BOUND, {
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
}

/// Every function an FMI 2.0 co-simulation FMU must export (25 common + 9 CS).
pub const REQUIRED: &[&str] = Functions::BOUND;

fn fmi2_boolean(b: bool) -> ffi::Boolean {
    if b { ffi::FMI2_TRUE } else { ffi::FMI2_FALSE }
}

impl Functions {
    /// fmi2GetVersion must say "2.0" and fmi2GetTypesPlatform "default" (the standard's types).
    fn check_version(&self) -> Result<(), String> {
        // SAFETY: both functions take no arguments and return a static string or NULL.
        let (version, platform) =
            unsafe { (text((self.get_version)(), "(NULL)"), text((self.get_types_platform)(), "(NULL)")) };
        if version != "2.0" {
            return Err(format!("fmi2GetVersion returns \"{version}\", not \"2.0\""));
        }
        if platform != "default" {
            return Err(format!("fmi2GetTypesPlatform returns \"{platform}\", not \"default\""));
        }
        Ok(())
    }
}

// SAFETY of every call below: the caller passes a component of this library that is not freed
// (the contract of `CoSimulation`), and slices of the lengths passed with them.
impl CoSimulation for Functions {
    #[inline]
    unsafe fn instantiate(&self, args: &Instantiation) -> ffi::Component {
        // SAFETY: all strings are NUL-terminated; the callbacks outlive the instance.
        unsafe {
            (self.instantiate)(
                args.name.as_ptr(),
                ffi::CO_SIMULATION,
                args.token.as_ptr(),
                args.resources.as_ptr(),
                args.callbacks,
                ffi::FMI2_FALSE,
                fmi2_boolean(args.debug),
            )
        }
    }

    #[inline]
    unsafe fn setup_experiment(
        &self,
        component: ffi::Component,
        tolerance: Option<f64>,
        start: f64,
    ) -> Option<ffi::Status> {
        let (on, tol) = tolerance.map_or((ffi::FMI2_FALSE, 0.0), |t| (ffi::FMI2_TRUE, t));
        // SAFETY: see the impl; plain values, no stop time.
        Some(unsafe { (self.setup_experiment)(component, on, tol, start, ffi::FMI2_FALSE, 0.0) })
    }

    #[inline]
    unsafe fn enter_initialization_mode(&self, component: ffi::Component, _: Option<f64>, _: f64) -> ffi::Status {
        // SAFETY: see the impl.
        unsafe { (self.enter_initialization_mode)(component) }
    }

    #[inline]
    unsafe fn exit_initialization_mode(&self, component: ffi::Component) -> ffi::Status {
        // SAFETY: see the impl.
        unsafe { (self.exit_initialization_mode)(component) }
    }

    #[inline]
    unsafe fn reset(&self, component: ffi::Component) -> ffi::Status {
        // SAFETY: see the impl.
        unsafe { (self.reset)(component) }
    }

    #[inline]
    unsafe fn terminate(&self, component: ffi::Component) -> ffi::Status {
        // SAFETY: see the impl.
        unsafe { (self.terminate)(component) }
    }

    #[inline]
    unsafe fn free_instance(&self, component: ffi::Component) {
        // SAFETY: see the impl; the instance frees it exactly once.
        unsafe { (self.free_instance)(component) }
    }

    #[inline]
    unsafe fn set_real(&self, component: ffi::Component, vrs: &[u32], values: &[f64]) -> ffi::Status {
        // SAFETY: see the impl.
        unsafe { (self.set_real)(component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    #[inline]
    unsafe fn get_real(&self, component: ffi::Component, vrs: &[u32], values: &mut [f64]) -> ffi::Status {
        // SAFETY: see the impl.
        unsafe { (self.get_real)(component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }
    }

    #[inline]
    unsafe fn set_integer(&self, component: ffi::Component, vrs: &[u32], values: &[i32]) -> ffi::Status {
        // SAFETY: see the impl.
        unsafe { (self.set_integer)(component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    #[inline]
    unsafe fn set_boolean(&self, component: ffi::Component, vrs: &[u32], values: &[bool]) -> ffi::Status {
        let values: Vec<ffi::Boolean> = values.iter().map(|&b| fmi2_boolean(b)).collect();
        // SAFETY: see the impl.
        unsafe { (self.set_boolean)(component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// fmi2SetRealInputDerivatives on the inputs themselves.
    #[inline]
    unsafe fn set_input_slopes(&self, component: ffi::Component, slopes: &Slopes) -> ffi::Status {
        // SAFETY: see the impl.
        unsafe {
            (self.set_real_input_derivatives)(
                component,
                slopes.inputs.as_ptr(),
                slopes.inputs.len(),
                slopes.orders.as_ptr(),
                slopes.values.as_ptr(),
            )
        }
    }

    #[inline]
    unsafe fn do_step(&self, component: ffi::Component, t: f64, h: f64) -> (ffi::Status, Option<String>) {
        // SAFETY: see the impl.
        (unsafe { (self.do_step)(component, t, h, ffi::FMI2_TRUE) }, None)
    }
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
