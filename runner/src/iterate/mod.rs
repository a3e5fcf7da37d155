//! Drive-file iteration (paper eqs. 3–8): one engine, three Jacobian strategies.

mod broyden;
mod conventional;
mod engine;
pub mod mimo;
mod noise;
pub mod records;
mod restoring;
mod strategy;
mod sysid;

pub use broyden::Broyden;
pub use conventional::Conventional;
pub use engine::{
    GainPolicy, IterationConfig, IterationOutcome, RunRecord, StopReason, iterate, iterate_with_progress, resume,
    resume_with_progress,
};
pub use noise::{IDENT_STREAM_BASE, add_record_noise, noise_sigma};
pub use restoring::{FittedModel, Restoring};
pub use strategy::Strategy;
pub use sysid::SystemIdentification;
