//! The bundled Duffing rig through the whole FMI stack (models/duffing.yaml + models/duffing.fmu,
//! built by `cargo run --release -p fmu-pack -- duffing`), against the native plant and against
//! the analytic FRF of the sampled linear system.

use crate::skip_support;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use num_complex::Complex64;
use runner_core::AppliedHold;
use runner_core::RunMode;
use runner_core::System;
use runner_native::NativeSystem;
use runner_rig::rig::Rig;
use runner_rig::simulate::FmuSystem;

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).unwrap().join("models")
}

/// Whether models/duffing.fmu is packed; fails under CI and skips visibly elsewhere.
fn fmu_built() -> bool {
    skip_support::available(
        models().join("duffing.fmu").exists(),
        "models/duffing.fmu not built",
        "run `cargo run --release -p fmu-pack -- duffing`",
    )
}

/// A smooth deterministic multi-sine (bin frequencies, so it is periodic over the record).
fn drive(n: usize, fs: f64) -> Vec<f64> {
    let bins = [3usize, 11, 29, 47, 90, 151];
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            bins.iter()
                .enumerate()
                .map(|(j, &b)| 0.45 * (2.0 * PI * b as f64 * fs / n as f64 * t + 1.3 * j as f64).sin())
                .sum()
        })
        .collect()
}

#[test]
fn fmu_matches_native_plant_in_both_modes_and_across_runs() {
    if !fmu_built() {
        return;
    }
    let mut fmu = FmuSystem::from_rig_file(&models().join("duffing.yaml")).unwrap();
    assert_eq!(fmu.hold(), AppliedHold::FirstOrder);
    let n = fmu.rig().config.record_length;
    let x = drive(n, 64.0);
    let mut native = NativeSystem::<duffing::Duffing>::new(64.0, &[("kp", 0.4)], &["drive"], &["y"]).unwrap();
    for mode in [RunMode::Transient, RunMode::Periodic { lead_in: 2 }] {
        let a = fmu.run(std::slice::from_ref(&x), mode).unwrap();
        let b = native.run(std::slice::from_ref(&x), mode).unwrap();
        let err = a[0].iter().zip(&b[0]).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        let peak = b[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(peak > 0.5, "the drive should move the rig into its nonlinear range (peak {peak})");
        assert!(err <= 1e-12 * peak, "{mode:?}: FMU and native differ by {err:e}");
    }
    // the reset instance reproduces its first run exactly
    let first = fmu.run(std::slice::from_ref(&x), RunMode::Transient).unwrap();
    let again = fmu.run(&[x], RunMode::Transient).unwrap();
    assert_eq!(first, again);
    assert!(!fmu.last_limit_report().any());
}

/// With k' = 0 the sampled steady-state response to a bin sine is H(f)·sinc²(f/fs), summed
/// over aliases (the first-order hold's triangle interpolation), phase included: a half-sample
/// misalignment would show up as a phase error of π f/fs (2.5% at 0.5 Hz).
#[test]
fn linear_rig_matches_the_sampled_analytic_frf() {
    if !fmu_built() {
        return;
    }
    let yaml = std::fs::read_to_string(models().join("duffing.yaml")).unwrap().replace("kp: 0.4", "kp: 0.0");
    let rig = Rig::parse(&models().join("duffing_linear.yaml"), &yaml).unwrap();
    let mut sys = FmuSystem::new(rig).unwrap();
    let (fs, n) = (64.0, 2048usize);
    let (m, k) = (100.0, 100.0 * (2.0 * PI).powi(2));
    let c = 2.0 * 0.1 * (k * m).sqrt();
    let h = |f: f64| {
        let w = 2.0 * PI * f;
        Complex64::new(k, 0.0) / Complex64::new(k - m * w * w, c * w)
    };
    let sinc = |x: f64| if x == 0.0 { 1.0 } else { (PI * x).sin() / (PI * x) };
    for bin in [16usize, 32, 64, 128] {
        let f = bin as f64 * fs / n as f64;
        let x: Vec<f64> = (0..n).map(|i| (2.0 * PI * bin as f64 * i as f64 / n as f64).cos()).collect();
        let y = sys.run(std::slice::from_ref(&x), RunMode::Periodic { lead_in: 3 }).unwrap().remove(0);
        let dft = |s: &[f64]| -> Complex64 {
            s.iter().enumerate().map(|(i, v)| Complex64::from_polar(*v, -2.0 * PI * (bin * i) as f64 / n as f64)).sum()
        };
        let measured = dft(&y) / dft(&x);
        let expected: Complex64 =
            (-4i32..=4).map(|a| h(f + a as f64 * fs) * sinc((f + a as f64 * fs) / fs).powi(2)).sum();
        let rel = (measured - expected).norm() / expected.norm();
        assert!(rel < 1e-5, "{f} Hz: measured {measured}, expected {expected} (relative error {rel:e})");
    }
}

/// A rig's `settling_time` shortens a long record's lead-in to a partial period (the drive's
/// periodic continuation), and the steady state is the same as after whole lead-in periods: the
/// Duffing rig's free response decays as exp(−ζω t) = exp(−0.63 t), 1e-16 of its start after 58 s.
#[test]
fn settling_time_lead_in_reaches_the_same_steady_state() {
    if !fmu_built() {
        return;
    }
    runner_rig::simulate::host::set_host_program(env!("CARGO_BIN_EXE_runner"));
    let yaml = std::fs::read_to_string(models().join("duffing.yaml")).unwrap();
    let mut native = NativeSystem::<duffing::Duffing>::new(64.0, &[("kp", 0.4)], &["drive"], &["y"]).unwrap();
    // 16384 samples: 90 s of lead-in is part of one record; 6000 samples: 1 record and a part
    for (n, settling, isolation) in [(16384, 90.0, "process"), (6000, 150.0, "in-process")] {
        let text = format!("{yaml}\nsettling_time: {settling}\nisolation: {isolation}\n");
        let rig = Rig::parse(&models().join("duffing_settling.yaml"), &text).unwrap();
        assert!(rig.lead_in_samples(2, n) < 2 * n);
        let mut fmu = FmuSystem::new(rig).unwrap();
        let x = drive(n, 64.0);
        let a = fmu.run(std::slice::from_ref(&x), RunMode::Periodic { lead_in: 2 }).unwrap();
        let b = native.run(&[x], RunMode::Periodic { lead_in: 2 }).unwrap();
        let err = a[0].iter().zip(&b[0]).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        let peak = b[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(err <= 1e-12 * peak, "n = {n}, settling {settling} s: differs from whole periods by {err:e}");
    }
    // too short a settling time shows: 2 s of lead-in leaves the start in the response
    let rig = Rig::parse(&models().join("duffing_settling.yaml"), &format!("{yaml}\nsettling_time: 2\n")).unwrap();
    let x = drive(16384, 64.0);
    let a = FmuSystem::new(rig).unwrap().run(std::slice::from_ref(&x), RunMode::Periodic { lead_in: 2 }).unwrap();
    let b = native.run(&[x], RunMode::Periodic { lead_in: 2 }).unwrap();
    let err = a[0].iter().zip(&b[0]).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    assert!(err > 1e-6, "a 2 s lead-in should not reach the steady state ({err:e})");
}
