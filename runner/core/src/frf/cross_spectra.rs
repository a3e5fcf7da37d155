//! Averaging of auto and cross spectra over frames, with one FFT plan and reused buffers.

use std::sync::Arc;

use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use super::spectra::Frf;
use crate::error::{Error, Result};
use crate::signal::{Band, Window};

/// Accumulates Sxx, Syy and Sxy over frames of one length.
///
/// Both real frames go through one complex FFT of z = w·(x + i y) and are separated by the
/// conjugate symmetry X_k = (Z_k + Z*_{N−k})/2, Y_k = (Z_k − Z*_{N−k})/(2i).
pub struct CrossSpectra {
    fft: Arc<dyn Fft<f64>>,
    window: Vec<f64>,
    buffer: Vec<Complex64>,
    scratch: Vec<Complex64>,
    sxx: Vec<f64>,
    syy: Vec<f64>,
    sxy: Vec<Complex64>,
    frames: usize,
}

impl CrossSpectra {
    pub fn new(frame_len: usize, window: Window) -> Result<CrossSpectra> {
        if frame_len < 4 {
            return Err(Error::invalid(format!("FRF frame length must be at least 4 samples, got {frame_len}")));
        }
        let fft = FftPlanner::new().plan_fft_forward(frame_len);
        let bins = frame_len / 2 + 1;
        Ok(CrossSpectra {
            scratch: vec![Complex64::default(); fft.get_inplace_scratch_len()],
            fft,
            window: window.samples(frame_len),
            buffer: vec![Complex64::default(); frame_len],
            sxx: vec![0.0; bins],
            syy: vec![0.0; bins],
            sxy: vec![Complex64::default(); bins],
            frames: 0,
        })
    }

    pub fn frame_len(&self) -> usize {
        self.window.len()
    }

    /// Adds one frame of drive `x` and response `y` (each exactly one frame long).
    pub fn add(&mut self, x: &[f64], y: &[f64]) -> Result<()> {
        let n = self.window.len();
        if x.len() != n || y.len() != n {
            return Err(Error::invalid(format!(
                "FRF frame must have {n} drive and response samples, got {} and {}",
                x.len(),
                y.len()
            )));
        }
        for (((z, &xi), &yi), &w) in self.buffer.iter_mut().zip(x).zip(y).zip(&self.window) {
            *z = Complex64::new(w * xi, w * yi);
        }
        self.fft.process_with_scratch(&mut self.buffer, &mut self.scratch);
        for l in 0..self.sxx.len() {
            let zk = self.buffer[l];
            let zm = self.buffer[(n - l) % n].conj();
            let xk = 0.5 * (zk + zm);
            let yk = Complex64::new(0.0, -0.5) * (zk - zm);
            self.sxx[l] += xk.norm_sqr();
            self.syy[l] += yk.norm_sqr();
            self.sxy[l] += xk.conj() * yk;
        }
        self.frames += 1;
        Ok(())
    }

    /// The averaged spectra; an error if no frame was added.
    pub fn finish(self, fs: f64, band: Option<Band>) -> Result<Frf> {
        if self.frames == 0 {
            return Err(Error::invalid("FRF needs at least one frame, got 0"));
        }
        let m = self.frames as f64;
        Ok(Frf {
            fs,
            frame_len: self.window.len(),
            frames: self.frames,
            band,
            sxx: self.sxx.into_iter().map(|v| v / m).collect(),
            syy: self.syy.into_iter().map(|v| v / m).collect(),
            sxy: self.sxy.into_iter().map(|v| v / m).collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::{PeriodicNoise, RandomSpec, signal_rng};

    /// y = circular convolution of x with a short impulse response: H is its DFT exactly.
    #[test]
    fn recovers_known_circular_filter_and_unit_coherence() {
        let n = 256;
        let h = [0.5, -0.3, 0.2];
        let mut generator = PeriodicNoise::new(n, 64.0, &RandomSpec::white(0.25, 32.0, 1.0)).unwrap();
        let mut rng = signal_rng(5);
        let mut acc = CrossSpectra::new(n, Window::Rectangular).unwrap();
        for _ in 0..3 {
            let x = generator.generate(&mut rng);
            let y: Vec<f64> = (0..n).map(|i| (0..3).map(|j| h[j] * x[(i + n - j) % n]).sum()).collect();
            acc.add(&x, &y).unwrap();
        }
        let frf = acc.finish(64.0, None).unwrap();
        let h1 = frf.h1();
        let (h2, hv, coh) = (frf.h2(), frf.hv(), frf.coherence());
        for l in 1..=n / 2 {
            let w = -2.0 * std::f64::consts::PI * l as f64 / n as f64;
            let exact: Complex64 = (0..3).map(|j| h[j] * Complex64::from_polar(1.0, w * j as f64)).sum();
            for est in [h1[l], h2[l], hv[l]] {
                assert!((est - exact).norm() < 1e-10 * exact.norm().max(1e-3), "bin {l}");
            }
            assert!((coh[l] - 1.0).abs() < 1e-10);
        }
    }

    #[test]
    fn zero_frames_and_wrong_lengths_are_errors() {
        let acc = CrossSpectra::new(8, Window::Hann).unwrap();
        assert!(acc.finish(1.0, None).unwrap_err().to_string().contains("at least one frame"));
        let mut acc = CrossSpectra::new(8, Window::Hann).unwrap();
        assert!(acc.add(&[0.0; 7], &[0.0; 8]).is_err());
        assert!(CrossSpectra::new(2, Window::Hann).is_err());
    }
}
