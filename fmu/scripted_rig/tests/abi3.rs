//! The scripted-rig FMU through its exported FMI 3.0 functions (feature `export-fmi3`), called
//! in-process as an importer would, with the resource path (FMI 3.0: a native directory path,
//! not a URI) pointing at a `resources/` directory: the symbol list, the restoring law loaded
//! through that path, the drive and its `der(drive)` slope against the plant struct bit for bit,
//! the state machine and its messages (script errors included), FMU state, independent
//! instances with different laws, and the static deflection of the scripted cubic.

use std::path::Path;

use fmu_export::{Io, Plant};
use scripted_rig::{Law, ScriptedRig};

use scripted_rig::__fmi3_exports as fmi3;
mod common;
#[path = "../../testkit/fmu.rs"]
mod fmu;
#[path = "../../testkit/importer3.rs"]
mod importer3;
use common::{DRIVE, FS, OUTPUTS, P1, P2, P3, P4, SUBSTEPS, Y, resources_with, shipped_resources};
use fmi3::*;
use fmu::Fmu;
use importer3::{
    Importer3, assert_exports_exactly_the_fmi3_functions, assert_fmu_state_round_trips, bits, expect_error,
    export_library,
};

const M: u32 = scripted_rig::M.vr;
const NAMES: [&str; 3] = ["y", "v", "a"];

/// What the FMU logged on a refused instantiation: (status, category, message).
type Messages = Vec<(Fmi3Status, String, String)>;

fn try_instance(resources: Option<&Path>) -> Result<Importer3, Messages> {
    Importer3::with_resources::<ScriptedRig>(resources, FS, &[DRIVE])
}

fn instance(resources: &Path) -> Importer3 {
    try_instance(Some(resources)).unwrap_or_else(|log| panic!("instantiation failed: {log:?}"))
}

/// A deterministic drive that reaches well into the cubic.
fn x(i: usize) -> f64 {
    1.5 * (0.7 * i as f64).sin() + 0.5 * (0.13 * i as f64).cos()
}

/// The nonlinear cubic the tests give the shipped law.
const CUBIC: [(u32, f64); 4] = [(P1, 0.0), (P2, -0.1), (P3, 0.02), (P4, 0.4)];

/// The plant struct with the law of `resources` and the parameters `params`, initialised as the
/// FMU initialises it; and the law compiled once more, to compute g(y) for the acceleration.
fn plant(resources: &Path, params: &[(u32, f64)]) -> (ScriptedRig, Law) {
    let mut rig = ScriptedRig::new();
    rig.load_resources(Some(resources)).expect("the law compiles");
    let mut io = Io::new(ScriptedRig::VARIABLES);
    for &(vr, v) in params {
        let var = *ScriptedRig::VARIABLES.iter().find(|var| var.vr == vr).unwrap();
        io.set(var, v);
    }
    rig.initialize(&io).expect("initialises");
    let file = resources.join(scripted_rig::LAW_FILE);
    let mut law = Law::compile(&std::fs::read_to_string(&file).unwrap(), "check").unwrap();
    let p = |vr| params.iter().find(|(r, _)| *r == vr).map_or(0.0, |(_, v)| *v);
    law.set_parameters([p(P1), p(P2), p(P3), p(P4)]);
    (rig, law)
}

/// The outputs of the plant struct with the drive at `x`, as its `outputs` computes them.
fn outputs_of(rig: &ScriptedRig, law: &mut Law, x: f64) -> [f64; 3] {
    let (y, v) = (rig.displacement(), rig.velocity());
    [y, v, rig.coefficients().acceleration(y, law.eval(y).unwrap(), v, x)]
}

#[test]
fn exports_exactly_the_fmi3_functions() {
    assert_exports_exactly_the_fmi3_functions(&export_library("scripted_rig", env!("CARGO_MANIFEST_DIR")));
}

