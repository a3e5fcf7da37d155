//! The runner's side of an isolated host: starts it, sends records, watches every FMI call,
//! and turns the host's death into an error naming the FMU, the call, the time and the signal.
//! A stop request (`runner_core::stop`) ends the host in the middle of its record: the run is abandoned.

use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use super::protocol::{self, Open, Reply};
use crate::error::{Error, Result};
use crate::fmu::inflight::{Call, SharedStatus, Snapshot};
use crate::fmu::{FmuFile, cleanup, host_os, log_verbosity};
use crate::simulate::local::RunPlan;

/// A live host process.
struct Host {
    child: Child,
    /// `None` once closed, which asks the host to exit.
    to_host: Option<ChildStdin>,
    from_host: ChildStdout,
    status: SharedStatus,
    status_path: PathBuf,
}

impl Host {
    fn pid(&self) -> u32 {
        self.child.id()
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        drop(self.to_host.take());
        // the host frees its instance and exits; one that does not within a second is killed
        let deadline = Instant::now() + Duration::from_secs(1);
        while Instant::now() < deadline {
            if matches!(self.child.try_wait(), Ok(Some(_))) {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        cleanup::forget_child(self.pid());
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_file(&self.status_path);
    }
}

/// An FMU running in its own process. After a crash or a hang the next run starts a new host.
pub struct HostProxy {
    program: PathBuf,
    file: FmuFile,
    plan: RunPlan,
    watchdog: Duration,
    host: Option<Host>,
}

impl HostProxy {
    /// Starts the host, which loads and instantiates the FMU; its errors are returned as they
    /// would be in-process.
    pub fn spawn(program: &Path, file: FmuFile, plan: RunPlan, watchdog_s: f64) -> Result<HostProxy> {
        let mut proxy = HostProxy {
            program: program.to_owned(),
            file,
            plan,
            watchdog: Duration::from_secs_f64(watchdog_s),
            host: None,
        };
        proxy.start()?;
        Ok(proxy)
    }

    fn start(&mut self) -> Result<()> {
        static COUNT: AtomicU64 = AtomicU64::new(0);
        let import = |message: String| Error::Import { path: self.file.path().to_owned(), message };
        let dir = self.file.private_dir().map_or_else(std::env::temp_dir, Path::to_owned);
        let status_path =
            dir.join(format!("host-{}-{}.status", std::process::id(), COUNT.fetch_add(1, Ordering::Relaxed)));
        let status = SharedStatus::create(&status_path)
            .map_err(|e| import(format!("cannot create the host status file {}: {e}", status_path.display())))?;
        let mut child = Command::new(&self.program)
            .arg(super::HOST_SUBCOMMAND)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| {
                let _ = std::fs::remove_file(&status_path);
                import(format!(
                    "cannot start the FMU host program {}: {e} (set {} to a runner binary, or use isolation: in-process)",
                    self.program.display(),
                    super::HOST_ENV
                ))
            })?;
        cleanup::remember_child(child.id());
        let (to_host, from_host) = (child.stdin.take(), child.stdout.take().expect("stdout is piped"));
        self.host = Some(Host { child, to_host, from_host, status, status_path: status_path.clone() });
        let open = Open {
            version: protocol::VERSION,
            runner_version: env!("CARGO_PKG_VERSION").to_owned(),
            status_path,
            archive: self.file.path().to_owned(),
            root: self.file.root().to_owned(),
            verbosity: log_verbosity() as u8,
            plan: self.plan.clone(),
        };
        let sent = protocol::send_open(self.host_stdin(), &open);
        match self.exchange(sent)? {
            Reply::Ready => Ok(()),
            Reply::Failed(e) => {
                self.host = None;
                Err(e)
            }
            Reply::Responses(_) => Err(self.broken("answered the open request with responses")),
        }
    }

    fn host_stdin(&mut self) -> &mut ChildStdin {
        self.host.as_mut().and_then(|h| h.to_host.as_mut()).expect("a started host has its stdin")
    }

    /// Runs one limited record in the host (see `LocalSimulator::run`).
    pub fn run(&mut self, drive: &[Vec<f64>], wrap_slope: &[f64], lead_in: usize) -> Result<Vec<Vec<f64>>> {
        if self.host.is_none() {
            self.start()?;
        }
        let sent = protocol::send_run(self.host_stdin(), lead_in, drive, wrap_slope);
        match self.exchange(sent)? {
            Reply::Responses(r)
                if r.len() == self.plan.response_vrs.len() && r.iter().all(|c| c.len() == drive[0].len()) =>
            {
                Ok(r)
            }
            Reply::Failed(e) => Err(e),
            _ => Err(self.broken("sent a reply that does not fit the request")),
        }
    }

    /// Waits for the reply to a request just sent, under the watchdog.
    fn exchange(&mut self, sent: std::io::Result<()>) -> Result<Reply> {
        // a failed send means the host is gone: what it died of is read below
        let host = self.host.as_mut().expect("a request was sent to a started host");
        let tick = (self.watchdog / 20).clamp(Duration::from_millis(5), Duration::from_millis(100));
        let mut last = host.status.read();
        let mut since = Instant::now();
        if sent.is_ok() {
            loop {
                match host_os::wait_readable(&host.from_host, tick) {
                    Ok(true) => break,
                    Ok(false) => {}
                    Err(e) => return Err(self.broken(&format!("cannot wait for the host: {e}"))),
                }
                if let Some(signal) = runner_core::stop::requested() {
                    return Err(self.abandoned(signal));
                }
                let now = host.status.read();
                if now.seq != last.seq {
                    (last, since) = (now, Instant::now());
                } else if since.elapsed() >= self.watchdog {
                    return Err(self.hung(now));
                }
            }
            match protocol::receive_reply(&mut host.from_host) {
                Ok(Some(reply)) => return Ok(reply),
                Ok(None) => {}
                Err(e) if e.kind() == std::io::ErrorKind::InvalidData => {
                    return Err(self.broken(&e.to_string()));
                }
                Err(_) => {}
            }
        }
        Err(self.died())
    }

    /// The host closed its end: wait for it and say what ended it.
    fn died(&mut self) -> Error {
        cleanup::wait_if_stopping();
        let mut host = self.host.take().expect("a host was running");
        let snapshot = host.status.read();
        let status = wait_briefly(&mut host.child);
        let how = match status {
            Some(s) => describe(s),
            None => "closed its pipe and did not exit; it was killed".to_owned(),
        };
        self.error_at(snapshot, |fmu, function, time| Error::FmuCrashed { fmu, function, time, how })
    }

    /// Kills the host amid its record; the next run starts a new one.
    fn abandoned(&mut self, signal: runner_core::stop::Signal) -> Error {
        if let Some(mut host) = self.host.take() {
            let _ = host.child.kill();
        }
        Error::Interrupted(signal)
    }

    fn hung(&mut self, snapshot: Snapshot) -> Error {
        let mut host = self.host.take().expect("a host was running");
        let _ = host.child.kill();
        drop(host);
        let seconds = self.watchdog.as_secs_f64();
        self.error_at(snapshot, |fmu, function, time| Error::FmuHung { fmu, function, time, seconds })
    }

    /// A host that breaks the protocol is ended like a crashed one.
    fn broken(&mut self, what: &str) -> Error {
        cleanup::wait_if_stopping();
        let snapshot = self.host.as_ref().map(|h| h.status.read());
        self.host = None;
        let how = format!("broke the protocol ({what}) and was killed");
        let snapshot = snapshot.unwrap_or(Snapshot { seq: 0, call: Call::Idle, time: 0.0 });
        self.error_at(snapshot, |fmu, function, time| Error::FmuCrashed { fmu, function, time, how })
    }

    fn error_at(&self, s: Snapshot, make: impl FnOnce(String, String, f64) -> Error) -> Error {
        make(self.file.name(), s.call.name_for(self.file.description().is_fmi3()).to_owned(), s.time)
    }
}

fn wait_briefly(child: &mut Child) -> Option<ExitStatus> {
    let deadline = Instant::now() + Duration::from_secs(2);
    loop {
        if let Ok(Some(status)) = child.try_wait() {
            return Some(status);
        }
        if Instant::now() >= deadline {
            return None;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
}

fn describe(status: ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (status.signal(), status.code()) {
        (Some(signal), _) => format!("was killed by {}", host_os::signal_name(signal)),
        (None, Some(code)) => format!("exited with status {code} (the FMU ended the process)"),
        (None, None) => format!("ended ({status})"),
    }
}
