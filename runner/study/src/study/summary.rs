//! `summary.json`: how a study ended, for schedulers and scripts that should not parse the
//! printout. Written (atomically) into the output directory at the end of every study that got
//! past its manifest, with an outcome or with the error that ended it; `runner iterate --json`
//! prints the same document. Also the words a user reads when a signal stopped a study.

use std::path::Path;

use serde::Serialize;

use super::execute::BEST_DRIVE_DRV;
use crate::error::{Error, Result};
use crate::exit::{exit_code, outcome_code};
use crate::fs_util::write_atomic;
use crate::records::{column, read_columns};
use runner_core::iterate::{IterationOutcome, StopReason, beats_zero_drive};
use runner_core::stop::Signal;

/// The summary's file name in the output directory.
pub const SUMMARY_FILE: &str = "summary.json";

/// The document in `summary.json`. Errors are in percent; run 0 is the zero drive (100%).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// The outcome (`StopReason::id`: `converged`, `runs_used_up`, `diverged`, `drive_refused`,
    /// `fmu_failed`, `numerical_failure`, `interrupted`), or `error` when the study ended
    /// without one (see `message`).
    pub outcome: String,
    /// The outcome sentence the CLI prints, or the error.
    pub message: String,
    /// `runner iterate`'s exit code for this end (README, "Exit codes").
    pub exit_code: i32,
    /// SIGINT or SIGTERM when a signal stopped the study.
    pub signal: Option<String>,
    /// Runs completed and recorded, resumed ones included.
    pub runs: usize,
    pub max_runs: usize,
    /// Measured error per run, run 0 first.
    pub errors_percent: Vec<f64>,
    /// The noise-free error per run, under measurement noise.
    pub true_errors_percent: Option<Vec<f64>>,
    /// The error of the last completed run.
    pub final_error_percent: Option<f64>,
    /// The run with the lowest measured error and that error.
    pub best_run: Option<usize>,
    pub best_error_percent: Option<f64>,
    /// Whether the best run beat the zero drive: only then is its drive a result (a file).
    pub improved: bool,
    pub files: Files,
}

/// The files a study left in its output directory (`None`: not written).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Files {
    pub directory: String,
    pub convergence: Option<String>,
    pub best_drive: Option<String>,
    pub best_drive_csv: Option<String>,
    pub report: Option<String>,
    pub summary: String,
}

fn shown(path: &Path) -> String {
    path.display().to_string()
}

impl Files {
    /// Those of the study's files that exist in `dir`.
    pub fn present(dir: &Path) -> Files {
        let file = |name: &str| Some(dir.join(name)).filter(|p| p.exists()).as_deref().map(shown);
        Files {
            directory: shown(dir),
            convergence: file("convergence.csv"),
            best_drive: file(BEST_DRIVE_DRV),
            best_drive_csv: file("best_drive.csv"),
            report: file("report.html"),
            summary: shown(&dir.join(SUMMARY_FILE)),
        }
    }

    /// The names of the result files, for messages: the best drive (RPC III, else CSV), the
    /// report, the summary.
    pub fn written(&self) -> Vec<&str> {
        fn name(p: &str) -> &str {
            Path::new(p).file_name().and_then(|n| n.to_str()).unwrap_or(p)
        }
        let drive = self.best_drive.as_deref().or(self.best_drive_csv.as_deref());
        drive.into_iter().chain(self.report.as_deref()).chain([self.summary.as_str()]).map(name).collect()
    }
}

/// The best run (1-based) and its error among `errors` (run 0 first).
fn best(errors: &[f64]) -> Option<(usize, f64)> {
    errors.iter().copied().enumerate().skip(1).fold(None, |b, (run, e)| match b {
        Some((_, be)) if be <= e => b,
        _ => Some((run, e)),
    })
}

impl Summary {
    /// The summary of an iteration that reached `outcome`, whose files are `files`.
    pub fn of_outcome(outcome: &IterationOutcome, max_runs: usize, files: Files) -> Summary {
        let errors = outcome.error_percent();
        Summary {
            outcome: outcome.stop.id().to_owned(),
            message: outcome.summary(),
            exit_code: outcome_code(&outcome.stop),
            signal: match outcome.stop {
                StopReason::Interrupted { signal, .. } => Some(signal.name().to_owned()),
                _ => None,
            },
            runs: outcome.runs.len(),
            max_runs,
            final_error_percent: errors.last().copied().filter(|_| errors.len() > 1),
            best_run: Some(outcome.best_run),
            best_error_percent: Some(errors[outcome.best_run]),
            improved: outcome.improved(),
            true_errors_percent: outcome.true_error_percent(),
            errors_percent: errors,
            files,
        }
    }

