//! Exporter behaviour that does not depend on a particular plant's physics: a panicking plant,
//! declaration rules, logging categories and the generated description.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use fmu_export::ffi::*;
use fmu_export::{Description, Var, check_declaration};

const GAIN: Var = Var::parameter("gain", 0, 2.0).tunable();
const U: Var = Var::input("u", 1, 0.0);
const Y: Var = Var::output("y", 2);

mod fragile;
use fragile::Fragile;

fmu_export::export_fmu!(Fragile);
use __fmi2_exports::*;

fn instance() -> (Fmi2Component, Box<Fmi2CallbackFunctions>) {
    let cb = Box::new(Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    });
    let guid = CString::new(Description::of::<Fragile>().unwrap().guid).unwrap();
    let c = unsafe { fmi2Instantiate(c"t".as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), null(), &*cb, 0, 0) };
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
    }
    (c, cb)
}

#[test]
fn a_panic_in_the_plant_becomes_fatal_and_the_instance_stays_dead() {
    let (c, _cb) = instance();
    let big = 1000.0;
    unsafe {
        assert_eq!(fmi2SetReal(c, &U.vr, 1, &big), FMI2_OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), FMI2_FATAL);
        // Fatal: nothing but freeing is allowed any more.
        assert_eq!(fmi2Reset(c), FMI2_ERROR);
        let mut y = 0.0;
        assert_eq!(fmi2GetReal(c, &Y.vr, 1, &mut y), FMI2_ERROR);
        fmi2FreeInstance(c);
    }
}

#[test]
fn first_order_hold_input_is_linear_over_the_step() {
    let (c, _cb) = instance();
    let (u, du, order) = (1.0, 4.0, 1);
    let mut y = 0.0;
    unsafe {
        assert_eq!(fmi2SetReal(c, &U.vr, 1, &u), FMI2_OK);
        assert_eq!(fmi2SetRealInputDerivatives(c, &U.vr, 1, &order, &du), FMI2_OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.5, 1), FMI2_OK);
        assert_eq!(fmi2GetReal(c, &Y.vr, 1, &mut y), FMI2_OK);
        // ∫0^0.5 2(1 + 4t) dt = 2(0.5 + 0.5) = 2
        assert!((y - 2.0).abs() < 1e-12, "y = {y}");
        // Order 2 is refused.
        let two = 2;
        assert_eq!(fmi2SetRealInputDerivatives(c, &U.vr, 1, &two, &du), FMI2_ERROR);
        fmi2FreeInstance(c);
    }
}

#[test]
fn a_rejected_set_changes_nothing_with_one_reference_or_many() {
    // One reference takes the exporter's single-value path, ten the general one, which keeps
    // eight positions from its check pass and looks the rest up again.
    let read_u = |c| {
        let mut u = f64::NAN;
        assert_eq!(unsafe { fmi2GetReal(c, &U.vr, 1, &mut u) }, FMI2_OK);
        u
    };
    for n in [1usize, 10] {
        let (c, _cb) = instance();
        let vrs = vec![U.vr; n];
        let ones = vec![1.0; n];
        unsafe {
            assert_eq!(fmi2SetReal(c, vrs.as_ptr(), n, ones.as_ptr()), FMI2_OK);
            let mut bad = vec![3.0; n];
            bad[n - 1] = f64::NAN;
            assert_eq!(fmi2SetReal(c, vrs.as_ptr(), n, bad.as_ptr()), FMI2_ERROR, "n = {n}");
            assert_eq!(read_u(c), 1.0, "n = {n}: a NaN among the values left u changed");
            fmi2FreeInstance(c);
        }
        // An output is not settable; placed last, nothing before it is written either.
        let (c, _cb) = instance();
        let mut mixed = vec![U.vr; n];
        mixed[n - 1] = Y.vr;
        unsafe {
            assert_eq!(fmi2SetReal(c, vrs.as_ptr(), n, ones.as_ptr()), FMI2_OK);
            let twos = vec![2.0; n];
            assert_eq!(fmi2SetReal(c, mixed.as_ptr(), n, twos.as_ptr()), FMI2_ERROR, "n = {n}");
            assert_eq!(read_u(c), 1.0, "n = {n}: a rejected output left u changed");
            fmi2FreeInstance(c);
        }
        // Input derivatives: an order other than 1 or a non-finite slope anywhere rejects all.
        for (order, slope) in [(2, 4.0), (1, f64::INFINITY)] {
            let (c, _cb) = instance();
            let (mut orders, mut slopes) = (vec![1; n], vec![4.0; n]);
            orders[n - 1] = order;
            slopes[n - 1] = slope;
            unsafe {
                assert_eq!(fmi2SetReal(c, &U.vr, 1, &1.0), FMI2_OK);
                assert_eq!(
                    fmi2SetRealInputDerivatives(c, vrs.as_ptr(), n, orders.as_ptr(), slopes.as_ptr()),
                    FMI2_ERROR
                );
                fmi2FreeInstance(c);
            }
        }
        // The slope of an output is refused, on either path.
        let (c, _cb) = instance();
        unsafe {
            let (orders, slopes) = (vec![1; n], vec![4.0; n]);
            assert_eq!(fmi2SetRealInputDerivatives(c, mixed.as_ptr(), n, orders.as_ptr(), slopes.as_ptr()), FMI2_ERROR);
            fmi2FreeInstance(c);
        }
    }
    // The slopes of ten references are all written: the step integrates the last one set.
    let (c, _cb) = instance();
    let (vrs, orders, slopes) = (vec![U.vr; 10], vec![1; 10], vec![4.0; 10]);
    let mut y = 0.0;
    unsafe {
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 10, vec![1.0; 10].as_ptr()), FMI2_OK);
        assert_eq!(fmi2SetRealInputDerivatives(c, vrs.as_ptr(), 10, orders.as_ptr(), slopes.as_ptr()), FMI2_OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.5, 1), FMI2_OK);
        assert_eq!(fmi2GetReal(c, &Y.vr, 1, &mut y), FMI2_OK);
        assert!((y - 2.0).abs() < 1e-12, "y = {y}");
        fmi2FreeInstance(c);
    }
}

