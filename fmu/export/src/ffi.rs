//! The FMI 2.0 C types, declared once in `fmi2-types` (shared with the runner's importer) and
//! re-exported here for the generated entry points and the plants' C-ABI tests.

pub use fmi2_types::*;
