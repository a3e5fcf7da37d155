//! The system-identification strategy (paper section 5): f⁻¹(y) ≈ C̃y + q(y) (eq. 20), so
//! x⁽⁰⁾ = C̃y^D + q(y^D) (eq. 21) and Bₙ⁻¹ = C̃ + q′(y⁽ⁿ⁾) (eqs. 22–24): no solve, O(N log N)
//! per step.
//!
//! C̃ is the per-bin pseudo-inverse of the low-level FRF (matrix) at every bin (eq. 15; for one
//! channel 1/H̃), applied to the whole record or frame by frame ([`RecordOperator`]); q is any
//! [`InverseNonlinearity`]. With a hold ([`SystemIdentification::with_hold`]) and C̃ the
//! continuous-time linear part, the model is x = S⁻¹(C̃y + q(y)), S the hold's transfer: the
//! plant sees the held drive.

use num_complex::Complex64;

use super::inverse_nonlinearity::{InverseNonlinearity, PerChannel};
use super::settling_tail::SettlingTail;
use super::stacked::axpy;
use super::strategy::{Channels, Strategy, one_by_one};
use crate::circulant::Circulant;
use crate::circulant_block::{BlockCirculant, PseudoInverse};
use crate::error::{Error, Result};
use crate::hold::AppliedHold;
use crate::ident::Restoring;
use crate::longrecord::RecordOperator;

#[derive(Clone)]
pub struct SystemIdentification<Q> {
    c_tilde: RecordOperator,
    q: Q,
    response: Option<Channels>,
    /// The hold's transfer S, whose inverse is applied to every drive channel of C̃y + q(y).
    hold: Option<Circulant>,
    /// Records from rest: C̃ and the hold act on each record extended by a settling tail.
    tail: Option<SettlingTail>,
}

impl<R: Restoring> SystemIdentification<PerChannel<R>> {
    /// One drive and one response: `low_amplitude_frf_bins` is H̃ at bins 0..=N/2, `q` the
    /// identified restoring law (the fitted polynomial or a rhai model).
    pub fn single_channel(low_amplitude_frf_bins: &[Complex64], q: R, n: usize) -> Result<Self> {
        let c_tilde = BlockCirculant::new(&one_by_one(low_amplitude_frf_bins), n)?
            .pseudo_inverse(PseudoInverse::default())?
            .operator;
        SystemIdentification::new(c_tilde, PerChannel::new(vec![q])?)
    }
}

impl<Q: InverseNonlinearity> SystemIdentification<Q> {
    /// `c_tilde`: the linear inverse model (n_in × n_out per bin); `q` fitted against it.
    pub fn new(c_tilde: impl Into<RecordOperator>, q: Q) -> Result<SystemIdentification<Q>> {
        let c_tilde = c_tilde.into();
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
        Ok(SystemIdentification { c_tilde, q, response: None, hold: None, tail: None })
    }

    /// Models the rig's hold: x = S⁻¹(C̃y + q(y)). Use it when C̃ is a continuous-time model
    /// (the rational fit) and q was identified from [`crate::ident::held_drive`]; with C̃ from a
    /// sampled FRF (which already contains S) it would count the hold twice.
    pub fn with_hold(mut self, hold: AppliedHold, sample_rate: f64) -> Result<SystemIdentification<Q>> {
        let n = self.c_tilde.len();
        self.hold = Some(Circulant::new(&hold.bins(n, sample_rate), n)?);
        Ok(self)
    }

    /// For records from rest (transient mode): the model and its Jacobian act on each record
    /// extended by a settling tail of `decay` samples, with `c_tilde_2n` the same inverse at twice
    /// the record length ([`SettlingTail`]). Static nonlinearities only: a transformed one is
    /// planned for the record's length.
    pub fn with_settling_tail(
        mut self,
        c_tilde_2n: BlockCirculant,
        decay: usize,
        hold: Option<(AppliedHold, f64)>,
    ) -> Result<SystemIdentification<Q>> {
        if self.q.record_len().is_some() {
            return Err(Error::invalid(
                "the settling tail needs a static nonlinearity; transformed coordinates are planned for the record",
            ));
        }
        if self.c_tilde.is_framed() {
            return Err(Error::invalid("the settling tail needs the whole-record inverse, not overlap-add frames"));
        }
        let c = &self.c_tilde;
        self.tail = Some(SettlingTail::new(c_tilde_2n, (c.rows(), c.cols(), c.len()), decay, hold)?);
        Ok(self)
    }

    pub fn nonlinearity(&self) -> &Q {
        &self.q
    }

    fn unhold(&mut self, v: Channels) -> Channels {
        match self.hold.as_mut() {
            Some(s) => v.iter().map(|c| s.apply_inverse(c)).collect(),
            None => v,
        }
    }
}

impl<Q: InverseNonlinearity> Strategy for SystemIdentification<Q> {
    fn name(&self) -> &'static str {
        if self.c_tilde.is_framed() { "sysid (overlap-add)" } else { "sysid" }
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
    fn initial_drive(&mut self, target: &[Vec<f64>]) -> Result<Channels> {
        if let Some(tail) = self.tail.as_mut() {
            let ext = tail.extend_all(target);
            let qv = self.q.eval(&ext)?;
            return Ok(tail.inverse_of_extended(&ext, &qv, target[0].len()));
        }
        let mut x = self.c_tilde.apply(target)?;
        axpy(1.0, &self.q.eval(target)?, &mut x);
        Ok(self.unhold(x))
    }
    fn observe(&mut self, _drive: &[Vec<f64>], response: &[Vec<f64>]) -> Result<()> {
        self.response = Some(response.to_vec());
        Ok(())
    }
    fn direction(&mut self, error: &[Vec<f64>]) -> Result<Channels> {
        let y = self.response.as_ref().ok_or_else(|| Error::invalid("sysid direction requested before any run"))?;
        if let Some(tail) = self.tail.as_mut() {
            let (ext_e, ext_y) = (tail.extend_all(error), tail.extend_all(y));
            let jacobian = self.q.jacobian_apply(&ext_y, &ext_e)?;
            return Ok(tail.inverse_of_extended(&ext_e, &jacobian, error[0].len()));
        }
        let mut p = self.c_tilde.apply(error)?;
        axpy(1.0, &self.q.jacobian_apply(y, error)?, &mut p);
        Ok(self.unhold(p))
    }
}