#[test]
fn a_tunable_parameter_can_change_between_steps_and_variable_steps_work() {
    let (c, _cb) = instance();
    let (u, g) = (1.0, 10.0);
    let mut y = 0.0;
    unsafe {
        assert_eq!(fmi2SetReal(c, &U.vr, 1, &u), FMI2_OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), FMI2_OK);
        assert_eq!(fmi2SetReal(c, &GAIN.vr, 1, &g), FMI2_OK);
        assert_eq!(fmi2DoStep(c, 0.1, 0.3, 1), FMI2_OK);
        assert_eq!(fmi2GetReal(c, &Y.vr, 1, &mut y), FMI2_OK);
        assert!((y - (0.2 + 3.0)).abs() < 1e-12, "y = {y}");
        fmi2FreeInstance(c);
    }
}

#[test]
fn debug_logging_accepts_declared_categories_only() {
    let (c, _cb) = instance();
    fragile::check_debug_logging(|n, names| unsafe { fmi2SetDebugLogging(c, 1, n, names) }, (FMI2_OK, FMI2_ERROR));
    unsafe {
        fmi2FreeInstance(c);
    }
}

#[test]
fn description_lists_structure_and_guid_tracks_the_declaration() {
    let d = Description::of::<Fragile>().unwrap();
    assert!(d.xml.contains(r#"<ScalarVariable name="gain" valueReference="0" description="" causality="parameter" variability="tunable" initial="exact"><Real start="2.0"/>"#));
    assert!(d.xml.contains(
        r#"<Outputs>
      <Unknown index="3"/>"#
    ));
    assert!(d.xml.contains(r#"<Category name="logPhysics" description="plant messages"/>"#));
    assert!(d.xml.contains(&format!(r#"guid="{}""#, d.guid)));
    let desc = unsafe { std::ffi::CStr::from_ptr(fmu_export_model_description()) };
    assert_eq!(desc.to_str().unwrap(), d.xml);
}

#[test]
fn declaration_rules_are_enforced() {
    let mut calc_with_start = Var::output("y", 0);
    calc_with_start.start = Some(1.0);
    assert!(check_declaration(&[calc_with_start]).unwrap_err().contains("must not have a start"));
    let mut input_without_start = Var::input("u", 0, 0.0);
    input_without_start.start = None;
    assert!(check_declaration(&[input_without_start]).unwrap_err().contains("needs a start"));
    let mut continuous_param = Var::parameter("p", 0, 1.0);
    continuous_param.variability = fmu_export::Variability::Continuous;
    assert!(check_declaration(&[continuous_param]).unwrap_err().contains("not allowed"));
    assert!(
        check_declaration(&[Var::parameter("p", 0, 1.0), Var::parameter("q", 0, 1.0)])
            .unwrap_err()
            .contains("used twice")
    );
    assert!(
        check_declaration(&[Var::parameter("p", 0, 1.0), Var::output("p", 1)]).unwrap_err().contains("declared twice")
    );
    let mut approx_param = Var::parameter("p", 0, 1.0);
    approx_param.initial = Some(fmu_export::Initial::Approx);
    assert!(check_declaration(&[approx_param]).is_err());
    assert!(check_declaration(&[GAIN, U, Y]).is_ok());
}
