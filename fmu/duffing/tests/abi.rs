//! The Duffing FMU through its exported FMI 2.0 functions, called in-process as an importer would.

use std::f64::consts::PI;
use std::path::PathBuf;
use std::process::Command;
use std::ptr::{null, null_mut};

use num_complex::Complex64;

use duffing::__fmi2_exports as fmi;
mod common;
#[path = "../../testkit/fmu.rs"]
mod fmu;
#[path = "../../testkit/importer.rs"]
mod importer;
use common::{A, DRIVE, FS, KP, SUBSTEPS, V, Y};
use fmi::*;
use fmu::Fmu;
use importer::{Importer, gain_error, guid, measured_gains, sampled_frf};

/// An instance with the logger NULL (the fmpy harness exercises logging).
fn instance() -> Importer {
    Importer::of::<duffing::Duffing>(FS, &[DRIVE])
}

/// Linear Duffing FRF k/(k − mω² + jcω) at a signed frequency.
fn h_lin(f: f64) -> Complex64 {
    let m = 100.0;
    let k = m * (2.0 * PI).powi(2);
    let c = 2.0 * 0.1 * (k * m).sqrt();
    let w = 2.0 * PI * f;
    k / Complex64::new(k - m * w * w, c * w)
}

/// Steady-state complex gain at f from a sine run: settle 60 s, then correlate over whole periods.
fn measured_gain(f: f64) -> Complex64 {
    let mut fmu = instance();
    fmu.init(&[]);
    measured_gains(&mut fmu, 0, 1, &[Y], f, 60.0)[0]
}

#[test]
fn linear_sine_response_matches_analytic_frf() {
    let freqs = [0.05, 0.1, 0.25, 0.5, 0.8, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
    let mut worst_sampled: f64 = 0.0;
    let mut worst_bare: f64 = 0.0;
    for f in freqs {
        let measured = measured_gain(f);
        let mag = measured.norm();
        // The images of the sampled system, summed to ±200 fs.
        let expected = sampled_frf(h_lin, f, FS, 200);
        let (rel, phase_err) = gain_error(measured, expected);
        worst_sampled = worst_sampled.max(rel);
        worst_bare = worst_bare.max(gain_error(measured, h_lin(f)).0);
        // The issue asks for 0.1%; the integrator is far better, so hold it to 1e-6.
        assert!(rel < 1e-6, "f = {f} Hz: |H| = {mag}, expected {} (rel. error {rel:e})", expected.norm());
        assert!(phase_err < 1e-6, "f = {f} Hz: phase error {phase_err} rad");
    }
    println!("worst magnitude error vs sampled analytic FRF: {worst_sampled:e}; vs bare H_lin: {worst_bare:e}");
}

#[test]
fn integration_error_is_far_below_the_study() {
    // RK4 with the default 8 substeps against 256 substeps, for a strongly nonlinear run.
    let run = |substeps: i32| {
        let mut fmu = instance();
        assert_eq!(fmu.set_integer(SUBSTEPS, substeps), FMI2_OK);
        fmu.init(&[(KP, 0.4)]);
        let x = |i: usize| 2.0 * (2.0 * PI * 1.4 * i as f64 / FS).sin() + 0.5 * (2.0 * PI * 4.7 * i as f64 / FS).sin();
        (0..2048).map(|i| fmu.sample1(x(i), x(i + 1), Y)).collect::<Vec<_>>()
    };
    let (coarse, fine) = (run(8), run(256));
    let rms = |v: &[f64]| (v.iter().map(|a| a * a).sum::<f64>() / v.len() as f64).sqrt();
    let diff: Vec<f64> = coarse.iter().zip(&fine).map(|(a, b)| a - b).collect();
    let rel = rms(&diff) / rms(&fine);
    println!("relative rms integration error, 8 substeps vs 256: {rel:e}");
    assert!(rel < 1e-6, "integration error {rel:e}");
}

#[test]
fn snapshot_restore_reproduces_the_run_bit_for_bit() {
    let x = |i: usize| (0.7 * i as f64).sin() + 0.3 * (0.13 * i as f64).cos();
    let mut fmu = instance();
    fmu.init(&[(KP, 0.4)]);
    for i in 0..500 {
        fmu.sample1(x(i), x(i + 1), Y);
    }
    let mut state: Fmi2FmuState = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut state) }, FMI2_OK);
    let t_snap = fmu.t;
    let first: Vec<f64> = (500..1000).map(|i| fmu.sample1(x(i), x(i + 1), Y)).collect();

    // Restore in place.
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, state) }, FMI2_OK);
    fmu.t = t_snap;
    let again: Vec<f64> = (500..1000).map(|i| fmu.sample1(x(i), x(i + 1), Y)).collect();
    assert!(first.iter().zip(&again).all(|(a, b)| a.to_bits() == b.to_bits()));

    // Serialize, deserialize into a fresh instance, and continue there.
    let mut size = 0usize;
    assert_eq!(unsafe { fmi2SerializedFMUstateSize(fmu.c, state, &mut size) }, FMI2_OK);
    let mut bytes = vec![0 as Fmi2Byte; size];
    assert_eq!(unsafe { fmi2SerializeFMUstate(fmu.c, state, bytes.as_mut_ptr(), size) }, FMI2_OK);
    let mut other = instance();
    let mut state2: Fmi2FmuState = null_mut();
    assert_eq!(unsafe { fmi2DeSerializeFMUstate(other.c, bytes.as_ptr(), size, &mut state2) }, FMI2_OK);
    assert_eq!(unsafe { fmi2SetFMUstate(other.c, state2) }, FMI2_OK);
    other.t = t_snap;
    let moved: Vec<f64> = (500..1000).map(|i| other.sample1(x(i), x(i + 1), Y)).collect();
    assert!(first.iter().zip(&moved).all(|(a, b)| a.to_bits() == b.to_bits()));

    // A truncated buffer is refused.
    let mut state3: Fmi2FmuState = null_mut();
    assert_eq!(unsafe { fmi2DeSerializeFMUstate(other.c, bytes.as_ptr(), size - 3, &mut state3) }, FMI2_ERROR);
    unsafe {
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), FMI2_OK);
        assert!(state.is_null());
        let mut other2 = instance();
        assert_eq!(fmi2FreeFMUstate(other2.c, &mut state2), FMI2_OK);
        other2.t = 0.0;
    }
}

