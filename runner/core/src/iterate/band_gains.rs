//! Adaptive gain per frequency band ([`super::GainPolicy::PerBand`]): the drive band is split
//! into log-spaced sub-bands, each with its own gain λ_b, set from the run-to-run reduction of
//! the error in that band.
//!
//! On an exact first-order model the error of a band contracts by |1 − λ_b| per run, so a band
//! whose error fell by at least half of that keeps the model's word and its gain doubles (up to
//! the Newton step, 1); a band whose error grew halves its gain (not below the minimum) instead
//! of rejecting the run, so no rig run is spent on a retry. A band whose error is within twice
//! the energy measurement noise alone puts there (the noise floor, known from the noise level)
//! halves its gain too: its error only fluctuates, and a smaller gain makes the later runs
//! average the noise instead of following it. The update is x + Σ_b λ_b P_b p, which is x + λ P p while every λ_b = λ.
//!
//! The gains are a function of the error sequence alone, so replaying stored runs (a resume)
//! rebuilds them exactly.

use num_complex::Complex64;

use crate::circulant::Spectral;
use crate::error::{Error, Result};
use crate::signal::Band;

/// A band's error within this multiple of the noise's energy there is at the noise floor.
const NOISE_FLOOR_ENERGY: f64 = 2.0;

#[derive(Clone)]
pub struct BandGains {
    /// The sub-band of each bin 0..=N/2; `None` outside the drive band.
    band_of: Vec<Option<usize>>,
    gains: Vec<f64>,
    min_gain: f64,
    max_gain: f64,
    /// Each sub-band's error energy in the previous run (normalised by the target's).
    previous: Option<Vec<f64>>,
    /// Each sub-band's expected energy of the measurement noise alone (normalised alike).
    noise_energy: Vec<f64>,
    spectral: Spectral,
    spectrum: Vec<Complex64>,
}

impl BandGains {
    /// `bands` log-spaced sub-bands of `band` on `n`-sample records at `fs`, every gain starting
    /// at `start` and kept in `[min_gain, max_gain]`. A sub-band without a bin merges into its
    /// neighbour (short records have few bins at the low end).
    pub fn new(
        band: Band,
        n: usize,
        fs: f64,
        bands: usize,
        start: f64,
        min_gain: f64,
        max_gain: f64,
    ) -> Result<BandGains> {
        if bands == 0 {
            return Err(Error::invalid("the adaptive gain needs at least one band"));
        }
        if !(min_gain > 0.0 && min_gain <= start && start <= max_gain && max_gain.is_finite()) {
            return Err(Error::invalid(format!(
                "adaptive gain: need 0 < minimum ({min_gain}) ≤ gain ({start}) ≤ maximum ({max_gain})"
            )));
        }
        let df = fs / n as f64;
        // The lowest edge is at least one bin, so that a band from 0 Hz still has log edges.
        let lo = band.lo.max(df);
        let hi = band.hi.max(lo);
        let edge = |k: usize| lo * (hi / lo).powf(k as f64 / bands as f64);
        let mut band_of: Vec<Option<usize>> = (0..=n / 2)
            .map(|l| {
                let f = l as f64 * df;
                band.contains(f).then(|| (0..bands).find(|&k| f <= edge(k + 1) * (1.0 + 1e-9)).unwrap_or(bands - 1))
            })
            .collect();
        // Renumber the sub-bands that hold bins 0, 1, 2, … in frequency order.
        let mut used: Vec<usize> = band_of.iter().flatten().copied().collect();
        used.dedup();
        if used.is_empty() {
            return Err(Error::invalid(format!(
                "band {}..{} Hz contains no DFT bin of a {n}-sample record at {fs} Hz",
                band.lo, band.hi
            )));
        }
        for b in band_of.iter_mut().flatten() {
            *b = used.iter().position(|u| u == b).expect("listed");
        }
        Ok(BandGains {
            band_of,
            gains: vec![start; used.len()],
            min_gain,
            max_gain,
            previous: None,
            noise_energy: vec![0.0; used.len()],
            spectral: Spectral::new(n)?,
            spectrum: vec![Complex64::default(); n / 2 + 1],
        })
    }

    /// Declares measurement noise of standard deviation `sigmas[c]` on response channel c (target
    /// norms `norms`): white, so each bin of an N-sample record carries N σ² of it.
    pub fn with_noise(mut self, sigmas: &[f64], norms: &[f64]) -> BandGains {
        let n = self.spectral.len() as f64;
        let per_bin: f64 = sigmas.iter().zip(norms).map(|(s, t)| n * s * s / (t * t)).sum();
        self.noise_energy = vec![0.0; self.gains.len()];
        for b in self.band_of.iter().flatten() {
            self.noise_energy[*b] += per_bin;
        }
        self
    }

    /// The current gain of each sub-band, lowest frequencies first.
    pub fn gains(&self) -> &[f64] {
        &self.gains
    }

    /// The mean gain over the drive band's bins (what one number can say of the step).
    pub fn mean_gain(&self) -> f64 {
        let (sum, count) = self.band_of.iter().flatten().fold((0.0, 0usize), |(s, c), &b| (s + self.gains[b], c + 1));
        sum / count as f64
    }

