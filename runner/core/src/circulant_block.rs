//! Block-circulant operators on multichannel records: the MIMO C_h (paper eq. 11 per channel pair).
//!
//! Block (i, j) of an (rows·N) × (cols·N) block-circulant is the circulant of the FRF entry
//! H_ij, so the whole operator is diagonal per DFT bin: Y(l) = H(l) X(l) with H(l) a small
//! rows × cols matrix. It is stored as those N/2 + 1 matrices (DC to Nyquist; the upper half
//! follows by conjugate symmetry) and applied with one FFT per channel (DESIGN.md note 7: nothing
//! is N × N). Its transpose has the bins H(l)ᴴ; its pseudo-inverse is the per-bin pseudo-inverse.

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::circulant::Spectral;
use crate::error::{Error, Result};

/// How each bin of a block-circulant is inverted: a truncated SVD.
///
/// Per bin, the singular values σ_k of H(l) below `relative_cutoff · σ_max(l)` are treated as
/// zero, so the pseudo-inverse never amplifies by more than 1 / (relative_cutoff · σ_max(l)).
/// A bin with any singular value cut, or a condition number σ_max/σ_min above
/// `warn_condition`, is reported as ill-conditioned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PseudoInverse {
    pub relative_cutoff: f64,
    pub warn_condition: f64,
}

impl Default for PseudoInverse {
    /// Cut singular values below 10⁻³ σ_max (60 dB); warn from condition 100 on.
    fn default() -> PseudoInverse {
        PseudoInverse { relative_cutoff: 1e-3, warn_condition: 100.0 }
    }
}

/// A bin whose inversion the caller should know about.
#[derive(Clone, Debug, PartialEq)]
pub struct IllConditionedBin {
    pub bin: usize,
    /// σ_max / σ_min (infinite for a rank-deficient bin).
    pub condition: f64,
    /// Singular values kept by the truncated SVD.
    pub rank: usize,
}

/// The per-bin pseudo-inverse with the bins it had to regularise or warn about.
pub struct Inverted {
    pub operator: BlockCirculant,
    pub warnings: Vec<IllConditionedBin>,
}

/// A real block-circulant operator from `cols` channels to `rows` channels of N samples.
#[derive(Clone)]
pub struct BlockCirculant {
    rows: usize,
    cols: usize,
    /// Bin l's matrix, row-major, at `l * rows * cols`.
    values: Vec<Complex64>,
    spectral: Spectral,
    input_spectra: Vec<Vec<Complex64>>,
    output_spectrum: Vec<Complex64>,
}

impl BlockCirculant {
    /// `bins[l]` is H(l) for l = 0..=n/2, all of one shape. Every entry must be finite.
    pub fn new(bins: &[DMatrix<Complex64>], n: usize) -> Result<BlockCirculant> {
        if bins.len() != n / 2 + 1 {
            return Err(Error::invalid(format!(
                "a block-circulant for {n}-sample records needs {} bins (0..=N/2), got {}",
                n / 2 + 1,
                bins.len()
            )));
        }
        let (rows, cols) = bins[0].shape();
        if rows == 0 || cols == 0 {
            return Err(Error::invalid("a block-circulant needs at least one row and one column"));
        }
        let mut values = Vec::with_capacity(bins.len() * rows * cols);
        for (l, h) in bins.iter().enumerate() {
            if h.shape() != (rows, cols) {
                return Err(Error::invalid(format!("bin {l} is {:?}, bin 0 is {rows}×{cols}", h.shape())));
            }
            for i in 0..rows {
                for j in 0..cols {
                    let mut v = h[(i, j)];
                    if !(v.re.is_finite() && v.im.is_finite()) {
                        return Err(Error::Numeric(format!("FRF matrix bin {l} entry ({i}, {j}) is {v}")));
                    }
                    // A real circulant has real DC and Nyquist values (see `Circulant::new`).
                    if l == 0 || 2 * l == n {
                        v.im = 0.0;
                    }
                    values.push(v);
                }
            }
        }
        Ok(BlockCirculant {
            rows,
            cols,
            values,
            spectral: Spectral::new(n)?,
            input_spectra: vec![vec![Complex64::default(); n / 2 + 1]; cols],
            output_spectrum: vec![Complex64::default(); n / 2 + 1],
        })
    }

