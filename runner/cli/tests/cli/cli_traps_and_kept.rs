//! `runner iterate` on the bundled Duffing FMU with real files: the warnings for targets that
//! set traps (power outside the drive band, a record that does not wrap in periodic mode), the
//! band the target chooses when none is given, and FRFs kept and reused (`runner frf` →
//! `iterate --frf`, a resume reusing the study's own FRF and identification response).

use crate::cli_support;

use std::path::Path;

use cli_support::{assert_fails, built, convergence, exits, iterate, models, runner, succeed, text};

/// The paper's target (seed 1) with `extra`(t) added to it, written as `name` without a drive
/// beside it (it is no rig's response to a known drive).
fn target_with(dir: &Path, name: &str, extra: impl Fn(f64) -> f64) -> std::path::PathBuf {
    let base = dir.join("base.csv");
    if !base.exists() {
        succeed(runner(&[&"target", &"--rig", &models().join("duffing.yaml"), &"--seed", &"1", &"--out", &base]));
    }
    let text = std::fs::read_to_string(&base).unwrap();
    let mut lines = text.lines();
    let mut out = format!("{}\n", lines.next().unwrap());
    for line in lines {
        let (t, y) = line.split_once(',').unwrap();
        let (t, y): (f64, f64) = (t.parse().unwrap(), y.parse().unwrap());
        out.push_str(&format!("{t:e},{:e}\n", y + extra(t)));
    }
    let path = dir.join(name);
    std::fs::write(&path, out).unwrap();
    path
}

#[test]
fn power_outside_the_band_is_named_and_the_default_band_follows_the_target() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = models().join("duffing.yaml");
    let seven = target_with(dir.path(), "seven.csv", |t| 0.1 * (2.0 * std::f64::consts::PI * 7.0 * t).sin());
    let given =
        iterate(&rig, &seven, &dir.path().join("given"), &["--method", "sysid", "--band", "0.1:5", "--runs", "2"]);
    let err = text(&given.stderr);
    assert!(
        err.contains(
            "warning: 0.463% of the target's power lies outside the drive band 0.1–5 Hz (--band): unless the rig \
             makes it from the drive in the band (harmonics), the error cannot fall below about 6.80% (its square \
             root); 99.9% of the power lies in 0.1–7 Hz"
        ),
        "{err}"
    );
    assert!(text(&given.stdout).contains("drive band 0.1–5 Hz, given by --band"));
    // without --band the study takes the band the power lies in, and says so
    let chosen = iterate(&rig, &seven, &dir.path().join("chosen"), &["--method", "sysid", "--runs", "2"]);
    let out = text(&chosen.stdout);
    assert!(
        out.contains(
            "drive band 0.1–7 Hz, the band holding 99.9% of the target's power, rounded outwards (--band not given)"
        ),
        "{out}"
    );
    assert!(!text(&chosen.stderr).contains("outside the drive band"), "{}", text(&chosen.stderr));
    let report = std::fs::read_to_string(dir.path().join("given/report.html")).unwrap();
    assert!(report.contains("0.463% of the target&#39;s power") || report.contains("0.463% of the target's power"));
    // the paper's own target, its drive beside it: the drive's band 0.1–5 Hz, no warning
    let paper = iterate(&rig, &dir.path().join("base.csv"), &dir.path().join("paper"), &["--method", "sysid"]);
    assert!(
        text(&paper.stdout)
            .contains("drive band 0.1–5 Hz, the band holding 99.9% of the power of the drive that made the target"),
        "{}",
        text(&paper.stdout)
    );
    assert!(!text(&paper.stderr).contains("warning"), "{}", text(&paper.stderr));
}

#[test]
fn a_target_that_does_not_wrap_is_named_in_periodic_mode_only() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = models().join("duffing.yaml");
    let target = dir.path().join("transient.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"1", &"--mode", &"transient", &"--out", &target]));
    let periodic = iterate(&rig, &target, &dir.path().join("p"), &["--method", "conventional", "--runs", "1"]);
    let err = text(&periodic.stderr);
    assert!(
        err.contains("warning: the target's channel y does not wrap around: continuing its last samples misses its first by 11.8 × its rms change of slope per sample"),
        "{err}"
    );
    assert!(err.contains("give a target of whole periods or --mode transient"), "{err}");
    let transient = iterate(
        &rig,
        &target,
        &dir.path().join("t"),
        &["--method", "conventional", "--runs", "1", "--mode", "transient"],
    );
    assert!(!text(&transient.stderr).contains("does not wrap"), "{}", text(&transient.stderr));
}

