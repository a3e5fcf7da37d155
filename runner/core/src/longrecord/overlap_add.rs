//! Frame-by-frame application of a linear operator to a long record by weighted overlap-add.

use crate::error::{Error, Result};
use crate::signal::hann;
use crate::system::Channels;

/// Frames of `frame_len` samples at a hop of half a frame, each multiplied by a periodic Hann
/// window (the windows sum to exactly 1 at 50% overlap), processed, and added back. The record
/// is treated as periodic (frames wrap around its end), like the whole-record DFT, so the only
/// difference from applying a circulant operator to the whole record is each frame's own
/// circular wrap-around, which the taper keeps small when the operator's impulse response is
/// short compared with the frame.
#[derive(Clone, Debug)]
pub struct OverlapAdd {
    window: Vec<f64>,
    hop: usize,
}

impl OverlapAdd {
    /// `frame_len` must be even and at least 4.
    pub fn new(frame_len: usize) -> Result<OverlapAdd> {
        if frame_len < 4 || !frame_len.is_multiple_of(2) {
            return Err(Error::invalid(format!(
                "overlap-add frame length must be even and at least 4, got {frame_len}"
            )));
        }
        Ok(OverlapAdd { window: hann(frame_len), hop: frame_len / 2 })
    }

    pub fn frame_len(&self) -> usize {
        self.window.len()
    }

    /// Applies `op` (frame record in, frame record out, any channel counts) frame by frame.
    /// The record length must be a multiple of the hop and at least one frame.
    pub fn apply(&self, x: &[Vec<f64>], op: &mut dyn FnMut(&[Vec<f64>]) -> Channels) -> Result<Channels> {
        let n = x.first().map_or(0, |c| c.len());
        let len = self.window.len();
        if n < len || !n.is_multiple_of(self.hop) {
            return Err(Error::invalid(format!(
                "overlap-add needs a record of at least one frame ({len}) and a multiple of the hop {}, got {n} samples",
                self.hop
            )));
        }
        let mut frame: Channels = vec![vec![0.0; len]; x.len()];
        let mut out: Option<Channels> = None;
        for k in 0..n / self.hop {
            let start = k * self.hop;
            for (f, c) in frame.iter_mut().zip(x) {
                for (i, (v, w)) in f.iter_mut().zip(&self.window).enumerate() {
                    *v = w * c[(start + i) % n];
                }
            }
            let processed = op(&frame);
            let out = out.get_or_insert_with(|| vec![vec![0.0; n]; processed.len()]);
            for (o, p) in out.iter_mut().zip(&processed) {
                for (i, v) in p.iter().enumerate() {
                    o[(start + i) % n] += v;
                }
            }
        }
        Ok(out.expect("at least one frame"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A local operator (here a per-sample gain) passes through overlap-add exactly, because the
    /// windows sum to one.
    #[test]
    fn identity_and_local_operators_are_exact() {
        let x: Channels = vec![(0..64).map(|i| (i as f64 * 0.37).sin()).collect()];
        let ola = OverlapAdd::new(16).unwrap();
        let y = ola.apply(&x, &mut |f| f.iter().map(|c| c.iter().map(|v| 3.0 * v).collect()).collect()).unwrap();
        for (a, b) in y[0].iter().zip(&x[0]) {
            assert!((a - 3.0 * b).abs() < 1e-14);
        }
        assert!(ola.apply(&[vec![0.0; 60]], &mut |f| f.to_vec()).is_err(), "60 is not a multiple of the hop 8");
        assert!(OverlapAdd::new(7).is_err());
    }
}
