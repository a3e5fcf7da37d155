//! The MIMO identification options through `MimoSetup`: a sine identification on the
//! two-actuator rig recovers each corner spring's cubic coefficient from the third harmonic the
//! springs put into the drive, and the linear rig shows none.
//!
//! Physics (fmu/two_actuator): the corner forces F_i = k_i d_i (1 + kp_i d_i²) + c_i d_i' act on
//! the deflections d = u − B q (q = [z, θ], B = [[1, a], [1, −b]]), and M q'' = Bᵀ F. The linear
//! inverse C̃ of the measured responses y = T q gives the drive u_lin = d_lin + B q, where d_lin
//! solves the linear spring law for the forces F = B⁻ᵀ M T⁻¹ y''. So x − C̃y = d − d_lin =: δ, to
//! first order in kp the solution of k δ + c δ' = −k kp d_lin³. For a sine of frequency ω on both
//! drives, d_lin,i = Re(D_i e^{iωt}) and the third harmonic of δ_i is
//! −k_i kp_i D_i³ / 4 / (k_i + 3iω c_i). A cubic q fitted to x − C̃y on this record holds
//! exactly its DC, ω, 2ω and 3ω parts, so the 3ω part of q_i(y) must match.

use std::f64::consts::PI;

use nalgebra::{Matrix2, Vector2};
use num_complex::Complex64;
use runner_core::System;
use runner_core::circulant_block::PseudoInverse;
use runner_core::ident::RecordSelection;
use runner_core::ident::SysidStructure;
use runner_core::signal::Band;
use runner_core::system::RunMode;
use runner_native::NativeSystem;
use runner_study::study::{IdentExcitation, Method, StudySetup, build_strategy, ident_drive};

const FS: f64 = 64.0;
const N: usize = 2048;
const BAND: Band = Band { lo: 0.1, hi: 6.0 };
const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };
const SINE: IdentExcitation = IdentExcitation::Sine { amplitude: 0.03 * std::f64::consts::SQRT_2, frequency_hz: 1.4 };

/// The rig's default geometry and linear parameters (fmu/two_actuator/src/lib.rs).
const M: f64 = 500.0;
const J: f64 = 300.0;
const A: f64 = 1.2;
const B: f64 = 1.5;
const K: [f64; 2] = [40_000.0, 50_000.0];
const C: [f64; 2] = [1000.0, 1200.0];
const P_FRONT: f64 = 1.6;
const P_REAR: f64 = 1.9;

fn rig(kp_front: f64, kp_rear: f64) -> NativeSystem<two_actuator::TwoActuator> {
    NativeSystem::new(
        FS,
        &[("kp_front", kp_front), ("kp_rear", kp_rear)],
        &["drive_front", "drive_rear"],
        &["y_front", "y_rear"],
    )
    .unwrap()
}

fn setup(ident: IdentExcitation) -> StudySetup {
    StudySetup {
        method: Method::Sysid,
        band: BAND,
        mode: PERIODIC,
        frf_rms: 0.003,
        frf_frames: 10,
        frf_frame_len: None,
        frf_file: None,
        frf_seed: 1000,
        fit_orders: (3, 4),
        noise: None,
        ident,
        ident_repeats: 1,
        ident_frame_len: None,
        settling_tail: false,
        selection: RecordSelection::Full,
        degree: runner_core::ident::DegreeChoice::Fixed(3),
        pseudo_inverse: PseudoInverse::default(),
        structure: SysidStructure::default(),
        hold: None,
    }
}

/// Complex amplitude of the component at `f` Hz: x(t) ≈ Re(X e^{2πift}).
fn harmonic(x: &[f64], f: f64) -> Complex64 {
    let sum: Complex64 =
        x.iter().enumerate().map(|(i, &v)| v * Complex64::from_polar(1.0, -2.0 * PI * f * i as f64 / FS)).sum();
    sum * (2.0 / x.len() as f64)
}

/// The third harmonic of x − C̃y per drive channel predicted from the measured responses `y`
/// at the sine's frequency `f`, for cubic coefficients `kp`.
fn predicted_third_harmonic(y: &[Vec<f64>], f: f64, kp: [f64; 2]) -> [Complex64; 2] {
    let w = 2.0 * PI * f;
    let y_amp = Vector2::new(harmonic(&y[0], f), harmonic(&y[1], f));
    let t = Matrix2::new(1.0, P_FRONT, 1.0, -P_REAR).map(Complex64::from);
    let bt = Matrix2::new(1.0, 1.0, A, -B).map(Complex64::from);
    let m = Matrix2::new(M, 0.0, 0.0, J).map(Complex64::from);
    let q_acc = t.try_inverse().unwrap() * y_amp * Complex64::from(-w * w);
    let forces = bt.try_inverse().unwrap() * m * q_acc;
    [0, 1].map(|i| {
        let d = forces[i] / Complex64::new(K[i], w * C[i]);
        -K[i] * kp[i] * d * d * d / 4.0 / Complex64::new(K[i], 3.0 * w * C[i])
    })
}

