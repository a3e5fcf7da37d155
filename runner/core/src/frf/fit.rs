//! Least-squares rational smoothing of a measured FRF (paper: numerator order 1 over 2).
//!
//! Levy's linearisation N(s) − H·D(s) = 0 weights each bin by |D(s)|, which grows like ω^nd and
//! over-weights high frequencies, where the FRF is small and noisy (DESIGN.md note 5).
//! Sanathanan–Koerner iteration divides each row by |D_prev(s)| from the previous pass, so at
//! convergence the fit minimises Σ w |H − N/D|², with w the coherence by default. Frequencies
//! are scaled by ω_ref (geometric mean of the fit band) so the least-squares matrix stays
//! well-conditioned; it is solved by SVD.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::rational::RationalModel;
use super::spectra::{Estimator, Frf};
use crate::error::{Error, Result};
use crate::signal::Band;

/// Weight on each bin's squared misfit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FitWeighting {
    Uniform,
    /// γ² per bin: bins spoiled by noise or nonlinear distortion count less.
    #[default]
    Coherence,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitConfig {
    pub num_order: usize,
    pub den_order: usize,
    /// Bins fitted; `None` uses the FRF's excitation band (or all bins above DC).
    pub band: Option<Band>,
    pub weighting: FitWeighting,
    /// Maximum Sanathanan–Koerner passes (the first is plain Levy).
    pub iterations: usize,
    /// Stop when the relative change of the coefficients falls below this.
    pub tolerance: f64,
    pub estimator: Estimator,
}

impl Default for FitConfig {
    fn default() -> FitConfig {
        FitConfig {
            num_order: 1,
            den_order: 2,
            band: None,
            weighting: FitWeighting::Coherence,
            iterations: 30,
            tolerance: 1e-12,
            estimator: Estimator::H1,
        }
    }
}

/// Fits the FRF over the configured band.
pub fn fit_rational(frf: &Frf, cfg: &FitConfig) -> Result<RationalModel> {
    fit_rational_divided(frf, cfg, |_| Complex64::new(1.0, 0.0))
}

/// Fits H/S over the configured band, the FRF with a known factor S(f) (Hz) removed. With S the
/// rig's hold (`AppliedHold::transfer`) the model is the continuous-time plant, which a
/// low-order fit cannot otherwise tell from a hold that acts like a delay (the plain zero-order hold).
pub fn fit_rational_divided(frf: &Frf, cfg: &FitConfig, divisor: impl Fn(f64) -> Complex64) -> Result<RationalModel> {
    let band = match cfg.band.or(frf.band) {
        Some(b) => {
            b.check_nyquist(frf.fs)?;
            b
        }
        None => Band { lo: 0.0, hi: frf.fs / 2.0 },
    };
    let bins = band.bins(frf.frame_len, frf.fs);
    let h = frf.estimate(cfg.estimator);
    let coherence = frf.coherence();
    let freq: Vec<f64> = bins.clone().map(|l| frf.frequency(l)).collect();
    let values: Vec<Complex64> = bins.clone().map(|l| h[l] / divisor(frf.frequency(l))).collect();
    let weights: Vec<f64> = match cfg.weighting {
        FitWeighting::Uniform => vec![1.0; freq.len()],
        FitWeighting::Coherence => bins.map(|l| coherence[l]).collect(),
    };
    fit_rational_points(&freq, &values, &weights, cfg)
}

