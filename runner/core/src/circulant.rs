//! Circulant operators on real records, applied by FFT (DESIGN.md note 7: no N×N matrices).
//!
//! A circulant matrix C_h (paper eq. 11) is diagonal in the DFT basis, so it is stored as its
//! bin values H_l for l = 0..=N/2 (the upper half follows from conjugate symmetry of a real
//! impulse response). Applying C_h, C_h⁻¹, C_hᵀ or a band-pass is then one forward and one
//! inverse FFT, with plans made once and reused.

use std::sync::Arc;

use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use crate::error::{Error, Result};
use crate::signal::Band;

/// Planned FFTs of one length with their scratch buffers: plan once, run many.
#[derive(Clone)]
pub struct Spectral {
    n: usize,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    buffer: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl Spectral {
    pub fn new(n: usize) -> Result<Spectral> {
        if n < 2 {
            return Err(Error::invalid(format!("record length must be at least 2 samples, got {n}")));
        }
        let mut planner = FftPlanner::new();
        let forward = planner.plan_fft_forward(n);
        let inverse = planner.plan_fft_inverse(n);
        let scratch_len = forward.get_inplace_scratch_len().max(inverse.get_inplace_scratch_len());
        Ok(Spectral {
            n,
            forward,
            inverse,
            buffer: vec![Complex64::default(); n],
            scratch: vec![Complex64::default(); scratch_len],
        })
    }

    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// Multiplies the spectrum of the real record `x` by `gain(l)` (given for l = 0..=N/2,
    /// extended by conjugate symmetry) and writes the real result to `out`.
    pub fn filter_into(&mut self, x: &[f64], out: &mut [f64], gain: impl Fn(usize) -> Complex64) {
        let n = self.n;
        assert!(x.len() == n && out.len() == n, "record length differs from the planned FFT length");
        for (b, &v) in self.buffer.iter_mut().zip(x) {
            *b = Complex64::new(v, 0.0);
        }
        self.forward.process_with_scratch(&mut self.buffer, &mut self.scratch);
        for l in 0..=n / 2 {
            let g = gain(l);
            if 2 * l == n {
                // The Nyquist bin of a real record is real; only the real part of its gain keeps
                // the result real (the imaginary part cannot be represented at that bin).
                self.buffer[l] *= g.re;
            } else {
                self.buffer[l] *= g;
                if l != 0 {
                    self.buffer[n - l] *= g.conj();
                }
            }
        }
        self.inverse.process_with_scratch(&mut self.buffer, &mut self.scratch);
        let scale = 1.0 / n as f64;
        for (o, b) in out.iter_mut().zip(&self.buffer) {
            *o = b.re * scale;
        }
    }

    /// The DFT bins 0..=N/2 of a real record (unnormalised, as rustfft computes them).
    pub fn half_spectrum(&mut self, x: &[f64]) -> Vec<Complex64> {
        assert_eq!(x.len(), self.n, "record length differs from the planned FFT length");
        for (b, &v) in self.buffer.iter_mut().zip(x) {
            *b = Complex64::new(v, 0.0);
        }
        self.forward.process_with_scratch(&mut self.buffer, &mut self.scratch);
        self.buffer[..=self.n / 2].to_vec()
    }

    /// Writes the DFT bins 0..=N/2 of the real record `x` into `out` (no allocation).
    pub fn half_spectrum_into(&mut self, x: &[f64], out: &mut [Complex64]) {
        assert!(x.len() == self.n && out.len() == self.n / 2 + 1, "record or spectrum length differs from the plan");
        for (b, &v) in self.buffer.iter_mut().zip(x) {
            *b = Complex64::new(v, 0.0);
        }
        self.forward.process_with_scratch(&mut self.buffer, &mut self.scratch);
        out.copy_from_slice(&self.buffer[..=self.n / 2]);
    }

    /// The real record whose bins 0..=N/2 are `half` (unnormalised, as [`Spectral::half_spectrum`]
    /// returns them); the upper half follows by conjugate symmetry, imaginary parts at DC and
    /// Nyquist are dropped.
    pub fn real_from_half_spectrum(&mut self, half: &[Complex64], out: &mut [f64]) {
        let n = self.n;
        assert!(half.len() == n / 2 + 1 && out.len() == n, "record or spectrum length differs from the plan");
        for (l, &h) in half.iter().enumerate() {
            let z = if l == 0 || 2 * l == n { Complex64::new(h.re, 0.0) } else { h };
            self.buffer[l] = z;
            if l != 0 && 2 * l != n {
                self.buffer[n - l] = z.conj();
            }
        }
        self.inverse.process_with_scratch(&mut self.buffer, &mut self.scratch);
        let scale = 1.0 / n as f64;
        for (o, b) in out.iter_mut().zip(&self.buffer) {
            *o = b.re * scale;
        }
    }
}

/// The circulant operator C_h of an FRF given at bins 0..=N/2 (DC included), with its inverse
/// and transpose.
#[derive(Clone)]
pub struct Circulant {
    bins: Vec<Complex64>,
    spectral: Spectral,
}

impl Circulant {
    /// `bins` are H_l for l = 0..=n/2. Every bin must be finite and non-zero, since C_h⁻¹ uses all.
    pub fn new(bins: &[Complex64], n: usize) -> Result<Circulant> {
        if bins.len() != n / 2 + 1 {
            return Err(Error::invalid(format!(
                "an FRF for a {n}-sample record needs {} bins (0..=N/2), got {}",
                n / 2 + 1,
                bins.len()
            )));
        }
        let mut bins = bins.to_vec();
        // A real circulant has a real Nyquist value; a model evaluated there (e.g. with a jωc
        // term) may not be. Use its real part, so that C_h⁻¹ is exactly the inverse of C_h.
        if n.is_multiple_of(2) {
            bins[n / 2].im = 0.0;
        }
        if let Some(l) = bins.iter().position(|h| !(h.re.is_finite() && h.im.is_finite()) || h.norm() == 0.0) {
            return Err(Error::Numeric(format!("FRF bin {l} is {} and cannot be inverted", bins[l])));
        }
        Ok(Circulant { bins, spectral: Spectral::new(n)? })
    }

