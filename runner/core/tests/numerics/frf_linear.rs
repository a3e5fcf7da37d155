//! Linear Duffing rig (k′ = 0), no noise: the measurement and the fit against known answers.

use crate::frf_support;

use frf_support::*;
use runner_core::frf::{Estimator, FitConfig, FrfConfig, FrfMode, fit_rational, measure};
use runner_core::signal::{Band, RandomSpec, Spectrum};

#[test]
fn periodic_h1_matches_sampled_analytic_frf_and_fit_recovers_m_c_k() {
    let cfg = FrfConfig::default(); // 0.1–5 Hz, rms 0.1, N = 2048, 10 frames, periodic, seed 1
    let frf = measure(&mut rig(0.0), &cfg).unwrap();
    assert_eq!((frf.frames, frf.frame_len), (10, 2048));
    let excited = cfg.excitation.band;

    // Raw H1 against H_lin·sinc²(f/fs) (first-order hold; see frf::first_order_hold_factor).
    let h1_error = worst_relative_error(&frf, excited, &frf.h1(), h_sampled);
    // Without the hold factor the mismatch is the 2% droop at 5 Hz: the comparison is sharp.
    let h1_error_bare = worst_relative_error(&frf, excited, &frf.h1(), h_lin);
    println!("linear periodic: worst |H1 − H_lin·sinc²|/|H| = {h1_error:.2e} (vs bare H_lin {h1_error_bare:.4})");
    // Noise-free: what is left is the integration error, measured 8.2e-5 for H1, H2 and Hv
    // alike; 4e-4 allows 5× and stays 50× below the hold factor's 2% that it must not miss.
    assert!(h1_error < 4e-4, "H1 {h1_error:e}");
    assert!(h1_error_bare > 0.015);
    for est in [Estimator::H2, Estimator::Hv] {
        let e = worst_relative_error(&frf, excited, &frf.estimate(est), h_sampled);
        assert!(e < 4e-4, "{est:?} {e:e}");
    }
    // Without noise the coherence is 1 to rounding (measured 1 − 7.8e-16).
    let (coh_mean, coh_min) = coherence_stats(&frf, excited);
    assert!(coh_min > 1.0 - 1e-12, "noise-free linear coherence {coh_mean} / 1 − {:e}", 1.0 - coh_min);

    // Smoothed 1/2 fit: m is supplied (a displacement FRF fixes only k/m and c/m).
    let model = fit_rational(&frf, &FitConfig::default()).unwrap();
    let p = model.mass_spring_damper(M).unwrap();
    let so = model.second_order().unwrap();
    let (ek, ec) = (p.k / K - 1.0, p.c / C - 1.0);
    println!(
        "linear fit: k = {:.3} ({:+.4}%), c = {:.3} ({:+.4}%), f_n = {:.5} Hz, zeta = {:.5}, static gain = {:.5}, \
         drive stiffness = {:.2}, drive damping = {:.3}, residual = {:.2e}, SK passes = {}",
        p.k,
        100.0 * ek,
        p.c,
        100.0 * ec,
        so.natural_frequency_hz,
        so.damping_ratio,
        model.static_gain(),
        p.drive_stiffness,
        p.drive_damping,
        model.residual(),
        model.iterations()
    );
    // Measured: k −6.3e-5, c −4.3e-5, f_n −3.1e-5 Hz, ζ −1.1e-6 (relative to the rig's values;
    // the fit absorbs the hold factor). Bounds 5–10× those.
    assert!(ek.abs() < 3e-4 && ec.abs() < 3e-4, "k {ek:e}, c {ec:e}");
    assert!((p.drive_stiffness / K - 1.0).abs() < 0.005, "static gain 1: force = k·x");
    let (ef, ez) = (so.natural_frequency_hz - 1.0, so.damping_ratio - 0.1);
    assert!(ef.abs() < 2e-4 && ez.abs() < 1e-5, "f_n {ef:e} Hz, zeta {ez:e}");
    assert!(model.residual() < 0.005 && model.converged());
}

