//! The sandbox: writes confined to the output directory (by where a path leads, through
//! symlinks), located syntax and runtime errors, clear messages for bad arguments, no import.
//! The limits on operations, record sizes and memory are in `script_limits.rs`.

use crate::script_support;
use script_support::*;

#[test]
fn writes_outside_the_output_directory_are_refused() {
    for path in ["../escape.csv", "sub/../../escape.csv", "/tmp/escape.csv", ""] {
        let run = run_src(&format!("let s = signal([1.0, 2.0, 3.0], 64.0);\nwrite_record(\"{path}\", #{{ s: s }});"));
        let e = run.error();
        assert!(e.contains("is not a path inside the output directory"), "{path}: {e}");
        assert!(e.contains("test.rhai:2:1"), "{e}");
        assert!(!run.dir.path().join("escape.csv").exists());
    }
    let run = run_src(
        "let s = signal([1.0, 2.0], 64.0);\nplot_convergence(\"../c.svg\", \"t\", [#{ label: \"a\", errors: [100.0, 50.0] }]);",
    );
    assert!(run.error().contains("is not a path inside the output directory"));
    // Inside is fine, subdirectories are created; `..` that stays inside is inside.
    let run = run_src(
        "let s = signal([1.0, 2.0, 3.0], 64.0);\nwrite_record(\"a/b/s.csv\", #{ s: s });\n\
         write_record(\"a/../c.csv\", #{ s: s })",
    );
    assert!(run.result.is_ok(), "{:?}", run.result.err());
    assert!(run.out().join("a/b/s.csv").exists() && run.out().join("c.csv").exists());
}

/// A temporary directory with `out/` and `elsewhere/` (holding `victim.csv`) side by side.
#[cfg(unix)]
fn out_beside_elsewhere() -> (tempfile::TempDir, std::path::PathBuf, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let (out, elsewhere) = (dir.path().join("out"), dir.path().join("elsewhere"));
    std::fs::create_dir(&out).unwrap();
    std::fs::create_dir(&elsewhere).unwrap();
    std::fs::write(elsewhere.join("victim.csv"), "keep me").unwrap();
    (dir, out, elsewhere)
}

#[cfg(unix)]
#[test]
fn symlinks_inside_the_output_directory_do_not_lead_writes_outside() {
    use std::os::unix::fs::symlink;
    let (dir, out, elsewhere) = out_beside_elsewhere();
    symlink(&elsewhere, out.join("linked_dir")).unwrap();
    symlink(elsewhere.join("victim.csv"), out.join("linked_file.csv")).unwrap();
    symlink(elsewhere.join("created.csv"), out.join("dangling.csv")).unwrap();
    std::fs::create_dir(out.join("real")).unwrap();
    symlink(out.join("real"), out.join("alias")).unwrap();
    let writes = [
        "write_record(\"linked_dir/x.csv\", #{ s: s })",
        "write_record(\"linked_dir/victim.csv\", #{ s: s })",
        "write_record(\"linked_file.csv\", #{ s: s })",
        "write_record(\"dangling.csv\", #{ s: s })",
        "write_record(\"real/../linked_dir/y.csv\", #{ s: s })",
        "plot_convergence(\"linked_dir/c.svg\", \"t\", [#{ label: \"a\", errors: [100.0, 50.0] }])",
        "out_path(\"linked_dir/z.csv\")",
    ];
    let mut dir = Some(dir);
    for write in writes {
        let run = run_in(
            dir.take().unwrap(),
            "test.rhai",
            &format!("let s = signal([1.0, 2.0, 3.0], 64.0);\n{write}"),
            &[],
            Default::default(),
        );
        let e = run.error();
        assert!(e.contains("is not a path inside the output directory") && e.contains("leads to"), "{write}: {e}");
        assert!(e.contains(&elsewhere.canonicalize().unwrap().display().to_string()), "{write}: {e}");
        assert!(e.contains("test.rhai:2:"), "{write}: {e}");
        dir = Some(run.dir);
    }
    let mut names: Vec<String> =
        std::fs::read_dir(&elsewhere).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
    names.sort();
    assert_eq!(names, ["victim.csv"], "a write reached the outside directory");
    assert_eq!(std::fs::read_to_string(elsewhere.join("victim.csv")).unwrap(), "keep me");
    // A link that stays inside is followed: the file lands in the directory it points to.
    let run = run_in(
        dir.take().unwrap(),
        "test.rhai",
        "let s = signal([1.0, 2.0, 3.0], 64.0);\nwrite_record(\"alias/x.csv\", #{ s: s })",
        &[],
        Default::default(),
    );
    assert!(run.result.is_ok(), "{:?}", run.result.err());
    assert!(out.join("real/x.csv").exists());
}

