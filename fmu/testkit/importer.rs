//! A minimal in-process FMI 2.0 importer shared by the plant crates' C ABI tests.
//!
//! Included with `#[path]` (it is not a crate, so `fmu-pack` does not take it for a plant). The
//! including test file declares `use <plant>::__fmi2_exports as fmi;` and `fmu.rs` as `mod fmu;`
//! next to it (the exported functions and the FMI types, and the trait both importers
//! implement), so the same code drives each plant exactly as an importer would.
#![allow(dead_code)]

use std::f64::consts::PI;
use std::ffi::CString;
use std::path::Path;
use std::ptr::{null, null_mut};

use fmu_export::{Description, Plant};
use num_complex::Complex64;

use super::fmi::*;
use super::fmu::Fmu;

/// One instance with the runner's sample alignment: at t_i set x_i (slope to x_{i+1}), read y_i, step.
pub struct Importer {
    pub c: Fmi2Component,
    pub t: f64,
    pub fs: f64,
    inputs: Vec<u32>,
    _name: CString,
    _callbacks: Box<Fmi2CallbackFunctions>,
}

/// The GUID the exporter gives plant `P`.
pub fn guid<P: Plant>() -> String {
    Description::of::<P>().expect("the plant's declaration is valid").guid
}

impl Importer {
    /// Instantiates a co-simulation instance of plant `P` with the given sample rate and input
    /// channels, without a resource location.
    pub fn of<P: Plant>(fs: f64, inputs: &[u32]) -> Importer {
        Importer::new(&guid::<P>(), fs, inputs)
    }

    /// Instantiates a co-simulation instance with the given GUID, sample rate and input channels.
    pub fn new(guid: &str, fs: f64, inputs: &[u32]) -> Importer {
        Importer::try_new(guid, FMI2_CO_SIMULATION, None, fs, inputs).expect("instantiation failed")
    }

    /// Instantiates with any FMU type and an optional `resources/` directory (passed as a
    /// `file://` URI); `None` where the exporter refuses the instance.
    pub fn try_new(guid: &str, ty: Fmi2Type, resources: Option<&Path>, fs: f64, inputs: &[u32]) -> Option<Importer> {
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: null_mut(),
        });
        let name = CString::new("test").unwrap();
        let guid = CString::new(guid).unwrap();
        let uri = resources.map(|p| CString::new(format!("file://{}", p.display())).unwrap());
        let uri = uri.as_ref().map_or(null(), |u| u.as_ptr());
        let c = unsafe { fmi2Instantiate(name.as_ptr(), ty, guid.as_ptr(), uri, &*callbacks, 0, 0) };
        (!c.is_null()).then(|| Importer { c, t: 0.0, fs, inputs: inputs.to_vec(), _name: name, _callbacks: callbacks })
    }

    pub fn set_integer(&mut self, vr: u32, v: i32) -> Fmi2Status {
        unsafe { fmi2SetInteger(self.c, &vr, 1, &v) }
    }

    /// `fmi2GetReal` of one variable, for tests of calls the exporter must refuse.
    pub fn try_get_real(&mut self, vr: u32) -> (Fmi2Status, f64) {
        let mut v = f64::NAN;
        let status = unsafe { fmi2GetReal(self.c, &vr, 1, &mut v) };
        (status, v)
    }
}

impl Fmu for Importer {
    type Status = Fmi2Status;
    const OK: Fmi2Status = FMI2_OK;

