//! The study commands end to end on the bundled Duffing FMU (models/duffing.fmu, built by
//! `cargo run --release -p fmu-pack -- duffing`): frf, target, iterate with its records, report
//! and resume, and bad arguments.

use crate::cli_support;

use std::path::{Path, PathBuf};
use std::process::Command;

use cli_support::{assert_fails, built, exits, iterate, models, runner, succeed, text};
use runner_study::exit;
use runner_study::records::{column, read_columns};

/// The packed Duffing plant the rigs here point at.
fn fmu() -> PathBuf {
    models().join("duffing.fmu")
}

/// The paper rig (models/duffing.yaml) with cubic stiffness `kp`.
fn rig(dir: &Path, kp: f64) -> PathBuf {
    let path = dir.join(format!("duffing_kp{kp}.yaml"));
    let yaml = format!(
        "fmu: {}\nsample_rate: 64\nrecord_length: 2048\ndrive:\n  - {{ name: drive, variable: drive, unit: m, limits: {{ peak: 10.0, rate: 200.0 }} }}\nresponse:\n  - {{ name: y, variable: y, unit: m }}\nparameters:\n  kp: {kp}\n",
        fmu().display()
    );
    std::fs::write(&path, yaml).unwrap();
    path
}

/// The number at the end of the table row that starts with `label`.
fn row_value(stdout: &str, label: &str) -> f64 {
    let line = stdout.lines().find(|l| l.starts_with(label)).unwrap_or_else(|| panic!("no row {label:?} in\n{stdout}"));
    line.split_whitespace().last().unwrap().parse().unwrap()
}

#[test]
fn frf_on_the_linear_rig_recovers_fn_and_zeta_and_writes_csv_and_svg() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let lin = rig(dir.path(), 0.0);
    let csv = dir.path().join("frf.csv");
    let stdout = succeed(runner(&[&"frf", &"--rig", &lin, &"--rms", &"0.1", &"--frames", &"10", &"--out", &csv]));
    println!("{stdout}");
    let (f_n, zeta, k, c) = (
        row_value(&stdout, "f_n [Hz]"),
        row_value(&stdout, "zeta"),
        row_value(&stdout, "k [N/m]"),
        row_value(&stdout, "c [N s/m]"),
    );
    // DESIGN.md: m = 100 kg, f_n = 1 Hz, ζ = 0.1, so k = m (2π)², c = 2ζ√(km).
    let k_exact = 100.0 * (2.0 * std::f64::consts::PI).powi(2);
    let c_exact = 2.0 * 0.1 * (k_exact * 100.0).sqrt();
    for (name, got, want) in [("f_n", f_n, 1.0), ("zeta", zeta, 0.1), ("k", k, k_exact), ("c", c, c_exact)] {
        assert!((got / want - 1.0).abs() < 0.005, "{name}: {got} vs {want}");
    }
    assert!(row_value(&stdout, "fit residual") < 0.01);
    let table = std::fs::read_to_string(&csv).unwrap();
    let mut lines = table.lines();
    // The one-channel FRF is the 1 × 1 matrix: the table `runner frf` writes on every rig.
    assert_eq!(
        lines.next().unwrap(),
        "frequency [Hz],|H y/drive|,phase y/drive [deg],|fit y/drive|,fit phase y/drive [deg],coherence y,condition"
    );
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    // The default band 0.1–5 Hz drives bins 4..=160 (1/32 Hz apart), one row each.
    assert_eq!(rows.len(), 157);
    assert_eq!((rows[0][0], rows[156][0]), (4.0 / 32.0, 5.0));
    // bin 32 is 1 Hz, the resonance: |H| = 1/(2ζ) = 5 (times the hold's sinc², 0.9992), the fit
    // within 1% of it, coherence 1 and one entry its own condition.
    let at_1hz = &rows[28];
    assert_eq!(at_1hz[0], 1.0);
    assert!((at_1hz[1] - 5.0 * 0.9992).abs() < 0.01, "{at_1hz:?}");
    assert!((at_1hz[3] / at_1hz[1] - 1.0).abs() < 0.01, "{at_1hz:?}");
    assert!(at_1hz[5] > 0.99 && at_1hz[5] <= 1.0 && at_1hz[6] == 1.0, "{at_1hz:?}");
    let svg = std::fs::read_to_string(dir.path().join("frf.svg")).unwrap();
    for label in ["raw H1", "rational fit", "analytic H_lin", "coherence", "phase [deg]", "|H| [m/m]"] {
        assert!(svg.contains(label), "SVG lacks {label}");
    }
}

