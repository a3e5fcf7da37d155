//! `runner iterate --method sysid --sysid-rate-of <channel>` on the quarter car FMU
//! (models/quarter_car.yaml, built by `cargo run --release -p fmu-pack -- quarter_car`): the
//! transformed-coordinate sysid (travel and travel rate) converges where the default static
//! polynomials diverge, and an unknown channel is refused by name.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().join("models")
}

fn runner(args: &[&dyn AsRef<std::ffi::OsStr>]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_runner")).args(args.iter().map(|a| a.as_ref())).output().unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The error % column of convergence.csv, run 0 first.
fn convergence(dir: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join("convergence.csv")).unwrap();
    text.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect()
}

/// Measured at road rms 5 mm, run 9: 2.51% with `--sysid-rate-of travel`; the static default
/// diverges (280% at run 2, stopped by the divergence guard).
#[test]
fn rate_coordinates_on_the_quarter_car_rig() {
    if !models().join("quarter_car.fmu").exists() {
        eprintln!("SKIPPED: models/quarter_car.fmu not built (run `cargo run --release -p fmu-pack -- quarter_car`)");
        return;
    }
    let rig = models().join("quarter_car.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("road.csv");
    let out = runner(&[&"target", &"--rig", &rig, &"--band", &"0.5:15", &"--rms", &"0.005", &"--out", &target]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let iterate = |extra: &[&str], out: &Path| {
        let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![
            &"iterate",
            &"--rig",
            &rig,
            &"--target",
            &target,
            &"--band",
            &"0.5:15",
            &"--fit-num",
            &"4",
            &"--fit-den",
            &"4",
            &"--method",
            &"sysid",
            &"--tol",
            &"0",
            &"--out",
            &out,
        ];
        args.extend(extra.iter().map(|a| a as &dyn AsRef<std::ffi::OsStr>));
        runner(&args)
    };
    let rate = dir.path().join("rate");
    let done = iterate(&["--sysid-rate-of", "travel"], &rate);
    assert!(done.status.success(), "{}", text(&done.stderr));
    let e = convergence(&rate);
    assert!(e[9] < 3.0, "run 9 with travel-rate coordinates: {e:?}");
    let report = std::fs::read_to_string(rate.join("report.html")).unwrap();
    assert!(report.contains("d/dt travel"), "the report names the structure");
    let stat = dir.path().join("static");
    let done = iterate(&[], &stat);
    assert!(done.status.success(), "{}", text(&done.stderr));
    let e = convergence(&stat);
    assert!(e.len() < 10 || e[9] > 10.0, "measured: the static polynomials diverge: {e:?}");
    let bad = iterate(&["--sysid-rate-of", "wheel"], &dir.path().join("bad"));
    assert_eq!(bad.status.code(), Some(1));
    let err = text(&bad.stderr);
    assert!(err.contains("--sysid-rate-of") && err.contains("'wheel'"), "{err}");
}
