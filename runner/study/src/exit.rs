//! The process exit codes: errors by kind, and for `iterate` the iteration's outcome, so a
//! shell script or a rig's controller can tell a converged drive from a diverged study without
//! reading the printout (README, "Exit codes").

use crate::error::{Error, RigFailure};
use runner_core::iterate::StopReason;

/// Success; for `iterate`, the error fell below the tolerance.
pub const SUCCESS: i32 = 0;
/// Bad input: rig file, drive or target file, FMU archive, an argument's value, a resume that
/// does not match the study's manifest.
pub const BAD_INPUT: i32 = 1;
/// Usage: an unknown option, a missing or unparsable argument (clap's own code).
pub const USAGE: i32 = 2;
/// The FMU failed: an FMI call failed or an output was not finite (`iterate`: during a run).
pub const FMU_FAILED: i32 = 3;
/// A numerical failure (`iterate`: a non-finite response or drive update).
pub const NUMERICAL: i32 = 4;
/// `iterate`: every run was used without reaching the tolerance.
pub const RUNS_USED_UP: i32 = 5;
/// `iterate`: stopped by the divergence guard (the error grew `--divergence-runs` runs in a row).
pub const DIVERGED: i32 = 6;
/// `iterate`: the rig refused a drive (its limits cannot be met).
pub const DRIVE_REFUSED: i32 = 7;
/// The FMU crashed its host process (a signal, an abort or an exit inside an FMI call).
pub const FMU_CRASHED: i32 = 8;
/// An FMI call outlasted the watchdog.
pub const FMU_HUNG: i32 = 9;

/// The exit code for an error.
pub fn exit_code(error: &Error) -> i32 {
    match error {
        Error::Rig(RigFailure::Fmu { .. }) => FMU_FAILED,
        Error::Numeric(_) => NUMERICAL,
        Error::Rig(RigFailure::FmuCrashed { .. }) => FMU_CRASHED,
        Error::Rig(RigFailure::FmuHung { .. }) => FMU_HUNG,
        Error::Interrupted(signal) => signal.exit_code(),
        Error::Rig(_)
        | Error::Config { .. }
        | Error::FileFormat { .. }
        | Error::InvalidArgument(_)
        | Error::Io { .. } => BAD_INPUT,
        // a system other than the rig failed: as the FMU would have
        Error::System(_) => FMU_FAILED,
    }
}

/// The exit code for how an iteration ended; an interrupted one ends as the signal's
/// (130, 143), never as success or divergence.
pub fn outcome_code(stop: &StopReason) -> i32 {
    match stop {
        StopReason::Interrupted { signal, .. } => signal.exit_code(),
        StopReason::Converged => SUCCESS,
        StopReason::MaxRuns => RUNS_USED_UP,
        StopReason::Diverged { .. } => DIVERGED,
        StopReason::DriveRefused(_) => DRIVE_REFUSED,
        StopReason::FmuFailed(_) => FMU_FAILED,
        StopReason::Failed(_) => NUMERICAL,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runner_core::stop::Signal;

    #[test]
    fn every_outcome_has_its_own_code_apart_from_the_input_and_usage_codes() {
        let stops = [
            StopReason::Converged,
            StopReason::MaxRuns,
            StopReason::Diverged { growing_runs: 3 },
            StopReason::DriveRefused(String::new()),
            StopReason::FmuFailed(String::new()),
            StopReason::Failed(String::new()),
            StopReason::Interrupted { signal: Signal::Interrupt, run: 2 },
            StopReason::Interrupted { signal: Signal::Terminate, run: 2 },
        ];
        let mut codes: Vec<i32> = stops.iter().map(outcome_code).collect();
        codes.extend([BAD_INPUT, USAGE, FMU_CRASHED, FMU_HUNG]);
        let mut unique = codes.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), codes.len(), "{codes:?}");
        assert_eq!(outcome_code(&StopReason::Converged), 0);
        assert_eq!(exit_code(&Error::Interrupted(Signal::Terminate)), 143);
    }
}
