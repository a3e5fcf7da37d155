//! Deterministic sine and swept-sine excitation.

use std::f64::consts::PI;

use crate::error::{Error, Result};

/// How a swept sine's instantaneous frequency moves from f0 to f1 over the record.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sweep {
    Linear,
    /// Exponential in time: equal time per octave.
    Logarithmic,
}

fn check_common(n: usize, fs: f64, amplitude: f64) -> Result<()> {
    if n == 0 {
        return Err(Error::invalid("sine record length must be positive"));
    }
    if !(fs > 0.0 && fs.is_finite()) {
        return Err(Error::invalid(format!("sample rate must be positive, got {fs}")));
    }
    if !(amplitude >= 0.0 && amplitude.is_finite()) {
        return Err(Error::invalid(format!("sine amplitude must be non-negative, got {amplitude}")));
    }
    Ok(())
}

fn check_frequency(f: f64, fs: f64) -> Result<()> {
    if !(f >= 0.0 && f <= fs / 2.0) {
        return Err(Error::invalid(format!("sine frequency {f} Hz must lie in 0..={} Hz (Nyquist)", fs / 2.0)));
    }
    Ok(())
}

/// x_i = A sin(2π f i/fs + φ). Periodic over n when f is a multiple of fs/n.
pub fn sine(n: usize, fs: f64, amplitude: f64, freq_hz: f64, phase_rad: f64) -> Result<Vec<f64>> {
    check_common(n, fs, amplitude)?;
    check_frequency(freq_hz, fs)?;
    Ok((0..n).map(|i| amplitude * (2.0 * PI * freq_hz * i as f64 / fs + phase_rad).sin()).collect())
}

/// A sine whose frequency sweeps from f0 to f1 over the n samples, starting at phase 0.
pub fn swept_sine(n: usize, fs: f64, amplitude: f64, f0: f64, f1: f64, sweep: Sweep) -> Result<Vec<f64>> {
    check_common(n, fs, amplitude)?;
    check_frequency(f0, fs)?;
    check_frequency(f1, fs)?;
    if sweep == Sweep::Logarithmic && !(f0 > 0.0 && f1 > 0.0) {
        return Err(Error::invalid(format!("logarithmic sweep needs positive frequencies, got {f0}..{f1} Hz")));
    }
    let duration = n as f64 / fs;
    let phase = |t: f64| match sweep {
        Sweep::Linear => 2.0 * PI * (f0 * t + (f1 - f0) * t * t / (2.0 * duration)),
        Sweep::Logarithmic => {
            let rate = (f1 / f0).ln() / duration;
            if rate.abs() < 1e-12 { 2.0 * PI * f0 * t } else { 2.0 * PI * f0 * ((rate * t).exp() - 1.0) / rate }
        }
    };
    Ok((0..n).map(|i| amplitude * phase(i as f64 / fs).sin()).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_values_and_errors() {
        let x = sine(64, 64.0, 2.0, 1.0, 0.0).unwrap();
        assert!((x[16] - 2.0).abs() < 1e-12);
        assert!(x[32].abs() < 1e-12);
        assert!(sine(64, 64.0, 1.0, 40.0, 0.0).unwrap_err().to_string().contains("Nyquist"));
        assert!(sine(64, 64.0, -1.0, 1.0, 0.0).is_err());
    }

    #[test]
    fn sweeps_reach_their_end_frequency() {
        // Instantaneous frequency from the phase increment at the end of the record.
        let (n, fs) = (8192, 64.0);
        for sweep in [Sweep::Linear, Sweep::Logarithmic] {
            let x = swept_sine(n, fs, 1.0, 0.5, 8.0, sweep).unwrap();
            // Count zero crossings in the last 1/16 of the record: ~2 f t crossings.
            let tail = &x[n - n / 16..];
            let crossings = tail.windows(2).filter(|w| w[0].signum() != w[1].signum()).count() as f64;
            let t = tail.len() as f64 / fs;
            let f_est = crossings / (2.0 * t);
            let expected = match sweep {
                Sweep::Linear => 8.0 - 7.5 / 32.0,
                Sweep::Logarithmic => 0.5 * 16f64.powf(1.0 - 1.0 / 32.0),
            };
            assert!((f_est - expected).abs() / expected < 0.05, "{sweep:?}: {f_est} vs {expected}");
        }
        assert!(swept_sine(64, 64.0, 1.0, 0.0, 4.0, Sweep::Logarithmic).is_err());
    }
}
