//! Exporter for FMI 2.0 and FMI 3.0 co-simulation FMUs written as safe Rust plants.
//!
//! A plant crate implements [`Plant`], declares its variables once as [`Var`] constants and calls
//! [`export_fmu!`] (FMI 2.0) and [`export_fmi3!`] (FMI 3.0), each under a feature of its own, so
//! one library holds one version's symbols. This crate holds all `unsafe` and `extern "C"` code;
//! plant crates hold physics. `unsafe` is denied here except in the raw C ABIs (`abi`, shared by
//! both versions through the version trait [`Fmi`], and `abi2`, `abi3` with what only one has)
//! and the call of the importer's logger (`logger`); the code the macros generate carries its own
//! allow, so a plant crate can deny `unsafe` for all of its own code.
#![deny(unsafe_code)]

#[doc(hidden)]
#[allow(unsafe_code)]
pub mod abi;
#[doc(hidden)]
#[allow(unsafe_code)]
pub mod abi2;
#[doc(hidden)]
#[allow(unsafe_code)]
pub mod abi3;
mod description;
mod description2;
mod description3;
mod export2;
mod export3;
mod export_shared;
#[doc(hidden)]
pub mod ffi;
/// The FMI 3.0 C types, declared once in `fmi3-types`, for the generated entry points and tests.
#[doc(hidden)]
pub mod fmi3 {
    pub use fmi3_types::*;
}
mod instance;
pub mod integrate;
mod io;
mod layout3;
#[allow(unsafe_code)]
mod logger;
pub mod parameters;
mod plant;
mod resources;
pub mod snapshot;
mod variable;
mod version;

pub use description::Description;
#[doc(hidden)]
pub use instance::Call;
pub use io::Io;
pub use layout3::Layout3;
pub use plant::{DefaultExperiment, ModelInfo, Plant};
pub use variable::{Causality, Initial, Var, VarType, Variability, check_declaration};
#[doc(hidden)]
pub use version::{Fmi, Fmi2, Fmi3};

/// Name of the extra exported symbol that returns `modelDescription.xml` (NUL-terminated,
/// or NULL if the declaration is invalid). The packaging tool reads the XML through it, so the
/// archive's description always comes from the built library.
pub const MODEL_DESCRIPTION_SYMBOL: &str = "fmu_export_model_description";
