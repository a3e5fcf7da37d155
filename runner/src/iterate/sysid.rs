//! The system-identification strategy (paper section 5): f⁻¹(y) ≈ C̃y + q(y) (eq. 20), so
//! x⁽⁰⁾ = C̃y^D + q(y^D) (eq. 21) and Bₙ⁻¹ = C̃ + diag q′(y⁽ⁿ⁾) (eqs. 22–24).
//!
//! C̃ is the circulant whose DFT action is Y_l / H̃_l (eq. 15) with H̃ the low-amplitude FRF at
//! every bin. The step is one circulant product plus a diagonal: O(N log N), no solve.
//! q is any [`Restoring`] law: the fitted polynomial by default, or a fitted rhai model.

use num_complex::Complex64;

use super::restoring::Restoring;
use super::strategy::Strategy;
use crate::circulant::Circulant;
use crate::error::{Error, Result};
use crate::ident::Polynomial;

#[derive(Clone)]
pub struct SystemIdentification<R = Polynomial> {
    h_tilde: Circulant,
    q: R,
    response: Option<Vec<f64>>,
}

impl SystemIdentification {
    /// `low_amplitude_frf_bins`: H̃ at bins 0..=N/2; `q`: the identified nonlinearity.
    pub fn new(low_amplitude_frf_bins: &[Complex64], q: Polynomial, n: usize) -> Result<SystemIdentification> {
        if q.coefficients.iter().any(|a| !a.is_finite()) {
            return Err(Error::invalid(format!("nonlinearity coefficients must be finite, got {:?}", q.coefficients)));
        }
        Ok(SystemIdentification { h_tilde: Circulant::new(low_amplitude_frf_bins, n)?, q, response: None })
    }

    pub fn nonlinearity(&self) -> &Polynomial {
        &self.q
    }
}

impl<R: Restoring> SystemIdentification<R> {
    /// Like [`SystemIdentification::new`] with any restoring law (e.g. a fitted rhai model).
    pub fn with_restoring(low_amplitude_frf_bins: &[Complex64], q: R, n: usize) -> Result<SystemIdentification<R>> {
        Ok(SystemIdentification { h_tilde: Circulant::new(low_amplitude_frf_bins, n)?, q, response: None })
    }

    pub fn restoring(&self) -> &R {
        &self.q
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
        Ok(x)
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
        Ok(p)
    }
}
