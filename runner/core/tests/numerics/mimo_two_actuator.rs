//! MIMO on the two-actuator rig (2 drives, 2 responses): the FRF matrix against the analytic
//! one, and the three strategies' convergence tables at the cubic springs' default kp = 20.

use crate::mimo_support;
use mimo_support::*;
use runner_core::circulant_block::PseudoInverse;
use runner_core::ident::*;
use runner_core::iterate::StopReason;
use runner_core::iterate::*;

/// Linear rig (kp = 0): H1 from 10 frames of independent periodic noise on both drives equals
/// the sampled analytic matrix at every excited bin; coherence 1; the condition number shows
/// the coupling (it is neither 1 nor large).
#[test]
fn frf_matrix_of_the_linear_rig_matches_the_analytic_matrix() {
    let s = TWO_ACTUATOR;
    let mut sys = two_actuator(0.0);
    let frf = frf_matrix(&mut sys, s, 0.05);
    let (mut worst, mut worst_coh, mut cond_min, mut cond_max) = (0.0f64, 1.0f64, f64::MAX, 0.0f64);
    for l in frf.band_bins() {
        let f = frf.frequency(l);
        let h = frf.h1_at(l).expect("Sxx invertible in the band");
        let exact = sampled(two_actuator_linear, f, s.fs, 200);
        worst = worst.max((&h - &exact).norm() / exact.norm());
        for o in 0..2 {
            worst_coh = worst_coh.min(frf.multiple_coherence(o, l));
        }
        cond_min = cond_min.min(frf.condition(l));
        cond_max = cond_max.max(frf.condition(l));
    }
    println!(
        "worst relative matrix error {worst:.2e}, lowest multiple coherence {worst_coh:.9}, condition {cond_min:.2}..{cond_max:.2}"
    );
    // Noise-free periodic records: H1 is exact up to the integration error, measured 1.4e-7;
    // 1e-6 allows 7×. Coherence is 1 to rounding (measured 1 − 8.9e-16).
    assert!(worst < 1e-6, "H1 vs analytic: {worst:e}");
    assert!(worst_coh > 1.0 - 1e-12, "multiple coherence 1 − {:e}", 1.0 - worst_coh);
    assert!(cond_min > 1.05 && cond_max < 100.0, "condition {cond_min}..{cond_max}");
    assert!(frf.h1_at(0).is_none(), "DC is not excited");
    // The rational 3/4 fit of every entry extrapolates to DC within 1%; above the band it drifts
    // (measured: 6.5% at 9 Hz, 23% at 15 Hz: the hold's sinc² and aliases are not rational).
    let fit =
        frf.fit_rational(&runner_core::frf::FitConfig { num_order: 3, den_order: 4, ..Default::default() }).unwrap();
    let mut worst_fit = 0.0f64;
    for f in [0.0, 0.05, 1.0, 2.0, 3.9, 6.0] {
        let exact = sampled(two_actuator_linear, f, s.fs, 200);
        let e = (fit.eval(f) - &exact).norm() / exact.norm();
        println!("  {f} Hz: {e:.2e}");
        worst_fit = worst_fit.max(e);
    }
    println!("rational 3/4 fit, worst relative error 0–6 Hz: {worst_fit:.2e}");
    assert!(worst_fit < 0.02, "{worst_fit}");
}

