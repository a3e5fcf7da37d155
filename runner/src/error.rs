//! The runner's one error type. Messages name the file, channel, FMU function or line involved.

use std::path::PathBuf;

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

    /// SIGINT or SIGTERM asked a stoppable section to stop (`crate::stop`): the work in hand
    /// was given up; what was recorded before it stays.
    #[error("interrupted by {0}")]
    Interrupted(crate::stop::Signal),

    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

fn location(line: Option<usize>, column: Option<usize>) -> String {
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

pub type Result<T, E = Error> = std::result::Result<T, E>;
