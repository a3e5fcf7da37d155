//! The one iteration loop (paper eqs. 4–8) shared by every strategy.
//!
//! Run n applies x⁽ⁿ⁻¹⁾ (run 1 applies x⁽⁰⁾), measures y⁽ⁿ⁾ and its error |y^D − y|/|y^D|;
//! the next drive is x⁽ⁿ⁾ = x⁽ⁿ⁻¹⁾ + λ P p with p = Bₙ⁻¹(y^D − y⁽ⁿ⁾) and P the band-pass to the
//! target band (DESIGN.md note 2). Run 0 is the zero drive: zero response, error 100%.

use std::path::PathBuf;

use super::noise::{add_record_noise, noise_sigma};
use super::records::{RunFiles, column, read_columns, write_columns};
use super::strategy::Strategy;
use crate::circulant::BandLimiter;
use crate::error::{Error, Result};
use crate::signal::{Band, MeasurementNoise};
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
    /// Peak drive magnitude; the drive is clipped to ±limit before every run.
    pub drive_limit: Option<f64>,
    /// Stop once the error has grown this many runs in a row. With measurement noise, runs whose
    /// error is within 1.5× the noise floor (the error a perfect drive would show) do not count.
    pub divergence_runs: usize,
    /// Measurement noise added to each response (stream = run number of `seed`). Its level is
    /// relative to the target's rms unless `reference_rms` is given (the paper's convention).
    pub noise: Option<MeasurementNoise>,
    /// Where per-run records go; required for [`resume`].
    pub out_dir: Option<PathBuf>,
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
            out_dir: None,
        }
    }
}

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

