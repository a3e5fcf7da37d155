//! Drive-file iteration for servo-hydraulic test rigs on FMI 2.0 co-simulation FMUs.

pub mod circulant;
pub mod error;
pub mod ident;
pub mod iterate;
pub mod native;
pub mod system;

pub use error::{Error, Result};
pub use system::{RunMode, System};
