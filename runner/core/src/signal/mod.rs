//! Excitation signals, measurement noise and windows for rig measurements.

mod band;
mod measurement_noise;
mod power_band;
mod random;
mod record_noise;
mod rng;
mod sine;
mod window;
mod wrap;

pub use band::Band;
pub use measurement_noise::{MeasurementNoise, NoiseSource};
pub use power_band::PowerSpectrum;
pub use random::{PeriodicNoise, RandomSpec, Spectrum};
pub use record_noise::{IDENT_STREAM_BASE, add_record_noise, noise_sigma};
pub use rng::{SignalRng, signal_rng};
pub use sine::{Sweep, sine, swept_sine};
pub use window::{Window, hann};
pub use wrap::wrap_mismatch;

/// Root-mean-square value of a record (0 for an empty one).
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

#[cfg(test)]
mod tests {
    #[test]
    fn rms_of_constant_and_empty() {
        assert_eq!(super::rms(&[]), 0.0);
        assert!((super::rms(&[-2.0, 2.0, 2.0]) - 2.0).abs() < 1e-15);
    }
}