    /// Learns from a run's error `e` (channel-major; `norms` the target channels' norms).
    pub fn observe(&mut self, error: &[Vec<f64>], norms: &[f64]) {
        let mut energy = vec![0.0; self.gains.len()];
        for (channel, norm) in error.iter().zip(norms) {
            self.spectral.half_spectrum_into(channel, &mut self.spectrum);
            for (z, b) in self.spectrum.iter().zip(&self.band_of) {
                if let Some(b) = b {
                    energy[*b] += z.norm_sqr() / (norm * norm);
                }
            }
        }
        if let Some(previous) = &self.previous {
            for (((gain, now), before), noise) in
                self.gains.iter_mut().zip(&energy).zip(previous).zip(&self.noise_energy)
            {
                if *before <= 0.0 {
                    continue;
                }
                let ratio = (now / before).sqrt();
                if ratio > 1.0 || *now <= NOISE_FLOOR_ENERGY * noise {
                    *gain = (*gain / 2.0).max(self.min_gain);
                } else if ratio <= 1.0 - *gain / 2.0 {
                    *gain = (*gain * 2.0).min(self.max_gain);
                }
            }
        }
        self.previous = Some(energy);
    }

    /// Σ_b λ_b P_b d: the direction `d` limited to the drive band with each sub-band's gain.
    pub fn apply(&mut self, d: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; d.len()];
        let (band_of, gains) = (&self.band_of, &self.gains);
        self.spectral.filter_into(d, &mut out, |l| Complex64::new(band_of[l].map_or(0.0, |b| gains[b]), 0.0));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone(n: usize, bin: usize, amplitude: f64) -> Vec<f64> {
        (0..n).map(|i| amplitude * (2.0 * std::f64::consts::PI * (bin * i) as f64 / n as f64).sin()).collect()
    }

    #[test]
    fn bands_are_log_spaced_and_cover_the_drive_band() {
        // 64 Hz, 2048 samples: bins 1/32 Hz apart; 0.1–5 Hz is bins 4..=160.
        let g = BandGains::new(Band::new(0.1, 5.0).unwrap(), 2048, 64.0, 4, 0.5, 0.05, 1.0).unwrap();
        assert_eq!(g.gains(), [0.5; 4]);
        let of = |l: usize| g.band_of[l];
        assert_eq!((of(3), of(4), of(160), of(161)), (None, Some(0), Some(3), None));
        // Edges 0.1 · 50^(k/4): 0.266, 0.707, 1.88 Hz, i.e. bins 8.5, 22.6, 60.2.
        assert_eq!(
            (of(8), of(9), of(22), of(23), of(60), of(61)),
            (Some(0), Some(1), Some(1), Some(2), Some(2), Some(3))
        );
    }

    #[test]
    fn a_band_whose_error_grows_halves_its_gain_and_one_that_contracts_doubles_it() {
        let (n, fs) = (256, 64.0);
        let mut g = BandGains::new(Band::new(0.25, 16.0).unwrap(), n, fs, 2, 0.5, 0.125, 1.0).unwrap();
        // Bin 2 (0.5 Hz) lies in the low band, bin 40 (10 Hz) in the high one (edge 2 Hz).
        let error = |low: f64, high: f64| -> Vec<Vec<f64>> {
            vec![tone(n, 2, low).iter().zip(tone(n, 40, high)).map(|(a, b)| a + b).collect()]
        };
        g.observe(&error(1.0, 1.0), &[1.0]);
        assert_eq!(g.gains(), [0.5, 0.5], "the first run has nothing to compare with");
        // Low band: 0.6 of before, at least half the contraction λ = 0.5 predicts (≤ 0.75):
        // doubled; high band: grew, halved.
        g.observe(&error(0.6, 1.2), &[1.0]);
        assert_eq!(g.gains(), [1.0, 0.25]);
        // Low band at λ = 1 contracts by 0.8 > 1 − 1/2: kept; high band falls by 0.9 > 0.875: kept.
        g.observe(&error(0.48, 1.08), &[1.0]);
        assert_eq!(g.gains(), [1.0, 0.25]);
        // Growth again: halved down to the minimum and no further.
        g.observe(&error(0.5, 2.0), &[1.0]);
        g.observe(&error(0.6, 3.0), &[1.0]);
        assert_eq!(g.gains(), [0.25, 0.125]);
    }

    #[test]
    fn apply_scales_each_band_and_removes_what_lies_outside() {
        let (n, fs) = (256, 64.0);
        let mut g = BandGains::new(Band::new(0.25, 16.0).unwrap(), n, fs, 2, 0.5, 0.125, 1.0).unwrap();
        g.gains = vec![1.0, 0.25];
        let d: Vec<f64> =
            tone(n, 2, 1.0).iter().zip(tone(n, 40, 1.0)).zip(tone(n, 100, 1.0)).map(|((a, b), c)| a + b + c).collect();
        let p = g.apply(&d);
        let expected: Vec<f64> = tone(n, 2, 1.0).iter().zip(tone(n, 40, 0.25)).map(|(a, b)| a + b).collect();
        for (a, b) in p.iter().zip(&expected) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        assert!((g.mean_gain() - (1.0 * 8.0 + 0.25 * 56.0) / 64.0).abs() < 1e-12, "{}", g.mean_gain());
    }
}
