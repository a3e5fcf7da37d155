//! The rational fit's Sanathanan–Koerner iteration, checked by the property that defines its
//! answer, on data the model cannot fit exactly (where it differs from plain Levy; on exact data
//! both recover the system, so exact data cannot tell them apart).
//!
//! Each pass solves the linear least squares min Σ w |(D H − N)/D_prev|² over the coefficients
//! of N and of D (monic). Its normal equations say the residual (D H − N)/D_prev is orthogonal,
//! in ⟨u, v⟩ = Σ w Re(ū v), to the derivatives −sⁱ/D_prev and H sⁱ/D_prev. At the fixed point
//! D_prev = D, so the true misfit e = H − N/D is orthogonal to every sⁱ/D (i ≤ numerator order)
//! and every H sⁱ/D (i < denominator order). Plain Levy (the first pass, D_prev = 1) makes D·e
//! orthogonal to sⁱ and H sⁱ instead, which weights the misfit by |D|² (DESIGN.md note 5).

use std::f64::consts::PI;

use num_complex::Complex64;
use runner_core::frf::{FitConfig, RationalModel, fit_rational_points, mass_spring_damper};

/// Horner in s of ascending coefficients.
fn poly(c: &[f64], s: Complex64) -> Complex64 {
    c.iter().rev().fold(Complex64::default(), |acc, &v| acc * s + v)
}

/// The largest |cos| between the misfit e and the fixed point's basis functions.
fn largest_cosine(f: &[f64], h: &[Complex64], w: &[f64], model: &RationalModel) -> f64 {
    let (num, den) = (model.numerator(), model.denominator());
    let s: Vec<Complex64> = f.iter().map(|&f| Complex64::new(0.0, 2.0 * PI * f)).collect();
    let d: Vec<Complex64> = s.iter().map(|&s| poly(&den, s)).collect();
    let e: Vec<Complex64> = (0..f.len()).map(|k| h[k] - poly(&num, s[k]) / d[k]).collect();
    let inner =
        |u: &[Complex64], v: &[Complex64]| -> f64 { (0..u.len()).map(|k| w[k] * (u[k].conj() * v[k]).re).sum() };
    let mut basis: Vec<Vec<Complex64>> = Vec::new();
    for i in 0..=model.numerator_order() {
        basis.push((0..f.len()).map(|k| s[k].powu(i as u32) / d[k]).collect());
    }
    for i in 0..model.denominator_order() {
        basis.push((0..f.len()).map(|k| h[k] * s[k].powu(i as u32) / d[k]).collect());
    }
    let ee = inner(&e, &e).sqrt();
    basis.iter().map(|b| inner(&e, b).abs() / (ee * inner(b, b).sqrt())).fold(0.0, f64::max)
}

/// (label, frequencies, FRF, weights): two cases a 1/2 model misses.
type Case = (&'static str, Vec<f64>, Vec<Complex64>, Vec<f64>);

fn cases() -> Vec<Case> {
    // A measured-looking FRF: the paper rig's linear part (m 100 kg, f_n 1 Hz, ζ 0.1) over 0.1–5 Hz
    // with a deterministic ±20% distortion per bin, uniform weights.
    let f1: Vec<f64> = (3..=160).map(|l| l as f64 / 32.0).collect();
    let h1: Vec<Complex64> = f1
        .iter()
        .enumerate()
        .map(|(l, &f)| mass_spring_damper(100.0, 125.66, 3947.84, f) * (1.0 + 0.2 * (l as f64).cos()))
        .collect();
    // Two modes in series (1 and 4.8 Hz) fitted by one: the model is of too low an order.
    let msd = |m: f64, c: f64, k: f64, f: f64| {
        let w = 2.0 * PI * f;
        Complex64::new(k, 0.0) / Complex64::new(k - m * w * w, c * w)
    };
    let f2: Vec<f64> = (1..400).map(|l| l as f64 * 0.025).collect();
    let h2: Vec<Complex64> = f2.iter().map(|&f| msd(1.0, 0.4, 40.0, f) * msd(1.0, 2.0, 900.0, f)).collect();
    let (w1, w2) = (vec![1.0; f1.len()], vec![1.0; f2.len()]);
    vec![("distorted single mode", f1, h1, w1), ("two modes, one fitted", f2, h2, w2)]
}

#[test]
fn the_fit_is_the_sanathanan_koerner_fixed_point() {
    for (label, f, h, w) in cases() {
        let sk = fit_rational_points(&f, &h, &w, &FitConfig::default()).unwrap();
        let levy = fit_rational_points(&f, &h, &w, &FitConfig { iterations: 1, ..FitConfig::default() }).unwrap();
        let (cos_sk, cos_levy) = (largest_cosine(&f, &h, &w, &sk), largest_cosine(&f, &h, &w, &levy));
        println!(
            "{label}: SK {} passes (converged {}), misfit {:.3e}, largest cosine {cos_sk:.2e}; plain Levy misfit \
             {:.3e}, largest cosine {cos_levy:.2e}",
            sk.iterations(),
            sk.converged(),
            sk.residual(),
            levy.residual()
        );
        assert!(sk.residual() > 1e-3, "{label}: the model must miss the data for the test to mean anything");
        // Converged to a relative coefficient change of 1e-12 (FitConfig::default): D_prev and D
        // then differ by about that, and so does the orthogonality (measured 1.3e-13 and 3e-14);
        // 1e-10 leaves two decades for rounding in sums over a few hundred bins.
        assert!(sk.converged(), "{label}: SK did not converge in {} passes", sk.iterations());
        assert!(cos_sk < 1e-10, "{label}: the SK fit's misfit is not orthogonal to its basis: cosine {cos_sk:e}");
        // Plain Levy's answer is a different point: the check tells the two apart.
        assert!(cos_levy > 1e-3, "{label}: plain Levy's misfit passes the SK check too: cosine {cos_levy:e}");
    }
}
