//! FRF measurement on a [`System`], the way a spectral analyser on a rig does it.

use super::cross_spectra::CrossSpectra;
use super::spectra::Frf;
use super::welch::{WelchConfig, welch};
use crate::error::{Error, Result};
use crate::signal::{MeasurementNoise, NoiseSource, PeriodicNoise, RandomSpec, Window, signal_rng};
use crate::system::{RunMode, System};

/// How frames are obtained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrfMode {
    /// A new periodic realisation per frame, run to periodic steady state with `lead_in`
    /// discarded periods; frames are leakage-free, so no window.
    PeriodicRandom { lead_in: usize },
    /// One long random record run from rest; the first `settle` samples are dropped (start-up
    /// transient), the rest is split into Hann-windowed frames with the given overlap.
    ContinuousRandom { overlap: f64, settle: usize },
}

/// Everything an FRF measurement needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrfConfig {
    /// Excitation band, rms and spectral shape.
    pub excitation: RandomSpec,
    /// Samples per frame (N).
    pub frame_len: usize,
    /// Frames averaged (M).
    pub frames: usize,
    pub mode: FrfMode,
    /// Seed of the excitation generator.
    pub seed: u64,
    /// Measurement noise added to the response, with its own seed.
    pub noise: Option<MeasurementNoise>,
    /// Drive channel excited (others are held at zero) and response channel measured.
    pub input: usize,
    pub output: usize,
}

impl Default for FrfConfig {
    /// The paper setup at low amplitude: 0.1–5 Hz white, rms 0.1, N = 2048, 10 periodic frames.
    fn default() -> FrfConfig {
        FrfConfig {
            excitation: RandomSpec::white(0.1, 5.0, 0.1),
            frame_len: 2048,
            frames: 10,
            mode: FrfMode::PeriodicRandom { lead_in: 1 },
            seed: 1,
            noise: None,
            input: 0,
            output: 0,
        }
    }
}

impl FrfConfig {
    fn check(&self, system: &dyn System) -> Result<()> {
        if self.frames == 0 {
            return Err(Error::invalid("FRF frames must be at least 1, got 0"));
        }
        if self.input >= system.n_inputs() {
            return Err(Error::invalid(format!(
                "FRF drive channel {} does not exist (system has {} inputs)",
                self.input,
                system.n_inputs()
            )));
        }
        if self.output >= system.n_outputs() {
            return Err(Error::invalid(format!(
                "FRF response channel {} does not exist (system has {} outputs)",
                self.output,
                system.n_outputs()
            )));
        }
        Ok(())
    }
}

/// Measures the FRF from drive channel `cfg.input` to response channel `cfg.output`.
pub fn measure(system: &mut dyn System, cfg: &FrfConfig) -> Result<Frf> {
    cfg.check(system)?;
    let fs = system.sample_rate();
    let mut rng = signal_rng(cfg.seed);
    let mut noise = cfg.noise.as_ref().map(NoiseSource::new).transpose()?;
    let n_inputs = system.n_inputs();
    let band = Some(cfg.excitation.band);
    match cfg.mode {
        FrfMode::PeriodicRandom { lead_in } => {
            let mut generator = PeriodicNoise::new(cfg.frame_len, fs, &cfg.excitation)?;
            let mut acc = CrossSpectra::new(cfg.frame_len, Window::Rectangular)?;
            let mut drive = vec![vec![0.0; cfg.frame_len]; n_inputs];
            for _ in 0..cfg.frames {
                generator.fill(&mut rng, &mut drive[cfg.input])?;
                let mut response = system.run(&drive, RunMode::Periodic { lead_in })?;
                let y = take_channel(&mut response, cfg.output, cfg.frame_len)?;
                if let Some(noise) = noise.as_mut() {
                    noise.add(y);
                }
                acc.add(&drive[cfg.input], y)?;
            }
            acc.finish(fs, band)
        }
        FrfMode::ContinuousRandom { overlap, settle } => {
            let welch_cfg = WelchConfig { frame_len: cfg.frame_len, overlap, window: Window::Hann };
            let len = settle + welch_cfg.record_len(cfg.frames)?;
            let mut generator = PeriodicNoise::new(len, fs, &cfg.excitation)?;
            let mut drive = vec![vec![0.0; len]; n_inputs];
            generator.fill(&mut rng, &mut drive[cfg.input])?;
            let mut response = system.run(&drive, RunMode::Transient)?;
            let y = &mut take_channel(&mut response, cfg.output, len)?[settle..];
            if let Some(noise) = noise.as_mut() {
                noise.add(y);
            }
            welch(&drive[cfg.input][settle..], y, fs, &welch_cfg, band)
        }
    }
}

fn take_channel(response: &mut [Vec<f64>], channel: usize, len: usize) -> Result<&mut [f64]> {
    match response.get_mut(channel) {
        Some(y) if y.len() == len => Ok(y),
        Some(y) => Err(Error::Numeric(format!(
            "system returned {} samples on response channel {channel}, expected {len}",
            y.len()
        ))),
        None => Err(Error::Numeric(format!("system returned no response channel {channel}"))),
    }
}
