//! Conventional and Broyden iterations with the full-amplitude FRF (paper Figs. 3 and 4).
//!
//! C_h is the smoothed H1 of 10 periodic-noise frames at the operating level. The helper's
//! rational 1/2 fit stands in for the frf module's; the lead switches to it at merge.
//! These tests report what happens; they do not tune the study to converge (DESIGN.md note 6).

use crate::iterate_support;
use iterate_support::*;
use num_complex::Complex64;
use runner_core::System;
use runner_core::iterate::*;

struct Study {
    kp: f64,
    level: f64,
    target: Vec<f64>,
    frf: Vec<Complex64>,
}

/// The target comes from drive seed `seed`; the FRF frames from seed 1000 at the same level.
fn study_seed(kp: f64, level: f64, seed: u64) -> Study {
    let mut sys = rig(kp);
    let drive = band_noise(level, seed);
    let target = sys.run(&[drive], PERIODIC).unwrap().swap_remove(0);
    let frf = smoothed_frf(&mut sys, level, None);
    Study { kp, level, target, frf }
}

fn study(kp: f64, level: f64) -> Study {
    study_seed(kp, level, 1)
}

fn run(st: &Study, broyden: bool, gain: f64, runs: usize, guard: Option<usize>) -> IterationOutcome {
    run_with(st, broyden, gain, GainPolicy::Fixed, runs, guard)
}

fn run_with(
    st: &Study,
    broyden: bool,
    gain: f64,
    policy: GainPolicy,
    runs: usize,
    guard: Option<usize>,
) -> IterationOutcome {
    let mut cfg = IterationConfig::new(band(), PERIODIC);
    cfg.gain = gain;
    cfg.gain_policy = policy;
    cfg.max_runs = runs;
    cfg.tolerance = 0.0;
    cfg.divergence_runs = guard.unwrap_or(usize::MAX);
    let mut sys = rig(st.kp);
    let out = if broyden {
        iterate(&mut sys, std::slice::from_ref(&st.target), &mut Broyden::single_channel(&st.frf, N).unwrap(), &cfg)
            .unwrap()
    } else {
        iterate(
            &mut sys,
            std::slice::from_ref(&st.target),
            &mut Conventional::single_channel(&st.frf, N).unwrap(),
            &cfg,
        )
        .unwrap()
    };
    println!(
        "{}  [{:?}]",
        table(
            &format!("{} {:?} k'={} rms={} gain={}", out.strategy, policy, st.kp, st.level, gain),
            &out.error_percent()
        ),
        out.stop
    );
    out
}

/// The paper setup (DESIGN.md): target and FRF at drive rms 1.0, target seed 1 (the example the
/// README's Fig. 3/4 numbers come from). Whether a method converges here is a property of the
/// target population (`conventional_fate_over_target_populations`), not of this one target.
#[test]
fn paper_setup_rms_1() {
    for kp in [0.3, 0.4] {
        let st = study(kp, 1.0);
        for gain in [0.5, 0.2] {
            let conventional = run(&st, false, gain, 15, None);
            let broyden = run(&st, true, gain, 15, None);
            for out in [&conventional, &broyden] {
                assert_eq!(out.runs.len(), 15);
                assert!(out.runs.iter().all(|r| r.error.is_finite()));
            }
            // Run 1 applies x⁽⁰⁾ = C_h⁻¹ y^D for both: Broyden has no secant pair yet.
            assert_eq!(conventional.runs[0].error, broyden.runs[0].error);
        }
    }
}

/// Runs (of 12) below 5% over target seeds 1..=`seeds`: conventional, λ = 0.5, the FRF at the
/// target's level.
fn converging(kp: f64, level: f64, seeds: u64) -> usize {
    (1..=seeds).filter(|&seed| run(&study_seed(kp, level, seed), false, 0.5, 12, None).runs[11].error < 0.05).count()
}

/// Population statements instead of one target's fate (DESIGN.md: Figs. 3 and 4 are statements
/// about populations). The reference (a numpy computation over 60 targets per generator) has
/// conventional iteration at rms 1.0, λ = 0.5 converging for ≈ 10% of targets at k′ = 0.3 and
/// for at most 1 of 30 at k′ = 0.4. Over 20 targets, 6 or more converging at k′ = 0.3 has
/// probability 1.1% under p = 0.1, and 3 or more at k′ = 0.4 has 2.9% under p = 1/30. Lowering
/// the level is lowering k′ (next test), so at rms 0.5 more targets converge than at 1.0.
#[test]
fn conventional_fate_over_target_populations() {
    let (at_03, at_04) = (converging(0.3, 1.0, 20), converging(0.4, 1.0, 20));
    let at_03_low = converging(0.3, 0.5, 20);
    println!(
        "of 20 targets, converging: k' = 0.3 rms 1.0 {at_03}, k' = 0.4 rms 1.0 {at_04}, k' = 0.3 rms 0.5 {at_03_low}"
    );
    assert!(at_03 <= 5, "k' = 0.3, rms 1.0: {at_03} of 20 converge, the reference ≈ 10%");
    assert!(at_04 <= 2, "k' = 0.4, rms 1.0: {at_04} of 20 converge, the reference ≤ 1 of 30");
    assert!(at_03_low > at_03 + 5, "k' = 0.3: {at_03_low} of 20 converge at rms 0.5, {at_03} at 1.0");
}

