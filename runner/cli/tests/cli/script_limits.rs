//! What a script may use: the operations guard (work since the last API call, not wall-clock
//! time), record sizes, the memory held in records, and counts given as floats. Every limit
//! stops the script with an error that names it and the option raising it, never a panic.

use crate::cli_support;
use crate::script_support;
use cli_support::{runner_at_root, text};
use runner_study::script::Limits;
use script_support::*;

/// 20 passes of a few operations per sample over a 900 000-sample record, with no API call
/// inside the passes: real work that a guard against endless loops must let through.
const BOUNDED_LOOP: &str = "let r = rig(RIG);
let a = sine(r, #{ freq: 1.0, n: 900000 }).to_array();
let sum = 0.0;
for pass in 0..20 {
    for v in a {
        sum += v * v;
    }
}
#{ sum: sum }
";

fn write_script(dir: &std::path::Path, source: &str) -> std::path::PathBuf {
    let path = dir.join("s.rhai");
    std::fs::write(&path, source.replace("RIG", "\"models/duffing.yaml\"")).unwrap();
    path
}

#[test]
fn a_bounded_loop_over_a_long_record_passes_by_default_and_a_low_max_operations_stops_it() {
    if !fmu_built() {
        return;
    }
    let run = run_src(BOUNDED_LOOP);
    assert!((float(&run.ok(), "sum") - 20.0 * 450_000.0).abs() < 1e-3, "{:?}", run.ok());

    let dir = tempfile::tempdir().unwrap();
    let script = write_script(dir.path(), BOUNDED_LOOP);
    let o = runner_at_root(&[&"run", &script, &"--out", &dir.path().join("o"), &"--max-operations", &"1000000"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(e.contains("s.rhai:5:") || e.contains("s.rhai:6:"), "not located in the loop: {e}");
    assert!(
        e.contains(
            "stopped by the operations guard: 1000000 script operations without an API call (an endless loop?); \
             runner run --max-operations N raises the limit (0 = no limit)"
        ),
        "{e}"
    );
}

#[test]
fn an_endless_loop_is_stopped_by_the_operations_guard_where_it_loops() {
    let limits = Limits { operations: 2_000_000, ..Limits::default() };
    let run = run_limited("test.rhai", "let x = 0;\nloop {\n    x += 1;\n}\n", &[], limits);
    let e = run.error();
    assert!(e.contains("test.rhai:3:") && e.contains("x += 1;") && e.contains('^'), "{e}");
    assert!(e.contains("stopped by the operations guard: 2000000 script operations without an API call"), "{e}");
    // API calls restart the count: the same work spread between calls passes.
    let run = run_limited(
        "test.rhai",
        "let x = 0;\nfor k in 0..10 {\n    for i in 0..200000 { x += 1; }\n    heading(\"h\");\n}\n#{ x: x }",
        &[],
        limits,
    );
    assert_eq!(run.ok()["x"].as_int().unwrap(), 2_000_000);
    // Without a limit the guard never stops a script.
    let run = run_limited(
        "test.rhai",
        "let x = 0;\nfor i in 0..1000000 { x += 1; }\n#{ x: x }",
        &[],
        Limits { operations: 0, ..Limits::default() },
    );
    assert_eq!(run.ok()["x"].as_int().unwrap(), 1_000_000);
}

#[test]
fn the_total_operations_limit_is_off_by_default_and_settable() {
    let dir = tempfile::tempdir().unwrap();
    // Each pass calls the API, so only a total limit can stop this loop.
    let script = write_script(dir.path(), "for i in 0..20000 {\n    heading(\"h\");\n}\n");
    assert_eq!(Limits::default().total_operations, 0);
    let o = runner_at_root(&[&"run", &script, &"--out", &dir.path().join("o"), &"-q"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = runner_at_root(&[&"run", &script, &"--out", &dir.path().join("o"), &"--max-total-operations", &"5000"]);
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(e.contains("s.rhai:1:") || e.contains("s.rhai:2:"), "{e}");
    assert!(
        e.contains(
            "stopped by the total operations limit: 5000 script operations in this script; runner run \
             --max-total-operations N raises it (0 = no limit)"
        ),
        "{e}"
    );
}

#[test]
fn huge_records_are_errors_that_name_the_limit_and_the_process_exits_1_not_101() {
    if !fmu_built() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("sine(r, #{ freq: 1.0, n: 4e9 })", "sine: 4000000000 samples per channel"),
        ("band_noise(r, #{ n: 1e8 })", "band_noise: 100000000 samples per channel"),
    ];
    for (call, expected) in cases {
        let script = write_script(dir.path(), &format!("let r = rig(RIG);\nlet s = {call};\n"));
        let started = std::time::Instant::now();
        let o = runner_at_root(&[&"run", &script, &"--out", &dir.path().join("o")]);
        let elapsed = started.elapsed();
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{call}: {e}");
        assert!(!e.contains("panicked"), "{call}: {e}");
        assert!(e.contains("s.rhai:2:9"), "{call}: {e}");
        assert!(
            e.contains(&format!(
                "{expected} is beyond the limit of 16777216 samples per record (runner run --max-samples N raises \
                 it, 0 = no limit)"
            )),
            "{call}: {e}"
        );
        assert!(elapsed.as_secs_f64() < 5.0, "{call}: took {elapsed:?}");
    }
}

#[test]
fn counts_that_are_not_whole_non_negative_numbers_or_too_large_are_errors_never_panics() {
    if !fmu_built() {
        return;
    }
    let whole = "must be a non-negative whole number";
    let too_many = "is beyond the limit of 16777216 samples per record";
    let cases = [
        ("sine(r, #{ freq: 1.0, n: 4e9 })", too_many),
        ("sine(r, #{ freq: 1.0, n: 4000000000 })", too_many),
        ("sine(r, #{ freq: 1.0, n: 1e300 })", whole),
        ("sine(r, #{ freq: 1.0, n: -1 })", whole),
        ("sine(r, #{ freq: 1.0, n: -1.0 })", whole),
        ("sine(r, #{ freq: 1.0, n: 2.5 })", whole),
        ("sine(r, #{ freq: 1.0, n: 0.0 / 0.0 })", whole),
        ("sine(r, #{ freq: 1.0, n: 1.0 / 0.0 })", whole),
        ("sweep(r, #{ n: 1e12 })", too_many),
        ("pink_noise(r, #{ n: 9223372036854775807 })", too_many),
        ("band_noise(r, #{ n: 1e8 })", too_many),
        ("band_noise(r, #{ seed: -2 })", whole),
        ("measure_frf(r, #{ n: 1e9 })", too_many),
        ("measure_frf(r, #{ frames: 1.5 })", whole),
        ("sine(r, #{ freq: 1.0, n: 2000000 }).to_array()", "beyond the limit of 1000000 elements per array"),
    ];
    for (call, expected) in cases {
        let started = std::time::Instant::now();
        let run = run_src(&format!("let r = rig(RIG);\nlet v = {call};\n"));
        let e = run.error();
        assert!(e.contains(expected) && e.contains("test.rhai:2:"), "{call}: {e}");
        assert!(started.elapsed().as_secs_f64() < 5.0, "{call}: took {:?}", started.elapsed());
    }
    // A float that is a whole number counts as that number.
    let run = run_src("let r = rig(RIG);\n#{ n: sine(r, #{ freq: 1.0, n: 1e3 }).len }");
    assert_eq!(run.ok()["n"].as_int().unwrap(), 1000);
    // With the record limit lifted, the memory limit still refuses before allocating.
    let run = run_limited(
        "test.rhai",
        "let r = rig(RIG);\nlet s = sine(r, #{ freq: 1.0, n: 4e9 });\n",
        &[],
        Limits { samples: 0, ..Limits::default() },
    );
    let e = run.error();
    assert!(e.contains("sine: a record of 4000000000 samples (29.8 GiB) would bring"), "{e}");
    assert!(e.contains("beyond the limit of 4 GiB (runner run --max-memory SIZE raises it"), "{e}");
}

#[test]
fn the_memory_limit_counts_the_records_held_and_trips_for_many_mid_size_records() {
    if !fmu_built() {
        return;
    }
    // 100 records of 1 000 000 samples, one at a time: each is let go before the next.
    let passing = "let r = rig(RIG);\nlet total = 0.0;\nfor i in 0..100 {\n    let s = sine(r, #{ freq: 1.0, n: 1000000 });\n    \
                   let d = s + s;\n    total += d.rms;\n}\n";
    // The same records kept: the ninth would bring the held records beyond 64 MiB.
    let keeping = "let r = rig(RIG);\nlet keep = [];\nfor i in 0..100 {\n    keep.push(sine(r, #{ freq: 1.0, n: 1000000 }));\n}\n";
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = runner_at_root(&[&"run", &write_script(dir.path(), passing), &"--out", &out, &"--max-memory", &"64M"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = runner_at_root(&[&"run", &write_script(dir.path(), keeping), &"--out", &out, &"--max-memory", &"64M"]);
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(e.contains("s.rhai:4:15"), "{e}");
    assert!(
        e.contains(
            "sine: a record of 1000000 samples (7.6 MiB) would bring the records the script holds to 68.7 MiB, \
             beyond the limit of 64 MiB (runner run --max-memory SIZE raises it, 0 = no limit; or let go of \
             records no longer needed)"
        ),
        "{e}"
    );
    // Records from simulate, files and arithmetic count too.
    let limits = Limits { memory: 6 << 20, ..Limits::default() };
    let run = run_limited(
        "test.rhai",
        "let r = rig(RIG);\nlet x = band_noise(r, #{ n: 300000 });\nlet y = simulate(r, x);\nlet z = x + y;\n",
        &[],
        limits,
    );
    let e = run.error();
    assert!(e.contains("test.rhai:4:") && e.contains("signal +: a record of 300000 samples"), "{e}");
    let o = runner_at_root(&[&"run", &write_script(dir.path(), "1"), &"--max-memory", &"lots"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("expected a size such as 4G, 512M or 1000000 (0 = no limit), got 'lots'"));
}
