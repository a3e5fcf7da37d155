//! The integration tests of `runner-rig`, one binary: each module was one test
//! binary before, with the shared support modules declared once here.

mod support;

mod archive_hostile;
mod fmi3_import;
mod import_errors;
mod import_tolerated;
mod model_descriptions;
mod simulate_probe;
