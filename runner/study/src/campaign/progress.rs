//! What a running campaign shows on stderr: one line per finished study with the studies done,
//! running and failed and the time left, estimated from this session's wall time per finished
//! study (so it already counts the workers running side by side). Lines, not a bar: a campaign
//! runs as often under a scheduler, whose log keeps every line, as on a terminal.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use super::table::Row;

/// Outcomes counted as failed (the study could not be carried out), as against the
/// iteration's own verdicts (converged, runs used up, diverged, drive refused).
pub fn failed(outcome: &str) -> bool {
    matches!(outcome, "error" | "fmu_failed" | "numerical_failure")
}

pub struct Progress {
    quiet: bool,
    started: Instant,
    state: Mutex<State>,
}

struct State {
    total: usize,
    done: usize,
    running: usize,
    failed: usize,
    to_run: usize,
    finished_here: usize,
}

impl Progress {
    /// `total` studies in this run's share, `done` of them finished before, `failed` of those
    /// failed.
    pub fn new(total: usize, done: usize, failed: usize, quiet: bool) -> Progress {
        Progress {
            quiet,
            started: Instant::now(),
            state: Mutex::new(State { total, done, running: 0, failed, to_run: total - done, finished_here: 0 }),
        }
    }

    fn state(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    pub fn started(&self) {
        self.state().running += 1;
    }

    /// A study ended without a row (stopped by a signal).
    pub fn stopped(&self) {
        self.state().running -= 1;
    }

    pub fn finished(&self, row: &Row) {
        let mut s = self.state();
        s.running -= 1;
        s.done += 1;
        s.finished_here += 1;
        s.failed += usize::from(failed(&row.outcome));
        if self.quiet {
            return;
        }
        let left = s.to_run - s.finished_here;
        let eta = self.started.elapsed().as_secs_f64() / s.finished_here as f64 * left as f64;
        let what = match (row.runs_to_tolerance, row.best_error_percent) {
            _ if failed(&row.outcome) => format!("{}: {}", row.outcome, row.message),
            (Some(r), _) => format!("converged at run {r}"),
            (None, Some(b)) => format!("{} (best {b:.4}%)", row.outcome),
            (None, None) => row.outcome.clone(),
        };
        eprintln!(
            "[{}/{}] {} running, {} failed, about {} left: {}: {what}",
            s.done,
            s.total,
            s.running,
            s.failed,
            duration_text(Duration::from_secs_f64(eta)),
            row.key
        );
    }
}

/// `1h 02m`, `3m 05s`, `12s`.
pub fn duration_text(d: Duration) -> String {
    let s = d.as_secs();
    match (s / 3600, s / 60 % 60, s % 60) {
        (0, 0, s) => format!("{s}s"),
        (0, m, s) => format!("{m}m {s:02}s"),
        (h, m, _) => format!("{h}h {m:02}m"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_at_their_scale() {
        assert_eq!(duration_text(Duration::from_secs(12)), "12s");
        assert_eq!(duration_text(Duration::from_secs(185)), "3m 05s");
        assert_eq!(duration_text(Duration::from_secs(3720)), "1h 02m");
    }
}