    pub fn rows(&self) -> usize {
        self.rows
    }
    pub fn cols(&self) -> usize {
        self.cols
    }
    /// Samples per channel.
    pub fn len(&self) -> usize {
        self.spectral.len()
    }
    pub fn is_empty(&self) -> bool {
        false
    }
    pub fn n_bins(&self) -> usize {
        self.len() / 2 + 1
    }

    /// H(l) as a matrix.
    pub fn bin(&self, l: usize) -> DMatrix<Complex64> {
        let k = self.rows * self.cols;
        DMatrix::from_row_slice(self.rows, self.cols, &self.values[l * k..(l + 1) * k])
    }

    /// H x: `x` has `cols` channels of N samples, the result `rows`.
    pub fn apply(&mut self, x: &[Vec<f64>]) -> Vec<Vec<f64>> {
        self.multiply(x, false)
    }

    /// Hᵀ y: `y` has `rows` channels, the result `cols` (bins H(l)ᴴ).
    pub fn apply_transpose(&mut self, y: &[Vec<f64>]) -> Vec<Vec<f64>> {
        self.multiply(y, true)
    }

    fn multiply(&mut self, x: &[Vec<f64>], transpose: bool) -> Vec<Vec<f64>> {
        let (rows, cols) = (self.rows, self.cols);
        let (n_in, n_out) = if transpose { (rows, cols) } else { (cols, rows) };
        assert_eq!(x.len(), n_in, "channel count differs from the operator's");
        let n = self.len();
        if rows == 1 && cols == 1 {
            // One channel: a scalar filter, one FFT pair and no spectrum copies.
            let mut out = vec![0.0; n];
            let values = &self.values;
            self.spectral.filter_into(&x[0], &mut out, |l| if transpose { values[l].conj() } else { values[l] });
            return vec![out];
        }
        self.input_spectra.resize(n_in, vec![Complex64::default(); n / 2 + 1]);
        for (c, spectrum) in x.iter().zip(self.input_spectra.iter_mut()) {
            self.spectral.half_spectrum_into(c, spectrum);
        }
        let k = rows * cols;
        let mut out = vec![vec![0.0; n]; n_out];
        for (o, out_channel) in out.iter_mut().enumerate() {
            for l in 0..=n / 2 {
                let m = &self.values[l * k..(l + 1) * k];
                let mut acc = Complex64::default();
                for (j, spectrum) in self.input_spectra[..n_in].iter().enumerate() {
                    let h = if transpose { m[j * cols + o].conj() } else { m[o * cols + j] };
                    acc += h * spectrum[l];
                }
                self.output_spectrum[l] = acc;
            }
            self.spectral.real_from_half_spectrum(&self.output_spectrum, out_channel);
        }
        out
    }

    /// The per-bin truncated-SVD pseudo-inverse (cols × rows per bin), with the bins that were
    /// regularised or are worse conditioned than `cfg.warn_condition`.
    pub fn pseudo_inverse(&self, cfg: PseudoInverse) -> Result<Inverted> {
        if !(cfg.relative_cutoff > 0.0 && cfg.relative_cutoff < 1.0) {
            return Err(Error::invalid(format!(
                "pseudo-inverse relative cutoff must be in (0, 1), got {}",
                cfg.relative_cutoff
            )));
        }
        let mut bins = Vec::with_capacity(self.n_bins());
        let mut warnings = Vec::new();
        for l in 0..self.n_bins() {
            let (pinv, condition, rank) = truncated_pseudo_inverse(&self.bin(l), cfg.relative_cutoff);
            if rank < self.rows.min(self.cols) || condition > cfg.warn_condition {
                warnings.push(IllConditionedBin { bin: l, condition, rank });
            }
            bins.push(pinv);
        }
        Ok(Inverted { operator: BlockCirculant::new(&bins, self.len())?, warnings })
    }
}

