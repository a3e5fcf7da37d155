//! Seeded measurement noise per record (paper section 6), configured by
//! [`crate::signal::MeasurementNoise`].
//!
//! Each record draws from its own ChaCha stream (seed, stream), so a resumed iteration adds
//! exactly the noise an uninterrupted one would, with no generator state to store.

use rand_distr::{Distribution, StandardNormal};

use crate::error::{Error, Result};
use crate::signal::{MeasurementNoise, rms, signal_rng};

/// Streams at or above this are used by identification runs, below it by iteration runs,
/// so the same seed never gives two records the same noise.
pub const IDENT_STREAM_BASE: u64 = 1 << 32;

/// The noise standard deviation: `level · reference_rms`, or `level · rms(reference)` when the
/// configuration gives no absolute reference.
pub fn noise_sigma(noise: &MeasurementNoise, reference: &[f64]) -> Result<f64> {
    if !(noise.level >= 0.0 && noise.level.is_finite()) {
        return Err(Error::invalid(format!("noise level must be non-negative, got {}", noise.level)));
    }
    match noise.reference_rms {
        Some(r) if !(r > 0.0 && r.is_finite()) => {
            Err(Error::invalid(format!("noise reference rms must be positive, got {r}")))
        }
        Some(r) => Ok(noise.level * r),
        None => Ok(noise.level * rms(reference)),
    }
}

/// Adds white Gaussian noise of standard deviation `sigma` from stream `stream` of `seed` to `y`.
pub fn add_record_noise(sigma: f64, seed: u64, stream: u64, y: &mut [f64]) {
    let mut rng = signal_rng(seed);
    rng.set_stream(stream);
    for v in y {
        let z: f64 = StandardNormal.sample(&mut rng);
        *v += sigma * z;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_has_requested_rms_and_is_reproducible_per_stream() {
        let target: Vec<f64> = (0..20000).map(|i| (i as f64 * 0.01).sin() * 2.0).collect();
        let cfg = MeasurementNoise { level: 0.05, seed: 7, reference_rms: None };
        let sigma = noise_sigma(&cfg, &target).unwrap();
        let mut a = vec![0.0; 20000];
        add_record_noise(sigma, 7, 3, &mut a);
        let ratio = rms(&a) / rms(&target);
        assert!((ratio - 0.05).abs() < 0.002, "ratio {ratio}");
        let mut b = vec![0.0; 20000];
        add_record_noise(sigma, 7, 3, &mut b);
        assert_eq!(a, b);
        let mut c = vec![0.0; 20000];
        add_record_noise(sigma, 7, 4, &mut c);
        assert_ne!(a, c);
        assert_eq!(noise_sigma(&MeasurementNoise { reference_rms: Some(2.0), ..cfg }, &target).unwrap(), 0.1);
        assert!(noise_sigma(&MeasurementNoise { level: -1.0, ..cfg }, &target).is_err());
        assert!(noise_sigma(&MeasurementNoise { reference_rms: Some(0.0), ..cfg }, &target).is_err());
    }
}
