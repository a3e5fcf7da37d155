//! System-identification iteration at k′ = 0.4, λ = 0.5 (paper Tables 2 and 4).

mod iterate_support;
use iterate_support::*;
use runner::RunMode;
use runner::ident::*;
use runner::iterate::*;

/// C̃ from the sampled linear FRF (the low-amplitude FRF of the paper is indistinguishable from it,
/// Fig. 2) and q fitted to the averaged response of 5 runs.
fn sysid(x: &[f64], mode: RunMode, selection: RecordSelection, noise: Option<MeasurementNoise>) -> SystemIdentification {
    let mut sys = rig(0.4);
    let y = averaged_response(&mut sys, x, mode, 5, noise).unwrap();
    let options = IdentOptions {
        degree: DegreeChoice::Fixed(3),
        selection,
        lowpass_hz: noise.map(|_| 15.0),
        sample_rate: FS,
    };
    let nl = identify_nonlinearity(x, &y, &analytic_bins(N), &options).unwrap();
    SystemIdentification::new(&analytic_bins(N), nl.polynomial, N).unwrap()
}

fn nine_runs(mode: RunMode) -> IterationConfig {
    let mut cfg = IterationConfig::new(band(), mode);
    cfg.tolerance = 0.0; // report all 9 runs, as the paper's tables do
    cfg
}

#[test]
fn periodic_mode_reaches_0_2_percent_by_run_9() {
    let random = band_noise(N, band(), 1.0, 99);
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
        let out = iterate(&mut sys, &t, &mut s, &nine_runs(PERIODIC)).unwrap();
        println!("{}", table(&format!("sysid periodic {label}"), &out.error_percent()));
        assert_eq!(out.runs.len(), 9);
        assert!(out.runs[8].error <= 0.002, "{label}: run 9 error {}", out.runs[8].error);
        assert!(out.runs.windows(2).all(|w| w[1].error < w[0].error), "{label}: not monotone");
    }
}

#[test]
fn transient_mode_measured() {
    let mut sys = rig(0.4);
    let t = target(&mut sys, RunMode::Transient, 1);
    let mut s = sysid(&identification_sine(), RunMode::Transient, RecordSelection::Trim { fraction: 0.1 }, None);
    let out = iterate(&mut sys, &t, &mut s, &nine_runs(RunMode::Transient)).unwrap();
    println!("{}", table("sysid transient (b) sine, reduced record", &out.error_percent()));
    // From rest the record is not periodic, so the circulant model is wrong near the start and
    // the iteration only creeps below a few percent (DESIGN.md note 4).
    assert!(out.runs[8].error < 0.03, "run 9 error {}", out.runs[8].error);
    assert!(out.runs[8].error > 0.002, "transient mode unexpectedly as good as periodic");
    assert!(out.runs.windows(2).all(|w| w[1].error < w[0].error));
}

#[test]
fn five_percent_noise_reaches_the_noise_floor_and_stays_there() {
    let mut sys = rig(0.4);
    let t = target(&mut sys, PERIODIC, 1);
    let noise = MeasurementNoise::relative_to(0.05, &t, 5).unwrap();
    let random = band_noise(N, band(), 1.0, 99);
    let sine = identification_sine();
    // The random-excitation identification (the paper's Fig. 11) reaches the floor by run 5; the
    // sine one starts further off (its response covers less of the target's range) and needs 6.
    for (label, x, within) in [("random", &random, 5), ("(a) sine, full record", &sine, 6)] {
        let mut s = sysid(x, PERIODIC, RecordSelection::Full, Some(noise));
        let mut cfg = nine_runs(PERIODIC);
        cfg.noise = Some(noise);
        cfg.max_runs = 12;
        let out = iterate(&mut sys, &t, &mut s, &cfg).unwrap();
        println!("{}", table(&format!("sysid 5% noise {label}, measured"), &out.error_percent()));
        println!("{}", table(&format!("sysid 5% noise {label}, true    "), &out.true_error_percent().unwrap()));
        let first_at_floor = out.runs.iter().position(|r| r.error <= 1.3 * 0.05).map(|i| i + 1);
        assert!(first_at_floor.is_some_and(|r| r <= within), "{label}: floor reached at run {first_at_floor:?}");
        let after = &out.runs[first_at_floor.unwrap() - 1..];
        assert!(after.iter().all(|r| r.error <= 1.3 * 0.05), "{label}: left the noise floor");
        assert_eq!(out.stop, StopReason::MaxRuns, "{label}");
        // The drive itself is better than the noise lets the measurement show.
        let last = out.runs.last().unwrap();
        assert!(last.true_error.unwrap() < last.error);
    }
}
