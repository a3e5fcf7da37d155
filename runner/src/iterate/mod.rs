//! Drive-file iteration (paper eqs. 3–8): one engine and one [`Strategy`] trait on channel-major
//! records of any number of channels, with one implementation of each method (conventional,
//! Broyden, sysid; the inverse method is the conventional iteration on a directly estimated
//! inverse). A single-channel rig is their 1 × 1 case: [`iterate`] and [`resume`] take and give
//! channel-major records (`[channel][sample]`) on every rig.

mod band_gains;
mod broyden;
mod conventional;
mod engine;
mod hybrid;
mod inverse_nonlinearity;
pub mod mimo;
mod noise;
mod outcome;
pub mod records;
mod restoring;
mod stacked;
mod strategy;
mod settling_tail;
mod sysid;

pub use broyden::Broyden;
pub use conventional::Conventional;
pub use hybrid::{Hybrid, SECANT_MEMORY};
pub use engine::{Executor, GainPolicy, IterationConfig, IterationOutcome, RunRecord, StopReason, iterate, resume};
pub use inverse_nonlinearity::{InverseNonlinearity, PerChannel};
pub use noise::{IDENT_STREAM_BASE, add_record_noise, noise_sigma};
pub use outcome::{beats_zero_drive, summary};
pub use records::{ChannelNames, Column, RecordFormat};
pub use restoring::{FittedModel, Restoring};
pub use strategy::{Channels, Strategy, one_by_one};
pub use sysid::SystemIdentification;
