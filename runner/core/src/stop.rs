//! The process-wide stop request: how SIGINT and SIGTERM end a study with its results instead
//! of killing it.
//!
//! A study marks itself [`stoppable`] while it runs. The first signal inside such a section only
//! sets the request (`fmu::cleanup`'s signal thread asks [`request`]); the study loop checks it
//! between runs, and the simulation loop within a run, so a run in flight is abandoned rather
//! than finished: a long record can take minutes, and an abandoned run was never recorded, so
//! `--resume` simply makes it again. Measurements (FRF, identification) are abandoned the same
//! way. The study then writes what it has and exits with 128 + the signal (130, 143). A second
//! signal, or one outside a stoppable section, is not a request: the process cleans up and
//! exits at once, as any program would.

use std::fmt;
use std::sync::atomic::{AtomicI32, AtomicUsize, Ordering};

use crate::error::{Error, Result};

/// The signals that ask the runner to stop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// SIGINT: Ctrl-C.
    Interrupt,
    /// SIGTERM: a scheduler or `kill`.
    Terminate,
}

impl Signal {
    pub fn from_number(number: i32) -> Option<Signal> {
        match number {
            libc::SIGINT => Some(Signal::Interrupt),
            libc::SIGTERM => Some(Signal::Terminate),
            _ => None,
        }
    }

    pub fn number(self) -> i32 {
        match self {
            Signal::Interrupt => libc::SIGINT,
            Signal::Terminate => libc::SIGTERM,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Signal::Interrupt => "SIGINT",
            Signal::Terminate => "SIGTERM",
        }
    }

    /// The shell's convention for a process ended by a signal: 130 for SIGINT, 143 for SIGTERM.
    pub fn exit_code(self) -> i32 {
        128 + self.number()
    }
}

impl fmt::Display for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The request and the stoppable sections running; one process-wide instance, [`STATE`], and
/// private ones in the tests (the process-wide one would stop every other test).
struct StopState {
    /// 0 until a stop is requested, then the signal's number, for good.
    requested: AtomicI32,
    /// Stoppable sections alive (they may nest: a script's study).
    sections: AtomicUsize,
}

impl StopState {
    const fn new() -> StopState {
        StopState { requested: AtomicI32::new(0), sections: AtomicUsize::new(0) }
    }

    fn requested(&self) -> Option<Signal> {
        Signal::from_number(self.requested.load(Ordering::Acquire))
    }

    /// Takes `signal` as the stop request: only inside a stoppable section, and only the first.
    fn request(&self, signal: Signal) -> bool {
        self.sections.load(Ordering::Acquire) > 0
            && self.requested.compare_exchange(0, signal.number(), Ordering::AcqRel, Ordering::Acquire).is_ok()
    }

    fn enter(&self) {
        self.sections.fetch_add(1, Ordering::AcqRel);
    }

    fn leave(&self) {
        self.sections.fetch_sub(1, Ordering::AcqRel);
    }
}

static STATE: StopState = StopState::new();

/// The signal that asked the process to stop, once one has.
pub fn requested() -> Option<Signal> {
    STATE.requested()
}

/// `Err(Error::Interrupted)` once a stop is requested: for loops that can give up their work.
pub fn check() -> Result<()> {
    match requested() {
        Some(signal) => Err(Error::Interrupted(signal)),
        None => Ok(()),
    }
}

/// For the signal thread: whether `signal` became the stop request. When it did not (no
/// stoppable section runs, or a stop was already requested), the caller exits at once.
pub fn request(signal: Signal) -> bool {
    STATE.request(signal)
}

/// A stoppable section, from [`stoppable`] until dropped.
#[must_use = "the section ends when the guard is dropped"]
pub struct Stoppable(());

/// Marks the caller's work as stoppable (see the module documentation) until the guard drops.
pub fn stoppable() -> Stoppable {
    STATE.enter();
    Stoppable(())
}

impl Drop for Stoppable {
    fn drop(&mut self) {
        STATE.leave();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_first_signal_inside_a_section_is_a_request_and_it_stays() {
        let state = StopState::new();
        assert!(!state.request(Signal::Interrupt), "outside a section a signal exits at once");
        assert_eq!(state.requested(), None);
        state.enter();
        state.enter();
        state.leave();
        assert!(state.request(Signal::Terminate));
        assert_eq!(state.requested(), Some(Signal::Terminate));
        assert!(!state.request(Signal::Interrupt), "a second signal exits at once");
        assert_eq!(state.requested(), Some(Signal::Terminate), "the first signal is kept");
        state.leave();
        assert_eq!(state.requested(), Some(Signal::Terminate), "the request outlives its section");
    }

    #[test]
    fn signals_map_to_the_shells_exit_codes_and_back() {
        assert_eq!((Signal::Interrupt.exit_code(), Signal::Terminate.exit_code()), (130, 143));
        for s in [Signal::Interrupt, Signal::Terminate] {
            assert_eq!(Signal::from_number(s.number()), Some(s));
        }
        assert_eq!(Signal::from_number(libc::SIGKILL), None);
        assert_eq!(Signal::Interrupt.to_string(), "SIGINT");
    }
}
