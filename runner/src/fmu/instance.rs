//! A safe co-simulation instance: every call's status is checked and turned into
//! [`Error::Fmu`] naming the FMU, the function, the simulation time and what the FMU logged.

use std::ffi::CString;
use std::sync::Arc;

use super::callbacks::{LogSink, LogVerbosity, callbacks, log_verbosity, status_name};
use super::ffi;
use super::import::Loaded;
use super::inflight::{self, Call};
use crate::error::{Error, Result};

pub struct Instance {
    loaded: Arc<Loaded>,
    component: ffi::Component,
    fmu: String,
    time: f64,
    /// Between fmi2ExitInitializationMode and fmi2Terminate/fmi2Reset: terminate before freeing.
    initialized: bool,
    /// After fmi2Fatal only fmi2FreeInstance is allowed: the instance must be replaced.
    fatal: bool,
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
        let fail = |message: String| Error::Fmu {
            fmu: fmu.to_owned(),
            function: "fmi2Instantiate".into(),
            time: 0.0,
            message,
        };
        let c = |s: &str| CString::new(s).map_err(|_| fail(format!("string {s:?} contains a NUL byte")));
        let (name, guid_c, uri) = (c(instance_name)?, c(guid)?, c(&loaded.resource_uri)?);
        let sink = Box::new(LogSink::new(fmu, echo_log));
        let cb = Box::new(callbacks(&sink));
        let busy = inflight::busy(Call::Instantiate, 0.0);
        // SAFETY: all strings are NUL-terminated and live across the call; the callbacks and
        // the sink are boxed and outlive the instance.
        let component = unsafe {
            (loaded.functions.instantiate)(
                name.as_ptr(),
                ffi::CO_SIMULATION,
                guid_c.as_ptr(),
                uri.as_ptr(),
                &*cb,
                ffi::FMI2_FALSE,
                if log_verbosity() >= LogVerbosity::Debug { ffi::FMI2_TRUE } else { ffi::FMI2_FALSE },
            )
        };
        drop(busy);
        if component.is_null() {
            return Err(fail(format!("returned NULL (GUID {guid}){}", log_text(&sink))));
        }
        Ok(Instance {
            loaded,
            component,
            fmu: fmu.to_owned(),
            time: 0.0,
            initialized: false,
            fatal: false,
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
    #[inline]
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
                        "warning: FMU '{}': {function} returned fmi2Warning at t = {} s{log}",
                        self.fmu, self.time
                    );
                }
                Ok(())
            }
            other => {
                if !(other == ffi::DISCARD || other == ffi::ERROR) {
                    self.fatal = true;
                }
                Err(self.error(function, format!("returned {}{}", status_name(other), log_text(&self.sink))))
            }
        }
    }

    pub fn error(&self, function: &str, message: String) -> Error {
        Error::Fmu { fmu: self.fmu.clone(), function: function.into(), time: self.time, message }
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64) -> Result<()> {
        self.time = start_time;
        let f = self.loaded.functions.setup_experiment;
        let (on, tol) = match tolerance {
            Some(t) => (ffi::FMI2_TRUE, t),
            None => (ffi::FMI2_FALSE, 0.0),
        };
        let busy = inflight::busy(Call::SetupExperiment, self.time);
        // SAFETY: valid instance; plain values.
        let status = unsafe { f(self.component, on, tol, start_time, ffi::FMI2_FALSE, 0.0) };
        drop(busy);
        self.check("fmi2SetupExperiment", status)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        let busy = inflight::busy(Call::EnterInitializationMode, self.time);
        // SAFETY: valid instance.
        let status = unsafe { (self.loaded.functions.enter_initialization_mode)(self.component) };
        drop(busy);
        self.check("fmi2EnterInitializationMode", status)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let busy = inflight::busy(Call::ExitInitializationMode, self.time);
        // SAFETY: valid instance.
        let status = unsafe { (self.loaded.functions.exit_initialization_mode)(self.component) };
        drop(busy);
        self.check("fmi2ExitInitializationMode", status)?;
        self.initialized = true;
        Ok(())
    }

    /// Back to the instantiated state with start values, without unloading anything.
    pub fn reset(&mut self) -> Result<()> {
        let busy = inflight::busy(Call::Reset, self.time);
        // SAFETY: valid instance.
        let status = unsafe { (self.loaded.functions.reset)(self.component) };
        drop(busy);
        self.time = 0.0;
        self.initialized = false;
        self.check("fmi2Reset", status)
    }

    pub fn terminate(&mut self) -> Result<()> {
        let busy = inflight::busy(Call::Terminate, self.time);
        // SAFETY: valid instance.
        let status = unsafe { (self.loaded.functions.terminate)(self.component) };
        drop(busy);
        self.initialized = false;
        self.check("fmi2Terminate", status)
    }

    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let _busy = inflight::busy(Call::SetReal, self.time);
        // SAFETY: both slices have vrs.len() elements.
        let status =
            unsafe { (self.loaded.functions.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetReal", status)
    }

    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let _busy = inflight::busy(Call::GetReal, self.time);
        // SAFETY: both slices have vrs.len() elements.
        let status =
            unsafe { (self.loaded.functions.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check("fmi2GetReal", status)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let _busy = inflight::busy(Call::SetInteger, self.time);
        // SAFETY: both slices have vrs.len() elements.
        let status =
            unsafe { (self.loaded.functions.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetInteger", status)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        assert_eq!(vrs.len(), values.len());
        let values: Vec<ffi::Boolean> =
            values.iter().map(|&b| if b { ffi::FMI2_TRUE } else { ffi::FMI2_FALSE }).collect();
        let _busy = inflight::busy(Call::SetBoolean, self.time);
        // SAFETY: both slices have vrs.len() elements.
        let status =
            unsafe { (self.loaded.functions.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetBoolean", status)
    }

    /// Sets the derivative of the given `order` of each real input (first-order hold uses 1).
    #[inline]
    pub fn set_real_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<()> {
        assert!(vrs.len() == values.len() && vrs.len() == orders.len());
        let _busy = inflight::busy(Call::SetRealInputDerivatives, self.time);
        // SAFETY: all slices have vrs.len() elements.
        let status = unsafe {
            (self.loaded.functions.set_real_input_derivatives)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        };
        self.check("fmi2SetRealInputDerivatives", status)
    }

    /// One communication step from `t` to `t + h`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.time = t;
        let busy = inflight::busy(Call::DoStep, t);
        // SAFETY: valid instance.
        let status = unsafe { (self.loaded.functions.do_step)(self.component, t, h, ffi::FMI2_TRUE) };
        drop(busy);
        self.check("fmi2DoStep", status)?;
        self.time = t + h;
        Ok(())
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.initialized && !self.fatal {
            let _busy = inflight::busy(Call::Terminate, self.time);
            // SAFETY: valid instance; the status no longer matters.
            unsafe { (self.loaded.functions.terminate)(self.component) };
        }
        let _busy = inflight::busy(Call::FreeInstance, self.time);
        // SAFETY: the component came from fmi2Instantiate and is freed exactly once.
        unsafe { (self.loaded.functions.free_instance)(self.component) };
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
        messages.iter().map(|m| format!("[{} {}] {}", status_name(m.status), m.category, m.text)).collect();
    format!("; FMU log: {}", lines.join(" | "))
}