#[derive(Clone, Debug, PartialEq)]
pub enum StopReason {
    Converged,
    MaxRuns,
    /// The error grew for this many consecutive runs.
    Diverged {
        growing_runs: usize,
    },
    /// A run or the next step failed numerically (non-finite response or step).
    Failed(String),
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

/// Iterates from x⁽⁰⁾. Any records already in `out_dir` are overwritten.
pub fn iterate(
    system: &mut dyn System,
    target: &[f64],
    strategy: &mut dyn Strategy,
    config: &IterationConfig,
) -> Result<IterationOutcome> {
    Engine::new(system, target, strategy, config)?.run(Vec::new())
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
    let mut engine = Engine::new(system, target, strategy, config)?;
    engine.progress = Some(progress);
    engine.run(Vec::new())
}

/// [`resume`], calling `progress` after every run, replayed ones included.
pub fn resume_with_progress(
    system: &mut dyn System,
    target: &[f64],
    strategy: &mut dyn Strategy,
    config: &IterationConfig,
    progress: &mut dyn FnMut(&RunRecord),
) -> Result<IterationOutcome> {
    let mut engine = Engine::new(system, target, strategy, config)?;
    engine.progress = Some(progress);
    let files = engine.files.as_ref().ok_or_else(|| Error::invalid("resume needs an output directory"))?;
    let stored = load_runs(files, target, config.noise.is_some())?;
    engine.run(stored)
}

/// Continues an iteration from the last completed run recorded in `config.out_dir`.
///
/// The strategy's state (Broyden's rank-one terms, sysid's last response) is rebuilt by
/// replaying the stored drives and responses through [`Strategy::observe`]: the records are
/// exact, so the resumed iteration is bit-identical to an uninterrupted one.
pub fn resume(
    system: &mut dyn System,
    target: &[f64],
    strategy: &mut dyn Strategy,
    config: &IterationConfig,
) -> Result<IterationOutcome> {
    let engine = Engine::new(system, target, strategy, config)?;
    let files = engine.files.as_ref().ok_or_else(|| Error::invalid("resume needs an output directory"))?;
    let stored = load_runs(files, target, config.noise.is_some())?;
    engine.run(stored)
}

struct StoredRun {
    drive: Vec<f64>,
    response: Vec<f64>,
    response_true: Option<Vec<f64>>,
}

fn load_runs(files: &RunFiles, target: &[f64], noisy: bool) -> Result<Vec<StoredRun>> {
    let path = files.target();
    let (h, mut c) = read_columns(&path)?;
    if column(&path, &h, &mut c, "target")? != target {
        return Err(Error::invalid(format!("resume: the target differs from the one recorded in {}", path.display())));
    }
    let path = files.convergence();
    let (h, mut c) = read_columns(&path)?;
    let completed = column(&path, &h, &mut c, "run")?.into_iter().filter(|&r| r >= 1.0).count();
    if h.iter().any(|x| x == "true_error_percent") != noisy {
        return Err(Error::invalid(format!(
            "resume: {} was recorded {} measurement noise, but the iteration is configured {}",
            path.display(),
            if noisy { "without" } else { "with" },
            if noisy { "with" } else { "without" }
        )));
    }
    (1..=completed)
        .map(|run| {
            let dpath = files.drive(run);
            let (h, mut c) = read_columns(&dpath)?;
            let drive = column(&dpath, &h, &mut c, "drive")?;
            let rpath = files.response(run);
            let (h, mut c) = read_columns(&rpath)?;
            let response = column(&rpath, &h, &mut c, "response")?;
            let response_true = if noisy { Some(column(&rpath, &h, &mut c, "response_true")?) } else { None };
            if drive.len() != target.len() || response.len() != target.len() {
                return Err(Error::invalid(format!(
                    "resume: run {run} records have {} and {} samples, the target {}",
                    drive.len(),
                    response.len(),
                    target.len()
                )));
            }
            Ok(StoredRun { drive, response, response_true })
        })
        .collect()
}

/// Growth of the measured error below this multiple of the noise floor is not counted as divergence.
const NOISE_FLOOR_MARGIN: f64 = 1.5;

struct Best {
    run: usize,
    error: f64,
    drive: Vec<f64>,
    response: Vec<f64>,
}

struct Engine<'a> {
    /// Sample times of the record, the first column of every record file.
    time: Vec<f64>,
    system: &'a mut dyn System,
    target: &'a [f64],
    target_norm: f64,
    /// Noise standard deviation (0 without noise).
    noise_sigma: f64,
    /// Expected measured error of a perfect drive: noise σ √N / |y^D|.
    noise_floor: f64,
    strategy: &'a mut dyn Strategy,
    config: &'a IterationConfig,
    band: BandLimiter,
    files: Option<RunFiles>,
    runs: Vec<RunRecord>,
    best: Option<Best>,
    growing: usize,
    gain: f64,
    progress: Option<&'a mut dyn FnMut(&RunRecord)>,
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn fractional_error(target: &[f64], target_norm: f64, y: &[f64]) -> f64 {
    let e2: f64 = target.iter().zip(y).map(|(d, v)| (d - v) * (d - v)).sum();
    e2.sqrt() / target_norm
}

impl<'a> Engine<'a> {
    fn new(
        system: &'a mut dyn System,
        target: &'a [f64],
        strategy: &'a mut dyn Strategy,
        config: &'a IterationConfig,
    ) -> Result<Engine<'a>> {
        if system.n_inputs() != 1 || system.n_outputs() != 1 {
            return Err(Error::invalid(format!(
                "iteration supports one drive and one response channel, the system has {} and {}",
                system.n_inputs(),
                system.n_outputs()
            )));
        }
        let n = target.len();
        if strategy.record_len() != n {
            return Err(Error::invalid(format!(
                "the {} strategy was built for {} samples, the target has {n}",
                strategy.name(),
                strategy.record_len()
            )));
        }
        if target.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid("the target contains non-finite samples"));
        }
        let target_norm = norm(target);
        if target_norm == 0.0 {
            return Err(Error::invalid("the target is identically zero"));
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
        config.band.check_nyquist(system.sample_rate())?;
        let band = BandLimiter::new(config.band, n, system.sample_rate())?;
        let noise_sigma = config.noise.as_ref().map_or(Ok(0.0), |z| noise_sigma(z, target))?;
        let files = config.out_dir.as_deref().map(RunFiles::create).transpose()?;
        let time = (0..n).map(|i| i as f64 / system.sample_rate()).collect();
        Ok(Engine {
            time,
            system,
            target,
            target_norm,
            noise_sigma,
            noise_floor: noise_sigma * (n as f64).sqrt() / target_norm,
            strategy,
            config,
            band,
            files,
            runs: Vec::new(),
            best: None,
            growing: 0,
            gain: config.gain,
            progress: None,
        })
    }

    fn run(mut self, stored: Vec<StoredRun>) -> Result<IterationOutcome> {
        if stored.is_empty()
            && let Some(files) = &self.files
        {
            write_columns(&files.target(), &["time", "target"], &[&self.time, self.target])?;
            self.write_convergence()?;
        }
        let x0 = self.strategy.initial_drive(self.target)?;
        let mut x = self.band.apply(&x0);
        let mut run = 0;
        for s in stored {
            run += 1;
            let stop = self.absorb(run, &s.drive, &s.response, s.response_true.as_deref())?;
            // The stored drive is the clipped one: samples at the limit were clipped.
            let at_limit = self.config.drive_limit.map_or(0, |l| s.drive.iter().filter(|v| v.abs() >= l).count());
            self.runs.last_mut().expect("absorbed").clipped_samples = at_limit;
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
            let clipped = self.clip(&mut x);
            let y_true = match self.system.run(std::slice::from_ref(&x), self.config.mode) {
                Ok(mut y) => y.swap_remove(0),
                Err(Error::Numeric(msg)) if self.best.is_some() => {
                    return self.finish(StopReason::Failed(format!("run {run}: {msg}")));
                }
                // A drive the rig refuses (its limits cannot be met, e.g. a periodic record's
                // wrap beyond the rate limit) ends a diverging iteration, keeping the best drive.
                Err(Error::InvalidArgument(msg)) if self.best.is_some() => {
                    return self.finish(StopReason::Failed(format!("run {run}: the rig refused the drive: {msg}")));
                }
                Err(e) => return Err(e),
            };
            if y_true.iter().any(|v| !v.is_finite()) {
                if self.best.is_some() {
                    return self.finish(StopReason::Failed(format!("run {run}: non-finite response")));
                }
                return Err(Error::Numeric(format!("run {run}: the system returned a non-finite response")));
            }
            let (y, y_true) = match self.config.noise {
                Some(noise) => {
                    let mut y = y_true.clone();
                    add_record_noise(self.noise_sigma, noise.seed, run as u64, &mut y);
                    (y, Some(y_true))
                }
                None => (y_true, None),
            };
            if let Some(files) = &self.files {
                write_columns(&files.drive(run), &["time", "drive"], &[&self.time, &x])?;
                match &y_true {
                    Some(t) => write_columns(
                        &files.response(run),
                        &["time", "response", "response_true"],
                        &[&self.time, &y, t],
                    )?,
                    None => write_columns(&files.response(run), &["time", "response"], &[&self.time, &y])?,
                }
            }
            let stop = self.absorb(run, &x, &y, y_true.as_deref())?;
            self.runs.last_mut().expect("absorbed").clipped_samples = clipped;
            self.write_convergence()?;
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

    /// Clips the drive to the limit, returning how many samples were clipped.
    fn clip(&self, x: &mut [f64]) -> usize {
        let Some(limit) = self.config.drive_limit else { return 0 };
        let mut clipped = 0;
        for v in x.iter_mut() {
            if v.abs() > limit {
                *v = v.signum() * limit;
                clipped += 1;
            }
        }
        clipped
    }

    /// Records a completed run, lets the strategy learn from it and decides whether to stop.
    fn absorb(&mut self, run: usize, x: &[f64], y: &[f64], y_true: Option<&[f64]>) -> Result<Option<StopReason>> {
        let error = fractional_error(self.target, self.target_norm, y);
        let true_error = y_true.map(|t| fractional_error(self.target, self.target_norm, t));
        let previous = self.runs.last().map_or(1.0, |r| r.error);
        self.runs.push(RunRecord { run, error, true_error, clipped_samples: 0, gain: 0.0 });
        if let Some(progress) = self.progress.as_mut() {
            progress(self.runs.last().expect("just pushed"));
        }
        self.strategy.observe(x, y)?;
        if self.best.as_ref().is_none_or(|b| error < b.error) {
            self.best = Some(Best { run, error, drive: x.to_vec(), response: y.to_vec() });
            if let Some(files) = &self.files {
                write_columns(&files.best_drive(), &["time", "drive"], &[&self.time, x])?;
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
    fn step_after(&mut self, run: usize, x: &[f64], y: &[f64]) -> Result<Option<Vec<f64>>> {
        let next = match self.config.gain_policy {
            GainPolicy::Fixed => self.next_drive(x, y)?,
            GainPolicy::Backtracking { min_gain } => {
                let best = self.best.as_ref().expect("a run was absorbed");
                if best.run == run {
                    self.gain = (2.0 * self.gain).min(self.config.gain);
                    self.next_drive(x, y)?
                } else {
                    // Rejected: step again from the best drive with a shorter step. Observing the
                    // best run again gives the strategy the Jacobian there (and Broyden one more
                    // secant pair, rejected run → best run).
                    self.gain = (0.5 * self.gain).max(min_gain);
                    let (bx, by) = (best.drive.clone(), best.response.clone());
                    self.strategy.observe(&bx, &by)?;
                    self.next_drive(&bx, &by)?
                }
            }
        };
        self.runs.last_mut().expect("absorbed").gain = self.gain;
        Ok(next)
    }

    /// x + λ P Bₙ⁻¹ (y^D − y), or None when the step is not finite.
    fn next_drive(&mut self, x: &[f64], y: &[f64]) -> Result<Option<Vec<f64>>> {
        let e: Vec<f64> = self.target.iter().zip(y).map(|(d, v)| d - v).collect();
        let p = self.band.apply(&self.strategy.direction(&e)?);
        if p.iter().any(|v| !v.is_finite()) {
            return Ok(None);
        }
        Ok(Some(x.iter().zip(&p).map(|(xi, pi)| xi + self.gain * pi).collect()))
    }

    fn write_convergence(&self) -> Result<()> {
        let Some(files) = &self.files else { return Ok(()) };
        let runs: Vec<f64> = std::iter::once(0.0).chain(self.runs.iter().map(|r| r.run as f64)).collect();
        let err: Vec<f64> = std::iter::once(100.0).chain(self.runs.iter().map(|r| 100.0 * r.error)).collect();
        if self.config.noise.is_some() {
            let t: Vec<f64> = std::iter::once(100.0)
                .chain(self.runs.iter().map(|r| 100.0 * r.true_error.unwrap_or(f64::NAN)))
                .collect();
            write_columns(&files.convergence(), &["run", "error_percent", "true_error_percent"], &[&runs, &err, &t])
        } else {
            write_columns(&files.convergence(), &["run", "error_percent"], &[&runs, &err])
        }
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
