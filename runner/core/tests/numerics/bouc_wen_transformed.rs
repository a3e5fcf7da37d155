//! Whether travel-rate coordinates help on the SISO Bouc–Wen rig (hysteresis: the restoring force
//! depends on the velocity history). Measured through the MIMO sysid on the 1 × 1 rig, so the
//! SISO engine is untouched: static cubic q(y) against cubics in y and y' (transformed
//! coordinates), same C̃ (low-level FRF, rational 1/2), same identification data (5 averaged
//! runs of random drive at the target level), same target; 64 Hz, 2048 samples, 0.1–5 Hz,
//! periodic, λ = 0.5, 9 runs.
//!
//! Measured (error % after run 9; static cubic / cubics in y, y' / cubics in y, y' shaped by the
//! identity and an integral; the SISO conventional of bouc_wen_sysid.rs for reference):
//! drive rms 0.3: 1.18 / 0.264 / 0.068 (conventional 0.23); 1.0: 6.89 / 1.16 / 0.663 (0.92).
//! The rate coordinate carries the loop's dissipation; the integral shaping lets the fit give
//! the hysteretic force its lag behind y (z follows y' through an integral).

use nalgebra::DMatrix;
use num_complex::Complex64;
use runner_core::RunMode;
use runner_core::System;
use runner_core::circulant_block::BlockCirculant;
use runner_core::frf::{FitConfig, FrfConfig, FrfMode, fit_rational, measure};
use runner_core::ident::*;
use runner_core::ident::{DegreeChoice, IdentOptions, RecordSelection};
use runner_core::iterate::IterationConfig;
use runner_core::iterate::*;
use runner_core::signal::{Band, PeriodicNoise, RandomSpec, signal_rng};
use runner_native::NativeSystem;

const FS: f64 = 64.0;
const N: usize = 2048;
const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };

fn noise(rms: f64, seed: u64) -> Vec<f64> {
    PeriodicNoise::new(N, FS, &RandomSpec::white(0.1, 5.0, rms)).unwrap().generate(&mut signal_rng(seed))
}

fn c_tilde(sys: &mut dyn System, rms: f64) -> BlockCirculant {
    let cfg = FrfConfig {
        excitation: RandomSpec::white(0.1, 5.0, rms),
        mode: FrfMode::PeriodicRandom { lead_in: 2 },
        seed: 1000,
        ..FrfConfig::default()
    };
    let h = fit_rational(&measure(sys, &cfg).unwrap(), &FitConfig::default()).unwrap().eval_bins(N, FS);
    let inv: Vec<DMatrix<Complex64>> = h.iter().map(|v| DMatrix::from_element(1, 1, 1.0 / v)).collect();
    BlockCirculant::new(&inv, N).unwrap()
}

fn run9(sys: &mut dyn System, t: &[Vec<f64>], s: &mut dyn Strategy) -> Vec<f64> {
    let mut cfg = IterationConfig::new(Band::new(0.1, 5.0).unwrap(), PERIODIC);
    cfg.tolerance = 0.0;
    cfg.divergence_runs = 9;
    iterate(sys, t, s, &cfg).unwrap().error_percent()
}

#[test]
fn rate_coordinates_on_the_hysteretic_rig_are_measured() {
    let opts = IdentOptions {
        degree: DegreeChoice::Fixed(3),
        selection: RecordSelection::Full,
        lowpass_hz: None,
        sample_rate: FS,
    };
    let mut finals = Vec::new();
    for level in [0.3, 1.0] {
        let mut sys: NativeSystem<bouc_wen::BoucWen> = NativeSystem::new(FS, &[], &["drive"], &["y"]).unwrap();
        let t = sys.run(&[noise(level, 1)], PERIODIC).unwrap();
        let mut c = c_tilde(&mut sys, 0.1 * level);
        let x = vec![noise(level, 99)];
        let y = averaged_response_mimo(&mut sys, &x, PERIODIC, 5, None).unwrap();
        let q = identify_response_nonlinearity(&x, &y, &mut c, &opts, Coupling::Full).unwrap();
        let stat = run9(&mut sys, &t, &mut SystemIdentification::new(c.clone(), q).unwrap());
        let mut row = vec![level, stat[9]];
        for shaping in [vec![Operator::Identity], vec![Operator::Identity, Operator::Integral]] {
            let mut st = displacement_and_rate(0, 1, 3, Band::new(0.1, 5.0).unwrap(), FS).unwrap();
            st.terms.iter_mut().for_each(|t| {
                t.shaping = shaping.clone();
                t.abs = false;
            });
            let q = identify_transformed_nonlinearity(&x, &y, &mut c, &opts, &st).unwrap();
            println!("level {level} {shaping:?}: residual {:?}, q {:?}", q.residual_rms, q.curves[0]);
            let e = run9(&mut sys, &t, &mut SystemIdentification::new(c.clone(), q).unwrap());
            println!("  transformed {shaping:?} level {level}: {e:.3?}");
            row.push(e.get(9).copied().unwrap_or(f64::NAN));
        }
        println!("  static level {level}: {stat:.3?}");
        finals.push(row);
    }
    println!("(level, static run 9, y & y' run 9, y & y' with integral shaping run 9) %: {finals:?}");
    for row in &finals {
        let (level, stat, rate, integral) = (row[0], row[1], row[2], row[3]);
        assert!(rate < 0.25 * stat && integral < 0.2 * stat, "level {level}: {row:?}");
        assert!(integral < if level < 0.5 { 0.1 } else { 0.8 }, "level {level}: {row:?}");
    }
}
