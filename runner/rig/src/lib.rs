//! The rig: FMU import (FMI 2.0 and 3.0: archive checks, model descriptions, the raw bindings),
//! the simulation service in-process or in an isolated host process with its watchdog, the rig
//! YAML with its channels, units and limits, and exporter plants run natively. Raw FFI stays in
//! [`fmu`]; everything above it is safe. A rig is a [`runner_core::System`] to the numerics.
#![deny(unsafe_code)]

pub mod error;
pub mod fmu;
pub mod rig;
pub mod simulate;
pub mod units;

pub use error::{Error, Result};