#[cfg(unix)]
#[test]
fn the_report_replaces_a_link_in_its_place_instead_of_writing_through_it() {
    let (dir, out, elsewhere) = out_beside_elsewhere();
    std::os::unix::fs::symlink(elsewhere.join("victim.csv"), out.join("report.html")).unwrap();
    let run = run_in(dir, "test.rhai", "heading(\"h\");\nwrite_report(\"t\")", &[], Default::default());
    assert!(run.result.is_ok(), "{:?}", run.result.err());
    assert_eq!(std::fs::read_to_string(elsewhere.join("victim.csv")).unwrap(), "keep me");
    assert!(std::fs::read_to_string(out.join("report.html")).unwrap().contains("<h2>h</h2>"));
}

#[test]
fn syntax_errors_have_file_line_column_source_and_caret() {
    let run = run_src("let a = 1;\nlet b = a + * 2;\n");
    let e = run.error();
    assert!(e.contains("test.rhai:2:13: syntax error"), "{e}");
    let lines: Vec<&str> = e.lines().collect();
    assert_eq!(lines[1].trim(), "let b = a + * 2;");
    // The caret sits under the column reported (4 spaces of indent in the message).
    assert_eq!(lines[2].find('^'), Some(4 + 12), "{e}");
}

#[test]
fn runtime_errors_inside_functions_point_at_the_failing_line() {
    let run = run_src("fn f(x) {\n    x.nope()\n}\nlet r = f(1);\n");
    let e = run.error();
    assert!(e.contains("test.rhai:2:") && e.contains("in fn f") && e.contains("nope"), "{e}");
}

#[test]
fn bad_arguments_give_clear_script_errors() {
    if !fmu_built() {
        return;
    }
    let cases = [
        ("band_noise(r, #{ rms: -1.0 })", "band_noise: excitation rms must be positive"),
        ("band_noise(r, #{ hi: 40.0 })", "beyond the Nyquist frequency 32 Hz"),
        ("band_noise(r, #{ rsm: 1.0 })", "unknown option 'rsm'"),
        ("band_noise(r, #{ rms: \"loud\" })", "option 'rms' must be a finite number"),
        ("sine(r, #{ amplitude: 1.0 })", "option 'freq' (Hz) is required"),
        ("simulate(r, #{ drv: band_noise(r, #{}) })", "'drv' is not a drive channel of rig"),
        ("measure_frf(r, #{ frames: 0 })", "frames must be at least 1"),
        ("simulate(r, band_noise(r, #{}), #{ mode: \"steady\" })", "must be \"periodic\" or \"transient\""),
        ("rig(RIG, #{ kq: 0.4 })", "did you mean 'kp'"),
        ("read_channel(`${RIG}`, \"y\")", "cannot tell the format from the extension"),
        ("iterate(r, simulate(r, sine(r, #{ freq: 1.0 })), conventional(measure_frf(r, #{}).frf))", "carries no band"),
    ];
    for (call, expected) in cases {
        let run = run_src(&format!("let r = rig(RIG);\nlet v = {call};\n"));
        let e = run.error();
        assert!(e.contains(expected), "{call}: {e}");
        assert!(e.contains("test.rhai:2:"), "{call}: not located: {e}");
    }
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("r.csv");
    std::fs::write(&csv, "time,drive,y\n0,1,2\n0.015625,3,4\n").unwrap();
    let run = run_src(&format!("read_channel(\"{}\", \"driv\")", csv.display()));
    assert!(run.error().contains("no channel 'driv' (channels: drive, y); did you mean 'drive'?"), "{}", run.error());
}

