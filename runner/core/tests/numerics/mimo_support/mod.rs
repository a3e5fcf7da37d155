//! Shared helpers for the MIMO tests: the two-actuator and quarter-car rigs, their FRF matrices
//! smoothed by rational fits, the pseudo-inverse C̃ and the identified nonlinearity.
#![allow(dead_code)]

use std::f64::consts::PI;

use nalgebra::DMatrix;
use num_complex::Complex64;
use runner_core::RunMode;
use runner_core::System;
use runner_core::circulant_block::{BlockCirculant, PseudoInverse};
use runner_core::frf::{FitConfig, FrfMatrix, FrfMatrixConfig, measure_matrix};
use runner_core::ident::*;
use runner_core::ident::{DegreeChoice, IdentOptions, RecordSelection};
use runner_core::iterate::IterationConfig;
use runner_core::iterate::*;
use runner_core::signal::{Band, PeriodicNoise, RandomSpec, signal_rng};
use runner_native::NativeSystem;

pub const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };

/// One rig study: sample rate, record length, band and the drive rms of the target.
#[derive(Clone, Copy)]
pub struct Setup {
    pub fs: f64,
    pub n: usize,
    pub band: Band,
    pub level: f64,
}

/// Two-actuator rig: 64 Hz, 2048 samples, 0.1–6 Hz (both modes, 2.0 and 3.9 Hz, inside).
pub const TWO_ACTUATOR: Setup = Setup { fs: 64.0, n: 2048, band: Band { lo: 0.1, hi: 6.0 }, level: 0.05 };

pub fn two_actuator(kp: f64) -> NativeSystem<two_actuator::TwoActuator> {
    NativeSystem::new(
        64.0,
        &[("kp_front", kp), ("kp_rear", kp)],
        &["drive_front", "drive_rear"],
        &["y_front", "y_rear"],
    )
    .unwrap()
}

/// Quarter car: 128 Hz, 4096 samples, road 0.5–15 Hz (body mode ≈ 1.2 Hz, wheel hop ≈ 12 Hz).
pub const QUARTER_CAR: Setup = Setup { fs: 128.0, n: 4096, band: Band { lo: 0.5, hi: 15.0 }, level: 0.01 };

pub fn quarter_car(outputs: &[&str]) -> NativeSystem<quarter_car::QuarterCar> {
    NativeSystem::new(128.0, &[], &["road"], outputs).unwrap()
}

/// Independent periodic-noise realisations per channel (stream = channel of `seed`).
pub fn drive_noise(s: Setup, channels: usize, rms: f64, seed: u64) -> Vec<Vec<f64>> {
    let mut g = PeriodicNoise::new(
        s.n,
        s.fs,
        &RandomSpec { band: s.band, rms, spectrum: runner_core::signal::Spectrum::White },
    )
    .unwrap();
    (0..channels)
        .map(|c| {
            let mut rng = signal_rng(seed);
            rng.set_stream(c as u64);
            g.generate(&mut rng)
        })
        .collect()
}

pub fn target(sys: &mut dyn System, s: Setup, seed: u64) -> Vec<Vec<f64>> {
    let x = drive_noise(s, sys.n_inputs(), s.level, seed);
    sys.run(&x, PERIODIC).unwrap()
}

pub fn frf_matrix(sys: &mut dyn System, s: Setup, rms: f64) -> FrfMatrix {
    let cfg = FrfMatrixConfig {
        excitation: RandomSpec { band: s.band, rms, spectrum: runner_core::signal::Spectrum::White },
        frame_len: s.n,
        frames: 10,
        lead_in: 2,
        seed: 1000,
        noise: None,
    };
    measure_matrix(sys, &cfg).unwrap()
}

/// The FRF matrix at `rms`, each entry smoothed by a rational fit of the given orders and
/// evaluated at every bin.
pub fn smoothed(sys: &mut dyn System, s: Setup, rms: f64, num: usize, den: usize) -> Vec<DMatrix<Complex64>> {
    let frf = frf_matrix(sys, s, rms);
    let fit = frf.fit_rational(&FitConfig { num_order: num, den_order: den, ..FitConfig::default() }).unwrap();
    for (k, m) in fit.models.iter().enumerate() {
        println!("  entry {k}: rational {num}/{den} fit residual {:.2e}", m.residual());
    }
    fit.eval_bins(s.n, s.fs)
}

