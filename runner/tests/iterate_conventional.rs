//! Conventional and Broyden iterations with the full-amplitude FRF (paper Figs. 3 and 4).
//!
//! C_h is the smoothed H1 of 10 periodic-noise frames at the operating level. The helper's
//! rational 1/2 fit stands in for the frf module's; the lead switches to it at merge.
//! These tests report what happens; they do not tune the study to converge (DESIGN.md note 6).

mod iterate_support;
use iterate_support::*;
use num_complex::Complex64;
use runner::System;
use runner::iterate::*;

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

fn min_error(out: &IterationOutcome) -> f64 {
    out.runs.iter().map(|r| r.error).fold(f64::INFINITY, f64::min)
}

/// The paper setup (DESIGN.md): target and FRF at drive rms 1.0.
#[test]
fn paper_setup_rms_1() {
    for kp in [0.3, 0.4] {
        let st = study(kp, 1.0);
        for gain in [0.5, 0.2] {
            let conventional = run(&st, false, gain, 15, None);
            let broyden = run(&st, true, gain, 15, None);
            if kp == 0.4 {
                // Paper Fig. 4: neither method converges at k′ = 0.4.
                assert!(min_error(&conventional) > 0.5 && min_error(&broyden) > 0.5);
            }
            for out in [&conventional, &broyden] {
                assert!(out.runs.iter().all(|r| r.error.is_finite()));
            }
        }
    }
}

/// At rms 1.0 the fate at k′ = 0.3 depends on the target realisation; at k′ = 0.4 it never
/// converges.
#[test]
fn target_realisations_at_rms_1() {
    let mut converged_03 = 0;
    for seed in 1..=6 {
        let st = study_seed(0.3, 1.0, seed);
        let out = run(&st, false, 0.5, 12, None);
        converged_03 += usize::from(out.runs[11].error < 0.5 * out.runs[0].error);
        let st = study_seed(0.4, 1.0, seed);
        let out = run(&st, false, 0.5, 12, None);
        assert!(min_error(&out) > 0.5, "k' = 0.4, seed {seed} converged");
    }
    println!("k' = 0.3, rms 1.0: {converged_03} of 6 target seeds converge");
}

/// Here, with drive rms 0.8 and target seed 1, the paper's qualitative story appears: converges
/// at k′ = 0.3 (Fig. 3), fails at k′ = 0.4 with λ = 0.5, creeps down for a while with λ = 0.2
/// (Fig. 4). Seed 1 is lucky: over 20 target seeds only 4 (k′ = 0.3) and 2 (k′ = 0.4) converge at
/// this level (tests/fig3_experiment.rs, `fig3_level_sweep`).
#[test]
fn paper_story_at_rms_0_8() {
    let st = study(0.3, 0.8);
    for broyden in [false, true] {
        let out = run(&st, broyden, 0.5, 15, None);
        assert!(out.runs[14].error < 0.01, "k' = 0.3, λ = 0.5: {}", out.runs[14].error);
    }
    let st = study(0.4, 0.8);
    for broyden in [false, true] {
        let out = run(&st, broyden, 0.5, 15, None);
        assert!(out.runs[14].error > 1.0, "k' = 0.4, λ = 0.5 converged: {}", out.runs[14].error);
    }
    for broyden in [false, true] {
        let out = run(&st, broyden, 0.2, 15, None);
        assert!(min_error(&out) < 0.95 * out.runs[0].error, "λ = 0.2 never improved");
    }
}

/// At rms 0.7 both converge for target seed 1 (as DESIGN.md's reference computation found; over
/// 20 target seeds 5 and 4 do).
#[test]
fn both_converge_at_rms_0_7() {
    for kp in [0.3, 0.4] {
        let st = study(kp, 0.7);
        for broyden in [false, true] {
            let out = run(&st, broyden, 0.5, 15, None);
            assert!(out.runs[14].error < 0.01, "k' = {kp}: {}", out.runs[14].error);
        }
    }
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

/// The line-search variant (a separate method, not the paper's fixed gain) on the paper setup.
#[test]
fn backtracking_line_search_at_rms_1() {
    for kp in [0.3, 0.4] {
        let st = study(kp, 1.0);
        for broyden in [false, true] {
            let out = run_with(&st, broyden, 0.5, GainPolicy::Backtracking { min_gain: 0.01 }, 20, None);
            let gains: Vec<String> = out.runs.iter().map(|r| format!("{:.3}", r.gain)).collect();
            println!("  gains: {}", gains.join(" "));
            let fixed = run(&st, broyden, 0.5, 20, None);
            // Rejected trials never become the base of a step, so it does no worse than fixed λ —
            // but the direction itself is poor here, so it stalls near 100% instead of converging.
            assert!(min_error(&out) <= min_error(&fixed));
            assert!(min_error(&out) > 0.5);
        }
    }
}
