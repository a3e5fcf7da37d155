//! A measured FRF: frame-averaged auto and cross spectra, and the estimators built from them.

use num_complex::Complex64;

use crate::signal::Band;

/// Which FRF estimator to form from the averaged spectra.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Estimator {
    /// Sxy/Sxx: unbiased by noise on the response (the usual choice for a rig).
    #[default]
    H1,
    /// Syy/Syx: unbiased by noise on the drive.
    H2,
    /// Total least squares between H1 and H2 (noise on both).
    Hv,
}

/// Frame-averaged spectra at bins 0..=N/2 of an N-sample frame.
///
/// Spectra are averages of unnormalised DFT products (window included), so only their ratios
/// carry meaning; `sxy` is the average of conj(X)·Y.
#[derive(Clone, Debug, PartialEq)]
pub struct Frf {
    pub fs: f64,
    pub frame_len: usize,
    pub frames: usize,
    /// The excited band, when known.
    pub band: Option<Band>,
    pub sxx: Vec<f64>,
    pub syy: Vec<f64>,
    pub sxy: Vec<Complex64>,
}

impl Frf {
    /// Number of bins, N/2 + 1.
    pub fn n_bins(&self) -> usize {
        self.sxx.len()
    }

    /// Frequency of bin l in Hz.
    pub fn frequency(&self, bin: usize) -> f64 {
        bin as f64 * self.fs / self.frame_len as f64
    }

    pub fn frequencies(&self) -> Vec<f64> {
        (0..self.n_bins()).map(|l| self.frequency(l)).collect()
    }

    /// H1 = Sxy/Sxx per bin (NaN where the drive has no power, e.g. DC).
    pub fn h1(&self) -> Vec<Complex64> {
        self.sxy.iter().zip(&self.sxx).map(|(&sxy, &sxx)| sxy / sxx).collect()
    }

    /// H2 = Syy/Syx per bin.
    pub fn h2(&self) -> Vec<Complex64> {
        self.sxy.iter().zip(&self.syy).map(|(&sxy, &syy)| syy / sxy.conj()).collect()
    }

    /// Hv = (Syy − Sxx + √((Sxx − Syy)² + 4|Sxy|²)) / (2 Syx): the single-input total-least-squares
    /// estimate, equal to H whenever y = H x exactly.
    pub fn hv(&self) -> Vec<Complex64> {
        (0..self.n_bins())
            .map(|l| {
                let (sxx, syy, sxy) = (self.sxx[l], self.syy[l], self.sxy[l]);
                let root = ((sxx - syy).powi(2) + 4.0 * sxy.norm_sqr()).sqrt();
                (syy - sxx + root) / (2.0 * sxy.conj())
            })
            .collect()
    }

    pub fn estimate(&self, estimator: Estimator) -> Vec<Complex64> {
        match estimator {
            Estimator::H1 => self.h1(),
            Estimator::H2 => self.h2(),
            Estimator::Hv => self.hv(),
        }
    }

    /// Ordinary coherence γ² = |Sxy|²/(Sxx Syy) per bin, in [0, 1] (0 where either power is 0).
    pub fn coherence(&self) -> Vec<f64> {
        (0..self.n_bins())
            .map(|l| {
                let denom = self.sxx[l] * self.syy[l];
                if denom > 0.0 { (self.sxy[l].norm_sqr() / denom).min(1.0) } else { 0.0 }
            })
            .collect()
    }
}
