//! How far the SISO system-identification iteration gets on the Bouc–Wen rig, whose hysteresis
//! (a restoring force with memory) no static polynomial q(y) captures. Paper setup otherwise:
//! 64 Hz, 2048 samples, 0.1–5 Hz, periodic steady state, λ = 0.5, 9 runs, C̃ from the low-level
//! FRF (rational 1/2), q a cubic fitted to 5 averaged runs at the target level.
//!
//! Measured (error % after run 9, sysid / conventional): drive rms 0.1: 0.14 / 0.034;
//! 0.3: 1.18 / 0.23; 1.0: 6.89 / 0.92.

use runner_core::RunMode;
use runner_core::System;
use runner_core::frf::{FitConfig, FrfConfig, FrfMode, fit_rational, measure};
use runner_core::ident::{DegreeChoice, IdentOptions, RecordSelection, averaged_response, identify_nonlinearity};
use runner_core::iterate::{Conventional, IterationConfig, SystemIdentification, iterate};
use runner_core::signal::{Band, PeriodicNoise, RandomSpec, signal_rng};
use runner_native::NativeSystem;

const FS: f64 = 64.0;
const N: usize = 2048;
const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };

fn rig() -> NativeSystem<bouc_wen::BoucWen> {
    NativeSystem::new(FS, &[], &["drive"], &["y"]).unwrap()
}

fn noise(rms: f64, seed: u64) -> Vec<f64> {
    PeriodicNoise::new(N, FS, &RandomSpec::white(0.1, 5.0, rms)).unwrap().generate(&mut signal_rng(seed))
}

fn smoothed(sys: &mut dyn System, rms: f64) -> Vec<num_complex::Complex64> {
    let cfg = FrfConfig {
        excitation: RandomSpec::white(0.1, 5.0, rms),
        mode: FrfMode::PeriodicRandom { lead_in: 2 },
        seed: 1000,
        ..FrfConfig::default()
    };
    fit_rational(&measure(sys, &cfg).unwrap(), &FitConfig::default()).unwrap().eval_bins(N, FS)
}

fn table(label: &str, percent: &[f64]) -> String {
    let cells: Vec<String> = percent.iter().map(|e| format!("{e:.3}")).collect();
    format!("{label}: {}", cells.join(" "))
}

#[test]
fn sysid_on_the_hysteretic_rig_is_measured() {
    let mut cfg = IterationConfig::new(Band::new(0.1, 5.0).unwrap(), PERIODIC);
    cfg.tolerance = 0.0;
    cfg.divergence_runs = 9;
    let mut finals = Vec::new();
    // Conventional run 9 per level, measured 3.4e-4 / 2.3e-3 / 9.2e-3: each bound ≈ 3× its
    // level's value (under two runs of slack at the measured contraction 0.5–0.6 per run).
    // One bound for all would be loose at 0.1 or fragile at 1.0.
    for (level, conv_bound) in [(0.1, 1e-3), (0.3, 7e-3), (1.0, 0.03)] {
        let mut sys = rig();
        let t = sys.run(&[noise(level, 1)], PERIODIC).unwrap().swap_remove(0);
        let low = smoothed(&mut sys, 0.1 * level);
        let x = noise(level, 99);
        let y = averaged_response(&mut sys, &x, PERIODIC, 5, None).unwrap();
        let opts = IdentOptions {
            degree: DegreeChoice::Fixed(3),
            selection: RecordSelection::Full,
            lowpass_hz: None,
            sample_rate: FS,
        };
        let nl = identify_nonlinearity(&x, &y, &low, &opts).unwrap();
        println!(
            "level {level}: q = {:?}, residual rms {:.3e} (drive rms {level})",
            nl.polynomial.coefficients, nl.residual_rms
        );
        let mut s = SystemIdentification::single_channel(&low, nl.polynomial, N).unwrap();
        let out = iterate(&mut sys, std::slice::from_ref(&t), &mut s, &cfg).unwrap();
        println!("{}", table(&format!("  sysid        level {level}"), &out.error_percent()));
        let full = smoothed(&mut sys, level);
        let mut c = Conventional::single_channel(&full, N).unwrap();
        let conv = iterate(&mut sys, std::slice::from_ref(&t), &mut c, &cfg).unwrap();
        println!("{}", table(&format!("  conventional level {level}"), &conv.error_percent()));
        let (sysid9, conv9) = (out.runs[8].error, conv.runs[8].error);
        // Sysid still converges (the linear part and the cubic's softening are right), but
        // slower than conventional with the full-level FRF: the hysteretic damping is in the
        // full-level equivalent linearisation and missing from C̃ + q(y).
        assert!(out.runs.windows(2).all(|w| w[1].error < w[0].error), "level {level}: sysid must contract");
        assert!(conv9 < conv_bound, "level {level}: conventional run 9 {conv9} (bound {conv_bound})");
        // The mean contraction per run, (run 9 / run 1)^(1/8): 1 − λ = 0.5 for an exact model.
        let contraction = (sysid9 / out.runs[0].error).powf(1.0 / 8.0);
        finals.push((level, sysid9, conv9, contraction));
    }
    println!("(level, sysid run 9, conventional run 9, sysid contraction per run): {finals:?}");
    assert!(finals.iter().all(|&(_, s, c, _)| s > c), "measured: sysid behind conventional at every level");
    // The mechanism: what q(y) cannot hold is the hysteresis, whose share of the restoring force
    // grows with the level. So sysid's contraction per run worsens with the level, and at the
    // lowest, where the rig is nearly linear and C̃ + q nearly exact, it is near 1 − λ (≤ 0.6,
    // a model error of a fifth of the step, as for the Duffing rig).
    assert!(finals.windows(2).all(|w| w[1].3 > w[0].3), "contraction not worsening with level: {finals:?}");
    assert!(finals[0].3 <= 0.6, "level 0.1: contraction {} per run", finals[0].3);
}
