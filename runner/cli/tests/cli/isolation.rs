//! The isolated FMU host, end to end through the `runner` binary: FMUs that segfault, abort,
//! exit, hang or carry a truncated library each end with their own error and exit code within
//! the watchdog time plus 1 s, a broken fmi2Reset falls back to re-instantiation, a study
//! killed by a crash resumes to the uninterrupted result, and no extraction directory or host
//! process is left behind on any path (each command gets its own TMPDIR to check that).

use crate::support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use support::{Xml, compile_probe, probe_fmu, write_zip};

const EXIT_FMU_CRASHED: i32 = 8;
const EXIT_FMU_HUNG: i32 = 9;
/// `iterate` used its runs (--tol 0).
const EXIT_RUNS_USED_UP: i32 = 5;
/// Step 3 of the first run, where the misbehaving probes misbehave (fs = 64 Hz).
const CRASH_TIME: &str = "t = 0.046875 s";

/// A test directory with a private TMPDIR for the runner.
struct Scratch {
    dir: tempfile::TempDir,
}

impl Scratch {
    fn new() -> Scratch {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("tmp")).unwrap();
        Scratch { dir }
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    fn tmp(&self) -> PathBuf {
        self.path().join("tmp")
    }

    /// The runner with TMPDIR pointing into the scratch directory.
    fn command(&self, args: &[&dyn AsRef<std::ffi::OsStr>]) -> Command {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_runner"));
        cmd.args(args.iter().map(|a| a.as_ref())).env("TMPDIR", self.tmp()).current_dir(self.path());
        cmd
    }

    /// `run_within` a deadline no working command here comes near.
    fn run(&self, args: &[&dyn AsRef<std::ffi::OsStr>]) -> (Output, Duration) {
        self.run_within(args, Duration::from_secs(300))
    }

