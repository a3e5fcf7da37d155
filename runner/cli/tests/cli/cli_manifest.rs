//! The study manifest on real files: `runner iterate` writes `manifest.yaml` before the first
//! run, and `--resume` refuses another method, gain, rig parameter or target by the field's
//! name, while the same study with more runs resumes to the records of one uninterrupted study.
//! On the bundled Duffing FMU (one channel) and the two-actuator FMU (several).

use crate::cli_support;

use std::path::{Path, PathBuf};

use cli_support::{assert_fails, built, exits, iterate, models, runner, succeed};

/// A copy of models/duffing.yaml in `dir` with cubic stiffness `kp` (the FMU by absolute path).
fn duffing_copy(dir: &Path, kp: &str) -> PathBuf {
    let text = std::fs::read_to_string(models().join("duffing.yaml")).unwrap();
    assert!(text.contains("kp: 0.4") && text.contains("fmu: duffing.fmu"), "models/duffing.yaml changed");
    let fmu = format!("fmu: {}", models().join("duffing.fmu").display());
    let path = dir.join(format!("duffing_kp{kp}.yaml"));
    std::fs::write(&path, text.replace("fmu: duffing.fmu", &fmu).replace("kp: 0.4", &format!("kp: {kp}"))).unwrap();
    path
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(file).display()))
}

#[test]
fn a_resume_of_another_study_is_refused_by_field_and_the_same_study_resumes_exactly() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = duffing_copy(dir.path(), "0.4");
    let other_kp = duffing_copy(dir.path(), "0.3");
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"1", &"--out", &target]));
    let sysid = ["--method", "sysid", "--tol", "0"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> { [&sysid[..], extra].concat() };

    // Runs used up without reaching --tol 0: exit code 5, records and manifest written.
    let (cut, whole) = (dir.path().join("cut"), dir.path().join("whole"));
    exits(iterate(&rig, &target, &whole, &with(&["--runs", "6"])), 5);
    exits(iterate(&rig, &target, &cut, &with(&["--runs", "3"])), 5);
    let manifest = read(&cut, "manifest.yaml");
    for part in
        ["runner_version: ", "method: sysid", "gain: 0.5", "kp: 0.4", "guid: ", "frf_seed: 1000", "amplitude: 2.0"]
    {
        assert!(manifest.contains(part), "manifest lacks {part:?}:\n{manifest}");
    }
    let before = read(&cut, "convergence.csv");

    let shown = cut.join("manifest.yaml").display().to_string();
    let refused = [
        (
            iterate(&rig, &target, &cut, &["--method", "conventional", "--tol", "0", "--runs", "6", "--resume"]),
            format!("--resume: method differs: {shown} says sysid, this study is conventional"),
        ),
        (
            iterate(&rig, &target, &cut, &with(&["--gain", "0.2", "--runs", "6", "--resume"])),
            format!("gain differs: {shown} says 0.5, this study is 0.2"),
        ),
        (
            iterate(&other_kp, &target, &cut, &with(&["--runs", "6", "--resume"])),
            format!("rig.parameters.kp differs: {shown} says 0.4, this study is 0.3"),
        ),
        (
            iterate(&rig, &target, &cut, &with(&["--ident-amplitude", "1.5", "--runs", "6", "--resume"])),
            format!("strategy.ident.amplitude differs: {shown} says 2.0, this study is 1.5"),
        ),
    ];
    for (out, message) in &refused {
        assert_fails(out, 1, &[message]);
    }
    let other_target = dir.path().join("other.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"2", &"--out", &other_target]));
    assert_fails(
        &iterate(&rig, &other_target, &cut, &with(&["--runs", "6", "--resume"])),
        1,
        &["--resume: target.sha256 differs: ", &shown],
    );
    assert_eq!(read(&cut, "convergence.csv"), before, "a refused resume leaves the records alone");

    // The same study with more runs: the records of the uninterrupted one, byte for byte.
    exits(iterate(&rig, &target, &cut, &with(&["--runs", "6", "--resume"])), 5);
    for file in ["convergence.csv", "drive_006.csv", "response_006.csv", "best_drive.csv"] {
        assert_eq!(read(&cut, file), read(&whole, file), "{file}");
    }
    assert!(read(&cut, "manifest.yaml").contains("runs: 6"), "the manifest follows the new run count");

    // Records without a manifest (an older runner's): refused, naming the missing file.
    std::fs::remove_file(cut.join("manifest.yaml")).unwrap();
    assert_fails(
        &iterate(&rig, &target, &cut, &with(&["--runs", "7", "--resume"])),
        1,
        &["--resume: ", "no manifest.yaml", "without --resume"],
    );
}

#[test]
fn a_multichannel_resume_with_another_method_or_fit_is_refused() {
    if !built("two_actuator") {
        return;
    }
    let rig = models().join("two_actuator.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--band", &"0.1:6", &"--rms", &"0.03", &"--out", &target]));
    let out = dir.path().join("it");
    let options = ["--band", "0.1:6", "--method", "conventional", "--tol", "0"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> { [&options[..], extra].concat() };
    exits(iterate(&rig, &target, &out, &with(&["--runs", "2"])), 5);
    let shown = out.join("manifest.yaml").display().to_string();
    assert_fails(
        &iterate(&rig, &target, &out, &["--band", "0.1:6", "--method", "broyden", "--tol", "0", "--resume"]),
        1,
        &[&format!("--resume: method differs: {shown} says conventional, this study is broyden")],
    );
    assert_fails(
        &iterate(&rig, &target, &out, &with(&["--fit-num", "2", "--resume"])),
        1,
        &[&format!("strategy.frf_fit differs: {shown} says 3/4, this study is 2/4")],
    );
    assert_fails(
        &iterate(&rig, &target, &out, &with(&["--noise", "0.02", "--resume"])),
        1,
        &["noise differs: ", "says none, this study is {level: 0.02, seed: 5"],
    );
    exits(iterate(&rig, &target, &out, &with(&["--runs", "3", "--resume"])), 5);
    assert_eq!(cli_support::convergence(&out).len(), 4, "runs 0–3");
}

