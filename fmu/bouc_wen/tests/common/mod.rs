//! The Bouc–Wen checks that `abi.rs` (FMI 2.0) and `abi3.rs` (FMI 3.0) run alike, through either
//! test importer ([`Fmu`]).
#![allow(dead_code)]

use std::f64::consts::PI;

use super::fmu::Fmu;

pub const FS: f64 = 64.0;
pub const DRIVE: u32 = bouc_wen::DRIVE.vr;
pub const OUTPUTS: [u32; 5] = [bouc_wen::Y.vr, bouc_wen::V.vr, bouc_wen::A.vr, bouc_wen::Z.vr, bouc_wen::FORCE.vr];
pub const ALPHA: u32 = bouc_wen::ALPHA.vr;
pub const A_BW: u32 = bouc_wen::A_BW.vr;
pub const BETA: u32 = bouc_wen::BETA.vr;
pub const GAMMA: u32 = bouc_wen::GAMMA.vr;
pub const N_BW: u32 = bouc_wen::N_BW.vr;
pub const SUBSTEPS: u32 = bouc_wen::SUBSTEPS.vr;
pub const M: f64 = 100.0;

pub fn k() -> f64 {
    M * (2.0 * PI).powi(2)
}

pub fn c() -> f64 {
    2.0 * 0.1 * (k() * M).sqrt()
}

/// Trapezoidal ∫ f g dt over the samples.
fn trapezoid(f: &[f64], g: &[f64], h: f64) -> f64 {
    (1..f.len()).map(|i| 0.5 * h * (f[i - 1] * g[i - 1] + f[i] * g[i])).sum()
}

/// Defaults: α = 0.2, A = 1, β = γ = 0.5, n = 1. A 0.2 Hz drive (well below resonance) of
/// amplitude 1.5 yields the hysteretic spring; 10 cycles settle it to a periodic loop. `fmu` is
/// sampled at 4096 Hz with one RK4 substep (set by the caller, before initialisation).
pub fn hysteresis_loop_area_is_the_dissipated_energy_per_cycle(mut fmu: impl Fmu) {
    let (fs, f, amplitude, cycles): (f64, f64, f64, usize) = (4096.0, 0.2, 1.5, 10);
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
    assert!((ys[n - 1] - ys[0]).abs() < 1e-9 && (zs[n - 1] - zs[0]).abs() < 1e-9, "the loop must be closed (periodic)");
    let reversals = (1..n).filter(|&i| vs[i - 1].signum() != vs[i].signum()).count();
    assert_eq!(reversals, 2, "y must move monotonically between its extremes");

    // Energy balance over one cycle: input work = viscous + hysteretic dissipation (+ the
    // change of kinetic and elastic energy, which vanishes on a closed cycle).
    let work_in = trapezoid(&xs.iter().map(|x| k * x).collect::<Vec<_>>(), &vs, h);
    let viscous = trapezoid(&vs.iter().map(|v| c * v).collect::<Vec<_>>(), &vs, h);
    let hysteretic = (1.0 - alpha) * k * trapezoid(&zs, &vs, h);
    let stored = |i: usize| 0.5 * M * vs[i].powi(2) + 0.5 * alpha * k * ys[i].powi(2);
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
    println!(
        "Y0 = {y0:.6} m, Z0 = {z0:.8} (measured {z_max:.8}), loop area {measured:.8} m², closed form {area:.8} m²"
    );
    assert!((z_max - z0).abs() < 1e-6, "peak z {z_max}, closed form {z0}");
    assert!((measured / area - 1.0).abs() < 1e-5, "loop area {measured}, closed form {area}");
}

/// With β ≥ |γ|, |z| never exceeds (A/(β+γ))^(1/n), here (1/0.8)^(1/2), however hard the drive.
pub fn hysteretic_variable_stays_below_its_ultimate_value(mut fmu: impl Fmu) {
    fmu.init(&[(BETA, 0.5), (GAMMA, 0.3), (N_BW, 2.0)]);
    let x = |i: usize| 6.0 * (2.0 * PI * 0.7 * i as f64 / FS).sin() + 2.0 * (2.0 * PI * 2.3 * i as f64 / FS).sin();
    let z_u = (1.0f64 / 0.8).sqrt();
    let z_peak = (0..4096).map(|i| fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS)[3].abs()).fold(0.0, f64::max);
    println!("peak |z| {z_peak:.6}, ultimate {z_u:.6}");
    assert!(z_peak < z_u && z_peak > 0.99 * z_u, "peak |z| {z_peak}, ultimate {z_u}");
}
