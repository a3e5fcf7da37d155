//! Shared fixtures of the FRF integration tests: the paper's Duffing rig at fs = 64 Hz.
#![allow(dead_code)]

use num_complex::Complex64;
use runner_core::frf::{Frf, RationalModel, mass_spring_damper, sampled_mass_spring_damper};
use runner_core::signal::Band;
use runner_native::NativeSystem;

pub const FS: f64 = 64.0;
pub const M: f64 = 100.0;
pub const K: f64 = 3947.841760435743; // m (2π f_n)², f_n = 1 Hz
pub const C: f64 = 125.66370614359172; // 2 ζ √(k m), ζ = 0.1

/// The Duffing rig driven natively, drive → displacement y.
pub fn rig(kp: f64) -> NativeSystem<duffing::Duffing> {
    NativeSystem::<duffing::Duffing>::new(FS, &[("kp", kp)], &["drive"], &["y"]).expect("duffing rig")
}

/// H_lin(f) of the continuous linear rig (paper eq. 16).
pub fn h_lin(f: f64) -> Complex64 {
    mass_spring_damper(M, C, K, f)
}

/// H_lin(f)·sinc²(f/fs): the exact FRF of the sampled rig with first-order-hold drive.
pub fn h_sampled(f: f64) -> Complex64 {
    sampled_mass_spring_damper(M, C, K, FS)(f)
}

/// Largest |a(f) − b(f)|/|b(f)| over the bins of `band`.
pub fn worst_relative_error(frf: &Frf, band: Band, a: &[Complex64], b: impl Fn(f64) -> Complex64) -> f64 {
    band.bins(frf.frame_len, frf.fs)
        .map(|l| {
            let exact = b(frf.frequency(l));
            (a[l] - exact).norm() / exact.norm()
        })
        .fold(0.0, f64::max)
}

/// Largest relative error of the model against H_lin over the bins of `band`.
pub fn model_error_vs_h_lin(frf: &Frf, band: Band, model: &RationalModel) -> f64 {
    let fitted: Vec<Complex64> = (0..frf.n_bins()).map(|l| model.eval(frf.frequency(l))).collect();
    worst_relative_error(frf, band, &fitted, h_lin)
}

/// Mean and minimum coherence over the bins of `band`.
pub fn coherence_stats(frf: &Frf, band: Band) -> (f64, f64) {
    let coh = frf.coherence();
    let bins = band.bins(frf.frame_len, frf.fs);
    let n = bins.clone().count() as f64;
    let mean = bins.clone().map(|l| coh[l]).sum::<f64>() / n;
    (mean, bins.map(|l| coh[l]).fold(1.0, f64::min))
}

/// Peak (frequency, magnitude) of |h| on a fine grid over [lo, hi].
pub fn peak(h: impl Fn(f64) -> Complex64, lo: f64, hi: f64) -> (f64, f64) {
    (0..=20000)
        .map(|i| {
            let f = lo + (hi - lo) * i as f64 / 20000.0;
            (f, h(f).norm())
        })
        .fold((0.0, 0.0), |best, p| if p.1 > best.1 { p } else { best })
}

pub fn band(lo: f64, hi: f64) -> Band {
    Band::new(lo, hi).expect("band")
}
