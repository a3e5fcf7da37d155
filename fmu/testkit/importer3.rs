//! A minimal in-process FMI 3.0 co-simulation importer shared by the plants' FMI 3.0 C ABI tests.
//!
//! Included with `#[path]`, like `importer.rs`; the including test file declares
//! `use <plant>::__fmi3_exports as fmi3;` and `fmu.rs` as `mod fmu;` next to it. It keeps what the FMU logs, so that tests
//! can check the message of a refused call, and drives the first-order hold through the
//! `der(<input>)` slope inputs of the 3.0 description.
#![allow(dead_code)]

use std::ffi::{CStr, CString};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::ptr::null;
use std::sync::Mutex;

use fmu_export::{Description, Plant};

use super::fmi3::*;
use super::fmu::Fmu;

/// What the FMU logged: (status, category, message).
pub type Log = Mutex<Vec<(Fmi3Status, String, String)>>;

unsafe extern "C" fn log_message(
    env: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    category: Fmi3String,
    message: Fmi3String,
) {
    let text = |p: Fmi3String| {
        if p.is_null() { String::new() } else { unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned() }
    };
    let log = unsafe { &*(env as *const Log) };
    log.lock().unwrap().push((status, text(category), text(message)));
}

/// The FMI 3.0 description of plant `P`.
pub fn description<P: Plant>() -> Description {
    Description::of_fmi3::<P>().expect("the plant's declaration is valid")
}

pub struct Importer3 {
    pub c: Fmi3Instance,
    pub t: f64,
    pub fs: f64,
    inputs: Vec<u32>,
    slopes: Vec<u32>,
    pub log: Box<Log>,
}

impl Importer3 {
    /// An instance of plant `P` at sample rate `fs`, driving `inputs` (with their slopes).
    pub fn of<P: Plant>(fs: f64, inputs: &[u32]) -> Importer3 {
        Importer3::try_new::<P>(&description::<P>().guid, false, fs, inputs).expect("instantiation failed")
    }

    /// Instantiates with any token and `eventModeUsed`; where the FMU refuses, the messages
    /// it logged on the way.
    pub fn try_new<P: Plant>(
        token: &str,
        event_mode_used: bool,
        fs: f64,
        inputs: &[u32],
    ) -> Result<Importer3, Vec<(Fmi3Status, String, String)>> {
        Importer3::try_new_in::<P>(token, event_mode_used, None, fs, inputs)
    }

    /// Instantiates with the plant's token and `resources` as the resource path (FMI 3.0 passes
    /// a native path with a trailing separator, not a URI as FMI 2.0 does), or none.
    pub fn with_resources<P: Plant>(
        resources: Option<&Path>,
        fs: f64,
        inputs: &[u32],
    ) -> Result<Importer3, Vec<(Fmi3Status, String, String)>> {
        Importer3::try_new_in::<P>(&description::<P>().guid, false, resources, fs, inputs)
    }

    /// [`Importer3::try_new`] with an optional resource path.
    pub fn try_new_in<P: Plant>(
        token: &str,
        event_mode_used: bool,
        resources: Option<&Path>,
        fs: f64,
        inputs: &[u32],
    ) -> Result<Importer3, Vec<(Fmi3Status, String, String)>> {
        let layout = description::<P>().layout3.expect("an FMI 3.0 description");
        let slope = |vr: u32| {
            let k = layout.real_inputs.iter().position(|&p| P::VARIABLES[p].vr == vr).expect("a real input");
            layout.slope_vr(k)
        };
        let slopes = inputs.iter().map(|&vr| slope(vr)).collect();
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let name = CString::new("test3").unwrap();
        let token = CString::new(token).unwrap();
        let resources = resources.map(|p| CString::new(format!("{}/", p.display())).unwrap());
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ref().map_or(null(), |r| r.as_ptr()),
                FMI3_FALSE,
                FMI3_FALSE,
                event_mode_used as Fmi3Boolean,
                FMI3_FALSE,
                null(),
                0,
                &*log as *const Log as Fmi3InstanceEnvironment,
                Some(log_message),
                None,
            )
        };
        if c.is_null() {
            return Err(log.lock().unwrap().clone());
        }
        Ok(Importer3 { c, t: 0.0, fs, inputs: inputs.to_vec(), slopes, log })
    }

    /// The value reference of the slope of each driven input.
    pub fn slopes(&self) -> &[u32] {
        &self.slopes
    }

    /// The messages logged since the last call of this function.
    pub fn take_log(&self) -> Vec<(Fmi3Status, String, String)> {
        std::mem::take(&mut *self.log.lock().unwrap())
    }

    pub fn set(&mut self, vr: u32, v: f64) -> Fmi3Status {
        unsafe { fmi3SetFloat64(self.c, &vr, 1, &v, 1) }
    }

    pub fn try_get(&mut self, vr: u32) -> (Fmi3Status, f64) {
        let mut v = f64::NAN;
        let status = unsafe { fmi3GetFloat64(self.c, &vr, 1, &mut v, 1) };
        (status, v)
    }

    pub fn get(&mut self, vr: u32) -> f64 {
        let (status, v) = self.try_get(vr);
        assert_eq!(status, FMI3_OK, "fmi3GetFloat64({vr})");
        v
    }

    /// One step of length `h` from the current time; the four output arguments of fmi3DoStep.
    pub fn step(&mut self, h: f64) -> (Fmi3Status, [u8; 3], f64) {
        let (mut event, mut terminate, mut early, mut last) = (9u8, 9u8, 9u8, f64::NAN);
        let s = unsafe { fmi3DoStep(self.c, self.t, h, 1, &mut event, &mut terminate, &mut early, &mut last) };
        if s == FMI3_OK {
            self.t += h;
        }
        (s, [event, terminate, early], last)
    }
}

