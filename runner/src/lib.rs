//! Drive-file iteration for servo-hydraulic test rigs on FMI 2.0 co-simulation FMUs.

pub mod error;
pub mod native;
pub mod nonlinearity;
pub mod system;

pub use error::{Error, Result};
pub use system::{RunMode, System};
