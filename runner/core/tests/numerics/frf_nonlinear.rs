//! Full-amplitude FRF of the nonlinear rig (rms 1.0, k′ = 0.4), the paper's Fig. 2: the
//! hardening spring moves the resonance up and the amplitude-dependent stiffness flattens it.

use crate::frf_support;

use frf_support::*;
use runner_core::frf::{FitConfig, FrfConfig, fit_rational, measure};
use runner_core::signal::{MeasurementNoise, RandomSpec};

#[test]
fn resonance_moves_up_and_flattens_at_full_amplitude() {
    let cfg = FrfConfig {
        excitation: RandomSpec::white(0.1, 5.0, 1.0),
        noise: Some(MeasurementNoise { level: 0.05, seed: 99, reference_rms: None }),
        ..FrfConfig::default()
    };
    let frf = measure(&mut rig(0.4), &cfg).unwrap();
    let h1 = frf.h1();
    let (raw_f, raw_peak) = band(0.5, 3.0)
        .bins(frf.frame_len, frf.fs)
        .map(|l| (frf.frequency(l), h1[l].norm()))
        .fold((0.0, 0.0), |best, p| if p.1 > best.1 { p } else { best });
    let model = fit_rational(&frf, &FitConfig::default()).unwrap();
    let (fit_f, fit_peak) = peak(|f| model.eval(f), 0.5, 3.0);
    let (lin_f, lin_peak) = peak(h_lin, 0.5, 3.0);
    println!(
        "k'=0.4, rms 1.0, 5% noise: raw H1 peak {raw_peak:.3} at {raw_f:.3} Hz, smoothed peak {fit_peak:.3} at {fit_f:.3} Hz; \
         H_lin peak {lin_peak:.3} at {lin_f:.3} Hz"
    );
    assert!((lin_f - 0.99).abs() < 0.01);
    for (f, p) in [(raw_f, raw_peak), (fit_f, fit_peak)] {
        assert!(f > 1.15, "resonance moves up: {f} Hz");
        assert!(p < 0.7 * lin_peak, "and flattens: {p} vs {lin_peak}");
    }

    // Nonlinear distortion acts like noise that grows with the response: the coherence dips
    // around the (shifted) resonance, unlike at low amplitude.
    let low = measure(&mut rig(0.4), &FrfConfig { noise: cfg.noise, ..FrfConfig::default() }).unwrap();
    let (full_res, full_min) = coherence_stats(&frf, band(0.8, 1.6));
    let (low_res, _) = coherence_stats(&low, band(0.8, 1.6));
    println!("  coherence 0.8–1.6 Hz: rms 1.0 mean {full_res:.3} (min {full_min:.3}), rms 0.1 mean {low_res:.3}");
    assert!(full_res < 0.85 && low_res > 0.99);
}
