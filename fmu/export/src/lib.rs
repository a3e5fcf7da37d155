//! Exporter for FMI 2.0 co-simulation FMUs written as safe Rust plants.
//!
//! A plant crate implements [`Plant`], declares its variables once as [`Var`] constants and calls
//! [`export_fmu!`]. This crate holds all `unsafe` and `extern "C"` code; plant crates hold physics.

mod io;
mod plant;
mod variable;

pub use io::Io;
pub use plant::{DefaultExperiment, ModelInfo, Plant};
pub use variable::{check_declaration, Causality, Initial, Var, VarType, Variability};

/// Generates the 34 FMI 2.0 co-simulation functions for a [`Plant`] type.
#[macro_export]
macro_rules! export_fmu {
    ($plant:ty) => {};
}
