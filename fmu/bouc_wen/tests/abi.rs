//! The Bouc–Wen FMU through its exported FMI 2.0 functions, called in-process as an importer would.

use std::f64::consts::PI;
use std::ptr::null_mut;

use num_complex::Complex64;

use bouc_wen::__fmi2_exports as fmi;
#[path = "../../testkit/importer.rs"]
mod importer;
use fmi::*;
use importer::{Importer, gain_error, measured_gains, sampled_frf};

const FS: f64 = 64.0;
const DRIVE: u32 = 20;
const OUTPUTS: [u32; 5] = [30, 31, 32, 33, 34]; // y, v, a, z, restoring_force
const ALPHA: u32 = 3;
const A_BW: u32 = 4;
const BETA: u32 = 5;
const GAMMA: u32 = 6;
const SUBSTEPS: u32 = 8;
const M: f64 = 100.0;

fn k() -> f64 {
    M * (2.0 * PI).powi(2)
}

fn c() -> f64 {
    2.0 * 0.1 * (k() * M).sqrt()
}

fn instance(fs: f64) -> Importer {
    Importer::of::<bouc_wen::BoucWen>(fs, &[DRIVE])
}

/// Continuous FRF of the linear limit (β = γ = 0, so z = A y and the stiffness is
/// k_eff = k (α + (1 − α) A)) to [y, v, a − k/m, z, force]. The acceleration's direct term k/m
/// (a = (k x − c v − F)/m) is split off: its images sum to exactly k/m.
fn h_linear(f: f64, alpha: f64, a: f64) -> [Complex64; 5] {
    let w = 2.0 * PI * f;
    let jw = Complex64::new(0.0, w);
    let k_eff = k() * (alpha + (1.0 - alpha) * a);
    let y = k() / (k_eff - M * w * w + jw * c());
    // m a = k x − c v − k_eff y, minus the direct term k x.
    let a_rest = (-c() * jw * y - k_eff * y) / M;
    [y, jw * y, a_rest, a * y, k_eff * y]
}

#[test]
fn linear_limit_matches_analytic_frf() {
    // β = γ = 0 with A = 0.6, α = 0.2: k_eff = 0.68 k, resonance at 0.82 Hz.
    let (alpha, a) = (0.2, 0.6);
    let freqs = [0.05, 0.1, 0.25, 0.5, 0.7, 0.8, 0.82, 0.9, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0];
    let names = ["y", "v", "a", "z", "restoring_force"];
    let mut worst = [(0.0f64, 0.0f64); 5];
    for f in freqs {
        let mut fmu = instance(FS);
        fmu.init(&[(ALPHA, alpha), (A_BW, a), (BETA, 0.0), (GAMMA, 0.0)]);
        let g = measured_gains(&mut fmu, 0, 1, &OUTPUTS, f, 60.0);
        for (o, name) in names.iter().enumerate() {
            let mut expected = sampled_frf(|fk| h_linear(fk, alpha, a)[o], f, FS, 20_000);
            if o == 2 {
                expected += k() / M;
            }
            let (mag, phase) = gain_error(g[o], expected);
            worst[o] = (worst[o].0.max(mag), worst[o].1.max(phase));
            assert!(
                mag < 1e-6,
                "{name} at {f} Hz: |H| = {}, expected {} (rel. error {mag:e})",
                g[o].norm(),
                expected.norm()
            );
            assert!(phase < 1e-6, "{name} at {f} Hz: phase error {phase:e} rad");
        }
    }
    for (name, (m, p)) in names.iter().zip(worst) {
        println!("{name}: worst magnitude error {m:.2e}, worst phase error {p:.2e} rad");
    }
}

/// Steady-state hysteresis loop under a slow sine drive, sampled finely.
struct Cycle {
    x: Vec<f64>,
    y: Vec<f64>,
    v: Vec<f64>,
    z: Vec<f64>,
    h: f64,
}

fn steady_cycle(f: f64, amplitude: f64, fs: f64, cycles: usize) -> Cycle {
    let mut fmu = instance(fs);
    assert_eq!(fmu.set_integer(SUBSTEPS, 1), FMI2_OK);
    fmu.init(&[]);
    let per = (fs / f).round() as usize;
    let x = |i: usize| [amplitude * (2.0 * PI * i as f64 / per as f64).sin()];
    let mut cyc = Cycle { x: vec![], y: vec![], v: vec![], z: vec![], h: 1.0 / fs };
    for i in 0..=cycles * per {
        let out = fmu.sample(&x(i), &x(i + 1), &OUTPUTS);
        if i >= (cycles - 1) * per {
            cyc.x.push(x(i)[0]);
            cyc.y.push(out[0]);
            cyc.v.push(out[1]);
            cyc.z.push(out[3]);
        }
    }
    cyc
}

