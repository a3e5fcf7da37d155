//! The Duffing FMU through its exported FMI 3.0 functions (feature `export-fmi3`), called
//! in-process as an importer would: the symbol list, the state machine and its messages, FMU
//! state, independent instances, and the first-order hold through `der(drive)`.

use std::ptr::null_mut;

use duffing::__fmi3_exports as fmi3;
mod common;
#[path = "../../testkit/fmu.rs"]
mod fmu;
#[path = "../../testkit/importer3.rs"]
mod importer3;
use common::{DRIVE, FS, KP, SUBSTEPS, Y};
use fmi3::*;
use fmu::Fmu;
use fmu_export::Plant;
use importer3::{
    Importer3, assert_exports_exactly_the_fmi3_functions, assert_fmu_state_round_trips, description, export_library,
};

fn instance() -> Importer3 {
    Importer3::of::<duffing::Duffing>(FS, &[DRIVE])
}

fn x(i: usize) -> f64 {
    (0.7 * i as f64).sin() + 0.3 * (0.13 * i as f64).cos()
}

#[test]
fn exports_exactly_the_fmi3_functions() {
    assert_exports_exactly_the_fmi3_functions(&export_library("duffing", env!("CARGO_MANIFEST_DIR")));
}

/// The drive and its slope reach the plant as FMI 2.0's fmi2SetRealInputDerivatives does: the
/// responses equal the plant struct's, advanced with the same linear drive, bit for bit.
#[test]
fn the_slope_input_is_the_first_order_hold_of_the_drive() {
    let mut fmu = instance();
    fmu.init(&[]);
    let mut plant = <duffing::Duffing as Plant>::new();
    for i in 0..2000 {
        let y = fmu.sample1(x(i), x(i + 1), Y);
        assert_eq!(y.to_bits(), plant.displacement().to_bits(), "sample {i}");
        plant.advance(x(i), (x(i + 1) - x(i)) * FS, 1.0 / FS);
    }
    // the slope reads back, the drive moved along it over the last step, the time is the FMU's
    let slope = fmu.slopes()[0];
    assert_eq!(fmu.get(slope), (x(2000) - x(1999)) * FS);
    assert_eq!(fmu.get(DRIVE), x(1999) + (x(2000) - x(1999)) * FS / FS);
    let time = description::<duffing::Duffing>().layout3.unwrap().time_vr;
    assert_eq!(fmu.get(time), 2000.0 / FS);
    assert_eq!(fmu.set(time, 1.0), FMI3_ERROR);
    assert!(fmu.take_log().iter().any(|(_, _, m)| m.contains("'time' cannot be set")));
}

