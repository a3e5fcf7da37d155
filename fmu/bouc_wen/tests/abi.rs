//! The Bouc–Wen FMU through its exported FMI 2.0 functions, called in-process as an importer would.

use std::f64::consts::PI;
use std::ptr::null_mut;

use num_complex::Complex64;

use bouc_wen::__fmi2_exports as fmi;
mod common;
#[path = "../../testkit/fmu.rs"]
mod fmu;
#[path = "../../testkit/importer.rs"]
mod importer;
use common::{A_BW, ALPHA, BETA, DRIVE, FS, GAMMA, M, OUTPUTS, SUBSTEPS, c, k};
use fmi::*;
use fmu::Fmu;
use importer::{Importer, gain_error, measured_gains, sampled_frf};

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
#[test]
fn hysteresis_loop_area_is_the_dissipated_energy_per_cycle() {
    let mut fmu = instance(4096.0);
    assert_eq!(fmu.set_integer(SUBSTEPS, 1), FMI2_OK);
    common::hysteresis_loop_area_is_the_dissipated_energy_per_cycle(fmu);
}

#[test]
fn hysteretic_variable_stays_below_its_ultimate_value() {
    common::hysteretic_variable_stays_below_its_ultimate_value(instance(FS));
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
