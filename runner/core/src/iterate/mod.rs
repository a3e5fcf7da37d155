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
mod outcome;
mod settling_tail;
mod stacked;
mod strategy;
mod sysid;

pub use broyden::Broyden;
pub use conventional::Conventional;
pub use engine::{
    Executor, GainPolicy, IterationConfig, IterationOutcome, RunObserver, RunRecord, StopReason, StoredRun, iterate,
};
pub use hybrid::{Hybrid, SECANT_MEMORY};
pub use inverse_nonlinearity::{InverseNonlinearity, PerChannel};
pub use outcome::{beats_zero_drive, summary};
pub use strategy::{Channels, Strategy, one_by_one};
pub use sysid::SystemIdentification;