/// Trapezoidal ∫ f g' dt over the cycle, with g' given as samples.
fn trapezoid(f: &[f64], g: &[f64], h: f64) -> f64 {
    (1..f.len()).map(|i| 0.5 * h * (f[i - 1] * g[i - 1] + f[i] * g[i])).sum()
}

#[test]
fn hysteresis_loop_area_is_the_dissipated_energy_per_cycle() {
    // Defaults: α = 0.2, A = 1, β = γ = 0.5, n = 1. A 0.2 Hz drive (well below resonance) of
    // amplitude 1.5 yields the hysteretic spring; 10 cycles settle it to a periodic loop.
    let cyc = steady_cycle(0.2, 1.5, 4096.0, 10);
    let (k, c, alpha) = (k(), c(), 0.2);
    let n = cyc.y.len();
    assert!(
        (cyc.y[n - 1] - cyc.y[0]).abs() < 1e-9 && (cyc.z[n - 1] - cyc.z[0]).abs() < 1e-9,
        "the loop must be closed (periodic)"
    );
    let reversals = (1..n).filter(|&i| cyc.v[i - 1].signum() != cyc.v[i].signum()).count();
    assert_eq!(reversals, 2, "y must move monotonically between its extremes");

    // Energy balance over one cycle: input work = viscous + hysteretic dissipation (+ the
    // change of kinetic and elastic energy, which vanishes on a closed cycle).
    let work_in: f64 = trapezoid(&cyc.x.iter().map(|x| k * x).collect::<Vec<_>>(), &cyc.v, cyc.h);
    let viscous = trapezoid(&cyc.v.iter().map(|v| c * v).collect::<Vec<_>>(), &cyc.v, cyc.h);
    let hysteretic = (1.0 - alpha) * k * trapezoid(&cyc.z, &cyc.v, cyc.h);
    let stored = |i: usize| 0.5 * M * cyc.v[i].powi(2) + 0.5 * alpha * k * cyc.y[i].powi(2);
    let balance = work_in - viscous - hysteretic - (stored(n - 1) - stored(0));
    println!(
        "per cycle: input {work_in:.6} J, viscous {viscous:.6} J, hysteretic {hysteretic:.6} J, residual {balance:.3e} J"
    );
    assert!(hysteretic > 0.5 * work_in, "the hysteretic spring should dissipate most of the work here");
    assert!(balance.abs() < 1e-6 * work_in, "energy balance residual {balance:e} J of {work_in} J");

    // The loop area ∮ z dy depends only on the displacement amplitude Y0 (rate independence).
    // For A = 1, β = γ = 1/2, n = 1 the branches are closed-form: rising from (−Y0, −Z0), z grows
    // with slope 1 while negative, then as 1 − e^{−s}; symmetry gives Z0 = 1 − e^{−(2 Y0 − Z0)}
    // and ∮ z dy = 2 (2 Y0 − 2 Z0 − Z0²/2).
    let y_max = cyc.y.iter().cloned().fold(f64::MIN, f64::max);
    let y_min = cyc.y.iter().cloned().fold(f64::MAX, f64::min);
    assert!((y_max + y_min).abs() < 1e-6 * y_max, "loop should be symmetric: {y_min} .. {y_max}");
    let y0 = 0.5 * (y_max - y_min);
    let mut z0 = 0.5;
    for _ in 0..200 {
        z0 = 1.0 - (-(2.0 * y0 - z0)).exp();
    }
    let area = 2.0 * (2.0 * y0 - 2.0 * z0 - 0.5 * z0 * z0);
    let z_max = cyc.z.iter().cloned().fold(f64::MIN, f64::max);
    let measured = hysteretic / ((1.0 - alpha) * k);
    println!(
        "Y0 = {y0:.6} m, Z0 = {z0:.8} (measured {z_max:.8}), loop area {measured:.8} m², closed form {area:.8} m²"
    );
    assert!((z_max - z0).abs() < 1e-6, "peak z {z_max}, closed form {z0}");
    assert!((measured / area - 1.0).abs() < 1e-5, "loop area {measured}, closed form {area}");
}

#[test]
fn hysteretic_variable_stays_below_its_ultimate_value() {
    // With β ≥ |γ|, |z| never exceeds (A/(β+γ))^(1/n), here (1/0.8)^(1/2), however hard the drive.
    let mut fmu = instance(FS);
    fmu.init(&[(BETA, 0.5), (GAMMA, 0.3), (7, 2.0)]);
    let x = |i: usize| [6.0 * (2.0 * PI * 0.7 * i as f64 / FS).sin() + 2.0 * (2.0 * PI * 2.3 * i as f64 / FS).sin()];
    let z_u = (1.0f64 / 0.8).sqrt();
    let mut z_peak: f64 = 0.0;
    for i in 0..4096 {
        z_peak = z_peak.max(fmu.sample(&x(i), &x(i + 1), &OUTPUTS)[3].abs());
    }
    println!("peak |z| {z_peak:.6}, ultimate {z_u:.6}");
    assert!(z_peak < z_u && z_peak > 0.99 * z_u, "peak |z| {z_peak}, ultimate {z_u}");
}

