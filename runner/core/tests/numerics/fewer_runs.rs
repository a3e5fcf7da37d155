//! Fewer rig runs: the gain per band, level continuation, the band-limited update and the hybrid
//! method, each against what it must do by construction (the populations are in the README's
//! "Fewer runs" table, from `scripts/campaigns/fewer_runs*.yaml`).

use crate::iterate_support;
use iterate_support::*;
use nalgebra::DMatrix;
use num_complex::Complex64;
use runner_core::circulant_block::{BlockCirculant, PseudoInverse};
use runner_core::ident::*;
use runner_core::ident::{Coupling, ResponseNonlinearity, fit_points};
use runner_core::iterate::*;
use runner_core::signal::MeasurementNoise;

fn config(policy: GainPolicy) -> IterationConfig {
    let mut cfg = IterationConfig::new(band(), PERIODIC);
    cfg.tolerance = 0.0;
    cfg.gain_policy = policy;
    cfg
}

fn ratios(out: &IterationOutcome) -> Vec<f64> {
    out.runs.windows(2).map(|w| w[1].error / w[0].error).collect()
}

/// The conventional strategy of the linear rig's exact FRF scaled by `model_gain` (1.25: the
/// model thinks the rig 25% livelier than it is, so every step is 0.8 of the Newton step).
fn scaled_conventional(model_gain: f64) -> Conventional {
    let bins: Vec<DMatrix<Complex64>> =
        analytic_bins(N).iter().map(|&h| DMatrix::from_element(1, 1, h * model_gain)).collect();
    Conventional::new(&bins, N, PseudoInverse::default()).unwrap()
}

#[test]
fn the_gain_per_band_rises_to_the_newton_step_where_the_model_holds() {
    // A linear rig and a model whose gain is off by 1.25 in every band: with λ fixed the error
    // contracts by 1 − 0.8λ = 0.6 per run. The gain per band sees run 2 contract by 0.6 ≤
    // 1 − λ/2 = 0.75, doubles every band's gain to 1, and from then on contracts by 1 − 0.8 = 0.2.
    let mut sys = rig(0.0);
    let yd = vec![target(&mut sys, PERIODIC, 1)];
    let fixed = iterate(&mut sys, &yd, &mut scaled_conventional(1.25), &config(GainPolicy::Fixed)).unwrap();
    let adaptive = GainPolicy::PerBand { bands: 6, min_gain: 0.5 / 16.0, max_gain: 1.0 };
    let banded = iterate(&mut sys, &yd, &mut scaled_conventional(1.25), &config(adaptive)).unwrap();
    let (rf, rb) = (ratios(&fixed), ratios(&banded));
    println!("fixed {rf:.4?}\nper band {rb:.4?}");
    // The ratios are exact up to the rig's integration error against the analytic model:
    // measured 3e-8 (at 0.6) and 6e-8 (at 0.2) off; 1e-6 allows 16×.
    for r in &rf {
        assert!((r - 0.6).abs() < 1e-6, "fixed gain: {rf:?}");
    }
    assert!((rb[0] - 0.6).abs() < 1e-6, "run 2 is still at λ = 0.5: {rb:?}");
    for r in &rb[1..5] {
        assert!((r - 0.2).abs() < 1e-6, "from run 3 at λ = 1: {rb:?}");
    }
    assert!(banded.runs[1].band_gains.iter().all(|&g| g == 1.0), "{:?}", banded.runs[1].band_gains);
    assert!(banded.runs[0].band_gains.iter().all(|&g| g == 0.5) && banded.runs[0].band_gains.len() == 6);
}

#[test]
fn a_band_whose_error_grows_halves_its_gain_instead_of_rejecting_the_run() {
    // A model 2.5 times too dull (each step is 2.5 Newton steps): at λ = 0.5 the error changes
    // by 1 − 1.25 = −0.25 per run, which falls: doubled to λ = 1, the step overshoots to −1.5,
    // which grows: halved again. The guard is kept: growth three runs in a row would stop it.
    let mut sys = rig(0.0);
    let yd = vec![target(&mut sys, PERIODIC, 2)];
    let adaptive = GainPolicy::PerBand { bands: 3, min_gain: 0.5 / 16.0, max_gain: 1.0 };
    let out = iterate(&mut sys, &yd, &mut scaled_conventional(0.4), &config(adaptive)).unwrap();
    let r = ratios(&out);
    println!("ratios {r:.4?}, gains {:?}", out.runs.iter().map(|r| r.band_gains.clone()).collect::<Vec<_>>());
    // Measured 9.5e-8 (at 0.25) and 1.9e-7 (at 1.5) off: the rig's integration error; 1e-6 allows 5×.
    assert!((r[0] - 0.25).abs() < 1e-6 && (r[1] - 1.5).abs() < 1e-6 && (r[2] - 0.25).abs() < 1e-6, "{r:?}");
    assert_eq!(out.runs.len(), 9, "never three rises in a row: {:?}", out.stop);
    assert!(out.error_percent()[9] < out.error_percent()[1], "{:?}", out.error_percent());
}

