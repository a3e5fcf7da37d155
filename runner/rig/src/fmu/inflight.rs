//! Which FMI function is running, and since which simulation time: written before every call
//! into the FMU, read by the parent of an isolated host after the host died or hung.
//!
//! In the host process the record lives in a file mapped by both processes, so it survives
//! the host's death however it dies (a signal handler in a corrupted process could not be
//! trusted to report). Writing it costs a few plain stores per call; in the runner's own
//! process, where no parent could read it, nothing is written.

use std::fs::OpenOptions;
use std::path::Path;
use std::sync::atomic::{AtomicPtr, AtomicU32, AtomicU64, Ordering};

/// The FMI calls (and the library load) the runner makes, by code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum Call {
    Idle = 0,
    Load,
    Instantiate,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Reset,
    Terminate,
    FreeInstance,
    SetReal,
    GetReal,
    SetInteger,
    SetBoolean,
    SetRealInputDerivatives,
    DoStep,
}

const CALLS: [Call; 15] = [
    Call::Idle,
    Call::Load,
    Call::Instantiate,
    Call::SetupExperiment,
    Call::EnterInitializationMode,
    Call::ExitInitializationMode,
    Call::Reset,
    Call::Terminate,
    Call::FreeInstance,
    Call::SetReal,
    Call::GetReal,
    Call::SetInteger,
    Call::SetBoolean,
    Call::SetRealInputDerivatives,
    Call::DoStep,
];

impl Call {
    /// The name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            Call::Idle => "no FMI call (between calls)",
            Call::Load => "loading the library (dlopen and symbol binding)",
            Call::Instantiate => "fmi2Instantiate",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Reset => "fmi2Reset",
            Call::Terminate => "fmi2Terminate",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetReal => "fmi2SetReal",
            Call::GetReal => "fmi2GetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::DoStep => "fmi2DoStep",
        }
    }

    /// The name in the terms of the FMU's FMI version: an FMI 3.0 FMU has other functions (its
    /// first-order hold is an fmi3SetFloat64 of the slope inputs; it has no setup call).
    pub fn name_for(self, fmi3: bool) -> &'static str {
        if !fmi3 {
            return self.name();
        }
        match self {
            Call::Instantiate => "fmi3InstantiateCoSimulation",
            Call::SetupExperiment | Call::EnterInitializationMode => "fmi3EnterInitializationMode",
            Call::ExitInitializationMode => "fmi3ExitInitializationMode",
            Call::Reset => "fmi3Reset",
            Call::Terminate => "fmi3Terminate",
            Call::FreeInstance => "fmi3FreeInstance",
            Call::SetReal | Call::SetRealInputDerivatives => "fmi3SetFloat64",
            Call::GetReal => "fmi3GetFloat64",
            Call::SetInteger => "fmi3SetInt32",
            Call::SetBoolean => "fmi3SetBoolean",
            Call::DoStep => "fmi3DoStep",
            Call::Idle | Call::Load => self.name(),
        }
    }

    fn from_code(code: u32) -> Option<Call> {
        CALLS.get(code as usize).copied()
    }
}

/// The shared record. `seq` changes at every call, so a reader can tell one long call from
/// many short ones.
#[repr(C)]
pub struct Status {
    magic: AtomicU64,
    seq: AtomicU64,
    call: AtomicU32,
    _pad: u32,
    time_bits: AtomicU64,
}

const MAGIC: u64 = 0x7275_6e6e_6572_6831; // "runnerh1"
const PAGE: usize = 4096;

static CURRENT: AtomicPtr<Status> = AtomicPtr::new(std::ptr::null_mut());

/// The attached record, if any: in the runner's own process (`isolation: in-process`) nobody
/// could read one, so no call is recorded there.
#[inline]
fn current() -> Option<&'static Status> {
    let p = CURRENT.load(Ordering::Relaxed);
    // SAFETY: a non-null pointer is a page mapped by `attach` and never unmapped.
    (!p.is_null()).then(|| unsafe { &*p })
}

