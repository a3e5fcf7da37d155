//! A drive-file iteration study assembled from the library's stages, so that the CLI
//! (`runner frf | target | iterate`) and the rhai experiment engine share one procedure:
//!
//! 1. [`make_target`]: the rig's response to band-limited periodic noise (the paper's target);
//! 2. [`build_strategy`]: what the chosen [`Method`] needs — a smoothed FRF at the full level
//!    (conventional, Broyden) or at low level plus an identified nonlinearity (sysid) — and the
//!    strategy built from it;
//! 3. `iterate::iterate` / `iterate::resume` (or their `_with_progress` forms) on that strategy;
//! 4. [`write_iteration_report`]: figures and `report.html` in the output directory, with
//!    [`convergence_rows`] and [`coefficient_rows`] for tables printed elsewhere
//!    ([`text_table`] renders them for a terminal).
//!
//! Rigs with several drive or response channels use the MIMO counterparts in `mimo`
//! ([`make_target_per_channel`], [`build_mimo_strategy`], [`write_mimo_report`]).
//!
//! [`DuffingLinear`] gives the analytic |H_lin| and the known mass when the rig's FMU is the
//! bundled Duffing oscillator.

mod duffing;
mod method;
mod mimo;
mod report;
mod setup;
mod tables;
mod target;

pub use duffing::{DuffingLinear, rig_mass};
pub use method::Method;
pub use mimo::{
    BuiltMimoStrategy, INVERSE_ESTIMATE_CUTOFF, MimoChannel, MimoIdentification, MimoReport, MimoSetup,
    build_mimo_strategy, ill_conditioned_raw_bins, measure_frf_matrix, mimo_coefficient_rows, mimo_convergence_rows,
    mimo_ident_drive, write_frf_matrix_csv, write_frf_matrix_svg, write_mimo_report,
};
pub use report::{IterationReport, write_iteration_report};
pub use setup::{
    BuiltStrategy, IdentExcitation, Identification, MeasuredFrf, StudySetup, build_strategy, identify,
    measure_smoothed_frf, whole_period_frequency,
};
pub use tables::{coefficient_rows, convergence_rows, frf_fit_rows, text_table};
pub use target::{Target, make_target, make_target_per_channel};
