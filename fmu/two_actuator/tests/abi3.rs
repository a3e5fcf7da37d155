//! The two-actuator FMU through its exported FMI 3.0 functions (feature `export-fmi3`), called
//! in-process as an importer would: the symbol list, both drives and both `der(drive_*)` slopes
//! against the plant struct bit for bit, the state machine and its messages, FMU state,
//! independent instances, and the symmetric beam's heave/pitch decoupling.

use two_actuator::__fmi3_exports as fmi3;
mod common;
#[path = "../../testkit/fmu.rs"]
mod fmu;
#[path = "../../testkit/importer3.rs"]
mod importer3;
use common::{DRIVES, FS, NAMES, OUTPUTS, SUBSTEPS};
use fmi3::*;
use fmu::Fmu;
use fmu_export::Plant;
use importer3::{
    Importer3, assert_exports_exactly_the_fmi3_functions, assert_fmu_state_round_trips, bits, expect_error,
    export_library,
};
use two_actuator::TwoActuator;

const MASS: u32 = two_actuator::MASS.vr;
const KP_FRONT: u32 = two_actuator::KP_FRONT.vr;
const KP_REAR: u32 = two_actuator::KP_REAR.vr;

fn instance() -> Importer3 {
    Importer3::of::<TwoActuator>(FS, &DRIVES)
}

/// A deterministic drive that moves the two actuators differently (the cubic springs engaged).
fn x(i: usize) -> [f64; 2] {
    let t = i as f64;
    [0.1 * (0.7 * t).sin() + 0.03 * (0.13 * t).cos(), 0.08 * (0.29 * t).cos() - 0.02 * (1.1 * t).sin()]
}

/// The four outputs of the plant struct, as its `outputs` computes them.
fn outputs_of(plant: &TwoActuator) -> [f64; 4] {
    let (s, p) = (plant.state(), plant.parameters());
    [s[0] + p.p_front * s[2], s[0] - p.p_rear * s[2], s[0], s[2]]
}

#[test]
fn exports_exactly_the_fmi3_functions() {
    assert_exports_exactly_the_fmi3_functions(&export_library("two_actuator", env!("CARGO_MANIFEST_DIR")));
}

/// Both drives and both slopes reach the plant as FMI 2.0's fmi2SetRealInputDerivatives does:
/// the four responses equal the plant struct's, advanced with the same linear drives, bit for bit.
#[test]
fn both_drives_and_slopes_give_the_plant_structs_responses_bit_for_bit() {
    let mut fmu = instance();
    fmu.init(&[]);
    let mut plant = <TwoActuator as Plant>::new();
    let mut peak = [0.0f64; 4];
    for i in 0..400 {
        let y = fmu.sample(&x(i), &x(i + 1), &OUTPUTS);
        let expected = outputs_of(&plant);
        for o in 0..4 {
            assert_eq!(
                y[o].to_bits(),
                expected[o].to_bits(),
                "{} at sample {i}: {} vs {}",
                NAMES[o],
                y[o],
                expected[o]
            );
            peak[o] = peak[o].max(y[o].abs());
        }
        let (x0, x1) = (x(i), x(i + 1));
        plant.advance(x0, [(x1[0] - x0[0]) * FS, (x1[1] - x0[1]) * FS], 1.0 / FS);
    }
    // the comparison is not of two resting beams
    assert!(peak.iter().all(|&p| p > 1e-3), "peaks {peak:?}");
    // each slope reads back as the one set for its own drive
    let slopes = fmu.slopes().to_vec();
    assert_eq!(slopes.len(), 2);
    assert_ne!(slopes[0], slopes[1]);
    for (k, &slope) in slopes.iter().enumerate() {
        assert_eq!(fmu.get(slope), (x(400)[k] - x(399)[k]) * FS, "slope of drive {k}");
    }
}

