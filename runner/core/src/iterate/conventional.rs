//! The conventional algorithm (paper eqs. 10–13): a constant Jacobian B = C_h, the
//! block-circulant of the smoothed full-amplitude FRF matrix, inverted per bin by the
//! regularised pseudo-inverse (for one channel exactly 1/H, eq. 13). The inverse method is the
//! same iteration with B⁻¹ estimated directly ([`Conventional::from_inverse_bins`]).

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::settling_tail::SettlingTail;
use super::strategy::{Channels, Strategy, one_by_one};
use crate::circulant_block::{BlockCirculant, IllConditionedBin, PseudoInverse};
use crate::error::Result;

#[derive(Clone)]
pub struct Conventional {
    inverse: BlockCirculant,
    warnings: Vec<IllConditionedBin>,
    name: &'static str,
    /// Records from rest: the inverse acts on each record extended by a settling tail.
    tail: Option<SettlingTail>,
}

impl Conventional {
    /// `frf_bins`: the smoothed FRF matrix (n_out × n_in) at bins 0..=N/2 of an `n`-sample record.
    pub fn new(frf_bins: &[DMatrix<Complex64>], n: usize, pinv: PseudoInverse) -> Result<Conventional> {
        let inverted = BlockCirculant::new(frf_bins, n)?.pseudo_inverse(pinv)?;
        Ok(Conventional { inverse: inverted.operator, warnings: inverted.warnings, name: "conventional", tail: None })
    }

    /// One drive and one response: `frf_bins` is H at bins 0..=N/2.
    pub fn single_channel(frf_bins: &[Complex64], n: usize) -> Result<Conventional> {
        Conventional::new(&one_by_one(frf_bins), n, PseudoInverse::default())
    }

    /// From an inverse model given directly (n_in × n_out per bin, e.g.
    /// [`crate::frf::FrfMatrix::inverse_estimate_bins`]): B⁻¹ is that operator.
    pub fn from_inverse_bins(inverse_bins: &[DMatrix<Complex64>], n: usize) -> Result<Conventional> {
        Ok(Conventional {
            inverse: BlockCirculant::new(inverse_bins, n)?,
            warnings: Vec::new(),
            name: "inverse",
            tail: None,
        })
    }

    /// Bins the pseudo-inverse regularised or warned about.
    pub fn warnings(&self) -> &[IllConditionedBin] {
        &self.warnings
    }

    /// For records from rest (transient mode): the inverse acts on each record extended by a
    /// settling tail of `decay` samples, `inverse_2n` the same inverse at twice the record length.
    pub fn with_settling_tail(mut self, inverse_2n: BlockCirculant, decay: usize) -> Result<Conventional> {
        let c = &self.inverse;
        self.tail = Some(SettlingTail::new(inverse_2n, (c.rows(), c.cols(), c.len()), decay, None)?);
        Ok(self)
    }

    fn apply(&mut self, v: &[Vec<f64>]) -> Channels {
        match self.tail.as_mut() {
            Some(tail) => tail.apply(v),
            None => self.inverse.apply(v),
        }
    }
}

impl Strategy for Conventional {
    fn name(&self) -> &'static str {
        self.name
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
    fn initial_drive(&mut self, target: &[Vec<f64>]) -> Result<Channels> {
        Ok(self.apply(target))
    }
    fn observe(&mut self, _drive: &[Vec<f64>], _response: &[Vec<f64>]) -> Result<()> {
        Ok(())
    }
    fn direction(&mut self, error: &[Vec<f64>]) -> Result<Channels> {
        Ok(self.apply(error))
    }
}
