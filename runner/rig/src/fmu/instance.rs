//! A safe co-simulation instance of an FMI 2.0 or 3.0 FMU: every call's status is checked and
//! turned into [`Error::Fmu`] naming the FMU, the function, the simulation time and what the FMU
//! logged. The instance is the same for both versions; how each call is made in a version is
//! [`CoSimulation`], implemented by the bound functions of FMI 2.0 (`binding`) and 3.0
//! (`binding3`).

use std::ffi::{CStr, CString};
use std::sync::Arc;

use super::binding::Functions;
use super::binding3::Functions3;
use super::callbacks::{LogSink, LogVerbosity, callbacks, log_verbosity};
use super::ffi;
use super::import::Loaded;
use super::inflight::{Call, Recorder};
use crate::error::{Error, Result};

/// What fmi2Instantiate and fmi3InstantiateCoSimulation are given. FMI 2.0 takes the callback
/// struct, FMI 3.0 the log sink as the environment of its own logger.
pub(super) struct Instantiation<'a> {
    pub name: &'a CStr,
    /// The GUID (2.0) or instantiation token (3.0).
    pub token: &'a CStr,
    pub resources: &'a CStr,
    pub callbacks: &'a ffi::CallbackFunctions,
    pub sink: &'a LogSink,
    /// loggingOn.
    pub debug: bool,
}

/// The first-order hold of the coming step: the slope of each real input.
pub(super) struct Slopes<'a> {
    pub inputs: &'a [u32],
    /// FMI 3.0: the inputs' slope variables (the description's `derivative` inputs).
    pub slope_inputs: &'a [u32],
    /// FMI 2.0: the derivative order of each, 1.
    pub orders: &'a [i32],
    pub values: &'a [f64],
}

/// The calls an instance makes, in one FMI version's terms, returning the status (both
/// versions number them alike).
///
/// # Safety
/// Every method that takes a component must be given one that this library's `instantiate`
/// returned and that is not freed yet; `vrs` and `values` have the same length.
pub(super) trait CoSimulation: Send + Sync {
    /// # Safety
    /// The strings are NUL-terminated; the callbacks and the sink outlive the instance.
    unsafe fn instantiate(&self, args: &Instantiation) -> ffi::Component;
    /// `None`: the version has no such call (FMI 3.0 takes the experiment at initialisation).
    unsafe fn setup_experiment(&self, c: ffi::Component, tolerance: Option<f64>, start: f64) -> Option<ffi::Status>;
    unsafe fn enter_initialization_mode(&self, c: ffi::Component, tolerance: Option<f64>, start: f64) -> ffi::Status;
    unsafe fn exit_initialization_mode(&self, c: ffi::Component) -> ffi::Status;
    unsafe fn reset(&self, c: ffi::Component) -> ffi::Status;
    unsafe fn terminate(&self, c: ffi::Component) -> ffi::Status;
    unsafe fn free_instance(&self, c: ffi::Component);
    /// Real (FMI 3.0: Float64) variables.
    unsafe fn set_real(&self, c: ffi::Component, vrs: &[u32], values: &[f64]) -> ffi::Status;
    unsafe fn get_real(&self, c: ffi::Component, vrs: &[u32], values: &mut [f64]) -> ffi::Status;
    /// Integer (FMI 3.0: Int32) variables.
    unsafe fn set_integer(&self, c: ffi::Component, vrs: &[u32], values: &[i32]) -> ffi::Status;
    unsafe fn set_boolean(&self, c: ffi::Component, vrs: &[u32], values: &[bool]) -> ffi::Status;
    unsafe fn set_input_slopes(&self, c: ffi::Component, slopes: &Slopes) -> ffi::Status;
    /// One communication step from `t` to `t + h`, and why it did not reach `t + h` if the
    /// status says fine but the step did not complete.
    unsafe fn do_step(&self, c: ffi::Component, t: f64, h: f64) -> (ffi::Status, Option<String>);
}

/// The bound functions of an FMU's FMI version. An enum rather than a trait object: each call
/// is a predictable branch the compiler inlines through: 1569 instructions per step against 1610
/// through a `Box<dyn CoSimulation>` (callgrind on `runner/rig/examples/step_count.rs`).
pub(super) enum Api {
    Fmi2(Functions),
    Fmi3(Functions3),
}

