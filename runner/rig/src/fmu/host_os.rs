//! The few system calls the isolated FMU host needs that std does not offer.

use std::fs::File;
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd, RawFd};
use std::time::Duration;

/// In the host process: the protocol's two ends, taken from stdin and stdout, which are then
/// pointed at /dev/null and stderr, so an FMU that prints to stdout cannot corrupt a reply.
pub fn take_protocol_stdio() -> std::io::Result<(File, File)> {
    let dup = |fd: RawFd| -> std::io::Result<OwnedFd> {
        // SAFETY: plain syscall; on success the new descriptor is ours alone.
        let new = unsafe { libc::fcntl(fd, libc::F_DUPFD_CLOEXEC, 3) };
        if new < 0 {
            return Err(std::io::Error::last_os_error());
        }
        // SAFETY: `new` is a fresh descriptor owned by nobody else.
        Ok(unsafe { OwnedFd::from_raw_fd(new) })
    };
    let (input, output) = (dup(0)?, dup(1)?);
    let null = File::open("/dev/null")?;
    // SAFETY: plain syscalls on descriptors this process owns.
    let ok = unsafe { libc::dup2(null.as_raw_fd(), 0) >= 0 && libc::dup2(2, 1) >= 0 };
    if !ok {
        return Err(std::io::Error::last_os_error());
    }
    Ok((File::from(input), File::from(output)))
}

/// In the host process: Ctrl-C reaches the whole process group, and so does a scheduler's
/// SIGTERM sent to the group; the runner handles them and ends the host, which must not die
/// first and look like a crash (it still exits once its parent is gone).
pub fn ignore_interrupts() {
    // SAFETY: setting a signal's disposition to ignore is always sound.
    unsafe {
        libc::signal(libc::SIGINT, libc::SIG_IGN);
        libc::signal(libc::SIGTERM, libc::SIG_IGN);
    }
}

/// Waits until `fd` can be read (data or end of file) or `timeout` passes; true if readable.
pub fn wait_readable(fd: &impl AsRawFd, timeout: Duration) -> std::io::Result<bool> {
    let mut pfd = libc::pollfd { fd: fd.as_raw_fd(), events: libc::POLLIN, revents: 0 };
    let ms = timeout.as_millis().min(i32::MAX as u128) as libc::c_int;
    loop {
        // SAFETY: one valid pollfd.
        let n = unsafe { libc::poll(&mut pfd, 1, ms) };
        if n >= 0 {
            return Ok(n > 0);
        }
        let e = std::io::Error::last_os_error();
        if e.kind() != std::io::ErrorKind::Interrupted {
            return Err(e);
        }
    }
}

/// The usual name of a signal number, for messages.
pub fn signal_name(signal: i32) -> String {
    let name = match signal {
        libc::SIGSEGV => "SIGSEGV, segmentation fault",
        libc::SIGBUS => "SIGBUS, bus error: often a truncated or corrupt shared library",
        libc::SIGABRT => "SIGABRT: the FMU called abort() or failed an assertion",
        libc::SIGFPE => "SIGFPE, arithmetic exception",
        libc::SIGILL => "SIGILL, illegal instruction",
        libc::SIGKILL => "SIGKILL",
        libc::SIGTERM => "SIGTERM",
        libc::SIGINT => "SIGINT",
        libc::SIGPIPE => "SIGPIPE",
        libc::SIGTRAP => "SIGTRAP",
        libc::SIGSYS => "SIGSYS, bad system call",
        _ => return format!("signal {signal}"),
    };
    format!("signal {signal} ({name})")
}

/// Ends the process at once, without exit handlers (which could wait on locks an FMU holds).
pub fn exit_now(code: i32) -> ! {
    // SAFETY: _exit is always sound to call.
    unsafe { libc::_exit(code) }
}
