//! Drive-file iteration (paper eqs. 3–8): one engine on records of any number of channels,
//! three Jacobian strategies; [`iterate`] and [`resume`] are its single-channel front.

mod broyden;
mod conventional;
mod engine;
pub mod mimo;
mod noise;
mod outcome;
pub mod records;
mod restoring;
mod single_channel;
mod strategy;
mod sysid;

pub use broyden::Broyden;
pub use conventional::Conventional;
pub use engine::{Executor, GainPolicy, IterationConfig, StopReason};
pub use noise::{IDENT_STREAM_BASE, add_record_noise, noise_sigma};
pub use outcome::{beats_zero_drive, summary};
pub use records::{ChannelNames, Column};
pub use restoring::{FittedModel, Restoring};
pub use single_channel::{IterationOutcome, RunRecord, iterate, iterate_with_progress, resume, resume_with_progress};
pub use strategy::Strategy;
pub use sysid::SystemIdentification;
