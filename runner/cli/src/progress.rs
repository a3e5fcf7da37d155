//! Progress shown on a terminal (indicatif), hidden with `--quiet`. When stderr is not a
//! terminal (a scheduler's log, a pipe) a bar is hidden too, and a study prints one line per
//! finished stage and per run instead, so its log shows how far it got as it goes.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

use runner_core::iterate::RunRecord;
use runner_study::study::StudyProgress;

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

/// A study's progress: on a terminal a spinner while measuring, then run n of N with the
/// current error; elsewhere (unless quiet) the same as lines on stderr, `measuring the FRF (10
/// frames) ... done in 1.2 s` and `run 3/9: error 1.2340%, true 1.2000%`.
pub struct StudyBar {
    quiet: bool,
    /// Print lines instead of drawing.
    lines: bool,
    runs: usize,
    spinner: Option<ProgressBar>,
    /// The stage being measured and when it started, for its line.
    stage: Option<(String, Instant)>,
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
        let lines = !quiet && !std::io::stderr().is_terminal();
        StudyBar { quiet, lines, runs, spinner: None, stage: None, bar }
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
        self.stage = Some((what.to_owned(), Instant::now()));
        self.spinner = Some(spinner(what.to_owned(), self.quiet));
    }
    fn measured(&mut self) {
        if let Some(s) = self.spinner.take() {
            s.finish_and_clear();
        }
        if let Some((what, started)) = self.stage.take().filter(|_| self.lines) {
            eprintln!("{what} ... done in {:.1} s", started.elapsed().as_secs_f64());
        }
    }
    fn run(&mut self, record: &RunRecord) {
        let true_error = record.true_error.map(|t| format!(", true {:.4}%", 100.0 * t)).unwrap_or_default();
        let error = format!("error {:.4}%{true_error}", 100.0 * record.error);
        if self.lines {
            // stderr is unbuffered: each line is out as soon as the run is
            eprintln!("run {}/{}: {error}", record.run, self.runs);
        }
        self.bar.set_position(record.run as u64);
        self.bar.set_message(error);
    }
    fn warn(&mut self, message: &str) {
        // warnings show even with --quiet (as the runner's other warnings do)
        self.bar.suspend(|| eprintln!("warning: {message}"));
    }
}
