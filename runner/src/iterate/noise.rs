//! Seeded measurement noise added to responses in studies (paper section 6).
//!
//! Each record gets its own ChaCha stream derived from (seed, stream), so a resumed iteration
//! draws exactly the noise an uninterrupted one would, without storing generator state.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::error::{Error, Result};

/// Streams at or above this are used by identification runs, below it by iteration runs,
/// so the same seed never gives two records the same noise.
pub const IDENT_STREAM_BASE: u64 = 1 << 32;

/// White Gaussian measurement noise of standard deviation `sigma` (response units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasurementNoise {
    pub sigma: f64,
    pub seed: u64,
}

impl MeasurementNoise {
    /// The paper's convention: the noise level is the rms of the noise over the rms of the target.
    pub fn relative_to(level: f64, target: &[f64], seed: u64) -> Result<MeasurementNoise> {
        if !(level >= 0.0 && level.is_finite()) {
            return Err(Error::invalid(format!("noise level must be a non-negative number, got {level}")));
        }
        Ok(MeasurementNoise { sigma: level * rms(target), seed })
    }

    /// Adds this noise, drawn from stream `stream`, to `y`.
    pub fn add_to(&self, stream: u64, y: &mut [f64]) {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(stream);
        for v in y {
            let z: f64 = rng.sample(StandardNormal);
            *v += self.sigma * z;
        }
    }
}

pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_has_requested_rms_and_is_reproducible_per_stream() {
        let target: Vec<f64> = (0..20000).map(|i| (i as f64 * 0.01).sin() * 2.0).collect();
        let noise = MeasurementNoise::relative_to(0.05, &target, 7).unwrap();
        let mut a = vec![0.0; 20000];
        noise.add_to(3, &mut a);
        let ratio = rms(&a) / rms(&target);
        assert!((ratio - 0.05).abs() < 0.002, "ratio {ratio}");
        let mut b = vec![0.0; 20000];
        noise.add_to(3, &mut b);
        assert_eq!(a, b);
        let mut c = vec![0.0; 20000];
        noise.add_to(4, &mut c);
        assert_ne!(a, c);
        assert!(MeasurementNoise::relative_to(-1.0, &target, 0).is_err());
    }
}