/// The shipped law, loaded through the 3.0 resource path, and the drive with its slope give
/// the responses of the plant struct that loaded the same law natively, bit for bit.
#[test]
fn the_shipped_law_and_the_slope_input_give_the_plant_structs_responses_bit_for_bit() {
    let res = shipped_resources();
    let mut fmu = instance(&res);
    fmu.init(&CUBIC);
    let (mut rig, mut law) = plant(&res, &CUBIC);
    let mut peak: f64 = 0.0;
    for i in 0..600 {
        let y = fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS);
        let expected = outputs_of(&rig, &mut law, x(i));
        for o in 0..3 {
            assert_eq!(
                y[o].to_bits(),
                expected[o].to_bits(),
                "{} at sample {i}: {} vs {}",
                NAMES[o],
                y[o],
                expected[o]
            );
        }
        peak = peak.max(y[0].abs());
        rig.advance(x(i), (x(i + 1) - x(i)) * FS, 1.0 / FS).unwrap();
    }
    // far enough into the cubic that the law changes the response: 0.4 y³ against y
    assert!(peak > 0.5, "peak |y| {peak}");
    let (mut linear, mut linear_law) = plant(&res, &[]);
    for i in 0..600 {
        linear.advance(x(i), (x(i + 1) - x(i)) * FS, 1.0 / FS).unwrap();
    }
    assert!((outputs_of(&linear, &mut linear_law, x(600))[0] - fmu.get(Y)).abs() > 1e-3);
    let slope = fmu.slopes()[0];
    assert_eq!(fmu.get(slope), (x(600) - x(599)) * FS);
}

#[test]
fn the_law_comes_from_the_resource_path_and_its_errors_fail_instantiation() {
    // No resource path at all: refused, and the message says why.
    let log = try_instance(None).err().expect("refused without resources");
    assert!(log.iter().any(|(s, _, m)| *s == FMI3_ERROR && m.contains("gave no resource location")), "{log:?}");
    // A directory without the law.
    let empty = tempfile::tempdir().unwrap();
    let log = try_instance(Some(empty.path())).err().expect("refused without the law");
    assert!(log.iter().any(|(_, _, m)| m.contains("loading resources") && m.contains("restoring.rhai")), "{log:?}");
    // A syntax error: file, line, and the source line with a caret.
    let broken = resources_with("// restoring law\nfn g(y) {\n    y * * 2.0\n}\n");
    let log = try_instance(Some(broken.path())).err().expect("a broken law is refused");
    let file = broken.path().join("restoring.rhai").display().to_string();
    assert!(log.iter().any(|(_, _, m)| m.contains(&format!("{file}:3:")) && m.contains("y * * 2.0")), "{log:?}");
    // A law without `fn g(y)`.
    let log = try_instance(Some(resources_with("fn h(y) { y }").path())).err().expect("refused without g");
    assert!(log.iter().any(|(_, _, m)| m.contains("must define `fn g(y)`")), "{log:?}");
    // A law of our own is the one the FMU runs: g(y) = 0.5 y makes the static gain 1/1.5.
    let half = resources_with("fn g(y) { 0.5 * y }");
    let mut fmu = instance(half.path());
    fmu.init(&[]);
    let mut y = 0.0;
    for _ in 0..(50.0 * FS) as usize {
        y = fmu.sample1(0.9, 0.9, Y);
    }
    assert!((y - 0.6).abs() < 1e-9, "static deflection {y}, expected 0.6");
}

