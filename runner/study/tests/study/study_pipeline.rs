//! The study layer on the native Duffing plant, as the CLI and the rhai engine use it:
//! target → build_strategy → the executor with progress / resumed → report, on the 1 × 1 rig.

use runner_core::RunMode;
use runner_core::System;
use runner_core::iterate::{IterationConfig, RunRecord};
use runner_core::signal::Band;
use runner_native::NativeSystem;
use runner_study::records::{Recording, iterate_recorded};
use runner_study::study::{
    Method, ReportChannel, StudyReport, StudySetup, build_strategy, make_target, write_study_report,
};

const FS: f64 = 64.0;
const N: usize = 2048;
const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };

fn rig(kp: f64) -> NativeSystem<duffing::Duffing> {
    NativeSystem::<duffing::Duffing>::new(FS, &[("kp", kp)], &["drive"], &["y"]).unwrap()
}

#[test]
fn sysid_study_with_progress_resume_and_report() {
    let band = Band::new(0.1, 5.0).unwrap();
    let mut sys = rig(0.4);
    assert_eq!(sys.sample_rate(), FS);
    let target = make_target(&mut sys, N, band, 1.0, 1, PERIODIC).unwrap().response;
    let setup = StudySetup::paper(Method::Sysid, band, PERIODIC, 1.0);
    assert_eq!(setup.frf_rms, 0.1);
    let mut built = build_strategy(&mut sys, N, &setup).unwrap();
    let ident = built.identification.as_ref().unwrap();
    assert_eq!(ident.frequency_hz, Some(45.0 / 32.0), "1.4 Hz moved to bin 45: whole periods");
    let a = &ident.polynomial(0, 0).unwrap().coefficients;
    assert!((a[3] / 0.4 - 1.0).abs() < 0.03 && a[0].abs() < 0.01 && a[2].abs() < 0.01, "{a:?}");

    let dir = tempfile::tempdir().unwrap();
    let mut cfg = IterationConfig::new(band, PERIODIC);
    cfg.tolerance = 0.0;
    let records = (dir.path(), &Recording::default());
    let mut seen: Vec<RunRecord> = Vec::new();
    let mut on_run = |r: &RunRecord| seen.push(r.clone());
    let out =
        iterate_recorded(&mut sys, &target, built.strategy.as_mut(), &cfg, records, false, Some(&mut on_run)).unwrap();
    assert_eq!(
        seen.iter().map(|r| (r.run, r.error)).collect::<Vec<_>>(),
        out.runs.iter().map(|r| (r.run, r.error)).collect::<Vec<_>>()
    );
    assert!(out.runs[8].error < 0.002, "run 9: {}", out.runs[8].error);

    // Resume replays the 9 recorded runs through the callback and runs nothing new.
    let mut rebuilt = build_strategy(&mut rig(0.4), N, &setup).unwrap();
    let mut replayed = 0;
    let mut count = |_: &RunRecord| replayed += 1;
    let mut system = rig(0.4);
    let again =
        iterate_recorded(&mut system, &target, rebuilt.strategy.as_mut(), &cfg, records, true, Some(&mut count))
            .unwrap();
    assert_eq!(replayed, 9);
    assert_eq!(again.best_drive, out.best_drive);

    let drives = [ReportChannel { name: "drive", unit: Some("m") }];
    let responses = [ReportChannel { name: "y", unit: Some("m") }];
    let report = write_study_report(
        dir.path(),
        &StudyReport {
            title: "native sysid",
            configuration: vec![("rig".into(), "native Duffing k' = 0.4".into())],
            outcome: &out,
            drives: &drives,
            responses: &responses,
            target: &target,
            sample_rate: FS,
            window_s: (0.0, 8.0),
            built: &built,
            frf_description: "10 periodic frames at drive rms 0.1",
            linear: None,
            mass: Some(100.0),
            fmu_name: "native",
            fmu_guid: "-",
        },
    )
    .unwrap();
    let html = std::fs::read_to_string(report).unwrap();
    // convergence, FRF, nonlinearity, the response and the drive.
    assert_eq!(html.matches("<figure").count(), 5);
    assert!(html.contains("k [N/m]") && html.contains("a3"));
}
