//! A rhai nonlinearity model with its fitted parameters θ, as the restoring law q(y) that the
//! system-identification strategy applies (`runner_core::ident::Restoring`).

use std::sync::Arc;

use runner_core::ident::Restoring;

use super::Model;
use crate::error::{Error, Result};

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
    fn q(&self, y: &[f64]) -> runner_core::Result<Vec<f64>> {
        Ok(self.model.q_vec(y, &self.theta)?)
    }
    fn dq(&self, y: &[f64]) -> runner_core::Result<Vec<f64>> {
        Ok(self.model.dq_vec(y, &self.theta)?.values)
    }
    fn is_finite(&self) -> bool {
        self.theta.iter().all(|t| t.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runner_core::ident::Polynomial;

    #[test]
    fn polynomial_and_model_script_give_the_same_law() {
        let p = Polynomial::new(vec![0.01, -0.02, 0.003, 0.4]);
        let src = "fn params() { #{ a0: 0.0, a1: 0.0, a2: 0.0, a3: 0.0 } }\nfn basis(y) { [1.0, y, y * y, y * y * y] }";
        let model = Arc::new(Model::compile(src, "cubic.rhai", &[]).unwrap());
        let m = FittedModel::new(model.clone(), p.coefficients.clone()).unwrap();
        let y = [-2.0, -0.3, 0.0, 0.7, 1.9];
        for ((a, b), yi) in p.q(&y).unwrap().iter().zip(m.q(&y).unwrap()).zip(y) {
            assert!((a - b).abs() < 1e-12 && (a - p.eval(yi)).abs() < 1e-15);
        }
        // The script has no derivative: central differences, close to the exact q'.
        for ((a, b), yi) in p.dq(&y).unwrap().iter().zip(m.dq(&y).unwrap()).zip(y) {
            assert!((a - b).abs() < 1e-7 && (a - p.derivative(yi)).abs() < 1e-15, "q'({yi}): {a} vs {b}");
        }
        assert!(
            FittedModel::new(model.clone(), vec![0.0; 3])
                .err()
                .unwrap()
                .to_string()
                .contains("needs 4 finite parameters")
        );
        assert!(FittedModel::new(model, vec![0.0, f64::NAN, 0.0, 0.0]).is_err());
    }
}
