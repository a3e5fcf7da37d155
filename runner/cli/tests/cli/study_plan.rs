//! One study plan: `runner iterate` and rhai's `study` given the same options plan and execute
//! the same study, so their run records, best drives and manifests' settings are byte-identical;
//! on a one-channel and on a two-channel rig.

use crate::cli_support;
use cli_support::*;

use std::path::Path;

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The manifest without the lines that name where the target came from.
fn settings(dir: &Path) -> String {
    read(&dir.join("manifest.yaml"))
        .lines()
        .filter(|l| !l.contains("source:") && !l.contains("path:"))
        .collect::<Vec<_>>()
        .join("\n")
}

fn same_study(rig: &str, target_args: &[&str], cli_options: &[&str], script_options: &str, files: &[&str]) {
    let rig = models().join(rig);
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("t.csv");
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![&"target", &"--rig", &rig, &"--out", &target];
    for a in target_args {
        args.push(a);
    }
    succeed(runner(&args));
    let cli = dir.path().join("cli");
    let code = iterate(&rig, &target, &cli, cli_options).status.code();
    let script = dir.path().join("study.rhai");
    std::fs::write(
        &script,
        format!(
            "let r = rig({rig:?});
             let t = read_record({target:?});
             let d = read_record({drive:?});
             let target = if r.responses.len() == 1 {{ t[r.responses[0]] }} else {{ t }};
             let drive = if r.drives.len() == 1 {{ d[r.drives[0]] }} else {{ d }};
             let out = study(r, target, #{{ {script_options}, target_drive: drive, dir: \"rhai\" }});
             print(`outcome=${{out.outcome}}`);",
            drive = dir.path().join("t.drive.csv"),
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = runner(&[&"run", &script, &"--out", &out]);
    let stdout = succeed(o);
    assert!(stdout.contains("outcome="), "{stdout}");
    let rhai = out.join("rhai");
    assert!(code.is_some());
    for f in files {
        assert_eq!(read(&cli.join(f)), read(&rhai.join(f)), "{f} differs between runner iterate and study()");
    }
    assert_eq!(settings(&cli), settings(&rhai), "manifest settings differ");
}

#[test]
fn cli_and_rhai_run_one_plan_on_the_duffing_rig() {
    if !built("duffing") {
        return;
    }
    same_study(
        "duffing.yaml",
        &[],
        &["--method", "sysid", "--runs", "4", "--noise", "0.02"],
        "method: \"sysid\", runs: 4, noise: 0.02",
        &["convergence.csv", "drive_001.csv", "drive_004.csv", "response_004.csv", "best_drive.csv"],
    );
}

#[test]
fn cli_and_rhai_run_one_plan_on_the_two_actuator_rig() {
    if !built("two_actuator") {
        return;
    }
    same_study(
        "two_actuator.yaml",
        &["--band", "0.1:6", "--rms", "0.03"],
        &["--band", "0.1:6", "--method", "broyden", "--runs", "3", "--line-search"],
        "method: \"broyden\", band: [0.1, 6.0], runs: 3, line_search: true",
        &["convergence.csv", "drive_001.csv", "drive_003.csv", "response_003.csv"],
    );
}

/// `frf_frame_len` is the CLI's `--frf-frame-len`: a record four times the rig's, its FRF from
/// frames of the rig's length, the same records and manifest settings (frame length included).
#[test]
fn cli_and_rhai_measure_the_frf_in_the_same_short_frames() {
    if !built("two_actuator") {
        return;
    }
    same_study(
        "two_actuator.yaml",
        &["--band", "0.1:6", "--rms", "0.03", "--record-length", "8192"],
        &["--band", "0.1:6", "--method", "conventional", "--runs", "3", "--frf-frame-len", "2048"],
        "method: \"conventional\", band: [0.1, 6.0], runs: 3, frf_frame_len: 2048",
        &["convergence.csv", "drive_001.csv", "drive_003.csv", "response_003.csv", "frf_spectra.json"],
    );
}

/// `ident_frame_len` is the CLI's `--ident-frame-len`: sysid on a record four times the rig's,
/// identified on records of the rig's length, the same records, kept identification response
/// and manifest settings.
#[test]
fn cli_and_rhai_identify_on_the_same_short_records() {
    if !built("two_actuator") {
        return;
    }
    same_study(
        "two_actuator.yaml",
        &["--band", "0.1:6", "--rms", "0.03", "--record-length", "8192"],
        &[
            "--band",
            "0.1:6",
            "--method",
            "sysid",
            "--runs",
            "3",
            "--frf-frame-len",
            "2048",
            "--ident-frame-len",
            "2048",
        ],
        "method: \"sysid\", band: [0.1, 6.0], runs: 3, frf_frame_len: 2048, ident_frame_len: 2048",
        &["convergence.csv", "drive_001.csv", "drive_003.csv", "response_003.csv", "ident_response.csv"],
    );
}

/// The building blocks and the whole study agree: on the Duffing rig `iterate(r, target,
/// inverse(measure_frf(r, ...).frf))` (1/H2 of the one-channel spectra) and `study(r, target,
/// #{ method: "inverse" })` (the 1 × 1 FRF matrix's Sxy Syy⁺) give the same errors to 1e-9
/// relative (the two FRF measurements differ in FFT arithmetic only).
#[test]
fn rhai_inverse_on_one_channel_equals_the_studys() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("inverse.rhai");
    std::fs::write(
        &script,
        format!(
            "let r = rig({:?});
             let drive = band_noise(r, #{{ rms: 1.0, seed: 1 }});
             let target = simulate(r, drive, #{{ mode: \"periodic\", lead_in: 2 }});
             let f = measure_frf(r, #{{ rms: 1.0, seed: 1000 }});
             let a = iterate(r, target, inverse(f.frf), #{{ band: [0.1, 5.0], runs: 4, tol: 0.0, dir: \"blocks\" }});
             let b = study(r, target, #{{ method: \"inverse\", target_drive: drive, runs: 4, tol: 0.0, dir: \"study\" }});
             print(`blocks=${{a.errors}}`);
             print(`study=${{b.errors}}`);",
            models().join("duffing.yaml")
        ),
    )
    .unwrap();
    let stdout = succeed(runner(&[&"run", &script, &"--out", &dir.path().join("out")]));
    let errors = |key: &str| -> Vec<f64> {
        let line = stdout.lines().find(|l| l.starts_with(key)).unwrap_or_else(|| panic!("{stdout}"));
        line[key.len()..].trim_matches(|c| c == '[' || c == ']').split(',').map(|v| v.trim().parse().unwrap()).collect()
    };
    let (a, b) = (errors("blocks="), errors("study="));
    println!("inverse: blocks {a:?}, study {b:?}");
    assert_eq!(a.len(), 5);
    assert!(a[4] < 200.0, "{a:?}");
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-9 * x, "{a:?} vs {b:?}");
    }
}