#[test]
fn target_then_sysid_iteration_records_report_and_resume() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig04 = rig(dir.path(), 0.4);
    let target = dir.path().join("target.csv");
    let stdout = succeed(runner(&[
        &"target", &"--rig", &rig04, &"--band", &"0.1:5", &"--rms", &"1.0", &"--seed", &"1", &"--out", &target,
    ]));
    println!("{stdout}");
    let drive = runner_study::csv_io::Record::read(&dir.path().join("target.drive.csv")).unwrap();
    assert_eq!(drive.names, ["drive"]);
    assert!((runner_core::signal::rms(&drive.data[0]) - 1.0).abs() < 1e-9, "periodic noise has exact rms");
    let t = runner_study::csv_io::Record::read(&target).unwrap();
    assert_eq!((t.names.as_slice(), t.time.len()), (&["y".to_owned()][..], 2048));

    let out = dir.path().join("sysid");
    let options = ["--method", "sysid", "--gain", "0.5", "--runs", "9"];
    let result = iterate(&rig04, &target, &out, &options);
    let log = text(&result.stderr);
    assert!(!log.contains("iterating ["), "progress bar drawn although stderr is not a terminal: {log}");
    assert!(log.contains("identifying the nonlinearity ... done in ") && log.contains("run 1/9: error "), "{log}");
    let stdout = succeed(result);
    println!("{stdout}");
    assert!(stdout.contains("45/32") || stdout.contains("1.40625 Hz used"), "sine moved to whole periods: {stdout}");
    let a3 = row_value(&stdout, "a3");
    assert!((a3 / 0.4 - 1.0).abs() < 0.03, "a3 = {a3}");

    let conv = out.join("convergence.csv");
    let first = std::fs::read_to_string(&conv).unwrap();
    assert!(first.starts_with("run,error_percent\n"), "{first}");
    let (h, mut c) = read_columns(&conv).unwrap();
    let errors = column(&conv, &h, &mut c, "error_percent").unwrap();
    assert_eq!(errors[0], 100.0);
    let last = *errors.last().unwrap();
    assert!(errors.len() <= 10 && last < 0.5, "errors {errors:?}");
    let best = column(
        &out.join("best_drive.csv"),
        &read_columns(&out.join("best_drive.csv")).unwrap().0,
        &mut read_columns(&out.join("best_drive.csv")).unwrap().1,
        "drive",
    )
    .unwrap();
    let drv = runner_study::rpc3::read(out.join("best_drive.drv")).unwrap();
    assert_eq!(
        (drv.len(), drv.dt, drv.channels[0].name.as_str(), drv.channels[0].unit.as_str()),
        (2048, 1.0 / 64.0, "drive", "m")
    );
    let peak = best.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let step = peak / runner_study::rpc3::INT_FULL_SCALE as f64;
    assert!(drv.channels[0].data.iter().zip(&best).all(|(a, b)| (a - b).abs() <= 0.5 * step * (1.0 + 1e-9)));

    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(html.matches("<figure").count(), 5, "convergence, FRF, nonlinearity, response, drive");
    for part in [
        "Configuration",
        "Versions",
        "Duffing",
        "first-order hold",
        "seed 1000",
        "a3",
        "fractional error",
        "<svg",
        "x - C~ y",
        "target against achieved",
        "analytic H_lin",
        "run</th><th>error %",
    ] {
        assert!(html.contains(part), "report lacks {part:?}");
    }
    for svg in ["convergence.svg", "frf.svg", "nonlinearity.svg", "time_history_0_y.svg", "time_history_drives.svg"] {
        assert!(out.join(svg).exists(), "{svg}");
    }

    if let Some(dom) = rendered_dom(&out.join("report.html")) {
        assert!(
            dom.contains("data-figures=\"5\"") && dom.contains("data-figures-rendered=\"5\""),
            "not every figure rendered"
        );
    }

    // Interrupted after the last run's records but before its convergence row: resume redoes it.
    let cut: Vec<&str> = first.lines().collect();
    std::fs::write(&conv, cut[..cut.len() - 1].join("\n") + "\n").unwrap();
    let stdout = succeed(iterate(&rig04, &target, &out, &[&options[..], &["--resume"]].concat()));
    assert_eq!(std::fs::read_to_string(&conv).unwrap(), first, "resumed iteration differs:\n{stdout}");
}