#[test]
fn snapshot_restore_reproduces_the_run_bit_for_bit() {
    let x = |i: usize| [2.0 * (0.7 * i as f64).sin() + 0.6 * (0.13 * i as f64).cos()];
    let mut fmu = instance(FS);
    fmu.init(&[]);
    for i in 0..500 {
        fmu.sample(&x(i), &x(i + 1), &OUTPUTS);
    }
    let mut state: Fmi2FmuState = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut state) }, FMI2_OK);
    let t_snap = fmu.t;
    let first: Vec<Vec<f64>> = (500..1000).map(|i| fmu.sample(&x(i), &x(i + 1), &OUTPUTS)).collect();
    let bits = |r: &[Vec<f64>]| r.iter().flatten().map(|v| v.to_bits()).collect::<Vec<_>>();
    // The hysteretic state matters: the run after the snapshot is not what a fresh start gives.
    assert!(first.iter().any(|o| o[3].abs() > 0.5));

    // Restore in place.
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, state) }, FMI2_OK);
    fmu.t = t_snap;
    let again: Vec<Vec<f64>> = (500..1000).map(|i| fmu.sample(&x(i), &x(i + 1), &OUTPUTS)).collect();
    assert_eq!(bits(&first), bits(&again));

    // Serialize, deserialize into a fresh instance (with different parameters), continue there.
    let mut size = 0usize;
    assert_eq!(unsafe { fmi2SerializedFMUstateSize(fmu.c, state, &mut size) }, FMI2_OK);
    let mut bytes = vec![0 as Fmi2Byte; size];
    assert_eq!(unsafe { fmi2SerializeFMUstate(fmu.c, state, bytes.as_mut_ptr(), size) }, FMI2_OK);
    let mut other = instance(FS);
    other.init(&[(BETA, 0.0), (GAMMA, 0.0)]);
    let mut state2: Fmi2FmuState = null_mut();
    assert_eq!(unsafe { fmi2DeSerializeFMUstate(other.c, bytes.as_ptr(), size, &mut state2) }, FMI2_OK);
    assert_eq!(unsafe { fmi2SetFMUstate(other.c, state2) }, FMI2_OK);
    other.t = t_snap;
    let moved: Vec<Vec<f64>> = (500..1000).map(|i| other.sample(&x(i), &x(i + 1), &OUTPUTS)).collect();
    assert_eq!(bits(&first), bits(&moved));
    unsafe {
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), FMI2_OK);
        assert_eq!(fmi2FreeFMUstate(other.c, &mut state2), FMI2_OK);
        assert!(state.is_null() && state2.is_null());
    }
}

#[test]
fn default_integration_error_is_small() {
    // Default 8 substeps against 256 on a strongly yielding run.
    let run = |substeps: i32| {
        let mut fmu = instance(FS);
        assert_eq!(fmu.set_integer(SUBSTEPS, substeps), FMI2_OK);
        fmu.init(&[]);
        let x =
            |i: usize| [2.0 * (2.0 * PI * 0.9 * i as f64 / FS).sin() + 0.5 * (2.0 * PI * 4.7 * i as f64 / FS).sin()];
        (0..2048).map(|i| fmu.sample(&x(i), &x(i + 1), &OUTPUTS)).collect::<Vec<_>>()
    };
    let (coarse, fine) = (run(8), run(256));
    for (o, name) in ["y", "v", "a", "z", "restoring_force"].iter().enumerate() {
        let diff: f64 = coarse.iter().zip(&fine).map(|(a, b)| (a[o] - b[o]).powi(2)).sum::<f64>().sqrt();
        let scale: f64 = fine.iter().map(|b| b[o] * b[o]).sum::<f64>().sqrt();
        println!("{name}: relative rms integration error, 8 substeps vs 256: {:.2e}", diff / scale);
        assert!(diff / scale < 1e-5, "{name}: integration error {:e}", diff / scale);
    }
}

#[test]
fn invalid_parameters_are_refused_at_initialisation() {
    // m = 0, fn < 0, alpha > 1, A = 0, gamma > beta, beta < 0, n < 1.
    for (vr, value) in [(0, 0.0), (1, -1.0), (3, 1.5), (4, 0.0), (6, 0.8), (5, -0.5), (7, 0.5)] {
        let mut fmu = instance(FS);
        assert_eq!(fmu.try_init(&[(vr, value)]), FMI2_ERROR, "parameter {vr} = {value}");
    }
}
