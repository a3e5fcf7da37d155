//! Cleanup on every exit path: extraction directories removed and FMU host processes killed
//! at a normal exit (an `atexit` hook, so `std::process::exit` is covered too), and on SIGINT
//! and SIGTERM once [`install_signal_cleanup`] has run (the CLI does so), unless the signal
//! becomes a study's stop request (`runner_core::stop`), after which the study exits normally. A
//! runner killed outright leaves directories that `extraction::reap_stale` removes at the next
//! start, and hosts that notice their parent is gone and exit.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, Once};

static DIRS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static CHILDREN: Mutex<Vec<u32>> = Mutex::new(Vec::new());
/// Set once a signal has asked the process to stop.
static STOPPING: AtomicBool = AtomicBool::new(false);

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

pub(super) fn remember_dir(dir: &Path) {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        // SAFETY: registers a plain extern "C" function that never unwinds.
        unsafe { libc::atexit(at_exit) };
    });
    lock(&DIRS).push(dir.to_owned());
}

pub(super) fn forget_dir(dir: &Path) {
    lock(&DIRS).retain(|d| d != dir);
}

/// A host process to kill if the runner exits while it runs.
pub fn remember_child(pid: u32) {
    lock(&CHILDREN).push(pid);
}

pub fn forget_child(pid: u32) {
    lock(&CHILDREN).retain(|&p| p != pid);
}

/// Kills the registered host processes and removes every extraction directory of this
/// process. Safe to call more than once.
pub fn cleanup_now() {
    for pid in std::mem::take(&mut *lock(&CHILDREN)) {
        // SAFETY: plain syscall; the pid is a child of this process that has not been reaped
        // (a proxy forgets its child before waiting for it).
        unsafe { libc::kill(pid as libc::pid_t, libc::SIGKILL) };
    }
    for dir in std::mem::take(&mut *lock(&DIRS)) {
        let _ = std::fs::remove_dir_all(dir);
    }
}

/// Called where a host's death is noticed: while a signal stops the process (and kills the
/// hosts), that death is not the FMU's fault, so the caller waits here for the exit instead of
/// reporting a crash and exiting with its own status first.
pub fn wait_if_stopping() {
    while STOPPING.load(Ordering::Acquire) {
        std::thread::park();
    }
}

extern "C" fn at_exit() {
    // a panic must not cross into libc
    let _ = std::panic::catch_unwind(cleanup_now);
}

/// On SIGINT or SIGTERM: the first one while a study runs is its stop request
/// ([`runner_core::stop::request`]); any other cleans up, then exits with 128 + the signal number
/// (130, 143). A thread waits for the signals, so the cleanup runs as ordinary code, not in a
/// handler.
pub fn install_signal_cleanup() -> std::io::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])?;
    std::thread::Builder::new().name("signal-cleanup".into()).spawn(move || {
        for number in signals.forever() {
            let Some(signal) = runner_core::stop::Signal::from_number(number) else { continue };
            if runner_core::stop::request(signal) {
                eprintln!(
                    "runner: {signal} received; stopping the study and writing what it has (a second SIGINT or \
                     SIGTERM stops at once)"
                );
                continue;
            }
            STOPPING.store(true, Ordering::Release);
            eprintln!("runner: {signal} received; removing temporary FMU directories and stopping");
            cleanup_now();
            std::process::exit(signal.exit_code());
        }
    })?;
    Ok(())
}
