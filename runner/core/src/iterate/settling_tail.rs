//! The model of a record from rest, which is not periodic: the circulant C̃ (a spectral
//! derivative, in effect) applied to the record alone would see its end wrap onto its start.
//! Extended by a tail that leaves its end smoothly (value and two derivatives) and is at rest
//! before the wrap, the record is periodic and smooth at twice its length, so C̃ and the hold of
//! that length act on it as on the plant's record from rest; the drive's first N samples are kept.
//! Used by the hybrid method in transient mode, and by sysid, conventional and Broyden when asked
//! (`settling_tail`).

use crate::circulant::Circulant;
use crate::circulant_block::BlockCirculant;
use crate::error::{Error, Result};
use crate::hold::AppliedHold;
use crate::system::Channels;

#[derive(Clone)]
pub struct SettlingTail {
    /// C̃ at 2N samples.
    c_tilde: BlockCirculant,
    /// The hold's transfer S at 2N samples, when C̃ models the plant without it.
    hold: Option<Circulant>,
    /// Samples over which the tail decays to rest.
    decay: usize,
}

impl SettlingTail {
    /// For records of `n` samples of a `rows` × `cols` inverse: `c_tilde_2n` is the same inverse
    /// at `2 n` samples (e.g. the rational fit evaluated at 2N bins), the tail decays over `decay`
    /// samples (3..=n).
    pub fn new(
        c_tilde_2n: BlockCirculant,
        (rows, cols, n): (usize, usize, usize),
        decay: usize,
        hold: Option<(AppliedHold, f64)>,
    ) -> Result<SettlingTail> {
        if c_tilde_2n.len() != 2 * n || c_tilde_2n.rows() != rows || c_tilde_2n.cols() != cols {
            return Err(Error::invalid(format!(
                "the settling tail's linear inverse must be {rows} × {cols} at {} samples",
                2 * n
            )));
        }
        if decay < 3 || decay > n {
            return Err(Error::invalid(format!("the settling tail decays over 3..={n} samples, got {decay}")));
        }
        let hold = hold.map(|(h, fs)| Circulant::new(&h.bins(2 * n, fs), 2 * n)).transpose()?;
        Ok(SettlingTail { c_tilde: c_tilde_2n, hold, decay })
    }

    /// The tail's shape functions at tail sample k ≥ 1: tail[k] = x₀ h₀ + d₁ L h₁ + d₂ L² h₂,
    /// x₀ the record's last sample, d₁ and d₂ its first and second backward differences, L the
    /// decay (a quintic decay to rest over L samples, then rest).
    fn weights(&self, k: usize) -> [f64; 3] {
        let t = (k as f64 / self.decay as f64).min(1.0);
        let h0 = 1.0 - t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
        let h1 = t * (1.0 - t) * (1.0 - t) * (1.0 - t) * (1.0 + 3.0 * t);
        let h2 = 0.5 * t * t * (1.0 - t) * (1.0 - t) * (1.0 - t);
        [h0, h1, h2]
    }

    /// `v` followed by its tail, to `2 N`.
    pub fn extend(&self, v: &[f64]) -> Vec<f64> {
        let n = v.len();
        let at = |k: usize| v[n - 1 - k.min(n - 1)];
        let (x0, d1, d2) = (at(0), at(0) - at(1), at(0) - 2.0 * at(1) + at(2));
        let mut out = Vec::with_capacity(2 * n);
        out.extend_from_slice(v);
        let l = self.decay as f64;
        out.extend((1..=n).map(|k| {
            let [h0, h1, h2] = self.weights(k);
            x0 * h0 + d1 * l * h1 + d2 * l * l * h2
        }));
        out
    }

    /// The transpose of [`SettlingTail::extend`]: a 2N-sample `w` back onto N samples.
    fn extend_transpose(&self, w: &[f64]) -> Vec<f64> {
        let n = w.len() / 2;
        let mut out = w[..n].to_vec();
        let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
        let l = self.decay as f64;
        for (k, &wk) in w[n..].iter().enumerate() {
            let [h0, h1, h2] = self.weights(k + 1);
            (a, b, c) = (a + wk * h0, b + wk * l * h1, c + wk * l * l * h2);
        }
        // x₀ = v[n-1], d₁ = v[n-1] − v[n-2], d₂ = v[n-1] − 2 v[n-2] + v[n-3] (clamped at the start)
        let at = |k: usize| n - 1 - k.min(n - 1);
        out[at(0)] += a + b + c;
        out[at(1)] -= b + 2.0 * c;
        out[at(2)] += c;
        out
    }

    pub fn extend_all(&self, v: &[Vec<f64>]) -> Channels {
        v.iter().map(|c| self.extend(c)).collect()
    }

    /// The first N samples of C̃ v̄ at 2N (no hold: for the FRF strategies, whose C̃ is the
    /// sampled FRF's inverse).
    pub fn apply(&mut self, v: &[Vec<f64>]) -> Channels {
        let n = v.first().map_or(0, Vec::len);
        self.c_tilde
            .apply(&self.extend_all(v))
            .into_iter()
            .map(|mut c| {
                c.truncate(n);
                c
            })
            .collect()
    }

