//! The exporter's FMI 3.0 layer on a plant that panics, and its description rules: a panic
//! returns fmi3Fatal (never unwinds into the importer) and the instance stays dead; logging
//! categories; a plant whose value references collide across types cannot be exported as 3.0.

use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmu_export::fmi3::*;
use fmu_export::{Description, Layout3, Plant, Var};

const GAIN: Var = Var::parameter("gain", 0, 2.0).tunable();
const U: Var = Var::input("u", 1, 0.0).unit("m");
const Y: Var = Var::output("y", 2).unit("m.s");

mod fragile;
use fragile::Fragile;

fmu_export::export_fmi3!(Fragile);
use __fmi3_exports::*;

type Log = Mutex<Vec<(Fmi3Status, String)>>;

unsafe extern "C" fn log_message(
    env: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    _category: Fmi3String,
    message: Fmi3String,
) {
    let text = unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned();
    unsafe { &*(env as *const Log) }.lock().unwrap().push((status, text));
}

fn instance(log: &Log) -> Fmi3Instance {
    let token = CString::new(Description::of_fmi3::<Fragile>().unwrap().guid).unwrap();
    let env = log as *const Log as Fmi3InstanceEnvironment;
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"t".as_ptr(),
            token.as_ptr(),
            null(),
            0,
            0,
            0,
            0,
            null(),
            0,
            env,
            Some(log_message),
            None,
        )
    };
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0), FMI3_OK);
        assert_eq!(fmi3ExitInitializationMode(c), FMI3_OK);
    }
    c
}

fn step(c: Fmi3Instance, t: f64, h: f64) -> Fmi3Status {
    let (mut a, mut b, mut e, mut last) = (0u8, 0u8, 0u8, 0.0);
    unsafe { fmi3DoStep(c, t, h, 1, &mut a, &mut b, &mut e, &mut last) }
}

#[test]
fn a_panic_in_the_plant_returns_fatal_and_the_instance_stays_dead() {
    let log = Log::default();
    let c = instance(&log);
    let big = 1000.0;
    unsafe {
        assert_eq!(fmi3SetFloat64(c, &U.vr, 1, &big, 1), FMI3_OK);
        assert_eq!(step(c, 0.0, 0.1), FMI3_FATAL);
        let logged = log.lock().unwrap().clone();
        assert!(
            logged
                .iter()
                .any(|(s, m)| *s == FMI3_FATAL && m.contains("fmi3DoStep: internal error (panic: input too large)")),
            "{logged:?}"
        );
        // fatal: nothing but freeing is allowed any more
        assert_eq!(fmi3Reset(c), FMI3_ERROR);
        let mut y = 0.0;
        assert_eq!(fmi3GetFloat64(c, &Y.vr, 1, &mut y, 1), FMI3_ERROR);
        fmi3FreeInstance(c);
    }
}

#[test]
fn the_slope_input_is_linear_over_the_step_and_steps_may_vary() {
    let log = Log::default();
    let c = instance(&log);
    let layout = Layout3::of(Fragile::VARIABLES).unwrap();
    let slope = layout.slope_vr(0);
    let (u, du) = (1.0, 4.0);
    let mut y = 0.0;
    unsafe {
        assert_eq!(fmi3SetFloat64(c, [U.vr, slope].as_ptr(), 2, [u, du].as_ptr(), 2), FMI3_OK);
        assert_eq!(step(c, 0.0, 0.5), FMI3_OK);
        assert_eq!(fmi3GetFloat64(c, &Y.vr, 1, &mut y, 1), FMI3_OK);
        // ∫0^0.5 2(1 + 4t) dt = 2(0.5 + 0.5) = 2
        assert!((y - 2.0).abs() < 1e-12, "y = {y}");
        // a tunable parameter between steps, then a step of another length
        let (g, zero) = (10.0, 0.0);
        assert_eq!(fmi3SetFloat64(c, &GAIN.vr, 1, &g, 1), FMI3_OK);
        assert_eq!(fmi3SetFloat64(c, &slope, 1, &zero, 1), FMI3_OK);
        assert_eq!(step(c, 0.5, 0.25), FMI3_OK);
        assert_eq!(fmi3GetFloat64(c, &Y.vr, 1, &mut y, 1), FMI3_OK);
        // u moved along its slope to 3 over the first step: 2 + 10·3·0.25
        assert!((y - 9.5).abs() < 1e-12, "y = {y}");
        fmi3FreeInstance(c);
    }
}

#[test]
fn debug_logging_accepts_declared_categories_only() {
    let log = Log::default();
    let c = instance(&log);
    fragile::check_debug_logging(|n, names| unsafe { fmi3SetDebugLogging(c, 1, n, names) }, (FMI3_OK, FMI3_ERROR));
    unsafe {
        assert!(log.lock().unwrap().iter().any(|(_, m)| m.contains("unknown log category 'logNonsense'")));
        fmi3FreeInstance(c);
    }
}

#[test]
fn model_exchange_is_refused_with_a_message() {
    let log = Log::default();
    let env = &log as *const Log as Fmi3InstanceEnvironment;
    let c =
        unsafe { fmi3InstantiateModelExchange(c"me".as_ptr(), c"x".as_ptr(), null(), 0, 0, env, Some(log_message)) };
    assert!(c.is_null());
    assert!(log.lock().unwrap()[0].1.contains("supports only Co-Simulation"));
    assert_eq!(unsafe { fmi3SetTime(null_mut(), 0.0) }, FMI3_ERROR);
}

#[test]
fn the_3_0_description_lists_time_slopes_units_and_structure() {
    let d = Description::of_fmi3::<Fragile>().unwrap();
    let exported = unsafe { CStr::from_ptr(fmu_export_model_description()) };
    assert_eq!(exported.to_str().unwrap(), d.xml);
    for part in [
        r#"<Float64 name="time" valueReference="3" description="Simulation time" causality="independent" variability="continuous" unit="s"/>"#,
        r#"<Float64 name="gain" valueReference="0" description="" causality="parameter" variability="tunable" initial="exact" start="2.0"/>"#,
        r#"<Float64 name="der(u)" valueReference="4""#,
        r#"start="0.0" derivative="1" unit="m/s"/>"#,
        r#"<Unit name="m.s"/>"#,
        r#"<Unit name="m/s"/>"#,
        r#"<Output valueReference="2"/>"#,
        r#"<InitialUnknown valueReference="2"/>"#,
        r#"<Category name="logPhysics" description="plant messages"/>"#,
        r#"hasEventMode="false""#,
        r#"providesIntermediateUpdate="false""#,
    ] {
        assert!(d.xml.contains(part), "missing {part} in\n{}", d.xml);
    }
    // a different declaration gives a different token; 2.0 and 3.0 tokens differ
    assert_ne!(d.guid, Description::of::<Fragile>().unwrap().guid);
}
