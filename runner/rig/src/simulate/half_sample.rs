//! Half-sample advance of a drive record: x(t_i + h/2) from the samples x_i.
//!
//! For an FMU that cannot interpolate inputs, the runner holds each sample constant over the
//! step (zero-order hold). The held input's mean over [t_i, t_i + h] then sits half a sample
//! later than with the first-order hold, which puts drive and response half a sample apart
//! (DESIGN.md note 1). Sending x(t_i + h/2) instead of x(t_i) removes that delay.
//! - A periodic record: the band-limited interpolation, evaluated half a sample ahead, i.e.
//!   X_k·exp(+jπk/N) on the signed bins, with the Nyquist bin (whose half-sample shift is not
//!   real) set to zero. Exact for the periodic signal the DFT sees.
//! - A transient record is not periodic, and the FFT would wrap its end into its start (ringing
//!   of the size of the end-to-start jump at both ends). It gets 8-point Lagrange interpolation
//!   instead, centred on the half sample and shifted inwards at the ends, so nothing past the
//!   record is assumed: a 4.7 Hz sine at 64 Hz is advanced to 2e-6 inside and 3e-4 at the ends.

use std::f64::consts::PI;
use std::sync::Arc;

use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

/// Forward and inverse plans for one record length.
struct Plans {
    n: usize,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
}

/// Plans once per record length and reuses the buffers ("plan once, run many").
pub struct HalfSampleAdvance {
    planner: FftPlanner<f64>,
    plans: Option<Plans>,
    buffer: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl Default for HalfSampleAdvance {
    fn default() -> Self {
        HalfSampleAdvance { planner: FftPlanner::new(), plans: None, buffer: Vec::new(), scratch: Vec::new() }
    }
}

/// Points of the Lagrange interpolation of a transient record.
const LAGRANGE_POINTS: usize = 8;

/// Lagrange weights of the nodes 0..len for the value at `at`.
fn lagrange_weights(len: usize, at: f64, weights: &mut [f64]) {
    for (j, w) in weights.iter_mut().enumerate().take(len) {
        *w = (0..len).filter(|&k| k != j).map(|k| (at - k as f64) / (j as f64 - k as f64)).product();
    }
}

/// `x` advanced by half a sample with [`LAGRANGE_POINTS`]-point interpolation; a window that
/// would leave the record is moved inside it (one-sided at the ends).
pub fn advance_transient(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let len = LAGRANGE_POINTS.min(n);
    let half = len / 2;
    let mut centred = [0.0; LAGRANGE_POINTS];
    lagrange_weights(len, (half - 1) as f64 + 0.5, &mut centred);
    let mut edge = [0.0; LAGRANGE_POINTS];
    (0..n)
        .map(|i| {
            let start = (i + 1).saturating_sub(half).min(n - len);
            let window = &x[start..start + len];
            let weights = if start + half - 1 == i {
                &centred
            } else {
                lagrange_weights(len, (i - start) as f64 + 0.5, &mut edge);
                &edge
            };
            window.iter().zip(weights).map(|(v, w)| v * w).sum()
        })
        .collect()
}

impl HalfSampleAdvance {
    /// `x` advanced by half a sample, as a periodic band-limited signal.
    pub fn apply(&mut self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        if self.plans.as_ref().is_none_or(|p| p.n != n) {
            let forward = self.planner.plan_fft_forward(n);
            let inverse = self.planner.plan_fft_inverse(n);
            let len = forward.get_inplace_scratch_len().max(inverse.get_inplace_scratch_len());
            self.scratch.resize(len, Complex64::default());
            self.plans = Some(Plans { n, forward, inverse });
        }
        let Plans { forward: fwd, inverse: inv, .. } = self.plans.as_ref().expect("planned above");
        self.buffer.clear();
        self.buffer.extend(x.iter().map(|&v| Complex64::new(v, 0.0)));
        fwd.process_with_scratch(&mut self.buffer, &mut self.scratch);
        for (k, value) in self.buffer.iter_mut().enumerate() {
            let signed = if 2 * k < n { k as f64 } else { k as f64 - n as f64 };
            *value *= if 2 * k == n {
                Complex64::default()
            } else {
                Complex64::from_polar(1.0 / n as f64, PI * signed / n as f64)
            };
        }
        inv.process_with_scratch(&mut self.buffer, &mut self.scratch);
        self.buffer.iter().map(|c| c.re).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn advances_a_bin_sine_by_half_a_sample() {
        let n = 64;
        let mut shift = HalfSampleAdvance::default();
        for cycles in [1.0, 5.0, 31.0] {
            let w = 2.0 * PI * cycles / n as f64;
            let x: Vec<f64> = (0..n).map(|i| (w * i as f64).sin() + 0.3).collect();
            let got = shift.apply(&x);
            for (i, g) in got.iter().enumerate() {
                let want = (w * (i as f64 + 0.5)).sin() + 0.3;
                assert!((g - want).abs() < 1e-12, "cycles {cycles} sample {i}: {g} vs {want}");
            }
        }
        // a second length replans
        assert_eq!(shift.apply(&[1.0; 10]).len(), 10);
    }

    /// A sine that does not fit the record a whole number of times: the periodic shift rings at
    /// the ends (the DFT sees the end-to-start jump), the transient advance does not.
    #[test]
    fn transient_advance_of_a_non_periodic_sine() {
        let (n, fs) = (2048, 64.0);
        for (f, inside, ends) in [(1.3, 1e-10, 1e-8), (4.7, 3e-6, 5e-4)] {
            let w = 2.0 * PI * f;
            let x: Vec<f64> = (0..n).map(|i| (w * i as f64 / fs + 0.4).sin()).collect();
            let want: Vec<f64> = (0..n).map(|i| (w * (i as f64 + 0.5) / fs + 0.4).sin()).collect();
            let error = |got: &[f64], range: std::ops::Range<usize>| {
                range.map(|i| (got[i] - want[i]).abs()).fold(0.0, f64::max)
            };
            let got = advance_transient(&x);
            println!("{f} Hz: inside {:.2e}, everywhere {:.2e}", error(&got, 8..n - 8), error(&got, 0..n));
            assert!(error(&got, 8..n - 8) < inside && error(&got, 0..n) < ends, "{f} Hz");
            let periodic = HalfSampleAdvance::default().apply(&x);
            assert!(error(&periodic, 0..n) > 100.0 * error(&got, 0..n), "{f} Hz: the FFT shift rings at the ends");
        }
        // polynomials of degree < points are reproduced, one-sided windows and short records too
        for (n, degree) in [(2, 1), (4, 3), (5, 3), (40, 7)] {
            let p = |t: f64| (0..=degree).map(|d| (0.3 - 0.1 * d as f64) * (t / 10.0).powi(d)).sum::<f64>();
            let x: Vec<f64> = (0..n).map(|i| p(i as f64)).collect();
            for (i, g) in advance_transient(&x).iter().enumerate() {
                let want = p(i as f64 + 0.5);
                assert!((g - want).abs() < 1e-12 * want.abs().max(1.0), "n {n} degree {degree} sample {i}: {g}");
            }
        }
    }
}