    /// Runs the runner to completion like `Command::output`, but fails the test after
    /// `deadline` instead of waiting for ever: a watchdog that never fires must not hang the
    /// suite. On the deadline the runner and its hosts are killed (by pid) before the panic.
    fn run_within(&self, args: &[&dyn AsRef<std::ffi::OsStr>], deadline: Duration) -> (Output, Duration) {
        let start = Instant::now();
        let mut child =
            self.command(args).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        // The pipes are read on threads, so neither fills up, and waited for with the same
        // deadline: a host left running would hold stderr open.
        let (tx, rx) = std::sync::mpsc::channel();
        let pipes: [(usize, Box<dyn std::io::Read + Send>); 2] =
            [(0, Box::new(child.stdout.take().unwrap())), (1, Box::new(child.stderr.take().unwrap()))];
        for (i, mut pipe) in pipes {
            let tx = tx.clone();
            std::thread::spawn(move || {
                let mut bytes = Vec::new();
                let _ = pipe.read_to_end(&mut bytes);
                let _ = tx.send((i, bytes));
            });
        }
        let overdue = |child: &mut std::process::Child| -> ! {
            let hosts = self.live_hosts();
            let _ = child.kill();
            let _ = child.wait();
            for pid in &hosts {
                let _ = Command::new("kill").arg("-KILL").arg(pid.to_string()).status();
            }
            let args: Vec<_> = args.iter().map(|a| a.as_ref().to_string_lossy().into_owned()).collect();
            panic!(
                "`runner {}` still running after {deadline:?}, far beyond the rig's watchdog: killed it and its \
                 hosts {hosts:?}. Did the watchdog not fire?",
                args.join(" ")
            );
        };
        let status = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break status;
            }
            if start.elapsed() > deadline {
                overdue(&mut child);
            }
            std::thread::sleep(Duration::from_millis(10));
        };
        let mut streams = [Vec::new(), Vec::new()];
        for _ in 0..2 {
            match rx.recv_timeout(deadline.saturating_sub(start.elapsed())) {
                Ok((i, bytes)) => streams[i] = bytes,
                Err(_) => overdue(&mut child),
            }
        }
        let [stdout, stderr] = streams;
        (Output { status, stdout, stderr }, start.elapsed())
    }

    /// What the runner left in its TMPDIR.
    fn leftovers(&self) -> Vec<String> {
        std::fs::read_dir(self.tmp()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect()
    }

    /// Host processes still running with this scratch directory's TMPDIR.
    fn live_hosts(&self) -> Vec<u32> {
        let needle = format!("TMPDIR={}", self.tmp().display());
        let mut pids = Vec::new();
        for entry in std::fs::read_dir("/proc").unwrap().flatten() {
            let Ok(pid) = entry.file_name().to_string_lossy().parse::<u32>() else { continue };
            let (Ok(cmdline), Ok(environ)) =
                (std::fs::read(entry.path().join("cmdline")), std::fs::read(entry.path().join("environ")))
            else {
                continue;
            };
            let has = |hay: &[u8], s: &str| hay.split(|b| *b == 0).any(|part| part == s.as_bytes());
            if has(&cmdline, "fmu-host") && has(&environ, &needle) {
                pids.push(pid);
            }
        }
        pids
    }

    /// A probe FMU built with `defines`, a rig for it (response `spring`, extra YAML lines) and
    /// a 64-sample drive; returns the rig path.
    fn probe(&self, name: &str, defines: &[&str], extra: &str) -> PathBuf {
        probe_fmu(self.path(), &format!("{name}.fmu"), &Xml::default(), defines);
        self.rig(name, &format!("{name}.fmu"), 64, extra)
    }

    fn rig(&self, name: &str, fmu: &str, record_length: usize, extra: &str) -> PathBuf {
        let text = format!(
            "fmu: {fmu}\nsample_rate: 64\nrecord_length: {record_length}\n{extra}drive:\n  - {{ name: x, variable: u, unit: m, limits: {{ peak: 10.0 }} }}\nresponse:\n  - {{ name: y, variable: spring, unit: m }}\n"
        );
        let path = self.path().join(format!("{name}.yaml"));
        std::fs::write(&path, text).unwrap();
        path
    }

    fn drive(&self) -> PathBuf {
        let path = self.path().join("drive.csv");
        let mut text = String::from("time,x\n");
        for i in 0..64 {
            text.push_str(&format!("{},{}\n", i as f64 / 64.0, (i as f64 * 0.3).sin()));
        }
        std::fs::write(&path, text).unwrap();
        path
    }

    /// Simulates the 64-sample drive: a fraction of a second when the FMU works or crashes,
    /// the watchdog time when it hangs, so it runs within `DEADLINE`.
    fn simulate(&self, rig: &Path) -> (Output, Duration) {
        let (drive, out) = (self.drive(), self.path().join("response.csv"));
        self.run_within(&[&"simulate", &"--rig", &rig, &"--drive", &drive, &"--out", &out], DEADLINE)
    }
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The command failed with `code`, within `limit`, saying all of `needles`, leaving nothing behind.
fn assert_failure(s: &Scratch, (out, elapsed): (Output, Duration), code: i32, limit: Duration, needles: &[&str]) {
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(code), "exit status {:?}; stderr:\n{err}", out.status);
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}:\n{err}");
    }
    assert!(elapsed < limit, "took {elapsed:?}, more than {limit:?}");
    eprintln!("exit {code} after {:.2} s: {}", elapsed.as_secs_f64(), err.trim());
    assert_eq!(s.leftovers(), Vec::<String>::new(), "temporary files left behind");
    assert_eq!(s.live_hosts(), Vec::<u32>::new(), "host processes left running");
}

/// Every failure is reported within the watchdog time (1 s here) plus 1 s; crashes at once.
const LIMIT: Duration = Duration::from_secs(2);
const WATCHDOG: &str = "watchdog: 1\n";
/// How long a `simulate` here may take before the test kills it and fails (`Scratch::run_within`):
/// 10× the watchdog and 5× `LIMIT`, so a slow but working runner fails on `LIMIT`'s clearer
/// message, while one whose watchdog never fires fails here instead of hanging the suite.
const DEADLINE: Duration = Duration::from_secs(10);

