//! The scripted-rig FMU through its exported FMI 2.0 functions, called in-process as an importer
//! would, with the resource location pointing at a `resources/` directory.

use std::f64::consts::PI;
use std::path::Path;
use std::ptr::null_mut;

use fmu_export::Plant;
use num_complex::Complex64;
use scripted_rig::ScriptedRig;

use scripted_rig::__fmi2_exports as fmi;
mod common;
#[path = "../../testkit/fmu.rs"]
mod fmu;
#[path = "../../testkit/importer.rs"]
mod importer;
use common::{DRIVE, FS, OUTPUTS, P2, P4, SUBSTEPS, Y, resources_with, shipped_resources};
use fmi::*;
use fmu::Fmu;
use importer::{Importer, gain_error, guid, measured_gains, sampled_frf};

const V: u32 = OUTPUTS[1];
const A: u32 = OUTPUTS[2];

/// An instance with the given resource location (or none); the logger is NULL (the fmpy harness
/// exercises logging).
fn try_instance(resources: Option<&Path>) -> Option<Importer> {
    Importer::try_new(&guid::<ScriptedRig>(), FMI2_CO_SIMULATION, resources, FS, &[DRIVE])
}

fn instance(resources: &Path) -> Importer {
    try_instance(Some(resources)).expect("instantiates")
}

const K: f64 = 100.0 * (2.0 * PI) * (2.0 * PI);

/// Linear FRF k/(k − mω² + jcω) at signed frequency f.
fn h_lin(f: f64) -> Complex64 {
    let m = 100.0;
    let c = 2.0 * 0.1 * (K * m).sqrt();
    let w = 2.0 * PI * f;
    K / Complex64::new(K - m * w * w, c * w)
}

/// Steady-state complex gain at f from a sine run: settle, then correlate over whole periods.
fn measured_gain(resources: &Path, f: f64) -> Complex64 {
    let mut fmu = instance(resources);
    fmu.init(&[]);
    // ζω_n = 0.63/s: 40 s of settling leaves e^-25 of the start transient.
    measured_gains(&mut fmu, 0, 1, &[Y], f, 40.0)[0]
}

#[test]
fn linear_limit_matches_the_analytic_frf_with_hold() {
    // A law returning the integer 0: the rig is the linear SDOF system.
    let res = resources_with("fn g(y) { 0 }");
    let mut worst: f64 = 0.0;
    for f in [0.1, 0.5, 0.9, 1.0, 1.25, 2.0, 5.0, 8.0] {
        // The images of the sampled system, summed to ±200 fs.
        let (rel, phase) = gain_error(measured_gain(res.path(), f), sampled_frf(h_lin, f, FS, 200));
        worst = worst.max(rel);
        // Same bound as the Duffing FMU: RK4 with 8 substeps is far better than 0.1%.
        assert!(rel < 1e-6, "f = {f} Hz: relative magnitude error {rel:e}");
        assert!(phase < 1e-6, "f = {f} Hz: phase error {phase} rad");
    }
    println!("worst magnitude error vs sampled analytic FRF: {worst:e}");
}

#[test]
fn constant_drive_settles_at_the_static_deflection() {
    common::constant_drive_settles_at_the_static_deflection(|| instance(&shipped_resources()));
}

#[test]
fn acceleration_output_uses_the_script() {
    let mut fmu = instance(&shipped_resources());
    fmu.init(&[(P4, 0.4), (P2, -0.1)]);
    for i in 0..100 {
        fmu.sample1((0.2 * i as f64).sin(), (0.2 * (i + 1) as f64).sin(), Y);
    }
    assert_eq!(fmu.set_real(DRIVE, 0.8), FMI2_OK);
    let (y, v, a) = (fmu.get_real(Y), fmu.get_real(V), fmu.get_real(A));
    let c = 2.0 * 0.1 * (K * 100.0f64).sqrt();
    let g = -0.1 * y + 0.4 * y * y * y;
    let expected = (K * (0.8 - y - g) - c * v) / 100.0;
    assert!((a - expected).abs() < 1e-9 * expected.abs().max(1.0), "a = {a}, expected {expected}");
}

