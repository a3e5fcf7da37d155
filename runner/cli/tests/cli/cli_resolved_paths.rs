//! `runner iterate` compares where `--target` and `--out` lead, not their text: a target the
//! study would overwrite is refused also when it or the output directory is reached through a
//! symlink. On the bundled Duffing FMU.
#![cfg(unix)]

use crate::cli_support;

use std::os::unix::fs::symlink;

use cli_support::{assert_fails, built, iterate, models, runner, succeed};

#[test]
fn a_target_the_study_writes_is_refused_through_symlinks_and_left_as_it_was() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = models().join("duffing.yaml");
    let real_out = dir.path().join("real_out");
    std::fs::create_dir(&real_out).unwrap();
    let inside = real_out.join("response_002.csv");
    succeed(runner(&[&"target", &"--rig", &rig, &"--seed", &"1", &"--out", &inside]));
    let kept = std::fs::read(&inside).unwrap();
    // --out through a link to the directory holding the target.
    let linked_out = dir.path().join("linked_out");
    symlink(&real_out, &linked_out).unwrap();
    // The target through a link to the file inside --out.
    let linked_target = dir.path().join("my_target.csv");
    symlink(&inside, &linked_target).unwrap();
    for (target, out) in [(&inside, &linked_out), (&linked_target, &real_out)] {
        assert_fails(
            &iterate(&rig, target, out, &["--method", "sysid"]),
            1,
            &["is a file the study writes into --out", "(response_002.csv); copy it elsewhere first"],
        );
        assert_eq!(std::fs::read(&inside).unwrap(), kept);
    }
}