/// Every file of `dir`, name and bytes.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap())
        })
        .collect();
    files.sort();
    files
}

/// Output directories lose nothing: another study in a used directory is refused, naming what
/// differs and the files there, and the first study's files are byte-identical afterwards; a
/// directory with a user's file and no manifest is refused; the same study started again
/// removes its own earlier records (no drive_004 left from a longer run); a target inside
/// --out under a name the study writes is refused before anything is written.
#[test]
fn a_used_output_directory_is_refused_unless_it_holds_the_same_study() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = duffing_copy(dir.path(), "0.4");
    let target = dir.path().join("target.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"1", &"--out", &target]));
    let out = dir.path().join("study");
    exits(iterate(&rig, &target, &out, &["--method", "sysid", "--tol", "0", "--runs", "5"]), 5);
    let before = snapshot(&out);
    assert!(before.iter().any(|(n, _)| n == "drive_005.csv"));

    assert_fails(
        &iterate(&rig, &target, &out, &["--method", "conventional"]),
        1,
        &["holds another study", "method differs", "says sysid, this study is conventional", "drive_001.csv"],
    );
    assert_eq!(snapshot(&out), before, "the refused study changed the first one's files");

    let mine = dir.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "rig log").unwrap();
    assert_fails(
        &iterate(&rig, &target, &mine, &["--method", "sysid"]),
        1,
        &["is not empty and holds no study manifest", "notes.txt"],
    );
    assert_eq!(std::fs::read_to_string(mine.join("notes.txt")).unwrap(), "rig log");

    exits(iterate(&rig, &target, &out, &["--method", "sysid", "--tol", "0", "--runs", "3"]), 5);
    let names: Vec<String> = snapshot(&out).into_iter().map(|(n, _)| n).collect();
    assert!(names.contains(&"drive_003.csv".to_owned()) && !names.contains(&"drive_004.csv".to_owned()), "{names:?}");

    let inside = out.join("response_002.csv");
    std::fs::copy(&target, &inside).unwrap();
    let kept = std::fs::read(&inside).unwrap();
    assert_fails(
        &iterate(&rig, &inside, &out, &["--method", "sysid"]),
        1,
        &["is a file the study writes into --out", "copy it elsewhere first"],
    );
    assert_eq!(std::fs::read(&inside).unwrap(), kept);
    std::fs::remove_file(&inside).unwrap();
    // the same file under another path (a hard link) is the study's file all the same
    let linked = dir.path().join("linked.csv");
    std::fs::hard_link(out.join("response_001.csv"), &linked).unwrap();
    let before = std::fs::read(&linked).unwrap();
    assert_fails(
        &iterate(&rig, &linked, &out, &["--method", "sysid"]),
        1,
        &["--target", "linked.csv is a file the study writes into --out", "(response_001.csv)"],
    );
    assert_eq!(std::fs::read(&linked).unwrap(), before);

    // --force replaces another study, removing only what a study writes
    std::fs::write(out.join("notes.txt"), "rig log").unwrap();
    exits(iterate(&rig, &target, &out, &["--method", "conventional", "--runs", "2", "--tol", "0", "--force"]), 5);
    let names: Vec<String> = snapshot(&out).into_iter().map(|(n, _)| n).collect();
    assert!(!names.contains(&"drive_003.csv".to_owned()), "the sysid study's run 3 is gone: {names:?}");
    assert!(!names.contains(&"ident_response.csv".to_owned()), "and its identification: {names:?}");
    assert_eq!(std::fs::read_to_string(out.join("notes.txt")).unwrap(), "rig log", "a user's file stays");
    assert!(std::fs::read_to_string(out.join("manifest.yaml")).unwrap().contains("method: conventional"));
    assert_fails(
        &iterate(&rig, &target, &mine, &["--method", "sysid", "--force"]),
        1,
        &["holds no study manifest", "--force removes only a study's own files"],
    );
    assert_fails(
        &iterate(&rig, &target, &out, &["--method", "sysid", "--force", "--resume"]),
        2,
        &["cannot be used with"],
    );
}