#[test]
fn segfault_in_do_step_is_a_crash_error_naming_call_time_and_signal() {
    let s = Scratch::new();
    let rig = s.probe("segv", &["PROBE_SEGV"], WATCHDOG);
    let result = s.simulate(&rig);
    assert_failure(
        &s,
        result,
        EXIT_FMU_CRASHED,
        LIMIT,
        &["FMU 'segv.fmu' crashed in fmi2DoStep", CRASH_TIME, "signal 11 (SIGSEGV", "the runner survived"],
    );
}

#[test]
fn abort_in_do_step_is_a_crash_error() {
    let s = Scratch::new();
    let rig = s.probe("abort", &["PROBE_ABORT"], WATCHDOG);
    let result = s.simulate(&rig);
    assert_failure(&s, result, EXIT_FMU_CRASHED, LIMIT, &["'abort.fmu' crashed in fmi2DoStep", CRASH_TIME, "SIGABRT"]);
}

#[test]
fn exit_in_do_step_is_a_crash_error_with_the_status() {
    let s = Scratch::new();
    let rig = s.probe("exit", &["PROBE_EXIT"], WATCHDOG);
    let result = s.simulate(&rig);
    assert_failure(&s, result, EXIT_FMU_CRASHED, LIMIT, &["crashed in fmi2DoStep", CRASH_TIME, "exited with status 7"]);
}

#[test]
fn truncated_library_dies_of_sigbus_while_loading() {
    let s = Scratch::new();
    let build = s.path().join("build");
    std::fs::create_dir(&build).unwrap();
    let so = std::fs::read(compile_probe(&build, &[])).unwrap();
    // ELF and program headers intact, the segments they map cut off: the loader's first read
    // of the dynamic section faults
    write_zip(
        &s.path().join("truncated.fmu"),
        &[
            ("modelDescription.xml", Xml::default().render().into_bytes()),
            ("binaries/linux64/probe.so", so[..4096].to_vec()),
        ],
    );
    let rig = s.rig("truncated", "truncated.fmu", 64, WATCHDOG);
    let result = s.simulate(&rig);
    assert_failure(
        &s,
        result,
        EXIT_FMU_CRASHED,
        LIMIT,
        &["'truncated.fmu' crashed in loading the library", "SIGBUS", "truncated or corrupt shared library"],
    );
}

#[test]
fn endless_loop_in_do_step_is_ended_by_the_watchdog() {
    let s = Scratch::new();
    let rig = s.probe("hang", &["PROBE_HANG"], WATCHDOG);
    let result = s.simulate(&rig);
    assert_failure(
        &s,
        result,
        EXIT_FMU_HUNG,
        LIMIT,
        &["FMU 'hang.fmu' hung in fmi2DoStep", CRASH_TIME, "1 s watchdog", "host process was killed"],
    );
}

/// The FRF table `runner frf` writes for `rig` (10 frames: 10 runs, so 9 restarts).
fn frf(s: &Scratch, rig: &Path, name: &str) -> (Output, String) {
    let out = s.path().join(format!("{name}.csv"));
    let (result, _) = s.run(&[&"frf", &"--rig", &rig, &"--band", &"1:5", &"--frames", &"4", &"--out", &out]);
    let table = std::fs::read_to_string(&out).unwrap_or_default();
    (result, table)
}