/// Fits H at the given frequencies (Hz) with per-point weights on the squared misfit.
/// Points with non-finite H or zero weight are skipped; `cfg.band` and `cfg.weighting` are ignored.
pub fn fit_rational_points(freq_hz: &[f64], h: &[Complex64], weight: &[f64], cfg: &FitConfig) -> Result<RationalModel> {
    if freq_hz.len() != h.len() || h.len() != weight.len() {
        return Err(Error::invalid(format!(
            "rational fit needs equal numbers of frequencies, values and weights, got {}, {}, {}",
            freq_hz.len(),
            h.len(),
            weight.len()
        )));
    }
    if cfg.den_order == 0 || cfg.num_order > cfg.den_order {
        return Err(Error::invalid(format!(
            "rational fit orders must satisfy 0 <= numerator <= denominator, denominator >= 1, got {}/{}",
            cfg.num_order, cfg.den_order
        )));
    }
    if let Some(w) = weight.iter().find(|w| !(**w >= 0.0 && w.is_finite())) {
        return Err(Error::invalid(format!("rational fit weights must be non-negative and finite, got {w}")));
    }
    let points: Vec<(f64, Complex64, f64)> = (0..h.len())
        .filter(|&i| {
            h[i].re.is_finite() && h[i].im.is_finite() && freq_hz[i].is_finite() && freq_hz[i] >= 0.0 && weight[i] > 0.0
        })
        .map(|i| (freq_hz[i], h[i], weight[i]))
        .collect();
    let n_unknowns = cfg.num_order + 1 + cfg.den_order;
    if 2 * points.len() < n_unknowns {
        return Err(Error::invalid(format!(
            "rational fit of order {}/{} needs at least {} usable frequency points, the fit band holds {}",
            cfg.num_order,
            cfg.den_order,
            n_unknowns.div_ceil(2),
            points.len()
        )));
    }
    let f_max = points.iter().map(|p| p.0).fold(0.0, f64::max);
    let f_min = points.iter().map(|p| p.0).filter(|&f| f > 0.0).fold(f64::MAX, f64::min);
    if f_max <= 0.0 {
        return Err(Error::invalid("rational fit needs at least one point above DC"));
    }
    let omega_ref = 2.0 * PI * (f_min * f_max).sqrt();
    let sigma: Vec<Complex64> = points.iter().map(|p| Complex64::new(0.0, 2.0 * PI * p.0 / omega_ref)).collect();

    let (nn, nd) = (cfg.num_order, cfg.den_order);
    let mut den_prev = vec![1.0; points.len()];
    let mut theta = DVector::<f64>::zeros(n_unknowns);
    let mut passes = 0;
    let mut converged = false;
    for pass in 0..cfg.iterations.max(1) {
        passes = pass + 1;
        let mut a = DMatrix::<f64>::zeros(2 * points.len(), n_unknowns);
        let mut b = DVector::<f64>::zeros(2 * points.len());
        for (k, (&(_, hk, wk), &s)) in points.iter().zip(&sigma).enumerate() {
            let r = wk.sqrt() / den_prev[k];
            // Σ bᵢ σⁱ − H Σ_{i<nd} aᵢ σⁱ = H σ^nd
            let mut power = Complex64::new(1.0, 0.0);
            for i in 0..=nd {
                if i <= nn {
                    a[(2 * k, i)] = r * power.re;
                    a[(2 * k + 1, i)] = r * power.im;
                }
                let term = hk * power;
                if i < nd {
                    a[(2 * k, nn + 1 + i)] = -r * term.re;
                    a[(2 * k + 1, nn + 1 + i)] = -r * term.im;
                } else {
                    b[2 * k] = r * term.re;
                    b[2 * k + 1] = r * term.im;
                }
                power *= s;
            }
        }
        let next = solve_scaled(a, b)?;
        let change = (&next - &theta).amax() / next.amax().max(f64::MIN_POSITIVE);
        theta = next;
        for (k, &s) in sigma.iter().enumerate() {
            den_prev[k] = denominator(&theta, nn, nd, s).norm().max(f64::MIN_POSITIVE);
        }
        if change < cfg.tolerance {
            converged = true;
            break;
        }
    }

    let num: Vec<f64> = theta.iter().take(nn + 1).copied().collect();
    let den: Vec<f64> = theta.iter().skip(nn + 1).copied().chain([1.0]).collect();
    let model = RationalModel::from_scaled(num, den, omega_ref, 0.0, passes)?;
    let (mut misfit, mut total) = (0.0, 0.0);
    for &(f, hk, wk) in &points {
        misfit += wk * (hk - model.eval(f)).norm_sqr();
        total += wk * hk.norm_sqr();
    }
    Ok(model.with_fit_quality(if total > 0.0 { (misfit / total).sqrt() } else { 0.0 }, converged))
}

