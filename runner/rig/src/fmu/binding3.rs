//! Binds an FMI 3.0 co-simulation library at load time (every one of the 62 functions the
//! standard requires of a co-simulation FMU must be present; the ones the runner calls are kept),
//! and the calls an instance makes on them: where FMI 3.0 differs from 2.0 in how a call is made.

use fmi3_types::*;

use super::binding::bind;
use super::callbacks::{LogSink, log_message3, text};
use super::ffi;
use super::instance::{CoSimulation, Instantiation, Slopes};

bind! {
    /// The FMI 3.0 entry points the runner calls.
    Functions3, "FMI 3.0", required: &CO_SIMULATION_FUNCTIONS, {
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
}

impl Functions3 {
    /// fmi3GetVersion must say "3.0" (or a later 3.x).
    fn check_version(&self) -> Result<(), String> {
        // SAFETY: no arguments; a static string or NULL.
        let version = unsafe { text((self.get_version)(), "(NULL)") };
        if !version.starts_with("3.") {
            return Err(format!("fmi3GetVersion returns \"{version}\", not \"3.0\""));
        }
        Ok(())
    }
}

/// The same numbers as FMI 2.0's statuses.
fn status(status: Fmi3Status) -> ffi::Status {
    ffi::Status(status.0)
}

fn fmi3_boolean(b: bool) -> Fmi3Boolean {
    if b { FMI3_TRUE } else { FMI3_FALSE }
}

// SAFETY of every call below: the caller passes an instance of this library that is not freed
// (the contract of `CoSimulation`), and slices of the lengths passed with them. The variables
// are scalars, so nValues = nValueReferences.
impl CoSimulation for Functions3 {
    /// No event mode, no early return, no intermediate variables; the log sink is the
    /// instance environment of our logMessage callback.
    #[inline]
    unsafe fn instantiate(&self, args: &Instantiation) -> ffi::Component {
        // SAFETY: all strings are NUL-terminated; the sink outlives the instance.
        unsafe {
            (self.instantiate)(
                args.name.as_ptr(),
                args.token.as_ptr(),
                args.resources.as_ptr(),
                FMI3_FALSE,
                fmi3_boolean(args.debug),
                FMI3_FALSE,
                FMI3_FALSE,
                std::ptr::null(),
                0,
                args.sink as *const LogSink as *mut std::ffi::c_void,
                Some(log_message3),
                None,
            )
        }
    }

    /// FMI 3.0 has no such call: the experiment is passed at fmi3EnterInitializationMode.
    #[inline]
    unsafe fn setup_experiment(&self, _: ffi::Component, _: Option<f64>, _: f64) -> Option<ffi::Status> {
        None
    }

    #[inline]
    unsafe fn enter_initialization_mode(
        &self,
        instance: Fmi3Instance,
        tolerance: Option<f64>,
        start: f64,
    ) -> ffi::Status {
        let (on, tol) = tolerance.map_or((FMI3_FALSE, 0.0), |t| (FMI3_TRUE, t));
        // SAFETY: see the impl; plain values. No stop time, as with fmi2SetupExperiment.
        status(unsafe { (self.enter_initialization_mode)(instance, on, tol, start, FMI3_FALSE, 0.0) })
    }

    #[inline]
    unsafe fn exit_initialization_mode(&self, instance: Fmi3Instance) -> ffi::Status {
        // SAFETY: see the impl.
        status(unsafe { (self.exit_initialization_mode)(instance) })
    }

    #[inline]
    unsafe fn reset(&self, instance: Fmi3Instance) -> ffi::Status {
        // SAFETY: see the impl.
        status(unsafe { (self.reset)(instance) })
    }

    #[inline]
    unsafe fn terminate(&self, instance: Fmi3Instance) -> ffi::Status {
        // SAFETY: see the impl.
        status(unsafe { (self.terminate)(instance) })
    }

    #[inline]
    unsafe fn free_instance(&self, instance: Fmi3Instance) {
        // SAFETY: see the impl; the instance frees it exactly once.
        unsafe { (self.free_instance)(instance) }
    }

    #[inline]
    unsafe fn set_real(&self, instance: Fmi3Instance, vrs: &[u32], values: &[f64]) -> ffi::Status {
        // SAFETY: see the impl.
        status(unsafe { (self.set_float64)(instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) })
    }

    #[inline]
    unsafe fn get_real(&self, instance: Fmi3Instance, vrs: &[u32], values: &mut [f64]) -> ffi::Status {
        // SAFETY: see the impl.
        status(unsafe { (self.get_float64)(instance, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len()) })
    }

    #[inline]
    unsafe fn set_integer(&self, instance: Fmi3Instance, vrs: &[u32], values: &[i32]) -> ffi::Status {
        // SAFETY: see the impl.
        status(unsafe { (self.set_int32)(instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) })
    }

    #[inline]
    unsafe fn set_boolean(&self, instance: Fmi3Instance, vrs: &[u32], values: &[bool]) -> ffi::Status {
        let values: Vec<Fmi3Boolean> = values.iter().map(|&b| fmi3_boolean(b)).collect();
        // SAFETY: see the impl; fmi3Boolean is one byte.
        status(unsafe { (self.set_boolean)(instance, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) })
    }

    /// The first-order hold is an fmi3SetFloat64 of the inputs' slope variables (the
    /// description's `derivative` inputs).
    #[inline]
    unsafe fn set_input_slopes(&self, instance: Fmi3Instance, slopes: &Slopes) -> ffi::Status {
        assert_eq!(slopes.slope_inputs.len(), slopes.values.len());
        // SAFETY: see the impl.
        unsafe { self.set_real(instance, slopes.slope_inputs, slopes.values) }
    }

    /// The step must reach `t + h`: the runner asks for no early return and has no event mode,
    /// so a step that ends early, asks for event handling or to terminate is refused.
    #[inline]
    unsafe fn do_step(&self, instance: Fmi3Instance, t: f64, h: f64) -> (ffi::Status, Option<String>) {
        let mut flags = [FMI3_FALSE; 3];
        let mut last = f64::NAN;
        let [event, terminate, early] = &mut flags;
        // SAFETY: see the impl; four writable output arguments.
        let result = status(unsafe { (self.do_step)(instance, t, h, FMI3_TRUE, event, terminate, early, &mut last) });
        let short = (flags != [FMI3_FALSE; 3]).then(|| step_not_completed(flags, t + h, last));
        (result, short)
    }
}

/// Why a step whose status was fine did not complete, from its output flags.
#[cold]
fn step_not_completed([event, terminate, _early]: [u8; 3], end: f64, last: f64) -> String {
    if terminate != FMI3_FALSE {
        "asked to terminate the simulation (terminateSimulation = true)".to_owned()
    } else if event != FMI3_FALSE {
        "asked for event handling (eventHandlingNeeded = true), but the FMU was instantiated without event mode"
            .to_owned()
    } else {
        format!("returned early at t = {last} s instead of {end} s, though early return was not allowed")
    }
}

#[cfg(test)]
mod tests {
    use fmi3_types::CO_SIMULATION_FUNCTIONS;

    #[test]
    fn every_bound_function_is_checked_as_required_first() {
        for name in super::Functions3::BOUND {
            assert!(CO_SIMULATION_FUNCTIONS.contains(name), "{name}");
        }
    }
}
