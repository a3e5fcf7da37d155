//! k′ = 0.4 at low amplitude (rms 0.1) with 5% measurement noise, 10 frames: the paper's
//! measurement of the linear part (Fig. 5). Measured numbers are printed (`--nocapture`).

use crate::frf_support;

use frf_support::*;
use runner_core::RunMode;
use runner_core::System;
use runner_core::frf::{FitConfig, FrfConfig, fit_rational, measure};
use runner_core::signal::{MeasurementNoise, PeriodicNoise, RandomSpec, rms, signal_rng};

fn low_amplitude(noise: Option<MeasurementNoise>) -> FrfConfig {
    FrfConfig { noise, ..FrfConfig::default() } // 0.1–5 Hz white, rms 0.1, 10 periodic frames
}

#[test]
fn low_amplitude_fit_is_close_to_h_lin_and_coherence_drops_where_it_should() {
    let noise = MeasurementNoise { level: 0.05, seed: 99, reference_rms: None };
    let frf = measure(&mut rig(0.4), &low_amplitude(Some(noise))).unwrap();
    let model = fit_rational(&frf, &FitConfig::default()).unwrap();
    let p = model.mass_spring_damper(M).unwrap();
    let so = model.second_order().unwrap();
    let error = model_error_vs_h_lin(&frf, band(0.1, 5.0), &model);
    println!(
        "k'=0.4, rms 0.1, 5% noise: fit k {:+.2}%, c {:+.2}%, f_n {:.4} Hz, zeta {:.4}, gain {:.4}, residual {:.4}; \
         worst |H_fit − H_lin|/|H_lin| over 0.1–5 Hz = {error:.4}",
        100.0 * (p.k / K - 1.0),
        100.0 * (p.c / C - 1.0),
        so.natural_frequency_hz,
        so.damping_ratio,
        model.static_gain(),
        model.residual()
    );
    // The equivalent linear stiffness at this level is k(1 + 3k′σ_y²) ≈ +1.7%: that, not the
    // noise, sets the error (the noise-free fit below differs by < 0.1%).
    assert!((p.k / K - 1.0).abs() < 0.025 && (p.c / C - 1.0).abs() < 0.01);
    assert!((so.natural_frequency_hz - 1.0).abs() < 0.012);
    assert!(error < 0.10);
    let clean = fit_rational(&measure(&mut rig(0.4), &low_amplitude(None)).unwrap(), &FitConfig::default()).unwrap();
    let kc = clean.mass_spring_damper(M).unwrap().k;
    println!("  same without noise: k {:+.2}%", 100.0 * (kc / K - 1.0));
    assert!((p.k - kc).abs() / K < 0.002, "noise moves k by {:.3}%", 100.0 * (p.k - kc) / K);

    // Coherence: ≈1 where the response is large; lower at the top of the band, where |H| is
    // 1/25 of its static value and the white noise competes; ≈1/M (pure noise) out of band.
    let (low, _) = coherence_stats(&frf, band(0.1, 2.0));
    let (resonance, _) = coherence_stats(&frf, band(0.8, 1.2));
    let (top, top_min) = coherence_stats(&frf, band(4.0, 5.0));
    let (outside, _) = coherence_stats(&frf, band(6.0, 32.0));
    println!(
        "  coherence mean: 0.1–2 Hz {low:.4}, 0.8–1.2 Hz {resonance:.4}, 4–5 Hz {top:.4} (min {top_min:.4}), 6–32 Hz {outside:.4}"
    );
    assert!(low > 0.98 && resonance > 0.99);
    assert!(top < 0.95 && top < low - 0.05);
    assert!(outside < 0.2, "out of band only noise: coherence ≈ 1/M = 0.1, got {outside}");
}

#[test]
fn paper_noise_definition_is_several_times_larger_at_low_amplitude() {
    // The paper fixes the noise at 5% of the full-amplitude target's rms, "equivalent to a 30%
    // noise level at the reduced amplitude" (our rig: about 40%). Reference: the response to rms 1.0.
    let mut full = rig(0.4);
    let mut generator = PeriodicNoise::new(2048, FS, &RandomSpec::white(0.1, 5.0, 1.0)).unwrap();
    let drive = vec![generator.generate(&mut signal_rng(1))];
    let target_rms = rms(&full.run(&drive, RunMode::Periodic { lead_in: 1 }).unwrap()[0]);
    let low_rms = {
        let mut g = PeriodicNoise::new(2048, FS, &RandomSpec::white(0.1, 5.0, 0.1)).unwrap();
        rms(&rig(0.4).run(&[g.generate(&mut signal_rng(1))], RunMode::Periodic { lead_in: 1 }).unwrap()[0])
    };
    let relative = 0.05 * target_rms / low_rms;
    let noise = MeasurementNoise { level: 0.05, seed: 99, reference_rms: Some(target_rms) };
    let frf = measure(&mut rig(0.4), &low_amplitude(Some(noise))).unwrap();
    let model = fit_rational(&frf, &FitConfig::default()).unwrap();
    let p = model.mass_spring_damper(M).unwrap();
    let error = model_error_vs_h_lin(&frf, band(0.1, 5.0), &model);
    let (top, _) = coherence_stats(&frf, band(4.0, 5.0));
    println!(
        "paper noise: target rms {target_rms:.4}, low-amplitude response rms {low_rms:.4} → {:.0}% relative noise; \
         fit k {:+.2}%, c {:+.2}%, worst error vs H_lin {error:.4}; coherence 4–5 Hz {top:.3}",
        100.0 * relative,
        100.0 * (p.k / K - 1.0),
        100.0 * (p.c / C - 1.0)
    );
    assert!(relative > 0.2 && relative < 0.6);
    assert!((p.k / K - 1.0).abs() < 0.03 && (p.c / C - 1.0).abs() < 0.03);
    assert!(error < 0.12);
    assert!(top < 0.5);
}