#[test]
fn continuation_raises_the_aim_to_the_full_target_by_run_n() {
    // Exact linear model, λ = 0.5, three levels: run 1 reaches a third of the target (error
    // 2/3), run 2 half of it (x⁽¹⁾ = x*/3 + λ(2/3 − 1/3)x*), run 3 three quarters, then the error
    // halves every run as without continuation.
    let mut sys = rig(0.0);
    let yd = vec![target(&mut sys, PERIODIC, 3)];
    let mut cfg = config(GainPolicy::Fixed);
    cfg.continuation = 3;
    let out = iterate(&mut sys, &yd, &mut scaled_conventional(1.0), &cfg).unwrap();
    let e = out.error_percent();
    println!("{}", table("continuation 3", &e));
    let expected = [100.0, 200.0 / 3.0, 50.0, 25.0, 12.5, 6.25];
    // Measured at most 3.2e-6 percentage points off (the rig's integration error); 2e-5 allows 6×.
    for (run, (a, b)) in e.iter().zip(expected).enumerate() {
        assert!((a - b).abs() < 2e-5, "run {run}: {a} vs {b}");
    }
    cfg.continuation = 0;
    let err = iterate(&mut sys, &yd, &mut scaled_conventional(1.0), &cfg).unwrap_err().to_string();
    assert!(err.contains("continuation needs at least 1 level"), "{err}");
}

/// Sysid of the Duffing rig at k′ = 0.4 with q fitted to the paper's sine (5 runs averaged,
/// under `noise` low-passed to 15 Hz): C̃ the exact sampled linear inverse.
fn identified(
    noise: Option<MeasurementNoise>,
) -> (BlockCirculant, ResponseNonlinearity, Vec<f64>, Vec<f64>, IdentOptions) {
    let mut sys = rig(0.4);
    let x = identification_sine();
    let y = averaged_response(&mut sys, &x, PERIODIC, 5, noise).unwrap();
    let options = IdentOptions {
        degree: DegreeChoice::Fixed(3),
        selection: RecordSelection::Full,
        lowpass_hz: noise.map(|_| 15.0),
        sample_rate: FS,
    };
    let nl = identify_nonlinearity(&x, &y, &analytic_bins(N), &options).unwrap();
    let c_tilde = BlockCirculant::new(&one_by_one(&analytic_bins(N)), N)
        .unwrap()
        .pseudo_inverse(PseudoInverse::default())
        .unwrap()
        .operator;
    let q = ResponseNonlinearity {
        terms: vec![vec![Some(nl.polynomial)]],
        residual_rms: vec![nl.residual_rms],
        samples_used: N,
        scores: Vec::new(),
    };
    (c_tilde, q, x, y, options)
}

/// The hybrid's identification points: y, r = x − C̃y and the selection's weights.
fn ident_points(
    c_tilde: &BlockCirculant,
    x: Vec<f64>,
    y: Vec<f64>,
    options: &IdentOptions,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>, Vec<f64>) {
    let (ys, rs) = fit_points(&[x], &[y], &mut c_tilde.clone(), options, N).unwrap();
    (ys, rs, options.selection.weights(N).unwrap())
}

fn with_a3(q: &ResponseNonlinearity, a3: f64) -> ResponseNonlinearity {
    let mut q = q.clone();
    q.terms[0][0].as_mut().unwrap().coefficients[3] = a3;
    q
}

#[test]
fn the_hybrid_refit_repairs_a_wrong_nonlinearity_after_one_run() {
    // q identified with half the rig's cubic (a3 = 0.2, the rig's 0.4): sysid's x⁽⁰⁾ misses by
    // 144% and its Jacobian steps never recover (the error stays above 129%). The hybrid refits q
    // to run 1's own record (exact points at the target's amplitudes), so from run 2 its model
    // is the rig's inverse and its step the model's own drive difference: the error falls every
    // run and settles to the contraction 1 − λ = 0.5 of an exact model (± 0.1, as iterate_sysid
    // allows sysid with the right q).
    let mut sys = rig(0.4);
    let yd = vec![target(&mut sys, PERIODIC, 1)];
    let (c_tilde, q, x, y, options) = identified(None);
    let wrong = with_a3(&q, 0.2);
    let cfg = config(GainPolicy::Fixed);
    let mut sysid = SystemIdentification::new(c_tilde.clone(), wrong.clone()).unwrap();
    let plain = iterate(&mut sys, &yd, &mut sysid, &cfg).unwrap();
    let points = ident_points(&c_tilde, x, y, &options);
    let mut hybrid = Hybrid::new(c_tilde, wrong, points, options, Coupling::Diagonal, None).unwrap();
    let out = iterate(&mut sys, &yd, &mut hybrid, &cfg).unwrap();
    println!("{}\n{}", table("sysid, a3 = 0.2", &plain.error_percent()), table("hybrid", &out.error_percent()));
    let a3 = hybrid.nonlinearity().terms[0][0].as_ref().unwrap().coefficients[3];
    assert!((a3 - 0.4).abs() < 0.01, "refitted a3 = {a3}");
    let r = ratios(&out);
    assert!(r[1..].iter().all(|&r| r < 1.0), "the error falls every run from run 2: {r:?}");
    for (run, r) in r.iter().enumerate().skip(4) {
        assert!((0.4..=0.6).contains(r), "hybrid run {} / run {}: {r}", run + 2, run + 1);
    }
    assert!(out.runs[8].error < 0.01 && plain.runs[8].error > 1.0, "{} vs {}", out.runs[8].error, plain.runs[8].error);
    assert_eq!(hybrid.corrections(), 8, "one correction per run-to-run pair");
}

