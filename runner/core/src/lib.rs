//! The numerics of drive-file iteration (paper sections 2–5): excitation signals, FRF
//! measurement and rational smoothing, nonlinearity identification, circulant and long-record
//! operators, and the one iteration engine with every Jacobian strategy. It knows no files, FMUs
//! or scripts: a rig is a [`System`], records are channel-major (`[channel][sample]`, a
//! one-channel rig the 1 × 1 case), and the engine reports each run to an observer.
#![deny(unsafe_code)]

pub mod circulant;
pub mod circulant_block;
pub mod error;
pub mod frf;
pub mod hold;
pub mod ident;
pub mod iterate;
pub mod longrecord;
pub mod signal;
pub mod stop;
pub mod system;

pub use error::{Error, Result};
pub use hold::AppliedHold;
pub use system::{Channels, RunMode, System};
