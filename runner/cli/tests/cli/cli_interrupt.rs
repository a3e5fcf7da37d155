//! SIGINT and SIGTERM stop a study cleanly (`runner_core::stop`): `runner iterate` on the bundled
//! Duffing FMU (models/duffing.fmu) is signalled once its log shows run 2, and must exit 130 /
//! 143 with the records, best drive, report and `summary.json` of the runs it completed, after
//! which `--resume` ends with the records of an uninterrupted study. Also `--json`, and a script
//! whose study is stopped. Long records (2^16 samples) make each run slow enough to be caught.

use crate::cli_support;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use cli_support::{built, exits, models, runner, succeed, text};
use runner_study::exit;

/// A Duffing rig (k′ = 0.4) with records of `n` samples.
fn rig(dir: &Path, n: usize) -> PathBuf {
    let path = dir.join(format!("duffing_{n}.yaml"));
    let yaml = format!(
        "fmu: {}\nsample_rate: 64\nrecord_length: {n}\ndrive:\n  - {{ name: drive, variable: drive, unit: m, limits: {{ peak: 10.0 }} }}\nresponse:\n  - {{ name: y, variable: y, unit: m }}\nparameters:\n  kp: 0.4\n",
        models().join("duffing.fmu").display()
    );
    std::fs::write(&path, yaml).unwrap();
    path
}

fn target(dir: &Path, rig: &Path, n: usize) -> PathBuf {
    let path = dir.join(format!("target_{n}.csv"));
    let n = n.to_string();
    succeed(runner(&[
        &"target",
        &"--rig",
        &rig,
        &"--rms",
        &"1.0",
        &"--seed",
        &"3",
        &"--record-length",
        &n,
        &"--out",
        &path,
    ]));
    path
}

/// The long study: --tol 1e-12 under 5% noise is never reached, so all 12 runs are made.
fn study(rig: &Path, target: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_runner"));
    c.args(["iterate", "--method", "sysid", "--runs", "12", "--tol", "1e-12", "--noise", "0.05"])
        .arg("--rig")
        .arg(rig)
        .arg("--target")
        .arg(target)
        .arg("--out")
        .arg(out)
        .args(extra);
    c
}

fn send(child: &Child, signal: i32) {
    // SAFETY: kill(2) on the pid of a child this test has not yet waited for.
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, signal) }, 0);
}

/// The runner's temporary FMU directories left in `tmp`.
fn leftovers(tmp: &Path) -> Vec<String> {
    let names = std::fs::read_dir(tmp).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned());
    names.filter(|n| n.starts_with("runner-fmu-")).collect()
}

/// Runs `command` with stderr piped, sends `signal` once stderr reports run 2 (the progress
/// lines a log gets when stderr is not a terminal), and returns the status and all of stderr;
/// checks that no temporary FMU directory is left.
fn signal_after_run_2(mut command: Command, signal: i32) -> (ExitStatus, String) {
    let tmp = tempfile::tempdir().unwrap();
    let mut child = command.env("TMPDIR", tmp.path()).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    let mut log = String::new();
    let mut sent = false;
    for line in BufReader::new(child.stderr.take().unwrap()).lines() {
        let line = line.unwrap();
        if !sent && line.starts_with("run 2/12: error ") {
            send(&child, signal);
            sent = true;
        }
        log.push_str(&line);
        log.push('\n');
    }
    assert!(sent, "run 2 was never reported:\n{log}");
    let status = child.wait().unwrap();
    assert_eq!(leftovers(tmp.path()), Vec::<String>::new(), "{log}");
    (status, log)
}

fn summary(dir: &Path) -> serde_json::Value {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

/// Completed runs in `dir`/convergence.csv (run 0 is not one).
fn recorded_runs(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("convergence.csv")).map_or(0, |s| s.lines().count().saturating_sub(2))
}

