//! The paper's iteration on one drive and one response channel: the engine on one-channel
//! records, with a plain-vector target and results.

use super::engine::{Executor, GainPolicy, IterationConfig, MimoOutcome, MimoRunRecord, StopReason};
use super::strategy::{Channels, Strategy};
use crate::error::{Error, Result};
use crate::system::System;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunRecord {
    pub run: usize,
    /// |y^D − y| / |y^D| of the measured response.
    pub error: f64,
    /// The same for the noise-free response, when noise is added.
    pub true_error: Option<f64>,
    /// Drive samples clipped to the drive limit in this run.
    pub clipped_samples: usize,
    /// The gain of the step that produced the next drive (0 after the last run).
    pub gain: f64,
}

impl From<&MimoRunRecord> for RunRecord {
    fn from(r: &MimoRunRecord) -> RunRecord {
        RunRecord {
            run: r.run,
            error: r.error,
            true_error: r.true_error,
            clipped_samples: r.clipped_samples,
            gain: r.gain,
        }
    }
}

#[derive(Clone, Debug)]
pub struct IterationOutcome {
    pub strategy: &'static str,
    pub gain_policy: GainPolicy,
    pub runs: Vec<RunRecord>,
    pub stop: StopReason,
    /// The run with the lowest measured error, its drive and measured response.
    pub best_run: usize,
    pub best_drive: Vec<f64>,
    pub best_response: Vec<f64>,
}

impl IterationOutcome {
    /// Error in percent per run, starting with run 0 = 100% (the paper's tables).
    pub fn error_percent(&self) -> Vec<f64> {
        std::iter::once(100.0).chain(self.runs.iter().map(|r| 100.0 * r.error)).collect()
    }

    pub fn true_error_percent(&self) -> Option<Vec<f64>> {
        let t: Option<Vec<f64>> = self.runs.iter().map(|r| r.true_error.map(|e| 100.0 * e)).collect();
        t.map(|t| std::iter::once(100.0).chain(t).collect())
    }
}

impl From<MimoOutcome> for IterationOutcome {
    fn from(o: MimoOutcome) -> IterationOutcome {
        let first = |mut r: Channels| r.swap_remove(0);
        IterationOutcome {
            strategy: o.strategy,
            gain_policy: o.gain_policy,
            runs: o.runs.iter().map(RunRecord::from).collect(),
            stop: o.stop,
            best_run: o.best_run,
            best_drive: first(o.best_drive),
            best_response: first(o.best_response),
        }
    }
}

fn single_channel(
    system: &mut dyn System,
    target: &[f64],
    strategy: &mut dyn Strategy,
    config: &IterationConfig,
    progress: Option<&mut dyn FnMut(&RunRecord)>,
    resume: bool,
) -> Result<IterationOutcome> {
    if system.n_inputs() != 1 || system.n_outputs() != 1 {
        return Err(Error::invalid(format!(
            "iteration supports one drive and one response channel, the system has {} and {}",
            system.n_inputs(),
            system.n_outputs()
        )));
    }
    let target = [target.to_vec()];
    let mut forward = progress.map(|p| move |r: &MimoRunRecord| p(&RunRecord::from(r)));
    let mut executor = Executor::new(system, &target, strategy, config)?;
    if let Some(f) = forward.as_mut() {
        executor = executor.with_progress(f);
    }
    let outcome = if resume { executor.resume() } else { executor.run() };
    outcome.map(IterationOutcome::from)
}

/// Iterates from x⁽⁰⁾. Any records already in `config.out_dir` are overwritten.
pub fn iterate(
    system: &mut dyn System,
    target: &[f64],
    strategy: &mut dyn Strategy,
    config: &IterationConfig,
) -> Result<IterationOutcome> {
    single_channel(system, target, strategy, config, None, false)
}

/// [`iterate`], calling `progress` after every completed run with its record (for progress
/// bars; the engine's results are the same with or without it).
pub fn iterate_with_progress(
    system: &mut dyn System,
    target: &[f64],
    strategy: &mut dyn Strategy,
    config: &IterationConfig,
    progress: &mut dyn FnMut(&RunRecord),
) -> Result<IterationOutcome> {
    single_channel(system, target, strategy, config, Some(progress), false)
}

/// Continues an iteration from the last completed run recorded in `config.out_dir`; the
/// strategy's state is rebuilt by replaying the records, bit-identically (see [`Executor::resume`]).
pub fn resume(
    system: &mut dyn System,
    target: &[f64],
    strategy: &mut dyn Strategy,
    config: &IterationConfig,
) -> Result<IterationOutcome> {
    single_channel(system, target, strategy, config, None, true)
}

/// [`resume`], calling `progress` after every run, replayed ones included.
pub fn resume_with_progress(
    system: &mut dyn System,
    target: &[f64],
    strategy: &mut dyn Strategy,
    config: &IterationConfig,
    progress: &mut dyn FnMut(&RunRecord),
) -> Result<IterationOutcome> {
    single_channel(system, target, strategy, config, Some(progress), true)
}
