//! Periodic random noise built in the frequency domain (random-phase multisine).
//!
//! Each realisation has a fixed amplitude spectrum over the band and independent uniform random
//! phases, so it is exactly periodic over its n samples (no leakage, no window needed) and its
//! rms is exact, not only expected.

use std::f64::consts::PI;
use std::ops::RangeInclusive;
use std::sync::Arc;

use num_complex::Complex64;
use rand::Rng;
use rustfft::{Fft, FftPlanner};

use super::band::Band;
use super::rng::SignalRng;
use crate::error::{Error, Result};

/// Shape of the amplitude spectrum inside the band.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spectrum {
    /// Flat amplitude: band-limited white noise.
    White,
    /// Power falling as 1/f (amplitude as 1/√f): pink noise.
    Pink,
}

/// What to generate: band, rms and spectral shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomSpec {
    pub band: Band,
    pub rms: f64,
    pub spectrum: Spectrum,
}

impl RandomSpec {
    /// Band-limited white noise.
    pub fn white(lo: f64, hi: f64, rms: f64) -> RandomSpec {
        RandomSpec { band: Band { lo, hi }, rms, spectrum: Spectrum::White }
    }
}

/// Generator of periodic random records of one length; plans its inverse FFT once and reuses
/// its buffers for every realisation.
pub struct PeriodicNoise {
    amplitude: Vec<f64>,
    bins: RangeInclusive<usize>,
    ifft: Arc<dyn Fft<f64>>,
    spectrum: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl PeriodicNoise {
    /// Validates the spec against n and fs: rms positive, band within Nyquist and covering at
    /// least one DFT bin. DC is never excited (the drive is zero-mean).
    pub fn new(n: usize, fs: f64, spec: &RandomSpec) -> Result<PeriodicNoise> {
        if n < 2 {
            return Err(Error::invalid(format!("random record needs at least 2 samples, got {n}")));
        }
        if !(fs > 0.0 && fs.is_finite()) {
            return Err(Error::invalid(format!("sample rate must be positive, got {fs}")));
        }
        if !(spec.rms > 0.0 && spec.rms.is_finite()) {
            return Err(Error::invalid(format!("excitation rms must be positive and finite, got {}", spec.rms)));
        }
        spec.band.check_nyquist(fs)?;
        let bins = spec.band.bins(n, fs);
        if bins.is_empty() {
            return Err(Error::invalid(format!(
                "band {}..{} Hz contains no DFT bin at resolution {} Hz (n = {n}, fs = {fs} Hz)",
                spec.band.lo,
                spec.band.hi,
                fs / n as f64
            )));
        }
        let df = fs / n as f64;
        let mut amplitude = vec![0.0; n / 2 + 1];
        for l in bins.clone() {
            amplitude[l] = match spec.spectrum {
                Spectrum::White => 1.0,
                Spectrum::Pink => 1.0 / (l as f64 * df).sqrt(),
            };
        }
        // Parseval with the unnormalised inverse DFT: mean(x²) = Σ_k |X_k|² over all n bins.
        let power: f64 = (1..=n / 2)
            .map(|l| {
                let mirrored = if 2 * l == n { 1.0 } else { 2.0 };
                mirrored * amplitude[l] * amplitude[l]
            })
            .sum();
        let scale = spec.rms / power.sqrt();
        amplitude.iter_mut().for_each(|a| *a *= scale);
        let ifft = FftPlanner::new().plan_fft_inverse(n);
        let scratch = vec![Complex64::default(); ifft.get_inplace_scratch_len()];
        Ok(PeriodicNoise { amplitude, bins, ifft, spectrum: vec![Complex64::default(); n], scratch })
    }

    pub fn len(&self) -> usize {
        self.spectrum.len()
    }

    pub fn is_empty(&self) -> bool {
        self.spectrum.is_empty()
    }

    /// The excited DFT bins.
    pub fn bins(&self) -> RangeInclusive<usize> {
        self.bins.clone()
    }

    /// Writes a new realisation into `out` (length n), drawing one phase per excited bin.
    pub fn fill(&mut self, rng: &mut SignalRng, out: &mut [f64]) -> Result<()> {
        let n = self.spectrum.len();
        if out.len() != n {
            return Err(Error::invalid(format!("random record buffer has {} samples, generator makes {n}", out.len())));
        }
        self.spectrum.iter_mut().for_each(|z| *z = Complex64::default());
        for l in self.bins.clone() {
            let a = self.amplitude[l];
            if 2 * l == n {
                // The Nyquist bin of a real signal is real: a random sign.
                self.spectrum[l] = Complex64::new(if rng.random::<bool>() { a } else { -a }, 0.0);
            } else {
                let z = Complex64::from_polar(a, 2.0 * PI * rng.random::<f64>());
                self.spectrum[l] = z;
                self.spectrum[n - l] = z.conj();
            }
        }
        self.ifft.process_with_scratch(&mut self.spectrum, &mut self.scratch);
        for (o, z) in out.iter_mut().zip(&self.spectrum) {
            *o = z.re;
        }
        Ok(())
    }

    /// A new realisation.
    pub fn generate(&mut self, rng: &mut SignalRng) -> Vec<f64> {
        let mut out = vec![0.0; self.spectrum.len()];
        self.fill(rng, &mut out).expect("buffer has the generator's length");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::{rms, signal_rng};

    fn spectrum_of(x: &[f64]) -> Vec<Complex64> {
        let mut z: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
        FftPlanner::new().plan_fft_forward(x.len()).process(&mut z);
        z
    }

    #[test]
    fn white_noise_has_exact_rms_flat_band_and_nothing_outside() {
        let (n, fs) = (2048, 64.0);
        let mut g = PeriodicNoise::new(n, fs, &RandomSpec::white(0.1, 5.0, 0.7)).unwrap();
        let x = g.generate(&mut signal_rng(7));
        assert!((rms(&x) - 0.7).abs() < 1e-12, "rms {}", rms(&x));
        let z = spectrum_of(&x);
        let inside: Vec<f64> = (4..=160).map(|l| z[l].norm()).collect();
        let (lo, hi) = inside.iter().fold((f64::MAX, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
        assert!((hi - lo) / hi < 1e-9, "flat amplitude in band");
        let outside = (0..4).chain(161..=n / 2).map(|l| z[l].norm()).fold(0.0, f64::max);
        assert!(outside < 1e-10 * hi, "leak {outside}");
    }

    #[test]
    fn pink_noise_power_falls_as_one_over_f() {
        let (n, fs) = (1024, 32.0);
        let spec = RandomSpec { band: Band::new(0.5, 8.0).unwrap(), rms: 1.0, spectrum: Spectrum::Pink };
        let x = PeriodicNoise::new(n, fs, &spec).unwrap().generate(&mut signal_rng(1));
        let z = spectrum_of(&x);
        let df = fs / n as f64;
        let p = |f: f64| z[(f / df).round() as usize].norm_sqr();
        assert!((p(1.0) / p(4.0) - 4.0).abs() < 1e-9);
        assert!((rms(&x) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn same_seed_same_signal_new_draws_differ() {
        let mut g = PeriodicNoise::new(256, 64.0, &RandomSpec::white(1.0, 10.0, 1.0)).unwrap();
        let a = g.generate(&mut signal_rng(3));
        let b = g.generate(&mut signal_rng(3));
        assert_eq!(a, b);
        let mut rng = signal_rng(3);
        let first = g.generate(&mut rng);
        let second = g.generate(&mut rng);
        assert_eq!(first, a);
        assert_ne!(first, second);
    }

    #[test]
    fn nyquist_bin_may_be_excited() {
        let x = PeriodicNoise::new(64, 64.0, &RandomSpec::white(31.0, 32.0, 1.0)).unwrap().generate(&mut signal_rng(2));
        assert!((rms(&x) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bad_specs_are_rejected_with_reasons() {
        let msg = |r: Result<PeriodicNoise>| r.err().expect("must fail").to_string();
        assert!(msg(PeriodicNoise::new(2048, 64.0, &RandomSpec::white(0.1, 40.0, 1.0))).contains("Nyquist"));
        assert!(msg(PeriodicNoise::new(2048, 64.0, &RandomSpec::white(0.1, 5.0, -1.0))).contains("rms"));
        assert!(msg(PeriodicNoise::new(64, 64.0, &RandomSpec::white(0.1, 0.5, 1.0))).contains("no DFT bin"));
    }
}
