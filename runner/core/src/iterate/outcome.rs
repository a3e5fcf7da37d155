//! What an iteration's end means to its user: the words the CLI prints, the reports show and
//! rhai's `iterate` returns, and whether any run beat the zero drive (run 0, 100% error).

use super::engine::{IterationOutcome, StopReason};

impl StopReason {
    /// The outcome in a word or two; [`StopReason::text`] starts with it.
    pub fn kind(&self) -> &'static str {
        match self {
            StopReason::Converged => "converged",
            StopReason::MaxRuns => "runs used up",
            StopReason::Diverged { .. } => "diverged",
            StopReason::DriveRefused(_) => "drive refused",
            StopReason::FmuFailed(_) => "FMU failed",
            StopReason::Failed(_) => "numerical failure",
            StopReason::Interrupted { .. } => "interrupted",
        }
    }

    /// The outcome as an identifier, for machine-readable summaries (`summary.json`).
    pub fn id(&self) -> &'static str {
        match self {
            StopReason::Converged => "converged",
            StopReason::MaxRuns => "runs_used_up",
            StopReason::Diverged { .. } => "diverged",
            StopReason::DriveRefused(_) => "drive_refused",
            StopReason::FmuFailed(_) => "fmu_failed",
            StopReason::Failed(_) => "numerical_failure",
            StopReason::Interrupted { .. } => "interrupted",
        }
    }

    /// The outcome as printed: the kind, then what happened.
    pub fn text(&self) -> String {
        let what = match self {
            StopReason::Converged => "the error fell below the tolerance".to_owned(),
            StopReason::MaxRuns => "the tolerance was not reached".to_owned(),
            StopReason::Diverged { growing_runs } => format!("the error grew {growing_runs} runs in a row"),
            StopReason::DriveRefused(why) => format!("the rig refused the drive of {why}"),
            StopReason::FmuFailed(why) | StopReason::Failed(why) => why.clone(),
            StopReason::Interrupted { signal, run } => format!("{signal} stopped the study at run {run}"),
        };
        format!("{}: {what}", self.kind())
    }
}

/// Whether a run with this error beat the zero drive, whose error is 100% by definition: only
/// then is its drive a result.
pub fn beats_zero_drive(error: f64) -> bool {
    error < 1.0
}

/// What the reports and the CLI say about an iteration: its outcome, and its best run or that
/// no run beat the zero drive.
pub fn summary(stop: &StopReason, runs: usize, best_run: usize, best_error: f64) -> String {
    let outcome = format!("{} ({runs} run{} completed)", stop.text(), if runs == 1 { "" } else { "s" });
    if beats_zero_drive(best_error) {
        format!("{outcome}; best run {best_run} at {:.4}% error.", 100.0 * best_error)
    } else {
        format!(
            "{outcome}. No run beat the zero drive (100% error): the least bad, run {best_run}, is at {:.4}%; \
             it is not a result, and no best drive is written.",
            100.0 * best_error
        )
    }
}

impl IterationOutcome {
    /// The measured error of the best run (fraction).
    pub fn best_error(&self) -> f64 {
        self.runs[self.best_run - 1].error
    }
    /// Whether the best run beat the zero drive ([`beats_zero_drive`]).
    pub fn improved(&self) -> bool {
        beats_zero_drive(self.best_error())
    }
    /// [`summary`] of this iteration.
    pub fn summary(&self) -> String {
        summary(&self.stop, self.runs.len(), self.best_run, self.best_error())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_words_name_the_outcome_and_a_worse_run_is_no_result() {
        let refused = StopReason::DriveRefused("run 4: periodic wrap beyond the rate limit".into());
        assert_eq!(
            refused.text(),
            "drive refused: the rig refused the drive of run 4: periodic wrap beyond the rate limit"
        );
        assert_eq!(StopReason::Diverged { growing_runs: 3 }.text(), "diverged: the error grew 3 runs in a row");
        assert_eq!(StopReason::MaxRuns.kind(), "runs used up");
        let stopped = StopReason::Interrupted { signal: crate::stop::Signal::Terminate, run: 4 };
        assert_eq!(stopped.text(), "interrupted: SIGTERM stopped the study at run 4");
        assert_eq!(
            summary(&stopped, 3, 3, 0.02),
            "interrupted: SIGTERM stopped the study at run 4 (3 runs completed); best run 3 at 2.0000% error."
        );
        let worse = summary(&StopReason::Diverged { growing_runs: 3 }, 6, 3, 1.272);
        assert!(worse.contains("No run beat the zero drive") && worse.contains("run 3, is at 127.2000%"), "{worse}");
        assert!(summary(&StopReason::Converged, 6, 6, 6.4e-4).ends_with("best run 6 at 0.0640% error."));
        assert!(!beats_zero_drive(1.0) && beats_zero_drive(0.999));
    }
}
