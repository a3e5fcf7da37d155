//! Broyden's method (paper section 4, after Roberts and Hay): B₀ = C_h, then a rank-one secant
//! update after each run.
//!
//! This is Broyden's "good" update B₊ = B + (Δy − BΔx)Δxᵀ / (ΔxᵀΔx), carried in inverse form
//! through Sherman–Morrison: H₊ = H + (Δx − HΔy)(HᵀΔx)ᵀ / (ΔxᵀHΔy), H = B⁻¹, H₀ = C_h⁻¹.
//! H is stored matrix-free as H₀ (an FFT circulant) plus pairs u_j v_jᵀ, so applying it costs
//! two FFTs and 2 dot products per update, and memory is 2N numbers per update (no N×N).

use num_complex::Complex64;

use super::strategy::Strategy;
use crate::circulant::Circulant;
use crate::error::Result;

#[derive(Clone)]
pub struct Broyden {
    c_h: Circulant,
    /// H = C_h⁻¹ + Σ u_j v_jᵀ.
    u: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    last: Option<(Vec<f64>, Vec<f64>)>,
    skipped: usize,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

impl Broyden {
    /// `frf_bins`: the smoothed full-amplitude FRF at bins 0..=N/2 of an `n`-sample record.
    pub fn new(frf_bins: &[Complex64], n: usize) -> Result<Broyden> {
        Ok(Broyden { c_h: Circulant::new(frf_bins, n)?, u: Vec::new(), v: Vec::new(), last: None, skipped: 0 })
    }

    /// Number of rank-one terms held.
    pub fn rank(&self) -> usize {
        self.u.len()
    }

    /// Updates skipped because ΔxᵀHΔy vanished (no secant information in that run).
    pub fn skipped_updates(&self) -> usize {
        self.skipped
    }

    /// H y.
    pub fn apply_inverse_jacobian(&mut self, y: &[f64]) -> Vec<f64> {
        let mut out = self.c_h.apply_inverse(y);
        for (u, v) in self.u.iter().zip(&self.v) {
            axpy(dot(v, y), u, &mut out);
        }
        out
    }

    /// Hᵀ x.
    fn apply_inverse_jacobian_transpose(&mut self, x: &[f64]) -> Vec<f64> {
        let mut out = self.c_h.apply_inverse_transpose(x);
        for (u, v) in self.u.iter().zip(&self.v) {
            axpy(dot(u, x), v, &mut out);
        }
        out
    }

    fn secant_update(&mut self, dx: &[f64], dy: &[f64]) {
        let h_dy = self.apply_inverse_jacobian(dy);
        let denom = dot(dx, &h_dy);
        let scale = (dot(dx, dx) * dot(&h_dy, &h_dy)).sqrt();
        if !(denom.abs() > 1e-12 * scale && denom.is_finite()) {
            self.skipped += 1;
            return;
        }
        let u: Vec<f64> = dx.iter().zip(&h_dy).map(|(a, b)| (a - b) / denom).collect();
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
        self.c_h.len()
    }
    fn initial_drive(&mut self, target: &[f64]) -> Result<Vec<f64>> {
        Ok(self.c_h.apply_inverse(target))
    }
    fn observe(&mut self, drive: &[f64], response: &[f64]) -> Result<()> {
        if let Some((x0, y0)) = self.last.take() {
            let dx: Vec<f64> = drive.iter().zip(&x0).map(|(a, b)| a - b).collect();
            let dy: Vec<f64> = response.iter().zip(&y0).map(|(a, b)| a - b).collect();
            self.secant_update(&dx, &dy);
        }
        self.last = Some((drive.to_vec(), response.to_vec()));
        Ok(())
    }
    fn direction(&mut self, error: &[f64]) -> Result<Vec<f64>> {
        Ok(self.apply_inverse_jacobian(error))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// After an update the inverse secant condition H₊Δy = Δx holds.
    #[test]
    fn update_satisfies_inverse_secant_condition() {
        let n = 16;
        let bins: Vec<Complex64> = (0..=n / 2).map(|l| Complex64::new(1.0 + 0.1 * l as f64, 0.05 * l as f64)).collect();
        let mut b = Broyden::new(&bins, n).unwrap();
        let x0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let y0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).cos()).collect();
        let x1: Vec<f64> = x0.iter().enumerate().map(|(i, v)| v + 0.1 * (i as f64).cos()).collect();
        let y1: Vec<f64> = y0.iter().enumerate().map(|(i, v)| v + 0.2 * (i as f64 * 1.3).sin()).collect();
        let x2: Vec<f64> = x1.iter().enumerate().map(|(i, v)| v - 0.05 * (i as f64 * 2.1).sin()).collect();
        let y2: Vec<f64> = y1.iter().enumerate().map(|(i, v)| v + 0.07 * (i as f64 * 0.4).cos()).collect();
        b.observe(&x0, &y0).unwrap();
        b.observe(&x1, &y1).unwrap();
        b.observe(&x2, &y2).unwrap();
        assert_eq!(b.rank(), 2);
        let dy: Vec<f64> = y2.iter().zip(&y1).map(|(a, c)| a - c).collect();
        let dx: Vec<f64> = x2.iter().zip(&x1).map(|(a, c)| a - c).collect();
        let h_dy = b.apply_inverse_jacobian(&dy);
        for (a, c) in h_dy.iter().zip(&dx) {
            assert!((a - c).abs() < 1e-10, "{a} vs {c}");
        }
    }
}
