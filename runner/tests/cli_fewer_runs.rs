//! The fewer-runs methods through `runner iterate` on the bundled Duffing FMU (k′ = 0.4, seed 1):
//! `--method hybrid --adaptive-gain` reaches 0.2% in 3 runs where sysid needs 5, the manifest
//! records the gain's policy and update, a resume with another one is refused by the field's
//! name and the same study resumes to the records of one uninterrupted study.

mod cli_support;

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
