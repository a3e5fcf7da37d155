//! The conventional algorithm on several channels: a constant block-circulant C_h from the
//! full-amplitude FRF matrix, inverted per bin by the regularised pseudo-inverse.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::strategy::{MimoStrategy, Record};
use crate::circulant_block::{BlockCirculant, IllConditionedBin, PseudoInverse};
use crate::error::Result;

#[derive(Clone)]
pub struct MimoConventional {
    inverse: BlockCirculant,
    warnings: Vec<IllConditionedBin>,
}

impl MimoConventional {
    /// `frf_bins`: the smoothed FRF matrix (n_out × n_in) at bins 0..=N/2 of an `n`-sample record.
    pub fn new(frf_bins: &[DMatrix<Complex64>], n: usize, pinv: PseudoInverse) -> Result<MimoConventional> {
        let inverted = BlockCirculant::new(frf_bins, n)?.pseudo_inverse(pinv)?;
        Ok(MimoConventional { inverse: inverted.operator, warnings: inverted.warnings })
    }

    /// From an inverse model given directly (n_in × n_out per bin, e.g.
    /// [`crate::frf::FrfMatrix::inverse_estimate_bins`]): B⁻¹ is that operator.
    pub fn from_inverse_bins(inverse_bins: &[DMatrix<Complex64>], n: usize) -> Result<MimoConventional> {
        Ok(MimoConventional { inverse: BlockCirculant::new(inverse_bins, n)?, warnings: Vec::new() })
    }

    /// Bins the pseudo-inverse regularised or warned about.
    pub fn warnings(&self) -> &[IllConditionedBin] {
        &self.warnings
    }
}

impl MimoStrategy for MimoConventional {
    fn name(&self) -> &'static str {
        "conventional"
    }
    fn record_len(&self) -> usize {
        self.inverse.len()
    }
    fn n_inputs(&self) -> usize {
        self.inverse.rows()
    }
    fn n_outputs(&self) -> usize {
        self.inverse.cols()
    }
    fn initial_drive(&mut self, target: &[Vec<f64>]) -> Result<Record> {
        Ok(self.inverse.apply(target))
    }
    fn observe(&mut self, _drive: &[Vec<f64>], _response: &[Vec<f64>]) -> Result<()> {
        Ok(())
    }
    fn direction(&mut self, error: &[Vec<f64>]) -> Result<Record> {
        Ok(self.inverse.apply(error))
    }
}
