//! The host process: loads the FMU its parent extracted and runs records through it.

use std::fs::File;
use std::time::Duration;

use super::protocol::{self, Open, Reply, Request};
use crate::error::Error;
use crate::fmu::{Fmu, FmuFile, LogVerbosity, host_os, inflight, set_log_verbosity};
use crate::simulate::local::LocalSimulator;

/// Exit status of a host that could not talk to its parent (EX_SOFTWARE).
const BROKEN: i32 = 70;

/// Serves one parent until it closes the pipe; returns the process exit status.
pub fn serve() -> i32 {
    host_os::ignore_interrupts();
    let (mut input, mut output) = match host_os::take_protocol_stdio() {
        Ok(ends) => ends,
        Err(e) => {
            eprintln!("runner fmu-host: cannot set up the pipes: {e}");
            return BROKEN;
        }
    };
    exit_when_orphaned();
    let open = match protocol::receive_request(&mut input) {
        Ok(Some(Request::Open(open))) => open,
        Ok(None) => return 0,
        Ok(Some(_)) => {
            eprintln!("runner fmu-host: the first request must open an FMU");
            return BROKEN;
        }
        Err(e) => {
            eprintln!("runner fmu-host: {e} (this subcommand is started by the runner, not by hand)");
            return BROKEN;
        }
    };
    let mut simulator = match start(&open) {
        Ok(s) => s,
        Err(e) => return reply(&mut output, &Reply::Failed(e)).map_or(BROKEN, |()| 0),
    };
    if reply(&mut output, &Reply::Ready).is_err() {
        return BROKEN;
    }
    loop {
        match protocol::receive_request(&mut input) {
            Ok(None) => return 0,
            Ok(Some(Request::Run { lead_in, drive, wrap_slope })) => {
                let answer = match simulator.run(&drive, &wrap_slope, lead_in) {
                    Ok(responses) => Reply::Responses(responses),
                    Err(e) => Reply::Failed(e),
                };
                if reply(&mut output, &answer).is_err() {
                    return BROKEN;
                }
            }
            Ok(Some(Request::Open(_))) => {
                eprintln!("runner fmu-host: an FMU is open already");
                return BROKEN;
            }
            Err(e) => {
                eprintln!("runner fmu-host: {e}");
                return BROKEN;
            }
        }
    }
}

fn reply(output: &mut File, reply: &Reply) -> std::io::Result<()> {
    protocol::send_reply(output, reply)
}

fn start(open: &Open) -> Result<LocalSimulator, Error> {
    let mine = env!("CARGO_PKG_VERSION");
    if open.runner_version != mine {
        return Err(Error::Import {
            path: open.archive.clone(),
            message: format!(
                "the FMU host program is runner {mine} but the runner that started it is {}; point {} at the matching binary",
                open.runner_version,
                super::HOST_ENV
            ),
        });
    }
    set_log_verbosity(match open.verbosity {
        0 => LogVerbosity::Quiet,
        1 => LogVerbosity::Warnings,
        2 => LogVerbosity::All,
        _ => LogVerbosity::Debug,
    });
    inflight::attach(&open.status_path).map_err(|e| Error::Import {
        path: open.archive.clone(),
        message: format!("the FMU host cannot map its status file {}: {e}", open.status_path.display()),
    })?;
    let fmu = Fmu::load(FmuFile::extracted(&open.archive, &open.root)?)?;
    LocalSimulator::new(fmu, open.plan.clone())
}

/// A host whose runner died (killed outright, so it could not end the host) exits, even when
/// its FMU hangs in a call.
fn exit_when_orphaned() {
    let parent = std::os::unix::process::parent_id();
    let spawned = std::thread::Builder::new().name("orphan-watch".into()).spawn(move || {
        loop {
            std::thread::sleep(Duration::from_millis(200));
            if std::os::unix::process::parent_id() != parent {
                host_os::exit_now(BROKEN);
            }
        }
    });
    if let Err(e) = spawned {
        eprintln!("runner fmu-host: cannot watch the parent process: {e}");
    }
}
