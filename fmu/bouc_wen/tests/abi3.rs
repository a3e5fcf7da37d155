//! The Bouc–Wen FMU through its exported FMI 3.0 functions (feature `export-fmi3`), called
//! in-process as an importer would: the symbol list, the drive and its `der(drive)` slope against
//! the plant struct bit for bit, the state machine and its messages, FMU state (the hysteretic
//! variable included), independent instances, and the hysteresis loop's energy balance and area.

use bouc_wen::__fmi3_exports as fmi3;
mod common;
#[path = "../../testkit/fmu.rs"]
mod fmu;
#[path = "../../testkit/importer3.rs"]
mod importer3;
use bouc_wen::BoucWen;
use common::{ALPHA, BETA, DRIVE, FS, GAMMA, OUTPUTS, SUBSTEPS, k};
use fmi3::*;
use fmu::Fmu;
use fmu_export::Plant;
use importer3::{
    Importer3, assert_exports_exactly_the_fmi3_functions, assert_fmu_state_round_trips, bits, expect_error,
    export_library,
};

const NAMES: [&str; 5] = ["y", "v", "a", "z", "restoring_force"];
fn instance(fs: f64) -> Importer3 {
    Importer3::of::<BoucWen>(fs, &[DRIVE])
}

/// A deterministic drive large enough to yield the hysteretic spring.
fn x(i: usize) -> f64 {
    2.0 * (0.7 * i as f64).sin() + 0.6 * (0.13 * i as f64).cos()
}

/// The five outputs of the plant struct with the drive at `x`, as its `outputs` computes them.
fn outputs_of(rig: &BoucWen, x: f64) -> [f64; 5] {
    let ([y, v, z], c) = (rig.state(), rig.coefficients());
    [y, v, c.acceleration(y, v, z, x), z, c.restoring_force(y, z)]
}

#[test]
fn exports_exactly_the_fmi3_functions() {
    assert_exports_exactly_the_fmi3_functions(&export_library("bouc_wen", env!("CARGO_MANIFEST_DIR")));
}

/// The drive and its slope reach the plant as FMI 2.0's fmi2SetRealInputDerivatives does: the
/// five responses equal the plant struct's, advanced with the same linear drive, bit for bit.
#[test]
fn the_slope_input_gives_the_plant_structs_responses_bit_for_bit() {
    let mut fmu = instance(FS);
    fmu.init(&[]);
    let mut rig = <BoucWen as Plant>::new();
    let mut z_peak: f64 = 0.0;
    for i in 0..600 {
        let y = fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS);
        let expected = outputs_of(&rig, x(i));
        for o in 0..5 {
            assert_eq!(
                y[o].to_bits(),
                expected[o].to_bits(),
                "{} at sample {i}: {} vs {}",
                NAMES[o],
                y[o],
                expected[o]
            );
        }
        z_peak = z_peak.max(y[3].abs());
        rig.advance(x(i), (x(i + 1) - x(i)) * FS, 1.0 / FS);
    }
    // the hysteretic spring yields (its ultimate z is A/(β+γ) = 1), so z is far from A y
    assert!(z_peak > 0.5, "peak |z| {z_peak}");
    let slope = fmu.slopes()[0];
    assert_eq!(fmu.get(slope), (x(600) - x(599)) * FS);
}