/// Where this process records its calls, fixed when an instance is made (a host attaches its
/// record before it loads the FMU): per call, the guard then needs no look at the global.
#[derive(Clone, Copy)]
pub struct Recorder(Option<&'static Status>);

impl Recorder {
    pub fn current() -> Recorder {
        Recorder(current())
    }

    /// Marks `call` as running at simulation time `time`, until the guard drops.
    #[inline(always)]
    pub fn busy(self, call: Call, time: f64) -> Busy {
        if let Some(s) = self.0 {
            s.time_bits.store(time.to_bits(), Ordering::Relaxed);
            s.call.store(call as u32, Ordering::Relaxed);
            // single writer: a plain increment, published with the fields above
            s.seq.store(s.seq.load(Ordering::Relaxed).wrapping_add(1), Ordering::Release);
        }
        Busy(self.0)
    }
}

/// Marks `call` as running at simulation time `time`, until the guard drops.
#[inline]
pub fn busy(call: Call, time: f64) -> Busy {
    Recorder::current().busy(call, time)
}

#[must_use]
pub struct Busy(Option<&'static Status>);

impl Drop for Busy {
    #[inline(always)]
    fn drop(&mut self) {
        if let Some(s) = self.0 {
            s.call.store(Call::Idle as u32, Ordering::Relaxed);
            s.seq.store(s.seq.load(Ordering::Relaxed).wrapping_add(1), Ordering::Release);
        }
    }
}

/// What a reader sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapshot {
    pub seq: u64,
    pub call: Call,
    pub time: f64,
}

/// The parent's view of a host's status file.
pub struct SharedStatus {
    ptr: *mut Status,
}

// SAFETY: the mapping is only read through atomics.
unsafe impl Send for SharedStatus {}

impl SharedStatus {
    /// Creates (or truncates) the file `path` and maps it.
    pub fn create(path: &Path) -> std::io::Result<SharedStatus> {
        let file = OpenOptions::new().read(true).write(true).create(true).truncate(true).open(path)?;
        file.set_len(PAGE as u64)?;
        let ptr = map(&file)?;
        // SAFETY: fresh zeroed mapping of PAGE bytes; Status is plain atomics.
        unsafe { (*ptr).magic.store(MAGIC, Ordering::Release) };
        Ok(SharedStatus { ptr })
    }

    pub fn read(&self) -> Snapshot {
        // SAFETY: mapped for the lifetime of self.
        let s = unsafe { &*self.ptr };
        let seq = s.seq.load(Ordering::Acquire);
        let call = Call::from_code(s.call.load(Ordering::Relaxed)).unwrap_or(Call::Idle);
        Snapshot { seq, call, time: f64::from_bits(s.time_bits.load(Ordering::Relaxed)) }
    }
}

impl Drop for SharedStatus {
    fn drop(&mut self) {
        // SAFETY: the mapping came from `map` with PAGE bytes and is unmapped once.
        unsafe { libc::munmap(self.ptr.cast(), PAGE) };
    }
}

/// In the host process: from now on every call is recorded in the file `path` (made by the
/// parent). The mapping stays for the life of the process.
pub fn attach(path: &Path) -> std::io::Result<()> {
    let file = OpenOptions::new().read(true).write(true).open(path)?;
    let ptr = map(&file)?;
    // SAFETY: mapped PAGE bytes, which hold a Status.
    if unsafe { (*ptr).magic.load(Ordering::Acquire) } != MAGIC {
        return Err(std::io::Error::other(format!("{} is not an FMU host status file", path.display())));
    }
    CURRENT.store(ptr, Ordering::Release);
    Ok(())
}

fn map(file: &std::fs::File) -> std::io::Result<*mut Status> {
    use std::os::fd::AsRawFd;
    // SAFETY: a shared read-write mapping of a file at least PAGE bytes long.
    let p = unsafe {
        libc::mmap(
            std::ptr::null_mut(),
            PAGE,
            libc::PROT_READ | libc::PROT_WRITE,
            libc::MAP_SHARED,
            file.as_raw_fd(),
            0,
        )
    };
    if p == libc::MAP_FAILED {
        return Err(std::io::Error::last_os_error());
    }
    Ok(p.cast())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_and_names_are_distinct() {
        for (i, c) in CALLS.iter().enumerate() {
            assert_eq!(*c as u32, i as u32);
            assert_eq!(Call::from_code(i as u32), Some(*c));
        }
        let mut names: Vec<_> = CALLS.iter().map(|c| c.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), CALLS.len());
        // FMI 3.0 names every FMI call by its fmi3 function
        for c in &CALLS[2..] {
            assert!(c.name_for(true).starts_with("fmi3"), "{c:?}");
            assert_eq!(c.name_for(false), c.name());
        }
        assert_eq!(Call::DoStep.name_for(true), "fmi3DoStep");
    }

    #[test]
    fn a_shared_file_shows_the_call_in_flight() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("status");
        let shared = SharedStatus::create(&path).unwrap();
        // a second mapping of the same file stands in for the host process
        let file = OpenOptions::new().read(true).write(true).open(&path).unwrap();
        let other = map(&file).unwrap();
        // SAFETY: mapped above.
        let s = unsafe { &*other };
        s.time_bits.store(1.5f64.to_bits(), Ordering::Relaxed);
        s.call.store(Call::DoStep as u32, Ordering::Relaxed);
        s.seq.store(7, Ordering::Release);
        assert_eq!(shared.read(), Snapshot { seq: 7, call: Call::DoStep, time: 1.5 });
        // SAFETY: unmapped once.
        unsafe { libc::munmap(other.cast(), PAGE) };
    }
}
