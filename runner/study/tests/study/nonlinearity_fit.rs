//! The fitter on the shipped models' own functions: synthetic pairs (y_i, q(y_i; θ*) + noise)
//! with a fixed seed. Isolates fitting from simulation (the rig tests are nonlinearity_rig.rs).

use std::path::PathBuf;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, Uniform};
use runner_study::nonlinearity::{FitMethod, FitOptions, Model, fit, fit_with};

fn shipped(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scripts/nonlinearity").join(format!("{name}.rhai"))
}

/// y uniform on ±2.5 and r = q_true(y) + N(0, sigma²), fixed seed.
fn synthetic(q_true: impl Fn(f64) -> f64, n: usize, sigma: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let u = Uniform::new(-2.5, 2.5).unwrap();
    let noise = Normal::new(0.0, sigma.max(f64::MIN_POSITIVE)).unwrap();
    let y: Vec<f64> = (0..n).map(|_| u.sample(&mut rng)).collect();
    let r = y.iter().map(|&v| q_true(v) + if sigma > 0.0 { noise.sample(&mut rng) } else { 0.0 }).collect();
    (y, r)
}

fn check(name: &str, fitted: &[f64], truth: &[f64], tol: f64) {
    for (k, (f, t)) in fitted.iter().zip(truth).enumerate() {
        assert!((f - t).abs() <= tol, "{name}: θ[{k}] = {f}, true {t} (tolerance {tol})");
    }
    let worst = fitted.iter().zip(truth).map(|(f, t)| (f - t).abs()).fold(0.0, f64::max);
    println!("{name}: fitted {fitted:?}, true {truth:?}, worst abs error {worst:.2e}");
}

#[test]
fn cubic_recovers_eq19_coefficients_exactly_and_under_noise() {
    let m = Model::load(shipped("cubic"), &[]).unwrap();
    let truth = [0.02, -0.1, 0.05, 0.4];
    let q = |y: f64| truth[0] + truth[1] * y + truth[2] * y * y + truth[3] * y * y * y;
    let (y, r) = synthetic(q, 2048, 0.0, 1);
    let f = fit(&m, &y, &r).unwrap();
    assert_eq!(f.method, FitMethod::LinearLeastSquares);
    assert!(f.converged, "{}", f.status);
    check("cubic, noise-free", &f.theta, &truth, 1e-12);
    assert!(f.residual_rms < 1e-13);

    // σ = 1e-3: the least-squares standard errors are ~σ/√N · O(1); 1e-4 is > 5 of them.
    let (y, r) = synthetic(q, 2048, 1e-3, 2);
    let f = fit(&m, &y, &r).unwrap();
    check("cubic, noise 1e-3", &f.theta, &truth, 1e-4);
    assert!((f.residual_rms / 1e-3 - 1.0).abs() < 0.05, "residual rms {} should be the noise level", f.residual_rms);
}

#[test]
fn polynomial_of_degree_five() {
    let m = Model::load(shipped("polynomial"), &[("degree", 5_i64.into())]).unwrap();
    assert_eq!(m.parameter_names(), ["a0", "a1", "a2", "a3", "a4", "a5"]);
    let truth = [0.01, 0.2, -0.03, 0.3, 0.02, -0.01];
    let q = |y: f64| truth.iter().rev().fold(0.0, |acc, a| acc * y + a);
    let (y, r) = synthetic(q, 2048, 0.0, 3);
    let f = fit(&m, &y, &r).unwrap();
    assert!(f.converged);
    check("polynomial 5, noise-free", &f.theta, &truth, 1e-11);
    let d = m.dq_vec(&[1.5], &truth).unwrap();
    assert!(!d.numerical);
    let exact: f64 = (1..6).map(|k| k as f64 * truth[k] * 1.5_f64.powi(k as i32 - 1)).sum();
    assert!((d.values[0] - exact).abs() < 1e-12);
}

#[test]
fn polynomial_degree_must_be_a_sane_integer() {
    let e = Model::load(shipped("polynomial"), &[("degree", 2.5_f64.into())]).err().unwrap().to_string();
    assert!(e.contains("degree") && e.contains("polynomial.rhai"), "{e}");
    let e = Model::load(shipped("polynomial"), &[]).err().unwrap().to_string();
    assert!(e.contains("degree"), "{e}");
}

