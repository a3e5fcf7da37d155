//! Drive-file iteration for servo-hydraulic test rigs on FMI 2.0 co-simulation FMUs.

pub mod cli;
pub mod csv_io;
pub mod error;
pub mod fmu;
pub mod native;
pub mod rig;
pub mod simulate;
pub mod system;

pub use error::{Error, Result};
pub use system::{RunMode, System};
