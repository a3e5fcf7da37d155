//! The MIMO sysid strategy for long records, with the circulant part C̃e done either on the
//! whole record or frame by frame.

use super::overlap_add::OverlapAdd;
use crate::circulant_block::{BlockCirculant, PseudoInverse};
use crate::error::{Error, Result};
use crate::frf::RationalMatrix;
use crate::iterate::mimo::{MimoStrategy, Record, ResponseNonlinearity};

/// How C̃ is applied to a long record.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LongRecordMethod {
    /// One FFT per channel of the whole record: the exact block-circulant.
    WholeRecord,
    /// Hann-tapered frames of `frame_len` at 50% overlap, each through the frame-length
    /// block-circulant, cross-faded back together ([`OverlapAdd`]).
    Framed { frame_len: usize },
}

/// Sysid (x = C̃y + q(y), Bₙ⁻¹ = C̃ + [diag q′]) for records of any length. C̃ is the per-bin
/// pseudo-inverse of the smoothed low-level FRF matrix, evaluated at the bins of the whole record
/// or of one frame. The diagonal term is local and applied sample by sample in both methods.
pub struct LongRecordSysid {
    c_tilde: BlockCirculant,
    framing: Option<OverlapAdd>,
    q: ResponseNonlinearity,
    n: usize,
    response: Option<Record>,
}

impl LongRecordSysid {
    pub fn new(
        low_level: &RationalMatrix,
        q: ResponseNonlinearity,
        n: usize,
        fs: f64,
        method: LongRecordMethod,
        pinv: PseudoInverse,
    ) -> Result<LongRecordSysid> {
        let (len, framing) = match method {
            LongRecordMethod::WholeRecord => (n, None),
            LongRecordMethod::Framed { frame_len } => (frame_len, Some(OverlapAdd::new(frame_len)?)),
        };
        if q.n_inputs() != low_level.cols || q.n_outputs() != low_level.rows {
            return Err(Error::invalid("the nonlinearity's shape differs from the FRF matrix's"));
        }
        let c_tilde = BlockCirculant::new(&low_level.eval_bins(len, fs), len)?.pseudo_inverse(pinv)?.operator;
        Ok(LongRecordSysid { c_tilde, framing, q, n, response: None })
    }

    /// C̃ r for a record of the full length.
    pub fn apply_c_tilde(&mut self, r: &[Vec<f64>]) -> Result<Record> {
        match &self.framing {
            None => Ok(self.c_tilde.apply(r)),
            Some(ola) => {
                let c = &mut self.c_tilde;
                ola.apply(r, &mut |frame| c.apply(frame))
            }
        }
    }
}

fn add_into(a: &mut [Vec<f64>], b: &[Vec<f64>]) {
    a.iter_mut().flatten().zip(b.iter().flatten()).for_each(|(x, y)| *x += y);
}

impl MimoStrategy for LongRecordSysid {
    fn name(&self) -> &'static str {
        if self.framing.is_some() { "sysid (overlap-add)" } else { "sysid (whole record)" }
    }
    fn record_len(&self) -> usize {
        self.n
    }
    fn n_inputs(&self) -> usize {
        self.c_tilde.rows()
    }
    fn n_outputs(&self) -> usize {
        self.c_tilde.cols()
    }
    fn initial_drive(&mut self, target: &[Vec<f64>]) -> Result<Record> {
        let mut x = self.apply_c_tilde(target)?;
        add_into(&mut x, &self.q.eval(target));
        Ok(x)
    }
    fn observe(&mut self, _drive: &[Vec<f64>], response: &[Vec<f64>]) -> Result<()> {
        self.response = Some(response.to_vec());
        Ok(())
    }
    fn direction(&mut self, error: &[Vec<f64>]) -> Result<Record> {
        let mut p = self.apply_c_tilde(error)?;
        let y = self.response.as_ref().ok_or_else(|| Error::invalid("sysid direction requested before any run"))?;
        add_into(&mut p, &self.q.jacobian_apply(y, error));
        Ok(p)
    }
}