impl Fmu for Importer3 {
    type Status = Fmi3Status;
    const OK: Fmi3Status = FMI3_OK;

    fn set_real(&mut self, vr: u32, v: f64) -> Fmi3Status {
        self.set(vr, v)
    }

    fn get_real(&mut self, vr: u32) -> f64 {
        self.get(vr)
    }

    fn initialize(&mut self) -> Fmi3Status {
        self.t = 0.0;
        unsafe {
            assert_eq!(fmi3EnterInitializationMode(self.c, 0, 0.0, 0.0, 0, 0.0), FMI3_OK);
            fmi3ExitInitializationMode(self.c)
        }
    }

    /// As the runner takes it: the inputs and their slopes (`der(<input>)`), then the outputs
    /// and the step, whose output flags must stay false.
    fn sample(&mut self, x: &[f64], x_next: &[f64], outputs: &[u32]) -> Vec<f64> {
        let n = self.inputs.len();
        assert_eq!(unsafe { fmi3SetFloat64(self.c, self.inputs.as_ptr(), n, x.as_ptr(), n) }, FMI3_OK);
        let der: Vec<f64> = x.iter().zip(x_next).map(|(a, b)| (b - a) * self.fs).collect();
        assert_eq!(unsafe { fmi3SetFloat64(self.c, self.slopes.as_ptr(), n, der.as_ptr(), n) }, FMI3_OK);
        let y = outputs.iter().map(|&vr| self.get(vr)).collect();
        let (s, flags, last) = self.step(1.0 / self.fs);
        assert_eq!(s, FMI3_OK, "fmi3DoStep at t = {}: {:?}", self.t, self.take_log());
        assert_eq!((flags, last), ([0, 0, 0], self.t));
        y
    }

    /// With what the FMU logged, where it refuses.
    fn init(&mut self, params: &[(u32, f64)]) {
        let status = self.try_init(params);
        assert_eq!(status, FMI3_OK, "initialisation failed: {:?}", self.take_log());
    }
}

impl Drop for Importer3 {
    fn drop(&mut self) {
        unsafe { fmi3FreeInstance(self.c) }
    }
}

/// Builds plant `package`'s FMI 3.0 shared library (feature `export-fmi3`) into a target
/// directory of its own beside the test binary's, and returns its path: `nm` must see the
/// library an importer loads, not the test binary that links the functions in.
pub fn export_library(package: &str, manifest_dir: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let target = exe.ancestors().nth(3).expect("test binary lies in <target>/<profile>/deps").join("abi-export3");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "--lib", "-p", package, "--features", "export-fmi3", "--target-dir"])
        .arg(&target)
        .current_dir(manifest_dir)
        .status()
        .expect("cargo runs");
    assert!(status.success(), "cargo build of the export library into {} failed", target.display());
    target.join("release").join(format!("lib{package}.so"))
}

