//! The isolated FMU host: the runner binary itself (`runner fmu-host`, hidden) loads the FMU
//! in a child process and runs the simulation loop there, one whole record per request. A
//! crash, abort or exit of the FMU ends the child, not the runner, and becomes
//! [`Error::FmuCrashed`](crate::Error::FmuCrashed); a call that does not return within the
//! watchdog time ends it as [`Error::FmuHung`](crate::Error::FmuHung).
//!
//! Finding the host program: the `runner` binary registers itself
//! ([`set_host_program`]); any other program using the library (its tests, an embedding
//! application) registers a runner binary the same way (integration tests:
//! `env!("CARGO_BIN_EXE_runner")`) or sets `RUNNER_FMU_HOST`. Without either, a rig that asks
//! for `isolation: process` is an error, and a rig that leaves it at the default runs
//! in-process with a warning.

mod child;
mod protocol;
mod proxy;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

pub use child::serve;
pub use proxy::HostProxy;

/// The environment variable naming the host program (a runner binary).
pub const HOST_ENV: &str = "RUNNER_FMU_HOST";
/// The hidden subcommand the host program is started with.
pub const HOST_SUBCOMMAND: &str = "fmu-host";
/// Seconds one FMI call may take before the watchdog ends the host (rig key `watchdog`).
pub const DEFAULT_WATCHDOG_S: f64 = 10.0;

static PROGRAM: OnceLock<PathBuf> = OnceLock::new();

/// Makes `path` (a runner binary) the host program for this process. The first call wins.
pub fn set_host_program(path: impl AsRef<Path>) {
    let _ = PROGRAM.set(path.as_ref().to_owned());
}

/// The host program: the registered one, else `$RUNNER_FMU_HOST`.
pub fn host_program() -> Option<PathBuf> {
    PROGRAM.get().cloned().or_else(|| std::env::var_os(HOST_ENV).filter(|v| !v.is_empty()).map(PathBuf::from))
}
