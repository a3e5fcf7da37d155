//! The study's one error type, and the runner's. The numerics' and the rig's errors come out as
//! its variants with the same messages: the kinds every layer shares (bad input, numerical
//! failure, a stop, I/O) as the study's own, the FMU's failures as [`Error::Rig`]. Messages name
//! the file, channel, FMU function or line involved.

use std::path::PathBuf;

use runner_core::error::SystemFailure;
use runner_rig::error::location;

/// A rig error that only the rig has: an FMU that failed, crashed, hung or cannot be imported
/// ([`runner_rig::Error`]'s `Fmu`, `FmuCrashed`, `FmuHung` and `Import`).
pub type RigFailure = runner_rig::Error;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The FMU failed, crashed its host, hung past the watchdog, or cannot be imported: the
    /// rig's own error, whole.
    #[error(transparent)]
    Rig(RigFailure),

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
            Rig::Config { path, line, column, message } => Error::Config { path, line, column, message },
            Rig::InvalidArgument(m) => Error::InvalidArgument(m),
            Rig::Numeric(m) => Error::Numeric(m),
            Rig::Interrupted(s) => Error::Interrupted(s),
            Rig::Io { path, source } => Error::Io { path, source },
            Rig::System(f) => Error::from(runner_core::Error::System(f)),
            e @ (Rig::Fmu { .. } | Rig::FmuCrashed { .. } | Rig::FmuHung { .. } | Rig::Import { .. }) => Error::Rig(e),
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
            Error::Rig(e) => e.into(),
            e => runner_core::Error::System(SystemFailure { run_failed: false, source: Box::new(e) }),
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
