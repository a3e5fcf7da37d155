//! System-identification iteration at k′ = 0.4, λ = 0.5 (paper Tables 2 and 4).

use crate::iterate_support;
use iterate_support::*;
use runner_core::RunMode;
use runner_core::ident::*;
use runner_core::iterate::*;
use runner_core::signal::{MeasurementNoise, rms};

/// C̃ from the sampled linear FRF (the low-amplitude FRF of the paper is indistinguishable from it,
/// Fig. 2) and q fitted to the averaged response of 5 runs.
fn sysid(
    x: &[f64],
    mode: RunMode,
    selection: RecordSelection,
    noise: Option<MeasurementNoise>,
) -> SystemIdentification<PerChannel<Polynomial>> {
    sysid_with(&analytic_bins(N), x, mode, selection, noise)
}

fn sysid_with(
    c_tilde: &[num_complex::Complex64],
    x: &[f64],
    mode: RunMode,
    selection: RecordSelection,
    noise: Option<MeasurementNoise>,
) -> SystemIdentification<PerChannel<Polynomial>> {
    let mut sys = rig(0.4);
    let y = averaged_response(&mut sys, x, mode, 5, noise).unwrap();
    let options =
        IdentOptions { degree: DegreeChoice::Fixed(3), selection, lowpass_hz: noise.map(|_| 15.0), sample_rate: FS };
    let nl = identify_nonlinearity(x, &y, c_tilde, &options).unwrap();
    let a: Vec<String> = nl.polynomial.coefficients.iter().map(|v| format!("{v:.4}")).collect();
    println!("  identified q: [{}]", a.join(", "));
    SystemIdentification::single_channel(c_tilde, nl.polynomial, N).unwrap()
}

/// Sysid's model is the rig's inverse to first order, so each run multiplies the error by 1 − λ
/// (0.5 at the paper's λ) plus or minus the model's residual error. This allows 0.4–0.6 per run
/// (a model error of a fifth of the step): every run, and run 9 against run 1.
fn assert_contracts(label: &str, out: &IterationOutcome) {
    const CONTRACTION: f64 = 0.6;
    let ratios: Vec<f64> = out.runs.windows(2).map(|w| w[1].error / w[0].error).collect();
    println!("  {label}: run-to-run ratios {ratios:.3?}");
    for (run, ratio) in ratios.iter().enumerate() {
        assert!((0.4..=CONTRACTION).contains(ratio), "{label}: run {} / run {} = {ratio}", run + 2, run + 1);
    }
    let bound = out.runs[0].error * CONTRACTION.powi(8);
    assert!(out.runs[8].error <= bound, "{label}: run 9 {} above run 1 × 0.6⁸ = {bound}", out.runs[8].error);
}

fn nine_runs(mode: RunMode) -> IterationConfig {
    let mut cfg = IterationConfig::new(band(), mode);
    cfg.tolerance = 0.0; // report all 9 runs, as the paper's tables do
    cfg
}

#[test]
fn periodic_mode_contracts_by_one_minus_gain_per_run() {
    let random = band_noise(1.0, 99);
    let sine = identification_sine();
    let cases = [
        ("random", &random, RecordSelection::Full),
        ("(a) sine, full record", &sine, RecordSelection::Full),
        ("(b) sine, reduced record", &sine, RecordSelection::Trim { fraction: 0.1 }),
    ];
    for (label, x, selection) in cases {
        let mut sys = rig(0.4);
        let t = target(&mut sys, PERIODIC, 1);
        let mut s = sysid(x, PERIODIC, selection, None);
        let out = iterate(&mut sys, std::slice::from_ref(&t), &mut s, &nine_runs(PERIODIC)).unwrap();
        println!("{}", table(&format!("sysid periodic {label}"), &out.error_percent()));
        assert_eq!(out.runs.len(), 9);
        assert_contracts(label, &out);
    }
}

#[test]
fn transient_mode_measured() {
    let mut sys = rig(0.4);
    let t = target(&mut sys, RunMode::Transient, 1);
    let mut s = sysid(&identification_sine(), RunMode::Transient, RecordSelection::Trim { fraction: 0.1 }, None);
    let out = iterate(&mut sys, std::slice::from_ref(&t), &mut s, &nine_runs(RunMode::Transient)).unwrap();
    println!("{}", table("sysid transient (b) sine, reduced record", &out.error_percent()));
    // From rest the record is not periodic, so the circulant model is wrong near the start and
    // the iteration levels off instead of converging on (DESIGN.md note 4).
    assert!(out.runs[8].error < 0.03, "run 9 error {}", out.runs[8].error);
    assert!(out.runs[8].error > 0.002, "transient mode unexpectedly as good as periodic");
    assert!(out.runs[8].error < 0.1 * out.runs[0].error);
    assert_eq!(out.stop, StopReason::MaxRuns);
}

