//! Running the `runner` binary for the CLI end-to-end tests: the bundled models, the skip when a
//! plant's FMU is not packed, and the checks on exit code and output every test repeats.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// One command-line argument: a literal or a path.
pub type Arg<'a> = &'a dyn AsRef<OsStr>;

/// The repository root, where the example scripts' relative paths start.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).unwrap().to_path_buf()
}

/// The bundled rig YAMLs and the FMUs `fmu-pack` writes beside them.
pub fn models() -> PathBuf {
    root().join("models")
}

use crate::skip_support;

/// Whether models/`plant`.fmu is packed; when not, the test fails under CI and is skipped
/// visibly elsewhere (`skip_support`).
pub fn built(plant: &str) -> bool {
    skip_support::available(
        models().join(format!("{plant}.fmu")).exists(),
        &format!("models/{plant}.fmu not built"),
        &format!("run `cargo run --release -p fmu-pack -- {plant}`"),
    )
}

/// Runs the binary with `args` and waits for it.
pub fn runner(args: &[Arg]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_runner")).args(args.iter().map(|a| a.as_ref())).output().unwrap()
}

/// Runs the binary with `args` from the repository root.
pub fn runner_at_root(args: &[Arg]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_runner"))
        .args(args.iter().map(|a| a.as_ref()))
        .current_dir(root())
        .output()
        .unwrap()
}

/// `runner iterate --rig rig --target target` with `options`, writing into `out`.
pub fn iterate(rig: &Path, target: &Path, out: &Path, options: &[&str]) -> Output {
    let mut args: Vec<Arg> = vec![&"iterate", &"--rig", &rig, &"--target", &target, &"--out", &out];
    args.extend(options.iter().map(|a| a as Arg));
    runner(&args)
}

/// Captured output as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Asserts success (showing both streams otherwise) and returns stdout.
pub fn succeed(out: Output) -> String {
    assert!(
        out.status.success(),
        "exit {:?}\nstdout: {}\nstderr: {}",
        out.status.code(),
        text(&out.stdout),
        text(&out.stderr)
    );
    text(&out.stdout)
}

/// Asserts exit code `code` (showing both streams otherwise) and returns stdout: for `iterate`,
/// whose code tells its outcome (`runner_study::exit`).
pub fn exits(out: Output, code: i32) -> String {
    assert_eq!(out.status.code(), Some(code), "stdout: {}\nstderr: {}", text(&out.stdout), text(&out.stderr));
    text(&out.stdout)
}

/// Asserts exit code 1 and returns stderr.
pub fn fail(out: Output) -> String {
    assert_eq!(out.status.code(), Some(1), "stdout: {}\nstderr: {}", text(&out.stdout), text(&out.stderr));
    text(&out.stderr)
}

/// Asserts exit code `code` and that stderr contains every one of `parts`.
pub fn assert_fails(out: &Output, code: i32, parts: &[&str]) {
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "stderr: {err}");
    for p in parts {
        assert!(err.contains(p), "stderr lacks {p:?}: {err}");
    }
}

/// The error % column of `dir`/convergence.csv, run 0 first.
pub fn convergence(dir: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join("convergence.csv")).unwrap();
    text.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect()
}