fn denominator(theta: &DVector<f64>, nn: usize, nd: usize, s: Complex64) -> Complex64 {
    (0..nd).rev().fold(Complex64::new(1.0, 0.0), |acc, i| acc * s + theta[nn + 1 + i])
}

/// Least squares with unit-norm columns, by SVD.
fn solve_scaled(mut a: DMatrix<f64>, b: DVector<f64>) -> Result<DVector<f64>> {
    let norms: Vec<f64> = a.column_iter().map(|c| c.norm()).collect();
    if norms.iter().any(|&n| !(n > 0.0 && n.is_finite())) {
        return Err(Error::Numeric("rational fit matrix has a zero or non-finite column".into()));
    }
    for (j, &n) in norms.iter().enumerate() {
        a.column_mut(j).unscale_mut(n);
    }
    let svd = a.svd(true, true);
    let smax = svd.singular_values.max();
    let mut x = svd.solve(&b, smax * 1e-13).map_err(|e| Error::Numeric(format!("rational fit: {e}")))?;
    for (j, &n) in norms.iter().enumerate() {
        x[j] /= n;
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numeric("rational fit produced non-finite coefficients".into()));
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn msd(m: f64, c: f64, k: f64, f: f64) -> Complex64 {
        let w = 2.0 * PI * f;
        Complex64::new(k, 0.0) / Complex64::new(k - m * w * w, c * w)
    }

    #[test]
    fn exact_data_is_recovered_to_rounding() {
        let (m, c, k) = (100.0, 125.66, 3947.84);
        let f: Vec<f64> = (4..=160).map(|l| l as f64 / 32.0).collect();
        let h: Vec<Complex64> = f.iter().map(|&f| msd(m, c, k, f)).collect();
        let model = fit_rational_points(&f, &h, &vec![1.0; f.len()], &FitConfig::default()).unwrap();
        let p = model.mass_spring_damper(m).unwrap();
        assert!((p.k - k).abs() / k < 1e-9, "{p:?}");
        assert!((p.c - c).abs() / c < 1e-9);
        assert!((p.drive_stiffness - k).abs() / k < 1e-9 && p.drive_damping.abs() < 1e-6);
        assert!(model.residual() < 1e-10);
        assert!(model.converged() && model.iterations() < 10, "{} passes", model.iterations());
    }

    #[test]
    fn higher_orders_fit_a_two_mode_system() {
        // Two modes in series: a 2/4 model fits it, a 1/2 model cannot.
        let h = |f: f64| msd(1.0, 0.4, 40.0, f) * msd(1.0, 2.0, 900.0, f);
        let f: Vec<f64> = (1..400).map(|l| l as f64 * 0.025).collect();
        let hv: Vec<Complex64> = f.iter().map(|&f| h(f)).collect();
        let w = vec![1.0; f.len()];
        let good =
            fit_rational_points(&f, &hv, &w, &FitConfig { num_order: 2, den_order: 4, ..Default::default() }).unwrap();
        let poor = fit_rational_points(&f, &hv, &w, &FitConfig::default()).unwrap();
        assert!(good.residual() < 1e-8, "{}", good.residual());
        assert!(poor.residual() > 1e-2, "{}", poor.residual());
        for &fk in &[0.5, 1.0, 4.7, 9.0] {
            assert!((good.eval(fk) - h(fk)).norm() < 1e-6 * h(fk).norm());
        }
    }

    #[test]
    fn bad_fit_requests_are_errors() {
        let f = [1.0, 2.0];
        let h = [Complex64::new(1.0, 0.0); 2];
        let cfg = FitConfig::default();
        assert!(fit_rational_points(&f, &h, &[1.0], &cfg).is_err());
        let err = fit_rational_points(&f, &h, &[1.0, 0.0], &cfg).unwrap_err().to_string();
        assert!(err.contains("at least 2 usable frequency points, the fit band holds 1"), "{err}");
        assert!(fit_rational_points(&f, &h, &[1.0, -1.0], &cfg).is_err());
        assert!(fit_rational_points(&f, &h, &[1.0, 1.0], &FitConfig { num_order: 3, ..cfg }).is_err());
    }
}
