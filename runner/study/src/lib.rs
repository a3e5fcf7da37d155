//! Studies on a rig: the plan made from options (CLI, rhai or a campaign file), its execution
//! on the numerics and the rig below, the run records and the record file formats (CSV, RPC III),
//! the manifest a resume is checked against, the report with its figures, campaigns of many
//! studies, and the rhai API. The `runner` binary is a thin command line over this crate.
#![deny(unsafe_code)]

pub mod campaign;
pub mod csv_io;
pub mod error;
pub mod exit;
pub mod float_text;
pub mod frf_files;
pub mod fs_util;
pub mod nonlinearity;
pub mod plot;
pub mod record_io;
pub mod records;
pub mod report;
pub mod rig_records;
pub mod rpc3;
pub mod script;
pub mod study;
pub mod time_history;

pub use error::{Error, Result};
pub use time_history::TimeHistory;
