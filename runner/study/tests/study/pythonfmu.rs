//! A third-party FMU: the pythonfmu HardeningOscillator (tests/python/hardening_oscillator.py),
//! run through the simulation service with its own rig file (models/hardening_oscillator.yaml)
//! and compared with an independent numpy integration (tests/python/oscillator_reference.py).
//!
//! Needs the test venv (`bash tests/setup.sh --python`); skipped with a message without it.

use crate::skip_support;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Command;

use runner_core::AppliedHold;
use runner_core::RunMode;
use runner_core::System;
use runner_rig::rig::Rig;
use runner_rig::simulate::FmuSystem;
use runner_study::csv_io::Record;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).unwrap().to_owned()
}

fn python() -> Option<PathBuf> {
    let p = root().join(".venv/bin/python");
    p.exists().then_some(p)
}

fn run(cmd: &mut Command) {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// pythonfmu binaries do not link libpython: they expect the host process to provide Python's
/// symbols (as fmpy's Python process does). A Rust host loads libpython globally first; from the
/// command line, `LD_PRELOAD=.../libpython3.X.so runner simulate ...` does the same.
fn preload_libpython(python: &Path) {
    let out = Command::new(python)
        .args(["-c", "import os, sysconfig; print(os.path.join(sysconfig.get_config_var('LIBDIR'), sysconfig.get_config_var('LDLIBRARY')))"])
        .output()
        .unwrap();
    let lib = String::from_utf8(out.stdout).unwrap().trim().to_owned();
    // SAFETY: loading the interpreter library runs no code until pythonfmu's binary calls it.
    let handle = unsafe {
        libloading::os::unix::Library::open(
            Some(&lib),
            libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_GLOBAL,
        )
    }
    .unwrap_or_else(|e| panic!("cannot load {lib} for the pythonfmu FMU: {e}"));
    std::mem::forget(handle); // Python stays loaded for the life of the test process
}

#[test]
fn pythonfmu_oscillator_matches_numpy_reference() {
    let venv = python();
    let what = format!("no venv at {}/.venv", root().display());
    if !skip_support::available(venv.is_some(), &what, "run `bash tests/setup.sh --python`") {
        return;
    }
    let python = venv.expect("checked above");
    preload_libpython(&python);
    let dir = tempfile::tempdir().unwrap();
    run(Command::new(&python).arg(root().join("tests/python/build_pythonfmu.py")).arg("--dest").arg(dir.path()));
    let yaml = std::fs::read_to_string(root().join("models/hardening_oscillator.yaml")).unwrap();

    let fs = 50.0;
    let n = 500;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
    // bin frequencies (3, 7, 13 cycles per record), so the record is periodic
    let force: Vec<f64> = t
        .iter()
        .map(|&t| {
            0.9 * (2.0 * PI * 0.3 * t).sin()
                + 0.7 * (2.0 * PI * 0.7 * t + 1.0).sin()
                + 0.5 * (2.0 * PI * 1.3 * t + 2.0).sin()
        })
        .collect();
    let drive_csv = dir.path().join("drive.csv");
    Record { names: vec!["force".into()], units: vec![Some("N".into())], time: t.clone(), data: vec![force.clone()] }
        .write(&drive_csv)
        .unwrap();

    let mut responses = Vec::new();
    for (hold, applied) in [("auto", AppliedHold::ZeroOrderCompensated), ("zoh", AppliedHold::ZeroOrder)] {
        let rig_path = dir.path().join(format!("hardening_oscillator_{hold}.yaml"));
        let rig = Rig::parse(&rig_path, &yaml.replace("hold: auto", &format!("hold: {hold}"))).unwrap();
        let params: Vec<String> = rig
            .config
            .parameters
            .iter()
            .map(|(k, v)| match v {
                runner_rig::rig::StartValue::Number(x) => format!("{k}={x}"),
                runner_rig::rig::StartValue::Boolean(b) => format!("{k}={b}"),
            })
            .collect();
        let mut sys = FmuSystem::new(rig).unwrap();
        assert_eq!(sys.hold(), applied);
        let ours = sys.run(std::slice::from_ref(&force), RunMode::Transient).unwrap();

        let ref_csv = dir.path().join(format!("reference_{hold}.csv"));
        let mut cmd = Command::new(&python);
        cmd.arg(root().join("tests/python/oscillator_reference.py"))
            .arg("--drive")
            .arg(&drive_csv)
            .arg("--out")
            .arg(&ref_csv)
            .args(["--hold", hold]);
        for p in &params {
            cmd.args(["--param", p]);
        }
        run(&mut cmd);
        let reference = Record::read(&ref_csv).unwrap();
        assert_eq!(reference.names, ["displacement", "velocity"]);
        for (c, name) in ["displacement", "velocity"].iter().enumerate() {
            let scale = reference.data[c].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let err = ours[c].iter().zip(&reference.data[c]).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            eprintln!("hold {hold}, {name}: max |runner - numpy| = {err:.2e} (peak {scale:.3})");
            assert!(scale > 0.1, "{name} barely moved ({scale}); the comparison would prove nothing");
            assert!(err < 1e-7 * scale, "hold {hold}, {name}: runner and numpy differ by {err:e}");
        }
        responses.push(ours);
    }
    // the half-sample compensation matters: the two holds give visibly different responses
    let diff = responses[0][0].iter().zip(&responses[1][0]).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(diff > 1e-3, "compensated and plain zero-order hold agree to {diff}");
}