#[test]
fn import_is_disabled_and_run_script_stays_in_the_script_directory() {
    let run = run_src("import \"os\" as os;");
    assert!(run.error().contains("import is disabled in the sandbox"), "{}", run.error());
    for name in ["../x.rhai", "/etc/x.rhai", "sub/x.rhai", "notes.txt"] {
        let run = run_src(&format!("run_script(\"{name}\")"));
        assert!(run.error().contains("must name a .rhai script in"), "{name}: {}", run.error());
    }
    let run = run_named("self.rhai", "run_script(\"self.rhai\")", &[]);
    assert!(run.error().contains("already running"), "{}", run.error());
}

#[cfg(unix)]
#[test]
fn run_script_refuses_a_link_leading_out_of_the_script_directory() {
    let dir = tempfile::tempdir().unwrap();
    let elsewhere = tempfile::tempdir().unwrap();
    std::fs::write(elsewhere.path().join("other.rhai"), "42").unwrap();
    std::os::unix::fs::symlink(elsewhere.path().join("other.rhai"), dir.path().join("other.rhai")).unwrap();
    let run = run_in(dir, "test.rhai", "run_script(\"other.rhai\")", &[], Default::default());
    let e = run.error();
    assert!(e.contains("run_script: 'other.rhai' leads to") && e.contains("outside the script directory"), "{e}");
}

#[test]
fn nested_scripts_share_settings_and_report_and_errors_name_both_files() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("child.rhai"), "heading(\"child\");\n#{ got: level * 2 }").unwrap();
    std::fs::write(dir.path().join("broken.rhai"), "let a = 1;\nlet b = a.missing;\n").unwrap();
    std::fs::write(dir.path().join("main.rhai"), "let c = run_script(\"child.rhai\");\nwrite_report(\"r\");\nc")
        .unwrap();
    let settings = vec![runner_study::script::parse_setting("level=21").unwrap()];
    let out = dir.path().join("out");
    let v = runner_study::script::run_file(
        &dir.path().join("main.rhai"),
        runner_study::script::RunOptions {
            settings,
            out_dir: out.clone(),
            progress: false,
            limits: Default::default(),
            jobs: 1,
        },
    )
    .unwrap();
    assert_eq!(v.try_cast::<rhai::Map>().unwrap()["got"].as_int().unwrap(), 42);
    assert!(std::fs::read_to_string(out.join("report.html")).unwrap().contains("<h2>child</h2>"));
    std::fs::write(dir.path().join("main.rhai"), "\nrun_script(\"broken.rhai\");").unwrap();
    let e = runner_study::script::run_file(
        &dir.path().join("main.rhai"),
        runner_study::script::RunOptions {
            settings: vec![],
            out_dir: out,
            progress: false,
            limits: Default::default(),
            jobs: 1,
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("main.rhai:2:1") && e.contains("broken.rhai:2:") && e.contains("a.missing"), "{e}");
}

#[test]
fn settings_parse_as_integers_floats_or_strings() {
    use runner_study::script::parse_setting;
    assert_eq!(parse_setting("runs=12").unwrap().1.as_int().unwrap(), 12);
    assert_eq!(parse_setting("kp=0.4").unwrap().1.as_float().unwrap(), 0.4);
    assert_eq!(parse_setting("name=sine wave").unwrap().1.into_string().unwrap(), "sine wave");
    assert!(parse_setting("noequals").is_err());
    assert!(parse_setting("9lives=1").is_err());
}
