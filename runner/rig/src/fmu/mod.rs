//! FMI 2.0 and FMI 3.0 co-simulation import: the only unsafe part of the runner. The version
//! is read from the archive's modelDescription.xml, never asked of the user.
//!
//! Safe against the hazards in DESIGN.md ("FMI facts worth knowing"): archive entries are
//! checked before extraction, all required functions (2.0: 34, 3.0: 62) are bound at load
//! time, and the callbacks are
//! our own (NULL-tolerant, any status, no unwinding across FFI). `unsafe` is allowed only in
//! the raw parts: binding the library, the callbacks, the calls on an instance, and the
//! system calls of the isolated host (shared status page, pipes, exit hooks).

mod archive;
#[allow(unsafe_code)]
mod binding;
#[allow(unsafe_code)]
mod binding3;
#[allow(unsafe_code)]
mod callbacks;
#[allow(unsafe_code)]
pub mod cleanup;
mod description;
pub mod extraction;
mod ffi;
#[allow(unsafe_code)]
pub mod host_os;
mod import;
#[allow(unsafe_code)]
pub mod inflight;
#[allow(unsafe_code)]
mod instance;
mod schema;

pub use archive::parse_size;
pub use binding::REQUIRED as REQUIRED_FUNCTIONS;
pub use callbacks::{LogVerbosity, log_verbosity, set_log_verbosity};
pub use description::{
    Capabilities, Causality, DefaultExperiment, Initial, ModelDescription, Value, Variability, Variable,
};
pub use import::{Fmu, FmuFile, Inspection, binary_entry, inspect};
pub use instance::Instance;