impl CoSimulation for Api {
    #[inline]
    unsafe fn instantiate(&self, args: &Instantiation) -> ffi::Component {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.instantiate(args) },
            Api::Fmi3(f) => unsafe { f.instantiate(args) },
        }
    }
    #[inline]
    unsafe fn setup_experiment(&self, c: ffi::Component, tolerance: Option<f64>, start: f64) -> Option<ffi::Status> {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.setup_experiment(c, tolerance, start) },
            Api::Fmi3(f) => unsafe { f.setup_experiment(c, tolerance, start) },
        }
    }
    #[inline]
    unsafe fn enter_initialization_mode(&self, c: ffi::Component, tolerance: Option<f64>, start: f64) -> ffi::Status {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.enter_initialization_mode(c, tolerance, start) },
            Api::Fmi3(f) => unsafe { f.enter_initialization_mode(c, tolerance, start) },
        }
    }
    #[inline]
    unsafe fn exit_initialization_mode(&self, c: ffi::Component) -> ffi::Status {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.exit_initialization_mode(c) },
            Api::Fmi3(f) => unsafe { f.exit_initialization_mode(c) },
        }
    }
    #[inline]
    unsafe fn reset(&self, c: ffi::Component) -> ffi::Status {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.reset(c) },
            Api::Fmi3(f) => unsafe { f.reset(c) },
        }
    }
    #[inline]
    unsafe fn terminate(&self, c: ffi::Component) -> ffi::Status {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.terminate(c) },
            Api::Fmi3(f) => unsafe { f.terminate(c) },
        }
    }
    #[inline]
    unsafe fn free_instance(&self, c: ffi::Component) {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.free_instance(c) },
            Api::Fmi3(f) => unsafe { f.free_instance(c) },
        }
    }
    #[inline]
    unsafe fn set_real(&self, c: ffi::Component, vrs: &[u32], values: &[f64]) -> ffi::Status {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.set_real(c, vrs, values) },
            Api::Fmi3(f) => unsafe { f.set_real(c, vrs, values) },
        }
    }
    #[inline]
    unsafe fn get_real(&self, c: ffi::Component, vrs: &[u32], values: &mut [f64]) -> ffi::Status {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.get_real(c, vrs, values) },
            Api::Fmi3(f) => unsafe { f.get_real(c, vrs, values) },
        }
    }
    #[inline]
    unsafe fn set_integer(&self, c: ffi::Component, vrs: &[u32], values: &[i32]) -> ffi::Status {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.set_integer(c, vrs, values) },
            Api::Fmi3(f) => unsafe { f.set_integer(c, vrs, values) },
        }
    }
    #[inline]
    unsafe fn set_boolean(&self, c: ffi::Component, vrs: &[u32], values: &[bool]) -> ffi::Status {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.set_boolean(c, vrs, values) },
            Api::Fmi3(f) => unsafe { f.set_boolean(c, vrs, values) },
        }
    }
    #[inline]
    unsafe fn set_input_slopes(&self, c: ffi::Component, slopes: &Slopes) -> ffi::Status {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.set_input_slopes(c, slopes) },
            Api::Fmi3(f) => unsafe { f.set_input_slopes(c, slopes) },
        }
    }
    #[inline]
    unsafe fn do_step(&self, c: ffi::Component, t: f64, h: f64) -> (ffi::Status, Option<String>) {
        // SAFETY: the caller keeps `CoSimulation`'s contract, which both versions share.
        match self {
            Api::Fmi2(f) => unsafe { f.do_step(c, t, h) },
            Api::Fmi3(f) => unsafe { f.do_step(c, t, h) },
        }
    }
}