/// Pseudo-inverse of one bin keeping singular values ≥ cutoff · σ_max, with its condition
/// number σ_max/σ_min and the number of singular values kept.
pub fn truncated_pseudo_inverse(h: &DMatrix<Complex64>, relative_cutoff: f64) -> (DMatrix<Complex64>, f64, usize) {
    let (rows, cols) = h.shape();
    if (rows, cols) == (1, 1) {
        // A 1 × 1 bin is its own σ_max: 1/h unless it is zero (the SVD would give 1/h up to
        // rounding; the exact reciprocal keeps one-channel results those of the plain circulant).
        let v = h[(0, 0)];
        return if v.norm() > 0.0 {
            (DMatrix::from_element(1, 1, v.inv()), 1.0, 1)
        } else {
            (DMatrix::zeros(1, 1), f64::INFINITY, 0)
        };
    }
    let svd = h.clone().svd(true, true);
    let u = svd.u.expect("requested");
    let v_t = svd.v_t.expect("requested");
    let s = &svd.singular_values;
    let s_max = s.iter().copied().fold(0.0, f64::max);
    let s_min = s.iter().copied().fold(f64::INFINITY, f64::min);
    let condition = if s_min > 0.0 { s_max / s_min } else { f64::INFINITY };
    let mut pinv = DMatrix::<Complex64>::zeros(cols, rows);
    let mut rank = 0;
    for (k, &sk) in s.iter().enumerate() {
        if s_max > 0.0 && sk >= relative_cutoff * s_max {
            rank += 1;
            // H = U Σ Vᴴ, so H⁺ = Σ_k v_k u_kᴴ / σ_k, v_k the k-th row of Vᴴ conjugated.
            let vk = v_t.row(k).adjoint();
            let uk = u.column(k).adjoint();
            pinv += (vk * uk).unscale(sk);
        }
    }
    (pinv, condition, rank)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::circulant::Circulant;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    fn test_bins(n: usize) -> Vec<DMatrix<Complex64>> {
        (0..=n / 2)
            .map(|l| {
                let t = l as f64;
                DMatrix::from_row_slice(
                    2,
                    2,
                    &[c(2.0 + 0.1 * t, 0.3 * t), c(0.5, -0.1 * t), c(-0.4 * t, 0.2), c(1.5, 0.05 * t)],
                )
            })
            .collect()
    }

    fn record(n: usize, f: f64, p: f64) -> Vec<f64> {
        (0..n).map(|i| (f * i as f64 + p).sin() + 0.3 * (2.7 * f * i as f64).cos()).collect()
    }

    /// Each block applies like the SISO circulant of its entry; the pseudo-inverse of an
    /// invertible operator undoes it; the transpose satisfies ⟨Hᵀa, b⟩ = ⟨a, Hb⟩.
    #[test]
    fn blocks_match_siso_circulants_inverse_and_transpose() {
        let n = 32;
        let bins = test_bins(n);
        let mut h = BlockCirculant::new(&bins, n).unwrap();
        let x = vec![record(n, 0.4, 0.1), record(n, 0.9, 1.0)];
        let y = h.apply(&x);
        for i in 0..2 {
            let mut expected = vec![0.0; n];
            for (j, xj) in x.iter().enumerate() {
                let entry: Vec<Complex64> = bins.iter().map(|b| b[(i, j)]).collect();
                let part = Circulant::new(&entry, n).unwrap().apply(xj);
                expected.iter_mut().zip(&part).for_each(|(e, p)| *e += p);
            }
            for (a, b) in y[i].iter().zip(&expected) {
                assert!((a - b).abs() < 1e-12, "{a} vs {b}");
            }
        }
        let inv = h.pseudo_inverse(PseudoInverse::default()).unwrap();
        assert!(inv.warnings.is_empty(), "{:?}", inv.warnings);
        let mut g = inv.operator;
        let back = g.apply(&y);
        for (a, b) in back.iter().flatten().zip(x.iter().flatten()) {
            assert!((a - b).abs() < 1e-10);
        }
        let a = vec![record(n, 0.2, 0.5), record(n, 1.3, 0.2)];
        let dot = |p: &[Vec<f64>], q: &[Vec<f64>]| -> f64 {
            p.iter().flatten().zip(q.iter().flatten()).map(|(u, v)| u * v).sum()
        };
        let lhs = dot(&h.apply_transpose(&a), &x);
        let rhs = dot(&a, &h.apply(&x));
        assert!((lhs - rhs).abs() < 1e-10 * lhs.abs().max(1.0));
    }

    /// A bin with singular values 1 and 10⁻⁵: the cutoff 10⁻³ drops the small one (rank 1, a
    /// warning with condition 10⁵), so the inverse stays bounded by 1/(cutoff·σ_max); a cutoff
    /// below 10⁻⁵ keeps it and inverts exactly.
    #[test]
    fn cutoff_truncates_an_ill_conditioned_bin_and_warns() {
        let rot = |a: f64| {
            DMatrix::from_row_slice(2, 2, &[c(a.cos(), 0.0), c(-a.sin(), 0.0), c(a.sin(), 0.0), c(a.cos(), 0.0)])
        };
        let sigma = DMatrix::from_row_slice(2, 2, &[c(1.0, 0.0), c(0.0, 0.0), c(0.0, 0.0), c(1e-5, 0.0)]);
        let bad = rot(0.3) * sigma * rot(-1.1).adjoint();
        let (pinv, condition, rank) = truncated_pseudo_inverse(&bad, 1e-3);
        assert_eq!(rank, 1);
        assert!((condition / 1e5 - 1.0).abs() < 1e-6, "condition {condition}");
        let norm = pinv.clone().svd(false, false).singular_values.max();
        assert!((norm - 1.0).abs() < 1e-9, "only σ = 1 inverted, got ‖H⁺‖ = {norm}");
        // The truncated inverse is the inverse of the rank-1 part: H⁺ H is a projector.
        let p = &pinv * &bad;
        assert!((&p * &p - &p).norm() < 1e-9);
        let (exact, _, rank) = truncated_pseudo_inverse(&bad, 1e-7);
        assert_eq!(rank, 2);
        assert!((exact * &bad - DMatrix::identity(2, 2)).norm() < 1e-6);

        let n = 8;
        let mut bins = test_bins(n);
        bins[2] = bad;
        let inv = BlockCirculant::new(&bins, n).unwrap().pseudo_inverse(PseudoInverse::default()).unwrap();
        assert_eq!(inv.warnings.len(), 1);
        assert_eq!((inv.warnings[0].bin, inv.warnings[0].rank), (2, 1));
        assert!(
            BlockCirculant::new(&bins, n)
                .unwrap()
                .pseudo_inverse(PseudoInverse { relative_cutoff: 0.0, ..PseudoInverse::default() })
                .is_err()
        );
    }

    /// A 2 × 1 operator (one drive, two responses): the pseudo-inverse is the least-squares
    /// inverse, exact on responses the operator can produce.
    #[test]
    fn tall_operator_inverts_in_least_squares() {
        let n = 16;
        let bins: Vec<DMatrix<Complex64>> =
            (0..=n / 2).map(|l| DMatrix::from_row_slice(2, 1, &[c(1.0, 0.1 * l as f64), c(-0.5, 0.3)])).collect();
        let mut h = BlockCirculant::new(&bins, n).unwrap();
        let x = vec![record(n, 0.7, 0.0)];
        let y = h.apply(&x);
        let mut g = h.pseudo_inverse(PseudoInverse::default()).unwrap().operator;
        assert_eq!((g.rows(), g.cols()), (1, 2));
        for (a, b) in g.apply(&y)[0].iter().zip(&x[0]) {
            assert!((a - b).abs() < 1e-12);
        }
        assert!(BlockCirculant::new(&bins[..3], n).is_err());
    }
}
