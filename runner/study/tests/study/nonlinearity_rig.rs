//! Each shipped nonlinearity model recovers known parameters from a rig with that nonlinearity:
//! the scripted rig, m y'' + c y' + k (y + g(y)) = k x, with g the model's function written as
//! the rig's restoring law, driven into its periodic steady state by a high-amplitude signal.
//!
//! The residual r = x − C̃y is formed with the exact linear part in the frequency domain. With a
//! first-order hold the sampled drive reaches the rig through the hold's transfer S(f) = H_s/H
//! (H_s = Σ_k H(f + k fs) sinc²((f + k fs)/fs), the sampled linear FRF), while g(y(t)) enters
//! unheld. So, per DFT bin, G = S X − Y/H is exact (for g(y(t)) band-limited below fs/2); the
//! paper's x − Y/H_s equals G·H/H_s, which over-weights the harmonics by 1/sinc² (1.4% at 4.2 Hz
//! and fs = 64 Hz). The cubic test prints both.

use std::f64::consts::PI;
use std::path::PathBuf;

use fmu_export::{Io, Plant, Var};
use num_complex::Complex64;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use runner_study::nonlinearity::{Fit, Model, fit};
use rustfft::FftPlanner;
use scripted_rig::{DRIVE, FN, M, SUBSTEPS, ScriptedRig, Y, ZETA};

const FS: f64 = 64.0;
const N: usize = 2048;
const MASS: f64 = 100.0;
const F_N: f64 = 1.0;
const DAMPING: f64 = 0.1;

fn shipped(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scripts/nonlinearity").join(format!("{name}.rhai"))
}

/// Periodic steady-state response of the scripted rig with restoring law `law`, with the
/// runner's sample alignment: at t_i set x_i (first-order-hold slope to x_{i+1}), read y_i, step.
fn periodic_response(law: &str, substeps: i32, x: &[f64], lead_in: usize) -> Vec<f64> {
    let mut rig = ScriptedRig::new();
    rig.load_law(law, "test law").unwrap();
    let mut io = Io::new(ScriptedRig::VARIABLES);
    let set = |io: &mut Io, v: Var, value: f64| io.set(v, value);
    set(&mut io, M, MASS);
    set(&mut io, FN, F_N);
    set(&mut io, ZETA, DAMPING);
    set(&mut io, SUBSTEPS, substeps as f64);
    rig.initialize(&io).unwrap();
    let pos = io.position(DRIVE.ty, DRIVE.vr).unwrap();
    let n = x.len();
    let mut y = vec![0.0; n];
    for pass in 0..=lead_in {
        for i in 0..n {
            io.set_at(pos, x[i]);
            io.set_derivative_at(pos, (x[(i + 1) % n] - x[i]) * FS);
            rig.outputs(&mut io);
            if pass == lead_in {
                y[i] = io.get(Y);
            }
            rig.do_step(&io, (pass * n + i) as f64 / FS, 1.0 / FS).unwrap();
        }
    }
    y
}

/// Linear FRF of the rig, k/(k − mω² + jcω), at signed frequency f.
fn h_lin(f: f64) -> Complex64 {
    let k = MASS * (2.0 * PI * F_N).powi(2);
    let c = 2.0 * DAMPING * (k * MASS).sqrt();
    let w = 2.0 * PI * f;
    Complex64::new(k, 0.0) / Complex64::new(k - MASS * w * w, c * w)
}

/// The sampled linear FRF with first-order hold, aliased images included.
fn h_sampled(f: f64) -> Complex64 {
    (-200i32..=200)
        .map(|k| {
            let fk = f + k as f64 * FS;
            let u = PI * fk / FS;
            let w = if u == 0.0 { 1.0 } else { (u.sin() / u).powi(2) };
            h_lin(fk) * w
        })
        .sum()
}

/// Residuals from a periodic record: exact G = S X − Y/H; the paper's X − Y/H_s; and that one
/// with the hold applied, sinc²(f/fs)·(X − Y/H_s), which needs only the sampled FRF.
fn residuals(x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = x.len();
    let mut planner = FftPlanner::new();
    let fwd = planner.plan_fft_forward(n);
    let inv = planner.plan_fft_inverse(n);
    let spectrum = |v: &[f64]| {
        let mut s: Vec<Complex64> = v.iter().map(|a| Complex64::new(*a, 0.0)).collect();
        fwd.process(&mut s);
        s
    };
    let (xs, ys) = (spectrum(x), spectrum(y));
    let mut exact = vec![Complex64::new(0.0, 0.0); n];
    let mut paper = exact.clone();
    let mut held = exact.clone();
    for l in 0..n {
        let f = if l <= n / 2 { l as f64 } else { l as f64 - n as f64 } * FS / n as f64;
        let (h, hs) = (h_lin(f), h_sampled(f));
        exact[l] = hs / h * xs[l] - ys[l] / h;
        paper[l] = xs[l] - ys[l] / hs;
        let u = PI * f / FS;
        let hold = if u == 0.0 { 1.0 } else { (u.sin() / u).powi(2) };
        held[l] = paper[l] * hold;
    }
    let back = |mut s: Vec<Complex64>| {
        inv.process(&mut s);
        s.iter().map(|c| c.re / n as f64).collect::<Vec<f64>>()
    };
    (back(exact), back(paper), back(held))
}

