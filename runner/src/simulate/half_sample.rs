//! Half-sample advance of a periodic record by FFT phase shift.
//!
//! For an FMU that cannot interpolate inputs, the runner holds each sample constant over the
//! step (zero-order hold). The held input's mean over [t_i, t_i + h] then sits half a sample
//! later than with the first-order hold, which puts drive and response half a sample apart
//! (DESIGN.md note 1). Sending x(t_i + h/2) instead of x(t_i) removes that delay: the band-limited
//! interpolation of the record, evaluated half a sample ahead, i.e. X_k·exp(+jπk/N) on the
//! signed bins, with the Nyquist bin (whose half-sample shift is not real) set to zero.
//! The record is treated as periodic, exactly as the DFT treats it.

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
}