#[test]
fn broken_reset_falls_back_to_reinstantiation_once_for_the_run() {
    let s = Scratch::new();
    let good = s.probe("good", &[], "");
    let broken = s.probe("broken", &["PROBE_BROKEN_RESET"], "");
    let broken_in_process = s.rig("broken-in-process", "broken.fmu", 64, "isolation: in-process\n");
    let (ok, reference) = frf(&s, &good, "good");
    assert!(ok.status.success(), "{}", stderr(&ok));
    for (rig, name) in [(&broken, "broken"), (&broken_in_process, "broken-in-process")] {
        let (result, table) = frf(&s, rig, name);
        let err = stderr(&result);
        assert!(result.status.success(), "{name}: {err}");
        assert_eq!(table, reference, "{name}: re-instantiating gives the results of a working reset");
        let warnings: Vec<&str> = err.lines().filter(|l| l.contains("instantiating FMU 'broken.fmu' again")).collect();
        assert_eq!(warnings.len(), 1, "{name}: one warning for the run, then the choice is remembered:\n{err}");
        assert!(
            warnings[0].contains("fmi2Reset failed") && warnings[0].contains("fmi2Reset is not implemented"),
            "{err}"
        );
    }
    assert_eq!(s.leftovers(), Vec::<String>::new());
}

#[test]
fn broken_reset_without_a_working_fallback_is_an_fmu_error() {
    let s = Scratch::new();
    let rig = s.probe("once", &["PROBE_BROKEN_RESET", "PROBE_INSTANTIATE_ONCE"], "");
    let (result, _) = frf(&s, &rig, "once");
    let err = stderr(&result);
    assert_eq!(result.status.code(), Some(3), "{err}");
    assert!(err.contains("fmi2Reset is not implemented"), "the warning quotes why the reset failed:\n{err}");
    assert!(err.contains("fmi2Instantiate failed") && err.contains("instantiated once per process"), "{err}");
    assert_eq!(s.leftovers(), Vec::<String>::new());
}

#[test]
fn in_process_isolation_gives_the_same_responses_as_the_host() {
    let s = Scratch::new();
    let isolated = s.probe("iso", &[], "isolation: process\n");
    let in_process = s.rig("inproc", "iso.fmu", 64, "isolation: in-process\n");
    let (a, _) = s.simulate(&isolated);
    assert!(a.status.success(), "{}", stderr(&a));
    let first = std::fs::read_to_string(s.path().join("response.csv")).unwrap();
    let (b, _) = s.simulate(&in_process);
    assert!(b.status.success(), "{}", stderr(&b));
    assert_eq!(std::fs::read_to_string(s.path().join("response.csv")).unwrap(), first);
    assert_eq!(s.leftovers(), Vec::<String>::new());
}

#[test]
fn stale_extraction_directories_are_reaped_only_when_ours_and_orphaned() {
    let s = Scratch::new();
    let rig = s.probe("good", &[], "");
    let mut child = Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let header = "runner FMU extraction directory v1";
    let make = |name: &str, marker: Option<String>| {
        let d = s.tmp().join(name);
        std::fs::create_dir_all(d.join("fmu/binaries")).unwrap();
        if let Some(m) = marker {
            std::fs::write(d.join("runner-fmu-owner"), m).unwrap();
        }
    };
    make("runner-fmu-stale1", Some(format!("{header}\npid {dead}\nstart 1\n")));
    make("runner-fmu-unmarked", None);
    make("runner-fmu-alive", Some(format!("{header}\npid {}\nstart unknown\n", std::process::id())));
    let (out, _) = s.simulate(&rig);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut left = s.leftovers();
    left.sort();
    assert_eq!(left, vec!["runner-fmu-alive", "runner-fmu-unmarked"]);
}

