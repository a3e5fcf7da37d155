//! The study's one error type, and the runner's: every error of the rig and the numerics comes
//! out as one of its variants, with the same message. Messages name the file, channel, FMU
//! function or line involved.

use std::path::PathBuf;

use runner_core::error::SystemFailure;
use runner_rig::error::location;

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

    /// A caller passed an argument the operation cannot accept.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),

    /// A numerical procedure failed (singular fit, non-finite result, ...).
    #[error("numerical failure: {0}")]
    Numeric(String),

    /// A data file (RPC III, ...) is malformed; the message names the header key or byte offset.
    #[error("{path}: {message}")]
    FileFormat { path: PathBuf, message: String },

    /// SIGINT or SIGTERM asked a stoppable section to stop (`runner_core::stop`): the work in hand
    /// was given up; what was recorded before it stays.
    #[error("interrupted by {0}")]
    Interrupted(runner_core::stop::Signal),

    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    /// A failure of a system neither the rig nor the study made, come back through the numerics.
    #[error(transparent)]
    System(SystemFailure),
}

impl Error {
    pub fn invalid(msg: impl Into<String>) -> Error {
        Error::InvalidArgument(msg.into())
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Error {
        Error::Io { path: path.into(), source }
    }
}

impl From<runner_rig::Error> for Error {
    fn from(e: runner_rig::Error) -> Error {
        use runner_rig::Error as Rig;
        match e {
            Rig::Fmu { fmu, function, time, message } => Error::Fmu { fmu, function, time, message },
            Rig::FmuCrashed { fmu, function, time, how } => Error::FmuCrashed { fmu, function, time, how },
            Rig::FmuHung { fmu, function, time, seconds } => Error::FmuHung { fmu, function, time, seconds },
            Rig::Import { path, message } => Error::Import { path, message },
            Rig::Config { path, line, column, message } => Error::Config { path, line, column, message },
            Rig::InvalidArgument(m) => Error::InvalidArgument(m),
            Rig::Numeric(m) => Error::Numeric(m),
            Rig::Interrupted(s) => Error::Interrupted(s),
            Rig::Io { path, source } => Error::Io { path, source },
            Rig::System(f) => Error::from(runner_core::Error::System(f)),
        }
    }
}

/// The numerics' errors in the study's terms; a study's or rig's error that went through them
/// (from an observer or a system) comes back whole.
impl From<runner_core::Error> for Error {
    fn from(e: runner_core::Error) -> Error {
        match e {
            runner_core::Error::InvalidArgument(m) => Error::InvalidArgument(m),
            runner_core::Error::Numeric(m) => Error::Numeric(m),
            runner_core::Error::Interrupted(s) => Error::Interrupted(s),
            runner_core::Error::System(f) => match f.source.downcast::<Error>() {
                Ok(e) => *e,
                Err(source) => match source.downcast::<runner_rig::Error>() {
                    Ok(e) => Error::from(*e),
                    Err(source) => Error::System(SystemFailure { run_failed: f.run_failed, source }),
                },
            },
        }
    }
}

/// A study error as the numerics carry it (from an observer, or a system the study wraps):
/// refusals, numerical failures and stops keep their kind; the rest travels whole.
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