#[test]
fn two_instances_do_not_interfere() {
    common::two_instances_do_not_interfere(instance);
}

#[test]
fn illegal_calls_return_error_and_do_not_crash() {
    let mut fmu = instance();
    // Step before initialisation.
    assert_eq!(unsafe { fmi2DoStep(fmu.c, 0.0, 0.01, 1) }, FMI2_ERROR);
    // The error state allows reset, which returns to instantiated.
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, FMI2_OK);
    // Reading outputs before initialisation is illegal.
    assert_eq!(fmu.try_get_real(Y).0, FMI2_ERROR);
    unsafe { fmi2Reset(fmu.c) };
    fmu.init(&[]);
    // Unknown value reference, wrong type, setting an output, setting a fixed parameter after init.
    assert_eq!(fmu.try_get_real(999).0, FMI2_ERROR);
    unsafe { fmi2Reset(fmu.c) };
    fmu.init(&[]);
    let mut i = 0;
    assert_eq!(unsafe { fmi2GetInteger(fmu.c, &Y, 1, &mut i) }, FMI2_ERROR);
    unsafe { fmi2Reset(fmu.c) };
    fmu.init(&[]);
    assert_eq!(fmu.set_real(Y, 1.0), FMI2_ERROR);
    unsafe { fmi2Reset(fmu.c) };
    fmu.init(&[]);
    assert_eq!(fmu.set_real(KP, 1.0), FMI2_ERROR);
    unsafe { fmi2Reset(fmu.c) };
    fmu.init(&[]);
    // Null array with non-zero length, non-finite input, zero step, wrong communication point.
    assert_eq!(unsafe { fmi2GetReal(fmu.c, null(), 1, null_mut()) }, FMI2_ERROR);
    unsafe { fmi2Reset(fmu.c) };
    fmu.init(&[]);
    assert_eq!(fmu.set_real(DRIVE, f64::NAN), FMI2_ERROR);
    unsafe { fmi2Reset(fmu.c) };
    fmu.init(&[]);
    assert_eq!(unsafe { fmi2DoStep(fmu.c, 0.0, 0.0, 1) }, FMI2_ERROR);
    unsafe { fmi2Reset(fmu.c) };
    fmu.init(&[]);
    assert_eq!(unsafe { fmi2DoStep(fmu.c, 5.0, 0.01, 1) }, FMI2_ERROR);
    // Null component pointers.
    assert_eq!(unsafe { fmi2DoStep(null_mut(), 0.0, 0.01, 1) }, FMI2_ERROR);
    unsafe { fmi2FreeInstance(null_mut()) };
    // After all that the instance still works from reset.
    unsafe { fmi2Reset(fmu.c) };
    fmu.init(&[]);
    fmu.sample1(1.0, 1.0, Y);
    assert!(fmu.get_real(Y) > 0.0);
    // Terminated: no more steps.
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, FMI2_OK);
    assert_eq!(unsafe { fmi2DoStep(fmu.c, fmu.t, 0.01, 1) }, FMI2_ERROR);
}

