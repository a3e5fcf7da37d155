//! A rational transfer function H(s) = N(s)/D(s): the smoothed FRF, evaluable at any frequency.

use std::f64::consts::PI;

use num_complex::Complex64;

use crate::error::{Error, Result};

/// H(s) = Σ bᵢ σⁱ / Σ aᵢ σⁱ in the scaled variable σ = s/ω_ref, with the denominator monic
/// (a_nd = 1). Scaling keeps the coefficients O(1) for any frequency range.
#[derive(Clone, Debug, PartialEq)]
pub struct RationalModel {
    num: Vec<f64>,
    den: Vec<f64>,
    omega_ref: f64,
    residual: f64,
    iterations: usize,
    converged: bool,
}

/// Natural frequency and damping ratio of a second-order denominator s² + a1 s + a0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SecondOrder {
    pub natural_frequency_hz: f64,
    pub damping_ratio: f64,
}

/// Physical parameters of m y'' + c y' + k y = k_x x + c_x x' for the 1/2-order model.
///
/// A displacement-to-displacement FRF fixes only ratios (k/m, c/m, k_x/m), so one absolute
/// quantity must be known: here the moving mass m. For the Duffing rig, whose drive is
/// displacement-equivalent (force = k·x), k_x = k (static gain 1) and c_x = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassSpringDamper {
    pub m: f64,
    pub c: f64,
    pub k: f64,
    /// Force per unit drive, m·b0.
    pub drive_stiffness: f64,
    /// Force per unit drive rate, m·b1.
    pub drive_damping: f64,
}

impl RationalModel {
    /// From coefficients in ascending powers of the scaled variable s/ω_ref. The denominator is
    /// normalised to be monic; `residual` and `iterations` describe the fit that produced it.
    pub(crate) fn from_scaled(
        num: Vec<f64>,
        den: Vec<f64>,
        omega_ref: f64,
        residual: f64,
        iterations: usize,
    ) -> Result<Self> {
        let lead = *den.last().ok_or_else(|| Error::invalid("rational model needs a denominator"))?;
        if lead == 0.0 || !lead.is_finite() || num.is_empty() || omega_ref.is_nan() || omega_ref <= 0.0 {
            return Err(Error::Numeric("rational model has a zero leading denominator coefficient".into()));
        }
        let num: Vec<f64> = num.iter().map(|b| b / lead).collect();
        let den: Vec<f64> = den.iter().map(|a| a / lead).collect();
        if num.iter().chain(&den).any(|v| !v.is_finite()) {
            return Err(Error::Numeric("rational model coefficients are not finite".into()));
        }
        Ok(RationalModel { num, den, omega_ref, residual, iterations, converged: true })
    }

    pub(crate) fn with_fit_quality(mut self, residual: f64, converged: bool) -> Self {
        self.residual = residual;
        self.converged = converged;
        self
    }

    /// From physical coefficients in ascending powers of s: H(s) = Σ bᵢ sⁱ / Σ aᵢ sⁱ.
    pub fn from_coefficients(numerator: &[f64], denominator: &[f64]) -> Result<Self> {
        RationalModel::from_scaled(numerator.to_vec(), denominator.to_vec(), 1.0, 0.0, 0)
    }

    /// Numerator coefficients in ascending powers of s (denominator monic).
    pub fn numerator(&self) -> Vec<f64> {
        let nd = self.den.len() - 1;
        self.num.iter().enumerate().map(|(i, b)| b * self.omega_ref.powi((nd - i) as i32)).collect()
    }

    /// Monic denominator coefficients in ascending powers of s.
    pub fn denominator(&self) -> Vec<f64> {
        let nd = self.den.len() - 1;
        self.den.iter().enumerate().map(|(i, a)| a * self.omega_ref.powi((nd - i) as i32)).collect()
    }

    pub fn numerator_order(&self) -> usize {
        self.num.len() - 1
    }

    pub fn denominator_order(&self) -> usize {
        self.den.len() - 1
    }

    /// Weighted relative rms misfit √(Σ w|H − Ĥ|² / Σ w|H|²) over the fitted bins.
    pub fn residual(&self) -> f64 {
        self.residual
    }

    /// Sanathanan–Koerner iterations the fit used.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Whether the iteration met its tolerance (false: stopped at the iteration limit).
    pub fn converged(&self) -> bool {
        self.converged
    }

    /// H at complex frequency s (rad/s).
    pub fn eval_s(&self, s: Complex64) -> Complex64 {
        let sigma = s / self.omega_ref;
        let horner = |c: &[f64]| c.iter().rev().fold(Complex64::default(), |acc, &v| acc * sigma + v);
        horner(&self.num) / horner(&self.den)
    }

    /// H at frequency f in Hz (s = j 2π f).
    pub fn eval(&self, f_hz: f64) -> Complex64 {
        self.eval_s(Complex64::new(0.0, 2.0 * PI * f_hz))
    }

