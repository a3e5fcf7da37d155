//! The isolated host's wire format: length-prefixed frames, little-endian numbers. One
//! request per record (the whole drive in, all responses out), so a run costs two frames
//! whatever its length.

use std::io::{Read, Write};
use std::path::PathBuf;

use crate::error::Error;
use crate::rig::Start;
use crate::simulate::local::RunPlan;

/// Bumped whenever a frame changes; parent and host must agree.
pub const VERSION: u32 = 2;
/// No frame is larger (a record of 2^27 doubles): a corrupt length cannot exhaust memory.
const MAX_FRAME: usize = 1 << 30;

const OPEN: u8 = 1;
const RUN: u8 = 2;
const READY: u8 = 11;
const RESPONSES: u8 = 12;
const FAILED: u8 = 13;

/// What the parent sends first: where things are, and the plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Open {
    pub version: u32,
    pub runner_version: String,
    /// The status file the host records its calls in (see `fmu::inflight`).
    pub status_path: PathBuf,
    /// The archive (for messages) and where the parent extracted it.
    pub archive: PathBuf,
    pub root: PathBuf,
    pub verbosity: u8,
    pub plan: RunPlan,
}

#[derive(Debug)]
pub enum Request {
    Open(Box<Open>),
    /// `lead_in` in samples (`LocalSimulator::run`).
    Run {
        lead_in: usize,
        drive: Vec<Vec<f64>>,
        wrap_slope: Vec<f64>,
    },
}

#[derive(Debug)]
pub enum Reply {
    Ready,
    Responses(Vec<Vec<f64>>),
    Failed(Error),
}

/// A frame being built; `finish` writes the length in front.
struct Frame(Vec<u8>);

impl Frame {
    fn new(tag: u8) -> Frame {
        Frame(vec![0, 0, 0, 0, tag])
    }
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn len(&mut self, v: usize) {
        self.u32(u32::try_from(v).expect("lengths are checked against MAX_FRAME"));
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.len(s.len());
        self.0.extend_from_slice(s.as_bytes());
    }
    fn path(&mut self, p: &std::path::Path) {
        use std::os::unix::ffi::OsStrExt;
        self.len(p.as_os_str().len());
        self.0.extend_from_slice(p.as_os_str().as_bytes());
    }
    fn f64s(&mut self, v: &[f64]) {
        self.len(v.len());
        self.0.reserve(8 * v.len());
        for x in v {
            self.f64(*x);
        }
    }
    fn u32s(&mut self, v: &[u32]) {
        self.len(v.len());
        for x in v {
            self.u32(*x);
        }
    }
    fn records(&mut self, r: &[Vec<f64>]) {
        self.len(r.len());
        for c in r {
            self.f64s(c);
        }
    }
    fn send(mut self, w: &mut impl Write) -> std::io::Result<()> {
        let n = self.0.len() - 4;
        if n > MAX_FRAME {
            return Err(std::io::Error::other(format!("a {n}-byte frame is larger than the {MAX_FRAME} allowed")));
        }
        self.0[..4].copy_from_slice(&(n as u32).to_le_bytes());
        w.write_all(&self.0)?;
        w.flush()
    }
}

/// Reads a received frame, every read bounds-checked.
struct Fields<'a>(&'a [u8]);

impl Fields<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        if self.0.len() < n {
            return Err(format!("frame ends {} bytes early", n - self.0.len()));
        }
        let (a, b) = self.0.split_at(n);
        self.0 = b;
        Ok(a)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }
    fn len(&mut self) -> Result<usize, String> {
        Ok(self.u32()? as usize)
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
    fn str(&mut self) -> Result<String, String> {
        let n = self.len()?;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|_| "a string is not UTF-8".to_owned())
    }
    fn path(&mut self) -> Result<PathBuf, String> {
        use std::os::unix::ffi::OsStrExt;
        let n = self.len()?;
        Ok(PathBuf::from(std::ffi::OsStr::from_bytes(self.take(n)?)))
    }
    fn f64s(&mut self) -> Result<Vec<f64>, String> {
        let n = self.len()?;
        let bytes = self.take(n.checked_mul(8).ok_or("length overflows")?)?;
        Ok(bytes.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes"))).collect())
    }
    fn u32s(&mut self) -> Result<Vec<u32>, String> {
        let n = self.len()?;
        let bytes = self.take(n.checked_mul(4).ok_or("length overflows")?)?;
        Ok(bytes.chunks_exact(4).map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes"))).collect())
    }
    fn records(&mut self) -> Result<Vec<Vec<f64>>, String> {
        let n = self.len()?;
        (0..n).map(|_| self.f64s()).collect()
    }
    fn end(&self) -> Result<(), String> {
        if self.0.is_empty() { Ok(()) } else { Err(format!("{} bytes after the end of the frame", self.0.len())) }
    }
}

/// Reads one frame; `Ok(None)` at a clean end of stream before a frame starts.
fn receive(r: &mut impl Read) -> std::io::Result<Option<Vec<u8>>> {
    let mut len = [0u8; 4];
    match r.read_exact(&mut len) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return Ok(None),
        Err(e) => return Err(e),
    }
    let n = u32::from_le_bytes(len) as usize;
    if n == 0 || n > MAX_FRAME {
        return Err(std::io::Error::other(format!("frame length {n} is out of range")));
    }
    let mut frame = vec![0u8; n];
    r.read_exact(&mut frame)?;
    Ok(Some(frame))
}