    pub fn len(&self) -> usize {
        self.spectral.len()
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    pub fn bins(&self) -> &[Complex64] {
        &self.bins
    }

    /// C_h x.
    pub fn apply(&mut self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; x.len()];
        let bins = &self.bins;
        self.spectral.filter_into(x, &mut out, |l| bins[l]);
        out
    }

    /// C_h⁻¹ x, using every bin (DESIGN.md note 2).
    pub fn apply_inverse(&mut self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; x.len()];
        let bins = &self.bins;
        self.spectral.filter_into(x, &mut out, |l| bins[l].inv());
        out
    }

    /// C_h⁻ᵀ x: the transpose of a real circulant has the conjugate bin values.
    pub fn apply_inverse_transpose(&mut self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; x.len()];
        let bins = &self.bins;
        self.spectral.filter_into(x, &mut out, |l| bins[l].inv().conj());
        out
    }
}

/// An ideal band-pass on records of one length: zeroes every bin outside the band.
#[derive(Clone)]
pub struct BandLimiter {
    mask: Vec<bool>,
    spectral: Spectral,
}

impl BandLimiter {
    pub fn new(band: Band, n: usize, fs: f64) -> Result<BandLimiter> {
        // DC is kept when the band starts at 0 Hz (a low-pass), unlike `Band::bins`.
        let mask: Vec<bool> = (0..=n / 2).map(|l| band.contains(l as f64 * fs / n as f64)).collect();
        if !mask.iter().any(|&m| m) {
            return Err(Error::invalid(format!(
                "band {}..{} Hz contains no DFT bin of a {n}-sample record at {fs} Hz",
                band.lo, band.hi
            )));
        }
        Ok(BandLimiter { mask, spectral: Spectral::new(n)? })
    }

