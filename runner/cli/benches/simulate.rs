//! The same 2048-step drive through the Duffing rig (k′ = 0.4, fs = 64 Hz, 8 RK4 substeps), all
//! ways side by side in one run:
//! - native: `NativeSystem<Duffing>`, the plant without FMI (the floor);
//! - runner in-library: `FmuSystem` on models/duffing.fmu, in-process and in an isolated host;
//! - runner whole process: `runner simulate` on a drive CSV (the default rig: isolated host),
//!   for the 2048-sample record and for a long one (32 × 2048 samples), so process start,
//!   extraction and CSV files show apart from the per-step cost;
//! - fmpy `simulate_fmu` (tests/python/bench_fmpy.py --serve, archive pre-extracted), when
//!   `.venv/bin/python` with fmpy exists.
//!
//! The machine is shared and its speed drifts, so the ways are interleaved: each round runs the
//! native loop and the in-process runner in turn, run by run, 10 times each (the shortest
//! counts), then the isolated runner 10 times (the shortest counts) and every other way once, in
//! a rotating order; every ratio is formed within a round, and the median over rounds is printed
//! with its spread. The load average is printed before and after.
//!
//! `cargo bench -p runner --bench simulate [-- --rounds 25]` (needs `cargo run --release -p fmu-pack`
//! for models/duffing.fmu; without it only the native loop runs).

use std::f64::consts::PI;
use std::hint::black_box;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::time::Instant;

use runner_core::RunMode;
use runner_core::System;
use runner_native::NativeSystem;
use runner_rig::rig::{Isolation, Rig};
use runner_rig::simulate::FmuSystem;

const N: usize = 2048;
const FS: f64 = 64.0;
/// The long record of the whole-process figure, in multiples of N.
const LONG: usize = 32;
/// Runs per round of each in-library way, interleaved run by run (the shortest counts).
const REPS: usize = 10;

/// The drive used by every way: a deterministic multi-sine, rms about 1.
fn drive(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 / FS;
            [0.3, 0.9, 1.7, 2.6, 4.1].iter().enumerate().map(|(j, f)| 0.63 * (2.0 * PI * f * t + j as f64).sin()).sum()
        })
        .collect()
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

/// One way of running the record: a name, the steps one run takes, and how to time one run.
struct Way {
    name: &'static str,
    steps: usize,
    /// Native and in-process: timed [`REPS`] times per round, interleaved run by run with each
    /// other. The isolated host is timed [`REPS`] times back to back instead (its pipe round
    /// trips would disturb the caches of whatever runs next), the whole processes once.
    quick: bool,
    reps: usize,
    run: Box<dyn FnMut() -> f64>,
    seconds: Vec<f64>,
}

impl Way {
    fn new(name: &'static str, steps: usize, quick: bool, reps: usize, run: impl FnMut() -> f64 + 'static) -> Way {
        Way { name, steps, quick, reps, run: Box::new(run), seconds: Vec::new() }
    }
}

fn library(mut system: impl System + 'static, x: Vec<Vec<f64>>) -> impl FnMut() -> f64 {
    move || {
        let t = Instant::now();
        black_box(system.run(black_box(&x), RunMode::Transient).expect("the run succeeds"));
        t.elapsed().as_secs_f64()
    }
}

fn whole_process(runner: PathBuf, rig: PathBuf, drive: PathBuf, out: PathBuf) -> impl FnMut() -> f64 {
    move || {
        let t = Instant::now();
        let status = Command::new(&runner)
            .args(["-q", "simulate", "--rig"])
            .arg(&rig)
            .arg("--drive")
            .arg(&drive)
            .arg("--out")
            .arg(&out)
            .stdout(Stdio::null())
            .status()
            .expect("runner starts");
        let s = t.elapsed().as_secs_f64();
        assert!(status.success(), "runner simulate failed: {status}");
        s
    }
}

/// The fmpy script in serving mode: one Python process, timed runs on request.
struct Fmpy {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl Fmpy {
    fn start(python: &Path) -> Result<(Fmpy, usize), String> {
        let script = root().join("tests/python/bench_fmpy.py");
        let mut child = Command::new(python)
            .arg(&script)
            .arg("--serve")
            .arg("--fmu")
            .arg(root().join("models/duffing.fmu"))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| format!("{}: {e}", python.display()))?;
        let stdin = child.stdin.take().expect("piped");
        let mut stdout = BufReader::new(child.stdout.take().expect("piped"));
        let mut line = String::new();
        stdout.read_line(&mut line).map_err(|e| e.to_string())?;
        let steps = line
            .strip_prefix("ready ")
            .and_then(|s| s.trim().parse().ok())
            .ok_or_else(|| format!("bench_fmpy.py did not start (said {line:?})"))?;
        Ok((Fmpy { child, stdin, stdout }, steps))
    }