#[test]
/// At drive rms 0.03 m the corner springs stiffen by up to ~50% near the 2 Hz mode (kp d² with
/// d ≈ 3 × drive there). At 0.05 m every strategy diverges (measured, not asserted).
fn three_strategies_on_the_nonlinear_rig() {
    let s = Setup { level: 0.03, ..TWO_ACTUATOR };
    let mut sys = two_actuator(20.0);
    let t = target(&mut sys, s, 1);
    let full = smoothed(&mut sys, s, s.level, 3, 4);
    let low = smoothed(&mut sys, s, 0.1 * s.level, 3, 4);
    let cfg = nine_runs(s);
    // Run 9 measured 3.6e-4 (conventional, Broyden), 2.9e-4 / 2.8e-4 (sysid diagonal / full).
    // At λ = 0.5 the error halves per run, so 1e-3 (≈3× the worst) is about one and a half runs
    // of slack: a strategy that lags by two runs fails.
    const RUN_9: f64 = 1e-3;

    let mut conv = Conventional::new(&full, s.n, PseudoInverse::default()).unwrap();
    let conv_out = iterate(&mut sys, &t, &mut conv, &cfg).unwrap();
    println!("{}", table("conventional", &conv_out.error_percent()));
    assert!(conv_out.runs[8].error < RUN_9, "conventional run 9: {}", conv_out.runs[8].error);
    let mut broyden = Broyden::new(&full, s.n, PseudoInverse::default()).unwrap();
    let broyden_out = iterate(&mut sys, &t, &mut broyden, &cfg).unwrap();
    println!("{}", table("broyden     ", &broyden_out.error_percent()));
    assert!(broyden_out.runs[8].error < RUN_9, "broyden run 9: {}", broyden_out.runs[8].error);
    for coupling in [Coupling::Diagonal, Coupling::Full] {
        let mut sysid_s = sysid(&mut sys, s, &low, coupling);
        let out = iterate(&mut sys, &t, &mut sysid_s, &cfg).unwrap();
        println!("{}", table(&format!("sysid {coupling:?}"), &out.error_percent()));
        println!("{}", table("  y_front", &out.channel_error_percent(0)));
        println!("{}", table("  y_rear ", &out.channel_error_percent(1)));
        assert_eq!(out.stop, StopReason::MaxRuns);
        assert!(out.runs[8].error < RUN_9, "{coupling:?}: run 9 error {}", out.runs[8].error);
        assert!(out.runs.windows(2).all(|w| w[1].error < w[0].error), "{coupling:?}: not monotone");
    }
}

/// On the linear rig the Jacobian is exact up to the rational fit: run 1 (x⁽⁰⁾ = C_h⁺ y^D) lands
/// within the fit error and every later run at λ = 0.5 halves the error.
#[test]
fn linear_rig_error_halves_per_run() {
    let s = TWO_ACTUATOR;
    let mut sys = two_actuator(0.0);
    let t = target(&mut sys, s, 1);
    let h = smoothed(&mut sys, s, s.level, 3, 4);
    let mut conv = Conventional::new(&h, s.n, PseudoInverse::default()).unwrap();
    let out = iterate(&mut sys, &t, &mut conv, &nine_runs(s)).unwrap();
    println!("{}", table("linear conventional", &out.error_percent()));
    assert!(out.runs[0].error < 0.01, "run 1: {}", out.runs[0].error);
    for w in out.runs.windows(2) {
        let ratio = w[1].error / w[0].error;
        assert!((ratio - 0.5).abs() < 0.02, "run {}: ratio {ratio}", w[1].run);
    }
}

/// With 5% measurement noise on both responses (relative to each target channel's rms) sysid
/// reaches the noise floor within a few runs and stays there; the noise-free error is lower.
#[test]
fn sysid_under_five_percent_noise_reaches_the_noise_floor() {
    let s = Setup { level: 0.03, ..TWO_ACTUATOR };
    let mut sys = two_actuator(20.0);
    let t = target(&mut sys, s, 1);
    let low = smoothed(&mut sys, s, 0.1 * s.level, 3, 4);
    let mut strategy = sysid(&mut sys, s, &low, Coupling::Full);
    let mut cfg = nine_runs(s);
    cfg.noise = Some(runner_core::signal::MeasurementNoise { level: 0.05, seed: 5, reference_rms: None });
    let out = iterate(&mut sys, &t, &mut strategy, &cfg).unwrap();
    println!("{}", table("sysid 5% noise, measured", &out.error_percent()));
    let true_error: Vec<f64> =
        std::iter::once(100.0).chain(out.runs.iter().map(|r| 100.0 * r.true_error.unwrap())).collect();
    println!("{}", table("sysid 5% noise, true    ", &true_error));
    let at_floor = out.runs.iter().position(|r| r.error < 1.3 * 0.05).expect("reaches the floor");
    assert!(at_floor < 5, "floor reached at run {}", at_floor + 1);
    assert!(out.runs[at_floor..].iter().all(|r| r.error < 1.3 * 0.05));
    assert!(out.runs[8].true_error.unwrap() < out.runs[8].error);
}

