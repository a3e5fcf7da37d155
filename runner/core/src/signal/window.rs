//! Data windows for Welch averaging of continuous records.

/// A data window applied to each frame before its DFT.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Window {
    /// No window: right for periodic excitation, whose frames are exactly periodic.
    Rectangular,
    /// Periodic Hann window: for continuous (non-periodic) records, to limit leakage.
    Hann,
}

impl Window {
    /// The window's n samples.
    pub fn samples(self, n: usize) -> Vec<f64> {
        match self {
            Window::Rectangular => vec![1.0; n],
            Window::Hann => hann(n),
        }
    }
}

/// Periodic ("DFT-even") Hann window w_i = 0.5 − 0.5 cos(2πi/n), which overlaps to a constant
/// sum at 50% overlap.
pub fn hann(n: usize) -> Vec<f64> {
    (0..n).map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hann_is_periodic_and_sums_to_one_at_half_overlap() {
        let n = 64;
        let w = hann(n);
        assert_eq!(w[0], 0.0);
        assert!((w[n / 2] - 1.0).abs() < 1e-15);
        for i in 0..n / 2 {
            assert!((w[i] + w[i + n / 2] - 1.0).abs() < 1e-12);
        }
        assert_eq!(Window::Rectangular.samples(3), vec![1.0; 3]);
    }
}