pub fn inverse(bins: &[DMatrix<Complex64>], n: usize) -> BlockCirculant {
    let inv = BlockCirculant::new(bins, n).unwrap().pseudo_inverse(PseudoInverse::default()).unwrap();
    println!("  pseudo-inverse: {} ill-conditioned bins", inv.warnings.len());
    inv.operator
}

/// Sysid: C̃ = pinv of the low-level FRF matrix, q fitted to 5 averaged runs of random drive at
/// the target level.
pub fn sysid(
    sys: &mut dyn System,
    s: Setup,
    low: &[DMatrix<Complex64>],
    coupling: Coupling,
) -> SystemIdentification<ResponseNonlinearity> {
    let mut c_tilde = inverse(low, s.n);
    let x = drive_noise(s, sys.n_inputs(), s.level, 99);
    let y = averaged_response_mimo(sys, &x, PERIODIC, 5, None).unwrap();
    let opts = IdentOptions {
        degree: DegreeChoice::Fixed(3),
        selection: RecordSelection::Full,
        lowpass_hz: None,
        sample_rate: s.fs,
    };
    let q = identify_response_nonlinearity(&x, &y, &mut c_tilde, &opts, coupling).unwrap();
    for (i, row) in q.terms.iter().enumerate() {
        let cells: Vec<String> = row
            .iter()
            .map(|p| {
                p.as_ref().map_or("-".into(), |p| {
                    format!("{:.4e}", p.coefficients.iter().map(|a| a.abs()).fold(0.0, f64::max))
                })
            })
            .collect();
        println!("  q drive {i}: max |coef| per response {:?}, residual rms {:.3e}", cells, q.residual_rms[i]);
    }
    SystemIdentification::new(c_tilde, q).unwrap()
}

pub fn nine_runs(s: Setup) -> IterationConfig {
    let mut cfg = IterationConfig::new(s.band, PERIODIC);
    cfg.tolerance = 0.0;
    cfg.divergence_runs = 9;
    cfg
}

pub fn table(label: &str, percent: &[f64]) -> String {
    let cells: Vec<String> = percent.iter().map(|e| format!("{e:.3}")).collect();
    format!("{label}: {}", cells.join(" "))
}

/// Continuous FRF matrix of the linear beam at y_front, y_rear (outputs × drives); see the
/// plant's abi test for the derivation.
pub fn two_actuator_linear(f: f64) -> DMatrix<Complex64> {
    let (m, j, a, b, kf, kr, cf, cr, pf, pr) = (500.0, 300.0, 1.2, 1.5, 40_000.0, 50_000.0, 1000.0, 1200.0, 1.6, 1.9);
    let w = 2.0 * PI * f;
    let jw = Complex64::new(0.0, w);
    let (zf, zr) = (kf + jw * cf, kr + jw * cr);
    let k = DMatrix::from_row_slice(
        2,
        2,
        &[zf + zr - w * w * m, a * zf - b * zr, a * zf - b * zr, a * a * zf + b * b * zr - w * w * j],
    );
    let bmat = DMatrix::from_row_slice(2, 2, &[zf, zr, a * zf, -b * zr]);
    let t = DMatrix::from_row_slice(
        2,
        2,
        &[Complex64::new(1.0, 0.0), Complex64::new(pf, 0.0), Complex64::new(1.0, 0.0), Complex64::new(-pr, 0.0)],
    );
    t * k.try_inverse().unwrap() * bmat
}

/// What a sampled measurement through a first-order hold sees: Σ_k H(f + k fs) sinc²((f + k fs)/fs).
pub fn sampled(h: impl Fn(f64) -> DMatrix<Complex64>, f: f64, fs: f64, images: i32) -> DMatrix<Complex64> {
    let mut sum = DMatrix::<Complex64>::zeros(2, 2);
    for k in -images..=images {
        let fk = f + k as f64 * fs;
        let u = PI * fk / fs;
        let w = if u == 0.0 { 1.0 } else { (u.sin() / u).powi(2) };
        sum += h(fk) * Complex64::new(w, 0.0);
    }
    sum
}
