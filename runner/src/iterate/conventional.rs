//! The conventional algorithm (paper eqs. 10–13): a constant Jacobian B = C_h from the FRF
//! measured at full amplitude.

use num_complex::Complex64;

use super::strategy::Strategy;
use crate::circulant::Circulant;
use crate::error::Result;

#[derive(Clone)]
pub struct Conventional {
    c_h: Circulant,
}

impl Conventional {
    /// `frf_bins`: the smoothed full-amplitude FRF at bins 0..=N/2 of an `n`-sample record.
    pub fn new(frf_bins: &[Complex64], n: usize) -> Result<Conventional> {
        Ok(Conventional { c_h: Circulant::new(frf_bins, n)? })
    }
}

impl Strategy for Conventional {
    fn name(&self) -> &'static str {
        "conventional"
    }
    fn record_len(&self) -> usize {
        self.c_h.len()
    }
    /// x⁽⁰⁾ = C_h⁻¹ y^D (eq. 13).
    fn initial_drive(&mut self, target: &[f64]) -> Result<Vec<f64>> {
        Ok(self.c_h.apply_inverse(target))
    }
    fn observe(&mut self, _drive: &[f64], _response: &[f64]) -> Result<()> {
        Ok(())
    }
    fn direction(&mut self, error: &[f64]) -> Result<Vec<f64>> {
        Ok(self.c_h.apply_inverse(error))
    }
}
