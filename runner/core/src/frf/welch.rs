//! FRF of a measured continuous record by Welch's method: overlapping windowed frames.

use super::cross_spectra::CrossSpectra;
use super::spectra::Frf;
use crate::error::{Error, Result};
use crate::signal::{Band, Window};

/// Frame length, overlap fraction in [0, 1) and window of a Welch estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WelchConfig {
    pub frame_len: usize,
    pub overlap: f64,
    pub window: Window,
}

impl WelchConfig {
    /// Samples between frame starts, at least 1.
    pub fn hop(&self) -> Result<usize> {
        if !(0.0..1.0).contains(&self.overlap) {
            return Err(Error::invalid(format!("Welch overlap must be in [0, 1), got {}", self.overlap)));
        }
        Ok(((self.frame_len as f64 * (1.0 - self.overlap)).round() as usize).max(1))
    }

    /// Record length holding exactly `frames` frames.
    pub fn record_len(&self, frames: usize) -> Result<usize> {
        Ok(self.frame_len + frames.saturating_sub(1) * self.hop()?)
    }
}

/// Averages every whole frame of the record (x drive, y response, sampled at fs).
pub fn welch(x: &[f64], y: &[f64], fs: f64, cfg: &WelchConfig, band: Option<Band>) -> Result<Frf> {
    if x.len() != y.len() {
        return Err(Error::invalid(format!("drive has {} samples but response has {}", x.len(), y.len())));
    }
    if x.len() < cfg.frame_len {
        return Err(Error::invalid(format!(
            "record of {} samples is shorter than one FRF frame of {} samples",
            x.len(),
            cfg.frame_len
        )));
    }
    let hop = cfg.hop()?;
    let mut acc = CrossSpectra::new(cfg.frame_len, cfg.window)?;
    let mut start = 0;
    while start + cfg.frame_len <= x.len() {
        let end = start + cfg.frame_len;
        acc.add(&x[start..end], &y[start..end])?;
        start += hop;
    }
    acc.finish(fs, band)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_count_and_short_record_error() {
        let cfg = WelchConfig { frame_len: 64, overlap: 0.5, window: Window::Hann };
        assert_eq!(cfg.record_len(4).unwrap(), 64 + 3 * 32);
        let x: Vec<f64> = (0..160).map(|i| (i as f64 * 0.7).sin()).collect();
        let frf = welch(&x, &x, 64.0, &cfg, None).unwrap();
        assert_eq!(frf.frames, 4);
        let err = welch(&x[..63], &x[..63], 64.0, &cfg, None).unwrap_err().to_string();
        assert!(err.contains("shorter than one FRF frame"), "{err}");
        assert!(welch(&x, &x, 64.0, &WelchConfig { overlap: 1.0, ..cfg }, None).is_err());
    }
}