    /// The transpose of [`SettlingTail::apply`] (Broyden's update needs it).
    pub fn apply_transpose(&mut self, x: &[Vec<f64>]) -> Channels {
        let n = x.first().map_or(0, Vec::len);
        let padded: Channels = x.iter().map(|c| [&c[..], &vec![0.0; n][..]].concat()).collect();
        self.c_tilde.apply_transpose(&padded).iter().map(|w| self.extend_transpose(w)).collect()
    }

    /// The first `n` samples of S⁻¹(C̃ v̄ + w̄) at 2N, for records v̄ and w̄ with their tails: a
    /// model inverse (w̄ = q(v̄)) or its Jacobian's action on an error (w̄ = q′(ȳ) v̄).
    pub fn inverse_of_extended(&mut self, v: &[Vec<f64>], w: &[Vec<f64>], n: usize) -> Channels {
        let mut x = self.c_tilde.apply(v);
        super::stacked::axpy(1.0, w, &mut x);
        x.iter()
            .map(|c| match self.hold.as_mut() {
                Some(s) => s.apply_inverse(c)[..n].to_vec(),
                None => c[..n].to_vec(),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::circulant_block::PseudoInverse;
    use nalgebra::DMatrix;
    use num_complex::Complex64;

    fn tail(n: usize, decay: usize) -> SettlingTail {
        let bins: Vec<DMatrix<Complex64>> =
            (0..=n).map(|_| DMatrix::from_element(1, 1, Complex64::new(1.0, 0.0))).collect();
        let c = BlockCirculant::new(&bins, 2 * n).unwrap().pseudo_inverse(PseudoInverse::default()).unwrap().operator;
        SettlingTail::new(c, (1, 1, n), decay, None).unwrap()
    }

    #[test]
    fn the_tail_leaves_the_record_smoothly_and_rests_before_the_wrap() {
        let n = 64;
        let v: Vec<f64> = (0..n).map(|i| 0.3 + (0.2 * i as f64).sin()).collect();
        let ext = tail(n, 16).extend(&v);
        assert_eq!(ext.len(), 2 * n);
        assert_eq!(&ext[..n], &v[..]);
        // value, slope and curvature continue across the joint (to the tail's own step)
        let d = |s: &[f64], i: usize| s[i] - s[i - 1];
        let dd = |s: &[f64], i: usize| s[i] - 2.0 * s[i - 1] + s[i - 2];
        assert!((d(&ext, n) - d(&ext, n - 1)).abs() < 0.05, "slope jumps");
        assert!((dd(&ext, n + 1) - dd(&ext, n - 1)).abs() < 0.05, "curvature jumps");
        // at rest from the decay on, and so at the wrap
        assert!(ext[n + 16..].iter().all(|&x| x.abs() < 1e-15), "{:?}", &ext[n + 14..n + 18]);
    }

    #[test]
    fn the_transpose_is_the_adjoint() {
        // a 2 × 2 operator with distinct entries per bin, so that rows and columns differ
        let n = 32;
        let bins: Vec<DMatrix<Complex64>> = (0..=n)
            .map(|l| {
                let t = l as f64 / n as f64;
                DMatrix::from_row_slice(
                    2,
                    2,
                    &[
                        Complex64::new(1.0 + t, 0.2 * t),
                        Complex64::new(0.3, -0.1 * t),
                        Complex64::new(-0.2 * t, 0.05),
                        Complex64::new(0.8, 0.4 * t),
                    ],
                )
            })
            .collect();
        let c = BlockCirculant::new(&bins, 2 * n).unwrap();
        let mut t = SettlingTail::new(c, (2, 2, n), 9, None).unwrap();
        let v: Channels = (0..2).map(|ch| (0..n).map(|i| (0.37 * (i + 5 * ch) as f64).sin()).collect()).collect();
        let w: Channels = (0..2).map(|ch| (0..n).map(|i| (0.11 * (i * i + ch) as f64).cos()).collect()).collect();
        let dot = |a: &Channels, b: &Channels| -> f64 {
            a.iter().flatten().zip(b.iter().flatten()).map(|(x, y)| x * y).sum()
        };
        let (av, atw) = (t.apply(&v), t.apply_transpose(&w));
        assert!(
            (dot(&av, &w) - dot(&v, &atw)).abs() < 1e-12 * dot(&av, &w).abs().max(1.0),
            "{} vs {}",
            dot(&av, &w),
            dot(&v, &atw)
        );
    }

    #[test]
    fn shapes_and_decays_are_checked() {
        let t = tail(8, 4);
        let err = |n: usize, decay: usize| match SettlingTail::new(t.c_tilde.clone(), (1, 1, n), decay, None) {
            Ok(_) => String::new(),
            Err(e) => e.to_string(),
        };
        assert!(err(16, 4).contains("at 32 samples"), "{}", err(16, 4));
        assert!(err(8, 2).contains("3..=8"), "{}", err(8, 2));
        assert!(err(8, 8).is_empty() && !err(8, 9).is_empty());
        assert!(SettlingTail::new(t.c_tilde, (1, 1, 8), 9, None).is_err());
    }
}
