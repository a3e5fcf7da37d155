//! The two-actuator FMU through its exported FMI 2.0 functions, called in-process as an importer would.

use std::f64::consts::PI;
use std::ptr::null_mut;

use num_complex::Complex64;

use two_actuator::__fmi2_exports as fmi;
mod common;
#[path = "../../testkit/fmu.rs"]
mod fmu;
#[path = "../../testkit/importer.rs"]
mod importer;
use common::{DRIVES, FS, NAMES, OUTPUTS, SUBSTEPS};
use fmi::*;
use fmu::Fmu;
use importer::{Importer, gain_error, measured_gains, sampled_frf, solve2};

// Defaults of the plant.
const MASS: f64 = 500.0;
const INERTIA: f64 = 300.0;
const A: f64 = 1.2;
const B: f64 = 1.5;
const K_F: f64 = 40_000.0;
const K_R: f64 = 50_000.0;
const C_F: f64 = 1000.0;
const C_R: f64 = 1200.0;
const P_F: f64 = 1.6;
const P_R: f64 = 1.9;

fn instance() -> Importer {
    Importer::of::<two_actuator::TwoActuator>(FS, &DRIVES)
}

fn linear() -> Vec<(u32, f64)> {
    vec![(6, 0.0), (7, 0.0)]
}

/// Continuous FRF matrix of the linear beam, outputs × drives: T (K − ω²M + jωC)⁻¹ B(jω) with
/// q = [z, θ], B(jω) = [[k_f + jωc_f, k_r + jωc_r], [a (k_f + jωc_f), −b (k_r + jωc_r)]] (the
/// corner dampers act on the deflection rate, so the drives enter through them too) and
/// T mapping q to [y_front, y_rear, heave, pitch].
fn h_linear(f: f64) -> [[Complex64; 2]; 4] {
    let w = 2.0 * PI * f;
    let jw = Complex64::new(0.0, w);
    let (zf, zr) = (K_F + jw * C_F, K_R + jw * C_R);
    let dyn_stiffness =
        [[zf + zr - w * w * MASS, A * zf - B * zr], [A * zf - B * zr, A * A * zf + B * B * zr - w * w * INERTIA]];
    let columns = [solve2(dyn_stiffness, [zf, A * zf]), solve2(dyn_stiffness, [zr, -B * zr])];
    let mut h = [[Complex64::new(0.0, 0.0); 2]; 4];
    for (j, [z, th]) in columns.into_iter().enumerate() {
        h[0][j] = z + P_F * th;
        h[1][j] = z - P_R * th;
        h[2][j] = z;
        h[3][j] = th;
    }
    h
}

#[test]
// `drive` is the input channel of measured_gains as well as an index of `worst`
#[allow(clippy::needless_range_loop)]
fn linear_limit_matches_analytic_frf_matrix() {
    // Coupled heave/pitch modes near 2.0 and 3.9 Hz; up to 20 Hz. Default 8 substeps.
    let freqs = [0.1, 0.5, 1.0, 1.5, 1.8, 2.0, 2.2, 2.5, 3.0, 3.5, 3.75, 4.0, 4.5, 5.0, 6.0, 8.0, 12.0, 20.0];
    let mut worst = [[(0.0f64, 0.0f64); 2]; 4];
    let (mut weakest_coupling, mut strongest_coupling) = (f64::MAX, 0.0f64);
    for f in freqs {
        for drive in 0..2 {
            let mut fmu = instance();
            fmu.init(&linear());
            let g = measured_gains(&mut fmu, drive, 2, &OUTPUTS, f, 60.0);
            for o in 0..4 {
                let expected = sampled_frf(|fk| h_linear(fk)[o][drive], f, FS, 20_000);
                let (mag, phase) = gain_error(g[o], expected);
                let w = &mut worst[o][drive];
                *w = (w.0.max(mag), w.1.max(phase));
                assert!(
                    mag < 1e-6,
                    "{} from drive {drive} at {f} Hz: |H| = {}, expected {} (rel. error {mag:e})",
                    NAMES[o],
                    g[o].norm(),
                    expected.norm()
                );
                assert!(phase < 1e-6, "{} from drive {drive} at {f} Hz: phase error {phase:e} rad", NAMES[o]);
            }
            // Cross-coupling: the far measurement point moves by a sizeable fraction of the near one.
            let (near, far) = if drive == 0 { (g[0], g[1]) } else { (g[1], g[0]) };
            if f <= 5.0 {
                weakest_coupling = weakest_coupling.min(far.norm() / near.norm());
                strongest_coupling = strongest_coupling.max(far.norm() / near.norm());
            }
        }
    }
    for (name, row) in NAMES.iter().zip(&worst) {
        for (d, (mag, phase)) in row.iter().enumerate() {
            println!("{name} / drive {d}: worst magnitude error {mag:.2e}, worst phase error {phase:.2e} rad");
        }
    }
    println!("cross-coupling |H_far| / |H_near| up to 5 Hz: {weakest_coupling:.3} .. {strongest_coupling:.3}");
    assert!(
        weakest_coupling > 0.02 && strongest_coupling > 0.3,
        "the channels should be coupled at every frequency, strongly at some"
    );
}

