//! The Bouc–Wen FMU through its exported FMI 3.0 functions (feature `export-fmi3`), called
//! in-process as an importer would: the symbol list, the drive and its `der(drive)` slope against
//! the plant struct bit for bit, the state machine and its messages, FMU state (the hysteretic
//! variable included), independent instances, and the hysteresis loop's energy balance and area.

use std::f64::consts::PI;

use bouc_wen::__fmi3_exports as fmi3;
#[path = "../../testkit/importer3.rs"]
mod importer3;
use bouc_wen::BoucWen;
use fmi3::*;
use fmu_export::Plant;
use importer3::{
    Importer3, assert_exports_exactly_the_fmi3_functions, assert_fmu_state_round_trips, bits, expect_error,
    export_library,
};

const FS: f64 = 64.0;
const DRIVE: u32 = bouc_wen::DRIVE.vr;
const OUTPUTS: [u32; 5] = [bouc_wen::Y.vr, bouc_wen::V.vr, bouc_wen::A.vr, bouc_wen::Z.vr, bouc_wen::FORCE.vr];
const NAMES: [&str; 5] = ["y", "v", "a", "z", "restoring_force"];
const ALPHA: u32 = bouc_wen::ALPHA.vr;
const BETA: u32 = bouc_wen::BETA.vr;
const GAMMA: u32 = bouc_wen::GAMMA.vr;
const N_BW: u32 = bouc_wen::N_BW.vr;
const SUBSTEPS: u32 = bouc_wen::SUBSTEPS.vr;
const M: f64 = 100.0;

fn k() -> f64 {
    M * (2.0 * PI).powi(2)
}

fn c() -> f64 {
    2.0 * 0.1 * (k() * M).sqrt()
}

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

/// Trapezoidal ∫ f g dt over the samples.
fn trapezoid(f: &[f64], g: &[f64], h: f64) -> f64 {
    (1..f.len()).map(|i| 0.5 * h * (f[i - 1] * g[i - 1] + f[i] * g[i])).sum()
}

#[test]
fn hysteresis_loop_area_is_the_dissipated_energy_per_cycle() {
    // As abi.rs checks through FMI 2.0: defaults (α = 0.2, A = 1, β = γ = 0.5, n = 1), a 0.2 Hz
    // drive of amplitude 1.5 sampled at 4096 Hz with one RK4 substep (set as Int32 before
    // initialisation), the tenth cycle.
    let (fs, f, amplitude, cycles) = (4096.0, 0.2, 1.5, 10);
    let mut fmu = instance(fs);
    let one = 1i32;
    assert_eq!(unsafe { fmi3SetInt32(fmu.c, &SUBSTEPS, 1, &one, 1) }, FMI3_OK);
    fmu.init(&[]);
    let per = (fs / f).round() as usize;
    let drive = |i: usize| amplitude * (2.0 * PI * i as f64 / per as f64).sin();
    let (mut xs, mut ys, mut vs, mut zs) = (vec![], vec![], vec![], vec![]);
    for i in 0..=cycles * per {
        let out = fmu.sample(&[drive(i)], &[drive(i + 1)], &OUTPUTS);
        if i >= (cycles - 1) * per {
            xs.push(drive(i));
            ys.push(out[0]);
            vs.push(out[1]);
            zs.push(out[3]);
        }
    }
    let (h, k, c, alpha) = (1.0 / fs, k(), c(), 0.2);
    let n = ys.len();
    assert!((ys[n - 1] - ys[0]).abs() < 1e-9 && (zs[n - 1] - zs[0]).abs() < 1e-9, "the loop must be closed");
    let reversals = (1..n).filter(|&i| vs[i - 1].signum() != vs[i].signum()).count();
    assert_eq!(reversals, 2, "y must move monotonically between its extremes");

    // input work = viscous + hysteretic dissipation (+ the change of stored energy, ≈ 0)
    let work_in = trapezoid(&xs.iter().map(|x| k * x).collect::<Vec<_>>(), &vs, h);
    let viscous = trapezoid(&vs.iter().map(|v| c * v).collect::<Vec<_>>(), &vs, h);
    let hysteretic = (1.0 - alpha) * k * trapezoid(&zs, &vs, h);
    let stored = |i: usize| 0.5 * M * vs[i].powi(2) + 0.5 * alpha * k * ys[i].powi(2);
    let balance = work_in - viscous - hysteretic - (stored(n - 1) - stored(0));
    assert!(hysteretic > 0.5 * work_in, "the hysteretic spring should dissipate most of the work");
    assert!(balance.abs() < 1e-6 * work_in, "energy balance residual {balance:e} J of {work_in} J");

    // the closed form for A = 1, β = γ = 1/2, n = 1: Z0 = 1 − e^{−(2 Y0 − Z0)},
    // ∮ z dy = 2 (2 Y0 − 2 Z0 − Z0²/2)
    let y_max = ys.iter().cloned().fold(f64::MIN, f64::max);
    let y_min = ys.iter().cloned().fold(f64::MAX, f64::min);
    assert!((y_max + y_min).abs() < 1e-6 * y_max, "loop should be symmetric: {y_min} .. {y_max}");
    let y0 = 0.5 * (y_max - y_min);
    let mut z0 = 0.5;
    for _ in 0..200 {
        z0 = 1.0 - (-(2.0 * y0 - z0)).exp();
    }
    let area = 2.0 * (2.0 * y0 - 2.0 * z0 - 0.5 * z0 * z0);
    let z_max = zs.iter().cloned().fold(f64::MIN, f64::max);
    let measured = hysteretic / ((1.0 - alpha) * k);
    assert!((z_max - z0).abs() < 1e-6, "peak z {z_max}, closed form {z0}");
    assert!((measured / area - 1.0).abs() < 1e-5, "loop area {measured}, closed form {area}");
}

#[test]
fn hysteretic_variable_stays_below_its_ultimate_value() {
    // With β ≥ |γ|, |z| never exceeds (A/(β+γ))^(1/n), here (1/0.8)^(1/2), however hard the drive.
    let mut fmu = instance(FS);
    fmu.init(&[(BETA, 0.5), (GAMMA, 0.3), (N_BW, 2.0)]);
    let x = |i: usize| 6.0 * (2.0 * PI * 0.7 * i as f64 / FS).sin() + 2.0 * (2.0 * PI * 2.3 * i as f64 / FS).sin();
    let z_u = (1.0f64 / 0.8).sqrt();
    let z_peak = (0..4096).map(|i| fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS)[3].abs()).fold(0.0, f64::max);
    assert!(z_peak < z_u && z_peak > 0.99 * z_u, "peak |z| {z_peak}, ultimate {z_u}");
    // the elastic fraction is a parameter of the restoring force
    let mut fmu = instance(FS);
    fmu.init(&[(ALPHA, 1.0)]);
    fmu.sample(&[0.5], &[0.5], &OUTPUTS);
    let (y, force) = (fmu.get(OUTPUTS[0]), fmu.get(OUTPUTS[4]));
    assert_eq!(force, k() * (1.0 * y + 0.0 * fmu.get(OUTPUTS[3])));
}
