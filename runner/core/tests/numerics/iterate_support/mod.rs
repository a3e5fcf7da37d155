//! Shared helpers for the iteration tests: the paper rig (DESIGN.md) with its signals, FRFs and
//! targets, built on the signal and frf modules.
#![allow(dead_code)]

use num_complex::Complex64;
use runner_core::RunMode;
use runner_core::System;
use runner_core::frf::{FitConfig, FrfConfig, FrfMode, fit_rational, measure, sampled_mass_spring_damper};
use runner_core::signal::{Band, MeasurementNoise, PeriodicNoise, RandomSpec, signal_rng};
use runner_native::NativeSystem;

pub const FS: f64 = 64.0;
pub const N: usize = 2048;
pub const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };

pub fn band() -> Band {
    Band::new(0.1, 5.0).unwrap()
}

pub fn rig(kp: f64) -> NativeSystem<duffing::Duffing> {
    NativeSystem::<duffing::Duffing>::new(FS, &[("kp", kp)], &["drive"], &["y"]).unwrap()
}

/// Periodic band-limited white noise 0.1–5 Hz (flat amplitude, random phases) at `rms_level`.
pub fn band_noise(rms_level: f64, seed: u64) -> Vec<f64> {
    PeriodicNoise::new(N, FS, &RandomSpec::white(0.1, 5.0, rms_level)).unwrap().generate(&mut signal_rng(seed))
}

/// The sampled linear Duffing FRF H_lin(ω)·sinc²(f/fs) at bins 0..=N/2 (the sinc² is the
/// first-order hold between drive samples).
pub fn analytic_bins(n: usize) -> Vec<Complex64> {
    let c = duffing::Coefficients::from_parameters(100.0, 1.0, 0.1, 0.0);
    let h = sampled_mass_spring_damper(c.m, c.c, c.k, FS);
    (0..=n / 2).map(|l| h(l as f64 * FS / n as f64)).collect()
}

/// The continuous-time linear Duffing FRF H_lin(ω) at bins 0..=N/2 (paper eq. 16, no hold):
/// the linear part of the inverse model when the drive is the held one (`ident::held_drive`).
pub fn continuous_bins(n: usize) -> Vec<Complex64> {
    let c = duffing::Coefficients::from_parameters(100.0, 1.0, 0.1, 0.0);
    (0..=n / 2).map(|l| runner_core::frf::mass_spring_damper(c.m, c.c, c.k, l as f64 * FS / n as f64)).collect()
}

/// Target y^D: the rig's response to band-limited noise 0.1–5 Hz at `rms_level` (DESIGN.md: 1.0).
pub fn target_at(system: &mut dyn System, mode: RunMode, rms_level: f64, seed: u64) -> Vec<f64> {
    system.run(&[band_noise(rms_level, seed)], mode).unwrap().swap_remove(0)
}

pub fn target(system: &mut dyn System, mode: RunMode, seed: u64) -> Vec<f64> {
    target_at(system, mode, 1.0, seed)
}

/// The paper's FRF: H1 of 10 periodic-noise frames at `rms_level`, smoothed by the rational 1/2
/// fit (Sanathanan–Koerner, coherence-weighted) and evaluated at every bin 0..=N/2.
pub fn smoothed_frf(system: &mut dyn System, rms_level: f64, noise: Option<MeasurementNoise>) -> Vec<Complex64> {
    let cfg = FrfConfig {
        excitation: RandomSpec::white(0.1, 5.0, rms_level),
        frames: 10,
        mode: FrfMode::PeriodicRandom { lead_in: 2 },
        seed: 1000,
        noise,
        ..FrfConfig::default()
    };
    let frf = measure(system, &cfg).unwrap();
    fit_rational(&frf, &FitConfig::default()).unwrap().eval_bins(N, FS)
}

/// The drive 2.0 sin(2π 1.4 t) the paper identifies the nonlinearity with.
pub fn identification_sine() -> Vec<f64> {
    runner_core::signal::sine(N, FS, 2.0, 1.4, 0.0).unwrap()
}

pub fn table(label: &str, percent: &[f64]) -> String {
    let cells: Vec<String> = percent.iter().map(|e| format!("{e:.3}")).collect();
    format!("{label}: {}", cells.join(" "))
}