/// Sends `signal` to a runner whose FMU hangs (so it is mid-run for sure), then checks the
/// exit status and that the extraction directory and the host are gone.
fn interrupted_run_cleans_up(signal: i32, code: i32) {
    let s = Scratch::new();
    let rig = s.probe("hang", &["PROBE_HANG"], "watchdog: 60\n");
    let (drive, out) = (s.drive(), s.path().join("response.csv"));
    let mut child = s
        .command(&[&"simulate", &"--rig", &rig, &"--drive", &drive, &"--out", &out])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // the host is up and the FMU is looping once a host process exists for a while
    let deadline = Instant::now() + Duration::from_secs(10);
    while s.live_hosts().is_empty() || s.leftovers().is_empty() {
        assert!(Instant::now() < deadline, "the host never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(200));
    let sent = Command::new("kill").arg(format!("-{signal}")).arg(child.id().to_string()).status().unwrap();
    assert!(sent.success());
    let status = child.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    assert_eq!(status.code(), Some(code), "{status:?}: {err}");
    assert!(err.contains("removing temporary FMU directories"), "{err}");
    assert_eq!(s.leftovers(), Vec::<String>::new());
    let deadline = Instant::now() + Duration::from_secs(2);
    while !s.live_hosts().is_empty() {
        assert!(Instant::now() < deadline, "host still running: {:?}", s.live_hosts());
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn sigterm_removes_the_extraction_and_ends_the_host() {
    interrupted_run_cleans_up(15, 143);
}

#[test]
fn sigint_removes_the_extraction_and_ends_the_host() {
    interrupted_run_cleans_up(2, 130);
}

#[test]
fn a_runner_killed_outright_loses_its_host_and_the_next_runner_reaps_its_directory() {
    let s = Scratch::new();
    let rig = s.probe("hang", &["PROBE_HANG"], "watchdog: 60\n");
    let (drive, out) = (s.drive(), s.path().join("response.csv"));
    let mut child = s.command(&[&"simulate", &"--rig", &rig, &"--drive", &drive, &"--out", &out]).spawn().unwrap();
    let deadline = Instant::now() + Duration::from_secs(10);
    while s.live_hosts().is_empty() || s.leftovers().is_empty() {
        assert!(Instant::now() < deadline, "the host never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL: no cleanup can run
    child.wait().unwrap();
    let left = s.leftovers();
    assert_eq!(left.len(), 1, "{left:?}");
    // the host, its FMU in an endless loop, notices that its parent is gone
    let deadline = Instant::now() + Duration::from_secs(2);
    while !s.live_hosts().is_empty() {
        assert!(Instant::now() < deadline, "orphaned host still running: {:?}", s.live_hosts());
        std::thread::sleep(Duration::from_millis(20));
    }
    let (out, _) = s.run(&[&"info", &s.path().join("hang.fmu")]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(s.leftovers(), Vec::<String>::new(), "the next runner reaps the orphaned directory");
}

fn convergence(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("convergence.csv")).unwrap()
}

#[test]
fn study_killed_by_a_crash_at_run_5_resumes_to_the_uninterrupted_result() {
    let s = Scratch::new();
    // conventional iteration measures its FRF with 10 frames (10 runs); iteration run 5 is the
    // 15th run of the process
    probe_fmu(s.path(), "good.fmu", &Xml::default(), &[]);
    probe_fmu(s.path(), "crashing.fmu", &Xml::default(), &["PROBE_SEGV", "PROBE_CRASH_RUN=15"]);
    let good = s.rig("good", "good.fmu", 512, "");
    let study = s.rig("study", "rig.fmu", 512, "");
    let target = s.path().join("target.csv");
    let (out, _) = s.run(&[&"target", &"--rig", &good, &"--band", &"0.2:4", &"--rms", &"0.5", &"--out", &target]);
    assert!(out.status.success(), "{}", stderr(&out));
    let iterate = |rig: &Path, out: &Path, resume: bool| {
        let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> =
            vec![&"iterate", &"--rig", &rig, &"--target", &target, &"--method", &"conventional", &"--band", &"0.2:4"];
        args.extend([&"--tol" as &dyn AsRef<std::ffi::OsStr>, &"0", &"--runs", &"8", &"--out", &out]);
        if resume {
            args.push(&"--resume");
        }
        s.run(&args).0
    };
    let reference = s.path().join("reference");
    let out = iterate(&good, &reference, false);
    assert_eq!(out.status.code(), Some(EXIT_RUNS_USED_UP), "{}", stderr(&out));

    let records = s.path().join("records");
    std::fs::copy(s.path().join("crashing.fmu"), s.path().join("rig.fmu")).unwrap();
    let crashed = iterate(&study, &records, false);
    let err = stderr(&crashed);
    assert_eq!(crashed.status.code(), Some(EXIT_FMU_CRASHED), "{err}");
    assert!(err.contains("'rig.fmu' crashed in fmi2DoStep") && err.contains("SIGSEGV"), "{err}");
    let partial = convergence(&records);
    let full = convergence(&reference);
    assert_eq!(partial.lines().count(), 1 + 5, "header, start and runs 1-4 survive the crash:\n{partial}");
    assert!(full.starts_with(&partial), "the records before the crash are the uninterrupted ones");

    // the vendor fixes the FMU: same GUID, working binary
    std::fs::copy(s.path().join("good.fmu"), s.path().join("rig.fmu")).unwrap();
    let resumed = iterate(&study, &records, true);
    let err = stderr(&resumed);
    assert_eq!(resumed.status.code(), Some(EXIT_RUNS_USED_UP), "{err}");
    assert!(err.contains("the FMU archive changed") && err.contains("GUID is the same"), "{err}");
    assert_eq!(convergence(&records), full);
    for record in ["drive_008.csv", "response_008.csv", "best_drive.csv"] {
        assert_eq!(
            std::fs::read(records.join(record)).unwrap(),
            std::fs::read(reference.join(record)).unwrap(),
            "{record} differs from the uninterrupted study"
        );
    }
    assert_eq!(s.leftovers(), Vec::<String>::new());
}

#[test]
fn library_proxy_reports_a_crash_and_starts_a_new_host_for_the_next_run() {
    runner_rig::simulate::host::set_host_program(env!("CARGO_BIN_EXE_runner"));
    let s = Scratch::new();
    let rig = s.probe("second", &["PROBE_SEGV", "PROBE_CRASH_RUN=2"], "");
    let mut system = runner_rig::simulate::FmuSystem::from_rig_file(&rig).unwrap();
    assert!(system.is_isolated());
    let drive = vec![(0..64).map(|i| (i as f64 * 0.3).sin()).collect::<Vec<f64>>()];
    let first = system.play(&drive, runner_core::RunMode::Transient).unwrap();
    match system.play(&drive, runner_core::RunMode::Transient) {
        Err(runner_rig::Error::FmuCrashed { fmu, function, time, how }) => {
            assert_eq!((fmu.as_str(), function.as_str(), time), ("second.fmu", "fmi2DoStep", 3.0 / 64.0));
            assert!(how.contains("SIGSEGV"), "{how}");
        }
        other => panic!("expected a crash, got {other:?}"),
    }
    // a new host counts its runs from 1 again
    assert_eq!(system.play(&drive, runner_core::RunMode::Transient).unwrap(), first);
}

#[test]
fn each_archive_is_extracted_once_per_process() {
    let s = Scratch::new();
    let a = s.probe("a", &[], "isolation: in-process\n");
    std::fs::copy(s.path().join("a.fmu"), s.path().join("copy.fmu")).unwrap();
    let copy = s.rig("copy", "copy.fmu", 64, "isolation: in-process\n");
    let other = s.probe("other", &["PROBE_BROKEN_RESET"], "isolation: in-process\n");
    let open = |rig: &Path| runner_rig::simulate::FmuSystem::from_rig_file(rig).unwrap();
    let (first, second, same_bytes, different) = (open(&a), open(&a), open(&copy), open(&other));
    assert_eq!(first.fmu().root(), second.fmu().root());
    assert_eq!(first.fmu().root(), same_bytes.fmu().root(), "the cache is by content, not by path");
    assert_ne!(first.fmu().root(), different.fmu().root());
    assert!(first.fmu().root().starts_with(std::env::temp_dir()));
    assert!(first.fmu().private_dir().unwrap().join("runner-fmu-owner").exists());
}