fn bad(e: String) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidData, format!("malformed frame: {e}"))
}

pub fn send_open(w: &mut impl Write, open: &Open) -> std::io::Result<()> {
    let mut f = Frame::new(OPEN);
    f.u32(open.version);
    f.str(&open.runner_version);
    f.path(&open.status_path);
    f.path(&open.archive);
    f.path(&open.root);
    f.u8(open.verbosity);
    let p = &open.plan;
    f.f64(p.sample_rate);
    f.u8(p.first_order as u8);
    f.u8(p.zero_slope as u8);
    f.u32s(&p.drive_vrs);
    f.u32s(&p.slope_vrs);
    f.u32s(&p.response_vrs);
    f.len(p.responses.len());
    for (name, variable) in &p.responses {
        f.str(name);
        f.str(variable);
    }
    f.len(p.starts.len());
    for s in &p.starts {
        match *s {
            Start::Real(vr, v) => {
                f.u8(0);
                f.u32(vr);
                f.f64(v);
            }
            Start::Integer(vr, v) => {
                f.u8(1);
                f.u32(vr);
                f.u32(v as u32);
            }
            Start::Boolean(vr, v) => {
                f.u8(2);
                f.u32(vr);
                f.u8(v as u8);
            }
        }
    }
    f.str(&p.instance_name);
    f.u8(p.echo_log as u8);
    f.send(w)
}

pub fn send_run(w: &mut impl Write, lead_in: usize, drive: &[Vec<f64>], wrap_slope: &[f64]) -> std::io::Result<()> {
    let mut f = Frame::new(RUN);
    f.len(lead_in);
    f.records(drive);
    f.f64s(wrap_slope);
    f.send(w)
}

/// The next request; `Ok(None)` when the parent closed the pipe.
pub fn receive_request(r: &mut impl Read) -> std::io::Result<Option<Request>> {
    let Some(frame) = receive(r)? else { return Ok(None) };
    let mut f = Fields(&frame[1..]);
    let request = match frame[0] {
        OPEN => Request::Open(Box::new(read_open(&mut f).map_err(bad)?)),
        RUN => {
            let lead_in = f.len().map_err(bad)?;
            let drive = f.records().map_err(bad)?;
            let wrap_slope = f.f64s().map_err(bad)?;
            Request::Run { lead_in, drive, wrap_slope }
        }
        tag => return Err(bad(format!("unknown request {tag}"))),
    };
    f.end().map_err(bad)?;
    Ok(Some(request))
}

