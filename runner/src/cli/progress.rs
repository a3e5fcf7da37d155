//! Progress shown on a terminal (indicatif): hidden when stderr is not a terminal or with `--quiet`.

use std::io::IsTerminal;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

use crate::iterate::RunRecord;
use crate::study::StudyProgress;

fn visible(quiet: bool) -> bool {
    !quiet && std::io::stderr().is_terminal()
}

/// A spinner for a measurement phase; call `finish_and_clear` when done.
pub fn spinner(message: impl Into<String>, quiet: bool) -> ProgressBar {
    if !visible(quiet) {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner().with_message(message.into());
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

/// A study's progress on a terminal: a spinner while measuring, then run n of N with the
/// current error.
pub struct StudyBar {
    quiet: bool,
    spinner: Option<ProgressBar>,
    bar: ProgressBar,
}

impl StudyBar {
    pub fn new(runs: usize, quiet: bool) -> StudyBar {
        let bar = if visible(quiet) { ProgressBar::new(runs as u64) } else { ProgressBar::hidden() };
        bar.set_style(
            ProgressStyle::with_template("{prefix} [{bar:30}] run {pos}/{len} {msg} ({elapsed})")
                .expect("template is valid")
                .progress_chars("=> "),
        );
        bar.set_prefix("iterating");
        StudyBar { quiet, spinner: None, bar }
    }

    pub fn finish(&self) {
        if let Some(s) = &self.spinner {
            s.finish_and_clear();
        }
        self.bar.finish_and_clear();
    }
}

impl StudyProgress for StudyBar {
    fn measuring(&mut self, what: &str) {
        self.spinner = Some(spinner(what.to_owned(), self.quiet));
    }
    fn measured(&mut self) {
        if let Some(s) = self.spinner.take() {
            s.finish_and_clear();
        }
    }
    fn run(&mut self, record: &RunRecord) {
        self.bar.set_position(record.run as u64);
        let true_error = record.true_error.map(|t| format!(", true {:.4}%", 100.0 * t)).unwrap_or_default();
        self.bar.set_message(format!("error {:.4}%{true_error}", 100.0 * record.error));
    }
    fn warn(&mut self, message: &str) {
        // warnings show even with --quiet (as the runner's other warnings do)
        self.bar.suspend(|| eprintln!("warning: {message}"));
    }
}
