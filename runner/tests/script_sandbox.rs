//! The sandbox: endless loops stopped, writes confined to the output directory, located syntax
//! and runtime errors, clear messages for bad arguments, no import.

mod script_support;
use script_support::*;

#[test]
fn an_endless_loop_is_stopped_within_a_second_with_a_clear_error() {
    let started = std::time::Instant::now();
    let run = run_src("let x = 0;\nloop {\n    x += 1;\n}\n");
    let elapsed = started.elapsed();
    let e = run.error();
    assert!(e.contains("test.rhai:3:") && e.contains("without calling the API (an endless loop?)"), "{e}");
    assert!(e.contains("x += 1;") && e.contains('^'), "{e}");
    assert!(elapsed.as_secs_f64() < 1.0, "stopped after {elapsed:?}");
}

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
    // Inside is fine, subdirectories are created.
    let run = run_src("let s = signal([1.0, 2.0, 3.0], 64.0);\nwrite_record(\"a/b/s.csv\", #{ s: s })");
    assert!(run.result.is_ok(), "{:?}", run.result.err());
    assert!(run.out().join("a/b/s.csv").exists());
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
        ("read_channel(`${RIG}`, \"y\")", "unknown file type"),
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

#[test]
fn nested_scripts_share_settings_and_report_and_errors_name_both_files() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("child.rhai"), "heading(\"child\");\n#{ got: level * 2 }").unwrap();
    std::fs::write(dir.path().join("broken.rhai"), "let a = 1;\nlet b = a.missing;\n").unwrap();
    std::fs::write(dir.path().join("main.rhai"), "let c = run_script(\"child.rhai\");\nwrite_report(\"r\");\nc")
        .unwrap();
    let settings = vec![runner::script::parse_setting("level=21").unwrap()];
    let out = dir.path().join("out");
    let v = runner::script::run_file(
        &dir.path().join("main.rhai"),
        runner::script::RunOptions { settings, out_dir: out.clone(), progress: false },
    )
    .unwrap();
    assert_eq!(v.try_cast::<rhai::Map>().unwrap()["got"].as_int().unwrap(), 42);
    assert!(std::fs::read_to_string(out.join("report.html")).unwrap().contains("<h2>child</h2>"));
    std::fs::write(dir.path().join("main.rhai"), "\nrun_script(\"broken.rhai\");").unwrap();
    let e = runner::script::run_file(
        &dir.path().join("main.rhai"),
        runner::script::RunOptions { settings: vec![], out_dir: out, progress: false },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("main.rhai:2:1") && e.contains("broken.rhai:2:") && e.contains("a.missing"), "{e}");
}

#[test]
fn settings_parse_as_integers_floats_or_strings() {
    use runner::script::parse_setting;
    assert_eq!(parse_setting("runs=12").unwrap().1.as_int().unwrap(), 12);
    assert_eq!(parse_setting("kp=0.4").unwrap().1.as_float().unwrap(), 0.4);
    assert_eq!(parse_setting("name=sine wave").unwrap().1.into_string().unwrap(), "sine wave");
    assert!(parse_setting("noequals").is_err());
    assert!(parse_setting("9lives=1").is_err());
}
