//! Broyden's method (paper section 4, after Roberts and Hay) on the stacked vector of all
//! channels, matrix-free.
//!
//! Broyden's "good" update B₊ = B + (Δy − BΔx)Δxᵀ / (ΔxᵀΔx) is carried in inverse form through
//! Sherman–Morrison: H = B⁻¹ starts as the per-bin pseudo-inverse of C_h (a block-circulant;
//! 1/H for one channel) and after each run takes H₊ = H + (Δx − HΔy)(HᵀΔx)ᵀ / (ΔxᵀHΔy), which
//! satisfies the secant condition H₊Δy = Δx whatever the shape (for a non-square rig it is no
//! longer Sherman–Morrison of a B update, but still the least change of H along HᵀΔx). Stored as
//! the base plus pairs (u_j, v_j) of records: two FFTs and 2 dot products per update applied,
//! no N × N matrix.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::settling_tail::SettlingTail;
use super::stacked::{axpy, diff, dot};
use super::strategy::{Channels, Strategy, one_by_one};
use crate::circulant_block::{BlockCirculant, IllConditionedBin, PseudoInverse};
use crate::error::Result;

#[derive(Clone)]
pub struct Broyden {
    inverse: BlockCirculant,
    warnings: Vec<IllConditionedBin>,
    /// H = C_h⁺ + Σ u_j v_jᵀ, u drive-shaped, v response-shaped.
    u: Vec<Channels>,
    v: Vec<Channels>,
    last: Option<(Channels, Channels)>,
    skipped: usize,
    /// Records from rest: C_h⁺ acts on each record extended by a settling tail.
    tail: Option<SettlingTail>,
}

impl Broyden {
    /// `frf_bins`: the smoothed full-amplitude FRF matrix at bins 0..=N/2.
    pub fn new(frf_bins: &[DMatrix<Complex64>], n: usize, pinv: PseudoInverse) -> Result<Broyden> {
        let inverted = BlockCirculant::new(frf_bins, n)?.pseudo_inverse(pinv)?;
        Ok(Broyden {
            inverse: inverted.operator,
            warnings: inverted.warnings,
            u: Vec::new(),
            v: Vec::new(),
            last: None,
            skipped: 0,
            tail: None,
        })
    }

    /// One drive and one response: `frf_bins` is H at bins 0..=N/2.
    pub fn single_channel(frf_bins: &[Complex64], n: usize) -> Result<Broyden> {
        Broyden::new(&one_by_one(frf_bins), n, PseudoInverse::default())
    }

    pub fn warnings(&self) -> &[IllConditionedBin] {
        &self.warnings
    }

    /// For records from rest (transient mode): the base inverse C_h⁺ (and its transpose in the
    /// update) acts on each record extended by a settling tail of `decay` samples, `inverse_2n`
    /// the same inverse at twice the record length.
    pub fn with_settling_tail(mut self, inverse_2n: BlockCirculant, decay: usize) -> Result<Broyden> {
        let c = &self.inverse;
        self.tail = Some(SettlingTail::new(inverse_2n, (c.rows(), c.cols(), c.len()), decay, None)?);
        Ok(self)
    }
    pub fn rank(&self) -> usize {
        self.u.len()
    }
    pub fn skipped_updates(&self) -> usize {
        self.skipped
    }

    /// C_h⁺ y, with the settling tail when there is one.
    fn base(&mut self, y: &[Vec<f64>]) -> Channels {
        match self.tail.as_mut() {
            Some(tail) => tail.apply(y),
            None => self.inverse.apply(y),
        }
    }

    /// H y.
    pub fn apply_inverse_jacobian(&mut self, y: &[Vec<f64>]) -> Channels {
        let mut out = self.base(y);
        for (u, v) in self.u.iter().zip(&self.v) {
            axpy(dot(v, y), u, &mut out);
        }
        out
    }

    fn apply_inverse_jacobian_transpose(&mut self, x: &[Vec<f64>]) -> Channels {
        let mut out = match self.tail.as_mut() {
            Some(tail) => tail.apply_transpose(x),
            None => self.inverse.apply_transpose(x),
        };
        for (u, v) in self.u.iter().zip(&self.v) {
            axpy(dot(u, x), v, &mut out);
        }
        out
    }

    fn secant_update(&mut self, dx: &[Vec<f64>], dy: &[Vec<f64>]) {
        let h_dy = self.apply_inverse_jacobian(dy);
        let denom = dot(dx, &h_dy);
        let scale = (dot(dx, dx) * dot(&h_dy, &h_dy)).sqrt();
        if !(denom.abs() > 1e-12 * scale && denom.is_finite()) {
            self.skipped += 1;
            return;
        }
        let mut u = diff(dx, &h_dy);
        u.iter_mut().flatten().for_each(|v| *v /= denom);
        let v = self.apply_inverse_jacobian_transpose(dx);
        self.u.push(u);
        self.v.push(v);
    }
}

impl Strategy for Broyden {
    fn name(&self) -> &'static str {
        "broyden"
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
        Ok(self.base(target))
    }
    fn observe(&mut self, drive: &[Vec<f64>], response: &[Vec<f64>]) -> Result<()> {
        if let Some((x0, y0)) = self.last.take() {
            self.secant_update(&diff(drive, &x0), &diff(response, &y0));
        }
        self.last = Some((drive.to_vec(), response.to_vec()));
        Ok(())
    }
    fn direction(&mut self, error: &[Vec<f64>]) -> Result<Channels> {
        Ok(self.apply_inverse_jacobian(error))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn update_satisfies_the_stacked_secant_condition() {
        let n = 16;
        let bins: Vec<DMatrix<Complex64>> = (0..=n / 2)
            .map(|l| {
                let t = l as f64;
                DMatrix::from_row_slice(
                    2,
                    2,
                    &[
                        Complex64::new(1.0 + 0.1 * t, 0.05 * t),
                        Complex64::new(0.3, 0.0),
                        Complex64::new(-0.2, 0.1),
                        Complex64::new(0.8, -0.02 * t),
                    ],
                )
            })
            .collect();
        let mut b = Broyden::new(&bins, n, PseudoInverse::default()).unwrap();
        let rec = |f: f64, s: f64| -> Channels {
            (0..2).map(|c| (0..n).map(|i| s * ((c + 1) as f64 * f * i as f64).sin()).collect()).collect()
        };
        let (x0, y0, x1, y1) = (rec(0.7, 1.0), rec(0.3, 1.0), rec(0.9, 0.5), rec(0.4, 0.7));
        b.observe(&x0, &y0).unwrap();
        b.observe(&x1, &y1).unwrap();
        assert_eq!(b.rank(), 1);
        let h_dy = b.apply_inverse_jacobian(&diff(&y1, &y0));
        for (a, c) in h_dy.iter().flatten().zip(diff(&x1, &x0).iter().flatten()) {
            assert!((a - c).abs() < 1e-10, "{a} vs {c}");
        }
    }
}