#[test]
fn fitted_model_evaluates_at_every_bin_of_any_record_length_dc_included() {
    let frf = measure(&mut rig(0.0), &FrfConfig::default()).unwrap();
    let model = fit_rational(&frf, &FitConfig::default()).unwrap();
    for (n, fs) in [(2048, FS), (1000, FS), (8191, FS)] {
        let bins = model.eval_bins(n, fs);
        assert_eq!(bins.len(), n / 2 + 1);
        // Far outside the fitted band the model is still the rig's H_lin (the fit absorbs the
        // hold factor as a 0.08% mass/gain shift), up to Nyquist.
        let worst = bins
            .iter()
            .enumerate()
            .map(|(l, h)| (h - h_lin(l as f64 * fs / n as f64)).norm() / h_lin(l as f64 * fs / n as f64).norm())
            .fold(0.0, f64::max);
        println!("eval_bins n = {n}: worst relative error vs H_lin over 0..=n/2 = {worst:.2e}, DC = {:.5}", bins[0].re);
        assert!(worst < 0.01, "n = {n}: {worst}");
        assert!((bins[0].re - 1.0).abs() < 0.002 && bins[0].im == 0.0);
    }
}

#[test]
fn continuous_welch_mode_is_close_but_leakage_biased_at_resonance() {
    let cfg = FrfConfig {
        frame_len: 8192,
        mode: FrfMode::ContinuousRandom { overlap: 0.5, settle: 1024 },
        ..FrfConfig::default()
    };
    let frf = measure(&mut rig(0.0), &cfg).unwrap();
    let h1 = frf.h1();
    let near = worst_relative_error(&frf, band(0.7, 1.3), &h1, h_sampled);
    let away = worst_relative_error(&frf, band(0.1, 0.7), &h1, h_sampled).max(worst_relative_error(
        &frf,
        band(1.3, 5.0),
        &h1,
        h_sampled,
    ));
    println!(
        "linear continuous (Hann, 50%, N = 8192, 10 frames): worst H1 error near resonance {near:.4}, elsewhere {away:.4}"
    );
    assert!(near < 0.03 && away < 0.01);
    let model = fit_rational(&frf, &FitConfig::default()).unwrap();
    let p = model.mass_spring_damper(M).unwrap();
    println!("continuous fit: k {:+.3}%, c {:+.3}%", 100.0 * (p.k / K - 1.0), 100.0 * (p.c / C - 1.0));
    // Leakage biases the damping near resonance (measured c +0.18%), the stiffness, set by
    // the bins below resonance, hardly at all (measured k +2.6e-5; 2e-4 allows 8×).
    assert!((p.k / K - 1.0).abs() < 2e-4 && (p.c / C - 1.0).abs() < 0.03);
}

#[test]
fn measurement_is_reproducible_from_its_seeds() {
    let cfg = FrfConfig { frames: 2, ..FrfConfig::default() };
    let a = measure(&mut rig(0.4), &cfg).unwrap();
    let b = measure(&mut rig(0.4), &cfg).unwrap();
    assert_eq!(a, b);
    let c = measure(&mut rig(0.4), &FrfConfig { seed: 2, ..cfg }).unwrap();
    assert_ne!(a.sxy, c.sxy);
}

#[test]
fn pink_excitation_measures_the_same_frf() {
    let excitation = RandomSpec { band: Band::new(0.2, 8.0).unwrap(), rms: 0.1, spectrum: Spectrum::Pink };
    let frf = measure(&mut rig(0.0), &FrfConfig { excitation, frames: 3, ..FrfConfig::default() }).unwrap();
    let error = worst_relative_error(&frf, excitation.band, &frf.h1(), h_sampled);
    println!("pink 0.2–8 Hz: worst H1 error {error:.2e}");
    assert!(error < 0.01);
    // The 1/f drive puts 32× less power per bin at 8 Hz (bin 256) than at 0.25 Hz (bin 8):
    // exactly, up to rounding (measured 7e-15 off).
    assert!((frf.sxx[8] / frf.sxx[256] - 32.0).abs() < 1e-12);
}