/// Periodic band-limited random drive: equal amplitudes on every bin in [f_lo, f_hi], random
/// phases (fixed seed), scaled to the rms.
fn random_drive(f_lo: f64, f_hi: f64, rms: f64, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let df = FS / N as f64;
    let bins: Vec<usize> = (1..N / 2).filter(|l| (*l as f64 * df) >= f_lo && (*l as f64 * df) <= f_hi).collect();
    let phases: Vec<f64> = bins.iter().map(|_| rng.random_range(0.0..2.0 * PI)).collect();
    let mut x: Vec<f64> = (0..N)
        .map(|i| bins.iter().zip(&phases).map(|(l, p)| (2.0 * PI * *l as f64 * i as f64 / N as f64 + p).cos()).sum())
        .collect();
    let now = (x.iter().map(|v| v * v).sum::<f64>() / N as f64).sqrt();
    x.iter_mut().for_each(|v| *v *= rms / now);
    x
}

/// Sine with a whole number of periods in the record, nearest to `f`.
fn sine_drive(f: f64, amplitude: f64) -> Vec<f64> {
    let cycles = (f * N as f64 / FS).round();
    (0..N).map(|i| amplitude * (2.0 * PI * cycles * i as f64 / N as f64).sin()).collect()
}

fn sci(v: &[f64]) -> String {
    v.iter().map(|e| format!("{e:.2e}")).collect::<Vec<_>>().join(", ")
}

/// Fits `model` to the rig's data and checks every parameter to `tol` (absolute).
fn recover(name: &str, model: &Model, law: &str, substeps: i32, x: &[f64], truth: &[f64], tol: f64) -> Fit {
    let y = periodic_response(law, substeps, x, 2);
    let (r, paper, held) = residuals(x, &y);
    let f = fit(model, &y, &r).unwrap();
    assert!(f.converged, "{name}: {}", f.status);
    let errors: Vec<f64> = f.theta.iter().zip(truth).map(|(a, b)| a - b).collect();
    let ymax = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    println!(
        "{name}: |y|max {ymax:.3}, fitted {:?}, errors [{}], residual rms {:.2e}",
        f.theta,
        sci(&errors),
        f.residual_rms
    );
    let paper_fit = fit(model, &y, &paper).unwrap();
    let paper_err: Vec<f64> = paper_fit.theta.iter().zip(truth).map(|(a, b)| a - b).collect();
    println!("{name}: with r = x − Y/H_s instead (no hold correction): errors [{}]", sci(&paper_err));
    let held_fit = fit(model, &y, &held).unwrap();
    let held_err: Vec<f64> = held_fit.theta.iter().zip(truth).map(|(a, b)| a - b).collect();
    println!("{name}: with r = sinc²(f/fs)·(x − Y/H_s): errors [{}]", sci(&held_err));
    for (k, e) in errors.iter().enumerate() {
        assert!(e.abs() <= tol, "{name}: {} = {}, true {} (tolerance {tol})", f.names[k], f.theta[k], truth[k]);
    }
    // The plant-independent hold correction leaves only the aliased images of H_s (≈1e-4 here).
    for (k, e) in held_err.iter().enumerate() {
        assert!(e.abs() <= 5e-4, "{name}, sinc²-corrected residual: {} off by {e:e}", f.names[k]);
    }
    f
}

#[test]
fn cubic_eq19_from_a_duffing_like_rig() {
    let model = Model::load(shipped("cubic"), &[]).unwrap();
    let truth = [0.02, -0.05, 0.03, 0.4];
    let law = format!("fn g(y) {{ {} + y * ({} + y * ({} + y * {})) }}", truth[0], truth[1], truth[2], truth[3]);
    // The paper's nonlinearity excitation: a sine of amplitude 2.0 at 1.4 Hz, and random 0.1–5 Hz.
    recover("cubic, sine 1.4 Hz", &model, &law, 8, &sine_drive(1.4, 2.0), &truth, 2e-6);
    recover("cubic, random", &model, &law, 8, &random_drive(0.1, 5.0, 1.0, 11), &truth, 2e-6);
}

#[test]
fn polynomial_degree_5_from_its_rig() {
    let model = Model::load(shipped("polynomial"), &[("degree", 5_i64.into())]).unwrap();
    let truth = [0.01, 0.2, -0.03, 0.3, 0.02, -0.005];
    let law = format!(
        "fn g(y) {{ {} + y * ({} + y * ({} + y * ({} + y * ({} + y * {})))) }}",
        truth[0], truth[1], truth[2], truth[3], truth[4], truth[5]
    );
    recover("polynomial 5, random", &model, &law, 8, &random_drive(0.1, 5.0, 1.0, 12), &truth, 2e-6);
}

#[test]
fn bilinear_from_its_rig() {
    let model = Model::load(shipped("bilinear"), &[]).unwrap();
    let truth = [0.1, 0.8, 0.7];
    let law = "fn g(y) { let a = abs(y); if a <= 0.7 { 0.1 * y } else { let s = if y < 0.0 { -1.0 } else { 1.0 }; s * (0.1 * 0.7 + 0.8 * (a - 0.7)) } }";
    // The kink makes g(y(t)) broadband (harmonics fall as 1/n²) and costs RK4 accuracy at each
    // crossing: more substeps, and a looser tolerance set from the measured errors.
    recover("bilinear, random", &model, law, 32, &random_drive(0.1, 5.0, 1.0, 13), &truth, 1e-3);
}

#[test]
fn tanh_spring_from_its_rig() {
    let model = Model::load(shipped("tanh"), &[]).unwrap();
    let truth = [0.3, 0.6];
    let law = "fn g(y) { 0.3 * tanh(y / 0.6) }";
    recover("tanh, random", &model, law, 8, &random_drive(0.1, 5.0, 1.0, 14), &truth, 1e-5);
}
