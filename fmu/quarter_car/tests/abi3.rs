//! The quarter-car FMU through its exported FMI 3.0 functions (feature `export-fmi3`), called
//! in-process as an importer would: the symbol list, the road and its `der(road)` slope against
//! the plant struct bit for bit, the state machine and its messages, FMU state, independent
//! instances, the bump stop under a road step and the tyre's direct feedthrough.

use quarter_car::__fmi3_exports as fmi3;
mod common;
#[path = "../../testkit/fmu.rs"]
mod fmu;
#[path = "../../testkit/importer3.rs"]
mod importer3;
use common::{FS, OUTPUTS, ROAD};
use fmi3::*;
use fmu::Fmu;
use fmu_export::Plant;
use importer3::{
    Importer3, assert_exports_exactly_the_fmi3_functions, assert_fmu_state_round_trips, bits, expect_error,
    export_library,
};
use quarter_car::QuarterCar;

const NAMES: [&str; 5] = ["body_acc", "travel", "body_disp", "wheel_disp", "wheel_acc"];
const K_S: u32 = quarter_car::K_S.vr;
const C_REBOUND: u32 = quarter_car::C_REBOUND.vr;
const C_BUMP: u32 = quarter_car::C_BUMP.vr;
const V_KNEE: u32 = quarter_car::V_KNEE.vr;
const BUMP_GAP: u32 = quarter_car::BUMP_GAP.vr;
const SUBSTEPS: u32 = quarter_car::SUBSTEPS.vr;

fn instance() -> Importer3 {
    Importer3::of::<QuarterCar>(FS, &[ROAD])
}

/// A deterministic rough road that works the damper knee and reaches the bump stop.
fn x(i: usize) -> f64 {
    let t = i as f64;
    0.05 * (0.7 * t).sin() + 0.03 * (0.13 * t).cos() + 0.01 * (1.9 * t).sin()
}

/// The five outputs of the plant struct with the road at `road`, as its `outputs` computes them.
fn outputs_of(car: &QuarterCar, road: f64) -> [f64; 5] {
    let s = car.state();
    let (a_s, a_u) = car.parameters().accelerations(&s, road);
    [a_s, s[0] - s[2], s[0], s[2], a_u]
}

#[test]
fn exports_exactly_the_fmi3_functions() {
    assert_exports_exactly_the_fmi3_functions(&export_library("quarter_car", env!("CARGO_MANIFEST_DIR")));
}

/// The road and its slope reach the plant as FMI 2.0's fmi2SetRealInputDerivatives does: the
/// five responses equal the plant struct's, advanced with the same linear road, bit for bit.
#[test]
fn the_road_and_its_slope_give_the_plant_structs_responses_bit_for_bit() {
    let mut fmu = instance();
    fmu.init(&[]);
    let mut car = <QuarterCar as Plant>::new();
    let (mut compression, mut rate): (f64, f64) = (0.0, 0.0);
    let mut prev = 0.0;
    for i in 0..600 {
        let y = fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS);
        let expected = outputs_of(&car, x(i));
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
        compression = compression.max(-y[1]);
        rate = rate.max(((y[1] - prev) * FS).abs());
        prev = y[1];
        car.advance(x(i), (x(i + 1) - x(i)) * FS, 1.0 / FS);
    }
    // the nonlinear parts take part in the comparison: bump stop (gap 0.05 m) and knee (0.25 m/s)
    assert!(compression > 0.05 && rate > 0.25, "compression {compression}, travel rate {rate}");
    let slope = fmu.slopes()[0];
    assert_eq!(fmu.get(slope), (x(600) - x(599)) * FS);
}

