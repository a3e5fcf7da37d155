//! The one engine on several channels: run records with the rig's channel names, a resume after
//! an interrupted run that is bit-identical to an uninterrupted one, and the backtracking line
//! search on a MIMO iteration that diverges at fixed gain.

use crate::mimo_support;
use std::path::Path;

use crate::records_support::{Recorded, iterate, resume};
use mimo_support::*;
use runner_core::RunMode;
use runner_core::System;
use runner_core::circulant_block::PseudoInverse;
use runner_core::ident::*;
use runner_core::iterate::*;
use runner_core::signal::MeasurementNoise;
use runner_study::records::{ChannelNames, Column};

/// A rig that fails from run `fail_from` on, like an FMU killed mid-iteration.
struct Faulty<S: System> {
    inner: S,
    runs: usize,
    fail_from: usize,
}

impl<S: System> System for Faulty<S> {
    fn sample_rate(&self) -> f64 {
        self.inner.sample_rate()
    }
    fn n_inputs(&self) -> usize {
        self.inner.n_inputs()
    }
    fn n_outputs(&self) -> usize {
        self.inner.n_outputs()
    }
    fn run(&mut self, drive: &[Vec<f64>], mode: RunMode) -> runner_core::error::Result<Vec<Vec<f64>>> {
        self.runs += 1;
        if self.runs >= self.fail_from {
            return Err(runner_rig::Error::Fmu {
                fmu: "faulty".into(),
                function: "fmi2DoStep".into(),
                time: 0.0,
                message: "killed".into(),
            }
            .into());
        }
        self.inner.run(drive, mode)
    }
}

fn names() -> ChannelNames {
    ChannelNames {
        drives: vec![Column::new("drive_front", Some("m")), Column::new("drive_rear", Some("m"))],
        responses: vec![Column::new("y_front", Some("m")), Column::new("y_rear", None)],
    }
}

fn config(s: Setup, dir: &Path, runs: usize) -> Recorded {
    let mut cfg = Recorded { config: nine_runs(s), ..Recorded::new(s.band, PERIODIC) };
    cfg.max_runs = runs;
    cfg.noise = Some(MeasurementNoise { level: 0.02, seed: 11, reference_rms: None });
    cfg.dir = Some(dir.to_path_buf());
    cfg.recording.channel_names = Some(names());
    cfg
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap()
}

/// Broyden carries state from run to run (its rank-one pairs); killed during run 4, the resumed
/// iteration rebuilds it from the records and continues exactly as the uninterrupted one did.
#[test]
fn resume_after_interruption_is_identical_to_an_uninterrupted_run() {
    let s = Setup { level: 0.03, ..TWO_ACTUATOR };
    let t = target(&mut two_actuator(20.0), s, 1);
    let full = smoothed(&mut two_actuator(20.0), s, s.level, 3, 4);
    let broyden = || Broyden::new(&full, s.n, PseudoInverse::default()).unwrap();

    let whole = tempfile::tempdir().unwrap();
    let reference = iterate(&mut two_actuator(20.0), &t, &mut broyden(), &config(s, whole.path(), 7)).unwrap();

    let cut = tempfile::tempdir().unwrap();
    let cfg = config(s, cut.path(), 7);
    let mut faulty = Faulty { inner: two_actuator(20.0), runs: 0, fail_from: 4 };
    // The FMU fails in run 4 (as if killed): the iteration stops with runs 1–3 recorded.
    let stopped = iterate(&mut faulty, &t, &mut broyden(), &cfg).unwrap();
    assert!(matches!(stopped.stop, StopReason::FmuFailed(ref why) if why.starts_with("run 4: ")), "{:?}", stopped.stop);
    assert!(!cut.path().join("drive_004.csv").exists());
    let resumed = resume(&mut two_actuator(20.0), &t, &mut broyden(), &cfg).unwrap();

    println!("{}", table("uninterrupted", &reference.error_percent()));
    println!("{}", table("resumed      ", &resumed.error_percent()));
    assert_eq!(reference.runs, resumed.runs);
    assert_eq!(reference.best_drive, resumed.best_drive);
    assert!(reference.runs[6].error < 1.3 * 0.02, "the iteration reaches the 2% noise floor");
    for file in ["convergence.csv", "best_drive.csv", "drive_007.csv", "response_007.csv", "target.csv"] {
        assert_eq!(read(whole.path(), file), read(cut.path(), file), "{file}");
    }
    let convergence = read(cut.path(), "convergence.csv");
    assert!(
        convergence.starts_with(
            "run,error_percent,true_error_percent,y_front_error_percent,y_rear_error_percent\n0,100,100,100,100\n"
        ),
        "{convergence}"
    );
    assert!(read(cut.path(), "drive_001.csv").starts_with("time [s],drive_front [m],drive_rear [m]\n"));
    assert!(
        read(cut.path(), "response_001.csv").starts_with("time [s],y_front [m],y_rear,y_front_true [m],y_rear_true\n")
    );
    assert!(read(cut.path(), "target.csv").starts_with("time [s],y_front [m],y_rear\n"));
}

