//! The numerics' one error type. A rig's own failures reach the iteration through
//! [`System::run`](crate::system::System::run) as [`Error::System`], whole, so the layer that
//! knows the rig can tell them apart again.

use std::fmt;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A caller passed an argument the operation cannot accept (for a rig's run: a drive it
    /// refuses, its limits cannot be met).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),

    /// A numerical procedure failed (singular fit, non-finite result, ...).
    #[error("numerical failure: {0}")]
    Numeric(String),

    /// SIGINT or SIGTERM asked a stoppable section to stop (`crate::stop`): the work in hand
    /// was given up; what was recorded before it stays.
    #[error("interrupted by {0}")]
    Interrupted(crate::stop::Signal),

    /// The system failed in a way of its own (an FMI call failed, its host crashed or hung).
    #[error(transparent)]
    System(SystemFailure),
}

/// A system's own error, carried through the numerics unchanged.
#[derive(Debug)]
pub struct SystemFailure {
    /// Whether the failure ends only the run in flight (an FMI call failed), so an iteration
    /// that has a best drive ends with it; otherwise it ends the study (a crash, a hang).
    pub run_failed: bool,
    pub source: Box<dyn std::error::Error + Send + Sync + 'static>,
}

impl fmt::Display for SystemFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.source.fmt(f)
    }
}

impl std::error::Error for SystemFailure {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.source.source()
    }
}

impl Error {
    pub fn invalid(msg: impl Into<String>) -> Error {
        Error::InvalidArgument(msg.into())
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
