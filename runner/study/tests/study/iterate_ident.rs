//! Nonlinearity identification at k′ = 0.4 (paper Tables 1 and 3).

use crate::iterate_support;
use iterate_support::*;
use runner_core::RunMode;
use runner_core::System;
use runner_core::ident::*;
use runner_core::signal::{MeasurementNoise, rms};

fn identify(
    kp: f64,
    x: &[f64],
    mode: RunMode,
    selection: RecordSelection,
    noise: Option<MeasurementNoise>,
    lowpass_hz: Option<f64>,
    degree: DegreeChoice,
) -> Nonlinearity {
    let mut sys = rig(kp);
    let y = averaged_response(&mut sys, x, mode, 5, noise).unwrap();
    let options = IdentOptions { degree, selection, lowpass_hz, sample_rate: FS };
    identify_nonlinearity(x, &y, &analytic_bins(N), &options).unwrap()
}

fn noise_5_percent() -> MeasurementNoise {
    let t = target(&mut rig(0.4), PERIODIC, 1);
    MeasurementNoise { level: 0.05, seed: 5, reference_rms: Some(rms(&t)) }
}

fn report(label: &str, nl: &Nonlinearity) {
    let a = &nl.polynomial.coefficients;
    let cells: Vec<String> = a.iter().map(|v| format!("{v:.4}")).collect();
    println!("{label}: a = [{}], residual rms {:.2e}, {} samples", cells.join(", "), nl.residual_rms, nl.samples_used);
}

#[test]
fn x_minus_c_tilde_y_vanishes_on_the_linear_rig() {
    // Drive and response samples are aligned (DESIGN.md note 1): no loop, no offset.
    let x = band_noise(1.0, 99);
    let y = rig(0.0).run(std::slice::from_ref(&x), PERIODIC).unwrap().swap_remove(0);
    let (_, r) = linear_inverse_residual(&x, &y, &analytic_bins(N), None, FS).unwrap();
    let worst = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(worst < 1e-4, "max |x - C̃y| = {worst}");
}

#[test]
fn identified_cubic_without_noise_matches_k_prime() {
    let sine = identification_sine();
    let random = band_noise(1.0, 99);
    let cases = [
        ("sine, periodic, full record", &sine, PERIODIC, RecordSelection::Full),
        ("sine, periodic, reduced record", &sine, PERIODIC, RecordSelection::Trim { fraction: 0.1 }),
        ("sine, periodic, Tukey window", &sine, PERIODIC, RecordSelection::Window { taper: 0.1 }),
        ("sine, transient, reduced record", &sine, RunMode::Transient, RecordSelection::Trim { fraction: 0.1 }),
        ("random, periodic, full record", &random, PERIODIC, RecordSelection::Full),
        ("random, transient, reduced record", &random, RunMode::Transient, RecordSelection::Trim { fraction: 0.1 }),
    ];
    for (label, x, mode, selection) in cases {
        let nl = identify(0.4, x, mode, selection, None, None, DegreeChoice::Fixed(3));
        report(label, &nl);
        let a = &nl.polynomial.coefficients;
        assert!((a[3] - 0.4).abs() < 0.03 * 0.4, "{label}: a3 = {}", a[3]);
        assert!(a[0].abs() < 0.005 && a[2].abs() < 0.005, "{label}: a0 = {}, a2 = {}", a[0], a[2]);
        assert!(a[1].abs() < 0.05, "{label}: a1 = {}", a[1]);
    }
    // A sine record from rest, full record: the start-up transient ruins the fit (paper Fig. 6
    // outliers, much worse here because nothing is periodic) — which is why trimming exists.
    let nl = identify(0.4, &sine, RunMode::Transient, RecordSelection::Full, None, None, DegreeChoice::Fixed(3));
    report("sine, transient, full record", &nl);
    assert!((nl.polynomial.coefficients[3] - 0.4).abs() > 0.05);
}

