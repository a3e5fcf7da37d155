//! How a drive reaches the rig between samples ([`AppliedHold`]), and what that hold does to
//! it, seen from the continuous-time plant.
//!
//! The plant is driven by the held signal, whose baseband spectrum is the sampled drive's times
//! the hold's transfer S(f). So a continuous-time linear part L (the rational fit of the FRF)
//! satisfies S·x = L·y + q(y) at the samples, not x = L·y + q(y): the hold biases eq. 18 unless
//! x is filtered by S first, and an exact inverse model is x = S⁻¹(L·y + q(y)).

use std::f64::consts::PI;

use num_complex::Complex64;

/// How a drive actually reaches the rig: what the identification and the strategies must
/// model between sample instants (DESIGN.md note 1). A rig resolves its configured hold to one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AppliedHold {
    /// The drive's slope at every step: fmi2SetRealInputDerivatives with order 1 (FMI 2.0),
    /// or the drive's `derivative` input (FMI 3.0).
    FirstOrder,
    /// Inputs held constant, drive advanced by half a sample (FFT for periodic records, Lagrange
    /// interpolation for transient ones) to keep x_i and y_i aligned.
    ZeroOrderCompensated,
    /// Inputs held constant, uncompensated (explicit `hold: zoh`).
    ZeroOrder,
}

impl AppliedHold {
    /// The hold in words, for reports and printouts.
    pub fn describe(self) -> &'static str {
        match self {
            AppliedHold::FirstOrder => "first-order hold (input derivatives)",
            AppliedHold::ZeroOrderCompensated => "zero-order hold, drive advanced by half a sample",
            AppliedHold::ZeroOrder => "zero-order hold, uncompensated",
        }
    }

    /// S(f) at frequency `f_hz` for sample rate `fs`, with u = f/fs and sinc(u) = sin(πu)/(πu):
    /// sinc² for the first-order hold (linear interpolation), sinc for the zero-order hold of the
    /// half-sample-advanced drive, sinc·e^{−jπu} for the plain zero-order hold (held over the step
    /// after each sample: half a sample late).
    pub fn transfer(self, f_hz: f64, fs: f64) -> Complex64 {
        let u = f_hz / fs;
        let sinc = if u.abs() < 1e-12 { 1.0 } else { (PI * u).sin() / (PI * u) };
        match self {
            AppliedHold::FirstOrder => Complex64::new(sinc * sinc, 0.0),
            AppliedHold::ZeroOrderCompensated => Complex64::new(sinc, 0.0),
            AppliedHold::ZeroOrder => Complex64::from_polar(sinc, -PI * u),
        }
    }

    /// S at the DFT bins 0..=N/2 of an `n`-sample record. A real record's Nyquist bin is real,
    /// so there (even n) S is replaced by |S|; otherwise the plain zero-order hold's −j there
    /// would make the operator singular.
    pub fn bins(self, n: usize, fs: f64) -> Vec<Complex64> {
        let mut s: Vec<Complex64> = (0..=n / 2).map(|l| self.transfer(l as f64 * fs / n as f64, fs)).collect();
        if n.is_multiple_of(2) {
            let nyquist = &mut s[n / 2];
            *nyquist = Complex64::new(nyquist.norm(), 0.0);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frf::first_order_hold_factor;

    #[test]
    fn transfers_of_the_three_holds() {
        let fs = 64.0;
        for f in [0.0, 1.4, 5.0, 20.0] {
            let foh = AppliedHold::FirstOrder.transfer(f, fs);
            assert!((foh.re - first_order_hold_factor(f, fs)).abs() < 1e-15 && foh.im == 0.0);
            let zc = AppliedHold::ZeroOrderCompensated.transfer(f, fs);
            assert!((zc.re * zc.re - foh.re).abs() < 1e-15);
            let z = AppliedHold::ZeroOrder.transfer(f, fs);
            assert!((z.norm() - zc.re).abs() < 1e-15);
            assert!((z.arg() + PI * f / fs).abs() < 1e-15);
        }
        assert!((AppliedHold::FirstOrder.transfer(5.0, fs).re - 0.98).abs() < 1e-3);
        assert_eq!(AppliedHold::FirstOrder.bins(8, fs).len(), 5);
        let nyquist = AppliedHold::ZeroOrder.bins(8, fs)[4];
        assert!(nyquist.im == 0.0 && (nyquist.re - 2.0 / PI).abs() < 1e-15);
    }
}