/// Asserts that `lib` exports every function of fmi3Functions.h (62 of co-simulation and the
/// common API, 13 of the other interfaces), `fmu_export_model_description`, and nothing else.
pub fn assert_exports_exactly_the_fmi3_functions(lib: &Path) {
    let out = Command::new("nm").args(["-D", "--defined-only"]).arg(lib).output().expect("nm runs");
    assert!(out.status.success(), "nm failed on {}", lib.display());
    let text = String::from_utf8_lossy(&out.stdout);
    let mut syms: Vec<&str> = text.lines().filter_map(|l| l.split_whitespace().nth(2)).collect();
    syms.sort();
    let mut expected: Vec<&str> = CO_SIMULATION_FUNCTIONS
        .iter()
        .chain(&OTHER_INTERFACE_FUNCTIONS)
        .copied()
        .chain(["fmu_export_model_description"])
        .collect();
    expected.sort();
    assert_eq!(expected.len(), 62 + 13 + 1);
    assert_eq!(syms, expected, "exported symbols of {}", lib.display());
    assert!(!syms.iter().any(|s| s.starts_with("fmi2")));
}

/// FMU state through the FMI 3.0 calls, on `fmu` initialised and stepped to sample `from`: the
/// next `len` samples of drive `x` from the saved state, from that state set back, and from it
/// serialised into `other` (initialised, perhaps with other parameters) are the same bit for bit;
/// a truncated buffer is refused with a message. Returns the samples after the saved state.
pub fn assert_fmu_state_round_trips(
    fmu: &mut Importer3,
    other: &mut Importer3,
    x: impl Fn(usize) -> Vec<f64>,
    outputs: &[u32],
    (from, len): (usize, usize),
) -> Vec<Vec<f64>> {
    let run = |f: &mut Importer3| -> Vec<Vec<f64>> {
        (from..from + len).map(|i| f.sample(&x(i), &x(i + 1), outputs)).collect()
    };
    let mut state: Fmi3FmuState = std::ptr::null_mut();
    assert_eq!(unsafe { fmi3GetFMUState(fmu.c, &mut state) }, FMI3_OK);
    let t_snap = fmu.t;
    let first = run(fmu);
    assert_eq!(unsafe { fmi3SetFMUState(fmu.c, state) }, FMI3_OK);
    fmu.t = t_snap;
    assert_eq!(bits(&first), bits(&run(fmu)), "set back");

    let mut size = 0usize;
    assert_eq!(unsafe { fmi3SerializedFMUStateSize(fmu.c, state, &mut size) }, FMI3_OK);
    let mut bytes = vec![0u8; size];
    assert_eq!(unsafe { fmi3SerializeFMUState(fmu.c, state, bytes.as_mut_ptr(), size) }, FMI3_OK);
    let mut state2: Fmi3FmuState = std::ptr::null_mut();
    assert_eq!(unsafe { fmi3DeserializeFMUState(other.c, bytes.as_ptr(), size, &mut state2) }, FMI3_OK);
    assert_eq!(unsafe { fmi3SetFMUState(other.c, state2) }, FMI3_OK);
    other.t = t_snap;
    assert_eq!(bits(&first), bits(&run(other)), "serialised into another instance");

    let mut state3: Fmi3FmuState = std::ptr::null_mut();
    assert_eq!(unsafe { fmi3DeserializeFMUState(other.c, bytes.as_ptr(), size - 3, &mut state3) }, FMI3_ERROR);
    assert!(other.take_log().iter().any(|(_, _, m)| m.contains("truncated")));
    unsafe {
        assert_eq!(fmi3FreeFMUState(fmu.c, &mut state), FMI3_OK);
        assert_eq!(fmi3FreeFMUState(other.c, &mut state2), FMI3_OK);
        assert!(state.is_null() && state2.is_null());
    }
    first
}

/// The bit patterns of records, for comparisons that must be exact.
pub fn bits(r: &[Vec<f64>]) -> Vec<u64> {
    r.iter().flatten().map(|v| v.to_bits()).collect()
}

/// Asserts that a call returned fmi3Error and that the FMU logged an error containing `text`.
pub fn expect_error(got: Fmi3Status, fmu: &Importer3, text: &str) {
    assert_eq!(got, FMI3_ERROR, "{text}");
    let log = fmu.take_log();
    assert!(
        log.iter().any(|(s, c, m)| *s == FMI3_ERROR && c == "logStatusError" && m.contains(text)),
        "expected a logged error containing {text:?}, got {log:?}"
    );
}
