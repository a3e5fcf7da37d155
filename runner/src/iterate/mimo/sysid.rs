//! The system-identification strategy on several channels: f⁻¹(y) ≈ C̃y + q(y) with C̃ the
//! per-bin pseudo-inverse of the low-level FRF matrix and q a [`ResponseNonlinearity`], so
//! x⁽⁰⁾ = C̃y^D + q(y^D) and Bₙ⁻¹ = C̃ + [diag q_ij′(y⁽ⁿ⁾)]: no solve, O(N log N) per step.

use super::identify::ResponseNonlinearity;
use super::strategy::{MimoStrategy, Record};
use crate::circulant_block::BlockCirculant;
use crate::error::{Error, Result};

#[derive(Clone)]
pub struct MimoSystemIdentification {
    c_tilde: BlockCirculant,
    q: ResponseNonlinearity,
    response: Option<Record>,
}

impl MimoSystemIdentification {
    /// `c_tilde`: the linear inverse model (n_in × n_out per bin); `q` fitted against it.
    pub fn new(c_tilde: BlockCirculant, q: ResponseNonlinearity) -> Result<MimoSystemIdentification> {
        if q.n_inputs() != c_tilde.rows() || q.n_outputs() != c_tilde.cols() {
            return Err(Error::invalid(format!(
                "nonlinearity is {} × {}, the linear inverse {} × {}",
                q.n_inputs(),
                q.n_outputs(),
                c_tilde.rows(),
                c_tilde.cols()
            )));
        }
        if q.terms.iter().flatten().flatten().any(|p| p.coefficients.iter().any(|a| !a.is_finite())) {
            return Err(Error::invalid("nonlinearity coefficients must be finite"));
        }
        Ok(MimoSystemIdentification { c_tilde, q, response: None })
    }

    pub fn nonlinearity(&self) -> &ResponseNonlinearity {
        &self.q
    }
}

fn add_into(a: &mut [Vec<f64>], b: &[Vec<f64>]) {
    a.iter_mut().flatten().zip(b.iter().flatten()).for_each(|(x, y)| *x += y);
}

impl MimoStrategy for MimoSystemIdentification {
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
        add_into(&mut x, &self.q.eval(target));
        Ok(x)
    }
    fn observe(&mut self, _drive: &[Vec<f64>], response: &[Vec<f64>]) -> Result<()> {
        self.response = Some(response.to_vec());
        Ok(())
    }
    fn direction(&mut self, error: &[Vec<f64>]) -> Result<Record> {
        let y = self.response.as_ref().ok_or_else(|| Error::invalid("sysid direction requested before any run"))?;
        let mut p = self.c_tilde.apply(error);
        add_into(&mut p, &self.q.jacobian_apply(y, error));
        Ok(p)
    }
}
