//! The system-identification strategy (paper section 5): f⁻¹(y) ≈ C̃y + q(y) (eq. 20), so
//! x⁽⁰⁾ = C̃y^D + q(y^D) (eq. 21) and Bₙ⁻¹ = C̃ + diag q′(y⁽ⁿ⁾) (eqs. 22–24).
//!
//! C̃ is the circulant whose DFT action is Y_l / H̃_l (eq. 15) with H̃ the low-amplitude FRF at
//! every bin. The step is one circulant product plus a diagonal: O(N log N), no solve.
//! q is any [`Restoring`] law: the fitted polynomial by default, or a fitted rhai model.
//! With a hold ([`SystemIdentification::with_hold`]) and C̃ the continuous-time linear part,
//! the model is x = S⁻¹(C̃y + q(y)), S the hold's transfer: the plant sees the held drive.

use num_complex::Complex64;

use super::restoring::Restoring;
use super::strategy::Strategy;
use crate::circulant::Circulant;
use crate::error::{Error, Result};
use crate::ident::Polynomial;
use crate::simulate::AppliedHold;

#[derive(Clone)]
pub struct SystemIdentification<R = Polynomial> {
    h_tilde: Circulant,
    q: R,
    response: Option<Vec<f64>>,
    /// The hold's transfer S, whose inverse is applied to C̃y + q(y).
    hold: Option<Circulant>,
}

impl SystemIdentification {
    /// `low_amplitude_frf_bins`: H̃ at bins 0..=N/2; `q`: the identified nonlinearity.
    pub fn new(low_amplitude_frf_bins: &[Complex64], q: Polynomial, n: usize) -> Result<SystemIdentification> {
        if q.coefficients.iter().any(|a| !a.is_finite()) {
            return Err(Error::invalid(format!("nonlinearity coefficients must be finite, got {:?}", q.coefficients)));
        }
        Ok(SystemIdentification { h_tilde: Circulant::new(low_amplitude_frf_bins, n)?, q, response: None, hold: None })
    }

    pub fn nonlinearity(&self) -> &Polynomial {
        &self.q
    }
}

impl<R: Restoring> SystemIdentification<R> {
    /// Like [`SystemIdentification::new`] with any restoring law (e.g. a fitted rhai model).
    pub fn with_restoring(low_amplitude_frf_bins: &[Complex64], q: R, n: usize) -> Result<SystemIdentification<R>> {
        Ok(SystemIdentification { h_tilde: Circulant::new(low_amplitude_frf_bins, n)?, q, response: None, hold: None })
    }

    pub fn restoring(&self) -> &R {
        &self.q
    }

    /// Models the rig's hold: x = S⁻¹(C̃y + q(y)). Use it when C̃ is a continuous-time model
    /// (the rational fit) and q was identified from [`crate::ident::held_drive`]; with C̃ from a
    /// sampled FRF (which already contains S) it would count the hold twice.
    pub fn with_hold(mut self, hold: AppliedHold, sample_rate: f64) -> Result<SystemIdentification<R>> {
        let n = self.h_tilde.len();
        self.hold = Some(Circulant::new(&hold.bins(n, sample_rate), n)?);
        Ok(self)
    }

    fn unhold(&mut self, v: Vec<f64>) -> Vec<f64> {
        match self.hold.as_mut() {
            Some(s) => s.apply_inverse(&v),
            None => v,
        }
    }
}

impl<R: Restoring> Strategy for SystemIdentification<R> {
    fn name(&self) -> &'static str {
        "sysid"
    }
    fn record_len(&self) -> usize {
        self.h_tilde.len()
    }
    fn initial_drive(&mut self, target: &[f64]) -> Result<Vec<f64>> {
        let mut x = self.h_tilde.apply_inverse(target);
        for (xi, q) in x.iter_mut().zip(self.q.q(target)?) {
            *xi += q;
        }
        Ok(self.unhold(x))
    }
    fn observe(&mut self, _drive: &[f64], response: &[f64]) -> Result<()> {
        self.response = Some(response.to_vec());
        Ok(())
    }
    fn direction(&mut self, error: &[f64]) -> Result<Vec<f64>> {
        let y = self.response.as_ref().ok_or_else(|| Error::invalid("sysid direction requested before any run"))?;
        let mut p = self.h_tilde.apply_inverse(error);
        for ((pi, &e), dq) in p.iter_mut().zip(error).zip(self.q.dq(y)?) {
            *pi += dq * e;
        }
        Ok(self.unhold(p))
    }
}
