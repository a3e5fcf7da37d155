//! The quarter-car FMU through its exported FMI 2.0 functions, called in-process as an importer would.

use std::f64::consts::PI;

use num_complex::Complex64;

use quarter_car::__fmi2_exports as fmi;
mod common;
#[path = "../../testkit/fmu.rs"]
mod fmu;
#[path = "../../testkit/importer.rs"]
mod importer;
use common::{FS, K_T, M_U, OUTPUTS, ROAD};
use fmu::Fmu;
use importer::{Importer, gain_error, measured_gains, sampled_frf, solve2};

const M_S: f64 = 300.0;
const K_S: f64 = 20_000.0;
const C_LINEAR: f64 = 1500.0;

fn instance() -> Importer {
    Importer::of::<quarter_car::QuarterCar>(FS, &[ROAD])
}

/// The linear limit: symmetric damper without a knee, bump stop out of reach.
fn linear_parameters() -> Vec<(u32, f64)> {
    vec![(4, C_LINEAR), (5, C_LINEAR), (6, 1e9), (8, 1e9)]
}

/// Continuous FRF of the linear quarter car from road to [body_acc, travel, body_disp, wheel_disp,
/// wheel_acc − k_t/m_u]: X = (K − ω²M + jωC)⁻¹ B with B = [0, k_t]ᵀ. The wheel acceleration has
/// the direct term k_t/m_u (the tyre force); it is split off because its images sum to exactly
/// k_t/m_u (Σ_k sinc²(u + k) = 1) while the images of a constant converge too slowly to sum.
fn h_linear(f: f64) -> [Complex64; 5] {
    let w = 2.0 * PI * f;
    let jw = Complex64::new(0.0, w);
    let a = [
        [K_S - w * w * M_S + jw * C_LINEAR, -K_S - jw * C_LINEAR],
        [-K_S - jw * C_LINEAR, K_S + K_T - w * w * M_U + jw * C_LINEAR],
    ];
    let [xs, xu] = solve2(a, [Complex64::new(0.0, 0.0), Complex64::new(K_T, 0.0)]);
    // −ω² x_u + k_t/m_u − k_t/m_u, written so that the two large terms cancel analytically:
    // m_u a_u = k_t (1 − x_u) − f_susp with f_susp = (k_s + jωc)(x_u − x_s).
    let wheel_acc_rest = (-K_T * xu - (K_S + jw * C_LINEAR) * (xu - xs)) / M_U;
    [-w * w * xs, xs - xu, xs, xu, wheel_acc_rest]
}

#[test]
fn linear_limit_matches_analytic_frf() {
    // Covers the body mode (≈ 1.2 Hz) and wheel hop (≈ 11.8 Hz) up to 25 Hz (fs/2 = 32 Hz), with
    // the default 32 substeps (16 would leave a wheel-hop phase error of 1.1e-6 rad: ωh = 0.07).
    let freqs = [0.2, 0.5, 0.8, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0, 8.0, 10.0, 11.0, 12.0, 13.0, 16.0, 20.0, 25.0];
    let names = ["body_acc", "travel", "body_disp", "wheel_disp", "wheel_acc"];
    let mut worst = [(0.0f64, 0.0f64); 5];
    for f in freqs {
        let mut fmu = instance();
        fmu.init(&linear_parameters());
        let g = measured_gains(&mut fmu, 0, 1, &OUTPUTS, f, 60.0);
        for (o, name) in names.iter().enumerate() {
            let mut expected = sampled_frf(|fk| h_linear(fk)[o], f, FS, 20_000);
            if o == 4 {
                expected += K_T / M_U;
            }
            let (mag, phase) = gain_error(g[o], expected);
            worst[o] = (worst[o].0.max(mag), worst[o].1.max(phase));
            assert!(
                mag < 1e-6,
                "{name} at {f} Hz: |H| = {}, expected {} (rel. error {mag:e})",
                g[o].norm(),
                expected.norm()
            );
            assert!(phase < 1e-6, "{name} at {f} Hz: phase error {phase:e} rad");
        }
    }
    for (name, (m, p)) in names.iter().zip(worst) {
        println!("{name}: worst magnitude error {m:.2e}, worst phase error {p:.2e} rad");
    }
}

#[test]
fn default_integration_error_is_small() {
    // Default 32 substeps against 512, on a rough road that works the damper knee and bump stop.
    // The nonlinear parts (bump-stop contact stiffness, damper transitions) dominate: the linear
    // limit of the same run is at 3e-7 with 16 substeps, the default run at 1.3e-4 with 16.
    let run = |substeps: i32| {
        let mut fmu = instance();
        assert_eq!(fmu.set_integer(10, substeps), fmi::FMI2_OK);
        fmu.init(&[]);
        let x = |i: usize| {
            let t = i as f64 / FS;
            [0.04 * (2.0 * PI * 1.3 * t).sin()
                + 0.015 * (2.0 * PI * 7.1 * t).sin()
                + 0.008 * (2.0 * PI * 11.7 * t).sin()]
        };
        let mut compression: f64 = 0.0;
        let mut rate: f64 = 0.0;
        let mut prev = 0.0;
        let out: Vec<Vec<f64>> = (0..2048)
            .map(|i| {
                let y = fmu.sample(&x(i), &x(i + 1), &OUTPUTS);
                compression = compression.max(-y[1]);
                rate = rate.max(((y[1] - prev) * FS).abs());
                prev = y[1];
                y
            })
            .collect();
        (out, compression, rate)
    };
    let ((coarse, compression, rate), (fine, _, _)) = (run(32), run(512));
    assert!(
        compression > 0.05 && rate > 0.25,
        "the run should reach the bump stop and the knee: compression {compression}, rate {rate}"
    );
    for (o, name) in ["body_acc", "travel", "body_disp", "wheel_disp", "wheel_acc"].iter().enumerate() {
        let rms = |v: &mut dyn Iterator<Item = f64>| {
            let (s, n) = v.fold((0.0, 0usize), |(s, n), a| (s + a * a, n + 1));
            (s / n as f64).sqrt()
        };
        let diff = rms(&mut coarse.iter().zip(&fine).map(|(a, b)| a[o] - b[o]));
        let scale = rms(&mut fine.iter().map(|b| b[o]));
        println!("{name}: relative rms integration error, 32 substeps vs 512: {:.2e}", diff / scale);
        assert!(diff / scale < 5e-5, "{name}: integration error {:e}", diff / scale);
    }
}

