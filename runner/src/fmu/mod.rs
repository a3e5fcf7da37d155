//! FMI 2.0 co-simulation import: the only unsafe part of the runner.
//!
//! Safe against the hazards in DESIGN.md ("FMI facts worth knowing"): archive entries are
//! checked before extraction, all 34 functions are bound at load time, and the callbacks are
//! our own (NULL-tolerant, any status, no unwinding across FFI).

mod archive;
mod binding;
mod callbacks;
pub mod cleanup;
mod description;
pub mod extraction;
mod ffi;
pub mod host_os;
mod import;
pub mod inflight;
mod instance;

pub use binding::REQUIRED as REQUIRED_FUNCTIONS;
pub use callbacks::{LogVerbosity, log_verbosity, set_log_verbosity};
pub use description::{
    Capabilities, Causality, DefaultExperiment, Initial, ModelDescription, Value, Variability, Variable,
};
pub use import::{Fmu, FmuFile, Inspection, binary_entry, inspect};
pub use instance::Instance;
