//! The system-identification strategy on several channels: f⁻¹(y) ≈ C̃y + q(y) with C̃ the
//! per-bin pseudo-inverse of the low-level FRF matrix and q an [`InverseNonlinearity`] (static
//! polynomials of the responses, or polynomials of transformed coordinates), so
//! x⁽⁰⁾ = C̃y^D + q(y^D) and Bₙ⁻¹ = C̃ + q′(y⁽ⁿ⁾): no solve, O(N log N) per step.

use super::identify::ResponseNonlinearity;
use super::strategy::{MimoStrategy, Record};
use super::transformed::TransformedNonlinearity;
use crate::circulant_block::BlockCirculant;
use crate::error::{Error, Result};

/// The nonlinear part q of the identified inverse model and its Jacobian.
pub trait InverseNonlinearity {
    fn n_inputs(&self) -> usize;
    fn n_outputs(&self) -> usize;
    /// The record length the model is planned for, if it has one.
    fn record_len(&self) -> Option<usize>;
    fn is_finite(&self) -> bool;
    /// q(y) for every drive channel.
    fn eval(&mut self, y: &[Vec<f64>]) -> Result<Record>;
    /// q′(y) e for every drive channel.
    fn jacobian_apply(&mut self, y: &[Vec<f64>], e: &[Vec<f64>]) -> Result<Record>;
}

impl InverseNonlinearity for ResponseNonlinearity {
    fn n_inputs(&self) -> usize {
        ResponseNonlinearity::n_inputs(self)
    }
    fn n_outputs(&self) -> usize {
        ResponseNonlinearity::n_outputs(self)
    }
    fn record_len(&self) -> Option<usize> {
        None
    }
    fn is_finite(&self) -> bool {
        self.terms.iter().flatten().flatten().all(|p| p.coefficients.iter().all(|a| a.is_finite()))
    }
    fn eval(&mut self, y: &[Vec<f64>]) -> Result<Record> {
        Ok(ResponseNonlinearity::eval(self, y))
    }
    fn jacobian_apply(&mut self, y: &[Vec<f64>], e: &[Vec<f64>]) -> Result<Record> {
        Ok(ResponseNonlinearity::jacobian_apply(self, y, e))
    }
}

impl InverseNonlinearity for TransformedNonlinearity {
    fn n_inputs(&self) -> usize {
        TransformedNonlinearity::n_inputs(self)
    }
    fn n_outputs(&self) -> usize {
        TransformedNonlinearity::n_outputs(self)
    }
    fn record_len(&self) -> Option<usize> {
        Some(TransformedNonlinearity::record_len(self))
    }
    fn is_finite(&self) -> bool {
        TransformedNonlinearity::is_finite(self)
    }
    fn eval(&mut self, y: &[Vec<f64>]) -> Result<Record> {
        TransformedNonlinearity::eval(self, y)
    }
    fn jacobian_apply(&mut self, y: &[Vec<f64>], e: &[Vec<f64>]) -> Result<Record> {
        TransformedNonlinearity::jacobian_apply(self, y, e)
    }
}

#[derive(Clone)]
pub struct MimoSystemIdentification<Q = ResponseNonlinearity> {
    c_tilde: BlockCirculant,
    q: Q,
    response: Option<Record>,
}

impl<Q: InverseNonlinearity> MimoSystemIdentification<Q> {
    /// `c_tilde`: the linear inverse model (n_in × n_out per bin); `q` fitted against it.
    pub fn new(c_tilde: BlockCirculant, q: Q) -> Result<MimoSystemIdentification<Q>> {
        if q.n_inputs() != c_tilde.rows() || q.n_outputs() != c_tilde.cols() {
            return Err(Error::invalid(format!(
                "nonlinearity is {} × {}, the linear inverse {} × {}",
                q.n_inputs(),
                q.n_outputs(),
                c_tilde.rows(),
                c_tilde.cols()
            )));
        }
        if let Some(n) = q.record_len().filter(|&n| n != c_tilde.len()) {
            return Err(Error::invalid(format!(
                "nonlinearity is planned for {n} samples, the linear inverse for {}",
                c_tilde.len()
            )));
        }
        if !q.is_finite() {
            return Err(Error::invalid("nonlinearity coefficients must be finite"));
        }
        Ok(MimoSystemIdentification { c_tilde, q, response: None })
    }

    pub fn nonlinearity(&self) -> &Q {
        &self.q
    }
}

fn add_into(a: &mut [Vec<f64>], b: &[Vec<f64>]) {
    a.iter_mut().flatten().zip(b.iter().flatten()).for_each(|(x, y)| *x += y);
}

impl<Q: InverseNonlinearity> MimoStrategy for MimoSystemIdentification<Q> {
    fn name(&self) -> &'static str {
        "sysid"
    }
    fn record_len(&self) -> usize {
        self.c_tilde.len()
    }
    fn n_inputs(&self) -> usize {
        self.c_tilde.rows()
    }
    fn n_outputs(&self) -> usize {
        self.c_tilde.cols()
    }
    fn initial_drive(&mut self, target: &[Vec<f64>]) -> Result<Record> {
        let mut x = self.c_tilde.apply(target);
        add_into(&mut x, &self.q.eval(target)?);
        Ok(x)
    }
    fn observe(&mut self, _drive: &[Vec<f64>], response: &[Vec<f64>]) -> Result<()> {
        self.response = Some(response.to_vec());
        Ok(())
    }
    fn direction(&mut self, error: &[Vec<f64>]) -> Result<Record> {
        let y = self.response.as_ref().ok_or_else(|| Error::invalid("sysid direction requested before any run"))?;
        let mut p = self.c_tilde.apply(error);
        add_into(&mut p, &self.q.jacobian_apply(y, error)?);
        Ok(p)
    }
}
