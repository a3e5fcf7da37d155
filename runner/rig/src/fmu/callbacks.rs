//! The callbacks handed to `fmi2Instantiate`, owned by the runner.
//!
//! The `fmi` crate's logger reads `category` without a NULL check and panics on an unexpected
//! status; ours is a C shim (`logger.c`) that formats the printf-style message and calls
//! [`runner_fmu_log_message`], which tolerates NULL strings, any status, and never unwinds.

use std::collections::VecDeque;
use std::ffi::{CStr, c_char, c_int, c_void};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU8, AtomicU64, Ordering};

use super::ffi;

unsafe extern "C" {
    /// Defined in logger.c; variadic, so it can only be declared, not defined, in Rust.
    fn runner_fmu_logger(
        env: ffi::ComponentEnvironment,
        instance: ffi::Str,
        status: ffi::Status,
        category: ffi::Str,
        message: ffi::Str,
        ...
    );
    fn calloc(count: usize, size: usize) -> *mut c_void;
    fn free(ptr: *mut c_void);
}

/// How much of what FMUs log is printed to stderr, process-wide (the CLI's `-q` / `-v` / `-vv`).
/// Whatever is printed, a failed call's error still quotes the FMU's recent messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum LogVerbosity {
    /// Nothing is echoed.
    Quiet = 0,
    /// fmi2Warning and worse (the default).
    Warnings = 1,
    /// Every message, fmi2OK included.
    All = 2,
    /// Every message, and instances are created with loggingOn = true, so FMUs that trace
    /// their calls (category `logCalls`) do so.
    Debug = 3,
}

static VERBOSITY: AtomicU8 = AtomicU8::new(LogVerbosity::Warnings as u8);

/// Sets what FMU log messages are printed from now on, for every instance.
pub fn set_log_verbosity(verbosity: LogVerbosity) {
    VERBOSITY.store(verbosity as u8, Ordering::Relaxed);
}

pub fn log_verbosity() -> LogVerbosity {
    match VERBOSITY.load(Ordering::Relaxed) {
        0 => LogVerbosity::Quiet,
        1 => LogVerbosity::Warnings,
        2 => LogVerbosity::All,
        _ => LogVerbosity::Debug,
    }
}

/// How many recent messages an instance keeps to explain a failed call.
const RECENT: usize = 16;

/// One message logged by the FMU.
#[derive(Clone, Debug, PartialEq)]
pub struct LogMessage {
    pub status: ffi::Status,
    pub category: String,
    pub text: String,
}

/// Where one instance's log messages go: warnings and worse are printed to stderr, and the
/// recent ones are kept, stamped with the FMI call they arrived in, so that a failed call's
/// error quotes what the FMU said during that call and nothing older.
pub struct LogSink {
    fmu: String,
    echo: bool,
    /// Name statuses as FMI 3.0 does (`fmi3Warning`); the values are the same.
    fmi3: bool,
    /// How many FMI calls have returned; a message logged now belongs to call number `calls`.
    calls: AtomicU64,
    recent: Mutex<VecDeque<(u64, LogMessage)>>,
}

impl LogSink {
    pub fn new(fmu: &str, echo: bool, fmi3: bool) -> LogSink {
        LogSink {
            fmu: fmu.to_owned(),
            echo,
            fmi3,
            calls: AtomicU64::new(0),
            recent: Mutex::new(VecDeque::with_capacity(RECENT)),
        }
    }

    /// Marks the end of one FMI call: what is logged from now on belongs to the next.
    #[inline]
    pub fn end_call(&self) {
        // Only the instance's own thread advances the count (the logger callback reads it), so a
        // load and a store do what a read-modify-write would, without its locked instruction.
        self.calls.store(self.calls.load(Ordering::Relaxed).wrapping_add(1), Ordering::Relaxed);
    }

    fn push(&self, message: LogMessage) {
        let shown = match log_verbosity() {
            LogVerbosity::Quiet => false,
            LogVerbosity::Warnings => message.status != ffi::OK,
            LogVerbosity::All | LogVerbosity::Debug => true,
        };
        if self.echo && shown {
            eprintln!(
                "FMU '{}' {} [{}]: {}",
                self.fmu,
                self.status_name(message.status),
                message.category,
                message.text
            );
        }
        let call = self.calls.load(Ordering::Relaxed);
        let mut recent = self.recent.lock().unwrap_or_else(|p| p.into_inner());
        if recent.len() == RECENT {
            recent.pop_front();
        }
        recent.push_back((call, message));
    }

    /// The name of a status in this FMU's FMI version.
    pub fn status_name(&self, status: ffi::Status) -> String {
        if self.fmi3 { status_name3(status) } else { status_name(status) }
    }

    /// Whether messages of fmi2Warning and worse are printed as they arrive.
    pub fn echoes(&self) -> bool {
        self.echo && log_verbosity() >= LogVerbosity::Warnings
    }

