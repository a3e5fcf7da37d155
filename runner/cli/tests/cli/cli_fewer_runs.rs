//! The fewer-runs methods through `runner iterate` on the bundled Duffing FMU (k′ = 0.4, seed 1):
//! `--method hybrid --adaptive-gain` reaches 0.2% in 3 runs where sysid needs 5, the manifest
//! records the gain's policy and update, a resume with another one is refused by the field's
//! name and the same study resumes to the records of one uninterrupted study.

use crate::cli_support;

use std::path::Path;

use cli_support::{assert_fails, built, convergence, exits, iterate, models, runner, succeed};

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(file).display()))
}

#[test]
fn hybrid_with_a_gain_per_band_reaches_the_tolerance_in_three_runs_and_resumes_exactly() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = models().join("duffing.yaml");
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"1", &"--out", &target]));

    // The population (README, "Fewer runs"): sysid 5 runs to 0.2% (median of 30), hybrid with a
    // gain per band 3. Seed 1 is one of them.
    let sysid = dir.path().join("sysid");
    exits(iterate(&rig, &target, &sysid, &["--method", "sysid", "--tol", "2e-3"]), 0);
    let fast = dir.path().join("fast");
    let options = ["--method", "hybrid", "--adaptive-gain", "--tol", "2e-3"];
    exits(iterate(&rig, &target, &fast, &options), 0);
    let (slow, quick) = (convergence(&sysid), convergence(&fast));
    println!("sysid {slow:?}\nhybrid + adaptive {quick:?}");
    assert_eq!(quick.len(), 4, "3 runs to 0.2%: {quick:?}");
    assert!(slow.len() > quick.len(), "{slow:?}");
    let manifest = read(&fast, "manifest.yaml");
    for part in ["method: hybrid", "adaptive_gain:", "bands: 6", "max_gain: 1.0"] {
        assert!(manifest.contains(part), "manifest lacks {part:?}:\n{manifest}");
    }
    assert!(!manifest.contains("continuation") && !manifest.contains("band_limited_update"), "{manifest}");
    let report = read(&fast, "report.html");
    assert!(report.contains("adaptive gain in 6 bands"), "the report names the gain's policy");
    // model.json keeps the identified q and, for the hybrid, the q its last step used: refitted
    // to the identification's points and those of its 3 runs.
    let model = |dir: &Path| -> serde_json::Value { serde_json::from_str(&read(dir, "model.json")).unwrap() };
    assert!(model(&sysid).get("nonlinearity_refitted").is_none(), "sysid keeps the identified q");
    let hybrid = model(&fast);
    let refitted = &hybrid["nonlinearity_refitted"];
    assert_eq!(refitted["runs"], 3, "{refitted}");
    let coefficients = |v: &serde_json::Value| v[0]["coefficients"].as_array().unwrap().clone();
    let (identified, last) = (coefficients(&hybrid["nonlinearity"]), coefficients(&refitted["polynomials"]));
    assert_eq!((identified.len(), last.len()), (4, 4), "cubics: {identified:?} {last:?}");
    assert_ne!(identified, last, "the refits moved q");
    assert!(report.contains("q after its last refit") && report.contains("its first 3 run(s)"), "the report shows it");
    assert!(!read(&sysid, "report.html").contains("after its last refit"));

    // A resume with another gain policy or update is another study.
    let cut = dir.path().join("cut");
    let all = ["--method", "hybrid", "--adaptive-gain", "--band-limited-update", "--tol", "0"];
    exits(iterate(&rig, &target, &cut, &[&all[..], &["--runs", "3"]].concat()), 5);
    let shown = cut.join("manifest.yaml").display().to_string();
    assert_fails(
        &iterate(
            &rig,
            &target,
            &cut,
            &["--method", "hybrid", "--band-limited-update", "--tol", "0", "--runs", "6", "--resume"],
        ),
        1,
        &[&format!("adaptive_gain differs: {shown} says")],
    );
    assert_fails(
        &iterate(
            &rig,
            &target,
            &cut,
            &["--method", "hybrid", "--adaptive-gain", "--tol", "0", "--runs", "6", "--resume"],
        ),
        1,
        &["band_limited_update differs: ", "says true, this study is absent"],
    );
    // The same study resumes bit for bit: the refits, corrections and band gains replay.
    let whole = dir.path().join("whole");
    exits(iterate(&rig, &target, &whole, &[&all[..], &["--runs", "6"]].concat()), 5);
    exits(iterate(&rig, &target, &cut, &[&all[..], &["--runs", "6", "--resume"]].concat()), 5);
    assert_eq!(read(&cut, "convergence.csv"), read(&whole, "convergence.csv"));
    assert_eq!(read(&cut, "drive_006.csv"), read(&whole, "drive_006.csv"));
    assert_eq!(read(&cut, "model.json"), read(&whole, "model.json"), "the resumed refits end at the same q");
    assert_eq!(model(&whole)["nonlinearity_refitted"]["runs"], 6);

    // Two gain policies at once are refused before anything runs.
    let out =
        iterate(&rig, &target, &dir.path().join("both"), &["--method", "sysid", "--line-search", "--adaptive-gain"]);
    assert_fails(&out, 2, &["--line-search", "--adaptive-gain"]);
    let out = iterate(&rig, &target, &dir.path().join("zero"), &["--method", "sysid", "--continuation", "0"]);
    assert_fails(&out, 1, &["--continuation must be at least 1"]);
}