/// Front and rear springs of different hardness (20 and 10 1/m²): the third harmonic of the
/// identified q_i(y) on the identification record matches the prediction for each corner, and
/// the kp it implies is within 5% of the rig's. Measured: relative difference 0.027 and 0.029,
/// kp 19.65 and 9.78 (the rest is second order in kp d² and the hold at 3ω).
#[test]
fn sine_identification_recovers_each_corner_springs_cubic_coefficient() {
    let kp = [20.0, 10.0];
    let mut sys = rig(kp[0], kp[1]);
    let built = build_strategy(&mut sys, N, &setup(SINE)).unwrap();
    let id = built.identification.expect("sysid identifies");
    let f = id.frequency_hz.expect("a sine reports its frequency");
    assert_eq!(f, 45.0 / 32.0, "1.4 Hz moved to whole periods in 2048 samples at 64 Hz");
    let (x, _) = ident_drive(SINE, 2, N, FS, BAND).unwrap();
    let y = sys.run(&x, PERIODIC).unwrap();
    let q = id.nonlinearity.as_ref().expect("static polynomials").eval(&y);
    let predicted = predicted_third_harmonic(&y, f, kp);
    for i in 0..2 {
        let got = harmonic(&q[i], 3.0 * f);
        let relative = (got - predicted[i]).norm() / predicted[i].norm();
        let kp_estimate = kp[i] * (got * predicted[i].conj()).re / predicted[i].norm_sqr();
        println!(
            "drive {i}: 3ω of q_i(y) {got:.4e}, predicted {:.4e}, relative difference {relative:.4}, kp {} -> {kp_estimate:.3}",
            predicted[i], kp[i]
        );
        assert!(relative < 0.05, "drive {i}: relative difference {relative}");
        assert!((kp_estimate - kp[i]).abs() < 0.05 * kp[i], "drive {i}: kp estimate {kp_estimate}");
    }
}

/// On the linear rig (kp = 0) the same identification finds no third harmonic: below 10⁻⁶ of
/// what the kp = 20 rig shows (measured: 1.6e-18 and 2.4e-18 against 1.2e-4 and 1.8e-5).
#[test]
fn sine_identification_on_the_linear_rig_finds_no_cubic() {
    let third = |kp: f64| -> [f64; 2] {
        let mut sys = rig(kp, kp);
        let built = build_strategy(&mut sys, N, &setup(SINE)).unwrap();
        let id = built.identification.unwrap();
        let f = id.frequency_hz.unwrap();
        let (x, _) = ident_drive(SINE, 2, N, FS, BAND).unwrap();
        let y = sys.run(&x, PERIODIC).unwrap();
        let q = id.nonlinearity.as_ref().expect("static polynomials").eval(&y);
        [0, 1].map(|i| harmonic(&q[i], 3.0 * f).norm())
    };
    let (linear, hard) = (third(0.0), third(20.0));
    println!("3ω of q_i(y): linear rig {linear:?}, kp = 20 {hard:?}");
    for i in 0..2 {
        assert!(linear[i] < 1e-6 * hard[i], "drive {i}: {} against {}", linear[i], hard[i]);
    }
}

/// The identification drive: a sine puts the same frequency on both channels in quadrature; the
/// random default gives channel c the noise of seed + c, as before.
#[test]
fn identification_drives() {
    let (x, f) = ident_drive(SINE, 2, N, FS, BAND).unwrap();
    let f = f.unwrap();
    let (a, b) = (harmonic(&x[0], f), harmonic(&x[1], f));
    assert!((a.norm() - 0.03 * 2f64.sqrt()).abs() < 1e-12 && (b.norm() - a.norm()).abs() < 1e-12);
    let phase = (b / a).arg().to_degrees();
    assert!((phase - 90.0).abs() < 1e-9, "rear leads front by {phase}°");
    let (r, none) = ident_drive(IdentExcitation::Random { rms: 0.03, seed: 99 }, 2, N, FS, BAND).unwrap();
    assert!(none.is_none());
    let mut generator =
        runner_core::signal::PeriodicNoise::new(N, FS, &runner_core::signal::RandomSpec::white(0.1, 6.0, 0.03))
            .unwrap();
    for (c, channel) in r.iter().enumerate() {
        assert_eq!(channel, &generator.generate(&mut runner_core::signal::signal_rng(99 + c as u64)));
    }
}