    /// The summary of a study in `dir` that `error` ended before an outcome: the runs are those
    /// recorded in its `convergence.csv`, if any.
    pub fn of_error(error: &Error, dir: &Path, max_runs: usize) -> Summary {
        let path = dir.join("convergence.csv");
        let recorded = |name: &str| -> Option<Vec<f64>> {
            let (h, mut c) = read_columns(&path).ok()?;
            column(&path, &h, &mut c, name).ok()
        };
        let errors = recorded("error_percent").unwrap_or_else(|| vec![100.0]);
        let best = best(&errors);
        Summary {
            outcome: if matches!(error, Error::Interrupted(_)) { "interrupted" } else { "error" }.to_owned(),
            message: error.to_string(),
            exit_code: exit_code(error),
            signal: match error {
                Error::Interrupted(signal) => Some(signal.name().to_owned()),
                _ => None,
            },
            runs: errors.len() - 1,
            max_runs,
            true_errors_percent: recorded("true_error_percent"),
            final_error_percent: errors.last().copied().filter(|_| errors.len() > 1),
            best_run: best.map(|b| b.0),
            best_error_percent: best.map(|b| b.1),
            improved: best.is_some_and(|b| beats_zero_drive(b.1 / 100.0)),
            errors_percent: errors,
            files: Files::present(dir),
        }
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary is plain data")
    }

    /// Writes `summary.json` (atomically) where [`Files::summary`] says.
    pub fn write(&self) -> Result<()> {
        write_atomic(Path::new(&self.files.summary), format!("{}\n", self.to_json()).as_bytes())
    }
}

/// What a user reads when `signal` stopped a study in `dir` before run `run` completed, the runs
/// before it recorded and `written` the other files written then (`run` `None`: stopped before
/// any run completed in this invocation). `resume_option` spells the resume option; `resumed`
/// says whether this invocation resumed (so earlier runs are recorded).
pub fn interrupted_message(
    signal: Signal,
    run: Option<usize>,
    dir: &Path,
    resume_option: &str,
    resumed: bool,
    written: &[&str],
) -> String {
    let dir = dir.display();
    match run {
        Some(run) => {
            let runs = if run == 2 { "run 1 is".to_owned() } else { format!("runs 1–{} are", run - 1) };
            let files = match written {
                [] => String::new(),
                [one] => format!(", with {one}"),
                [init @ .., last] => format!(", with {} and {last}", init.join(", ")),
            };
            format!("interrupted at run {run} by {signal}: {runs} recorded in {dir}{files}; {resume_option} continues")
        }
        None if resumed => {
            format!(
                "interrupted by {signal} before a new run completed: the runs recorded in {dir} stay; {resume_option} continues"
            )
        }
        None => format!(
            "interrupted by {signal} before the first run completed: no run is recorded in {dir}; run the study \
             again to start it"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_error_summary_takes_the_recorded_runs_and_the_files_present() {
        let dir = tempfile::tempdir().unwrap();
        let none = Summary::of_error(&Error::Interrupted(Signal::Interrupt), dir.path(), 9);
        assert_eq!((none.outcome.as_str(), none.exit_code, none.runs), ("interrupted", 130, 0));
        assert_eq!((none.best_run, none.final_error_percent, none.improved), (None, None, false));
        assert_eq!(none.files.report, None);
        std::fs::write(dir.path().join("convergence.csv"), "run,error_percent\n0,100\n1,40\n2,10\n3,20\n").unwrap();
        std::fs::write(dir.path().join("report.html"), "").unwrap();
        let crashed = Summary::of_error(&Error::Numeric("x".into()), dir.path(), 9);
        assert_eq!((crashed.outcome.as_str(), crashed.exit_code, crashed.runs), ("error", 4, 3));
        assert_eq!(
            (crashed.best_run, crashed.best_error_percent, crashed.final_error_percent),
            (Some(2), Some(10.0), Some(20.0))
        );
        assert!(crashed.improved && crashed.true_errors_percent.is_none());
        assert_eq!(crashed.files.report, Some(shown(&dir.path().join("report.html"))));
        assert_eq!(crashed.files.written(), ["report.html", "summary.json"]);
        crashed.write().unwrap();
        let back: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join(SUMMARY_FILE)).unwrap()).unwrap();
        assert_eq!(back["errors_percent"], serde_json::json!([100.0, 40.0, 10.0, 20.0]));
        assert_eq!(back["signal"], serde_json::Value::Null);
    }

    #[test]
    fn the_interrupted_message_names_the_run_and_how_to_continue() {
        let dir = Path::new("it");
        let files = ["best_drive.drv", "report.html", "summary.json"];
        assert_eq!(
            interrupted_message(Signal::Interrupt, Some(3), dir, "--resume", false, &files),
            "interrupted at run 3 by SIGINT: runs 1–2 are recorded in it, with best_drive.drv, report.html and \
             summary.json; --resume continues"
        );
        assert_eq!(
            interrupted_message(Signal::Terminate, Some(2), dir, "option 'resume'", true, &["summary.json"]),
            "interrupted at run 2 by SIGTERM: run 1 is recorded in it, with summary.json; option 'resume' continues"
        );
        assert!(
            interrupted_message(Signal::Interrupt, None, dir, "--resume", true, &[]).ends_with("--resume continues")
        );
        assert!(
            interrupted_message(Signal::Interrupt, None, dir, "--resume", false, &[]).contains("no run is recorded")
        );
    }
}
