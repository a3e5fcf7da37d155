//! A safe co-simulation instance of an FMI 2.0 or 3.0 FMU: every call's status is checked and
//! turned into [`Error::Fmu`] naming the FMU, the function, the simulation time and what the FMU
//! logged. The two versions differ only in the calls made here: FMI 3.0 passes the experiment
//! to fmi3EnterInitializationMode, sets Float64 for Real, and carries the first-order hold as
//! the slope inputs its description declares instead of fmi2SetRealInputDerivatives.

use std::ffi::CString;
use std::sync::Arc;

use fmi3_types::{FMI3_FALSE, FMI3_TRUE, Fmi3DoStepFn, Fmi3Float64, Fmi3GetFn, Fmi3SetFn};

use super::callbacks::{LogSink, LogVerbosity, callbacks, log_message3, log_verbosity};
use super::ffi;
use super::import::{Api, Loaded};
use super::inflight::{Call, Recorder};
use crate::error::{Error, Result};

/// The functions called at every communication step, copied out of the bound library when the
/// instance is made: the per-step path is then one indirect call each, with no look through
/// the shared handle, in whichever FMI version the FMU has.
#[derive(Clone, Copy)]
enum StepCalls {
    Fmi2 {
        set_real: ffi::SetReal,
        set_slopes: ffi::SetRealInputDerivatives,
        get_real: ffi::GetReal,
        do_step: ffi::DoStep,
    },
    Fmi3 {
        set_float64: Fmi3SetFn<Fmi3Float64>,
        get_float64: Fmi3GetFn<Fmi3Float64>,
        do_step: Fmi3DoStepFn,
    },
}

impl StepCalls {
    fn of(api: &Api) -> StepCalls {
        match api {
            Api::Fmi2(f) => StepCalls::Fmi2 {
                set_real: f.set_real,
                set_slopes: f.set_real_input_derivatives,
                get_real: f.get_real,
                do_step: f.do_step,
            },
            Api::Fmi3(f) => {
                StepCalls::Fmi3 { set_float64: f.set_float64, get_float64: f.get_float64, do_step: f.do_step }
            }
        }
    }
}

pub struct Instance {
    /// Keeps the library loaded: `step` points into it.
    loaded: Arc<Loaded>,
    step: StepCalls,
    recorder: Recorder,
    component: ffi::Component,
    fmu: String,
    time: f64,
    /// Between fmi2ExitInitializationMode and fmi2Terminate/fmi2Reset: terminate before freeing.
    initialized: bool,
    /// After fmi2Fatal only fmi2FreeInstance is allowed: the instance must be replaced.
    fatal: bool,
    /// FMI 3.0 takes the experiment at fmi3EnterInitializationMode: kept from setup_experiment.
    experiment: (Option<f64>, f64),
    // The FMU may keep pointers to these until fmi2FreeInstance: boxed so they never move.
    _callbacks: Box<ffi::CallbackFunctions>,
    sink: Box<LogSink>,
}

// SAFETY: FMI 2.0 allows an instance to be used from any thread as long as calls are not
// concurrent; every call takes `&mut self`, and the log sink is behind a mutex.
unsafe impl Send for Instance {}

