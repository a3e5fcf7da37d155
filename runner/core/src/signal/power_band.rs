//! Where a record's power lies in frequency: the band a study's drive needs (the band holding
//! all but a small fraction of the target's power) and the power a chosen band leaves out.

use num_complex::Complex64;
use rustfft::FftPlanner;

use super::Band;
use crate::error::{Error, Result};

/// The power spectrum of a set of channels, bins 1..=n/2 (DC excluded: a drive band never holds
/// it), each channel normalised to unit power so that channels in different units weigh alike.
pub struct PowerSpectrum {
    /// Frequency of bin l (index l − 1) in Hz.
    df: f64,
    power: Vec<f64>,
}

impl PowerSpectrum {
    /// The spectrum of `channels` at sample rate `fs`; an error when no channel has power
    /// outside DC.
    pub fn of(channels: &[Vec<f64>], fs: f64) -> Result<PowerSpectrum> {
        let n = channels.first().map_or(0, Vec::len);
        if n < 4 {
            return Err(Error::invalid(format!("a record of {n} samples has no spectrum to speak of")));
        }
        let fft = FftPlanner::new().plan_fft_forward(n);
        let mut power = vec![0.0; n / 2];
        let mut buffer = vec![Complex64::default(); n];
        let mut used = 0;
        for channel in channels {
            for (b, &v) in buffer.iter_mut().zip(channel) {
                *b = Complex64::new(v, 0.0);
            }
            fft.process(&mut buffer);
            let bins: Vec<f64> = buffer[1..=n / 2].iter().map(|z| z.norm_sqr()).collect();
            let total: f64 = bins.iter().sum();
            if total > 0.0 && total.is_finite() {
                used += 1;
                power.iter_mut().zip(&bins).for_each(|(p, b)| *p += b / total);
            }
        }
        if used == 0 {
            return Err(Error::invalid("the record is constant: it has no power outside DC"));
        }
        power.iter_mut().for_each(|p| *p /= used as f64);
        Ok(PowerSpectrum { df: fs / n as f64, power })
    }

    /// The fraction of the power at frequencies outside `band`.
    pub fn fraction_outside(&self, band: Band) -> f64 {
        let inside: f64 = self.frequencies().zip(&self.power).filter(|(f, _)| band.contains(*f)).map(|(_, p)| p).sum();
        (1.0 - inside).max(0.0)
    }

    /// The narrowest band leaving out at most `fraction` of the power, half below and half
    /// above, with its edges rounded outwards to one significant digit (0.125 → 0.1 Hz,
    /// 4.47 → 5 Hz) and the top kept at or below `nyquist`; a band of one frequency (a single
    /// tone) widens to the one-digit steps around it (1 Hz → 0.9–2 Hz).
    pub fn band_holding(&self, fraction: f64, nyquist: f64) -> Band {
        let cut = fraction / 2.0;
        let mut below = 0.0;
        let lo_index = self.power.iter().position(|p| {
            below += p;
            below > cut
        });
        let mut above = 0.0;
        let hi_index = self.power.iter().rposition(|p| {
            above += p;
            above > cut
        });
        let frequency = |i: usize| (i + 1) as f64 * self.df;
        let (mut lo, mut hi) = (frequency(lo_index.unwrap_or(0)), frequency(hi_index.unwrap_or(self.power.len() - 1)));
        if lo >= hi {
            (lo, hi) = (lo * (1.0 - 1e-6), hi * (1.0 + 1e-6));
        }
        let hi = round_one_digit(hi, true).min(nyquist);
        Band { lo: round_one_digit(lo, false).min(hi * (1.0 - 1e-6)), hi }
    }

    fn frequencies(&self) -> impl Iterator<Item = f64> + '_ {
        (1..=self.power.len()).map(|l| l as f64 * self.df)
    }
}

/// `x` > 0 rounded down (or up) to one significant digit, as the decimal a user would write.
fn round_one_digit(x: f64, up: bool) -> f64 {
    let exponent = x.log10().floor() as i32;
    let scaled = x / 10f64.powi(exponent);
    // a frequency on the grid (5.0 Hz) stays where it is
    let digit = if up { (scaled - 1e-9).ceil() } else { (scaled + 1e-9).floor() }.max(1.0);
    format!("{digit}e{exponent}").parse().unwrap_or(x)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    fn tones(freqs: &[(f64, f64)], n: usize, fs: f64) -> Vec<f64> {
        (0..n).map(|k| freqs.iter().map(|(f, a)| a * (2.0 * PI * f * k as f64 / fs).sin()).sum()).collect()
    }

    #[test]
    fn rounding_goes_outwards_to_one_digit() {
        assert_eq!(round_one_digit(0.125, false), 0.1);
        assert_eq!(round_one_digit(4.46875, true), 5.0);
        assert_eq!(round_one_digit(5.0, true), 5.0);
        assert_eq!(round_one_digit(7.03, true), 8.0);
        assert_eq!(round_one_digit(0.03125, false), 0.03);
        assert_eq!(round_one_digit(12.5, true), 20.0);
    }

    #[test]
    fn band_of_two_tones_and_power_outside() {
        // 1 Hz and 3 Hz, equal power, on the grid of a 2048-sample record at 64 Hz
        let x = tones(&[(1.0, 1.0), (3.0, 1.0)], 2048, 64.0);
        let s = PowerSpectrum::of(&[x], 64.0).unwrap();
        assert_eq!(s.band_holding(1e-3, 32.0), Band { lo: 1.0, hi: 3.0 });
        assert!((s.fraction_outside(Band { lo: 0.1, hi: 2.0 }) - 0.5).abs() < 1e-12);
        assert!(s.fraction_outside(Band { lo: 0.5, hi: 5.0 }) < 1e-12);
    }

    #[test]
    fn channels_weigh_alike_whatever_their_units() {
        // channel 1 is 1000× larger (mm against m) but counts as much as channel 0
        let a = tones(&[(1.0, 1.0)], 1024, 32.0);
        let b = tones(&[(7.0, 1000.0)], 1024, 32.0);
        let s = PowerSpectrum::of(&[a, b], 32.0).unwrap();
        assert!((s.fraction_outside(Band { lo: 0.1, hi: 5.0 }) - 0.5).abs() < 1e-12);
        assert_eq!(s.band_holding(1e-3, 16.0), Band { lo: 1.0, hi: 7.0 });
    }

    #[test]
    fn a_single_tone_gets_a_band_around_it() {
        let x = tones(&[(1.0, 1.0)], 2048, 64.0);
        assert_eq!(PowerSpectrum::of(&[x], 64.0).unwrap().band_holding(1e-3, 32.0), Band { lo: 0.9, hi: 2.0 });
    }

    #[test]
    fn top_stays_below_nyquist_and_constant_records_are_refused() {
        let x = tones(&[(15.0, 1.0)], 1024, 32.0);
        let s = PowerSpectrum::of(&[x], 32.0).unwrap();
        assert_eq!(s.band_holding(1e-3, 16.0).hi, 16.0);
        let err = PowerSpectrum::of(&[vec![2.0; 64]], 32.0).err().unwrap().to_string();
        assert!(err.contains("constant"), "{err}");
    }
}
