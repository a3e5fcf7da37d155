//! The one iteration loop (paper eqs. 4–8) shared by every strategy, on records of any number of
//! channels (`record[channel][sample]`); one channel is the paper's iteration.
//!
//! Run n applies x⁽ⁿ⁻¹⁾ (run 1 applies x⁽⁰⁾), measures y⁽ⁿ⁾ and its error; the next drive is
//! x⁽ⁿ⁾ = x⁽ⁿ⁻¹⁾ + λ P p with p = Bₙ⁻¹(y^D − y⁽ⁿ⁾) on the stacked vector of all channels and P the
//! band-pass to the target band (DESIGN.md note 2). Run 0 is the zero drive: zero response,
//! error 100%.
//!
//! The error of a run is the rms over response channels of the channel fractional errors,
//! √(mean_c (|y^D_c − y_c| / |y^D_c|)²), so channels in different units (m/s² and m) count alike;
//! for one channel it is eq. 7. The drive limit applies to every drive channel. Measurement noise
//! on response channel c of run n uses stream n + c·2²⁰ (channel 0: stream n).
//!
//! A stop request (`crate::stop`: SIGINT, SIGTERM) is checked before every run, and a system
//! may give up the run in flight (`Error::Interrupted`): the iteration then ends as
//! [`StopReason::Interrupted`] with the runs completed, which are recorded, so a resume
//! continues at the run that was stopped.
//!
//! The engine writes nothing itself: each run goes to a [`RunObserver`] (the study's records on
//! disk, a progress bar), and a resumed iteration is given the stored runs ([`StoredRun`]).

use std::borrow::Cow;

use super::band_gains::BandGains;
use super::strategy::{Channels, Strategy};
use crate::circulant::BandLimiter;
use crate::error::{Error, Result};
use crate::signal::{Band, MeasurementNoise};
use crate::signal::{add_record_noise, noise_sigma};
use crate::stop::{self, Signal};
use crate::system::{RunMode, System};

/// How the gain λ is set from run to run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GainPolicy {
    /// λ fixed by the operator (the paper's iteration).
    Fixed,
    /// A backtracking line search along the strategy's direction, reported as its own method: a
    /// run whose error is not below the best so far is rejected, and the next run steps from the
    /// best drive again with λ halved (not below `min_gain`); after an accepted run λ doubles
    /// back up to the configured gain. Every trial is a real run and is recorded as one.
    Backtracking { min_gain: f64 },
    /// A gain per frequency band, reported as its own method: the drive band is split into
    /// `bands` log-spaced sub-bands whose gains start at the configured gain and are set from
    /// each band's run-to-run error reduction (halved when it grew, doubled up to `max_gain` when
    /// it fell by at least half of what the gain predicts; see `band_gains`). No run is rejected;
    /// the divergence guard stays.
    PerBand { bands: usize, min_gain: f64, max_gain: f64 },
}

#[derive(Clone, Debug)]
pub struct IterationConfig {
    /// The gain λ (eq. 4): fixed, or the largest one with [`GainPolicy::Backtracking`].
    pub gain: f64,
    pub gain_policy: GainPolicy,
    /// The most system runs in total (a resumed iteration counts the stored ones).
    pub max_runs: usize,
    /// Stop when the measured fractional error falls below this (eq. 7); 1e-3 is 0.1%.
    pub tolerance: f64,
    /// The target band; the drive and every update are limited to it.
    pub band: Band,
    pub mode: RunMode,
    /// Peak drive magnitude; every drive channel is clipped to ±limit before every run.
    pub drive_limit: Option<f64>,
    /// Stop once the error has grown this many runs in a row. With measurement noise, runs whose
    /// error is within 1.5× the noise floor (the error a perfect drive would show) do not count.
    pub divergence_runs: usize,
    /// Measurement noise added to each response (stream = run number of `seed`). Its level is
    /// relative to the target's rms unless `reference_rms` is given (the paper's convention).
    pub noise: Option<MeasurementNoise>,
    /// Band-limit what each update sees: the error to the drive band and the response (which
    /// the strategy linearises at) to the drive band's harmonics (3 × its upper edge, DESIGN.md
    /// note 3), so that measurement noise outside them does not enter the step. Off: the
    /// paper's update on the full-band error.
    pub band_limited_update: bool,
    /// Level continuation: run r aims at min(1, r / levels) × the target, reaching the full
    /// target at run `levels` (1: the target from the first run, the paper's). Errors are always
    /// those against the full target.
    pub continuation: usize,
}