/// Shape mismatches are errors naming the shapes, not panics.
#[test]
fn mismatched_shapes_are_errors() {
    let s = TWO_ACTUATOR;
    let mut sys = two_actuator(0.0);
    let t = target(&mut sys, s, 1);
    let h = smoothed(&mut sys, s, s.level, 3, 4);
    let mut conv = Conventional::new(&h, s.n, PseudoInverse::default()).unwrap();
    let err = iterate(&mut sys, &t[..1], &mut conv, &nine_runs(s)).unwrap_err().to_string();
    assert!(err.contains("2 channels"), "{err}");
    let mut one = quarter_car(&["travel"]);
    let err = iterate(&mut one, &t[..1], &mut conv, &nine_runs(s)).unwrap_err().to_string();
    assert!(err.contains("2 × 2") && err.contains("1 × 1"), "{err}");
    let mut zero = t.clone();
    zero[1].iter_mut().for_each(|v| *v = 0.0);
    assert!(iterate(&mut sys, &zero, &mut conv, &nine_runs(s)).unwrap_err().to_string().contains("channel 1"));
}

/// At drive rms 0.04 m the static q(y) hurts: conventional (C_h⁺ of the full-level FRF) still
/// converges, sysid diverges. The springs stiffen with the corner *deflection* u − (z ± aθ), which
/// near the modes is not a function of the responses at the same instant, so a cubic in y fits
/// a blurred curve whose q′ misleads the Jacobian. Measured (error %, runs 0–9):
/// conventional 100 41.6 27.1 18.8 12.2 6.2 2.8 1.25 0.60 0.31; sysid 100 69.3 59.9 56.0 61.0
/// 71.7 117.7 491 (stopped, diverged); the direct inverse estimate G = Sxy Syy⁺ 0.235 at run 9.
/// At 0.05 m all of them diverge at λ = 0.5 (conventional at λ = 0.2 hovers near 50%).
#[test]
fn static_response_nonlinearity_fails_where_conventional_still_converges() {
    let s = Setup { level: 0.04, ..TWO_ACTUATOR };
    let mut sys = two_actuator(20.0);
    let t = target(&mut sys, s, 1);
    let full = smoothed(&mut sys, s, s.level, 3, 4);
    let low = smoothed(&mut sys, s, 0.1 * s.level, 3, 4);
    let cfg = nine_runs(s);
    let mut conv = Conventional::new(&full, s.n, PseudoInverse::default()).unwrap();
    let conv_out = iterate(&mut sys, &t, &mut conv, &cfg).unwrap();
    println!("{}", table("0.04 conventional", &conv_out.error_percent()));
    let mut strategy = sysid(&mut sys, s, &low, Coupling::Full);
    let sysid_out = iterate(&mut sys, &t, &mut strategy, &cfg).unwrap();
    println!("{}", table("0.04 sysid       ", &sysid_out.error_percent()));
    let g = frf_matrix(&mut sys, s, s.level).inverse_estimate_bins(1e-6);
    let mut direct = Conventional::from_inverse_bins(&g, s.n).unwrap();
    let direct_out = iterate(&mut sys, &t, &mut direct, &cfg).unwrap();
    println!("{}", table("0.04 inverse x on y", &direct_out.error_percent()));
    assert!(conv_out.runs[8].error < 0.01 && direct_out.runs[8].error < 0.01);
    assert!(sysid_out.runs.last().unwrap().error > 0.3, "measured: sysid diverges at 0.04 m");
}
