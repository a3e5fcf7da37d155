//! The nonlinear part q of the identified inverse model f⁻¹(y) ≈ C̃y + q(y) (paper eq. 20) on
//! channel-major records, with its Jacobian q′ (eq. 23), for every form of q the study fits:
//! static polynomials of the responses ([`ResponseNonlinearity`]), polynomials of transformed
//! coordinates ([`TransformedNonlinearity`]), or one restoring law per channel ([`PerChannel`]:
//! the paper's polynomial or a fitted rhai model, of each drive's own response).

use super::strategy::Channels;
use crate::error::{Error, Result};
use crate::ident::Restoring;
use crate::ident::{ResponseNonlinearity, TransformedNonlinearity};

/// The nonlinear part q of the identified inverse model and its Jacobian.
pub trait InverseNonlinearity {
    fn n_inputs(&self) -> usize;
    fn n_outputs(&self) -> usize;
    /// The record length the model is planned for, if it has one.
    fn record_len(&self) -> Option<usize>;
    fn is_finite(&self) -> bool;
    /// q(y) for every drive channel.
    fn eval(&mut self, y: &[Vec<f64>]) -> Result<Channels>;
    /// q′(y) e for every drive channel.
    fn jacobian_apply(&mut self, y: &[Vec<f64>], e: &[Vec<f64>]) -> Result<Channels>;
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
    fn eval(&mut self, y: &[Vec<f64>]) -> Result<Channels> {
        Ok(ResponseNonlinearity::eval(self, y))
    }
    fn jacobian_apply(&mut self, y: &[Vec<f64>], e: &[Vec<f64>]) -> Result<Channels> {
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
    fn eval(&mut self, y: &[Vec<f64>]) -> Result<Channels> {
        TransformedNonlinearity::eval(self, y)
    }
    fn jacobian_apply(&mut self, y: &[Vec<f64>], e: &[Vec<f64>]) -> Result<Channels> {
        TransformedNonlinearity::jacobian_apply(self, y, e)
    }
}

/// Drive channel c gets q_c(y_c): one restoring law per channel of a square rig (one channel:
/// the paper's q).
#[derive(Clone)]
pub struct PerChannel<R> {
    pub laws: Vec<R>,
}

impl<R: Restoring> PerChannel<R> {
    pub fn new(laws: Vec<R>) -> Result<PerChannel<R>> {
        if laws.is_empty() {
            return Err(Error::invalid("a per-channel nonlinearity needs at least one channel"));
        }
        Ok(PerChannel { laws })
    }
}

impl<R: Restoring> InverseNonlinearity for PerChannel<R> {
    fn n_inputs(&self) -> usize {
        self.laws.len()
    }
    fn n_outputs(&self) -> usize {
        self.laws.len()
    }
    fn record_len(&self) -> Option<usize> {
        None
    }
    fn is_finite(&self) -> bool {
        self.laws.iter().all(Restoring::is_finite)
    }
    fn eval(&mut self, y: &[Vec<f64>]) -> Result<Channels> {
        self.laws.iter().zip(y).map(|(q, yc)| q.q(yc)).collect()
    }
    fn jacobian_apply(&mut self, y: &[Vec<f64>], e: &[Vec<f64>]) -> Result<Channels> {
        self.laws
            .iter()
            .zip(y)
            .zip(e)
            .map(|((q, yc), ec)| Ok(q.dq(yc)?.iter().zip(ec).map(|(d, v)| d * v).collect()))
            .collect()
    }
}
