//! `runner init`: the rig file it writes for the bundled FMUs is refused, by file and field,
//! until its FILL_IN markers are replaced; filled in, it loads and simulates.

use crate::cli_support;

use std::path::Path;

use cli_support::{assert_fails, built, models, runner, succeed, text};

/// A drive CSV for `channels` at `fs`: a small ramp on each.
fn write_drive(path: &Path, channels: &[&str], fs: f64, n: usize) {
    let mut csv = format!("time,{}\n", channels.join(","));
    for i in 0..n {
        let x = 0.001 * i as f64;
        csv.push_str(&format!("{}", i as f64 / fs));
        for _ in channels {
            csv.push_str(&format!(",{x}"));
        }
        csv.push('\n');
    }
    std::fs::write(path, csv).unwrap();
}

fn init_fill_and_simulate(plant: &str, drives: &[&str], responses: &[&str]) {
    if !built(plant) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let fmu = dir.path().join(format!("{plant}.fmu"));
    std::fs::copy(models().join(format!("{plant}.fmu")), &fmu).unwrap();
    let rig = dir.path().join("rigs").join(format!("{plant}.yaml"));
    std::fs::create_dir(rig.parent().unwrap()).unwrap();
    let said = succeed(runner(&[&"init", &fmu, &"--out", &rig]));
    assert!(said.contains("fill in every FILL_IN"), "{said}");
    let skeleton = std::fs::read_to_string(&rig).unwrap();
    assert!(skeleton.contains(&format!("fmu: ../{plant}.fmu")), "{skeleton}");
    // a second init does not overwrite without --force
    assert_fails(&runner(&[&"init", &fmu, &"--out", &rig]), 1, &["exists", "--force"]);

    let drive = dir.path().join("drive.csv");
    write_drive(&drive, drives, 64.0, 64);
    let out = dir.path().join("response.csv");
    let simulate: [&dyn AsRef<std::ffi::OsStr>; 7] = [&"simulate", &"--rig", &rig, &"--drive", &drive, &"--out", &out];
    let first = drives[0];
    assert_fails(
        &runner(&simulate),
        1,
        &[
            &format!("{plant}.yaml"),
            &format!("drive '{first}' limits.peak"),
            &format!("drive '{first}' limits.rate"),
            "FILL_IN",
        ],
    );

    std::fs::write(&rig, skeleton.replace("peak: FILL_IN", "peak: 1.0").replace("rate: FILL_IN", "rate: 100.0"))
        .unwrap();
    succeed(runner(&simulate));
    let header = text(&std::fs::read(&out).unwrap()).lines().next().unwrap().to_owned();
    for r in responses {
        assert!(header.contains(r), "{header} lacks {r}");
    }
}

#[test]
fn duffing_rig_from_init_simulates_once_filled_in() {
    init_fill_and_simulate("duffing", &["drive"], &["y", "v", "a"]);
}

#[test]
fn two_actuator_rig_from_init_simulates_once_filled_in() {
    init_fill_and_simulate("two_actuator", &["drive_front", "drive_rear"], &["y_front", "y_rear"]);
}