#[test]
fn sigint_stops_with_records_best_drive_report_and_summary_and_resume_completes_the_same_study() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let n = 65536;
    let rig = rig(dir.path(), n);
    let target = target(dir.path(), &rig, n);

    let stopped = dir.path().join("stopped");
    let (status, log) = signal_after_run_2(study(&rig, &target, &stopped, &[]), libc::SIGINT);
    assert_eq!(status.code(), Some(130), "{log}");
    let runs = recorded_runs(&stopped);
    assert!((2..12).contains(&runs), "{runs} runs recorded:\n{log}");
    let said = format!("interrupted at run {} by SIGINT: runs 1–{runs} are recorded in", runs + 1);
    assert!(log.contains(&said) && log.contains("; --resume continues"), "{log}");
    assert!(log.contains("runner: SIGINT received; stopping the study"), "{log}");
    assert!(!log.contains("removing temporary FMU directories"), "stopped at once instead of cleanly:\n{log}");
    for file in ["best_drive.drv", "best_drive.csv", "report.html", "summary.json"] {
        assert!(stopped.join(file).exists(), "{file} missing");
    }
    let s = summary(&stopped);
    assert_eq!(
        (s["outcome"].as_str(), s["exit_code"].as_i64(), s["signal"].as_str()),
        (Some("interrupted"), Some(130), Some("SIGINT"))
    );
    assert_eq!(s["runs"].as_u64(), Some(runs as u64));
    assert_eq!(s["errors_percent"].as_array().unwrap().len(), runs + 1);
    let report = std::fs::read_to_string(stopped.join("report.html")).unwrap();
    assert!(report.contains("interrupted: SIGINT stopped the study at run"), "the report says how it ended");

    let resumed = study(&rig, &target, &stopped, &["--resume", "--json"]).output().unwrap();
    let json: serde_json::Value = serde_json::from_str(&exits(resumed, exit::RUNS_USED_UP)).unwrap();
    assert_eq!((json["outcome"].as_str(), json["runs"].as_u64()), (Some("runs_used_up"), Some(12)));
    assert_eq!(json, summary(&stopped), "--json prints summary.json");

    let reference = dir.path().join("reference");
    let whole = study(&rig, &target, &reference, &["--json"]).output().unwrap();
    let uninterrupted: serde_json::Value = serde_json::from_str(&exits(whole, exit::RUNS_USED_UP)).unwrap();
    assert_eq!(json["errors_percent"], uninterrupted["errors_percent"]);
    assert_eq!(json["true_errors_percent"], uninterrupted["true_errors_percent"]);
    let convergence = |d: &Path| std::fs::read_to_string(d.join("convergence.csv")).unwrap();
    assert_eq!(convergence(&stopped), convergence(&reference), "resumed after {runs} runs");
    assert_eq!(
        std::fs::read(stopped.join("best_drive.csv")).unwrap(),
        std::fs::read(reference.join("best_drive.csv")).unwrap()
    );
}

#[test]
fn sigterm_stops_the_study_with_exit_code_143() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let n = 65536;
    let rig = rig(dir.path(), n);
    let target = target(dir.path(), &rig, n);
    let out = dir.path().join("stopped");
    let (status, log) = signal_after_run_2(study(&rig, &target, &out, &[]), libc::SIGTERM);
    assert_eq!(status.code(), Some(143), "{log}");
    assert!(log.contains(" by SIGTERM: ") && log.contains("; --resume continues"), "{log}");
    assert_eq!(summary(&out)["outcome"].as_str(), Some("interrupted"));
}

/// Stopped while measuring (once the manifest is written, before the FRF is done): no run is
/// recorded, the summary says so, and the same command starts the study again.
#[test]
fn sigint_while_measuring_records_no_run_and_the_study_starts_again() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let n = 65536;
    let rig = rig(dir.path(), n);
    let target = target(dir.path(), &rig, n);
    let out = dir.path().join("stopped");
    let tmp = tempfile::tempdir().unwrap();
    let child = study(&rig, &target, &out, &[])
        .env("TMPDIR", tmp.path())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while !out.join("manifest.yaml").exists() {
        assert!(Instant::now() < deadline, "the study never wrote its manifest");
        std::thread::sleep(Duration::from_millis(1));
    }
    send(&child, libc::SIGINT);
    let output = child.wait_with_output().unwrap();
    let log = text(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{log}");
    assert!(
        log.contains("interrupted by SIGINT before the first run completed: no run is recorded in ")
            && log.contains("run the study again to start it"),
        "{log}"
    );
    assert!(!log.contains("run 1/12") && !log.contains("... done in"), "the measurement was not abandoned:\n{log}");
    assert_eq!(leftovers(tmp.path()), Vec::<String>::new());
    let s = summary(&out);
    assert_eq!(
        (s["outcome"].as_str(), s["exit_code"].as_i64(), s["runs"].as_u64()),
        (Some("interrupted"), Some(130), Some(0))
    );
    assert!(s["best_run"].is_null() && !out.join("convergence.csv").exists());
    exits(study(&rig, &target, &out, &["-q"]).output().unwrap(), exit::RUNS_USED_UP);
    assert_eq!(summary(&out)["runs"].as_u64(), Some(12));
}