/// The report's DOM after headless Chromium ran its load handler; `None` (with a message)
/// without a chromium on PATH (tests/report_browser.rs insists on one).
fn rendered_dom(html: &Path) -> Option<String> {
    let browser = ["chromium", "chromium-browser"]
        .into_iter()
        .find(|c| Command::new("which").arg(c).output().is_ok_and(|o| o.status.success()));
    if !crate::skip_support::available(
        browser.is_some(),
        "the browser check: no chromium on PATH",
        "run `bash tests/setup.sh --python`, which installs Debian's chromium",
    ) {
        return None;
    }
    let browser = browser.expect("checked above");
    let profile = tempfile::tempdir().unwrap();
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--virtual-time-budget=5000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(format!("file://{}", html.display()))
        .output()
        .unwrap();
    Some(text(&out.stdout))
}

/// With 5% noise (of the target rms) on every measurement: random identification, the true error
/// recorded, the measured error at the noise floor by run 5; conventional at k′ = 0.4, λ = 0.5
/// reported as it happens (the paper's Fig. 4 says it fails to converge).
#[test]
fn noisy_sysid_and_conventional_runs() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig04 = rig(dir.path(), 0.4);
    let target = dir.path().join("t.csv");
    succeed(runner(&[&"target", &"--rig", &rig04, &"--seed", &"1", &"--out", &target]));
    let out = dir.path().join("noisy");
    let options =
        ["--method", "sysid", "--noise", "0.05", "--ident", "random", "--ident-record", "full", "--runs", "9"];
    let stdout = exits(iterate(&rig04, &target, &out, &options), exit::RUNS_USED_UP);
    println!("{stdout}");
    let conv = out.join("convergence.csv");
    assert!(std::fs::read_to_string(&conv).unwrap().starts_with("run,error_percent,true_error_percent\n"));
    let (h, mut c) = read_columns(&conv).unwrap();
    let measured = column(&conv, &h, &mut c, "error_percent").unwrap();
    let true_error = column(&conv, &h, &mut c, "true_error_percent").unwrap();
    assert!(measured[5..].iter().all(|e| *e <= 1.3 * 5.0), "measured {measured:?}");
    assert!(true_error[9] < measured[9], "true {true_error:?}");
    assert!((row_value(&stdout, "a3") / 0.4 - 1.0).abs() < 0.05);

    let out = dir.path().join("conventional");
    let stdout = exits(iterate(&rig04, &target, &out, &["--method", "conventional"]), exit::DIVERGED);
    println!("{stdout}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(html.matches("<figure").count(), 4, "no nonlinearity figure without identification");
    assert!(html.contains("t.drive.csv"), "the FRF level comes from the drive beside the target");
}

#[test]
fn bad_arguments_name_the_thing_and_fail() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let lin = rig(dir.path(), 0.0);
    let csv = dir.path().join("frf.csv");
    assert_fails(
        &runner(&[&"frf", &"--rig", &lin, &"--band", &"0.1:40", &"--out", &csv]),
        1,
        &["--band 0.1:40", "Nyquist frequency 32 Hz"],
    );
    let out = runner(&[&"target", &"--rig", &lin, &"--band", &"0.1:33", &"--out", &csv]);
    assert_fails(&out, 1, &["--band 0.1:33", "Nyquist"]);
    assert_fails(&runner(&[&"frf", &"--rig", &lin, &"--band", &"5:1", &"--out", &csv]), 2, &["--band", "lo < hi"]);
    let missing = dir.path().join("no_such_target.csv");
    assert_fails(
        &iterate(&lin, &missing, dir.path(), &["--method", "newton"]),
        2,
        &["invalid value 'newton'", "--method", "conventional", "sysid"],
    );
    assert_fails(
        &iterate(&lin, &missing, &dir.path().join("o"), &["--method", "sysid"]),
        1,
        &["target file", "no_such_target.csv", "does not exist"],
    );
    assert_fails(
        &iterate(&lin, &csv, &dir.path().join("empty"), &["--method", "sysid", "--resume"]),
        1,
        &["--resume", "empty", "no convergence.csv"],
    );
    assert!(!csv.exists());
}