    /// Takes the messages logged during the current call (since the last [`LogSink::end_call`]),
    /// dropping older ones, which belong to calls that succeeded.
    pub fn drain(&self) -> Vec<LogMessage> {
        let call = self.calls.load(Ordering::Relaxed);
        let mut recent = self.recent.lock().unwrap_or_else(|p| p.into_inner());
        recent.drain(..).filter(|(c, _)| *c == call).map(|(_, m)| m).collect()
    }
}

/// The name of an fmi2Status value, tolerating values outside the standard.
pub fn status_name(status: ffi::Status) -> String {
    status.name().map_or_else(|| format!("invalid status {}", status.0), str::to_owned)
}

/// The name of an fmi3Status value (the same numbers as FMI 2.0's), tolerating others.
pub fn status_name3(status: ffi::Status) -> String {
    fmi3_types::Fmi3Status(status.0).name().map_or_else(|| format!("invalid status {}", status.0), str::to_owned)
}

/// The callback struct for `sink`. Both must outlive the instance (the FMU may keep the pointers).
pub fn callbacks(sink: &LogSink) -> ffi::CallbackFunctions {
    ffi::CallbackFunctions {
        logger: Some(runner_fmu_logger),
        allocate_memory: Some(calloc),
        free_memory: Some(free),
        step_finished: None,
        component_environment: sink as *const LogSink as *mut c_void,
    }
}

/// Reads a C string that may be NULL or not UTF-8.
///
/// # Safety
/// `ptr` is NULL or points to a NUL-terminated string.
pub(super) unsafe fn text(ptr: *const c_char, missing: &str) -> String {
    if ptr.is_null() {
        missing.to_owned()
    } else {
        // SAFETY: non-NULL and NUL-terminated per the FMI contract.
        unsafe { CStr::from_ptr(ptr) }.to_string_lossy().into_owned()
    }
}

/// Called by the C shim with the formatted message.
///
/// # Safety
/// `env` is NULL or the `LogSink` passed as componentEnvironment; the strings are NULL or
/// NUL-terminated.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn runner_fmu_log_message(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: see the function contract.
        let (category, text, instance) = unsafe {
            (text(category, "(no category)"), text(message, "(no message)"), text(instance, "(no instance)"))
        };
        let status = ffi::Status(status);
        let message = LogMessage { status, category, text };
        if env.is_null() {
            eprintln!("FMU instance '{instance}' {} [{}]: {}", status_name(status), message.category, message.text);
        } else {
            // SAFETY: the runner passes its LogSink, which outlives the instance.
            unsafe { &*(env as *const LogSink) }.push(message);
        }
    });
}

/// FMI 3.0's `logMessage` callback (not variadic: the message comes formatted).
///
/// # Safety
/// As for [`runner_fmu_log_message`].
pub unsafe extern "C" fn log_message3(
    env: *mut c_void,
    status: fmi3_types::Fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the same contract; FMI 3.0 passes no instance name.
    unsafe { runner_fmu_log_message(env, std::ptr::null(), status.0, category, message) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CString;

    #[test]
    fn logger_formats_printf_arguments_and_tolerates_null_and_odd_status() {
        let sink = LogSink::new("test", false, false);
        let cb = callbacks(&sink);
        let log = cb.logger.unwrap();
        let fmt = CString::new("x = %d, y = %.2f, s = %s").unwrap();
        let s = CString::new("hello").unwrap();
        let cat = CString::new("logAll").unwrap();
        // SAFETY: valid strings and matching variadic arguments.
        unsafe {
            log(
                cb.component_environment,
                std::ptr::null(),
                ffi::WARNING,
                cat.as_ptr(),
                fmt.as_ptr(),
                7 as c_int,
                2.5f64,
                s.as_ptr(),
            );
            log(cb.component_environment, std::ptr::null(), ffi::Status(42), std::ptr::null(), std::ptr::null());
            let long = CString::new("%s").unwrap();
            let big = CString::new("z".repeat(5000)).unwrap();
            log(cb.component_environment, std::ptr::null(), ffi::ERROR, std::ptr::null(), long.as_ptr(), big.as_ptr());
        }
        let got = sink.drain();
        assert_eq!(
            got[0],
            LogMessage { status: ffi::WARNING, category: "logAll".into(), text: "x = 7, y = 2.50, s = hello".into() }
        );
        assert_eq!(
            got[1],
            LogMessage { status: ffi::Status(42), category: "(no category)".into(), text: "(no message)".into() }
        );
        assert_eq!(got[2].text.len(), 5000);
        assert_eq!(status_name(ffi::Status(42)), "invalid status 42");
        assert!(sink.drain().is_empty());
    }

    #[test]
    fn drain_keeps_only_the_current_call() {
        let sink = LogSink::new("test", false, false);
        let message = |text: &str| LogMessage { status: ffi::OK, category: "c".into(), text: text.into() };
        sink.push(message("instantiated"));
        sink.end_call();
        sink.push(message("during the failing call"));
        assert_eq!(sink.drain(), [message("during the failing call")]);
        sink.push(message("old"));
        sink.end_call();
        assert!(sink.drain().is_empty());
    }
}