impl IterationConfig {
    /// The paper's setup: λ = 0.5, 9 runs, tolerance 0.1%, stop after 3 growing runs.
    pub fn new(band: Band, mode: RunMode) -> IterationConfig {
        IterationConfig {
            gain: 0.5,
            gain_policy: GainPolicy::Fixed,
            max_runs: 9,
            tolerance: 1e-3,
            band,
            mode,
            drive_limit: None,
            divergence_runs: 3,
            noise: None,
            band_limited_update: false,
            continuation: 1,
        }
    }

    /// The level run `run` (1-based) aims at: min(1, run / continuation).
    pub fn level(&self, run: usize) -> f64 {
        (run as f64 / self.continuation.max(1) as f64).min(1.0)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum StopReason {
    Converged,
    MaxRuns,
    /// The error grew for this many consecutive runs.
    Diverged {
        growing_runs: usize,
    },
    /// The rig refused a drive: its limits cannot be met (e.g. a periodic record's wrap beyond
    /// the rate limit).
    DriveRefused(String),
    /// The FMU failed during a run (an FMI call failed or an output was not finite).
    FmuFailed(String),
    /// A run or the next step failed numerically (non-finite response or step).
    Failed(String),
    /// A signal asked the process to stop before this run completed (`crate::stop`); the runs
    /// before it are recorded, and a resume starts again at it.
    Interrupted {
        signal: Signal,
        run: usize,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    pub run: usize,
    /// Rms over response channels of the channel fractional errors (eq. 7 for one channel).
    pub error: f64,
    pub channel_errors: Vec<f64>,
    /// The same for the noise-free response, when noise is added.
    pub true_error: Option<f64>,
    /// Drive samples (over all channels) clipped to the drive limit in this run.
    pub clipped_samples: usize,
    /// The gain of the step that produced the next drive (0 after the last run); with a gain
    /// per band, their mean over the drive band's bins.
    pub gain: f64,
    /// With a gain per band, each band's gain for that step (lowest frequencies first).
    pub band_gains: Vec<f64>,
}

#[derive(Clone, Debug)]
pub struct IterationOutcome {
    pub strategy: &'static str,
    pub gain_policy: GainPolicy,
    pub runs: Vec<RunRecord>,
    pub stop: StopReason,
    /// The run with the lowest measured error, its drive and measured response.
    pub best_run: usize,
    pub best_drive: Channels,
    pub best_response: Channels,
}

impl IterationOutcome {
    /// Error in percent per run, run 0 = 100% (the paper's tables).
    pub fn error_percent(&self) -> Vec<f64> {
        std::iter::once(100.0).chain(self.runs.iter().map(|r| 100.0 * r.error)).collect()
    }
    /// One channel's error in percent per run, run 0 = 100%.
    pub fn channel_error_percent(&self, channel: usize) -> Vec<f64> {
        std::iter::once(100.0).chain(self.runs.iter().map(|r| 100.0 * r.channel_errors[channel])).collect()
    }
    /// The noise-free error in percent per run (run 0 = 100%), when noise was added.
    pub fn true_error_percent(&self) -> Option<Vec<f64>> {
        let t: Option<Vec<f64>> = self.runs.iter().map(|r| r.true_error.map(|e| 100.0 * e)).collect();
        t.map(|t| std::iter::once(100.0).chain(t).collect())
    }
}

/// Iterates from x⁽⁰⁾, without an observer.
pub fn iterate(
    system: &mut dyn System,
    target: &[Vec<f64>],
    strategy: &mut dyn Strategy,
    config: &IterationConfig,
) -> Result<IterationOutcome> {
    Executor::new(system, target, strategy, config)?.run()
}

/// What the engine reports of an iteration as it goes: the study's records on disk, for one.
/// Every call comes before the engine goes on, so an observer's files are in place before the
/// next run starts; the iteration's result is the same with or without one.
pub trait RunObserver {
    /// A fresh iteration (not a resumed one) starts towards `target`.
    fn started(&mut self, _target: &[Vec<f64>]) -> Result<()> {
        Ok(())
    }
    /// Run `run` was played: its drive as applied (band-limited, clipped), the measured response
    /// and, with measurement noise, the noise-free one. Not called for replayed runs.
    fn played(
        &mut self,
        _run: usize,
        _drive: &[Vec<f64>],
        _response: &[Vec<f64>],
        _response_true: Option<&[Vec<f64>]>,
    ) -> Result<()> {
        Ok(())
    }
    /// The drive of `run` has the lowest error so far and beats the zero drive (below 100%);
    /// also while stored runs are replayed.
    fn best_drive(&mut self, _run: usize, _drive: &[Vec<f64>]) -> Result<()> {
        Ok(())
    }
    /// Every run so far, after each run played and judged: the point at which a run counts as
    /// done (a resume takes the runs an observer committed here).
    fn committed(&mut self, _runs: &[RunRecord]) -> Result<()> {
        Ok(())
    }
}

/// A run recorded by an earlier, interrupted iteration, as a resume replays it.
pub struct StoredRun {
    pub drive: Channels,
    pub response: Channels,
    pub response_true: Option<Channels>,
}

/// The iteration of one strategy on one system towards one target: checked once by
/// [`Executor::new`], then [`Executor::run`] from x⁽⁰⁾ or [`Executor::resume`] from the records.
pub struct Executor<'a> {
    engine: Engine<'a>,
}

impl<'a> Executor<'a> {
    pub fn new(
        system: &'a mut dyn System,
        target: &'a [Vec<f64>],
        strategy: &'a mut dyn Strategy,
        config: &'a IterationConfig,
    ) -> Result<Executor<'a>> {
        Ok(Executor { engine: Engine::new(system, target, strategy, config)? })
    }

    /// Calls `progress` after every completed run with its record, replayed ones included (for
    /// progress bars; results are the same with or without it).
    pub fn with_progress(mut self, progress: &'a mut dyn FnMut(&RunRecord)) -> Executor<'a> {
        self.engine.progress = Some(progress);
        self
    }

    /// Reports every run to `observer` (see [`RunObserver`]).
    pub fn with_observer(mut self, observer: &'a mut dyn RunObserver) -> Executor<'a> {
        self.engine.observer = Some(observer);
        self
    }

    /// Iterates from x⁽⁰⁾.
    pub fn run(self) -> Result<IterationOutcome> {
        self.engine.run(Vec::new())
    }

    /// Continues after the `stored` runs of an interrupted iteration.
    ///
    /// The strategy's state (Broyden's rank-one terms, sysid's last response) is rebuilt by
    /// replaying the stored drives and responses through `observe`: when the records are exact,
    /// the resumed iteration is bit-identical to an uninterrupted one.
    pub fn resume(self, stored: Vec<StoredRun>) -> Result<IterationOutcome> {
        self.engine.run(stored)
    }
}

/// Growth of the measured error below this multiple of the noise floor is not counted as divergence.
const NOISE_FLOOR_MARGIN: f64 = 1.5;

struct Best {
    run: usize,
    error: f64,
    drive: Channels,
    response: Channels,
}

struct Engine<'a> {
    system: &'a mut dyn System,
    target: &'a [Vec<f64>],
    target_norms: Vec<f64>,
    /// Noise standard deviation per response channel (0 without noise).
    noise_sigmas: Vec<f64>,
    /// Expected measured error of a perfect drive: rms over channels of σ_c √N / |y^D_c|.
    noise_floor: f64,
    strategy: &'a mut dyn Strategy,
    config: &'a IterationConfig,
    band: BandLimiter,
    /// The drive band's harmonics (3 × its upper edge), for the response an update sees when
    /// `band_limited_update` is on.
    harmonics: Option<BandLimiter>,
    band_gains: Option<BandGains>,
    runs: Vec<RunRecord>,
    best: Option<Best>,
    growing: usize,
    gain: f64,
    progress: Option<&'a mut dyn FnMut(&RunRecord)>,
    observer: Option<&'a mut dyn RunObserver>,
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The total error (rms over channels) and the channel fractional errors of response `y`.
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

/// "the target" for one channel, "target channel c" for several.
fn channel_label(c: usize, n: usize) -> String {
    if n == 1 { "the target".into() } else { format!("target channel {c}") }
}

impl<'a> Engine<'a> {
    fn new(
        system: &'a mut dyn System,
        target: &'a [Vec<f64>],
        strategy: &'a mut dyn Strategy,
        config: &'a IterationConfig,
    ) -> Result<Engine<'a>> {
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
        if target.len() != n_out {
            return Err(Error::invalid(format!("the target must have {n_out} channels, it has {}", target.len())));
        }
        if let Some(t) = target.iter().find(|t| t.len() != n) {
            return Err(Error::invalid(format!(
                "the {} strategy was built for {n} samples, the target has {}",
                strategy.name(),
                t.len()
            )));
        }
        if let Some(c) = target.iter().position(|t| t.iter().any(|v| !v.is_finite())) {
            return Err(Error::invalid(format!("{} contains non-finite samples", channel_label(c, n_out))));
        }
        let target_norms: Vec<f64> = target.iter().map(|t| norm(t)).collect();
        if let Some(c) = target_norms.iter().position(|&v| v == 0.0) {
            return Err(Error::invalid(format!("{} is identically zero", channel_label(c, n_out))));
        }
        if !(config.gain > 0.0 && config.gain.is_finite()) {
            return Err(Error::invalid(format!("gain must be positive, got {}", config.gain)));
        }
        if config.max_runs == 0 || config.divergence_runs == 0 {
            return Err(Error::invalid("max runs and divergence runs must be at least 1"));
        }
        if let GainPolicy::Backtracking { min_gain } = config.gain_policy
            && !(min_gain > 0.0 && min_gain <= config.gain)
        {
            return Err(Error::invalid(format!(
                "backtracking minimum gain must be in (0, gain = {}], got {min_gain}",
                config.gain
            )));
        }
        if let Some(l) = config.drive_limit
            && (l.is_nan() || l <= 0.0)
        {
            return Err(Error::invalid(format!("drive limit must be positive, got {l}")));
        }
        if config.continuation == 0 {
            return Err(Error::invalid("continuation needs at least 1 level"));
        }
        let fs = system.sample_rate();
        config.band.check_nyquist(fs)?;
        let band = BandLimiter::new(config.band, n, fs)?;
        let harmonics = if config.band_limited_update {
            Some(BandLimiter::new(Band::new(0.0, (3.0 * config.band.hi).min(fs / 2.0))?, n, fs)?)
        } else {
            None
        };
        let band_gains = match config.gain_policy {
            GainPolicy::PerBand { bands, min_gain, max_gain } => {
                Some(BandGains::new(config.band, n, fs, bands, config.gain, min_gain, max_gain)?)
            }
            _ => None,
        };
        let noise_sigmas: Vec<f64> = match &config.noise {
            Some(z) => target.iter().map(|t| noise_sigma(z, t)).collect::<Result<_>>()?,
            None => vec![0.0; n_out],
        };
        let band_gains = band_gains.map(|g| g.with_noise(&noise_sigmas, &target_norms));
        let noise_floor =
            (noise_sigmas.iter().zip(&target_norms).map(|(s, t)| (s * (n as f64).sqrt() / t).powi(2)).sum::<f64>()
                / n_out as f64)
                .sqrt();
        Ok(Engine {
            system,
            target,
            target_norms,
            noise_sigmas,
            noise_floor,
            strategy,
            config,
            band,
            harmonics,
            band_gains,
            runs: Vec::new(),
            best: None,
            growing: 0,
            gain: config.gain,
            progress: None,
            observer: None,
        })
    }

    fn band_limited(&mut self, record: &[Vec<f64>]) -> Channels {
        record.iter().map(|c| self.band.apply(c)).collect()
    }

    fn run(mut self, stored: Vec<StoredRun>) -> Result<IterationOutcome> {
        if stored.is_empty()
            && let Some(observer) = self.observer.as_mut()
        {
            observer.started(self.target)?;
        }
        let x0 = self.strategy.initial_drive(&self.aim(1))?;
        let mut x = self.band_limited(&x0);
        let mut run = 0;
        for s in stored {
            run += 1;
            let stop = self.absorb(run, &s.drive, &s.response, s.response_true.as_deref())?;
            // The stored drive is the clipped one: samples at the limit were clipped.
            let at_limit =
                self.config.drive_limit.map_or(0, |l| s.drive.iter().flatten().filter(|v| v.abs() >= l).count());
            self.runs.last_mut().expect("absorbed").clipped_samples = at_limit;
            self.report_progress();
            if let Some(stop) = stop {
                return self.finish(stop);
            }
            match self.step_after(run, &s.drive, &s.response)? {
                Some(next) => x = next,
                None => return self.finish(StopReason::Failed("non-finite drive update".into())),
            }
        }
        while run < self.config.max_runs {
            run += 1;
            if let Some(signal) = stop::requested() {
                return self.interrupted(signal, run);
            }
            let clipped = self.clip(&mut x);
            let y_true = match self.system.run(&x, self.config.mode) {
                Ok(y) => y,
                Err(Error::Interrupted(signal)) => return self.interrupted(signal, run),
                Err(Error::Numeric(msg)) if self.best.is_some() => {
                    return self.finish(StopReason::Failed(format!("run {run}: {msg}")));
                }
                // A drive the rig refuses (its limits cannot be met, e.g. a periodic record's
                // wrap beyond the rate limit) ends a diverging iteration, keeping the best drive.
                Err(Error::InvalidArgument(msg)) if self.best.is_some() => {
                    return self.finish(StopReason::DriveRefused(format!("run {run}: {msg}")));
                }
                Err(Error::System(e)) if e.run_failed && self.best.is_some() => {
                    return self.finish(StopReason::FmuFailed(format!("run {run}: {e}")));
                }
                Err(e) => return Err(e),
            };
            if y_true.iter().flatten().any(|v| !v.is_finite()) {
                if self.best.is_some() {
                    return self.finish(StopReason::Failed(format!("run {run}: non-finite response")));
                }
                return Err(Error::Numeric(format!("run {run}: the system returned a non-finite response")));
            }
            let (y, y_true) = match self.config.noise {
                Some(noise) => {
                    let mut y = y_true.clone();
                    for (c, yc) in y.iter_mut().enumerate() {
                        add_record_noise(self.noise_sigmas[c], noise.seed, run as u64 + ((c as u64) << 20), yc);
                    }
                    (y, Some(y_true))
                }
                None => (y_true, None),
            };
            if let Some(observer) = self.observer.as_mut() {
                observer.played(run, &x, &y, y_true.as_deref())?;
            }
            let stop = self.absorb(run, &x, &y, y_true.as_deref())?;
            self.runs.last_mut().expect("absorbed").clipped_samples = clipped;
            if let Some(observer) = self.observer.as_mut() {
                observer.committed(&self.runs)?;
            }
            self.report_progress();
            if let Some(stop) = stop {
                return self.finish(stop);
            }
            if run == self.config.max_runs {
                break;
            }
            match self.step_after(run, &x, &y)? {
                Some(next) => x = next,
                None => return self.finish(StopReason::Failed("non-finite drive update".into())),
            }
        }
        self.finish(StopReason::MaxRuns)
    }

    fn report_progress(&mut self) {
        if let (Some(progress), Some(last)) = (self.progress.as_mut(), self.runs.last()) {
            progress(last);
        }
    }

    /// Clips every drive channel to the limit, returning how many samples were clipped.
    fn clip(&self, x: &mut [Vec<f64>]) -> usize {
        let Some(limit) = self.config.drive_limit else { return 0 };
        let mut clipped = 0;
        for v in x.iter_mut().flatten() {
            if v.abs() > limit {
                *v = v.signum() * limit;
                clipped += 1;
            }
        }
        clipped
    }

    /// Records a completed run, lets the strategy learn from it and decides whether to stop.
    fn absorb(
        &mut self,
        run: usize,
        x: &[Vec<f64>],
        y: &[Vec<f64>],
        y_true: Option<&[Vec<f64>]>,
    ) -> Result<Option<StopReason>> {
        let (error, channel_errors) = channel_errors(self.target, &self.target_norms, y);
        let true_error = y_true.map(|t| self::channel_errors(self.target, &self.target_norms, t).0);
        let previous = self.runs.last().map_or(1.0, |r| r.error);
        self.runs.push(RunRecord {
            run,
            error,
            channel_errors,
            true_error,
            clipped_samples: 0,
            gain: 0.0,
            band_gains: Vec::new(),
        });
        let seen = self.seen(y);
        self.strategy.observe(x, &seen)?;
        if self.band_gains.is_some() {
            let e = self.error_towards(run, y);
            if let Some(g) = self.band_gains.as_mut() {
                g.observe(&e, &self.target_norms);
            }
        }
        if self.best.as_ref().is_none_or(|b| error < b.error) {
            self.best = Some(Best { run, error, drive: x.to_vec(), response: y.to_vec() });
            // Only a drive better than the zero drive (run 0, 100%) is a result worth keeping.
            if let Some(observer) = self.observer.as_mut().filter(|_| error < 1.0) {
                observer.best_drive(run, x)?;
            }
        }
        // Near the noise floor the measured error only fluctuates; growth there is no divergence.
        let above_floor = error > NOISE_FLOOR_MARGIN * self.noise_floor;
        self.growing = if error > previous && above_floor { self.growing + 1 } else { 0 };
        Ok(if error < self.config.tolerance {
            Some(StopReason::Converged)
        } else if self.growing >= self.config.divergence_runs {
            Some(StopReason::Diverged { growing_runs: self.growing })
        } else {
            None
        })
    }

    /// The next drive after run `run` (drive x, response y), or None when the step is not finite.
    fn step_after(&mut self, run: usize, x: &[Vec<f64>], y: &[Vec<f64>]) -> Result<Option<Channels>> {
        let next = match self.config.gain_policy {
            GainPolicy::Fixed => self.next_drive(run, x, y)?,
            GainPolicy::Backtracking { min_gain } => {
                let best = self.best.as_ref().expect("a run was absorbed");
                if best.run == run {
                    self.gain = (2.0 * self.gain).min(self.config.gain);
                    self.next_drive(run, x, y)?
                } else {
                    // Rejected: step again from the best drive with a shorter step. Observing the
                    // best run again gives the strategy the Jacobian there (and Broyden one more
                    // secant pair, rejected run → best run).
                    self.gain = (0.5 * self.gain).max(min_gain);
                    let (bx, by) = (best.drive.clone(), best.response.clone());
                    let seen = self.seen(&by);
                    self.strategy.observe(&bx, &seen)?;
                    self.next_drive(run, &bx, &by)?
                }
            }
            GainPolicy::PerBand { .. } => self.next_drive(run, x, y)?,
        };
        let last = self.runs.last_mut().expect("absorbed");
        match &self.band_gains {
            Some(g) => {
                last.gain = g.mean_gain();
                last.band_gains = g.gains().to_vec();
            }
            None => last.gain = self.gain,
        }
        Ok(next)
    }

    /// The target of run `run`: the full target, or its continuation level.
    fn aim(&self, run: usize) -> Channels {
        let level = self.config.level(run);
        self.target.iter().map(|t| t.iter().map(|v| level * v).collect()).collect()
    }

    /// The error of response `y` towards what run `run` aimed at.
    fn error_towards(&self, run: usize, y: &[Vec<f64>]) -> Channels {
        let level = self.config.level(run);
        self.target.iter().zip(y).map(|(d, v)| d.iter().zip(v).map(|(a, b)| level * a - b).collect()).collect()
    }

    /// The response as an update sees it: limited to the drive band's harmonics when
    /// `band_limited_update` is on.
    fn seen<'y>(&mut self, y: &'y [Vec<f64>]) -> Cow<'y, [Vec<f64>]> {
        match self.harmonics.as_mut() {
            Some(h) => Cow::Owned(y.iter().map(|c| h.apply(c)).collect()),
            None => Cow::Borrowed(y),
        }
    }

