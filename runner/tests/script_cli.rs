//! `runner run` from the command line: --set constants, --out, errors with exit codes.

mod cli_support;
mod script_support;
use cli_support::runner_at_root;
use script_support::*;

#[test]
fn run_with_settings_writes_into_the_output_directory() {
    if !fmu_built() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("small.rhai");
    std::fs::write(
        &script,
        "let r = rig(\"models/duffing.yaml\", #{ kp: kp });
         let t = simulate(r, band_noise(r, #{ rms: level, seed: 1 }));
         print(`label=${label} runs=${runs} rms=${fmt(t.rms, 3)}`);
         write_record(\"target.csv\", #{ y: t });",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = runner_at_root(&[
        &"run",
        &script,
        &"--set",
        &"kp=0.0",
        &"--set",
        &"level=0.5",
        &"--set",
        &"runs=3",
        &"--set",
        &"label=first try",
        &"--out",
        &out,
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // kp = 0: the linear rig's response to rms 0.5 noise is linear in the level.
    let line = stdout.lines().find(|l| l.starts_with("label=")).unwrap();
    assert!(line.starts_with("label=first try runs=3 rms="), "{line}");
    let rec = runner::csv_io::Record::read(&out.join("target.csv")).unwrap();
    assert_eq!(rec.names, ["y"]);
    assert_eq!(rec.time.len(), 2048);
    let rms = (rec.data[0].iter().map(|v| v * v).sum::<f64>() / 2048.0).sqrt();
    assert!((format!("{rms:.3}") == line.trim_start_matches("label=first try runs=3 rms=")), "{rms} vs {line}");
}

#[test]
fn script_errors_exit_1_with_the_location_on_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("bad.rhai");
    std::fs::write(&script, "let x = 1;\nlet y = x +;\n").unwrap();
    let o = runner_at_root(&[&"run", &script, &"--out", &dir.path().join("o")]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.rhai:2:") && err.contains("let y = x +;") && err.contains('^'), "{err}");
    let o = runner_at_root(&[&"run", &script, &"--set", &"oops"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("expected key=value"));
}