#[test]
fn low_pass_is_needed_under_five_percent_noise() {
    let noise = noise_5_percent();
    for (label, x) in [("sine", identification_sine()), ("random", band_noise(1.0, 99))] {
        let raw = identify(0.4, &x, PERIODIC, RecordSelection::Full, Some(noise), None, DegreeChoice::Fixed(3));
        report(&format!("{label}, 5% noise, no low-pass"), &raw);
        let lp = identify(0.4, &x, PERIODIC, RecordSelection::Full, Some(noise), Some(15.0), DegreeChoice::Fixed(3));
        report(&format!("{label}, 5% noise, low-pass 15 Hz"), &lp);
        let a = &lp.polynomial.coefficients;
        assert!((a[3] - 0.4).abs() < 0.05 * 0.4, "{label}: a3 = {}", a[3]);
        assert!(a[0].abs() < 0.01 && a[2].abs() < 0.01, "{label}: a0 = {}, a2 = {}", a[0], a[2]);
        // Without the low-pass, C̃'s ω² gain turns the noise into a far worse fit (DESIGN.md note 3).
        let raw_err = (raw.polynomial.coefficients[3] - 0.4).abs() + raw.polynomial.coefficients[1].abs();
        let lp_err = (a[3] - 0.4).abs() + a[1].abs();
        assert!(raw_err > 3.0 * lp_err, "raw {raw_err} vs low-passed {lp_err}");
    }
}

#[test]
fn bic_degree_choice() {
    let noise = noise_5_percent();
    let x = band_noise(1.0, 99);
    let nl = identify(0.4, &x, PERIODIC, RecordSelection::Full, Some(noise), Some(15.0), DegreeChoice::Bic { max: 7 });
    report("random, 5% noise, low-pass, BIC up to 7", &nl);
    for s in &nl.scores {
        println!("  degree {}: BIC {:.1}", s.degree, s.bic);
    }
    // The rig's restoring force is exactly cubic (k′y³): degrees 1 and 2 cannot represent it, and
    // each degree above 3 gains about one noise variance against a penalty of ln n ≈ 7.6
    // (tests/bic_degree.rs), so BIC must choose 3.
    assert_eq!(nl.scores.len(), 7);
    assert_eq!(nl.polynomial.degree(), 3, "{:?}", nl.scores);
}

/// The hold biases eq. 18: the plant receives the held drive, whose baseband is S·x (S = sinc²
/// for the first-order hold), so the exact relation is S·x − C y = k′y³ with C the continuous-time
/// linear part. With C̃ from the sampled FRF (H·S) and the bare x, as above, the residual is
/// S⁻¹k′y³: a3 and a1 come out biased.
#[test]
fn hold_correction_removes_the_identification_bias() {
    use runner_core::AppliedHold;
    let opts =
        |selection| IdentOptions { degree: DegreeChoice::Fixed(3), selection, lowpass_hz: None, sample_rate: FS };
    let measured = smoothed_frf(&mut rig(0.4), 0.1, None);
    let cases = [
        ("sine, full record", identification_sine(), RecordSelection::Full),
        ("sine, reduced record", identification_sine(), RecordSelection::Trim { fraction: 0.1 }),
        ("random, full record", band_noise(1.0, 99), RecordSelection::Full),
    ];
    for (label, x, selection) in cases {
        let y = averaged_response(&mut rig(0.4), &x, PERIODIC, 5, None).unwrap();
        let held = held_drive(&x, AppliedHold::FirstOrder, FS).unwrap();
        let before = identify_nonlinearity(&x, &y, &analytic_bins(N), &opts(selection)).unwrap();
        let after = identify_nonlinearity(&held, &y, &continuous_bins(N), &opts(selection)).unwrap();
        report(&format!("{label}, sampled C̃, x"), &before);
        report(&format!("{label}, continuous C, S·x"), &after);
        let (b, a) = (&before.polynomial.coefficients, &after.polynomial.coefficients);
        assert!((a[3] - 0.4).abs() < 1e-4 && a[1].abs() < 1e-4, "{label}: a = {a:?}");
        assert!(a[0].abs() < 1e-4 && a[2].abs() < 1e-4, "{label}: a = {a:?}");
        assert!((a[3] - 0.4).abs() < 0.05 * (b[3] - 0.4).abs() && a[1].abs() < 0.05 * b[1].abs(), "{label}");
        // The paper study's C̃ is the rational 1/2 fit of the rms-0.1 FRF: a continuous-time model
        // (its orders cannot follow S), so there only S·x changes, and little: its own bias (the
        // rig's stiffening at rms 0.1, a1 ≈ −3k′σ²) dominates.
        let fit_x = identify_nonlinearity(&x, &y, &measured, &opts(selection)).unwrap();
        let fit_held = identify_nonlinearity(&held, &y, &measured, &opts(selection)).unwrap();
        report(&format!("{label}, rational fit, x"), &fit_x);
        report(&format!("{label}, rational fit, S·x"), &fit_held);
        let (f, g) = (&fit_x.polynomial.coefficients, &fit_held.polynomial.coefficients);
        assert!((f[3] - g[3]).abs() < 5e-4 && (f[1] - g[1]).abs() < 2e-3, "{label}: {f:?} vs {g:?}");
    }
}