#[test]
fn bilinear_recovers_breakpoint_and_stiffnesses() {
    let m = Model::load(shipped("bilinear"), &[]).unwrap();
    assert_eq!(m.parameter_names(), ["k1", "k2", "y0"]);
    let truth = [0.1, 0.8, 0.7];
    let q = |y: f64| {
        if y.abs() <= truth[2] {
            truth[0] * y
        } else {
            y.signum() * (truth[0] * truth[2] + truth[1] * (y.abs() - truth[2]))
        }
    };
    let (y, r) = synthetic(q, 2048, 0.0, 4);
    let f = fit(&m, &y, &r).unwrap();
    assert_eq!(f.method, FitMethod::LevenbergMarquardt);
    assert!(f.converged, "{} {f:?}", f.status);
    check("bilinear, noise-free", &f.theta, &truth, 1e-8);

    let (y, r) = synthetic(q, 2048, 1e-3, 5);
    let f = fit(&m, &y, &r).unwrap();
    assert!(f.converged, "{}", f.status);
    check("bilinear, noise 1e-3", &f.theta, &truth, 1e-3);
}

#[test]
fn tanh_recovers_saturation_force_and_scale() {
    let m = Model::load(shipped("tanh"), &[]).unwrap();
    assert_eq!(m.parameter_names(), ["f_max", "y_s"]);
    let truth = [0.3, 0.6];
    let q = |y: f64| truth[0] * (y / truth[1]).tanh();
    let (y, r) = synthetic(q, 2048, 0.0, 6);
    let f = fit(&m, &y, &r).unwrap();
    assert!(f.converged, "{}", f.status);
    check("tanh, noise-free", &f.theta, &truth, 1e-9);

    let (y, r) = synthetic(q, 2048, 1e-3, 7);
    let f = fit(&m, &y, &r).unwrap();
    check("tanh, noise 1e-3", &f.theta, &truth, 1e-3);
}

#[test]
fn lm_reports_non_convergence_when_the_iteration_limit_is_hit() {
    let m = Model::load(shipped("tanh"), &[]).unwrap();
    let (y, r) = synthetic(|y| 0.3 * (y / 0.6).tanh(), 512, 0.0, 8);
    let f = fit_with(&m, &y, &r, &FitOptions { max_iterations: 1, ..FitOptions::default() }).unwrap();
    assert!(!f.converged);
    assert!(f.status.contains("iteration limit"), "{}", f.status);
}

#[test]
fn rank_deficient_basis_is_reported() {
    // y ≡ 0 determines a0 only.
    let m = Model::load(shipped("cubic"), &[]).unwrap();
    let f = fit(&m, &[0.0; 16], &[0.5; 16]).unwrap();
    assert!(!f.converged);
    assert!(f.status.contains("rank-deficient"), "{}", f.status);
    assert!((f.theta[0] - 0.5).abs() < 1e-12);
}

#[test]
fn bad_data_is_refused_with_a_clear_message() {
    let m = Model::load(shipped("cubic"), &[]).unwrap();
    let e = fit(&m, &[1.0, 2.0], &[1.0]).unwrap_err().to_string();
    assert!(e.contains("y has 2 samples but r has 1"), "{e}");
    let e = fit(&m, &[1.0, f64::NAN, 0.0, 1.0], &[0.0; 4]).unwrap_err().to_string();
    assert!(e.contains("y[1] is not finite"), "{e}");
    let e = fit(&m, &[1.0, 2.0], &[0.0; 2]).unwrap_err().to_string();
    assert!(e.contains("cannot determine 4 parameters"), "{e}");
}

#[test]
fn readme_example_dead_band_spring() {
    // The example model of scripts/nonlinearity/README.md.
    let src = "
        fn params() { #{ gap: 0.1, k: 0.5 } }
        fn q(y, p) {
            let a = abs(y) - p.gap;
            if a <= 0.0 { 0.0 } else if y < 0.0 { -p.k * a } else { p.k * a }
        }
    ";
    let m = Model::compile(src, "dead-band.rhai", &[]).unwrap();
    let q = |y: f64| if y.abs() <= 0.3 { 0.0 } else { 0.7 * y.signum() * (y.abs() - 0.3) };
    let (y, r) = synthetic(q, 1024, 0.0, 9);
    let f = fit(&m, &y, &r).unwrap();
    assert!(f.converged, "{}", f.status);
    println!("dead band: {} LM iterations, {}", f.iterations, f.status);
    check("dead band", &f.theta, &[0.3, 0.7], 1e-8);
    assert!(m.dq_vec(&[1.0], &f.theta).unwrap().numerical, "no dq: the derivative is numerical");
}
