//! The polynomial nonlinearity q(y) = a0 + a1 y + … + ad y^d (paper eq. 19) and its weighted
//! least-squares fit.

use super::TallLeastSquares;
use crate::error::{Error, Result};

/// Coefficients in ascending powers: `coefficients[k]` multiplies y^k.
#[derive(Clone, Debug, PartialEq)]
pub struct Polynomial {
    pub coefficients: Vec<f64>,
}

impl Polynomial {
    pub fn new(coefficients: Vec<f64>) -> Polynomial {
        Polynomial { coefficients }
    }

    pub fn degree(&self) -> usize {
        self.coefficients.len().saturating_sub(1)
    }

    /// q(y) by Horner's rule.
    pub fn eval(&self, y: f64) -> f64 {
        self.coefficients.iter().rev().fold(0.0, |acc, &a| acc * y + a)
    }

    /// q′(y), the diagonal of the nonlinear Jacobian term (paper eq. 23).
    pub fn derivative(&self, y: f64) -> f64 {
        self.coefficients.iter().enumerate().skip(1).rev().fold(0.0, |acc, (k, &a)| acc * y + k as f64 * a)
    }
}

/// The result of one weighted fit: the polynomial and its weighted residual sum of squares.
#[derive(Clone, Debug)]
pub struct PolynomialFit {
    pub polynomial: Polynomial,
    pub weighted_rss: f64,
}

/// Weighted least squares of `r ≈ q(y)` with weights `w` (zero weight drops a sample).
///
/// The abscissa is scaled to [-1, 1] before the Vandermonde rows are formed and solved
/// ([`TallLeastSquares`]: an SVD of their triangular factor), which keeps the fit well conditioned
/// for the degrees used here.
pub fn fit_polynomial(y: &[f64], r: &[f64], w: &[f64], degree: usize) -> Result<PolynomialFit> {
    if y.len() != r.len() || y.len() != w.len() {
        return Err(Error::invalid(format!(
            "polynomial fit needs equal lengths, got y {}, r {}, weights {}",
            y.len(),
            r.len(),
            w.len()
        )));
    }
    let used: Vec<usize> = (0..y.len()).filter(|&i| w[i] > 0.0).collect();
    if used.len() <= degree + 1 {
        return Err(Error::invalid(format!(
            "a degree-{degree} fit needs more than {} samples with non-zero weight, got {}",
            degree + 1,
            used.len()
        )));
    }
    if used.iter().any(|&i| !(y[i].is_finite() && r[i].is_finite() && w[i].is_finite())) {
        return Err(Error::Numeric("non-finite sample in the nonlinearity fit".into()));
    }
    let scale = used.iter().map(|&i| y[i].abs()).fold(0.0, f64::max);
    if scale == 0.0 {
        return Err(Error::Numeric("response is identically zero: nothing to fit".into()));
    }
    let mut ls = TallLeastSquares::new(degree + 1);
    for &i in &used {
        let (sw, t) = (w[i].sqrt(), y[i] / scale);
        ls.push((0..=degree).map(|k| sw * t.powi(k as i32)), sw * r[i]);
    }
    let (c, weighted_rss) = ls.solve().map_err(|e| Error::Numeric(format!("polynomial {e}")))?;
    let coefficients = (0..=degree).map(|k| c[k] / scale.powi(k as i32)).collect();
    Ok(PolynomialFit { polynomial: Polynomial::new(coefficients), weighted_rss })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eval_and_derivative() {
        let p = Polynomial::new(vec![1.0, -2.0, 0.5, 0.4]);
        let y = 1.5;
        assert!((p.eval(y) - (1.0 - 3.0 + 0.5 * 2.25 + 0.4 * 3.375)).abs() < 1e-14);
        assert!((p.derivative(y) - (-2.0 + 1.5 + 1.2 * 2.25)).abs() < 1e-14);
        assert_eq!(p.degree(), 3);
    }

    #[test]
    fn recovers_exact_cubic_and_respects_weights() {
        let y: Vec<f64> = (0..200).map(|i| -2.0 + 4.0 * i as f64 / 199.0).collect();
        let truth = Polynomial::new(vec![0.01, -0.02, 0.003, 0.4]);
        let mut r: Vec<f64> = y.iter().map(|&v| truth.eval(v)).collect();
        let mut w = vec![1.0; y.len()];
        // An outlier with zero weight must not matter.
        r[10] += 100.0;
        w[10] = 0.0;
        let fit = fit_polynomial(&y, &r, &w, 3).unwrap();
        for (a, b) in fit.polynomial.coefficients.iter().zip(&truth.coefficients) {
            assert!((a - b).abs() < 1e-10, "{a} vs {b}");
        }
        assert!(fit.weighted_rss < 1e-18);
        assert!(fit_polynomial(&y[..3], &r[..3], &w[..3], 3).is_err());
    }
}
