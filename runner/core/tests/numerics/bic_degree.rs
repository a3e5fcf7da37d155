//! `--degree auto` (DegreeChoice::Bic) on data whose nonlinearity is a cubic: x − C̃y = q(y) + ε
//! with q(y) = 0.4y³ − 0.02y, ε white with σ = 0.05, C̃ the identity (every bin 1), fixed seed.
//!
//! Why 3 must win: degrees 1 and 2 leave the cubic in the residual (RSS far above nσ²). Each
//! degree above 3 lowers RSS by about one σ² (a χ²₁ draw), i.e. n ln(RSS/n) by ≈ χ²₁, while its
//! penalty is ln n ≈ 7.6 for n = 2048: a higher degree wins with probability P(χ²₁ > 7.6) ≈ 0.6%
//! per degree. Without the penalty RSS falls with every degree and the highest offered wins.

use num_complex::Complex64;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use runner_core::ident::{DegreeChoice, IdentOptions, RecordSelection, identify_nonlinearity};

const N: usize = 2048;
const SIGMA: f64 = 0.05;

fn cubic_data(seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let unit = Normal::new(0.0, 1.0).unwrap();
    let noise = Normal::new(0.0, SIGMA).unwrap();
    let y: Vec<f64> = (0..N).map(|_| unit.sample(&mut rng)).collect();
    let x = y.iter().map(|&v| v + 0.4 * v * v * v - 0.02 * v + noise.sample(&mut rng)).collect();
    (x, y)
}

#[test]
fn bic_chooses_degree_three_on_cubic_data() {
    let (x, y) = cubic_data(19);
    let identity = vec![Complex64::new(1.0, 0.0); N / 2 + 1];
    let options = IdentOptions {
        degree: DegreeChoice::Bic { max: 7 },
        selection: RecordSelection::Full,
        lowpass_hz: None,
        sample_rate: 64.0,
    };
    let nl = identify_nonlinearity(&x, &y, &identity, &options).unwrap();
    let scores: Vec<String> = nl.scores.iter().map(|s| format!("{}: {:.1}", s.degree, s.bic)).collect();
    assert_eq!(nl.scores.len(), 7);
    assert_eq!(nl.polynomial.degree(), 3, "BIC per degree {}", scores.join(", "));
    // The chosen fit is the cubic, near least squares: with y ~ N(0, 1) the odd-power block of
    // the Gram matrix is [[1, 3], [3, 15]], so the standard errors are σ/√n·√(1/6) ≈ 4.5e-4 for
    // a3 and σ/√n·√2.5 ≈ 1.7e-3 for a1. Measured 1.6e-4 and 1.9e-3 off; bounds 2.5e-3 (5.5
    // standard errors) and 5e-3 (2.9: a1 is the noisier, and this seed puts it at 1.1).
    let a = &nl.polynomial.coefficients;
    assert!((a[3] - 0.4).abs() < 2.5e-3 && (a[1] + 0.02).abs() < 5e-3, "a = {a:?}");
    // Its residual is the noise: rms within 5% of σ (n = 2048 gives a relative spread of 1/√(2n) ≈ 1.6%).
    assert!((nl.residual_rms / SIGMA - 1.0).abs() < 0.05, "residual rms {}", nl.residual_rms);
}