#[test]
fn constant_drives_settle_to_the_kinematic_equilibrium() {
    // Without gravity the corner forces vanish at rest, cubic terms included, so both corner
    // deflections are zero: z + a θ = u_f and z − b θ = u_r.
    let (uf, ur) = (0.08, -0.05);
    let mut fmu = instance();
    fmu.init(&[(6, 200.0), (7, 300.0)]);
    let mut last = Vec::new();
    for _ in 0..(60.0 * FS) as usize {
        last = fmu.sample(&[uf, ur], &[uf, ur], &OUTPUTS);
    }
    let theta = (uf - ur) / (A + B);
    let z = (B * uf + A * ur) / (A + B);
    let expected = [z + P_F * theta, z - P_R * theta, z, theta];
    println!("settled {last:?}, expected {expected:?}");
    for o in 0..4 {
        assert!((last[o] - expected[o]).abs() < 1e-12, "{}: {} vs {}", NAMES[o], last[o], expected[o]);
    }
}

#[test]
fn symmetric_beam_decouples_into_heave_and_pitch() {
    common::symmetric_beam_decouples_into_heave_and_pitch(instance);
}

#[test]
fn default_integration_error_is_small() {
    // Default 8 substeps against 256 with the cubic springs well engaged.
    let run = |substeps: i32| {
        let mut fmu = instance();
        assert_eq!(fmu.set_integer(SUBSTEPS, substeps), FMI2_OK);
        fmu.init(&[]);
        let x = |i: usize| {
            let t = i as f64 / FS;
            [0.1 * (2.0 * PI * 2.1 * t).sin() + 0.03 * (2.0 * PI * 6.3 * t).sin(), 0.1 * (2.0 * PI * 3.7 * t).cos()]
        };
        (0..2048).map(|i| fmu.sample(&x(i), &x(i + 1), &OUTPUTS)).collect::<Vec<_>>()
    };
    let (coarse, fine) = (run(8), run(256));
    for (o, name) in NAMES.iter().enumerate() {
        let diff: f64 = coarse.iter().zip(&fine).map(|(a, b)| (a[o] - b[o]).powi(2)).sum::<f64>().sqrt();
        let scale: f64 = fine.iter().map(|b| b[o] * b[o]).sum::<f64>().sqrt();
        println!("{name}: relative rms integration error, 8 substeps vs 256: {:.2e}", diff / scale);
        assert!(diff / scale < 1e-5, "{name}: integration error {:e}", diff / scale);
    }
}

#[test]
fn snapshot_restore_reproduces_the_run_bit_for_bit() {
    let x = |i: usize| [0.1 * (0.7 * i as f64).sin(), 0.08 * (0.29 * i as f64).cos()];
    let mut fmu = instance();
    fmu.init(&[]);
    for i in 0..300 {
        fmu.sample(&x(i), &x(i + 1), &OUTPUTS);
    }
    let mut state: Fmi2FmuState = null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut state) }, FMI2_OK);
    let t_snap = fmu.t;
    let bits = |r: &[Vec<f64>]| r.iter().flatten().map(|v| v.to_bits()).collect::<Vec<_>>();
    let first: Vec<Vec<f64>> = (300..600).map(|i| fmu.sample(&x(i), &x(i + 1), &OUTPUTS)).collect();
    assert_eq!(unsafe { fmi2SetFMUstate(fmu.c, state) }, FMI2_OK);
    fmu.t = t_snap;
    let again: Vec<Vec<f64>> = (300..600).map(|i| fmu.sample(&x(i), &x(i + 1), &OUTPUTS)).collect();
    assert_eq!(bits(&first), bits(&again));
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut state) }, FMI2_OK);
}

#[test]
fn invalid_parameters_are_refused_at_initialisation() {
    // mass = 0, inertia < 0, a < 0, k_rear = 0, softening kp_front, c_rear < 0, a = b = 0.
    for params in [
        vec![(0, 0.0)],
        vec![(1, -1.0)],
        vec![(2, -0.1)],
        vec![(5, 0.0)],
        vec![(6, -1.0)],
        vec![(9, -5.0)],
        vec![(2, 0.0), (3, 0.0)],
    ] {
        let mut fmu = instance();
        assert_eq!(fmu.try_init(&params), FMI2_ERROR, "parameters {params:?}");
    }
}
