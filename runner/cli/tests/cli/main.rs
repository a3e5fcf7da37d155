//! The integration tests of `runner`, one binary: each module was one test
//! binary before, with the shared support modules declared once here.

mod cli_support;
#[path = "../../../core/tests/numerics/mimo_support/mod.rs"]
mod mimo_support;
#[path = "../../../study/tests/study/script_support/mod.rs"]
mod script_support;
#[path = "../../../rig/tests/rig/skip_support/mod.rs"]
mod skip_support;
#[path = "../../../rig/tests/rig/support/mod.rs"]
mod support;

mod campaign;
mod cli;
mod cli_convert;
mod cli_degree_auto;
mod cli_fewer_runs;
mod cli_frf_frame_len;
mod cli_init;
mod cli_interrupt;
mod cli_manifest;
mod cli_mimo;
mod cli_mimo_sysid_rate;
mod cli_outcome;
mod cli_resolved_paths;
mod cli_study;
mod cli_traps_and_kept;
mod cli_units_formats;
mod cli_verbosity;
mod duffing_fmu;
mod fmi3;
mod ident_frames;
mod isolation;
mod layering;
mod paper_tables;
mod script_cli;
mod script_limits;
mod script_mimo;
mod study_plan;
mod unsafe_code;