fn read_open(f: &mut Fields) -> Result<Open, String> {
    let version = f.u32()?;
    if version != VERSION {
        return Err(format!("protocol version {version}, this host speaks {VERSION}"));
    }
    let runner_version = f.str()?;
    let (status_path, archive, root) = (f.path()?, f.path()?, f.path()?);
    let verbosity = f.u8()?;
    let sample_rate = f.f64()?;
    let (first_order, zero_slope) = (f.u8()? != 0, f.u8()? != 0);
    let (drive_vrs, slope_vrs, response_vrs) = (f.u32s()?, f.u32s()?, f.u32s()?);
    let responses = (0..f.len()?).map(|_| Ok((f.str()?, f.str()?))).collect::<Result<Vec<_>, String>>()?;
    let starts = (0..f.len()?)
        .map(|_| {
            let (kind, vr) = (f.u8()?, f.u32()?);
            Ok(match kind {
                0 => Start::Real(vr, f.f64()?),
                1 => Start::Integer(vr, f.u32()? as i32),
                2 => Start::Boolean(vr, f.u8()? != 0),
                k => return Err(format!("unknown start value kind {k}")),
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let instance_name = f.str()?;
    let echo_log = f.u8()? != 0;
    let plan = RunPlan {
        sample_rate,
        first_order,
        zero_slope,
        drive_vrs,
        slope_vrs,
        response_vrs,
        responses,
        starts,
        instance_name,
        echo_log,
    };
    Ok(Open { version, runner_version, status_path, archive, root, verbosity, plan })
}

pub fn send_reply(w: &mut impl Write, reply: &Reply) -> std::io::Result<()> {
    match reply {
        Reply::Ready => Frame::new(READY).send(w),
        Reply::Responses(r) => {
            let mut f = Frame::new(RESPONSES);
            f.records(r);
            f.send(w)
        }
        Reply::Failed(e) => {
            let mut f = Frame::new(FAILED);
            write_error(&mut f, e);
            f.send(w)
        }
    }
}

/// The next reply; `Ok(None)` when the host closed its end (it died or exited).
pub fn receive_reply(r: &mut impl Read) -> std::io::Result<Option<Reply>> {
    let Some(frame) = receive(r)? else { return Ok(None) };
    let mut f = Fields(&frame[1..]);
    let reply = match frame[0] {
        READY => Reply::Ready,
        RESPONSES => Reply::Responses(f.records().map_err(bad)?),
        FAILED => Reply::Failed(read_error(&mut f).map_err(bad)?),
        tag => return Err(bad(format!("unknown reply {tag}"))),
    };
    f.end().map_err(bad)?;
    Ok(Some(reply))
}

fn write_error(f: &mut Frame, e: &Error) {
    match e {
        Error::Fmu { fmu, function, time, message } => {
            f.u8(0);
            f.str(fmu);
            f.str(function);
            f.f64(*time);
            f.str(message);
        }
        Error::Import { path, message } => {
            f.u8(1);
            f.path(path);
            f.str(message);
        }
        Error::Numeric(message) => {
            f.u8(2);
            f.str(message);
        }
        // the host makes no other kind; anything else travels as its text
        other => {
            f.u8(3);
            f.str(&other.to_string());
        }
    }
}

fn read_error(f: &mut Fields) -> Result<Error, String> {
    Ok(match f.u8()? {
        0 => Error::Fmu { fmu: f.str()?, function: f.str()?, time: f.f64()?, message: f.str()? },
        1 => Error::Import { path: f.path()?, message: f.str()? },
        2 => Error::Numeric(f.str()?),
        3 => Error::InvalidArgument(f.str()?),
        k => return Err(format!("unknown error kind {k}")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan() -> RunPlan {
        RunPlan {
            sample_rate: 64.0,
            first_order: true,
            zero_slope: false,
            drive_vrs: vec![10, 11],
            slope_vrs: vec![30, 31],
            response_vrs: vec![20],
            responses: vec![("y".into(), "y_var".into())],
            starts: vec![Start::Real(0, 2.5), Start::Integer(1, -3), Start::Boolean(2, true)],
            instance_name: "probe".into(),
            echo_log: true,
        }
    }

    #[test]
    fn requests_and_replies_round_trip() {
        let open = Open {
            version: VERSION,
            runner_version: "0.1.0".into(),
            status_path: "/tmp/s".into(),
            archive: "/a/b.fmu".into(),
            root: "/tmp/r/fmu".into(),
            verbosity: 2,
            plan: plan(),
        };
        let mut buf = Vec::new();
        send_open(&mut buf, &open).unwrap();
        send_run(&mut buf, 2, &[vec![1.0, -2.0], vec![0.5, f64::MIN_POSITIVE]], &[3.0, 4.0]).unwrap();
        let mut r = &buf[..];
        match receive_request(&mut r).unwrap().unwrap() {
            Request::Open(o) => assert_eq!(*o, open),
            other => panic!("{other:?}"),
        }
        match receive_request(&mut r).unwrap().unwrap() {
            Request::Run { lead_in, drive, wrap_slope } => {
                assert_eq!((lead_in, wrap_slope), (2, vec![3.0, 4.0]));
                assert_eq!(drive, vec![vec![1.0, -2.0], vec![0.5, f64::MIN_POSITIVE]]);
            }
            other => panic!("{other:?}"),
        }
        assert!(receive_request(&mut r).unwrap().is_none());

        let mut buf = Vec::new();
        send_reply(&mut buf, &Reply::Responses(vec![vec![1.0; 3]])).unwrap();
        let e = Error::Fmu { fmu: "p.fmu".into(), function: "fmi2DoStep".into(), time: 0.25, message: "m".into() };
        send_reply(&mut buf, &Reply::Failed(e)).unwrap();
        let mut r = &buf[..];
        assert!(matches!(receive_reply(&mut r).unwrap(), Some(Reply::Responses(v)) if v == vec![vec![1.0; 3]]));
        let back = receive_reply(&mut r).unwrap();
        assert!(
            matches!(&back, Some(Reply::Failed(Error::Fmu { function, time, .. })) if function == "fmi2DoStep" && *time == 0.25),
            "{back:?}"
        );
    }

    #[test]
    fn garbage_is_an_error_not_a_panic() {
        for bytes in [&[5u8, 0, 0, 0, RESPONSES, 9][..], &[2, 0, 0, 0, 99, 0], &[255, 255, 255, 255]] {
            assert!(receive_reply(&mut &bytes[..]).is_err(), "{bytes:?}");
        }
        let mut buf = Vec::new();
        let open = Open {
            version: VERSION + 1,
            runner_version: String::new(),
            status_path: "s".into(),
            archive: "a".into(),
            root: "r".into(),
            verbosity: 0,
            plan: plan(),
        };
        send_open(&mut buf, &open).unwrap();
        let err = receive_request(&mut &buf[..]).unwrap_err().to_string();
        assert!(err.contains("protocol version"), "{err}");
    }
}