/// Sysid on a record from rest with `--settling-tail`: its circulant model no longer wraps the
/// record's end onto its start, so it converges where plain sysid levels off (seed 1 at run 9:
/// 0.011% against 0.41%; 30 of 30 targets reach 0.5% against 6, README "Fewer runs").
#[test]
fn sysid_with_the_settling_tail_converges_on_a_record_from_rest() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = models().join("duffing.yaml");
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--mode", &"transient", &"--seed", &"1", &"--out", &target]));
    let transient = ["--method", "sysid", "--mode", "transient", "--tol", "0"];
    let (plain, tail) = (dir.path().join("plain"), dir.path().join("tail"));
    exits(iterate(&rig, &target, &plain, &transient), 5);
    exits(iterate(&rig, &target, &tail, &[&transient[..], &["--settling-tail"]].concat()), 5);
    let (a, b) = (convergence(&plain), convergence(&tail));
    println!("sysid {a:?}\nsysid + settling tail {b:?}");
    let (last_a, last_b) = (a[a.len() - 1], b[b.len() - 1]);
    assert!(last_a > 0.2 && last_b < 0.05, "run 9: {last_a}% without the tail, {last_b}% with it");
    // with the tail every run gains: no plateau (each error below 0.8 × the one before)
    assert!(b.windows(2).skip(1).all(|w| w[1] < 0.8 * w[0]), "{b:?}");
    assert!(read(&tail, "manifest.yaml").contains("settling_tail: true"));
    assert!(
        read(&tail, "report.html").contains("settling tail") && !read(&plain, "report.html").contains("settling tail")
    );
    assert!(!read(&plain, "manifest.yaml").contains("settling_tail"));
    // a resume without it is another study, refused by the field's name
    assert_fails(
        &iterate(&rig, &target, &tail, &[&transient[..], &["--runs", "10", "--resume"]].concat()),
        1,
        &["settling_tail differs"],
    );
    // where it would change nothing, it is refused by name
    for (options, why) in [
        (&["--method", "sysid"][..], "--mode transient"),
        (&["--method", "inverse", "--mode", "transient"][..], "inverts the raw FRF bins"),
        (&["--method", "hybrid", "--mode", "transient"][..], "hybrid method extends every record"),
        (&["--method", "sysid", "--mode", "transient", "--sysid-rate-of", "y"][..], "--sysid-rate-of"),
    ] {
        let out = iterate(&rig, &target, &dir.path().join("refused"), &[options, &["--settling-tail"]].concat());
        assert_fails(&out, 1, &["--settling-tail does not apply", why]);
    }
}

/// The FRF strategies take the same tail: on the two-actuator rig from rest (target seed 1,
/// 0.1–6 Hz, rms 0.03), conventional at run 9 falls from 0.45% to 0.057% and keeps halving, and
/// Broyden (whose update also needs the tail's transpose) from 0.24% to 0.095%.
#[test]
fn conventional_and_broyden_take_the_settling_tail_on_a_two_channel_rig() {
    if !built("two_actuator") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = models().join("two_actuator.yaml");
    let target = dir.path().join("target.csv");
    let made = ["target", "--rig"];
    let rest = ["--band", "0.1:6", "--rms", "0.03", "--mode", "transient", "--out"];
    succeed(runner(&[
        &made[0], &made[1], &rig, &rest[0], &rest[1], &rest[2], &rest[3], &rest[4], &rest[5], &rest[6], &target,
    ]));
    for method in ["conventional", "broyden"] {
        let options = ["--method", method, "--band", "0.1:6", "--mode", "transient", "--tol", "0"];
        let (plain, tail) = (dir.path().join(format!("{method}-plain")), dir.path().join(format!("{method}-tail")));
        exits(iterate(&rig, &target, &plain, &options), 5);
        exits(iterate(&rig, &target, &tail, &[&options[..], &["--settling-tail"]].concat()), 5);
        let (a, b) = (convergence(&plain), convergence(&tail));
        println!("{method} {a:?}\n{method} + settling tail {b:?}");
        let (last_a, last_b) = (a[a.len() - 1], b[b.len() - 1]);
        assert!(
            last_b < 0.5 * last_a && last_b < 0.15,
            "{method} run 9: {last_a}% without the tail, {last_b}% with it"
        );
        assert!(read(&tail, "manifest.yaml").contains("settling_tail: true"), "{method}");
        if method == "conventional" {
            // no plateau: from run 5 on, every run below 0.6 × the one before
            assert!(b[5..].windows(2).all(|w| w[1] < 0.6 * w[0]), "{b:?}");
        }
    }
}