#[test]
fn instantiate_checks_guid_and_type() {
    let try_new = |ty, guid: &str| Importer::try_new(guid, ty, None, FS, &[DRIVE]);
    let guid = guid::<duffing::Duffing>();
    assert!(try_new(FMI2_MODEL_EXCHANGE, &guid).is_none());
    assert!(try_new(FMI2_CO_SIMULATION, "{00000000-0000-0000-0000-000000000000}").is_none());
    assert!(try_new(FMI2_CO_SIMULATION, &guid).is_some());
}

#[test]
fn acceleration_has_direct_feedthrough_and_obeys_the_equation() {
    let mut fmu = instance();
    fmu.init(&[(KP, 0.4)]);
    for i in 0..100 {
        fmu.sample1((0.2 * i as f64).sin(), (0.2 * (i + 1) as f64).sin(), Y);
    }
    assert_eq!(fmu.set_real(DRIVE, 0.8), FMI2_OK);
    let (y, v, a) = (fmu.get_real(Y), fmu.get_real(V), fmu.get_real(A));
    let k = 100.0 * (2.0 * PI).powi(2);
    let c = 2.0 * 0.1 * (k * 100.0f64).sqrt();
    let expected = (k * (0.8 - y * (1.0 + 0.4 * y * y)) - c * v) / 100.0;
    assert!((a - expected).abs() < 1e-9 * expected.abs().max(1.0));
}

#[test]
fn status_functions() {
    let mut fmu = instance();
    fmu.init(&[]);
    fmu.sample1(0.0, 0.0, Y);
    let mut t = 0.0;
    assert_eq!(unsafe { fmi2GetRealStatus(fmu.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) }, FMI2_OK);
    assert_eq!(t, 1.0 / FS);
    let mut b = 7;
    assert_eq!(unsafe { fmi2GetBooleanStatus(fmu.c, FMI2_TERMINATED, &mut b) }, FMI2_OK);
    assert_eq!(b, FMI2_FALSE);
    let mut s = FMI2_OK;
    assert_eq!(unsafe { fmi2GetStatus(fmu.c, FMI2_DO_STEP_STATUS, &mut s) }, FMI2_DISCARD);
    assert_eq!(unsafe { fmi2CancelStep(fmu.c) }, FMI2_ERROR);
}

#[test]
fn exports_exactly_the_fmi2_functions() {
    let lib = export_library();
    let out = std::process::Command::new("nm").args(["-D", "--defined-only"]).arg(&lib).output().expect("nm runs");
    assert!(out.status.success(), "nm failed on {}", lib.display());
    let text = String::from_utf8_lossy(&out.stdout);
    let mut syms: Vec<&str> = text.lines().filter_map(|l| l.split_whitespace().nth(2)).collect();
    syms.sort();
    let expected = [
        "fmi2CancelStep",
        "fmi2DeSerializeFMUstate",
        "fmi2DoStep",
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
        "fmi2FreeFMUstate",
        "fmi2FreeInstance",
        "fmi2GetBoolean",
        "fmi2GetBooleanStatus",
        "fmi2GetDirectionalDerivative",
        "fmi2GetFMUstate",
        "fmi2GetInteger",
        "fmi2GetIntegerStatus",
        "fmi2GetReal",
        "fmi2GetRealOutputDerivatives",
        "fmi2GetRealStatus",
        "fmi2GetStatus",
        "fmi2GetString",
        "fmi2GetStringStatus",
        "fmi2GetTypesPlatform",
        "fmi2GetVersion",
        "fmi2Instantiate",
        "fmi2Reset",
        "fmi2SerializeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SetBoolean",
        "fmi2SetDebugLogging",
        "fmi2SetFMUstate",
        "fmi2SetInteger",
        "fmi2SetReal",
        "fmi2SetRealInputDerivatives",
        "fmi2SetString",
        "fmi2SetupExperiment",
        "fmi2Terminate",
        "fmu_export_model_description",
    ];
    assert_eq!(expected.iter().filter(|s| s.starts_with("fmi2")).count(), 34);
    assert_eq!(syms, expected, "exported symbols of {}", lib.display());
}

/// The cdylib as `fmu-pack` builds it (`--features export`), in a target directory of its own.
///
/// Not `target/release/libduffing.so`: cargo names a cdylib without a hash, so a build without
/// the feature (`cargo test -p duffing`) overwrites that file while the export build still counts
/// as fresh, and `nm` would read the library without the FMI functions. In a directory where
/// duffing is only ever built with the feature, the file is always the export build.
fn export_library() -> PathBuf {
    // The test binary is <target>/<profile>/deps/abi-<hash>.
    let exe = std::env::current_exe().unwrap();
    let target = exe.ancestors().nth(3).expect("test binary lies in <target>/<profile>/deps").join("abi-export");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "--lib", "-p", "duffing", "--features", "export", "--target-dir"])
        .arg(&target)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .status()
        .expect("cargo runs");
    assert!(status.success(), "cargo build of the export library into {} failed", target.display());
    target.join("release").join("libduffing.so")
}
