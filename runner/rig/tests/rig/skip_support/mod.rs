//! A test whose input is missing (a packed FMU, the Python venv, a browser): under CI it fails,
//! elsewhere it is skipped visibly. `CI` set (and not "0" or "false") means CI; `bash
//! tests/run.sh`, the project's test command, sets it, so there a missing input is a failure.
#![allow(dead_code)]

use std::io::Write;

/// Whether missing inputs fail tests instead of skipping them.
pub fn strict() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && v != "false")
}

/// True when `present`. Otherwise panics under CI; elsewhere prints `SKIPPED <test>: <what>
/// (<remedy>)` and returns false, for the caller to return early. The line is written to the
/// process's stderr directly: libtest captures only the print macros, and cargo would swallow
/// an `eprintln!` of a test that passes. `cargo test 2>&1 | grep -c ^SKIPPED` counts the skips.
pub fn available(present: bool, what: &str, remedy: &str) -> bool {
    if present {
        return true;
    }
    let test = std::thread::current().name().unwrap_or("<unnamed test>").to_owned();
    if strict() {
        panic!("{what} ({remedy}); CI is set, so a missing input fails {test} instead of skipping it");
    }
    // On a line of its own, also when libtest's progress dots or "test … " precede it.
    let _ = std::io::stderr().lock().write_all(format!("\nSKIPPED {test}: {what} ({remedy})\n").as_bytes());
    false
}
