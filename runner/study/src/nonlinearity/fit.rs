//! Least-squares fit of a model's parameters θ to pairs (y_i, r_i), r = x − C̃y (paper eq. 18).
//!
//! Models with basis functions are linear in θ: one linear least-squares solve (SVD of the
//! column-scaled basis matrix, rank-checked). Others are fitted by Levenberg–Marquardt with
//! Marquardt's diagonal scaling and Nielsen's damping update, with a central-difference
//! Jacobian in θ (implemented here on nalgebra: P is a handful of parameters).

use nalgebra::{DMatrix, DVector};

use super::model::Model;
use crate::error::{Error, Result};

/// Which solver produced a [`Fit`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FitMethod {
    LinearLeastSquares,
    LevenbergMarquardt,
}

/// Fitted parameters and how well they fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// Parameter names, in θ order.
    pub names: Vec<String>,
    pub theta: Vec<f64>,
    /// rms of r − q(y; θ) over the samples.
    pub residual_rms: f64,
    /// Linear: the basis had full rank. LM: a convergence test was met within the iteration limit.
    pub converged: bool,
    pub method: FitMethod,
    /// LM iterations (1 for the linear solve).
    pub iterations: usize,
    /// Why the fit stopped, in words (for logs and reports).
    pub status: String,
}

impl Fit {
    /// A fitted parameter by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.names.iter().position(|n| n == name).map(|k| self.theta[k])
    }
}

/// Options of [`fit_with`].
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// Start for LM; `None` uses the model's `params()` values. Ignored by the linear solve.
    pub initial: Option<Vec<f64>>,
    pub max_iterations: usize,
    /// Relative tolerance on the step, the cost decrease and the scaled gradient.
    pub tolerance: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions { initial: None, max_iterations: 200, tolerance: 1e-10 }
    }
}

/// Fits with default options.
pub fn fit(model: &Model, y: &[f64], r: &[f64]) -> Result<Fit> {
    fit_with(model, y, r, &FitOptions::default())
}

/// Fits θ to minimise Σ (r_i − q(y_i; θ))².
pub fn fit_with(model: &Model, y: &[f64], r: &[f64], options: &FitOptions) -> Result<Fit> {
    let p = model.parameter_names().len();
    if y.len() != r.len() {
        return Err(Error::invalid(format!("fit: y has {} samples but r has {}", y.len(), r.len())));
    }
    if y.len() < p {
        return Err(Error::invalid(format!("fit: {} samples cannot determine {p} parameters", y.len())));
    }
    if let Some(i) = y.iter().chain(r).position(|v| !v.is_finite()) {
        let (which, at) = if i < y.len() { ("y", i) } else { ("r", i - y.len()) };
        return Err(Error::invalid(format!("fit: {which}[{at}] is not finite")));
    }
    if model.is_linear_in_parameters() { linear(model, y, r) } else { levenberg_marquardt(model, y, r, options) }
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|a| a * a).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

fn residual(model: &Model, y: &[f64], r: &[f64], theta: &[f64]) -> Result<Vec<f64>> {
    Ok(model.q_vec(y, theta)?.iter().zip(r).map(|(q, r)| q - r).collect())
}

fn linear(model: &Model, y: &[f64], r: &[f64]) -> Result<Fit> {
    let names = model.parameter_names().to_vec();
    let mut a = model.basis_matrix(y)?;
    // Scale columns to unit norm: powers of y differ by orders of magnitude.
    let scale: Vec<f64> = a.column_iter().map(|c| c.norm()).collect();
    if let Some(k) = scale.iter().position(|s| !s.is_finite()) {
        return Err(Error::Numeric(format!(
            "{}: basis function of '{}' is not finite over the data",
            model.origin().display(),
            names[k]
        )));
    }
    for (k, s) in scale.iter().enumerate() {
        if *s > 0.0 {
            a.column_mut(k).scale_mut(1.0 / s);
        }
    }
    let svd = a.svd(true, true);
    let smax = svd.singular_values.max();
    let tol = 1e-12 * smax * (y.len() as f64).sqrt();
    let rank = svd.singular_values.iter().filter(|s| **s > tol).count();
    let b = DVector::from_column_slice(r);
    let sol = svd.solve(&b, tol).map_err(|e| Error::Numeric(format!("linear least squares: {e}")))?;
    let theta: Vec<f64> = sol.iter().zip(&scale).map(|(x, s)| if *s > 0.0 { x / s } else { 0.0 }).collect();
    let res = residual(model, y, r, &theta)?;
    let cond = smax / svd.singular_values.min();
    let (converged, status) = if rank == names.len() {
        (true, format!("linear least squares, condition number of the scaled basis {cond:.3e}"))
    } else {
        (
            false,
            format!(
                "rank-deficient basis ({rank} of {} parameters determined by the data): minimum-norm solution",
                names.len()
            ),
        )
    };
    Ok(Fit {
        names,
        theta,
        residual_rms: rms(&res),
        converged,
        method: FitMethod::LinearLeastSquares,
        iterations: 1,
        status,
    })
}