#[test]
fn constant_road_offset_settles_body_and_wheel_on_the_offset() {
    common::a_road_step_hits_the_bump_stop_and_settles_on_the_offset(instance());
}

#[test]
fn body_acceleration_is_the_suspension_force_over_the_body_mass() {
    common::the_wheel_acceleration_feeds_the_road_through_and_the_body_acceleration_does_not(instance(), |i| {
        0.03 * (0.4 * i as f64).sin()
    });
}

#[test]
fn damper_is_asymmetric_and_bump_stop_progressive() {
    let p = <quarter_car::QuarterCar as fmu_export::Plant>::new().parameters();
    // Piecewise-linear reference: slope c_rebound / c_bump, knee_ratio times it beyond v_knee.
    let sharp = |v: f64| {
        let c = if v >= 0.0 { 2000.0 } else { 1000.0 };
        let s = v.abs();
        c * if s <= 0.25 { s } else { 0.25 + 0.35 * (s - 0.25) }.copysign(v)
    };
    // Away from the rounded corners (|v| and ||v| − v_knee| at least 6 v_smooth) the smooth law
    // is the piecewise-linear one: rebound harder than bump, blow-off beyond 0.25 m/s.
    for v in [0.12, -0.12, 0.5, -0.5, 1.25, -1.25, 3.0] {
        let rel = (p.damper_force(v) / sharp(v) - 1.0).abs();
        assert!(rel < 1e-3, "damper at {v} m/s: {} N, piecewise-linear {} N", p.damper_force(v), sharp(v));
    }
    assert!((p.damper_force(0.12) / -p.damper_force(-0.12) - 2.0).abs() < 2e-3);
    // It is smooth and monotone through zero and the knee.
    let mut prev = p.damper_force(-1.0);
    for i in 1..=2000 {
        let f = p.damper_force(-1.0 + i as f64 * 1e-3);
        assert!(f > prev, "damper force must increase with speed");
        prev = f;
    }
    // Symmetric without a reachable knee: exactly linear.
    let linear = quarter_car::Parameters { c_bump: 1500.0, c_rebound: 1500.0, v_knee: 1e9, ..p };
    for v in [-2.0, -0.01, 0.0, 1e-6, 0.3, 5.0] {
        assert!((linear.damper_force(v) - 1500.0 * v).abs() <= 1e-12 * v.abs());
    }
    // The bump stop is silent in rebound and before the gap, then cubic.
    assert_eq!(p.bump_stop_force(-0.2), 0.0);
    assert_eq!(p.bump_stop_force(0.05), 0.0);
    assert!((p.bump_stop_force(0.07) - 2.0e8 * 0.02f64.powi(3)).abs() < 1e-6);
}

#[test]
fn invalid_parameters_are_refused_at_initialisation() {
    for (vr, value) in [(0, 0.0), (1, -40.0), (5, -1.0), (6, 0.0), (8, -0.01)] {
        let mut fmu = instance();
        assert_eq!(fmu.try_init(&[(vr, value)]), fmi::FMI2_ERROR, "parameter {vr} = {value}");
    }
    let mut fmu = instance();
    assert_eq!(fmu.set_integer(10, 0), fmi::FMI2_OK);
    assert_eq!(fmu.try_init(&[]), fmi::FMI2_ERROR, "substeps = 0");
}

#[test]
fn snapshot_restore_reproduces_the_run_bit_for_bit() {
    let x = |i: usize| [0.05 * (0.7 * i as f64).sin() + 0.03 * (0.13 * i as f64).cos()];
    let mut fmu = instance();
    fmu.init(&[]);
    for i in 0..300 {
        fmu.sample(&x(i), &x(i + 1), &OUTPUTS);
    }
    let mut state: fmi::Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(unsafe { fmi::fmi2GetFMUstate(fmu.c, &mut state) }, fmi::FMI2_OK);
    let t_snap = fmu.t;
    let bits = |r: &[Vec<f64>]| r.iter().flatten().map(|v| v.to_bits()).collect::<Vec<_>>();
    let first: Vec<Vec<f64>> = (300..600).map(|i| fmu.sample(&x(i), &x(i + 1), &OUTPUTS)).collect();
    assert_eq!(unsafe { fmi::fmi2SetFMUstate(fmu.c, state) }, fmi::FMI2_OK);
    fmu.t = t_snap;
    let again: Vec<Vec<f64>> = (300..600).map(|i| fmu.sample(&x(i), &x(i + 1), &OUTPUTS)).collect();
    assert_eq!(bits(&first), bits(&again));
    assert_eq!(unsafe { fmi::fmi2FreeFMUstate(fmu.c, &mut state) }, fmi::FMI2_OK);
}
