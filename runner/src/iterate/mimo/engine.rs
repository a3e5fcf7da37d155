//! The MIMO iteration loop: the SISO engine's loop (paper eqs. 4–8) on stacked records.
//!
//! The error of a run is the rms over channels of the channel fractional errors,
//! √(mean_c (|y^D_c − y_c| / |y^D_c|)²), so channels in different units (m/s² and m) count alike
//! and one channel reduces to the paper's eq. 7. The drive limit applies to every channel.
//! Measurement noise for channel c of run n uses stream n + c·2²⁰ (channel 0 matches SISO).
//! Not yet supported here (the SISO engine has them): run records on disk, resume, backtracking.

use super::strategy::{MimoStrategy, Record};
use crate::circulant::BandLimiter;
use crate::error::{Error, Result};
use crate::iterate::{GainPolicy, IterationConfig, StopReason, add_record_noise, noise_sigma};
use crate::system::System;

#[derive(Clone, Debug, PartialEq)]
pub struct MimoRunRecord {
    pub run: usize,
    /// Rms over channels of the channel fractional errors.
    pub error: f64,
    pub channel_errors: Vec<f64>,
    /// The same for the noise-free response, when noise is added.
    pub true_error: Option<f64>,
    pub clipped_samples: usize,
}

#[derive(Clone, Debug)]
pub struct MimoOutcome {
    pub strategy: &'static str,
    pub runs: Vec<MimoRunRecord>,
    pub stop: StopReason,
    pub best_run: usize,
    pub best_drive: Record,
    pub best_response: Record,
}

impl MimoOutcome {
    /// Error in percent per run, run 0 = 100% (the paper's tables).
    pub fn error_percent(&self) -> Vec<f64> {
        std::iter::once(100.0).chain(self.runs.iter().map(|r| 100.0 * r.error)).collect()
    }
    /// One channel's error in percent per run, run 0 = 100%.
    pub fn channel_error_percent(&self, channel: usize) -> Vec<f64> {
        std::iter::once(100.0).chain(self.runs.iter().map(|r| 100.0 * r.channel_errors[channel])).collect()
    }
}

fn channel_errors(target: &[Vec<f64>], norms: &[f64], y: &[Vec<f64>]) -> (f64, Vec<f64>) {
    let per: Vec<f64> = target
        .iter()
        .zip(y)
        .zip(norms)
        .map(|((t, y), n)| t.iter().zip(y).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt() / n)
        .collect();
    let total = (per.iter().map(|e| e * e).sum::<f64>() / per.len() as f64).sqrt();
    (total, per)
}

