//! Which Broyden update the strategy makes. Both of Broyden's updates satisfy the secant
//! condition H₊Δy = Δx, so that condition alone cannot tell them apart. What defines the paper's
//! "good" update is the least change of the Jacobian B: B₊w = Bw for every w ⟂ Δx. In inverse form
//! (H = B⁻¹, z = Bw) that is H₊z = Hz for every z with Δxᵀ(Hz) = 0. The "bad" update
//! H₊ = H + (Δx − HΔy)Δyᵀ/(ΔyᵀΔy) leaves instead the z ⟂ Δy unchanged, and moves these.

use nalgebra::DMatrix;
use num_complex::Complex64;
use runner_core::circulant_block::PseudoInverse;
use runner_core::iterate::{Broyden, Channels, Strategy};

const N: usize = 64;

/// A deterministic record of `channels` channels: a sum of two sines per channel.
fn record(channels: usize, f: f64, phase: f64) -> Channels {
    (0..channels)
        .map(|c| {
            let g = f * (c + 1) as f64;
            (0..N).map(|i| (g * i as f64 + phase).sin() + 0.3 * (2.7 * g * i as f64 + 0.5 * phase).cos()).collect()
        })
        .collect()
}

fn dot(a: &Channels, b: &Channels) -> f64 {
    a.iter().flatten().zip(b.iter().flatten()).map(|(x, y)| x * y).sum()
}

fn diff(a: &Channels, b: &Channels) -> Channels {
    a.iter().zip(b).map(|(p, q)| p.iter().zip(q).map(|(x, y)| x - y).collect()).collect()
}

fn combine(alpha: f64, a: &Channels, beta: f64, b: &Channels) -> Channels {
    a.iter().zip(b).map(|(p, q)| p.iter().zip(q).map(|(x, y)| alpha * x + beta * y).collect()).collect()
}

fn norm(a: &Channels) -> f64 {
    dot(a, a).sqrt()
}

/// Observes (x0, y0) then (x1, y1) on a copy of `h0`; checks the secant condition and the
/// good update's invariance, and that the invariance is a real constraint (the update moves
/// H along other directions, such as Δy).
fn check_good_update(mut h0: Broyden, label: &str) {
    let n_in = h0.n_inputs();
    let n_out = h0.n_outputs();
    let (x0, x1) = (record(n_in, 0.31, 0.0), record(n_in, 0.47, 1.1));
    let (y0, y1) = (record(n_out, 0.23, 0.4), record(n_out, 0.59, 2.0));
    let (dx, dy) = (diff(&x1, &x0), diff(&y1, &y0));
    let mut h1 = h0.clone();
    h1.observe(&x0, &y0).unwrap();
    h1.observe(&x1, &y1).unwrap();
    assert_eq!(h1.rank(), 1, "{label}: one secant pair stored");

    // Secant condition, both updates: H₊Δy = Δx (rounding: a few FFTs on O(1) data, measured
    // 5e-16 to 1e-15 relative; 1e-13 allows 100×).
    let secant = diff(&h1.apply_inverse_jacobian(&dy), &dx);
    assert!(norm(&secant) < 1e-13 * norm(&dx), "{label}: |H₊Δy − Δx| = {:e}", norm(&secant));

    // z with Δxᵀ H z = 0, from two unrelated records z1, z2: z = (ΔxᵀHz2) z1 − (ΔxᵀHz1) z2.
    let (z1, z2) = (record(n_out, 0.71, 0.3), record(n_out, 0.13, 2.9));
    let (a, b) = (dot(&dx, &h0.apply_inverse_jacobian(&z1)), dot(&dx, &h0.apply_inverse_jacobian(&z2)));
    let z = combine(b, &z1, -a, &z2);
    // (measured 2e-17 relative)
    assert!(dot(&dx, &h0.apply_inverse_jacobian(&z)).abs() < 1e-15 * norm(&dx) * norm(&z));
    let before = h0.apply_inverse_jacobian(&z);
    let moved = diff(&h1.apply_inverse_jacobian(&z), &before);
    // The good update leaves H z unchanged to rounding; the bad one moves it by
    // (Δx − HΔy)(Δyᵀz)/(ΔyᵀΔy), of the order of |H z| for these records. Measured 6e-16 to
    // 4e-15 relative; 1e-13 allows 25×.
    assert!(
        norm(&moved) < 1e-13 * norm(&before),
        "{label}: H₊z − Hz = {:e} for Δxᵀ H z = 0 (|Hz| = {:e}): not the good Broyden update",
        norm(&moved),
        norm(&before)
    );
    // The constraint is not vacuous: along Δy itself H does change.
    let along_dy = diff(&h1.apply_inverse_jacobian(&dy), &h0.apply_inverse_jacobian(&dy));
    assert!(norm(&along_dy) > 1e-3 * norm(&dx), "{label}: the update did not move H");
}

/// A smooth, well-conditioned FRF matrix of `rows` × `cols` at bins 0..=N/2.
fn frf(rows: usize, cols: usize) -> Vec<DMatrix<Complex64>> {
    (0..=N / 2)
        .map(|l| {
            let t = l as f64 / N as f64;
            DMatrix::from_fn(rows, cols, |r, c| {
                let diagonal = if r == c { 1.0 } else { 0.0 };
                Complex64::new(diagonal + 0.2 * (r + 2 * c) as f64 * t, 0.1 * (r as f64 - c as f64) + 0.3 * t)
            })
        })
        .collect()
}

#[test]
fn siso_update_is_the_good_broyden_update() {
    let bins: Vec<Complex64> =
        (0..=N / 2).map(|l| Complex64::new(1.0, 0.0) / Complex64::new(1.0 - (l as f64 / 20.0).powi(2), 0.2)).collect();
    check_good_update(Broyden::single_channel(&bins, N).unwrap(), "1 × 1");
}

#[test]
fn mimo_update_is_the_good_broyden_update() {
    check_good_update(Broyden::new(&frf(2, 2), N, PseudoInverse::default()).unwrap(), "2 × 2");
    // Three responses, two drives: H = C_h⁺ is 2 × 3, and the same least-change property holds.
    check_good_update(Broyden::new(&frf(3, 2), N, PseudoInverse::default()).unwrap(), "3 outputs × 2 inputs");
}