    /// H at every DFT bin l = 0..=n/2 (f = l·fs/n) of an n-sample record, DC included: the
    /// half-spectrum the circulant operators C_h and C̃ are built from.
    pub fn eval_bins(&self, n: usize, fs: f64) -> Vec<Complex64> {
        (0..=n / 2).map(|l| self.eval(l as f64 * fs / n as f64)).collect()
    }

    /// The roots of the denominator in rad/s: the eigenvalues of its companion matrix (in the
    /// scaled variable, where the coefficients are O(1), then scaled back).
    pub fn poles(&self) -> Vec<Complex64> {
        let n = self.den.len() - 1;
        if n == 0 {
            return Vec::new();
        }
        let companion = nalgebra::DMatrix::from_fn(n, n, |i, j| {
            if i == 0 {
                -self.den[n - 1 - j]
            } else if i == j + 1 {
                1.0
            } else {
                0.0
            }
        });
        companion.complex_eigenvalues().iter().map(|p| p * self.omega_ref).collect()
    }

    /// H(0).
    pub fn static_gain(&self) -> f64 {
        self.num[0] / self.den[0]
    }

    /// For a second-order denominator with a0, a1 ≥ 0 and a0 > 0: f_n = √a0/2π, ζ = a1/(2√a0).
    pub fn second_order(&self) -> Option<SecondOrder> {
        let a = self.denominator();
        if a.len() != 3 || a[0].is_nan() || a[0] <= 0.0 {
            return None;
        }
        Some(SecondOrder { natural_frequency_hz: a[0].sqrt() / (2.0 * PI), damping_ratio: a[1] / (2.0 * a[0].sqrt()) })
    }

    /// m, c, k of the 1/2-order model given the known moving mass: k = m·a0, c = m·a1
    /// (see [`MassSpringDamper`] for why the mass must be supplied).
    pub fn mass_spring_damper(&self, mass: f64) -> Result<MassSpringDamper> {
        if !(mass > 0.0 && mass.is_finite()) {
            return Err(Error::invalid(format!("mass must be positive, got {mass}")));
        }
        if self.denominator_order() != 2 || self.numerator_order() > 1 {
            return Err(Error::invalid(format!(
                "mass-spring-damper parameters need a numerator of order <= 1 over a denominator of order 2, model is {}/{}",
                self.numerator_order(),
                self.denominator_order()
            )));
        }
        let (a, b) = (self.denominator(), self.numerator());
        Ok(MassSpringDamper {
            m: mass,
            c: mass * a[1],
            k: mass * a[0],
            drive_stiffness: mass * b[0],
            drive_damping: mass * b.get(1).copied().unwrap_or(0.0),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluation_scaling_and_parameters() {
        // k/(m s² + c s + k) with m = 100, c = 125.66, k = 3947.84 → monic form.
        let (m, c, k) = (100.0, 125.66, 3947.84);
        let plain = RationalModel::from_coefficients(&[k / m], &[k / m, c / m, 1.0]).unwrap();
        let scaled =
            RationalModel::from_scaled(vec![k / m / 4.0], vec![k / m / 4.0, c / m / 2.0, 1.0], 2.0, 0.0, 0).unwrap();
        for f in [0.0, 0.3, 1.0, 7.0] {
            let w = 2.0 * PI * f;
            let exact = Complex64::new(k, 0.0) / Complex64::new(k - m * w * w, c * w);
            assert!((plain.eval(f) - exact).norm() < 1e-12 * exact.norm());
            assert!((scaled.eval(f) - exact).norm() < 1e-12 * exact.norm());
        }
        let bins = scaled.eval_bins(2048, 64.0);
        assert_eq!(bins.len(), 1025);
        assert!((bins[0] - 1.0).norm() < 1e-14);
        assert!((bins[32] - scaled.eval(1.0)).norm() < 1e-14);
        let p = scaled.mass_spring_damper(m).unwrap();
        assert!((p.k - k).abs() < 1e-9 && (p.c - c).abs() < 1e-9 && (p.drive_stiffness - k).abs() < 1e-9);
        let so = scaled.second_order().unwrap();
        assert!((so.natural_frequency_hz - (k / m).sqrt() / (2.0 * PI)).abs() < 1e-12);
        assert!((so.damping_ratio - c / (2.0 * (k * m).sqrt())).abs() < 1e-12);
        assert!(scaled.mass_spring_damper(-1.0).is_err());
        // poles of m s² + c s + k: −c/2m ± j√(k/m − (c/2m)²)
        let (sigma, wd) = (c / (2.0 * m), (k / m - (c / (2.0 * m)).powi(2)).sqrt());
        let mut poles = scaled.poles();
        poles.sort_by(|a, b| a.im.total_cmp(&b.im));
        assert!((poles[0] - Complex64::new(-sigma, -wd)).norm() < 1e-9 * wd, "{poles:?}");
        assert!((poles[1] - Complex64::new(-sigma, wd)).norm() < 1e-9 * wd, "{poles:?}");
    }
}
