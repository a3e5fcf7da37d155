//! Shared helpers for the iteration tests: the paper rig (DESIGN.md), its analytic sampled FRF,
//! band-limited periodic noise and a minimal H1 measurement.
//!
//! The noise generator and the H1 estimate are deliberately small private stand-ins; the
//! signal and FRF modules (frf branch) replace them at merge.
#![allow(dead_code)]

use num_complex::Complex64;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use runner::circulant::{Band, BandLimiter, Spectral};
use runner::iterate::rms;
use runner::native::NativeSystem;
use runner::{RunMode, System};

pub const FS: f64 = 64.0;
pub const N: usize = 2048;
pub const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };

pub fn band() -> Band {
    Band::new(0.1, 5.0).unwrap()
}

pub fn rig(kp: f64) -> NativeSystem<duffing::Duffing> {
    NativeSystem::<duffing::Duffing>::new(FS, &[("kp", kp)], &["drive"], &["y"]).unwrap()
}

/// Gaussian white noise limited to `band` by an ideal FFT band-pass, scaled to `rms_level`:
/// a periodic record (its DFT has no leakage).
pub fn band_noise(n: usize, band: Band, rms_level: f64, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let white: Vec<f64> = (0..n).map(|_| StandardNormal.sample(&mut rng)).collect();
    let limited = BandLimiter::new(band, n, FS).unwrap().apply(&white);
    let s = rms_level / rms(&limited);
    limited.into_iter().map(|v| v * s).collect()
}

/// The sampled linear Duffing FRF at bins 0..=n/2: H_lin(ω)·sinc²(f/fs), H_lin = k/(k − mω² + jcω).
/// The sinc² is the transfer of the first-order hold between drive samples.
pub fn analytic_bins(n: usize) -> Vec<Complex64> {
    let c = duffing::Coefficients::from_parameters(100.0, 1.0, 0.1, 0.0);
    (0..=n / 2)
        .map(|l| {
            let f = l as f64 * FS / n as f64;
            let w = 2.0 * std::f64::consts::PI * f;
            let h = Complex64::new(c.k, 0.0) / Complex64::new(c.k - c.m * w * w, c.c * w);
            let u = std::f64::consts::PI * f / FS;
            let sinc = if u == 0.0 { 1.0 } else { u.sin() / u };
            h * sinc * sinc
        })
        .collect()
}

/// Target y^D: the rig's response to band-limited noise 0.1–5 Hz, rms 1.0 (DESIGN.md).
pub fn target(system: &mut dyn System, mode: RunMode, seed: u64) -> Vec<f64> {
    let drive = band_noise(N, band(), 1.0, seed);
    system.run(&[drive], mode).unwrap().swap_remove(0)
}

/// Minimal H1 = Σ Y X̄ / Σ |X|² over `frames` periodic-noise runs at `rms_level`, in band; the
/// analytic sampled FRF outside the band, where the excitation has no energy.
/// (The lead replaces this by the frf module's rational 1/2 smoothing at merge.)
pub fn measured_h1(system: &mut dyn System, rms_level: f64, frames: usize, seed: u64) -> Vec<Complex64> {
    let mut spectral = Spectral::new(N).unwrap();
    let mut sxy = vec![Complex64::default(); N / 2 + 1];
    let mut sxx = vec![0.0; N / 2 + 1];
    for f in 0..frames {
        let x = band_noise(N, band(), rms_level, seed + f as u64);
        let y = system.run(std::slice::from_ref(&x), PERIODIC).unwrap().swap_remove(0);
        let xs = spectral.half_spectrum(&x);
        let ys = spectral.half_spectrum(&y);
        for l in 0..=N / 2 {
            sxy[l] += ys[l] * xs[l].conj();
            sxx[l] += xs[l].norm_sqr();
        }
    }
    let analytic = analytic_bins(N);
    let b = band();
    (0..=N / 2).map(|l| if b.contains_bin(l, N, FS) { sxy[l] / sxx[l] } else { analytic[l] }).collect()
}

/// The drive 2.0 sin(2π 1.4 t) the paper identifies the nonlinearity with.
pub fn identification_sine() -> Vec<f64> {
    (0..N).map(|i| 2.0 * (2.0 * std::f64::consts::PI * 1.4 * i as f64 / FS).sin()).collect()
}

pub fn table(label: &str, percent: &[f64]) -> String {
    let cells: Vec<String> = percent.iter().map(|e| format!("{e:.3}")).collect();
    format!("{label}: {}", cells.join(" "))
}

/// Minimal stand-in for the frf module's smoothing: H(s) = (b0 + b1 s)/(a0 + a1 s + s²), the
/// paper's rational 1/2 form, fitted to `h` over the band by Sanathanan–Koerner iterations
/// (linearised least squares re-weighted by the previous denominator), evaluated at every bin.
pub fn rational_fit_bins(h: &[Complex64]) -> Vec<Complex64> {
    use nalgebra::{DMatrix, DVector};
    let b = band();
    let bins: Vec<usize> = (0..h.len()).filter(|&l| b.contains_bin(l, N, FS)).collect();
    let s_of = |l: usize| Complex64::new(0.0, 2.0 * std::f64::consts::PI * l as f64 * FS / N as f64);
    let mut theta = [0.0; 4]; // a0, a1, b0, b1
    let mut weight = vec![1.0; bins.len()];
    for _ in 0..8 {
        let mut a = DMatrix::zeros(2 * bins.len(), 4);
        let mut rhs = DVector::zeros(2 * bins.len());
        for (r, &l) in bins.iter().enumerate() {
            let (s, hl, w) = (s_of(l), h[l], weight[r]);
            // h (a0 + a1 s) − (b0 + b1 s) = −h s²
            let cols = [hl, hl * s, Complex64::new(-1.0, 0.0), -s];
            let target = -hl * s * s;
            for (c, v) in cols.iter().enumerate() {
                a[(2 * r, c)] = w * v.re;
                a[(2 * r + 1, c)] = w * v.im;
            }
            rhs[2 * r] = w * target.re;
            rhs[2 * r + 1] = w * target.im;
        }
        let sol = a.svd(true, true).solve(&rhs, 1e-14).unwrap();
        theta = [sol[0], sol[1], sol[2], sol[3]];
        for (r, &l) in bins.iter().enumerate() {
            let s = s_of(l);
            weight[r] = 1.0 / (s * s + s * theta[1] + theta[0]).norm();
        }
    }
    (0..h.len())
        .map(|l| {
            let s = s_of(l);
            (s * theta[3] + theta[2]) / (s * s + s * theta[1] + theta[0])
        })
        .collect()
}