    pub fn apply(&mut self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; x.len()];
        let mask = &self.mask;
        self.spectral.filter_into(x, &mut out, |l| Complex64::new(if mask[l] { 1.0 } else { 0.0 }, 0.0));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense_circulant_apply(h: &[f64], x: &[f64]) -> Vec<f64> {
        let n = x.len();
        (0..n).map(|i| (0..n).map(|j| h[(i + n - j) % n] * x[j]).sum()).collect()
    }

    fn impulse_bins(h: &[f64]) -> Vec<Complex64> {
        Spectral::new(h.len()).unwrap().half_spectrum(h)
    }

    #[test]
    fn apply_matches_dense_circular_convolution() {
        let h = [0.5, -0.25, 0.125, 0.0, 0.3, 0.0, 0.0, 0.1];
        let x = [1.0, 2.0, -1.0, 0.5, 0.0, 3.0, -2.0, 1.5];
        let mut c = Circulant::new(&impulse_bins(&h), 8).unwrap();
        let fast = c.apply(&x);
        let dense = dense_circulant_apply(&h, &x);
        for (a, b) in fast.iter().zip(&dense) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn inverse_undoes_apply_and_transpose_matches_dense() {
        let h = [2.0, -0.5, 0.25, 0.1, 0.0, 0.05, -0.2];
        let x = [1.0, -2.0, 0.5, 0.3, 4.0, -1.0, 0.7];
        let mut c = Circulant::new(&impulse_bins(&h), 7).unwrap();
        let cx = c.apply(&x);
        let back = c.apply_inverse(&cx);
        for (a, b) in back.iter().zip(&x) {
            assert!((a - b).abs() < 1e-12);
        }
        // (C⁻ᵀ)ᵀ C⁻¹... check C⁻ᵀ via <C⁻ᵀ a, b> = <a, C⁻¹ b>.
        let a = [0.3, 1.0, -0.7, 2.0, 0.1, -0.4, 0.9];
        let lhs: f64 = c.apply_inverse_transpose(&a).iter().zip(&x).map(|(p, q)| p * q).sum();
        let rhs: f64 = a.iter().zip(c.apply_inverse(&x)).map(|(p, q)| p * q).sum();
        assert!((lhs - rhs).abs() < 1e-12);
    }

    #[test]
    fn band_limiter_keeps_in_band_sines_only() {
        let (n, fs) = (256, 64.0);
        let tone = |f: f64| (0..n).map(|i| (2.0 * std::f64::consts::PI * f * i as f64 / fs).sin()).collect::<Vec<_>>();
        let inside = tone(2.0);
        let outside = tone(10.0);
        let sum: Vec<f64> = inside.iter().zip(&outside).map(|(a, b)| a + b).collect();
        let mut bl = BandLimiter::new(Band::new(0.1, 5.0).unwrap(), n, fs).unwrap();
        let dc: Vec<f64> = sum.iter().map(|v| v + 3.0).collect();
        let mut lp = BandLimiter::new(Band::new(0.0, 5.0).unwrap(), n, fs).unwrap();
        for (a, b) in lp.apply(&dc).iter().zip(&inside) {
            assert!((a - b - 3.0).abs() < 1e-12, "a low-pass keeps DC");
        }
        let out = bl.apply(&sum);
        for (a, b) in out.iter().zip(&inside) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    #[test]
    fn rejects_wrong_bin_count_and_zero_bins() {
        assert!(Circulant::new(&[Complex64::new(1.0, 0.0); 4], 8).is_err());
        let mut bins = vec![Complex64::new(1.0, 0.0); 5];
        bins[2] = Complex64::new(0.0, 0.0);
        assert!(matches!(Circulant::new(&bins, 8), Err(Error::Numeric(_))));
        assert!(BandLimiter::new(Band::new(0.01, 0.02).unwrap(), 64, 64.0).is_err());
    }
}