/// Options the study would ignore are refused by name on a one-channel rig, as on others (the
/// check runs before the target is read, so no target is needed).
#[test]
fn options_that_do_not_apply_are_refused_by_name() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let lin = rig(dir.path(), 0.0);
    let target = dir.path().join("not_read.csv");
    let out = dir.path().join("o");
    for (options, needles) in [
        (
            &["--method", "conventional", "--sysid-rate-of", "y"][..],
            &["--sysid-rate-of", "--method sysid", "conventional"][..],
        ),
        (&["--method", "conventional", "--degree", "5"], &["--degree", "--method sysid", "conventional"]),
        (&["--method", "broyden", "--ident-repeats", "3"], &["--ident-repeats", "broyden"]),
        (&["--method", "sysid", "--ident-rms", "0.5"], &["--ident-rms", "sine", "default"]),
        (&["--method", "sysid", "--ident", "random", "--ident-frequency", "2"], &["--ident-frequency", "random"]),
        (&["--method", "inverse", "--fit-num", "2"], &["--fit-num", "without a rational fit"]),
        (&["--method", "sysid", "--frf-rms", "1"], &["--frf-rms", "--sysid-frf-rms"]),
    ] {
        assert_fails(&iterate(&lin, &target, &out, options), 1, needles);
    }
    assert!(!out.exists(), "a refused study writes nothing");
}

/// A real kill -9 in the middle of an iteration, then `--resume`: the finished records equal an
/// uninterrupted run's byte for byte. Long records (2^16 samples) make each run slow enough to
/// be caught between runs.
#[test]
fn kill_nine_mid_iteration_then_resume_loses_nothing() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let n = 65536;
    let rig_path = dir.path().join("long.yaml");
    std::fs::write(
        &rig_path,
        format!(
            "fmu: {}\nsample_rate: 64\nrecord_length: {n}\ndrive:\n  - {{ name: drive, variable: drive, unit: m, limits: {{ peak: 10.0 }} }}\nresponse:\n  - {{ name: y, variable: y, unit: m }}\nparameters:\n  kp: 0.4\n",
            fmu().display()
        ),
    )
    .unwrap();
    let target = dir.path().join("target.csv");
    succeed(runner(&[
        &"target",
        &"--rig",
        &rig_path,
        &"--rms",
        &"1.0",
        &"--seed",
        &"3",
        &"--record-length",
        &n.to_string(),
        &"--out",
        &target,
    ]));
    let iteration = |out: &Path| -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_runner"));
        c.args([
            "--quiet", "iterate", "--method", "sysid", "--gain", "0.5", "--runs", "12", "--tol", "1e-12", "--noise",
            "0.05",
        ])
        .arg("--rig")
        .arg(&rig_path)
        .arg("--target")
        .arg(&target)
        .arg("--out")
        .arg(out);
        c
    };
    let reference = dir.path().join("reference");
    // --tol 1e-12 under 5% noise is never reached: every run is used.
    assert_eq!(iteration(&reference).output().unwrap().status.code(), Some(exit::RUNS_USED_UP));
    let full = std::fs::read_to_string(reference.join("convergence.csv")).unwrap();
    assert!(full.lines().count() >= 6, "reference ran too few runs to interrupt:\n{full}");

    let killed = dir.path().join("killed");
    let mut child =
        iteration(&killed).stdout(std::process::Stdio::null()).stderr(std::process::Stdio::null()).spawn().unwrap();
    let conv = killed.join("convergence.csv");
    let committed = |p: &Path| std::fs::read_to_string(p).map(|s| s.lines().count().saturating_sub(1)).unwrap_or(0);
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while committed(&conv) < 3 {
        assert!(std::time::Instant::now() < deadline, "iteration never reached run 2");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL
    let status = child.wait().unwrap();
    assert!(!status.success(), "the iteration finished before it could be killed");
    let at_kill = committed(&conv);
    assert!(at_kill < full.lines().count() - 1, "killed after the last run");

    let mut resume = iteration(&killed);
    resume.arg("--resume");
    let out = resume.output().unwrap();
    assert_eq!(out.status.code(), Some(exit::RUNS_USED_UP), "resume failed: {}", text(&out.stderr));
    assert_eq!(std::fs::read_to_string(&conv).unwrap(), full, "resumed after {at_kill} committed runs");
    assert_eq!(
        std::fs::read(killed.join("best_drive.csv")).unwrap(),
        std::fs::read(reference.join("best_drive.csv")).unwrap()
    );
}
