//! A linear inverse model applied to records of any length: the block-circulant on the whole
//! record, or frame by frame with overlap-add. Which one is a property of the operator, so every
//! strategy built on it handles long records alike.

use super::overlap_add::OverlapAdd;
use crate::circulant_block::{BlockCirculant, IllConditionedBin, PseudoInverse};
use crate::error::Result;
use crate::frf::RationalMatrix;
use crate::system::Channels;

/// How a block-circulant is applied to a record.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LongRecordMethod {
    /// One FFT per channel of the whole record: the exact block-circulant.
    WholeRecord,
    /// Hann-tapered frames of `frame_len` at 50% overlap, each through the frame-length
    /// block-circulant, cross-faded back together ([`OverlapAdd`]).
    Framed { frame_len: usize },
}

/// A block-circulant operator on records of `len()` samples per channel.
#[derive(Clone)]
pub struct RecordOperator {
    op: BlockCirculant,
    framing: Option<OverlapAdd>,
    n: usize,
}

impl RecordOperator {
    /// The per-bin pseudo-inverse of `model` evaluated at the bins of the whole record or of one
    /// frame, with the bins it regularised.
    pub fn pseudo_inverse_of(
        model: &RationalMatrix,
        n: usize,
        fs: f64,
        method: LongRecordMethod,
        pinv: PseudoInverse,
    ) -> Result<(RecordOperator, Vec<IllConditionedBin>)> {
        let (len, framing) = match method {
            LongRecordMethod::WholeRecord => (n, None),
            LongRecordMethod::Framed { frame_len } => (frame_len, Some(OverlapAdd::new(frame_len)?)),
        };
        let inverted = BlockCirculant::new(&model.eval_bins(len, fs), len)?.pseudo_inverse(pinv)?;
        Ok((RecordOperator { op: inverted.operator, framing, n }, inverted.warnings))
    }

    pub fn rows(&self) -> usize {
        self.op.rows()
    }
    pub fn cols(&self) -> usize {
        self.op.cols()
    }
    /// Samples per channel of the records it applies to.
    pub fn len(&self) -> usize {
        self.n
    }
    pub fn is_empty(&self) -> bool {
        false
    }
    pub fn is_framed(&self) -> bool {
        self.framing.is_some()
    }

    pub fn apply(&mut self, x: &[Vec<f64>]) -> Result<Channels> {
        match &self.framing {
            None => Ok(self.op.apply(x)),
            Some(ola) => {
                let op = &mut self.op;
                ola.apply(x, &mut |frame| op.apply(frame))
            }
        }
    }
}

impl From<BlockCirculant> for RecordOperator {
    /// The whole-record operator.
    fn from(op: BlockCirculant) -> RecordOperator {
        let n = op.len();
        RecordOperator { op, framing: None, n }
    }
}
