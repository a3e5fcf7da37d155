//! Progress shown on a terminal (indicatif): hidden when stderr is not a terminal or with `--quiet`.

use std::io::IsTerminal;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

use crate::iterate::RunRecord;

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

/// Run n of N with the current error.
pub struct RunProgress {
    bar: ProgressBar,
}

impl RunProgress {
    pub fn new(runs: usize, quiet: bool) -> RunProgress {
        let bar = if visible(quiet) { ProgressBar::new(runs as u64) } else { ProgressBar::hidden() };
        bar.set_style(
            ProgressStyle::with_template("{prefix} [{bar:30}] run {pos}/{len} {msg} ({elapsed})")
                .expect("template is valid")
                .progress_chars("=> "),
        );
        bar.set_prefix("iterating");
        RunProgress { bar }
    }

    pub fn update(&self, record: &RunRecord) {
        self.bar.set_position(record.run as u64);
        let true_error = record.true_error.map(|t| format!(", true {:.4}%", 100.0 * t)).unwrap_or_default();
        self.bar.set_message(format!("error {:.4}%{true_error}", 100.0 * record.error));
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