impl Instance {
    pub(super) fn new(
        loaded: Arc<Loaded>,
        fmu: &str,
        instance_name: &str,
        guid: &str,
        echo_log: bool,
    ) -> Result<Instance> {
        let fmi3 = matches!(loaded.api, Api::Fmi3(_));
        let instantiate = if fmi3 { "fmi3InstantiateCoSimulation" } else { "fmi2Instantiate" };
        let fail =
            |message: String| Error::Fmu { fmu: fmu.to_owned(), function: instantiate.into(), time: 0.0, message };
        let c = |s: &str| CString::new(s).map_err(|_| fail(format!("string {s:?} contains a NUL byte")));
        let (name, guid_c, uri) = (c(instance_name)?, c(guid)?, c(&loaded.resource_uri)?);
        let sink = Box::new(LogSink::new(fmu, echo_log, fmi3));
        let cb = Box::new(callbacks(&sink));
        let debug = log_verbosity() >= LogVerbosity::Debug;
        let recorder = Recorder::current();
        let busy = recorder.busy(Call::Instantiate, 0.0);
        let component = match &loaded.api {
            // SAFETY: all strings are NUL-terminated and live across the call; the callbacks and
            // the sink are boxed and outlive the instance.
            Api::Fmi2(f) => unsafe {
                (f.instantiate)(
                    name.as_ptr(),
                    ffi::CO_SIMULATION,
                    guid_c.as_ptr(),
                    uri.as_ptr(),
                    &*cb,
                    ffi::FMI2_FALSE,
                    if debug { ffi::FMI2_TRUE } else { ffi::FMI2_FALSE },
                )
            },
            // SAFETY: as above; no event mode, no early return, no intermediate variables.
            Api::Fmi3(f) => unsafe {
                (f.instantiate)(
                    name.as_ptr(),
                    guid_c.as_ptr(),
                    uri.as_ptr(),
                    FMI3_FALSE,
                    if debug { FMI3_TRUE } else { FMI3_FALSE },
                    FMI3_FALSE,
                    FMI3_FALSE,
                    std::ptr::null(),
                    0,
                    &*sink as *const LogSink as *mut std::ffi::c_void,
                    Some(log_message3),
                    None,
                )
            },
        };
        drop(busy);
        if component.is_null() {
            let token = if fmi3 { "instantiation token" } else { "GUID" };
            return Err(fail(format!("returned NULL ({token} {guid}){}", log_text(&sink))));
        }
        Ok(Instance {
            step: StepCalls::of(&loaded.api),
            recorder,
            loaded,
            component,
            fmu: fmu.to_owned(),
            time: 0.0,
            initialized: false,
            fatal: false,
            experiment: (None, 0.0),
            _callbacks: cb,
            sink,
        })
    }

    /// The simulation time of the last communication point reached.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// True after the FMU returned fmi2Fatal (or an undefined status): it cannot be reset.
    pub fn is_fatal(&self) -> bool {
        self.fatal
    }

    /// Turns a call's status into a result, quoting what the FMU logged during the call.
    #[inline(always)]
    fn check(&mut self, function: &str, status: ffi::Status) -> Result<()> {
        // The per-step path: fmi2OK costs a compare and the end-of-call mark, nothing else.
        if status == ffi::OK {
            self.sink.end_call();
            return Ok(());
        }
        let result = self.check_status(function, status);
        self.sink.end_call();
        result
    }

    #[cold]
    #[inline(never)]
    fn check_status(&mut self, function: &str, status: ffi::Status) -> Result<()> {
        match status {
            ffi::OK => Ok(()),
            ffi::WARNING => {
                // Say which call warned; the FMU's own message was printed already if the sink echoes.
                let log = if self.sink.echoes() {
                    self.sink.drain();
                    String::new()
                } else {
                    log_text(&self.sink)
                };
                if log_verbosity() > LogVerbosity::Quiet {
                    eprintln!(
                        "warning: FMU '{}': {function} returned {} at t = {} s{log}",
                        self.fmu,
                        self.sink.status_name(status),
                        self.time
                    );
                }
                Ok(())
            }
            other => {
                if !(other == ffi::DISCARD || other == ffi::ERROR) {
                    self.fatal = true;
                }
                Err(self.error(function, format!("returned {}{}", self.sink.status_name(other), log_text(&self.sink))))
            }
        }
    }

    pub fn error(&self, function: &str, message: String) -> Error {
        Error::Fmu { fmu: self.fmu.clone(), function: function.into(), time: self.time, message }
    }

