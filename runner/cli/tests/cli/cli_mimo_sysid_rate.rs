//! `runner iterate --method sysid --sysid-rate-of <channel>` on the quarter car FMU
//! (models/quarter_car.yaml, built by `cargo run --release -p fmu-pack -- quarter_car`): the
//! transformed-coordinate sysid (travel and travel rate) converges where the default static
//! polynomials diverge, and an unknown channel is refused by name.

use crate::cli_support;

use std::path::Path;

use cli_support::{built, convergence, exits, iterate, models, runner, text};
use runner_study::exit;

/// Measured at road rms 5 mm, run 9: 2.51% with `--sysid-rate-of travel`; the static default
/// diverges (280% at run 2, stopped by the divergence guard).
#[test]
fn rate_coordinates_on_the_quarter_car_rig() {
    if !built("quarter_car") {
        return;
    }
    let rig = models().join("quarter_car.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("road.csv");
    let out = runner(&[&"target", &"--rig", &rig, &"--band", &"0.5:15", &"--rms", &"0.005", &"--out", &target]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let sysid = |extra: &[&str], out: &Path| {
        let fixed = ["--band", "0.5:15", "--fit-num", "4", "--fit-den", "4", "--method", "sysid", "--tol", "0"];
        iterate(&rig, &target, out, &[&fixed[..], extra].concat())
    };
    let rate = dir.path().join("rate");
    exits(sysid(&["--sysid-rate-of", "travel"], &rate), exit::RUNS_USED_UP);
    let e = convergence(&rate);
    assert!(e[9] < 3.0, "run 9 with travel-rate coordinates: {e:?}");
    let report = std::fs::read_to_string(rate.join("report.html")).unwrap();
    assert!(report.contains("d/dt travel"), "the report names the structure");
    let stat = dir.path().join("static");
    exits(sysid(&[], &stat), exit::DIVERGED);
    let e = convergence(&stat);
    assert!(e.len() < 10 || e[9] > 10.0, "measured: the static polynomials diverge: {e:?}");
    let bad = sysid(&["--sysid-rate-of", "wheel"], &dir.path().join("bad"));
    assert_eq!(bad.status.code(), Some(1));
    let err = text(&bad.stderr);
    assert!(err.contains("--sysid-rate-of") && err.contains("'wheel'"), "{err}");
}