#[test]
fn illegal_calls_give_an_error_naming_the_state_and_leave_the_instance_in_error() {
    let mut fmu = instance();
    // a step before initialisation; the instance is then in Error and refuses the next step
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Instantiated");
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Error");
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, FMI3_OK);
    // leaving initialisation mode before entering it
    expect_error(unsafe { fmi3ExitInitializationMode(fmu.c) }, &fmu, "not allowed in state Instantiated");
    unsafe { fmi3Reset(fmu.c) };
    // a fixed parameter in Step Mode; then neither steps nor the road are accepted
    fmu.init(&[]);
    expect_error(fmu.set(K_S, 25_000.0), &fmu, "variable 'k_s' (Parameter, Fixed) cannot be set in state StepMode");
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Error");
    expect_error(fmu.set(ROAD, 0.01), &fmu, "fmi3SetFloat64 is not allowed in state Error");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    let n = 8i32;
    let s = unsafe { fmi3SetInt32(fmu.c, &SUBSTEPS, 1, &n, 1) };
    expect_error(s, &fmu, "variable 'substeps' (Parameter, Fixed) cannot be set in state StepMode");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    expect_error(fmu.set(OUTPUTS[4], 0.0), &fmu, "variable 'wheel_acc'");
    // an invalid parameter is refused when initialisation mode is left, with its name
    unsafe { fmi3Reset(fmu.c) };
    assert_eq!(fmu.try_init(&[(V_KNEE, 0.0)]), FMI3_ERROR);
    assert!(fmu.take_log().iter().any(|(_, _, m)| m.contains("v_knee")));
    // terminated: no more steps
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    assert_eq!(unsafe { fmi3Terminate(fmu.c) }, FMI3_OK);
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Terminated");
    // after all that, a reset instance computes the plant's trajectory again
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, FMI3_OK);
    fmu.init(&[]);
    let mut car = <QuarterCar as Plant>::new();
    for i in 0..50 {
        let y = fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS);
        assert_eq!(bits(&[y]), bits(&[outputs_of(&car, x(i)).to_vec()]), "sample {i}");
        car.advance(x(i), (x(i + 1) - x(i)) * FS, 1.0 / FS);
    }
}

#[test]
fn fmu_state_restores_and_serialises_bit_for_bit() {
    let mut fmu = instance();
    fmu.init(&[]);
    for i in 0..300 {
        fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS);
    }
    // serialised, then restored into an instance initialised with a linear damper
    let mut other = instance();
    other.init(&[(C_REBOUND, 1500.0), (C_BUMP, 1500.0), (V_KNEE, 1e9), (BUMP_GAP, 1e9)]);
    assert_fmu_state_round_trips(&mut fmu, &mut other, |i| vec![x(i)], &OUTPUTS, (300, 300));
}

#[test]
fn two_instances_do_not_interfere() {
    let xa = |i: usize| 0.04 * (0.3 * i as f64).sin();
    let xb = |i: usize| 0.08 * (0.05 * i as f64).cos();
    let linear = [(C_REBOUND, 1500.0), (C_BUMP, 1500.0), (V_KNEE, 1e9), (BUMP_GAP, 1e9)];
    let alone = |x: &dyn Fn(usize) -> f64, params: &[(u32, f64)]| {
        let mut f = instance();
        f.init(params);
        (0..600).map(|i| f.sample(&[x(i)], &[x(i + 1)], &OUTPUTS)).collect::<Vec<_>>()
    };
    let (ra, rb) = (alone(&xa, &[]), alone(&xb, &linear));
    let (mut a, mut b) = (instance(), instance());
    a.init(&[]);
    b.init(&linear);
    let (mut ia, mut ib) = (Vec::new(), Vec::new());
    for i in 0..600 {
        ia.push(a.sample(&[xa(i)], &[xa(i + 1)], &OUTPUTS));
        ib.push(b.sample(&[xb(i)], &[xb(i + 1)], &OUTPUTS));
    }
    assert_eq!(bits(&ia), bits(&ra));
    assert_eq!(bits(&ib), bits(&rb));
    assert_ne!(ia, ib);
}

#[test]
fn a_road_step_hits_the_bump_stop_and_settles_on_the_offset() {
    common::a_road_step_hits_the_bump_stop_and_settles_on_the_offset(instance());
}

#[test]
fn the_wheel_acceleration_feeds_the_road_through_and_the_body_acceleration_does_not() {
    common::the_wheel_acceleration_feeds_the_road_through_and_the_body_acceleration_does_not(instance(), x);
}
