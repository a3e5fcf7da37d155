//! The integration tests of `runner-study`, one binary: each module was one test
//! binary before, with the shared support modules declared once here.

#[path = "../../../core/tests/numerics/frf_support/mod.rs"]
mod frf_support;
#[path = "../../../core/tests/numerics/iterate_support/mod.rs"]
mod iterate_support;
#[path = "../../../core/tests/numerics/mimo_support/mod.rs"]
mod mimo_support;
mod records_support;
mod script_support;
#[path = "../../../rig/tests/rig/skip_support/mod.rs"]
mod skip_support;

mod frf_plot;
mod hold_sysid;
mod iterate_ident;
mod iterate_resume;
mod iterate_sysid;
mod mimo_ident_options;
mod mimo_records;
mod nonlinearity_fit;
mod nonlinearity_rig;
mod plot_thinning;
mod pythonfmu;
mod report_browser;
mod rpc3_hostile;
mod rpc3_roundtrip;
mod script_api;
mod script_sandbox;
mod strategy_matrix;
mod study_pipeline;