#[test]
fn an_frf_from_runner_frf_is_reused_and_one_from_elsewhere_refused() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = models().join("duffing.yaml");
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"1", &"--out", &target]));
    let table = dir.path().join("low.csv");
    let shown = succeed(runner(&[&"frf", &"--rig", &rig, &"--rms", &"0.1", &"--out", &table]));
    let spectra = dir.path().join("low.frf.json");
    assert!(shown.contains("low.frf.json (iterate --frf reuses it)"), "{shown}");
    let out = dir.path().join("reused");
    let spectra_arg = spectra.to_str().unwrap();
    exits(iterate(&rig, &target, &out, &["--method", "sysid", "--frf", spectra_arg]), 0);
    let manifest = std::fs::read_to_string(out.join("manifest.yaml")).unwrap();
    assert!(manifest.contains("frf:") && manifest.contains("low.frf.json"), "{manifest}");
    assert!(!manifest.contains("frf_seed"), "no FRF was measured: {manifest}");
    assert!(!out.join("frf_spectra.json").exists(), "the given FRF stays where it is");
    // the same file gives the same study
    let again = dir.path().join("again");
    exits(iterate(&rig, &target, &again, &["--method", "sysid", "--frf", spectra_arg]), 0);
    assert_eq!(convergence(&out), convergence(&again));

    assert_fails(
        &iterate(
            &rig,
            &target,
            &dir.path().join("x"),
            &["--method", "sysid", "--frf", spectra_arg, "--frf-frames", "4"],
        ),
        1,
        &["--frf-frames does not apply: --frf gives the FRF, none is measured"],
    );
    let narrow =
        iterate(&rig, &target, &dir.path().join("y"), &["--method", "sysid", "--frf", spectra_arg, "--band", "0.1:8"]);
    assert_fails(
        &narrow,
        1,
        &["low.frf.json: measured over 0.1–5 Hz, which does not cover the study's drive band 0.1–8 Hz"],
    );
    let text_of = std::fs::read_to_string(&spectra).unwrap();
    let guid = text_of.split("\"fmu_guid\":\"").nth(1).unwrap().split('"').next().unwrap();
    let foreign = dir.path().join("foreign.frf.json");
    std::fs::write(&foreign, text_of.replace(guid, "{00000000-0000-0000-0000-000000000000}")).unwrap();
    assert_fails(
        &iterate(&rig, &target, &dir.path().join("z"), &["--method", "sysid", "--frf", foreign.to_str().unwrap()]),
        1,
        &[
            "--frf",
            "foreign.frf.json: measured on FMU 'Duffing' (GUID {00000000-0000-0000-0000-000000000000}), but the rig's FMU is",
        ],
    );
    let renamed = dir.path().join("renamed.frf.json");
    std::fs::write(&renamed, text_of.replace("\"name\":\"y\"", "\"name\":\"z\"")).unwrap();
    assert_fails(
        &iterate(&rig, &target, &dir.path().join("w"), &["--method", "sysid", "--frf", renamed.to_str().unwrap()]),
        1,
        &["renamed.frf.json: its response channels are z [m], the rig's are y [m]"],
    );
}

#[test]
fn a_resume_reuses_the_kept_frf_and_identification_and_matches_the_uninterrupted_study() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = models().join("duffing.yaml");
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"1", &"--out", &target]));
    let (cut, whole) = (dir.path().join("cut"), dir.path().join("whole"));
    let sysid = ["--method", "sysid", "--tol", "0"];
    exits(iterate(&rig, &target, &whole, &[&sysid[..], &["--runs", "6"]].concat()), 5);
    exits(iterate(&rig, &target, &cut, &[&sysid[..], &["--runs", "3"]].concat()), 5);
    for kept in ["frf_spectra.json", "ident_response.csv", "model.json"] {
        assert!(cut.join(kept).exists(), "{kept} kept");
    }
    let model = std::fs::read_to_string(cut.join("model.json")).unwrap();
    assert!(model.contains("\"frf_fit\"") && model.contains("\"coefficients\""), "{model}");
    exits(iterate(&rig, &target, &cut, &[&sysid[..], &["--runs", "6", "--resume"]].concat()), 5);
    assert_eq!(convergence(&cut), convergence(&whole), "the resumed study is the uninterrupted one");
    let manifest = std::fs::read_to_string(cut.join("manifest.yaml")).unwrap();
    assert!(manifest.contains("- the FRF kept in frf_spectra.json"), "{manifest}");
    assert!(manifest.contains("- the identification response kept in ident_response.csv"), "{manifest}");
    // what is kept is what the resume uses: a damaged file is named, not measured around
    std::fs::write(cut.join("frf_spectra.json"), "{}").unwrap();
    assert_fails(
        &iterate(&rig, &target, &cut, &[&sysid[..], &["--runs", "7", "--resume"]].concat()),
        1,
        &["frf_spectra.json", "not an FRF spectra file"],
    );
}