/// Central-difference Jacobian ∂q(y_i; θ)/∂θ_k, N × P.
fn jacobian(model: &Model, y: &[f64], theta: &[f64], floor: &[f64]) -> Result<DMatrix<f64>> {
    const CBRT_EPS: f64 = 6.055e-6;
    let mut j = DMatrix::zeros(y.len(), theta.len());
    let mut t = theta.to_vec();
    for k in 0..theta.len() {
        let h = CBRT_EPS * theta[k].abs().max(floor[k]);
        t[k] = theta[k] + h;
        let qp = model.q_vec(y, &t)?;
        t[k] = theta[k] - h;
        let qm = model.q_vec(y, &t)?;
        t[k] = theta[k];
        let width = (theta[k] + h) - (theta[k] - h);
        for (i, (a, b)) in qp.iter().zip(&qm).enumerate() {
            j[(i, k)] = (a - b) / width;
        }
    }
    Ok(j)
}

fn levenberg_marquardt(model: &Model, y: &[f64], r: &[f64], options: &FitOptions) -> Result<Fit> {
    let names = model.parameter_names().to_vec();
    let p = names.len();
    let mut theta = match &options.initial {
        Some(t) if t.len() != p => {
            return Err(Error::invalid(format!(
                "fit: initial θ has {} values, the model has {p} ({})",
                t.len(),
                names.join(", ")
            )));
        }
        Some(t) => t.clone(),
        None => model.initial().to_vec(),
    };
    // Difference-step floor: the parameter's own start scale, never zero.
    let floor: Vec<f64> = theta.iter().map(|t| t.abs().max(1e-6)).collect();
    let tol = options.tolerance;
    let mut res = residual(model, y, r, &theta)?;
    let mut cost: f64 = res.iter().map(|v| v * v).sum();
    if !cost.is_finite() {
        return Err(Error::Numeric(format!(
            "{}: q is not finite at the initial parameters {theta:?}",
            model.origin().display()
        )));
    }
    let data_cost: f64 = r.iter().map(|v| v * v).sum();
    let (mut mu, mut nu) = (None::<f64>, 2.0);
    let mut d = vec![0.0_f64; p];
    let mut status = format!("iteration limit ({}) reached", options.max_iterations);
    let mut converged = false;
    let mut iterations = 0;
    'outer: while iterations < options.max_iterations {
        iterations += 1;
        if cost <= 1e-28 * data_cost {
            (converged, status) = (true, "exact fit".into());
            break;
        }
        let j = jacobian(model, y, &theta, &floor)?;
        let e = DVector::from_column_slice(&res);
        let g = j.tr_mul(&e);
        let a = j.tr_mul(&j);
        // Marquardt scaling, with Moré's running maximum of the column norms so the scale never
        // shrinks; a column that is zero so far (a parameter without effect yet) gets scale 1.
        for (k, dk) in d.iter_mut().enumerate() {
            *dk = dk.max(a[(k, k)].sqrt());
        }
        let d: Vec<f64> = d.iter().map(|&v| if v > 0.0 && v.is_finite() { v } else { 1.0 }).collect();
        let res_norm = cost.sqrt();
        let grad = (0..p).map(|k| (g[k] / (d[k] * res_norm)).abs()).fold(0.0, f64::max);
        if grad <= tol {
            (converged, status) = (true, format!("scaled gradient {grad:.2e} below tolerance"));
            break;
        }
        let a_s = DMatrix::from_fn(p, p, |i, k| a[(i, k)] / (d[i] * d[k]));
        let g_s = DVector::from_fn(p, |k, _| g[k] / d[k]);
        let mu_now = *mu.get_or_insert(1e-3);
        let mut mu_try = mu_now;
        loop {
            if mu_try > 1e20 {
                status = "no descent step found (damping exhausted)".into();
                break 'outer;
            }
            let mut m = a_s.clone();
            for k in 0..p {
                m[(k, k)] += mu_try;
            }
            let step_s = match m.cholesky() {
                Some(c) => c.solve(&(-&g_s)),
                None => {
                    mu_try *= nu;
                    nu *= 2.0;
                    continue;
                }
            };
            let step: Vec<f64> = (0..p).map(|k| step_s[k] / d[k]).collect();
            let trial: Vec<f64> = theta.iter().zip(&step).map(|(t, s)| t + s).collect();
            let trial_res = residual(model, y, r, &trial)?;
            let trial_cost: f64 = trial_res.iter().map(|v| v * v).sum();
            // Predicted decrease of the quadratic model, in scaled coordinates.
            let predicted = step_s.dot(&(&step_s * mu_try - &g_s));
            let rho = if trial_cost.is_finite() && predicted > 0.0 { (cost - trial_cost) / predicted } else { -1.0 };
            if rho > 0.0 {
                let decrease = cost - trial_cost;
                let step_norm = step.iter().map(|s| s * s).sum::<f64>().sqrt();
                let theta_norm = theta.iter().map(|t| t * t).sum::<f64>().sqrt();
                (theta, res, cost) = (trial, trial_res, trial_cost);
                mu = Some(mu_try * (1.0_f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3)));
                nu = 2.0;
                if step_norm <= tol * (theta_norm + tol) {
                    (converged, status) = (true, format!("step {step_norm:.2e} below tolerance"));
                    break 'outer;
                }
                if decrease <= tol * tol * cost.max(1e-300) {
                    (converged, status) = (true, "relative cost decrease below tolerance".into());
                    break 'outer;
                }
                break;
            }
            mu_try *= nu;
            nu *= 2.0;
        }
    }
    Ok(Fit {
        names,
        theta,
        residual_rms: (cost / y.len() as f64).sqrt(),
        converged,
        method: FitMethod::LevenbergMarquardt,
        iterations,
        status,
    })
}
