//! The paper's target: the rig's response to band-limited periodic noise (DESIGN.md).

use crate::error::{Error, Result};
use runner_core::signal::{Band, PeriodicNoise, RandomSpec, signal_rng};
use runner_core::system::{RunMode, System};

/// A target response and the drive that made it (kept for checking).
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// `drive[channel][sample]`
    pub drive: Vec<Vec<f64>>,
    /// `response[channel][sample]`
    pub response: Vec<Vec<f64>>,
}

/// Drives every input channel with its own realisation of white periodic noise over `band` at
/// drive rms `rms` (channel after channel from one generator seeded `seed`) and returns the
/// response in `mode`. The noise is exactly periodic over `n` samples.
pub fn make_target(
    system: &mut dyn System,
    n: usize,
    band: Band,
    rms: f64,
    seed: u64,
    mode: RunMode,
) -> Result<Target> {
    let mut rng = signal_rng(seed);
    noise_target(system, n, band, rms, mode, |generator, _| generator.generate(&mut rng))
}

/// Drives input channel c with white periodic noise over `band` at rms `rms` seeded
/// `seed + c` (so adding a channel does not change the others) and returns the response.
pub fn make_target_per_channel(
    system: &mut dyn System,
    n: usize,
    band: Band,
    rms: f64,
    seed: u64,
    mode: RunMode,
) -> Result<Target> {
    noise_target(system, n, band, rms, mode, |generator, c| generator.generate(&mut signal_rng(seed + c as u64)))
}

/// The checks and the run both targets share; `draw` makes channel c's drive.
fn noise_target(
    system: &mut dyn System,
    n: usize,
    band: Band,
    rms: f64,
    mode: RunMode,
    mut draw: impl FnMut(&mut PeriodicNoise, usize) -> Vec<f64>,
) -> Result<Target> {
    if !(rms > 0.0 && rms.is_finite()) {
        return Err(Error::invalid(format!("target drive rms must be positive, got {rms}")));
    }
    band.check_nyquist(system.sample_rate())?;
    let mut generator = PeriodicNoise::new(n, system.sample_rate(), &RandomSpec::white(band.lo, band.hi, rms))?;
    let drive: Vec<Vec<f64>> = (0..system.n_inputs()).map(|c| draw(&mut generator, c)).collect();
    let response = system.run(&drive, mode)?;
    Ok(Target { drive, response })
}