#[test]
fn five_percent_noise_reaches_the_noise_floor_and_stays_there() {
    let mut sys = rig(0.4);
    let t = target(&mut sys, PERIODIC, 1);
    let noise = MeasurementNoise { level: 0.05, seed: 5, reference_rms: Some(rms(&t)) };
    let random = band_noise(1.0, 99);
    let sine = identification_sine();
    for (label, x) in [("random", &random), ("(a) sine, full record", &sine)] {
        let mut s = sysid(x, PERIODIC, RecordSelection::Full, Some(noise));
        let mut cfg = nine_runs(PERIODIC);
        cfg.noise = Some(noise);
        cfg.max_runs = 12;
        let out = iterate(&mut sys, std::slice::from_ref(&t), &mut s, &cfg).unwrap();
        println!("{}", table(&format!("sysid 5% noise {label}, measured"), &out.error_percent()));
        println!("{}", table(&format!("sysid 5% noise {label}, true    "), &out.true_error_percent().unwrap()));
        let first_at_floor = out.runs.iter().position(|r| r.error <= 1.3 * 0.05).map(|i| i + 1);
        assert!(first_at_floor.is_some_and(|r| r <= 5), "{label}: floor reached at run {first_at_floor:?}");
        let after = &out.runs[first_at_floor.unwrap() - 1..];
        assert!(after.iter().all(|r| r.error <= 1.3 * 0.05), "{label}: left the noise floor");
        assert_eq!(out.stop, StopReason::MaxRuns, "{label}");
        // The drive itself is better than the noise lets the measurement show.
        let last = out.runs.last().unwrap();
        assert!(last.true_error.unwrap() < last.error);
    }
}

/// The paper's whole procedure: C̃ from the smoothed FRF of 10 frames at rms 0.1 on the k′ = 0.4
/// rig (with the same absolute noise, so 5% at full level is about 30% there), q from the random
/// excitation averaged over 5 runs, then 9 runs at λ = 0.5.
#[test]
fn paper_pipeline_with_measured_low_amplitude_frf() {
    let mut sys = rig(0.4);
    let t = target(&mut sys, PERIODIC, 1);
    let x = band_noise(1.0, 99);
    for level in [0.0, 0.05] {
        let noise = (level > 0.0).then(|| MeasurementNoise { level, seed: 5, reference_rms: Some(rms(&t)) });
        let c_tilde = smoothed_frf(&mut sys, 0.1, noise);
        let mut s = sysid_with(&c_tilde, &x, PERIODIC, RecordSelection::Full, noise);
        let mut cfg = nine_runs(PERIODIC);
        cfg.noise = noise;
        let out = iterate(&mut sys, std::slice::from_ref(&t), &mut s, &cfg).unwrap();
        println!("{}", table(&format!("sysid, measured C̃, noise {level}, measured"), &out.error_percent()));
        if let Some(true_error) = out.true_error_percent() {
            println!("{}", table(&format!("sysid, measured C̃, noise {level}, true    "), &true_error));
            assert!(out.runs[4].error <= 1.3 * level, "run 5: {}", out.runs[4].error);
            assert!(out.runs[4..].iter().all(|r| r.error <= 1.3 * level));
        } else {
            assert_contracts("measured C̃, no noise", &out);
        }
    }
}

/// With the hold modelled (q fitted to S·x − Cy, iteration model x = S⁻¹(Cy + q(y)), C the
/// continuous-time linear part), the sysid model of the Duffing rig is exact up to the fit: run 1
/// is already within 1e-5 with the analytic C, and the rational fit of the rms-0.1 FRF gains too.
#[test]
fn hold_aware_sysid() {
    use runner_core::AppliedHold;
    let sine = identification_sine();
    let measured = smoothed_frf(&mut rig(0.4), 0.1, None);
    let mut sys = rig(0.4);
    let t = target(&mut sys, PERIODIC, 1);
    let y = averaged_response(&mut sys, &sine, PERIODIC, 5, None).unwrap();
    let held = held_drive(&sine, AppliedHold::FirstOrder, FS).unwrap();
    let selection = RecordSelection::Trim { fraction: 0.1 };
    let options = IdentOptions { degree: DegreeChoice::Fixed(3), selection, lowpass_hz: None, sample_rate: FS };
    let mut run9 = Vec::new();
    for (label, c, hold) in [
        ("sampled analytic C̃, no hold", analytic_bins(N), false),
        ("continuous analytic C, hold", continuous_bins(N), true),
        ("rational fit, no hold", measured.clone(), false),
        ("rational fit, hold", measured.clone(), true),
    ] {
        let x = if hold { &held } else { &sine };
        let q = identify_nonlinearity(x, &y, &c, &options).unwrap().polynomial;
        let mut s = SystemIdentification::single_channel(&c, q, N).unwrap();
        if hold {
            s = s.with_hold(AppliedHold::FirstOrder, FS).unwrap();
        }
        let out = iterate(&mut sys, std::slice::from_ref(&t), &mut s, &nine_runs(PERIODIC)).unwrap();
        println!("{}", table(&format!("sysid periodic (b) sine, {label}"), &out.error_percent()));
        run9.push((out.runs[0].error, out.runs[8].error));
    }
    assert!(run9[1].0 < 1e-5 && run9[1].1 < 1e-7, "exact model: {:?}", run9[1]);
    assert!(run9[1].0 < 0.01 * run9[0].0);
    // The rational fit: better at run 1 and run 9 with the hold than without.
    assert!(run9[3].0 < 0.8 * run9[2].0 && run9[3].1 < run9[2].1, "{:?} vs {:?}", run9[3], run9[2]);
}