#[test]
fn the_band_limited_update_keeps_noise_outside_the_band_out_of_the_drive() {
    // 5% measurement noise on every response: the full-band update feeds the noise above 5 Hz
    // through q′(y)·e into the band, the band-limited one cannot. Over three targets the true
    // error at run 9 falls (the population figure, 30 targets: median 1.99% → 1.20%).
    let noise = MeasurementNoise { level: 0.05, seed: 5, reference_rms: None };
    let (c_tilde, q, _, _, _) = identified(Some(noise));
    let mut sys = rig(0.4);
    let mut full = 0.0;
    let mut limited = 0.0;
    for seed in 1..=3 {
        let yd = vec![target(&mut sys, PERIODIC, seed)];
        let mut cfg = config(GainPolicy::Fixed);
        cfg.noise = Some(noise);
        cfg.divergence_runs = 9;
        let mut s = SystemIdentification::new(c_tilde.clone(), q.clone()).unwrap();
        let a = iterate(&mut sys, &yd, &mut s, &cfg).unwrap();
        cfg.band_limited_update = true;
        let mut s = SystemIdentification::new(c_tilde.clone(), q.clone()).unwrap();
        let b = iterate(&mut sys, &yd, &mut s, &cfg).unwrap();
        let (ta, tb) = (a.true_error_percent().unwrap()[9], b.true_error_percent().unwrap()[9]);
        println!("seed {seed}: true error at run 9, full band {ta:.3}%, band-limited {tb:.3}%");
        assert!(tb < ta, "seed {seed}: {tb} vs {ta}");
        full += ta;
        limited += tb;
    }
    assert!(limited < 0.8 * full, "mean true error {} vs {}", limited / 3.0, full / 3.0);
}

#[test]
fn the_settling_tail_makes_transient_records_converge_like_periodic_ones() {
    // Transient mode: target and runs from rest. The circulant model sees the record's end wrap
    // onto its start; extended by a settling tail at 2N (the same linear inverse at 2N bins) it
    // is the plant's from-rest inverse, so the hybrid contracts by 1 − λ as sysid does in
    // periodic mode (README: transient sysid levels off near 0.4%, iterate_sysid).
    let transient = runner_core::RunMode::Transient;
    let mut sys = rig(0.4);
    let yd = vec![target(&mut sys, transient, 1)];
    let (c_tilde, q, x, y, options) = identified(None);
    let mut cfg = IterationConfig::new(band(), transient);
    cfg.tolerance = 0.0;
    cfg.divergence_runs = 9;
    let points = ident_points(&c_tilde, x, y, &options);
    let plain = Hybrid::new(c_tilde.clone(), q.clone(), points, options, Coupling::Diagonal, None).unwrap();
    let c_2n = BlockCirculant::new(&one_by_one(&analytic_bins(2 * N)), 2 * N)
        .unwrap()
        .pseudo_inverse(PseudoInverse::default())
        .unwrap()
        .operator;
    let mut tailed = plain.clone().with_settling_tail(c_2n, 640, None).unwrap();
    let without = iterate(&mut sys, &yd, &mut plain.clone(), &cfg).unwrap();
    let with = iterate(&mut sys, &yd, &mut tailed, &cfg).unwrap();
    println!(
        "{}\n{}",
        table("hybrid, circulant", &without.error_percent()),
        table("hybrid, settling tail", &with.error_percent())
    );
    let r = ratios(&with);
    for (run, r) in r.iter().enumerate() {
        assert!((0.4..=0.6).contains(r), "with the tail, run {} / run {}: {r}", run + 2, run + 1);
    }
    assert!(
        with.runs[0].error < 0.25 * without.runs[0].error,
        "x⁽⁰⁾: {} vs {}",
        with.runs[0].error,
        without.runs[0].error
    );
    assert!(
        with.runs[8].error < 1e-3 && without.runs[8].error > 1e-3,
        "{} vs {}",
        with.runs[8].error,
        without.runs[8].error
    );
    let err = plain.with_settling_tail(c_tilde, 640, None).err().unwrap().to_string();
    assert!(err.contains("at 4096 samples"), "{err}");
}