/// Iterates from x⁽⁰⁾ on a multichannel rig. `config.out_dir` and backtracking are refused.
pub fn iterate_mimo(
    system: &mut dyn System,
    target: &[Vec<f64>],
    strategy: &mut dyn MimoStrategy,
    config: &IterationConfig,
) -> Result<MimoOutcome> {
    let (n_in, n_out) = (system.n_inputs(), system.n_outputs());
    if strategy.n_inputs() != n_in || strategy.n_outputs() != n_out {
        return Err(Error::invalid(format!(
            "the {} strategy is {} × {} (outputs × inputs), the system {n_out} × {n_in}",
            strategy.name(),
            strategy.n_outputs(),
            strategy.n_inputs()
        )));
    }
    let n = strategy.record_len();
    if target.len() != n_out || target.iter().any(|t| t.len() != n) {
        return Err(Error::invalid(format!("the target must have {n_out} channels of {n} samples")));
    }
    if let Some(c) = target.iter().position(|t| t.iter().any(|v| !v.is_finite())) {
        return Err(Error::invalid(format!("target channel {c} contains non-finite samples")));
    }
    let norms: Vec<f64> = target.iter().map(|t| t.iter().map(|v| v * v).sum::<f64>().sqrt()).collect();
    if let Some(c) = norms.iter().position(|&v| v == 0.0) {
        return Err(Error::invalid(format!("target channel {c} is identically zero")));
    }
    if !(config.gain > 0.0 && config.gain.is_finite()) {
        return Err(Error::invalid(format!("gain must be positive, got {}", config.gain)));
    }
    if config.max_runs == 0 || config.divergence_runs == 0 {
        return Err(Error::invalid("max runs and divergence runs must be at least 1"));
    }
    if config.out_dir.is_some() || config.gain_policy != GainPolicy::Fixed {
        return Err(Error::invalid("MIMO iteration does not yet write run records or search the gain"));
    }
    if let Some(l) = config.drive_limit
        && (l.is_nan() || l <= 0.0)
    {
        return Err(Error::invalid(format!("drive limit must be positive, got {l}")));
    }
    config.band.check_nyquist(system.sample_rate())?;
    let mut band = BandLimiter::new(config.band, n, system.sample_rate())?;
    let sigmas: Vec<f64> = match &config.noise {
        Some(z) => target.iter().map(|t| noise_sigma(z, t)).collect::<Result<_>>()?,
        None => vec![0.0; n_out],
    };
    let floor = (sigmas.iter().zip(&norms).map(|(s, t)| (s * (n as f64).sqrt() / t).powi(2)).sum::<f64>()
        / n_out as f64)
        .sqrt();

    let mut x: Record = strategy.initial_drive(target)?.iter().map(|c| band.apply(c)).collect();
    let mut runs: Vec<MimoRunRecord> = Vec::new();
    let mut best: Option<(usize, f64, Record, Record)> = None;
    let mut growing = 0;
    let name = strategy.name();
    let finish = |runs, stop, best: Option<(usize, f64, Record, Record)>| -> Result<MimoOutcome> {
        let (best_run, _, best_drive, best_response) = best.ok_or_else(|| Error::Numeric("no run completed".into()))?;
        Ok(MimoOutcome { strategy: name, runs, stop, best_run, best_drive, best_response })
    };
    for run in 1..=config.max_runs {
        let mut clipped = 0;
        if let Some(limit) = config.drive_limit {
            for v in x.iter_mut().flatten() {
                if v.abs() > limit {
                    *v = v.signum() * limit;
                    clipped += 1;
                }
            }
        }
        let y_true = match system.run(&x, config.mode) {
            Ok(y) if y.iter().flatten().all(|v| v.is_finite()) => y,
            Ok(_) if best.is_some() => {
                return finish(runs, StopReason::Failed(format!("run {run}: non-finite response")), best);
            }
            Ok(_) => return Err(Error::Numeric(format!("run {run}: the system returned a non-finite response"))),
            Err(Error::Numeric(msg)) if best.is_some() => {
                return finish(runs, StopReason::Failed(format!("run {run}: {msg}")), best);
            }
            Err(e) => return Err(e),
        };
        let (y, true_error) = match &config.noise {
            Some(z) => {
                let mut y = y_true.clone();
                for (c, yc) in y.iter_mut().enumerate() {
                    add_record_noise(sigmas[c], z.seed, run as u64 + ((c as u64) << 20), yc);
                }
                (y, Some(channel_errors(target, &norms, &y_true).0))
            }
            None => (y_true, None),
        };
        let (error, per) = channel_errors(target, &norms, &y);
        let previous = runs.last().map_or(1.0, |r: &MimoRunRecord| r.error);
        runs.push(MimoRunRecord { run, error, channel_errors: per, true_error, clipped_samples: clipped });
        strategy.observe(&x, &y)?;
        growing = if error > previous && error > 1.5 * floor { growing + 1 } else { 0 };
        let e: Record = target.iter().zip(&y).map(|(t, v)| t.iter().zip(v).map(|(a, b)| a - b).collect()).collect();
        if best.as_ref().is_none_or(|b| error < b.1) {
            best = Some((run, error, x.clone(), y));
        }
        if error < config.tolerance {
            return finish(runs, StopReason::Converged, best);
        }
        if growing >= config.divergence_runs {
            return finish(runs, StopReason::Diverged { growing_runs: growing }, best);
        }
        if run == config.max_runs {
            break;
        }
        let p: Record = strategy.direction(&e)?.iter().map(|c| band.apply(c)).collect();
        if p.iter().flatten().any(|v| !v.is_finite()) {
            return finish(runs, StopReason::Failed("non-finite drive update".into()), best);
        }
        x.iter_mut().flatten().zip(p.iter().flatten()).for_each(|(xi, pi)| *xi += config.gain * pi);
    }
    finish(runs, StopReason::MaxRuns, best)
}
