//! A frequency band and the DFT bins it covers.

use std::ops::RangeInclusive;

use crate::error::{Error, Result};

/// A closed frequency band [lo, hi] in Hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    pub lo: f64,
    pub hi: f64,
}

/// Bin edges within this fraction of a bin count as inside (so 5 Hz at 1/32 Hz resolution is in).
const EDGE_TOLERANCE: f64 = 1e-9;

impl Band {
    /// Checks 0 ≤ lo < hi, both finite.
    pub fn new(lo: f64, hi: f64) -> Result<Band> {
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo) {
            return Err(Error::invalid(format!("band must satisfy 0 <= lo < hi, got {lo}..{hi} Hz")));
        }
        Ok(Band { lo, hi })
    }

    /// Checks the band is valid and lies at or below the Nyquist frequency fs/2.
    pub fn check_nyquist(&self, fs: f64) -> Result<()> {
        Band::new(self.lo, self.hi)?;
        if self.hi > fs / 2.0 * (1.0 + EDGE_TOLERANCE) {
            return Err(Error::invalid(format!(
                "band {}..{} Hz extends beyond the Nyquist frequency {} Hz (fs = {fs} Hz)",
                self.lo,
                self.hi,
                fs / 2.0
            )));
        }
        Ok(())
    }

    pub fn contains(&self, f: f64) -> bool {
        f >= self.lo * (1.0 - EDGE_TOLERANCE) && f <= self.hi * (1.0 + EDGE_TOLERANCE)
    }

    /// The bins 1..=n/2 (DC excluded) of an n-point DFT at rate fs whose frequencies l·fs/n lie in
    /// the band; empty (start > end) when none do.
    pub fn bins(&self, n: usize, fs: f64) -> RangeInclusive<usize> {
        let df = fs / n as f64;
        let lo = ((self.lo / df) - EDGE_TOLERANCE).ceil().max(1.0) as usize;
        let hi = ((self.hi / df) + EDGE_TOLERANCE).floor().min((n / 2) as f64).max(0.0) as usize;
        lo..=hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_of_paper_band() {
        let b = Band::new(0.1, 5.0).unwrap();
        // df = 1/32 Hz: 0.1 Hz lies between bins 3 and 4, 5 Hz is bin 160 exactly.
        assert_eq!(b.bins(2048, 64.0), 4..=160);
    }

    #[test]
    fn rejects_inverted_and_beyond_nyquist() {
        assert!(Band::new(5.0, 1.0).is_err());
        assert!(Band::new(-1.0, 1.0).is_err());
        let err = Band::new(1.0, 40.0).unwrap().check_nyquist(64.0).unwrap_err().to_string();
        assert!(err.contains("Nyquist"), "{err}");
        assert!(Band::new(1.0, 32.0).unwrap().check_nyquist(64.0).is_ok());
    }
}
