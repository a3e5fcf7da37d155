//! The `runner` binary: info, simulate, errors on stderr with exit codes.

use crate::cli_support;
use crate::support;

use std::path::Path;

use cli_support::{assert_fails, runner, text};
use runner_study::csv_io::Record;
use support::{Xml, probe_fmu, probe_rig};

#[test]
fn info_prints_description_capabilities_and_variables() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = probe_fmu(dir.path(), "probe.fmu", &Xml::default(), &[]);
    let out = runner(&[&"info", &fmu]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    for part in [
        "Model name:         Probe",
        "FMI version:        2.0",
        "GUID:               {probe-0001}",
        "Generation tool:    runner test harness",
        "binaries/linux64/probe.so (present)",
        "canInterpolateInputs                    yes",
        "Default experiment: start 0 s, stop 1 s, step 0.015625 s, tolerance -",
        "Variables (9):",
    ] {
        assert!(s.contains(part), "info output lacks {part:?}:\n{s}");
    }
    let row = s.lines().find(|l| l.trim_start().starts_with("gain")).unwrap();
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells, ["gain", "0", "parameter", "fixed", "Real", "1", "1"]);
    let row = s.lines().find(|l| l.trim_start().starts_with("integral")).unwrap();
    assert_eq!(row.split_whitespace().collect::<Vec<_>>(), ["integral", "21", "output", "continuous", "Real", "m.s"]);
}

#[test]
fn simulate_writes_the_response_csv() {
    let dir = tempfile::tempdir().unwrap();
    probe_fmu(dir.path(), "probe.fmu", &Xml::default(), &[]);
    let rig = probe_rig(dir.path(), "probe.fmu", &["echo", "steps"], "parameters: { gain: -2 }\n");
    let drive = dir.path().join("drive.csv");
    let rows: String = (0..16).map(|i| format!("{},{}\n", i as f64 / 64.0, (i as f64 * 0.3).sin())).collect();
    std::fs::write(&drive, format!("time,x [m]\n{rows}")).unwrap();
    let out_csv = dir.path().join("response.csv");
    let out = runner(&[&"simulate", &"--rig", &rig, &"--drive", &drive, &"--out", &out_csv]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let rec = Record::read(&out_csv).unwrap();
    assert_eq!(rec.names, ["echo", "steps"]);
    assert_eq!(rec.time.len(), 16);
    for i in 0..16 {
        assert!((rec.data[0][i] + 2.0 * (i as f64 * 0.3).sin()).abs() < 1e-12);
        assert_eq!(rec.data[1][i], i as f64);
    }
    // periodic mode with one lead-in period: the step counter shows the discarded period
    let out = runner(&[
        &"simulate",
        &"--rig",
        &rig,
        &"--drive",
        &drive,
        &"--out",
        &out_csv,
        &"--mode",
        &"periodic",
        &"--lead-in",
        &"1",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(Record::read(&out_csv).unwrap().data[1][0], 16.0);
}

#[test]
fn errors_go_to_stderr_with_causes_and_exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    probe_fmu(dir.path(), "probe.fmu", &Xml::default(), &[]);
    let drive = dir.path().join("drive.csv");
    std::fs::write(&drive, "time,x\n0,0\n0.015625,1\n0.03125,0\n").unwrap();
    let out_csv = dir.path().join("o.csv");

    let bad_rig = dir.path().join("bad.yaml");
    std::fs::write(&bad_rig, "fmu: probe.fmu\nsample_rate: 64\nrecord_lenght: 3\n").unwrap();
    let out = runner(&[&"simulate", &"--rig", &bad_rig, &"--drive", &drive, &"--out", &out_csv]);
    assert_fails(&out, 1, &["error: ", "bad.yaml:3:1", "unknown field `record_lenght`"]);

    let missing = Path::new("/nonexistent/rig.yaml");
    let out = runner(&[&"simulate", &"--rig", &missing, &"--drive", &drive, &"--out", &out_csv]);
    assert_fails(&out, 1, &["error: /nonexistent/rig.yaml: No such file"]);

    let warning = probe_rig(dir.path(), "probe.fmu", &["echo"], "parameters: { warn_step: 1 }\n");
    let out = runner(&[&"simulate", &"--rig", &warning, &"--drive", &drive, &"--out", &out_csv]);
    assert!(out.status.success(), "a warning does not stop the run: {}", text(&out.stderr));
    let err = text(&out.stderr);
    for part in [
        "FMU 'probe.fmu' fmi2Warning [logStatusWarning]: step 1 was suspicious",
        "warning: FMU 'probe.fmu': fmi2DoStep returned fmi2Warning at t = 0.015625 s",
    ] {
        assert!(err.contains(part), "stderr lacks {part:?}: {err}");
    }

    let failing = probe_rig(dir.path(), "probe.fmu", &["echo"], "parameters: { error_step: 1 }\n");
    let out = runner(&[&"simulate", &"--rig", &failing, &"--drive", &drive, &"--out", &out_csv]);
    assert_fails(&out, 3, &["FMU 'probe.fmu': fmi2DoStep failed at t = 0.015625 s"]);

    let wrong_col = dir.path().join("wrong.csv");
    std::fs::write(&wrong_col, "time,xx\n0,0\n0.015625,1\n").unwrap();
    let ok_rig = probe_rig(dir.path(), "probe.fmu", &["echo"], "");
    let out = runner(&[&"simulate", &"--rig", &ok_rig, &"--drive", &wrong_col, &"--out", &out_csv]);
    assert_fails(&out, 1, &["wrong.csv:1", "column 'xx' is not a drive channel", "did you mean 'x'?"]);

    let out = runner(&[&"simulate", &"--rig", &ok_rig]);
    assert_eq!(out.status.code(), Some(2));
    let out = runner(&[&"simulate", &"--help"]);
    assert!(out.status.success() && text(&out.stdout).contains("--lead-in"));
}