#[test]
fn illegal_call_order_gives_an_error_status_and_a_log_message() {
    let mut fmu = instance();
    let expect = |status: Fmi3Status, got: Fmi3Status, fmu: &Importer3, text: &str| {
        assert_eq!(got, status, "{text}");
        let log = fmu.take_log();
        assert!(
            log.iter().any(|(s, c, m)| *s == FMI3_ERROR && c == "logStatusError" && m.contains(text)),
            "expected a logged error containing {text:?}, got {log:?}"
        );
    };
    // a step before initialisation
    let (s, _, _) = fmu.step(0.01);
    expect(FMI3_ERROR, s, &fmu, "fmi3DoStep is not allowed in state Instantiated");
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, FMI3_OK);
    // leaving initialisation mode before entering it
    expect(FMI3_ERROR, unsafe { fmi3ExitInitializationMode(fmu.c) }, &fmu, "not allowed in state Instantiated");
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, FMI3_OK);
    fmu.init(&[]);
    // initialising twice, a fixed parameter in Step Mode, an output, an unknown reference
    let s = unsafe { fmi3EnterInitializationMode(fmu.c, 0, 0.0, 0.0, 0, 0.0) };
    expect(FMI3_ERROR, s, &fmu, "fmi3EnterInitializationMode is not allowed in state StepMode");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    expect(FMI3_ERROR, fmu.set(KP, 0.4), &fmu, "variable 'kp' (Parameter, Fixed) cannot be set in state StepMode");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    expect(FMI3_ERROR, fmu.set(Y, 1.0), &fmu, "variable 'y'");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    expect(FMI3_ERROR, fmu.try_get(999).0, &fmu, "unknown Real value reference 999");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    // arrays: nValues must equal nValueReferences
    let v = [0.0; 2];
    let s = unsafe { fmi3SetFloat64(fmu.c, &DRIVE, 1, v.as_ptr(), 2) };
    expect(FMI3_ERROR, s, &fmu, "this model has no arrays");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    // types without variables, capabilities not declared
    let mut f = 0.0f32;
    expect(FMI3_ERROR, unsafe { fmi3GetFloat32(fmu.c, &Y, 1, &mut f, 1) }, &fmu, "this model has no Float32 variables");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    expect(FMI3_ERROR, unsafe { fmi3EnterEventMode(fmu.c) }, &fmu, "no event mode");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    expect(FMI3_ERROR, unsafe { fmi3EnterStepMode(fmu.c) }, &fmu, "hasEventMode");
    // Int32 is the plant's Integer: settable before initialisation only
    unsafe { fmi3Reset(fmu.c) };
    let n = 2i32;
    assert_eq!(unsafe { fmi3SetInt32(fmu.c, &SUBSTEPS, 1, &n, 1) }, FMI3_OK);
    fmu.init(&[]);
    let mut back = 0i32;
    assert_eq!(unsafe { fmi3GetInt32(fmu.c, &SUBSTEPS, 1, &mut back, 1) }, FMI3_OK);
    assert_eq!(back, 2);
    // null instance, terminated instance
    assert_eq!(unsafe { fmi3Terminate(null_mut()) }, FMI3_ERROR);
    assert_eq!(unsafe { fmi3Terminate(fmu.c) }, FMI3_OK);
    let (s, _, _) = fmu.step(0.01);
    expect(FMI3_ERROR, s, &fmu, "fmi3DoStep is not allowed in state Terminated");
    // a null output argument of fmi3DoStep
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    let mut last = 0.0;
    let s = unsafe { fmi3DoStep(fmu.c, 0.0, 0.01, 1, null_mut(), null_mut(), null_mut(), &mut last) };
    expect(FMI3_ERROR, s, &fmu, "is NULL");
}

#[test]
fn instantiation_checks_the_token_and_refuses_event_mode() {
    let token = description::<duffing::Duffing>().guid;
    let refused = |token: &str, event: bool| Importer3::try_new::<duffing::Duffing>(token, event, FS, &[DRIVE]).err();
    let log = refused("{00000000-0000-0000-0000-000000000000}", false).expect("a wrong token is refused");
    assert!(log.iter().any(|(_, _, m)| m.contains("instantiationToken mismatch")), "{log:?}");
    let log = refused(&token, true).expect("event mode is refused");
    assert!(log.iter().any(|(_, _, m)| m.contains("hasEventMode=\"false\"")), "{log:?}");
    assert!(refused(&token, false).is_none());
}

#[test]
fn fmu_state_restores_and_serialises_bit_for_bit() {
    let mut fmu = instance();
    fmu.init(&[(KP, 0.4)]);
    for i in 0..500 {
        fmu.sample1(x(i), x(i + 1), Y);
    }
    // restored into a fresh instance, not even initialised: the state carries everything
    assert_fmu_state_round_trips(&mut fmu, &mut instance(), |i| vec![x(i)], &[Y], (500, 500));
}

#[test]
fn two_instances_do_not_interfere() {
    common::two_instances_do_not_interfere(instance);
}

#[test]
fn the_description_is_the_exported_one() {
    let d = description::<duffing::Duffing>();
    let exported = unsafe { std::ffi::CStr::from_ptr(fmu_export_model_description()) };
    assert_eq!(exported.to_str().unwrap(), d.xml);
    assert!(d.xml.contains(r#"fmiVersion="3.0""#) && d.xml.contains(&format!(r#"instantiationToken="{}""#, d.guid)));
    assert!(d.xml.contains(r#"<Float64 name="der(drive)" valueReference="24""#), "{}", d.xml);
    assert!(d.xml.contains(r#"derivative="10" unit="m/s"/>"#));
    assert!(d.xml.contains(r#"<Float64 name="time" valueReference="23""#));
    assert!(d.xml.contains(r#"<Int32 name="substeps" valueReference="4""#));
    assert!(d.xml.contains(r#"<Output valueReference="22" dependencies="10"/>"#));
    assert!(d.xml.contains(r#"<InitialUnknown valueReference="20"/>"#));
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(fmi3GetVersion()) }.to_str(), Ok("3.0"));
}