    /// x + λ P Bₙ⁻¹ (y^D − y) after run `run`, y^D the next run's aim, or None when the step is
    /// not finite.
    fn next_drive(&mut self, run: usize, x: &[Vec<f64>], y: &[Vec<f64>]) -> Result<Option<Channels>> {
        let seen = self.seen(y);
        let mut e = self.error_towards(run + 1, &seen);
        if self.config.band_limited_update {
            e = self.band_limited(&e);
        }
        let direction = self.strategy.direction(&e)?;
        let p: Channels = match self.band_gains.as_mut() {
            Some(g) => direction.iter().map(|d| g.apply(d)).collect(),
            None => {
                let gain = self.gain;
                self.band_limited(&direction).into_iter().map(|c| c.into_iter().map(|v| gain * v).collect()).collect()
            }
        };
        if p.iter().flatten().any(|v| !v.is_finite()) {
            return Ok(None);
        }
        Ok(Some(x.iter().zip(&p).map(|(xc, pc)| xc.iter().zip(pc).map(|(xi, pi)| xi + pi).collect()).collect()))
    }

    /// Stopped by `signal` before run `run` completed: an outcome once a run has completed,
    /// else the interruption as an error.
    fn interrupted(self, signal: Signal, run: usize) -> Result<IterationOutcome> {
        if self.best.is_none() {
            return Err(Error::Interrupted(signal));
        }
        self.finish(StopReason::Interrupted { signal, run })
    }

    fn finish(self, stop: StopReason) -> Result<IterationOutcome> {
        let best = self.best.ok_or_else(|| Error::Numeric("no run completed".into()))?;
        Ok(IterationOutcome {
            strategy: self.strategy.name(),
            gain_policy: self.config.gain_policy,
            runs: self.runs,
            stop,
            best_run: best.run,
            best_drive: best.drive,
            best_response: best.response,
        })
    }
}
