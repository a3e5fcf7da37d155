//! White measurement noise added to simulated responses, as in the paper's noise studies.

use rand_distr::{Distribution, StandardNormal};

use super::rng::{SignalRng, signal_rng};
use crate::error::{Error, Result};

/// Noise level as the paper defines it: noise rms / reference response rms.
///
/// With `reference_rms: None` the reference is the clean response record the noise is added to
/// (each record gets `level` relative to itself). With `Some(r)` the noise rms is `level · r`
/// absolute, e.g. r = the full-amplitude target's rms, so a low-amplitude measurement sees a
/// larger relative noise, as in the paper ("5% at full amplitude is 30% at the reduced one").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasurementNoise {
    pub level: f64,
    /// Seed of the noise generator, independent of the excitation's.
    pub seed: u64,
    pub reference_rms: Option<f64>,
}

/// A seeded stream of Gaussian white noise at a given level.
pub struct NoiseSource {
    rng: SignalRng,
    level: f64,
    reference_rms: Option<f64>,
}

impl NoiseSource {
    pub fn new(cfg: &MeasurementNoise) -> Result<NoiseSource> {
        if !(cfg.level >= 0.0 && cfg.level.is_finite()) {
            return Err(Error::invalid(format!("noise level must be non-negative, got {}", cfg.level)));
        }
        if let Some(r) = cfg.reference_rms
            && !(r > 0.0 && r.is_finite())
        {
            return Err(Error::invalid(format!("noise reference rms must be positive, got {r}")));
        }
        Ok(NoiseSource { rng: signal_rng(cfg.seed), level: cfg.level, reference_rms: cfg.reference_rms })
    }

    /// Adds noise to `y` in place and returns the noise standard deviation used.
    pub fn add(&mut self, y: &mut [f64]) -> f64 {
        let reference = self.reference_rms.unwrap_or_else(|| super::rms(y));
        let sigma = self.level * reference;
        for v in y.iter_mut() {
            let z: f64 = StandardNormal.sample(&mut self.rng);
            *v += sigma * z;
        }
        sigma
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::rms;

    #[test]
    fn relative_level_matches_and_is_reproducible() {
        let clean: Vec<f64> = (0..20000).map(|i| (i as f64 * 0.01).sin()).collect();
        let cfg = MeasurementNoise { level: 0.05, seed: 11, reference_rms: None };
        let mut a = clean.clone();
        let sigma = NoiseSource::new(&cfg).unwrap().add(&mut a);
        assert!((sigma - 0.05 * rms(&clean)).abs() < 1e-15);
        let noise: Vec<f64> = a.iter().zip(&clean).map(|(x, c)| x - c).collect();
        assert!((rms(&noise) / rms(&clean) - 0.05).abs() < 0.05 * 0.03);
        let mut b = clean.clone();
        NoiseSource::new(&cfg).unwrap().add(&mut b);
        assert_eq!(a, b);
    }

    #[test]
    fn absolute_reference_and_errors() {
        let mut y = vec![0.0; 10];
        let cfg = MeasurementNoise { level: 0.1, seed: 1, reference_rms: Some(2.0) };
        assert!((NoiseSource::new(&cfg).unwrap().add(&mut y) - 0.2).abs() < 1e-15);
        assert!(NoiseSource::new(&MeasurementNoise { level: -0.1, ..cfg }).is_err());
        assert!(NoiseSource::new(&MeasurementNoise { reference_rms: Some(0.0), ..cfg }).is_err());
    }
}