/// k′ and level are one knob: y = s·ỹ maps m y'' + c y' + k y (1 + k′y²) = k x onto the same
/// equation in ỹ with k′s², and every step of the study (target, FRF ratio, fit, the linear
/// update) is homogeneous in the level. So conventional iteration at (k′ = 0.3, rms a) and at
/// (k′ = 0.4, rms a·√(3/4)) makes the same errors, run by run, to rounding — which is why a
/// target's fate is set by a threshold level, whatever k′ (README: seed 1's is ≈ 0.85 at 0.3).
#[test]
fn stiffness_and_level_are_one_knob() {
    let a = run(&study(0.3, 0.8), false, 0.5, 15, None).error_percent();
    let b = run(&study(0.4, 0.8 * (0.75f64).sqrt()), false, 0.5, 15, None).error_percent();
    let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    // Rounding: measured 2.1e-13 percentage points (of errors up to 100); 1e-11 allows 50× for
    // rounding that a converging iteration amplifies, and is far below any real difference.
    assert!(worst < 1e-11, "largest difference {worst:e} percentage points:\n{a:?}\n{b:?}");
}

#[test]
fn divergence_guard_stops_and_returns_the_best_drive() {
    let st = study(0.4, 1.0);
    let out = run(&st, false, 0.5, 15, Some(3));
    assert_eq!(out.stop, StopReason::Diverged { growing_runs: 3 });
    assert!(out.runs.len() < 15);
    let best = out.runs.iter().min_by(|a, b| a.error.total_cmp(&b.error)).unwrap();
    assert_eq!(out.best_run, best.run);
    assert!(out.best_drive[0].iter().all(|v| v.is_finite()));
    // The best drive really gives the best error.
    let y = rig(0.4).run(&out.best_drive, PERIODIC).unwrap().swap_remove(0);
    let e: f64 = y.iter().zip(&st.target).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
    let norm: f64 = st.target.iter().map(|v| v * v).sum::<f64>().sqrt();
    assert!((e / norm - best.error).abs() < 1e-12);
}

/// The line-search variant (a separate method, not the paper's fixed gain) on the paper setup,
/// checked by its mechanism (`GainPolicy::Backtracking`), not by where one target ends: whether
/// conventional or Broyden converges here is a population question
/// (`conventional_fate_over_target_populations`). Formerly this test also asserted that the best
/// error stays above 50% (a failure pin) and that the line search is never behind fixed λ, which
/// holds only up to the first rejected run: after it the fixed iteration steps from a worse drive
/// and may, by luck, land lower.
#[test]
fn backtracking_line_search_at_rms_1() {
    const GAIN: f64 = 0.5;
    const MIN_GAIN: f64 = 0.01;
    let mut rejected_runs = 0;
    for kp in [0.3, 0.4] {
        let st = study(kp, 1.0);
        for broyden in [false, true] {
            let out = run_with(&st, broyden, GAIN, GainPolicy::Backtracking { min_gain: MIN_GAIN }, 20, None);
            let gains: Vec<String> = out.runs.iter().map(|r| format!("{:.3}", r.gain)).collect();
            println!("  gains: {}", gains.join(" "));
            let fixed = run(&st, broyden, GAIN, 20, None);
            let label = format!("{} k'={kp}", out.strategy);
            // A run is accepted when its error is below every earlier run's; the gain of the next
            // step doubles after an accepted run (up to λ) and halves after a rejected one (down to
            // the minimum). Replayed here from the errors alone, it must give the recorded gains
            // exactly: the same two floating-point operations on the same numbers.
            let (mut best, mut gain, mut first_rejected) = (f64::INFINITY, GAIN, None);
            for (i, r) in out.runs.iter().enumerate() {
                let accepted = r.error < best;
                if !accepted {
                    rejected_runs += 1;
                    first_rejected.get_or_insert(i);
                }
                best = best.min(r.error);
                gain = if accepted { (2.0 * gain).min(GAIN) } else { (0.5 * gain).max(MIN_GAIN) };
                // The last run takes no step (its recorded gain is 0).
                if i + 1 < out.runs.len() {
                    assert_eq!(r.gain, gain, "{label}: run {} gain", r.run);
                }
            }
            // The reported best is the lowest error of all runs, rejected trials included.
            assert_eq!(out.runs[out.best_run - 1].error, best, "{label}: best run");
            // Until a run is rejected the line search takes the fixed-gain steps, so the runs are
            // the fixed iteration's bit for bit, the first rejected one included (its drive came
            // from an accepted run). Only from the next run on does it step from the best drive.
            let same = first_rejected.map_or(out.runs.len(), |k| k + 1).min(fixed.runs.len());
            for (a, b) in out.runs[..same].iter().zip(&fixed.runs) {
                assert_eq!(a.error, b.error, "{label}: run {} differs from fixed λ before any rejection", a.run);
            }
        }
    }
    // On these four the fixed gain rises at least once in 20 runs (Fig. 4), so the rejection
    // branch ran; without a rejection the gain replay above would check only the doubling.
    println!("rejected runs over the four line searches: {rejected_runs}");
    assert!(rejected_runs > 0, "no run was rejected: the rejection branch went unchecked");
}