#[test]
fn illegal_calls_give_an_error_naming_the_state_and_leave_the_instance_in_error() {
    let mut fmu = instance();
    // a step before initialisation; the instance is then in Error and refuses the next step
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Instantiated");
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Error");
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, FMI3_OK);
    // a fixed parameter in Step Mode; then neither steps nor inputs are accepted
    fmu.init(&[]);
    expect_error(fmu.set(MASS, 400.0), &fmu, "variable 'mass' (Parameter, Fixed) cannot be set in state StepMode");
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Error");
    expect_error(fmu.set(DRIVES[1], 0.1), &fmu, "fmi3SetFloat64 is not allowed in state Error");
    unsafe { fmi3Reset(fmu.c) };
    // the Int32 substeps likewise, and an output
    fmu.init(&[]);
    let n = 4i32;
    let s = unsafe { fmi3SetInt32(fmu.c, &SUBSTEPS, 1, &n, 1) };
    expect_error(s, &fmu, "variable 'substeps' (Parameter, Fixed) cannot be set in state StepMode");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    expect_error(fmu.set(OUTPUTS[3], 0.0), &fmu, "variable 'pitch'");
    // terminated: no more steps
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    assert_eq!(unsafe { fmi3Terminate(fmu.c) }, FMI3_OK);
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Terminated");
    // after all that, a reset instance computes the plant's trajectory again
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, FMI3_OK);
    fmu.init(&[]);
    let mut plant = <TwoActuator as Plant>::new();
    for i in 0..50 {
        let y = fmu.sample(&x(i), &x(i + 1), &OUTPUTS);
        assert_eq!(bits(&[y]), bits(&[outputs_of(&plant).to_vec()]), "sample {i}");
        let (x0, x1) = (x(i), x(i + 1));
        plant.advance(x0, [(x1[0] - x0[0]) * FS, (x1[1] - x0[1]) * FS], 1.0 / FS);
    }
}

#[test]
fn fmu_state_restores_and_serialises_bit_for_bit() {
    let mut fmu = instance();
    fmu.init(&[]);
    for i in 0..300 {
        fmu.sample(&x(i), &x(i + 1), &OUTPUTS);
    }
    // serialised, then restored into an instance initialised with other parameters
    let mut other = instance();
    other.init(&[(KP_FRONT, 0.0), (KP_REAR, 0.0)]);
    assert_fmu_state_round_trips(&mut fmu, &mut other, |i| x(i).to_vec(), &OUTPUTS, (300, 300));
}

#[test]
fn two_instances_do_not_interfere() {
    let xa = |i: usize| [0.1 * (0.3 * i as f64).sin(), 0.0];
    let xb = |i: usize| [0.05 * (0.05 * i as f64).cos(), -0.1 * (0.4 * i as f64).sin()];
    let linear = [(KP_FRONT, 0.0), (KP_REAR, 0.0)];
    let alone = |x: &dyn Fn(usize) -> [f64; 2], params: &[(u32, f64)]| {
        let mut f = instance();
        f.init(params);
        (0..600).map(|i| f.sample(&x(i), &x(i + 1), &OUTPUTS)).collect::<Vec<_>>()
    };
    let (ra, rb) = (alone(&xa, &[]), alone(&xb, &linear));
    let (mut a, mut b) = (instance(), instance());
    a.init(&[]);
    b.init(&linear);
    let (mut ia, mut ib) = (Vec::new(), Vec::new());
    for i in 0..600 {
        ia.push(a.sample(&xa(i), &xa(i + 1), &OUTPUTS));
        ib.push(b.sample(&xb(i), &xb(i + 1), &OUTPUTS));
    }
    assert_eq!(bits(&ia), bits(&ra));
    assert_eq!(bits(&ib), bits(&rb));
    assert_ne!(ia, ib);
}

#[test]
fn symmetric_beam_decouples_into_heave_and_pitch() {
    common::symmetric_beam_decouples_into_heave_and_pitch(instance);
    // the default (asymmetric) beam pitches under in-phase drives: the check above can fail
    let x = common::symmetric_drive;
    let mut fmu = instance();
    fmu.init(&[]);
    let pitch: f64 =
        (0..256).map(|i| fmu.sample(&[x(i), x(i)], &[x(i + 1), x(i + 1)], &OUTPUTS)[3].abs()).fold(0.0, f64::max);
    assert!(pitch > 1e-3, "asymmetric beam pitch {pitch}");
}
