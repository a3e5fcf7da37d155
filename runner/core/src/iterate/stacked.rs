//! Arithmetic on the stacked vector of all channels (`record[channel][sample]`), which the
//! secant updates of Broyden and the hybrid method work in.

use super::strategy::Channels;

/// xᵀy over every sample of every channel.
pub fn dot(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter().zip(b).map(|(p, q)| p.iter().zip(q).map(|(x, y)| x * y).sum::<f64>()).sum()
}

/// y += αx.
pub fn axpy(alpha: f64, x: &[Vec<f64>], y: &mut [Vec<f64>]) {
    y.iter_mut().flatten().zip(x.iter().flatten()).for_each(|(yi, xi)| *yi += alpha * xi);
}

/// a − b.
pub fn diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> Channels {
    a.iter().zip(b).map(|(p, q)| p.iter().zip(q).map(|(x, y)| x - y).collect()).collect()
}

/// a + b.
pub fn sum(a: &[Vec<f64>], b: &[Vec<f64>]) -> Channels {
    a.iter().zip(b).map(|(p, q)| p.iter().zip(q).map(|(x, y)| x + y).collect()).collect()
}