#[test]
fn illegal_calls_give_an_error_naming_the_state_and_leave_the_instance_in_error() {
    let mut fmu = instance(FS);
    // a step before initialisation; the instance is then in Error and refuses the next step
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Instantiated");
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Error");
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, FMI3_OK);
    // initialising twice
    fmu.init(&[]);
    let s = unsafe { fmi3EnterInitializationMode(fmu.c, 0, 0.0, 0.0, 0, 0.0) };
    expect_error(s, &fmu, "fmi3EnterInitializationMode is not allowed in state StepMode");
    unsafe { fmi3Reset(fmu.c) };
    // a fixed parameter in Step Mode; then neither steps nor the drive are accepted
    fmu.init(&[]);
    expect_error(fmu.set(BETA, 0.1), &fmu, "variable 'beta' (Parameter, Fixed) cannot be set in state StepMode");
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Error");
    expect_error(fmu.set(DRIVE, 0.1), &fmu, "fmi3SetFloat64 is not allowed in state Error");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    expect_error(fmu.set(OUTPUTS[3], 0.0), &fmu, "variable 'z'");
    // an inadmissible loop (γ > β) is refused when initialisation mode is left, with its reason
    unsafe { fmi3Reset(fmu.c) };
    assert_eq!(fmu.try_init(&[(GAMMA, 0.8)]), FMI3_ERROR);
    assert!(fmu.take_log().iter().any(|(_, _, m)| m.contains("beta >= |gamma|")));
    // terminated: no more steps
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    assert_eq!(unsafe { fmi3Terminate(fmu.c) }, FMI3_OK);
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Terminated");
    // after all that, a reset instance computes the plant's trajectory again
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, FMI3_OK);
    fmu.init(&[]);
    let mut rig = <BoucWen as Plant>::new();
    for i in 0..50 {
        let y = fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS);
        assert_eq!(bits(&[y]), bits(&[outputs_of(&rig, x(i)).to_vec()]), "sample {i}");
        rig.advance(x(i), (x(i + 1) - x(i)) * FS, 1.0 / FS);
    }
}

#[test]
fn fmu_state_restores_and_serialises_bit_for_bit() {
    let mut fmu = instance(FS);
    fmu.init(&[]);
    for i in 0..500 {
        fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS);
    }
    // serialised, then restored into an instance initialised as a linear rig (β = γ = 0)
    let mut other = instance(FS);
    other.init(&[(BETA, 0.0), (GAMMA, 0.0)]);
    let first = assert_fmu_state_round_trips(&mut fmu, &mut other, |i| vec![x(i)], &OUTPUTS, (500, 500));
    // the hysteretic state matters: the run after the snapshot is not what a fresh start gives
    assert!(first.iter().any(|o| o[3].abs() > 0.5));
}

#[test]
fn two_instances_do_not_interfere() {
    let xa = |i: usize| 1.5 * (0.3 * i as f64).sin();
    let xb = |i: usize| 2.0 * (0.05 * i as f64).cos();
    let linear = [(BETA, 0.0), (GAMMA, 0.0)];
    let alone = |x: &dyn Fn(usize) -> f64, params: &[(u32, f64)]| {
        let mut f = instance(FS);
        f.init(params);
        (0..800).map(|i| f.sample(&[x(i)], &[x(i + 1)], &OUTPUTS)).collect::<Vec<_>>()
    };
    let (ra, rb) = (alone(&xa, &[]), alone(&xb, &linear));
    let (mut a, mut b) = (instance(FS), instance(FS));
    a.init(&[]);
    b.init(&linear);
    let (mut ia, mut ib) = (Vec::new(), Vec::new());
    for i in 0..800 {
        ia.push(a.sample(&[xa(i)], &[xa(i + 1)], &OUTPUTS));
        ib.push(b.sample(&[xb(i)], &[xb(i + 1)], &OUTPUTS));
    }
    assert_eq!(bits(&ia), bits(&ra));
    assert_eq!(bits(&ib), bits(&rb));
    assert_ne!(ia, ib);
}

#[test]
fn hysteresis_loop_area_is_the_dissipated_energy_per_cycle() {
    let fmu = instance(4096.0);
    let one = 1i32;
    assert_eq!(unsafe { fmi3SetInt32(fmu.c, &SUBSTEPS, 1, &one, 1) }, FMI3_OK);
    common::hysteresis_loop_area_is_the_dissipated_energy_per_cycle(fmu);
}

#[test]
fn hysteretic_variable_stays_below_its_ultimate_value() {
    common::hysteretic_variable_stays_below_its_ultimate_value(instance(FS));
    // the elastic fraction is a parameter of the restoring force
    let mut fmu = instance(FS);
    fmu.init(&[(ALPHA, 1.0)]);
    fmu.sample(&[0.5], &[0.5], &OUTPUTS);
    let (y, force) = (fmu.get(OUTPUTS[0]), fmu.get(OUTPUTS[4]));
    assert_eq!(force, k() * (1.0 * y + 0.0 * fmu.get(OUTPUTS[3])));
}
