//! The restoring law q(y) of the identified inverse f⁻¹(y) ≈ C̃y + q(y) (paper eq. 20), as the
//! system-identification strategy needs it on one channel: q and q′ over whole records
//! ([`crate::iterate::PerChannel`] takes one law per channel).
//!
//! Implemented for the fitted [`Polynomial`] here, and by the study for a rhai nonlinearity
//! model with its fitted parameters, so any model under `scripts/nonlinearity/` can drive sysid.

use crate::error::Result;
use crate::ident::Polynomial;

pub trait Restoring {
    /// q(y_i) for every sample.
    fn q(&self, y: &[f64]) -> Result<Vec<f64>>;
    /// q′(y_i) for every sample: the diagonal of the Jacobian term (eq. 23).
    fn dq(&self, y: &[f64]) -> Result<Vec<f64>>;
    /// Whether every coefficient is finite (a sysid model is refused otherwise).
    fn is_finite(&self) -> bool;
}

impl Restoring for Polynomial {
    fn q(&self, y: &[f64]) -> Result<Vec<f64>> {
        Ok(y.iter().map(|&v| self.eval(v)).collect())
    }
    fn dq(&self, y: &[f64]) -> Result<Vec<f64>> {
        Ok(y.iter().map(|&v| self.derivative(v)).collect())
    }
    fn is_finite(&self) -> bool {
        self.coefficients.iter().all(|a| a.is_finite())
    }
}
