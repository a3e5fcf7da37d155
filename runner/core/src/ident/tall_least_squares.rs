//! Least squares of a tall, thin system ‖A c − b‖ → min without holding A: the rows are folded
//! in blocks into the triangular factor of [A | b] (a QR of the factor stacked on the next
//! block), so memory stays at one block whatever the row count, and the small triangle is solved
//! by SVD with the same cutoff a full SVD of A would use (its singular values are A's). The
//! hybrid method's refit pools millions of points per channel on long records; a full SVD of A
//! kept a copy of A and its left singular vectors (about 1 GB at 307,200 × 2 samples, 9 runs).

use nalgebra::{DMatrix, DVector};

use crate::error::{Error, Result};

/// Data rows folded into the factor at a time.
const BLOCK: usize = 4096;

/// Singular values of A below this are treated as zero (as `SVD::solve` takes it).
const CUTOFF: f64 = 1e-12;

pub struct TallLeastSquares {
    /// Columns of [A | b].
    cols: usize,
    /// Rows `0..cols` hold the factor so far (zeros before the first fold), the next `filled`
    /// rows the pending block.
    stack: DMatrix<f64>,
    filled: usize,
}

impl TallLeastSquares {
    pub fn new(unknowns: usize) -> TallLeastSquares {
        let cols = unknowns + 1;
        TallLeastSquares { cols, stack: DMatrix::zeros(cols + BLOCK, cols), filled: 0 }
    }

    /// Adds the row `a · c = b`; `a` has one value per unknown.
    pub fn push(&mut self, a: impl IntoIterator<Item = f64>, b: f64) {
        let row = self.cols + self.filled;
        let mut k = 0;
        for v in a {
            self.stack[(row, k)] = v;
            k += 1;
        }
        debug_assert_eq!(k, self.cols - 1, "one value per unknown");
        self.stack[(row, self.cols - 1)] = b;
        self.filled += 1;
        if self.filled == BLOCK {
            self.fold();
        }
    }

    /// Replaces the factor and the pending block by the factor of both.
    fn fold(&mut self) {
        let used = self.stack.rows(0, self.cols + self.filled).clone_owned();
        let r = used.qr().r();
        self.stack.view_mut((0, 0), (self.cols, self.cols)).copy_from(&r);
        self.filled = 0;
    }

    /// The least-squares solution and its residual sum of squares.
    pub fn solve(mut self) -> Result<(DVector<f64>, f64)> {
        if self.filled > 0 {
            self.fold();
        }
        let p = self.cols - 1;
        let r = self.stack.view((0, 0), (p, p)).clone_owned();
        let z = self.stack.view((0, p), (p, 1)).clone_owned();
        let c =
            r.clone().svd(true, true).solve(&z, CUTOFF).map_err(|e| Error::Numeric(format!("least squares: {e}")))?;
        // ‖A c − b‖² = ‖R c − z‖² + ρ², ρ the factor's last diagonal entry (b's part outside A's range)
        let rho = self.stack[(p, p)];
        let rss = (&r * &c - &z).norm_squared() + rho * rho;
        Ok((DVector::from_column_slice(c.as_slice()), rss))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The full-matrix reference the folded solve replaces.
    fn by_full_svd(a: &DMatrix<f64>, b: &DVector<f64>) -> (DVector<f64>, f64) {
        let c = a.clone().svd(true, true).solve(b, CUTOFF).unwrap();
        let rss = (a * &c - b).norm_squared();
        (c, rss)
    }

    fn system(rows: usize, cols: usize, seed: u64) -> (DMatrix<f64>, DVector<f64>) {
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let a = DMatrix::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0));
        let b = DVector::from_fn(rows, |_, _| rng.random_range(-1.0..1.0));
        (a, b)
    }

    fn folded(a: &DMatrix<f64>, b: &DVector<f64>) -> (DVector<f64>, f64) {
        let mut ls = TallLeastSquares::new(a.ncols());
        for i in 0..a.nrows() {
            ls.push(a.row(i).iter().copied(), b[i]);
        }
        ls.solve().unwrap()
    }

    #[test]
    fn agrees_with_the_full_svd_over_many_blocks_and_a_partial_one() {
        for rows in [9, BLOCK, 3 * BLOCK + 17] {
            let (a, b) = system(rows, 7, rows as u64);
            let ((c, rss), (c_ref, rss_ref)) = (folded(&a, &b), by_full_svd(&a, &b));
            assert!((&c - &c_ref).norm() < 1e-12 * c_ref.norm(), "rows {rows}: {c} vs {c_ref}");
            assert!((rss - rss_ref).abs() < 1e-10 * rss_ref, "rows {rows}: rss {rss} vs {rss_ref}");
        }
    }

    #[test]
    fn an_exact_system_has_no_residual_and_a_repeated_column_the_minimum_norm_solution() {
        let (a, _) = system(2 * BLOCK + 5, 3, 7);
        let truth = DVector::from_column_slice(&[0.5, -2.0, 3.0]);
        let b = &a * &truth;
        let (c, rss) = folded(&a, &b);
        assert!((&c - &truth).norm() < 1e-12, "{c}");
        assert!(rss < 1e-20, "rss {rss}");
        // two equal columns: rank deficient, the cutoff splits the weight between them as a full SVD does
        let twin = DMatrix::from_fn(a.nrows(), 4, |i, j| a[(i, j.min(2))]);
        let (c, _) = folded(&twin, &b);
        let (c_ref, _) = by_full_svd(&twin, &b);
        assert!((&c - &c_ref).norm() < 1e-9, "{c} vs {c_ref}");
        assert!((c[2] - 1.5).abs() < 1e-9 && (c[3] - 1.5).abs() < 1e-9, "{c}");
    }
}