/// A resume refuses records of another target or other channel names, naming the file.
#[test]
fn resume_refuses_foreign_records() {
    let s = Setup { level: 0.03, ..TWO_ACTUATOR };
    let t = target(&mut two_actuator(20.0), s, 1);
    let full = smoothed(&mut two_actuator(20.0), s, s.level, 3, 4);
    let conv = || Conventional::new(&full, s.n, PseudoInverse::default()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let cfg = config(s, dir.path(), 2);
    iterate(&mut two_actuator(20.0), &t, &mut conv(), &cfg).unwrap();

    let other = target(&mut two_actuator(20.0), s, 2);
    let err = resume(&mut two_actuator(20.0), &other, &mut conv(), &cfg).unwrap_err().to_string();
    assert!(err.contains("target differs") && err.contains("target.csv"), "{err}");
    let mut renamed = cfg.clone();
    renamed.recording.channel_names =
        Some(ChannelNames { responses: vec![Column::new("a", None), Column::new("b", None)], ..names() });
    let err = resume(&mut two_actuator(20.0), &t, &mut conv(), &renamed).unwrap_err().to_string();
    assert!(err.contains("no column 'a'"), "{err}");
}

/// At drive rms 0.04 m sysid with static response polynomials diverges at λ = 0.5 (see
/// mimo_two_actuator.rs). The backtracking line search rejects every run that is not an
/// improvement and steps again from the best drive with half the gain, so its best error never
/// grows and ends below the fixed-gain iteration's best.
#[test]
fn line_search_keeps_a_diverging_mimo_sysid_iteration_at_its_best() {
    let s = Setup { level: 0.04, ..TWO_ACTUATOR };
    let mut sys = two_actuator(20.0);
    let t = target(&mut sys, s, 1);
    let low = smoothed(&mut sys, s, 0.1 * s.level, 3, 4);
    let mut fixed_cfg = nine_runs(s);
    fixed_cfg.divergence_runs = 3;
    let mut strategy = sysid(&mut sys, s, &low, Coupling::Full);
    let fixed = runner_core::iterate::iterate(&mut sys, &t, &mut strategy, &fixed_cfg).unwrap();
    let mut search_cfg = nine_runs(s);
    search_cfg.gain_policy = GainPolicy::Backtracking { min_gain: 0.5 / 16.0 };
    let mut strategy = sysid(&mut sys, s, &low, Coupling::Full);
    let search = runner_core::iterate::iterate(&mut sys, &t, &mut strategy, &search_cfg).unwrap();
    println!("{}", table("fixed λ 0.5 ", &fixed.error_percent()));
    println!("{}", table("line search ", &search.error_percent()));
    let gains: Vec<f64> = search.runs.iter().map(|r| r.gain).collect();
    println!("line-search gains {gains:?}");

    assert_eq!(search.gain_policy, search_cfg.gain_policy);
    assert!(matches!(fixed.stop, StopReason::Diverged { .. }), "{:?}", fixed.stop);
    let best = |o: &IterationOutcome| o.runs[o.best_run - 1].error;
    assert!(best(&search) < best(&fixed), "line search {} vs fixed {}", best(&search), best(&fixed));
    assert!(gains.iter().any(|&g| g < 0.5), "some run was rejected and the gain halved: {gains:?}");
    // After every rejected run the gain halves; after an accepted one it doubles back (≤ 0.5).
    let mut best_so_far = f64::INFINITY;
    for (r, g) in search.runs.iter().zip(&gains).take(search.runs.len() - 1) {
        let accepted = r.error < best_so_far;
        best_so_far = best_so_far.min(r.error);
        let previous = if r.run == 1 { 0.5 } else { gains[r.run - 2] };
        let expected = if accepted { (2.0 * previous).min(0.5) } else { (0.5 * previous).max(0.5 / 16.0) };
        assert_eq!(*g, expected, "run {}", r.run);
    }
}