#[test]
fn json_prints_the_summary_of_a_converged_study() {
    if !built("duffing") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let rig = rig(dir.path(), 2048);
    let target = target(dir.path(), &rig, 2048);
    let out = dir.path().join("it");
    let result = cli_support::iterate(&rig, &target, &out, &["--method", "sysid", "--json"]);
    let stdout = exits(result, exit::SUCCESS);
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{e}: {stdout}"));
    assert_eq!(json, summary(&out));
    assert_eq!((json["outcome"].as_str(), json["exit_code"].as_i64()), (Some("converged"), Some(0)));
    let errors: Vec<f64> = json["errors_percent"].as_array().unwrap().iter().map(|e| e.as_f64().unwrap()).collect();
    let runs = json["runs"].as_u64().unwrap() as usize;
    assert_eq!((errors.len(), errors[0]), (runs + 1, 100.0));
    assert!(json["final_error_percent"].as_f64().unwrap() < 0.1, "{json}");
    let best = json["best_run"].as_u64().unwrap() as usize;
    assert_eq!(json["best_error_percent"].as_f64(), Some(errors[best]));
    assert!(json["improved"].as_bool().unwrap() && json["signal"].is_null());
    for file in ["best_drive", "report", "summary", "convergence"] {
        let path = json["files"][file].as_str().unwrap_or_else(|| panic!("no {file} in {json}"));
        assert!(Path::new(path).exists(), "{path}");
    }
    assert!(!stdout.contains("convergence ("), "the tables are not printed with --json");
}

/// Runs a script whose study (in `st`, 40 runs) is followed by `after`, sends SIGINT once the
/// study has recorded 2 runs, and returns the exit code, stderr and the time the script took
/// to end after the signal.
fn stop_a_script_study(around: (&str, &str), after: &str) -> (Option<i32>, String, Duration) {
    let dir = tempfile::tempdir().unwrap();
    let n = 65536;
    let rig = rig(dir.path(), n);
    let target = target(dir.path(), &rig, n);
    let script = dir.path().join("stopped.rhai");
    let study = "study(r, target, #{ method: \"sysid\", runs: 40, tol: 1e-12, noise: 0.05, dir: \"st\" });";
    std::fs::write(
        &script,
        format!(
            "let r = rig({rig:?});\nlet target = read_channel({target:?}, \"y\");\n{}{study}{}\n{after}\n",
            around.0, around.1
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_runner"))
        .arg("run")
        .arg(&script)
        .arg("--out")
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    while recorded_runs(&out.join("st")) < 2 {
        assert!(Instant::now() < deadline, "the script's study never reached run 2");
        std::thread::sleep(Duration::from_millis(2));
    }
    send(&child, libc::SIGINT);
    let started = Instant::now();
    let output = child.wait_with_output().unwrap();
    let took = started.elapsed();
    assert_eq!(summary(&out.join("st"))["outcome"].as_str(), Some("interrupted"));
    (output.status.code(), text(&output.stderr), took)
}

/// The study's error ends the script, saying where it stopped and how to continue.
#[test]
fn a_stopped_script_study_ends_the_script_with_130() {
    if !built("duffing") {
        return;
    }
    let (code, stderr, _) = stop_a_script_study(("", ""), "print(\"not reached\");");
    assert_eq!(code, Some(130), "{stderr}");
    assert!(stderr.contains("study: interrupted at run ") && stderr.contains("option 'resume' continues"), "{stderr}");
}

/// A script that catches its study's interruption and then computes forever is still stopped:
/// the engine's progress hook checks the stop request.
#[test]
fn a_script_that_catches_the_stop_and_loops_is_stopped_too() {
    if !built("duffing") {
        return;
    }
    let (code, stderr, took) = stop_a_script_study(("try { ", " } catch (e) { }"), "let i = 0;\nloop { i += 1; }");
    assert_eq!(code, Some(130), "{stderr}");
    // the study's own message says "interrupted at run k by SIGINT"; the wall-clock guard "stopped: ..."
    assert!(stderr.contains("interrupted by SIGINT") && !stderr.contains("stopped: the script"), "{stderr}");
    assert!(took < Duration::from_secs(30), "the script kept computing for {took:?}");
}