    fn time(&mut self, k: usize) -> f64 {
        writeln!(self.stdin, "run {k}").expect("fmpy script alive");
        let mut line = String::new();
        self.stdout.read_line(&mut line).expect("fmpy answers");
        line.trim().parse().unwrap_or_else(|_| panic!("fmpy said {line:?}"))
    }
}

impl Drop for Fmpy {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 { s[n / 2] } else { 0.5 * (s[n / 2 - 1] + s[n / 2]) }
}

fn spread(v: &[f64]) -> (f64, f64) {
    (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let rounds = args
        .iter()
        .position(|a| a == "--rounds")
        .and_then(|i| args.get(i + 1))
        .map(|s| s.parse::<usize>().expect("--rounds takes a number"))
        .unwrap_or(25)
        .max(1);
    let load_before = load_average();
    let x = vec![drive(N)];
    let mut ways: Vec<Way> = Vec::new();

    let native = NativeSystem::<duffing::Duffing>::new(FS, &[("kp", 0.4)], &["drive"], &["y"]).unwrap();
    let mut check_native = NativeSystem::<duffing::Duffing>::new(FS, &[("kp", 0.4)], &["drive"], &["y"]).unwrap();
    ways.push(Way::new("native loop, NativeSystem<Duffing>", N, true, REPS, library(native, x.clone())));

    let rig_path = root().join("models/duffing.yaml");
    let fmu_built = root().join("models/duffing.fmu").exists();
    let tmp = tempfile::tempdir().expect("a temporary directory");
    let mut fmpy = None;
    if fmu_built {
        runner_rig::simulate::host::set_host_program(env!("CARGO_BIN_EXE_runner"));
        let mut worst = 0.0f64;
        for (name, isolation) in [
            ("runner in-library, FmuSystem in-process", Isolation::InProcess),
            ("runner in-library, FmuSystem isolated host", Isolation::Process),
        ] {
            let mut config = Rig::load(&rig_path).expect("models/duffing.yaml loads");
            config.config.isolation = Some(isolation);
            let mut fmu = FmuSystem::new(config).expect("the Duffing FMU instantiates");
            // the FMU and the native loop compute the same response (same plant, same hold)
            let (a, b) = (fmu.run(&x, RunMode::Transient).unwrap(), check_native.run(&x, RunMode::Transient).unwrap());
            worst = worst.max(a[0].iter().zip(&b[0]).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max));
            let quick = isolation == Isolation::InProcess;
            ways.push(Way::new(name, N, quick, REPS, library(fmu, x.clone())));
        }
        println!("FMU against native loop: max |Δy| = {worst:.1e} m over {N} samples");
        assert!(worst < 1e-12, "the FMU and the native loop disagree by {worst}");

        let runner_bin = PathBuf::from(env!("CARGO_BIN_EXE_runner"));
        for (name, n) in [
            ("runner whole process, `runner simulate`", N),
            ("runner whole process, `runner simulate`, long", LONG * N),
        ] {
            let d = drive(n);
            let csv = tmp.path().join(format!("drive_{n}.csv"));
            let mut text = String::from("time,drive [m]\n");
            d.iter().enumerate().for_each(|(i, v)| text.push_str(&format!("{},{v:?}\n", i as f64 / FS)));
            std::fs::write(&csv, text).expect("drive CSV written");
            let out = tmp.path().join(format!("response_{n}.csv"));
            ways.push(Way::new(name, n, false, 1, whole_process(runner_bin.clone(), rig_path.clone(), csv, out)));
        }

        let python =
            std::env::var_os("BENCH_PYTHON").map(PathBuf::from).unwrap_or_else(|| root().join(".venv/bin/python"));
        match Fmpy::start(&python) {
            Ok((f, steps)) => fmpy = Some((f, steps)),
            Err(e) => println!("fmpy: skipped ({e}; `bash tests/setup.sh --python` makes the venv)"),
        }
    } else {
        println!(
            "models/duffing.fmu not built: only the native loop (run `cargo run --release -p fmu-pack -- duffing`)"
        );
    }
    let fmpy_steps = fmpy.as_ref().map(|f| f.1);
    if let Some((mut f, steps)) = fmpy.take() {
        ways.push(Way::new("fmpy 0.3 simulate_fmu, input array", steps, false, 1, move || f.time(1)));
    }

    // warm-up, then the rounds
    for w in ways.iter_mut() {
        (w.run)();
    }
    let start = Instant::now();
    let quick: Vec<usize> = (0..ways.len()).filter(|&i| ways[i].quick).collect();
    let slow: Vec<usize> = (0..ways.len()).filter(|&i| !ways[i].quick).collect();
    for r in 0..rounds {
        // the in-library ways run by run in turn, so their ratios compare neighbouring runs
        let mut best = vec![f64::INFINITY; quick.len()];
        for rep in 0..REPS {
            for j in 0..quick.len() {
                let q = (r + rep + j) % quick.len();
                best[q] = best[q].min((ways[quick[q]].run)());
            }
        }
        quick.iter().zip(best).for_each(|(&i, s)| ways[i].seconds.push(s));
        for j in 0..slow.len() {
            let w = &mut ways[slow[(r + j) % slow.len()]];
            let s = (0..w.reps).map(|_| (w.run)()).fold(f64::INFINITY, f64::min);
            w.seconds.push(s);
        }
    }
    let elapsed = start.elapsed().as_secs_f64();
    let load_after = load_average();

    println!(
        "\nDuffing rig, k' = 0.4, fs = {FS} Hz, 8 RK4 substeps per step; {rounds} interleaved rounds in {elapsed:.1} s \
         (in-library: shortest of {REPS} runs per round); load average (1, 5, 15 min) {load_before} before, {load_after} after\n"
    );
    println!("| way | steps per run | µs per step, median (min–max over rounds) |");
    println!("| --- | --- | --- |");
    for w in &ways {
        let per_step: Vec<f64> = w.seconds.iter().map(|s| s / w.steps as f64 * 1e6).collect();
        let (lo, hi) = spread(&per_step);
        println!("| {} | {} | {:.3} ({lo:.3}–{hi:.3}) |", w.name, w.steps, median(&per_step));
    }
    let find = |prefix: &str| ways.iter().position(|w| w.name.starts_with(prefix));
    let ratio = |a: usize, b: usize| -> Vec<f64> {
        let (wa, wb) = (&ways[a], &ways[b]);
        wa.seconds.iter().zip(&wb.seconds).map(|(sa, sb)| (sa / wa.steps as f64) / (sb / wb.steps as f64)).collect()
    };
    println!("\n| ratio of µs per step, within each round | median | min–max |");
    println!("| --- | --- | --- |");
    let native = find("native").expect("always run");
    let in_process = find("runner in-library, FmuSystem in-process");
    let isolated = find("runner in-library, FmuSystem isolated");
    let whole = find("runner whole process, `runner simulate`, long");
    let whole_short = ways.iter().position(|w| w.name == "runner whole process, `runner simulate`");
    let fmpy = find("fmpy");
    let mut pairs = Vec::new();
    if let Some(a) = in_process {
        pairs.push(("runner in-process / native", a, native));
    }
    if let Some(a) = isolated {
        pairs.push(("runner isolated / native", a, native));
    }
    if let (Some(a), Some(b)) = (whole_short, in_process) {
        pairs.push(("runner simulate, 2048 samples / runner in-process", a, b));
    }
    if let (Some(a), Some(b)) = (whole, in_process) {
        pairs.push(("runner simulate, long record / runner in-process", a, b));
    }
    if let (Some(a), Some(b)) = (fmpy, in_process) {
        pairs.push(("fmpy / runner in-process", a, b));
    }
    if let (Some(a), Some(b)) = (fmpy, isolated) {
        pairs.push(("fmpy / runner isolated", a, b));
    }
    if let Some(a) = fmpy {
        pairs.push(("fmpy / native", a, native));
    }
    for (label, a, b) in pairs {
        let r = ratio(a, b);
        let (lo, hi) = spread(&r);
        println!("| {label} | {:.3} | {lo:.3}–{hi:.3} |", median(&r));
    }
    if let Some(steps) = fmpy_steps {
        println!("\n(fmpy takes {steps} steps for the {N} samples: it starts at the first and stops at the last)");
    }
}