#[test]
fn script_errors_fail_instantiation_with_file_and_line() {
    let broken = "// restoring law\nfn g(y) {\n    y * * 2.0\n}\n";
    let res = resources_with(broken);
    // Through the C ABI: no instance, no panic.
    assert!(try_instance(Some(res.path())).is_none());
    // The message the exporter logs: file, line, column, source line and caret.
    let mut rig = ScriptedRig::new();
    let e = rig.load_resources(Some(res.path())).unwrap_err();
    let file = res.path().join("restoring.rhai").display().to_string();
    assert!(e.starts_with(&format!("{file}:3:")), "{e}");
    assert!(e.contains("y * * 2.0") && e.contains('^'), "{e}");

    // A law without `fn g(y)`, a missing file, and no resource location at all.
    assert!(try_instance(Some(resources_with("fn h(y) { y }").path())).is_none());
    let empty = tempfile::tempdir().unwrap();
    assert!(try_instance(Some(empty.path())).is_none());
    let e = ScriptedRig::new().load_resources(Some(empty.path())).unwrap_err();
    assert!(e.contains("restoring.rhai"), "{e}");
    assert!(try_instance(None).is_none());
}

#[test]
fn script_runtime_errors_are_fmi_errors_not_panics() {
    // Fails when first evaluated, at initialization.
    let res = resources_with("fn g(y) {\n    y + not_defined\n}");
    let mut fmu = instance(res.path());
    assert_eq!(fmu.try_init(&[]), FMI2_ERROR);

    // Fails during a step (only for y > 0.5), and an endless loop is stopped.
    for law in ["fn g(y) { if y > 0.5 { throw \"too far\"; } 0.0 }", "fn g(y) { if y > 0.5 { loop {} } 0.0 }"] {
        let res = resources_with(law);
        let mut fmu = instance(res.path());
        fmu.init(&[]);
        assert_eq!(fmu.set_real(DRIVE, 2.0), FMI2_OK);
        let status = (0..200).map(|_| unsafe { fmi2DoStep(fmu.c, fmu.t, 1.0 / FS, 1) }).find(|s| *s != FMI2_OK);
        assert_eq!(status, Some(FMI2_ERROR), "{law}");
        let mut rig = ScriptedRig::new();
        rig.load_law(law, "law.rhai").unwrap();
        let e = rig.advance(2.0, 0.0, 10.0).unwrap_err();
        assert!(e.starts_with("law.rhai:"), "{e}");
    }
}

#[test]
fn reset_keeps_the_law_and_snapshots_restore_exactly() {
    let mut fmu = instance(&shipped_resources());
    let run = |fmu: &mut Importer| {
        (0..300)
            .map(|i| fmu.sample1((0.1 * i as f64).sin() * 2.0, (0.1 * (i + 1) as f64).sin() * 2.0, Y))
            .collect::<Vec<_>>()
    };
    fmu.init(&[(P4, 0.4)]);
    let first = run(&mut fmu);
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, FMI2_OK);
    fmu.init(&[(P4, 0.4)]);
    assert_eq!(run(&mut fmu), first);

    let mut state: Fmi2FmuState = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut state) }, FMI2_OK);
    let t = fmu.t;
    let ahead = run(&mut fmu);
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, state) }, FMI2_OK);
    fmu.t = t;
    assert!(run(&mut fmu).iter().zip(&ahead).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut state) }, FMI2_OK);
}

#[test]
fn substeps_parameter_is_an_integer() {
    let mut fmu = instance(&shipped_resources());
    assert_eq!(fmu.set_integer(SUBSTEPS, 0), FMI2_OK);
    assert_eq!(fmu.try_init(&[]), FMI2_ERROR);
}