    /// Whether the FMU is FMI 3.0 (its function names are `fmi3*`).
    #[inline]
    fn fmi3(&self) -> bool {
        matches!(self.step, StepCalls::Fmi3 { .. })
    }

    /// The function's name in this FMU's version: `fmi2SetReal` or `fmi3SetFloat64`.
    #[inline]
    fn name(&self, fmi2: &'static str, fmi3: &'static str) -> &'static str {
        if self.fmi3() { fmi3 } else { fmi2 }
    }

    /// The name of the function that reads Real variables, for messages about their values.
    pub fn get_real_function(&self) -> &'static str {
        self.name("fmi2GetReal", "fmi3GetFloat64")
    }

    /// FMI 2.0: fmi2SetupExperiment. FMI 3.0 has no such call: the values are passed on at
    /// fmi3EnterInitializationMode.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64) -> Result<()> {
        self.time = start_time;
        self.experiment = (tolerance, start_time);
        let f = match &self.loaded.api {
            Api::Fmi2(f) => f.setup_experiment,
            Api::Fmi3(_) => return Ok(()),
        };
        let (on, tol) = match tolerance {
            Some(t) => (ffi::FMI2_TRUE, t),
            None => (ffi::FMI2_FALSE, 0.0),
        };
        let busy = self.recorder.busy(Call::SetupExperiment, self.time);
        // SAFETY: valid instance; plain values.
        let status = unsafe { f(self.component, on, tol, start_time, ffi::FMI2_FALSE, 0.0) };
        drop(busy);
        self.check("fmi2SetupExperiment", status)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        let busy = self.recorder.busy(Call::EnterInitializationMode, self.time);
        let (tolerance, start) = self.experiment;
        let status = match &self.loaded.api {
            // SAFETY: valid instance.
            Api::Fmi2(f) => unsafe { (f.enter_initialization_mode)(self.component) },
            // SAFETY: valid instance; plain values. No stop time, as with fmi2SetupExperiment.
            Api::Fmi3(f) => unsafe {
                let (on, tol) = tolerance.map_or((FMI3_FALSE, 0.0), |t| (FMI3_TRUE, t));
                ffi::Status((f.enter_initialization_mode)(self.component, on, tol, start, FMI3_FALSE, 0.0).0)
            },
        };
        drop(busy);
        self.check(self.name("fmi2EnterInitializationMode", "fmi3EnterInitializationMode"), status)
    }

    /// Leaves initialisation; an FMI 3.0 FMU without event mode is then in Step Mode.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let busy = self.recorder.busy(Call::ExitInitializationMode, self.time);
        let status = match &self.loaded.api {
            // SAFETY: valid instance.
            Api::Fmi2(f) => unsafe { (f.exit_initialization_mode)(self.component) },
            // SAFETY: valid instance.
            Api::Fmi3(f) => unsafe { ffi::Status((f.exit_initialization_mode)(self.component).0) },
        };
        drop(busy);
        self.check(self.name("fmi2ExitInitializationMode", "fmi3ExitInitializationMode"), status)?;
        self.initialized = true;
        Ok(())
    }

    /// Back to the instantiated state with start values, without unloading anything.
    pub fn reset(&mut self) -> Result<()> {
        let busy = self.recorder.busy(Call::Reset, self.time);
        let status = match &self.loaded.api {
            // SAFETY: valid instance.
            Api::Fmi2(f) => unsafe { (f.reset)(self.component) },
            // SAFETY: valid instance.
            Api::Fmi3(f) => unsafe { ffi::Status((f.reset)(self.component).0) },
        };
        drop(busy);
        self.time = 0.0;
        self.initialized = false;
        self.check(self.name("fmi2Reset", "fmi3Reset"), status)
    }

    pub fn terminate(&mut self) -> Result<()> {
        let busy = self.recorder.busy(Call::Terminate, self.time);
        let status = self.raw_terminate();
        drop(busy);
        self.initialized = false;
        self.check(self.name("fmi2Terminate", "fmi3Terminate"), status)
    }

    fn raw_terminate(&mut self) -> ffi::Status {
        match &self.loaded.api {
            // SAFETY: valid instance.
            Api::Fmi2(f) => unsafe { (f.terminate)(self.component) },
            // SAFETY: valid instance.
            Api::Fmi3(f) => unsafe { ffi::Status((f.terminate)(self.component).0) },
        }
    }

    /// Sets Real (FMI 3.0: Float64) variables.
    #[inline(always)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let _busy = self.recorder.busy(Call::SetReal, self.time);
        let (n, vr, v) = (vrs.len(), vrs.as_ptr(), values.as_ptr());
        let (status, name) = match self.step {
            // SAFETY: both slices have vrs.len() elements.
            StepCalls::Fmi2 { set_real, .. } => (unsafe { set_real(self.component, vr, n, v) }, "fmi2SetReal"),
            // SAFETY: as above; scalars, so nValues = nValueReferences.
            StepCalls::Fmi3 { set_float64, .. } => {
                (ffi::Status(unsafe { set_float64(self.component, vr, n, v, n) }.0), "fmi3SetFloat64")
            }
        };
        self.check(name, status)
    }

    /// Reads Real (FMI 3.0: Float64) variables.
    #[inline(always)]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let _busy = self.recorder.busy(Call::GetReal, self.time);
        let (n, vr, v) = (vrs.len(), vrs.as_ptr(), values.as_mut_ptr());
        let (status, name) = match self.step {
            // SAFETY: both slices have vrs.len() elements.
            StepCalls::Fmi2 { get_real, .. } => (unsafe { get_real(self.component, vr, n, v) }, "fmi2GetReal"),
            // SAFETY: as above.
            StepCalls::Fmi3 { get_float64, .. } => {
                (ffi::Status(unsafe { get_float64(self.component, vr, n, v, n) }.0), "fmi3GetFloat64")
            }
        };
        self.check(name, status)
    }

    /// Sets Integer (FMI 3.0: Int32) variables.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let _busy = self.recorder.busy(Call::SetInteger, self.time);
        let (n, vr, v) = (vrs.len(), vrs.as_ptr(), values.as_ptr());
        let status = match &self.loaded.api {
            // SAFETY: both slices have vrs.len() elements.
            Api::Fmi2(f) => unsafe { (f.set_integer)(self.component, vr, n, v) },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe { ffi::Status((f.set_int32)(self.component, vr, n, v, n).0) },
        };
        self.check(self.name("fmi2SetInteger", "fmi3SetInt32"), status)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let _busy = self.recorder.busy(Call::SetBoolean, self.time);
        let n = vrs.len();
        let status = match &self.loaded.api {
            Api::Fmi2(f) => {
                let values: Vec<ffi::Boolean> =
                    values.iter().map(|&b| if b { ffi::FMI2_TRUE } else { ffi::FMI2_FALSE }).collect();
                // SAFETY: both slices have vrs.len() elements.
                unsafe { (f.set_boolean)(self.component, vrs.as_ptr(), n, values.as_ptr()) }
            }
            Api::Fmi3(f) => {
                let values: Vec<u8> = values.iter().map(|&b| b as u8).collect();
                // SAFETY: as above; fmi3Boolean is one byte.
                unsafe { ffi::Status((f.set_boolean)(self.component, vrs.as_ptr(), n, values.as_ptr(), n).0) }
            }
        };
        self.check(self.name("fmi2SetBoolean", "fmi3SetBoolean"), status)
    }

    /// The first-order hold: the slope of each real input over the coming step. FMI 2.0:
    /// fmi2SetRealInputDerivatives (order 1) on `vrs`; FMI 3.0: fmi3SetFloat64 on the inputs'
    /// slope variables `slope_vrs` (the description's `derivative` inputs).
    #[inline(always)]
    pub fn set_input_slopes(&mut self, vrs: &[u32], slope_vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<()> {
        assert!(vrs.len() == values.len() && vrs.len() == orders.len());
        match self.step {
            StepCalls::Fmi3 { .. } => {
                assert_eq!(slope_vrs.len(), values.len());
                self.set_real(slope_vrs, values)
            }
            StepCalls::Fmi2 { set_slopes, .. } => {
                let _busy = self.recorder.busy(Call::SetRealInputDerivatives, self.time);
                // SAFETY: all slices have vrs.len() elements.
                let status =
                    unsafe { set_slopes(self.component, vrs.as_ptr(), vrs.len(), orders.as_ptr(), values.as_ptr()) };
                self.check("fmi2SetRealInputDerivatives", status)
            }
        }
    }

    /// One communication step from `t` to `t + h`. An FMI 3.0 step must reach `t + h`: the
    /// runner asks for no early return and has no event mode, so a step that ends early, asks
    /// for event handling or to terminate is an error.
    #[inline(always)]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.time = t;
        let busy = self.recorder.busy(Call::DoStep, t);
        match self.step {
            StepCalls::Fmi2 { do_step, .. } => {
                // SAFETY: valid instance.
                let status = unsafe { do_step(self.component, t, h, ffi::FMI2_TRUE) };
                drop(busy);
                self.check("fmi2DoStep", status)?;
            }
            StepCalls::Fmi3 { do_step, .. } => {
                let mut flags = [FMI3_FALSE; 3];
                let mut last = f64::NAN;
                let [event, terminate, early] = &mut flags;
                // SAFETY: valid instance; four writable output arguments.
                let status = unsafe { do_step(self.component, t, h, FMI3_TRUE, event, terminate, early, &mut last) };
                drop(busy);
                self.check("fmi3DoStep", ffi::Status(status.0))?;
                if flags != [FMI3_FALSE; 3] {
                    return Err(self.do_step_flags(flags, t + h, last));
                }
            }
        }
        self.time = t + h;
        Ok(())
    }

    #[cold]
    fn do_step_flags(&self, [event, terminate, early]: [u8; 3], end: f64, last: f64) -> Error {
        let what = if terminate != FMI3_FALSE {
            "asked to terminate the simulation (terminateSimulation = true)".to_owned()
        } else if event != FMI3_FALSE {
            "asked for event handling (eventHandlingNeeded = true), but the FMU was instantiated without event mode"
                .to_owned()
        } else if early != FMI3_FALSE {
            format!("returned early at t = {last} s instead of {end} s, though early return was not allowed")
        } else {
            unreachable!("called only with a flag set")
        };
        self.error("fmi3DoStep", what)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.initialized && !self.fatal {
            let _busy = self.recorder.busy(Call::Terminate, self.time);
            // the status no longer matters
            self.raw_terminate();
        }
        let _busy = self.recorder.busy(Call::FreeInstance, self.time);
        match &self.loaded.api {
            // SAFETY: the component came from the instantiate call and is freed exactly once.
            Api::Fmi2(f) => unsafe { (f.free_instance)(self.component) },
            // SAFETY: as above.
            Api::Fmi3(f) => unsafe { (f.free_instance)(self.component) },
        }
    }
}

/// The FMU's messages since the last call, as a suffix for an error or warning.
fn log_text(sink: &LogSink) -> String {
    let mut messages = sink.drain();
    // quote what went wrong; routine fmi2OK messages only if there is nothing else
    if messages.iter().any(|m| m.status != ffi::OK) {
        messages.retain(|m| m.status != ffi::OK);
    }
    if messages.is_empty() {
        return String::new();
    }
    let lines: Vec<String> =
        messages.iter().map(|m| format!("[{} {}] {}", sink.status_name(m.status), m.category, m.text)).collect();
    format!("; FMU log: {}", lines.join(" | "))
}
