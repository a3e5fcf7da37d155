//! The engine's divergence guard on a synthetic error sequence: a system whose response has a
//! prescribed error in each run, whatever the drive, so only the guard decides when to stop.
//! The guard counts *consecutive* increases: a fall must reset the count.

use runner_core::RunMode;
use runner_core::System;
use runner_core::iterate::{Channels, IterationConfig, StopReason, Strategy, iterate};
use runner_core::signal::Band;

const FS: f64 = 64.0;
const N: usize = 256;

/// The target: a sine at a bin inside the band.
fn target() -> Vec<f64> {
    (0..N).map(|i| (2.0 * std::f64::consts::PI * 8.0 * i as f64 / N as f64).sin()).collect()
}

/// Run n returns (1 − e_n)·y^D, whose fractional error is exactly e_n (eq. 7).
struct ScriptedErrors {
    errors: Vec<f64>,
    runs: usize,
}

impl System for ScriptedErrors {
    fn sample_rate(&self) -> f64 {
        FS
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn run(&mut self, _drive: &[Vec<f64>], _mode: RunMode) -> runner_core::Result<Vec<Vec<f64>>> {
        let e = self.errors[self.runs];
        self.runs += 1;
        Ok(vec![target().iter().map(|v| (1.0 - e) * v).collect()])
    }
}

/// A strategy that never moves the drive: the errors are the system's alone.
struct Still;

impl Strategy for Still {
    fn name(&self) -> &'static str {
        "still"
    }
    fn record_len(&self) -> usize {
        N
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn initial_drive(&mut self, _target: &[Vec<f64>]) -> runner_core::Result<Channels> {
        Ok(vec![vec![0.0; N]])
    }
    fn observe(&mut self, _drive: &[Vec<f64>], _response: &[Vec<f64>]) -> runner_core::Result<()> {
        Ok(())
    }
    fn direction(&mut self, _error: &[Vec<f64>]) -> runner_core::Result<Channels> {
        Ok(vec![vec![0.0; N]])
    }
}

/// Iterates the scripted sequence with the guard at `k` growing runs and at most `errors.len()` runs.
fn guard(errors: &[f64], k: usize) -> runner_core::iterate::IterationOutcome {
    let mut config = IterationConfig::new(Band::new(0.1, 5.0).unwrap(), RunMode::Transient);
    config.max_runs = errors.len();
    config.tolerance = 0.0;
    config.divergence_runs = k;
    let mut system = ScriptedErrors { errors: errors.to_vec(), runs: 0 };
    iterate(&mut system, &[target()], &mut Still, &config).unwrap()
}

#[test]
fn a_fall_resets_the_count_of_growing_runs() {
    // Up, down, up, up: never three increases in a row, so K = 3 runs to the end...
    let up_down_up_up = [0.5, 0.6, 0.55, 0.7, 0.8];
    let outcome = guard(&up_down_up_up, 3);
    assert_eq!(outcome.stop, StopReason::MaxRuns, "{:?}", outcome.error_percent());
    assert_eq!(outcome.runs.len(), 5);
    // ...and a third increase in a row (run 6) stops it there, keeping run 1's drive.
    let outcome = guard(&[0.5, 0.6, 0.55, 0.7, 0.8, 0.9, 0.95, 0.99], 3);
    assert_eq!(outcome.stop, StopReason::Diverged { growing_runs: 3 }, "{:?}", outcome.error_percent());
    assert_eq!(outcome.runs.len(), 6);
    assert_eq!(outcome.best_run, 1);
}

#[test]
fn consecutive_increases_stop_at_exactly_k() {
    // Run 1 falls from run 0's 100%; runs 2 and 3 grow: K = 2 stops at run 3, K = 3 does not.
    let errors = [0.5, 0.6, 0.7, 0.65, 0.66];
    let outcome = guard(&errors, 2);
    assert_eq!(outcome.stop, StopReason::Diverged { growing_runs: 2 });
    assert_eq!(outcome.runs.len(), 3);
    assert_eq!(guard(&errors, 3).stop, StopReason::MaxRuns);
}

#[test]
fn an_unchanged_error_is_no_increase() {
    // A plateau (the same error run after run) neither grows nor diverges.
    let outcome = guard(&[0.5, 0.5, 0.5, 0.5, 0.5], 1);
    assert_eq!(outcome.stop, StopReason::MaxRuns, "{:?}", outcome.error_percent());
}
