//! `runner iterate` exits with its outcome (README, "Exit codes") on the bundled Duffing FMU:
//! 0 converged, 5 runs used up, 6 diverged, 7 the rig refused a drive, 3 the FMU failed. A study
//! whose runs are all worse than the zero drive says so and writes no best drive.

use crate::cli_support;

use std::path::{Path, PathBuf};

use cli_support::{built, iterate, models, runner, succeed, text};
use runner_study::exit;

/// A copy of models/duffing.yaml in `dir` with `kp` and the drive limits `limits`.
fn duffing(dir: &Path, name: &str, kp: &str, limits: &str) -> PathBuf {
    let original = std::fs::read_to_string(models().join("duffing.yaml")).unwrap();
    let (fmu, limits_line) = ("fmu: duffing.fmu", "limits: { peak: 10.0, rate: 200.0 }");
    assert!([fmu, limits_line, "kp: 0.4"].iter().all(|l| original.contains(l)), "models/duffing.yaml changed");
    let text = original
        .replace(fmu, &format!("fmu: {}", models().join("duffing.fmu").display()))
        .replace("kp: 0.4", &format!("kp: {kp}"))
        .replace(limits_line, &format!("limits: {limits}"));
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Asserts the exit code and that stdout contains every one of `parts`; returns stdout.
fn outcome(out: std::process::Output, code: i32, parts: &[&str]) -> String {
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(code), "stdout: {stdout}\nstderr: {}", text(&out.stderr));
    for p in parts {
        assert!(stdout.contains(p), "stdout lacks {p:?}:\n{stdout}");
    }
    stdout
}

#[test]
fn the_exit_code_tells_converged_runs_used_up_diverged_and_refused_apart() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = duffing(dir.path(), "duffing.yaml", "0.4", "{ peak: 10.0, rate: 200.0 }");
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"1", &"--out", &target]));
    let out = dir.path().join("study");
    let best = |f: &str| out.join(f).exists();

    // sysid reaches 0.1% by run 6 (README: 0.064%).
    outcome(
        iterate(&rig, &target, &out, &["--method", "sysid"]),
        exit::SUCCESS,
        &["converged: the error fell below the tolerance (6 runs completed); best run 6 at 0.06"],
    );
    assert!(best("best_drive.csv") && best("best_drive.drv"));
    outcome(
        iterate(&rig, &target, &out, &["--method", "sysid", "--runs", "2"]),
        exit::RUNS_USED_UP,
        &["runs used up: the tolerance was not reached (2 runs completed); best run 2 at 1.00"],
    );

    // Conventional at k' = 0.4, λ = 0.5 (paper Fig. 4): 127.6, 130.0, 127.2, 134.7, 148.7, 171.4%.
    // (Another study may not reuse the sysid study's directory: tests/cli_manifest.rs.)
    let out = dir.path().join("conventional");
    let best = |f: &str| out.join(f).exists();
    let stdout = outcome(
        iterate(&rig, &target, &out, &["--method", "conventional"]),
        exit::DIVERGED,
        &[
            "diverged: the error grew 3 runs in a row (6 runs completed). No run beat the zero drive (100% error): \
             the least bad, run 3, is at 127.2",
            "no best drive is written",
            "exit code 6",
        ],
    );
    assert!(!stdout.contains("best drive ->"), "{stdout}");
    assert!(!best("best_drive.csv") && !best("best_drive.drv"), "a worse-than-zero drive is no result");
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains("No run beat the zero drive") && report.contains("worse than the zero drive"));

    // Broyden without the guard grows until the periodic wrap breaks the rate limit at run 9.
    outcome(
        iterate(
            &rig,
            &target,
            &dir.path().join("broyden"),
            &["--method", "broyden", "--runs", "15", "--tol", "0", "--divergence-runs", "100"],
        ),
        exit::DRIVE_REFUSED,
        &["drive refused: the rig refused the drive of run 9: drive channel 'drive'", "beyond the rate limit 200"],
    );
}

/// A softening spring (k' = −0.1) with no practical drive limit: conventional iteration at
/// λ = 1.8 overshoots until the plant runs away and the FMU reports a non-finite state at run 8.
#[test]
fn an_fmu_failure_mid_iteration_exits_3_with_the_best_drive_so_far() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = duffing(dir.path(), "soft.yaml", "-0.1", "{ peak: 1000.0 }");
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"1", &"--rms", &"0.35", &"--out", &target]));
    let out = dir.path().join("soft");
    let options = [
        "--method",
        "conventional",
        "--gain",
        "1.8",
        "--frf-rms",
        "0.05",
        "--tol",
        "0",
        "--divergence-runs",
        "100",
        "--band",
        "0.1:5",
    ];
    outcome(
        iterate(&rig, &target, &out, &[&options[..], &["--runs", "30"]].concat()),
        exit::FMU_FAILED,
        &["FMU failed: run 8: FMU 'duffing.fmu': fmi2DoStep failed", "non-finite", "best run 1 at 26.6"],
    );
    assert!(out.join("best_drive.drv").exists(), "run 1 beat the zero drive");
    assert_eq!(cli_support::convergence(&out).len(), 8, "runs 0–7 recorded");
}
