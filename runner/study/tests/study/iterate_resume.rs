//! Records, resume after interruption, drive limits and failure handling of the engine.

use crate::iterate_support;
use std::path::Path;

use crate::records_support::{Recorded, iterate, resume};
use iterate_support::*;
use runner_core::RunMode;
use runner_core::System;
use runner_core::iterate::*;
use runner_core::signal::{MeasurementNoise, rms};
use runner_study::records::{column, read_columns, write_columns};

/// Delegates to the rig, then fails (like a killed simulation service) or returns NaN from a run on.
struct Faulty {
    inner: runner_native::NativeSystem<duffing::Duffing>,
    runs: usize,
    fail_from: usize,
    nan: bool,
}

impl System for Faulty {
    fn sample_rate(&self) -> f64 {
        self.inner.sample_rate()
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn run(&mut self, drive: &[Vec<f64>], mode: RunMode) -> runner_core::Result<Vec<Vec<f64>>> {
        self.runs += 1;
        if self.runs >= self.fail_from {
            if self.nan {
                return Ok(vec![vec![f64::NAN; drive[0].len()]]);
            }
            return Err(runner_rig::Error::Fmu {
                fmu: "rig".into(),
                function: "fmi2DoStep".into(),
                time: 0.0,
                message: "killed".into(),
            }
            .into());
        }
        self.inner.run(drive, mode)
    }
}

fn setup() -> (Vec<f64>, Vec<num_complex::Complex64>, MeasurementNoise) {
    let t = target(&mut rig(0.3), PERIODIC, 1);
    let noise = MeasurementNoise { level: 0.02, seed: 11, reference_rms: Some(rms(&t)) };
    // At rms 1.0 Broyden diverges here; what matters is that its growing state survives a resume.
    (t, smoothed_frf(&mut rig(0.3), 1.0, None), noise)
}

fn config(dir: &Path, noise: MeasurementNoise, runs: usize) -> Recorded {
    let mut cfg = Recorded::new(band(), PERIODIC);
    cfg.max_runs = runs;
    cfg.tolerance = 0.0;
    cfg.divergence_runs = usize::MAX;
    cfg.noise = Some(noise);
    cfg.dir = Some(dir.to_path_buf());
    cfg
}

fn drive_file(dir: &Path, run: usize) -> String {
    std::fs::read_to_string(dir.join(format!("drive_{run:03}.csv"))).unwrap()
}

#[test]
fn resume_after_interruption_is_identical_to_an_uninterrupted_run() {
    let (t, frf, noise) = setup();
    let whole = tempfile::tempdir().unwrap();
    let reference = iterate(
        &mut rig(0.3),
        std::slice::from_ref(&t),
        &mut Broyden::single_channel(&frf, N).unwrap(),
        &config(whole.path(), noise, 8),
    )
    .unwrap();

    // The FMU fails in run 5 (as if killed): the iteration stops there with runs 1–4 recorded.
    let cut = tempfile::tempdir().unwrap();
    let cfg = config(cut.path(), noise, 8);
    let mut faulty = Faulty { inner: rig(0.3), runs: 0, fail_from: 5, nan: false };
    let stopped =
        iterate(&mut faulty, std::slice::from_ref(&t), &mut Broyden::single_channel(&frf, N).unwrap(), &cfg).unwrap();
    assert!(matches!(stopped.stop, StopReason::FmuFailed(ref why) if why.starts_with("run 5: ")), "{:?}", stopped.stop);
    assert_eq!(stopped.runs.len(), 4);
    let resumed =
        resume(&mut rig(0.3), std::slice::from_ref(&t), &mut Broyden::single_channel(&frf, N).unwrap(), &cfg).unwrap();

    println!("{}", table("uninterrupted", &reference.error_percent()));
    println!("{}", table("resumed      ", &resumed.error_percent()));
    assert_eq!(reference.runs, resumed.runs);
    assert_eq!(reference.best_drive, resumed.best_drive);
    for run in 1..=8 {
        assert_eq!(drive_file(whole.path(), run), drive_file(cut.path(), run), "drive of run {run}");
    }
    let conv = |d: &Path| std::fs::read_to_string(d.join("convergence.csv")).unwrap();
    assert_eq!(conv(whole.path()), conv(cut.path()));
    assert!(conv(cut.path()).starts_with("run,error_percent,true_error_percent\n0,100,100\n"));
}

#[test]
fn backtracking_state_survives_a_resume() {
    let (t, frf, noise) = setup();
    let cfg = |dir: &Path, runs| {
        let mut c = config(dir, noise, runs);
        c.gain_policy = GainPolicy::Backtracking { min_gain: 0.05 };
        c
    };
    let whole = tempfile::tempdir().unwrap();
    let reference = iterate(
        &mut rig(0.3),
        std::slice::from_ref(&t),
        &mut Broyden::single_channel(&frf, N).unwrap(),
        &cfg(whole.path(), 8),
    )
    .unwrap();
    let cut = tempfile::tempdir().unwrap();
    iterate(
        &mut rig(0.3),
        std::slice::from_ref(&t),
        &mut Broyden::single_channel(&frf, N).unwrap(),
        &cfg(cut.path(), 4),
    )
    .unwrap();
    let resumed = resume(
        &mut rig(0.3),
        std::slice::from_ref(&t),
        &mut Broyden::single_channel(&frf, N).unwrap(),
        &cfg(cut.path(), 8),
    )
    .unwrap();
    assert!(reference.runs.iter().any(|r| r.gain < 0.5 && r.gain > 0.0), "no step was rejected");
    assert_eq!(reference.runs, resumed.runs);
    assert_eq!(reference.best_drive, resumed.best_drive);
}

#[test]
fn a_run_recorded_but_not_committed_is_redone_identically() {
    // kill -9 after the response file of run 3 was renamed into place but before the
    // convergence table was: the table (the commit point) still lists runs 1–2.
    let (t, _, noise) = setup();
    let whole = tempfile::tempdir().unwrap();
    let sysid_q = runner_core::ident::Polynomial::new(vec![0.0, 0.0, 0.0, 0.3]);
    let strategy = || SystemIdentification::single_channel(&analytic_bins(N), sysid_q.clone(), N).unwrap();
    let reference =
        iterate(&mut rig(0.3), std::slice::from_ref(&t), &mut strategy(), &config(whole.path(), noise, 6)).unwrap();
    let cut = tempfile::tempdir().unwrap();
    let cfg = config(cut.path(), noise, 3);
    iterate(&mut rig(0.3), std::slice::from_ref(&t), &mut strategy(), &cfg).unwrap();
    let path = cut.path().join("convergence.csv");
    let (h, mut c) = read_columns(&path).unwrap();
    let cols: Vec<Vec<f64>> = h.iter().map(|name| column(&path, &h, &mut c, name).unwrap()[..3].to_vec()).collect();
    let refs: Vec<&[f64]> = cols.iter().map(|v| v.as_slice()).collect();
    let names: Vec<&str> = h.iter().map(String::as_str).collect();
    write_columns(&path, &names, &refs).unwrap();
    let resumed =
        resume(&mut rig(0.3), std::slice::from_ref(&t), &mut strategy(), &config(cut.path(), noise, 6)).unwrap();
    assert_eq!(reference.runs, resumed.runs);
    assert_eq!(reference.best_drive, resumed.best_drive);
}

#[test]
fn a_committed_run_whose_file_did_not_reach_the_disk_is_refused_naming_it() {
    // Run records are not synced (a kill -9 loses nothing): after a system crash a committed
    // run's file may be empty or short. The resume reads it back in full and refuses it.
    let (t, frf, noise) = setup();
    let dir = tempfile::tempdir().unwrap();
    let cfg = config(dir.path(), noise, 3);
    iterate(&mut rig(0.3), std::slice::from_ref(&t), &mut Conventional::single_channel(&frf, N).unwrap(), &cfg)
        .unwrap();
    let resume_err = || {
        resume(&mut rig(0.3), std::slice::from_ref(&t), &mut Conventional::single_channel(&frf, N).unwrap(), &cfg)
            .unwrap_err()
            .to_string()
    };
    let drive = dir.path().join("drive_002.csv");
    let whole = std::fs::read(&drive).unwrap();
    std::fs::write(&drive, "").unwrap();
    let err = resume_err();
    assert!(err.contains("the drive of run 2") && err.contains("drive_002.csv: the file is empty"), "{err}");
    std::fs::write(&drive, whole).unwrap();
    // Cut at a line end: the rows left parse, but there are too few.
    let response = dir.path().join("response_003.csv");
    let text = std::fs::read_to_string(&response).unwrap();
    let cut = text[..text.len() / 2].rfind('\n').unwrap() + 1;
    std::fs::write(&response, &text[..cut]).unwrap();
    let err = resume_err();
    assert!(err.contains("run 3") && err.contains("response_003.csv"), "{err}");
}

#[test]
fn resume_refuses_a_different_target_or_noise_setting() {
    let (t, frf, noise) = setup();
    let dir = tempfile::tempdir().unwrap();
    let cfg = config(dir.path(), noise, 2);
    iterate(&mut rig(0.3), std::slice::from_ref(&t), &mut Conventional::single_channel(&frf, N).unwrap(), &cfg)
        .unwrap();
    let mut other = t.clone();
    other[5] += 1e-9;
    let err =
        resume(&mut rig(0.3), std::slice::from_ref(&other), &mut Conventional::single_channel(&frf, N).unwrap(), &cfg)
            .unwrap_err();
    assert!(err.to_string().contains("target differs"), "{err}");
    let mut quiet = cfg.clone();
    quiet.noise = None;
    let err =
        resume(&mut rig(0.3), std::slice::from_ref(&t), &mut Conventional::single_channel(&frf, N).unwrap(), &quiet)
            .unwrap_err();
    assert!(err.to_string().contains("noise"), "{err}");
}

#[test]
fn drive_limit_is_never_exceeded() {
    let t = target(&mut rig(0.4), PERIODIC, 1);
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = Recorded::new(band(), PERIODIC);
    cfg.drive_limit = Some(1.5);
    cfg.dir = Some(dir.path().to_path_buf());
    let q = runner_core::ident::Polynomial::new(vec![0.0, 0.0, 0.0, 0.4]);
    let out = iterate(
        &mut rig(0.4),
        std::slice::from_ref(&t),
        &mut SystemIdentification::single_channel(&analytic_bins(N), q, N).unwrap(),
        &cfg,
    )
    .unwrap();
    println!("{}", table("sysid with drive limit 1.5", &out.error_percent()));
    assert!(out.runs.iter().all(|r| r.clipped_samples > 0), "the limit should be active here");
    for r in &out.runs {
        let path = dir.path().join(format!("drive_{:03}.csv", r.run));
        let (h, mut c) = read_columns(&path).unwrap();
        let d = column(&path, &h, &mut c, "drive").unwrap();
        assert!(d.iter().all(|v| v.abs() <= 1.5), "run {} exceeds the limit", r.run);
    }
}

#[test]
fn non_finite_response_stops_with_the_best_finite_drive() {
    let t = target(&mut rig(0.4), PERIODIC, 1);
    let mut faulty = Faulty { inner: rig(0.4), runs: 0, fail_from: 3, nan: true };
    let q = runner_core::ident::Polynomial::new(vec![0.0, 0.0, 0.0, 0.4]);
    let cfg = Recorded::new(band(), PERIODIC);
    let out = iterate(
        &mut faulty,
        std::slice::from_ref(&t),
        &mut SystemIdentification::single_channel(&analytic_bins(N), q, N).unwrap(),
        &cfg,
    )
    .unwrap();
    assert!(matches!(out.stop, StopReason::Failed(_)), "{:?}", out.stop);
    assert_eq!(out.runs.len(), 2);
    assert_eq!(out.best_run, 2);
    assert!(out.best_drive[0].iter().chain(&out.best_response[0]).all(|v| v.is_finite()));
}

#[test]
fn bad_arguments_are_named() {
    let t = target(&mut rig(0.0), PERIODIC, 1);
    let h = analytic_bins(N);
    let mut cfg = Recorded::new(band(), PERIODIC);
    cfg.gain = -1.0;
    let err = iterate(&mut rig(0.0), std::slice::from_ref(&t), &mut Conventional::single_channel(&h, N).unwrap(), &cfg)
        .unwrap_err();
    assert!(err.to_string().contains("gain"), "{err}");
    let err = iterate(
        &mut rig(0.0),
        &[t[..1024].to_vec()],
        &mut Conventional::single_channel(&h, N).unwrap(),
        &Recorded::new(band(), PERIODIC),
    )
    .unwrap_err();
    assert!(err.to_string().contains("2048"), "{err}");
    assert!(Conventional::single_channel(&h[..100], N).is_err());
}