    fn set_real(&mut self, vr: u32, v: f64) -> Fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr, 1, &v) }
    }

    fn get_real(&mut self, vr: u32) -> f64 {
        let (status, v) = self.try_get_real(vr);
        assert_eq!(status, FMI2_OK, "fmi2GetReal({vr})");
        v
    }

    fn initialize(&mut self) -> Fmi2Status {
        self.t = 0.0;
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), FMI2_OK);
            fmi2ExitInitializationMode(self.c)
        }
    }

    fn sample(&mut self, x: &[f64], x_next: &[f64], outputs: &[u32]) -> Vec<f64> {
        let n = self.inputs.len();
        assert_eq!(unsafe { fmi2SetReal(self.c, self.inputs.as_ptr(), n, x.as_ptr()) }, FMI2_OK);
        let der: Vec<f64> = x.iter().zip(x_next).map(|(a, b)| (b - a) * self.fs).collect();
        let order = vec![1; n];
        let s = unsafe { fmi2SetRealInputDerivatives(self.c, self.inputs.as_ptr(), n, order.as_ptr(), der.as_ptr()) };
        assert_eq!(s, FMI2_OK);
        let y = outputs.iter().map(|&vr| self.get_real(vr)).collect();
        assert_eq!(unsafe { fmi2DoStep(self.c, self.t, 1.0 / self.fs, 1) }, FMI2_OK, "fmi2DoStep at t = {}", self.t);
        self.t += 1.0 / self.fs;
        y
    }
}

impl Drop for Importer {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// Exact transfer of the sampled system with first-order-hold (triangle) reconstruction of the
/// input: Σ_k H(f + k fs) · sinc²((f + k fs)/fs), the k ≠ 0 terms being the aliased images.
/// `h` is the continuous-time FRF at a (signed) frequency in Hz; it must satisfy H(−f) = conj H(f).
/// The images are summed to ±`images`; the tail beyond is below 1e-12 relative for the plants here.
pub fn sampled_frf(h: impl Fn(f64) -> Complex64, f: f64, fs: f64, images: i32) -> Complex64 {
    let mut sum = Complex64::new(0.0, 0.0);
    for k in -images..=images {
        let fk = f + k as f64 * fs;
        let u = PI * fk / fs;
        let w = if u == 0.0 { 1.0 } else { (u.sin() / u).powi(2) };
        sum += w * h(fk);
    }
    sum
}

/// Steady-state complex gains from input channel `drive` (a unit sine at f, the other inputs at 0)
/// to each output: settle `settle_s` seconds, then correlate over a whole number of periods that
/// spans a whole number of samples. y = Re(G e^{jωt}) relative to x = sin ωt gives G = (s, c)·2/N
/// with s = Σ y sin, c = Σ y cos.
pub fn measured_gains(
    fmu: &mut Importer,
    drive: usize,
    n_inputs: usize,
    outputs: &[u32],
    f: f64,
    settle_s: f64,
) -> Vec<Complex64> {
    let fs = fmu.fs;
    let per = fs / f;
    let periods =
        (1..=1000).find(|p| ((*p as f64) * per - ((*p as f64) * per).round()).abs() < 1e-9).expect("f/fs is rational");
    let nw = (periods as f64 * per).round() as usize;
    let settle = ((settle_s * fs) as usize).div_ceil(nw) * nw;
    let x = |i: usize| {
        let mut v = vec![0.0; n_inputs];
        v[drive] = (2.0 * PI * f * i as f64 / fs).sin();
        v
    };
    let mut acc = vec![(0.0, 0.0); outputs.len()];
    for i in 0..settle + nw {
        let y = fmu.sample(&x(i), &x(i + 1), outputs);
        if i >= settle {
            let ph = 2.0 * PI * f * i as f64 / fs;
            for (a, yo) in acc.iter_mut().zip(&y) {
                a.0 += yo * ph.sin();
                a.1 += yo * ph.cos();
            }
        }
    }
    // y = |G| sin(ωt + φ): the correlations give |G| cos φ and |G| sin φ.
    acc.iter().map(|(s, c)| Complex64::new(2.0 * s / nw as f64, 2.0 * c / nw as f64)).collect()
}

/// Magnitude and phase errors of `measured` against `expected`: (relative magnitude, radians).
pub fn gain_error(measured: Complex64, expected: Complex64) -> (f64, f64) {
    let mag = (measured.norm() / expected.norm() - 1.0).abs();
    let phase = (measured / expected).arg().abs();
    (mag, phase)
}

/// Inverse of a 2×2 complex matrix applied to a 2-vector: solves A x = b by Cramer's rule.
pub fn solve2(a: [[Complex64; 2]; 2], b: [Complex64; 2]) -> [Complex64; 2] {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    [(b[0] * a[1][1] - a[0][1] * b[1]) / det, (a[0][0] * b[1] - a[1][0] * b[0]) / det]
}
