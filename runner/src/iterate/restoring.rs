//! The restoring law q(y) of the identified inverse f⁻¹(y) ≈ C̃y + q(y) (paper eq. 20), as the
//! system-identification strategy needs it: q and q′ over whole records.
//!
//! Implemented for the fitted [`Polynomial`] and for a rhai nonlinearity model with its fitted
//! parameters ([`FittedModel`]), so any model under `scripts/nonlinearity/` can drive sysid.

use std::sync::Arc;

use crate::error::{Error, Result};
use crate::ident::Polynomial;
use crate::nonlinearity::Model;

pub trait Restoring {
    /// q(y_i) for every sample.
    fn q(&self, y: &[f64]) -> Result<Vec<f64>>;
    /// q′(y_i) for every sample: the diagonal of the Jacobian term (eq. 23).
    fn dq(&self, y: &[f64]) -> Result<Vec<f64>>;
}

impl Restoring for Polynomial {
    fn q(&self, y: &[f64]) -> Result<Vec<f64>> {
        Ok(y.iter().map(|&v| self.eval(v)).collect())
    }
    fn dq(&self, y: &[f64]) -> Result<Vec<f64>> {
        Ok(y.iter().map(|&v| self.derivative(v)).collect())
    }
}

/// A compiled nonlinearity model with fitted parameters θ.
#[derive(Clone)]
pub struct FittedModel {
    pub model: Arc<Model>,
    pub theta: Vec<f64>,
}

impl FittedModel {
    pub fn new(model: Arc<Model>, theta: Vec<f64>) -> Result<FittedModel> {
        if theta.len() != model.parameter_names().len() || theta.iter().any(|t| !t.is_finite()) {
            return Err(Error::invalid(format!(
                "model {} needs {} finite parameters ({}), got {:?}",
                model.origin().display(),
                model.parameter_names().len(),
                model.parameter_names().join(", "),
                theta
            )));
        }
        Ok(FittedModel { model, theta })
    }
}

impl Restoring for FittedModel {
    fn q(&self, y: &[f64]) -> Result<Vec<f64>> {
        self.model.q_vec(y, &self.theta)
    }
    fn dq(&self, y: &[f64]) -> Result<Vec<f64>> {
        Ok(self.model.dq_vec(y, &self.theta)?.values)
    }
}