#[test]
fn illegal_calls_and_script_errors_give_an_error_naming_the_state() {
    let res = shipped_resources();
    let mut fmu = instance(&res);
    // a step before initialisation; the instance is then in Error and refuses the next step
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Instantiated");
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Error");
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, FMI3_OK);
    // a fixed parameter in Step Mode, then no more steps or inputs
    fmu.init(&[]);
    expect_error(fmu.set(P4, 0.3), &fmu, "variable 'p4' (Parameter, Fixed) cannot be set in state StepMode");
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Error");
    expect_error(fmu.set(DRIVE, 0.1), &fmu, "fmi3SetFloat64 is not allowed in state Error");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    let n = 4i32;
    let s = unsafe { fmi3SetInt32(fmu.c, &SUBSTEPS, 1, &n, 1) };
    expect_error(s, &fmu, "variable 'substeps' (Parameter, Fixed) cannot be set in state StepMode");
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&[]);
    expect_error(fmu.set(Y, 0.0), &fmu, "variable 'y'");
    unsafe { fmi3Reset(fmu.c) };
    assert_eq!(fmu.try_init(&[(M, 0.0)]), FMI3_ERROR);
    assert!(fmu.take_log().iter().any(|(_, _, m)| m.contains("parameter m must be positive")));

    // reset keeps the law: the same run twice, equal to the plant struct's
    let run = |fmu: &mut Importer3| (0..300).map(|i| fmu.sample1(x(i), x(i + 1), Y)).collect::<Vec<_>>();
    unsafe { fmi3Reset(fmu.c) };
    fmu.init(&CUBIC);
    let first = run(&mut fmu);
    assert_eq!(unsafe { fmi3Reset(fmu.c) }, FMI3_OK);
    fmu.init(&CUBIC);
    assert_eq!(run(&mut fmu), first);
    let (mut rig, _) = plant(&res, &CUBIC);
    for (i, y) in first.iter().enumerate() {
        assert_eq!(y.to_bits(), rig.displacement().to_bits(), "sample {i}");
        rig.advance(x(i), (x(i + 1) - x(i)) * FS, 1.0 / FS).unwrap();
    }

    // a law that throws during a step (for y > 0.5): fmi3DoStep fails with the script's
    // message, and the instance is in Error
    let throwing = resources_with("fn g(y) { if y > 0.5 { throw \"too far\"; } 0.0 }");
    let mut fmu = instance(throwing.path());
    fmu.init(&[]);
    assert_eq!(fmu.set(DRIVE, 2.0), FMI3_OK);
    let status = (0..200).map(|_| fmu.step(1.0 / FS).0).find(|s| *s != FMI3_OK);
    assert_eq!(status, Some(FMI3_ERROR));
    assert!(fmu.take_log().iter().any(|(s, _, m)| *s == FMI3_ERROR && m.contains("too far")));
    expect_error(fmu.step(1.0 / FS).0, &fmu, "fmi3DoStep is not allowed in state Error");
}

#[test]
fn fmu_state_restores_and_serialises_bit_for_bit() {
    let res = shipped_resources();
    let mut fmu = instance(&res);
    fmu.init(&CUBIC);
    for i in 0..300 {
        fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS);
    }
    // serialised, then restored into an instance with the linear law's parameters: the state
    // carries p1..p4 into its law
    let mut other = instance(&res);
    other.init(&[]);
    assert_fmu_state_round_trips(&mut fmu, &mut other, |i| vec![x(i)], &OUTPUTS, (300, 300));
}

#[test]
fn two_instances_with_different_laws_do_not_interfere() {
    let linear = resources_with("fn g(y) { 0 }");
    let (shipped, linear) = (shipped_resources(), linear.path().to_path_buf());
    let xa = |i: usize| 1.5 * (0.3 * i as f64).sin();
    let xb = |i: usize| 2.0 * (0.05 * i as f64).cos();
    let alone = |res: &Path, x: &dyn Fn(usize) -> f64, params: &[(u32, f64)]| {
        let mut f = instance(res);
        f.init(params);
        (0..800).map(|i| f.sample(&[x(i)], &[x(i + 1)], &OUTPUTS)).collect::<Vec<_>>()
    };
    let (ra, rb) = (alone(&shipped, &xa, &CUBIC), alone(&linear, &xb, &CUBIC));
    let (mut a, mut b) = (instance(&shipped), instance(&linear));
    a.init(&CUBIC);
    b.init(&CUBIC);
    let (mut ia, mut ib) = (Vec::new(), Vec::new());
    for i in 0..800 {
        ia.push(a.sample(&[xa(i)], &[xa(i + 1)], &OUTPUTS));
        ib.push(b.sample(&[xb(i)], &[xb(i + 1)], &OUTPUTS));
    }
    assert_eq!(bits(&ia), bits(&ra));
    assert_eq!(bits(&ib), bits(&rb));
    // the same drive through the two laws differs: each instance runs its own script
    assert_ne!(alone(&shipped, &xa, &CUBIC), alone(&linear, &xa, &CUBIC));
}

#[test]
fn constant_drive_settles_at_the_static_deflection_of_the_script() {
    common::constant_drive_settles_at_the_static_deflection(|| instance(&shipped_resources()));
    // the linear rig would settle on the drive itself: the script made the difference
    assert!((common::static_root(1.5, [0.05, 0.1, 0.02, 0.4]) - 1.5).abs() > 0.1);
}
