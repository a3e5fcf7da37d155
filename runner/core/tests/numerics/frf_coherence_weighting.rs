//! The rational fit's coherence weighting on an FRF where it decides the answer: the linear
//! Duffing (m 100 kg, f_n 1 Hz, ζ 0.1) measured exactly except for a band of bins spoiled by
//! distortion (H1 40% high, ±20%), where the coherence says so (γ² = 0.01). The
//! Sanathanan–Koerner fit minimises Σ w |H − N/D|²; with w = γ² those bins count a hundredth.

use num_complex::Complex64;
use runner_core::frf::{FitConfig, FitWeighting, Frf, MassSpringDamper, fit_rational, mass_spring_damper};
use runner_core::signal::Band;

const FS: f64 = 64.0;
const N: usize = 2048;
const M: f64 = 100.0;
const K: f64 = 3947.841760435743; // m (2π f_n)²
const C: f64 = 125.66370614359172; // 2 ζ √(k m)
/// Coherence of the spoiled bins.
const SPOILED_COHERENCE: f64 = 0.01;

fn spoiled(f: f64) -> bool {
    (1.6..=3.0).contains(&f)
}

/// Spectra of an exact measurement (Sxx = 1, Sxy = H1, Syy = |H1|²/γ²), H1 spoiled in 1.6–3 Hz.
fn measured() -> Frf {
    let bins = N / 2 + 1;
    let f = |l: usize| l as f64 * FS / N as f64;
    let h1: Vec<Complex64> = (0..bins)
        .map(|l| {
            let h = mass_spring_damper(M, C, K, f(l));
            if spoiled(f(l)) { h * (1.4 + 0.2 * (l as f64).cos()) } else { h }
        })
        .collect();
    let coherence: Vec<f64> = (0..bins).map(|l| if spoiled(f(l)) { SPOILED_COHERENCE } else { 1.0 }).collect();
    Frf {
        fs: FS,
        frame_len: N,
        frames: 10,
        band: Some(Band::new(0.1, 5.0).unwrap()),
        sxx: vec![1.0; bins],
        syy: h1.iter().zip(&coherence).map(|(h, g)| h.norm_sqr() / g).collect(),
        sxy: h1,
    }
}

fn fitted(weighting: FitWeighting) -> MassSpringDamper {
    let model = fit_rational(&measured(), &FitConfig { weighting, ..FitConfig::default() }).unwrap();
    model.mass_spring_damper(M).unwrap()
}

fn relative_errors(p: &MassSpringDamper) -> (f64, f64) {
    ((p.k - K).abs() / K, (p.c - C).abs() / C)
}

#[test]
fn coherence_weighting_discounts_spoiled_bins() {
    let frf = measured();
    let coherence = frf.coherence();
    let l = (2.0 * N as f64 / FS) as usize; // 2 Hz
    assert!((coherence[l] - SPOILED_COHERENCE).abs() < 1e-12 && (coherence[32] - 1.0).abs() < 1e-12);

    let (k_w, c_w) = relative_errors(&fitted(FitWeighting::Coherence));
    let (k_u, c_u) = relative_errors(&fitted(FitWeighting::Uniform));
    println!("coherence-weighted: k {:.3e}, c {:.3e}; uniform: k {:.3e}, c {:.3e}", k_w, c_w, k_u, c_u);
    // The spoiled bins pull the uniform fit by a fraction of their misfit; at weight γ² their
    // pull is, to first order, γ² times that: bound it by 3 γ² times the uniform error (the 3
    // covers the second-order terms of a perturbation that is not infinitesimal).
    let bound = 3.0 * SPOILED_COHERENCE;
    assert!(k_w < bound * k_u && c_w < bound * c_u, "weighted k {k_w:e}, c {c_w:e} vs uniform k {k_u:e}, c {c_u:e}");
    // The case matters: unweighted, the spoiled bins move c by more than 0.5% ...
    assert!(c_u > 5e-3, "uniform c error {c_u:e}: the spoiled bins do not matter");
    // ... while weighted, k and c stay well under DESIGN.md note 5's 1%: measured k 1.7e-5,
    // c 1.4e-4; bounds 6× and 7× those.
    assert!(k_w < 1e-4 && c_w < 1e-3, "weighted k {k_w:e}, c {c_w:e}");
}