pub struct Instance {
    /// Keeps the library loaded: `component` belongs to it.
    loaded: Arc<Loaded>,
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

// SAFETY: FMI 2.0 and 3.0 allow an instance to be used from any thread as long as calls are not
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
        let function = Call::Instantiate.name_for(loaded.fmi3);
        let fail = |message: String| Error::Fmu { fmu: fmu.to_owned(), function: function.into(), time: 0.0, message };
        let c = |s: &str| CString::new(s).map_err(|_| fail(format!("string {s:?} contains a NUL byte")));
        let (name, token, resources) = (c(instance_name)?, c(guid)?, c(&loaded.resource_uri)?);
        let sink = Box::new(LogSink::new(fmu, echo_log, loaded.fmi3));
        let cb = Box::new(callbacks(&sink));
        let debug = log_verbosity() >= LogVerbosity::Debug;
        let args =
            Instantiation { name: &name, token: &token, resources: &resources, callbacks: &cb, sink: &sink, debug };
        let recorder = Recorder::current();
        let busy = recorder.busy(Call::Instantiate, 0.0);
        // SAFETY: the strings live across the call; the callbacks and the sink are boxed and
        // outlive the instance.
        let component = unsafe { loaded.api.instantiate(&args) };
        drop(busy);
        if component.is_null() {
            let token = if loaded.fmi3 { "instantiation token" } else { "GUID" };
            return Err(fail(format!("returned NULL ({token} {guid}){}", log_text(&sink))));
        }
        Ok(Instance {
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

    /// The function's name in this FMU's version: `fmi2SetReal` or `fmi3SetFloat64`.
    #[inline]
    fn name(&self, call: Call) -> &'static str {
        call.name_for(self.loaded.fmi3)
    }

    /// Makes one call into the FMU, marked as `call` while it runs (for the parent of an
    /// isolated host), and checks its status.
    #[inline(always)]
    fn call(&mut self, call: Call, make: impl FnOnce(&Api, ffi::Component) -> ffi::Status) -> Result<()> {
        let busy = self.recorder.busy(call, self.time);
        let status = make(&self.loaded.api, self.component);
        drop(busy);
        self.check(call, status)
    }

    /// Turns a call's status into a result, quoting what the FMU logged during the call.
    #[inline(always)]
    fn check(&mut self, call: Call, status: ffi::Status) -> Result<()> {
        // The per-step path: fmi2OK costs a compare and the end-of-call mark, nothing else.
        if status == ffi::OK {
            self.sink.end_call();
            return Ok(());
        }
        let result = self.check_status(self.name(call), status);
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

    /// The name of the function that reads Real variables, for messages about their values.
    pub fn get_real_function(&self) -> &'static str {
        self.name(Call::GetReal)
    }

    /// FMI 2.0: fmi2SetupExperiment. FMI 3.0 has no such call: the values are passed on at
    /// fmi3EnterInitializationMode.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64) -> Result<()> {
        self.time = start_time;
        self.experiment = (tolerance, start_time);
        let busy = self.recorder.busy(Call::SetupExperiment, self.time);
        // SAFETY: a valid instance; plain values.
        let status = unsafe { self.loaded.api.setup_experiment(self.component, tolerance, start_time) };
        drop(busy);
        status.map_or(Ok(()), |status| self.check(Call::SetupExperiment, status))
    }

    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        let (tolerance, start) = self.experiment;
        // SAFETY: a valid instance; plain values.
        self.call(Call::EnterInitializationMode, |api, c| unsafe { api.enter_initialization_mode(c, tolerance, start) })
    }

    /// Leaves initialisation; an FMI 3.0 FMU without event mode is then in Step Mode.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: a valid instance.
        self.call(Call::ExitInitializationMode, |api, c| unsafe { api.exit_initialization_mode(c) })?;
        self.initialized = true;
        Ok(())
    }

    /// Back to the instantiated state with start values, without unloading anything.
    pub fn reset(&mut self) -> Result<()> {
        let busy = self.recorder.busy(Call::Reset, self.time);
        // SAFETY: a valid instance.
        let status = unsafe { self.loaded.api.reset(self.component) };
        drop(busy);
        self.time = 0.0;
        self.initialized = false;
        self.check(Call::Reset, status)
    }

    pub fn terminate(&mut self) -> Result<()> {
        self.initialized = false;
        // SAFETY: a valid instance.
        self.call(Call::Terminate, |api, c| unsafe { api.terminate(c) })
    }

    /// Sets Real (FMI 3.0: Float64) variables.
    #[inline(always)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: a valid instance; both slices have vrs.len() elements.
        self.call(Call::SetReal, |api, c| unsafe { api.set_real(c, vrs, values) })
    }

    /// Reads Real (FMI 3.0: Float64) variables.
    #[inline(always)]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: as above.
        self.call(Call::GetReal, |api, c| unsafe { api.get_real(c, vrs, values) })
    }

    /// Sets Integer (FMI 3.0: Int32) variables.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: as above.
        self.call(Call::SetInteger, |api, c| unsafe { api.set_integer(c, vrs, values) })
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: as above.
        self.call(Call::SetBoolean, |api, c| unsafe { api.set_boolean(c, vrs, values) })
    }

    /// The first-order hold: the slope of each real input over the coming step. FMI 2.0:
    /// fmi2SetRealInputDerivatives (order 1) on `vrs`; FMI 3.0: fmi3SetFloat64 on the inputs'
    /// slope variables `slope_vrs` (the description's `derivative` inputs).
    #[inline(always)]
    pub fn set_input_slopes(&mut self, vrs: &[u32], slope_vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<()> {
        assert!(vrs.len() == values.len() && vrs.len() == orders.len());
        let slopes = Slopes { inputs: vrs, slope_inputs: slope_vrs, orders, values };
        // SAFETY: a valid instance; all slices have vrs.len() elements.
        self.call(Call::SetRealInputDerivatives, |api, c| unsafe { api.set_input_slopes(c, &slopes) })
    }

    /// One communication step from `t` to `t + h`; an FMI 3.0 step that does not reach `t + h`
    /// (see `binding3`) is an error.
    #[inline(always)]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.time = t;
        let busy = self.recorder.busy(Call::DoStep, t);
        // SAFETY: a valid instance.
        let (status, incomplete) = unsafe { self.loaded.api.do_step(self.component, t, h) };
        drop(busy);
        self.check(Call::DoStep, status)?;
        if let Some(what) = incomplete {
            return Err(self.error(self.name(Call::DoStep), what));
        }
        self.time = t + h;
        Ok(())
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.initialized && !self.fatal {
            let _busy = self.recorder.busy(Call::Terminate, self.time);
            // SAFETY: a valid instance; the status no longer matters.
            unsafe { self.loaded.api.terminate(self.component) };
        }
        let _busy = self.recorder.busy(Call::FreeInstance, self.time);
        // SAFETY: the component came from the instantiate call and is freed exactly once.
        unsafe { self.loaded.api.free_instance(self.component) }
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
