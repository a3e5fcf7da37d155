//! `runner run` from the command line: --set constants, --out, errors with exit codes.

use crate::cli_support;
use crate::script_support;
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
    let rec = runner_study::csv_io::Record::read(&out.join("target.csv")).unwrap();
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

/// `run_scripts` runs siblings side by side (`--jobs 2`): what they print and add to the report
/// comes out in list order, the same as one after another (`--jobs 1`), although the first
/// script takes longest; default iteration directories are numbered per script; the first
/// failure in list order is the error, after the output of the scripts before it.
#[test]
fn run_scripts_side_by_side_prints_in_list_order() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // `slow` works (a loop) before it prints, so it ends after `quick` has printed
    let slow = "heading(\"slow\");\nlet s = 0;\nfor i in 0..300000 { s += i; }\nprint(`slow ${s}`);\n42";
    std::fs::write(d.join("slow.rhai"), slow).unwrap();
    std::fs::write(d.join("quick.rhai"), "heading(\"quick\");\nprint(\"quick\");\n\"q\"").unwrap();
    std::fs::write(d.join("broken.rhai"), "print(\"broken starts\");\nthrow \"broken on purpose\";").unwrap();
    let main =
        "let v = run_scripts([\"slow.rhai\", \"quick.rhai\"]);\nprint(`values ${v[0]} ${v[1]}`);\nwrite_report(\"r\");";
    std::fs::write(d.join("main.rhai"), main).unwrap();
    let failing = "run_scripts([\"quick.rhai\", \"broken.rhai\", \"slow.rhai\"]);\nprint(\"not reached\");";
    std::fs::write(d.join("failing.rhai"), failing).unwrap();
    let run = |script: &str, jobs: &str, out: &str| {
        runner_at_root(&[&"run", &d.join(script), &"--jobs", &jobs, &"--out", &d.join(out)])
    };
    let body = |o: &std::process::Output| -> Vec<String> {
        String::from_utf8_lossy(&o.stdout).lines().filter(|l| !l.starts_with("report:")).map(str::to_owned).collect()
    };
    let (two, one) = (run("main.rhai", "2", "two"), run("main.rhai", "1", "one"));
    assert!(two.status.success() && one.status.success(), "{}", String::from_utf8_lossy(&two.stderr));
    assert_eq!(body(&two), ["", "== slow ==", "slow 44999850000", "", "== quick ==", "quick", "values 42 q"]);
    assert_eq!(body(&two), body(&one));
    let report = |out: &str| std::fs::read_to_string(d.join(out).join("report.html")).unwrap();
    assert_eq!(report("two"), report("one"));
    assert!(report("two").find("slow").unwrap() < report("two").find("quick").unwrap());

    let failed = run("failing.rhai", "2", "failed");
    assert_eq!(failed.status.code(), Some(1));
    assert_eq!(body(&failed), ["", "== quick ==", "quick", "broken starts"]);
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert!(stderr.contains("run_scripts(\"broken.rhai\") failed") && stderr.contains("broken on purpose"), "{stderr}");
    let refused = run_src_named(d, "self.rhai", "run_scripts([\"quick.rhai\", \"self.rhai\"])");
    assert!(refused.contains("run_scripts:") && refused.contains("is already running (recursion)"), "{refused}");
}

/// Writes `source` as `name` in `dir` and runs it, returning stderr (the run must fail).
fn run_src_named(dir: &std::path::Path, name: &str, source: &str) -> String {
    std::fs::write(dir.join(name), source).unwrap();
    let o = runner_at_root(&[&"run", &dir.join(name), &"--out", &dir.join("self-out")]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stdout));
    String::from_utf8_lossy(&o.stderr).into_owned()
}
