//! The rig's one error type. Messages name the file, channel, FMU function or line involved.

use std::path::PathBuf;

use runner_core::error::SystemFailure;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An FMI call failed, or the FMU produced a non-finite output.
    #[error("FMU '{fmu}': {function} failed at t = {time} s: {message}")]
    Fmu { fmu: String, function: String, time: f64, message: String },

    /// The isolated FMU host process died while it ran the FMU: a signal (segmentation fault,
    /// bus error, abort) or an exit. The runner itself carries on; run records stay intact.
    #[error(
        "FMU '{fmu}' crashed in {function} at t = {time} s: the host process {how}; the runner survived \
         (isolation: process) and the records written so far are intact"
    )]
    FmuCrashed { fmu: String, function: String, time: f64, how: String },

    /// An FMI call did not return within the watchdog time, so the host process was killed.
    #[error(
        "FMU '{fmu}' hung in {function} at t = {time} s: no return within the {seconds} s watchdog \
         (rig key `watchdog`), so its host process was killed"
    )]
    FmuHung { fmu: String, function: String, time: f64, seconds: f64 },

    /// The FMU archive or its model description cannot be used.
    #[error("FMU '{path}': {message}")]
    Import { path: PathBuf, message: String },

    /// A configuration file is invalid; line and column are 1-based where known.
    #[error("{path}{}: {message}", location(*.line, *.column))]
    Config { path: PathBuf, line: Option<usize>, column: Option<usize>, message: String },

    /// A caller passed an argument the operation cannot accept; for a run, a drive the rig
    /// refuses.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),

    /// A numerical procedure failed, or the numerics failed on the rig's behalf.
    #[error("numerical failure: {0}")]
    Numeric(String),

    /// SIGINT or SIGTERM asked a stoppable section to stop (`runner_core::stop`).
    #[error("interrupted by {0}")]
    Interrupted(runner_core::stop::Signal),

    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    /// A failure of a system other than this crate's, come back through the numerics.
    #[error(transparent)]
    System(SystemFailure),
}

/// `:line:column` of a configuration error, as far as it is known.
pub fn location(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(":{l}:{c}"),
        (Some(l), None) => format!(":{l}"),
        _ => String::new(),
    }
}

impl Error {
    pub fn invalid(msg: impl Into<String>) -> Error {
        Error::InvalidArgument(msg.into())
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Error {
        Error::Io { path: path.into(), source }
    }
}

/// The numerics' errors in the rig's terms; a rig error that went through them comes back whole.
impl From<runner_core::Error> for Error {
    fn from(e: runner_core::Error) -> Error {
        match e {
            runner_core::Error::InvalidArgument(m) => Error::InvalidArgument(m),
            runner_core::Error::Numeric(m) => Error::Numeric(m),
            runner_core::Error::Interrupted(s) => Error::Interrupted(s),
            runner_core::Error::System(f) => match f.source.downcast::<Error>() {
                Ok(e) => *e,
                Err(source) => Error::System(SystemFailure { run_failed: f.run_failed, source }),
            },
        }
    }
}

/// A rig error as the numerics carry it: refusals, numerical failures and stops keep their
/// kind (the iteration acts on them); the rig's own failures travel whole.
impl From<Error> for runner_core::Error {
    fn from(e: Error) -> runner_core::Error {
        match e {
            Error::InvalidArgument(m) => runner_core::Error::InvalidArgument(m),
            Error::Numeric(m) => runner_core::Error::Numeric(m),
            Error::Interrupted(s) => runner_core::Error::Interrupted(s),
            Error::System(f) => runner_core::Error::System(f),
            e => {
                let run_failed = matches!(e, Error::Fmu { .. });
                runner_core::Error::System(SystemFailure { run_failed, source: Box::new(e) })
            }
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
