//! `runner iterate --frf-frame-len`: a long record's FRF measured in short frames, end to end
//! on the bundled two-actuator FMU (models/two_actuator.fmu): the study converges, the frame
//! length is in the manifest (a resume with another is refused), the kept FRF and the report
//! say it, and the methods that cannot use it refuse it by name.

use crate::cli_support;

use std::path::Path;

use cli_support::{built, convergence, exits, fail, iterate, models, runner, succeed};
use runner_study::exit::SUCCESS;

/// 16,384 samples (256 s at 64 Hz): eight times the rig's record.
const N: &str = "16384";

fn long_target(dir: &Path) -> std::path::PathBuf {
    let target = dir.join("target.csv");
    let rig = models().join("two_actuator.yaml");
    succeed(runner(&[
        &"target",
        &"--rig",
        &rig,
        &"--band",
        &"0.1:6",
        &"--rms",
        &"0.03",
        &"--record-length",
        &N,
        &"--out",
        &target,
    ]));
    target
}

#[test]
fn a_long_record_converges_with_short_frf_frames_which_the_manifest_keeps() {
    if !built("two_actuator") {
        return;
    }
    let rig = models().join("two_actuator.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = long_target(dir.path());
    let out = dir.path().join("it");
    let options = ["--band", "0.1:6", "--method", "conventional", "--frf-frame-len", "2048"];
    let stdout = exits(iterate(&rig, &target, &out, &options), SUCCESS);
    println!("{stdout}");
    let errors = convergence(&out);
    let last = *errors.last().unwrap();
    assert!(last < 0.1, "error {last}% after {} runs", errors.len() - 1);

    let manifest = std::fs::read_to_string(out.join("manifest.yaml")).unwrap();
    assert!(manifest.contains("frf_frame_len: 2048"), "{manifest}");
    let spectra: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("frf_spectra.json")).unwrap()).unwrap();
    assert_eq!(spectra["frame_len"], 2048);
    let kept = spectra.to_string();
    assert!(kept.contains("10 periodic-noise frames of 2048 samples"), "{kept}");
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains("10 periodic frames of 2048 samples"), "report names the frame length");

    // Another frame length, or the default (8192 here), is another study: refused, records kept.
    let resumed = |extra: &[&str]| {
        let options =
            [&["--band", "0.1:6", "--method", "conventional", "--runs", "12", "--resume"][..], extra].concat();
        fail(iterate(&rig, &target, &out, &options))
    };
    let other = resumed(&["--frf-frame-len", "4096"]);
    assert!(other.contains("--resume: strategy.frf_frame_len differs:"), "{other}");
    assert!(other.contains("says 2048, this study is 4096"), "{other}");
    let default = resumed(&[]);
    assert!(
        default.contains("strategy.frf_frame_len differs:") && default.contains("says 2048, this study is 8192"),
        "{default}"
    );
    assert_eq!(convergence(&out), errors);
    // The same frame length resumes.
    exits(iterate(&rig, &target, &out, &[&options[..], &["--runs", "12", "--resume"]].concat()), SUCCESS);
}

/// Unset, a fitting method's frames are the shortest power of two with 8 bins below the band's
/// low edge (8 × 64 Hz / 0.1 Hz = 5120 → 8192), shorter than the 16,384-sample record; the whole
/// record's frames are a flag away (`--frf-frame-len 16384`), and the two converge alike.
#[test]
fn a_long_record_measures_its_frf_on_default_frames_from_the_band() {
    if !built("two_actuator") {
        return;
    }
    let rig = models().join("two_actuator.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = long_target(dir.path());
    let study = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let options =
            [&["--band", "0.1:6", "--method", "conventional", "--runs", "6", "--tol", "0"][..], extra].concat();
        iterate(&rig, &target, &out, &options);
        (convergence(&out), std::fs::read_to_string(out.join("manifest.yaml")).unwrap())
    };
    let (short, manifest) = study("default", &[]);
    assert!(manifest.contains("frf_frame_len: 8192"), "{manifest}");
    let (whole, manifest) = study("whole", &["--frf-frame-len", "16384"]);
    assert!(!manifest.contains("frf_frame_len"), "the record's own frames are no setting: {manifest}");
    // conventional at λ = 0.5 halves the error a run: both FRFs give that rate, and their
    // errors stay within 5% of each other at every run (the fits differ a little off the bins)
    assert_eq!(short.len(), 7);
    for (run, (a, b)) in short.iter().zip(&whole).enumerate().skip(1) {
        assert!((a - b).abs() <= 0.05 * b, "run {run}: {a}% on default frames, {b}% on the record's");
    }
    assert!(short[6] < 0.05 * short[1], "{short:?}");
}

#[test]
fn frame_lengths_the_study_cannot_use_are_refused_by_name() {
    if !built("two_actuator") {
        return;
    }
    let rig = models().join("two_actuator.yaml");
    let dir = tempfile::tempdir().unwrap();
    let target = long_target(dir.path());
    let out = dir.path().join("it");
    let inverse =
        fail(iterate(&rig, &target, &out, &["--band", "0.1:6", "--method", "inverse", "--frf-frame-len", "2048"]));
    assert!(
        inverse.contains(
            "--frf-frame-len 2048 does not apply to --method inverse: it inverts the raw FRF bins, which must be \
             those of the target's 16384 samples"
        ),
        "{inverse}"
    );
    let short = fail(iterate(&rig, &target, &out, &["--band", "0.1:6", "--method", "sysid", "--frf-frame-len", "256"]));
    assert!(
        short.contains(
            "--frf-frame-len 256 is too short: its bins are 0.25 Hz apart, coarser than the band's low edge \
                        0.1 Hz; give at least 640 samples"
        ),
        "{short}"
    );
    let kept = dir.path().join("kept.frf.json");
    let with_file = fail(iterate(
        &rig,
        &target,
        &out,
        &["--band", "0.1:6", "--method", "conventional", "--frf", kept.to_str().unwrap(), "--frf-frame-len", "2048"],
    ));
    assert!(with_file.contains("--frf-frame-len does not apply: --frf gives the FRF, none is measured"), "{with_file}");
    assert!(!out.exists(), "a refused study writes nothing");
}
