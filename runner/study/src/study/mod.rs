//! A drive-file iteration study assembled from the library's stages, one pipeline for rigs of
//! any channel count (a one-channel rig is the 1 × 1 case), shared by the CLI (`runner
//! iterate`) and rhai (`study`):
//!
//! 1. [`plan`]: the options as given become a validated [`StudyPlan`] (setup and iteration
//!    configuration); an option that does not apply is an error naming it;
//! 2. [`execute`]: the manifest ([`Manifest::begin`]: a resume refuses any difference), then
//!    [`build_strategy`] — the FRF (matrix) at the full level (conventional, Broyden, inverse)
//!    or at low level plus an identified nonlinearity (sysid) — the iteration, the best drive,
//!    [`write_study_report`] and the [`Summary`] (`summary.json`).
//!
//! [`make_target`] makes the paper's target; [`DuffingLinear`] gives the analytic |H_lin| and
//! the known mass when the rig's FMU is the bundled Duffing oscillator.

mod duffing;
mod execute;
mod kept;
mod manifest;
mod method;
mod plan;
mod report;
mod settings;
mod setup;
mod summary;
mod tables;
mod target;
mod target_checks;

pub use duffing::DuffingLinear;
pub use execute::{BEST_DRIVE_DRV, Silent, StudyProgress, StudyResult, StudyRun, check_resume, execute};
pub use kept::{FRF_SPECTRA, IDENT_RESPONSE, KeptFrf, MODEL_JSON, periodic_measurement, provenance, read_kept_frf};
pub use manifest::{
    MANIFEST_FILE, Manifest, Settings, StudyInputs, debug_sha256, may_change, study_manifest, written_by_a_study,
};
pub use method::Method;
pub use plan::{
    ADAPTIVE_BANDS, IdentKind, PlanInputs, RecordKind, Spelling, StudyPlan, check_options, plan, pooled_rms,
};
pub use report::{ReportChannel, StudyReport, gain_policy_text, write_frf_svg, write_study_report};
pub use settings::{Recorded, Resume, SETTINGS, Setting, SettingValue, Shown, StudyOptions};
pub use setup::{
    BuiltStrategy, INVERSE_ESTIMATE_CUTOFF, IdentExcitation, Identification, Measurements, StudySetup, build_from,
    build_strategy, fit_orders, ident_drive, ill_conditioned_raw_bins, measure, measure_frf_matrix,
    whole_period_frequency,
};
pub use summary::{Files, SUMMARY_FILE, Summary, interrupted_message};
pub use tables::{coefficient_rows, convergence_rows, frf_fit_rows, text_table};
pub use target::{Target, make_target, make_target_per_channel};
pub use target_checks::{
    DEFAULT_BAND_LEFT_OUT, OUTSIDE_POWER_WARNING, TargetChecks, WRAP_WARNING, band_text, check_target,
};
