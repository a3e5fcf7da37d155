//! From a drive and its (averaged) response to the identified nonlinearity q.

use num_complex::Complex64;

use super::polynomial::{Polynomial, fit_polynomial};
use super::selection::RecordSelection;
use crate::circulant::{BandLimiter, Circulant};
use crate::error::{Error, Result};
use crate::hold::AppliedHold;
use crate::signal::{Band, MeasurementNoise};
use crate::signal::{IDENT_STREAM_BASE, add_record_noise, noise_sigma};
use crate::system::{RunMode, System};

/// How the polynomial degree is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DegreeChoice {
    Fixed(usize),
    /// The degree in 1..=max with the lowest Bayesian information criterion
    /// BIC = n ln(RSS/n) + (d+1) ln n, n the (weighted) number of samples fitted.
    /// Noise-free data has no noise floor, so BIC then tends to the highest degree offered.
    Bic {
        max: usize,
    },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdentOptions {
    pub degree: DegreeChoice,
    pub selection: RecordSelection,
    /// Low-pass cut-off applied to drive and response before forming x − C̃y: the band plus
    /// its harmonics (DESIGN.md note 3). C̃ amplifies noise like ω², so use it under noise.
    pub lowpass_hz: Option<f64>,
    pub sample_rate: f64,
}

impl IdentOptions {
    /// The paper's defaults: a cubic on the full record, no low-pass.
    pub fn new(sample_rate: f64) -> IdentOptions {
        IdentOptions { degree: DegreeChoice::Fixed(3), selection: RecordSelection::Full, lowpass_hz: None, sample_rate }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DegreeScore {
    pub degree: usize,
    pub bic: f64,
}

/// The identified nonlinearity with what is needed to judge it (paper Tables 1 and 3).
#[derive(Clone, Debug)]
pub struct Nonlinearity {
    pub polynomial: Polynomial,
    /// Weighted rms of x − C̃y − q(y) over the samples used.
    pub residual_rms: f64,
    pub samples_used: usize,
    /// BIC per candidate degree when the degree was chosen automatically.
    pub scores: Vec<DegreeScore>,
}

/// The pair (y, x − C̃y) of eq. 18, after the optional low-pass of both x and y: the points the
/// nonlinearity is fitted to (the paper's Figs. 6–8). C̃ is applied at every bin, DC included.
pub fn linear_inverse_residual(
    x: &[f64],
    y: &[f64],
    c_tilde_bins: &[Complex64],
    lowpass_hz: Option<f64>,
    sample_rate: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = x.len();
    if y.len() != n {
        return Err(Error::invalid(format!("drive has {n} samples but response has {}", y.len())));
    }
    let mut c_tilde = Circulant::new(c_tilde_bins, n)?;
    let (x, y) = match lowpass_hz {
        Some(cut) => {
            let mut lp = BandLimiter::new(Band::new(0.0, cut)?, n, sample_rate)?;
            (lp.apply(x), lp.apply(y))
        }
        None => (x.to_vec(), y.to_vec()),
    };
    let cy = c_tilde.apply_inverse(&y);
    let r = x.iter().zip(&cy).map(|(a, b)| a - b).collect();
    Ok((y, r))
}

/// The drive as the continuous-time plant receives it: `x` filtered by the hold's transfer S
/// (sinc² for the first-order hold). Pass this as the drive of [`identify_nonlinearity`] when
/// C̃ is a continuous-time model, such as the rational fit (whose 1/2 orders cannot represent
/// the hold, so it recovers H, not H·S): then S·x − C̃y = q(y) exactly on the Duffing rig,
/// whereas x − C̃y carries (1 − S)·x.
pub fn held_drive(x: &[f64], hold: AppliedHold, sample_rate: f64) -> Result<Vec<f64>> {
    Ok(Circulant::new(&hold.bins(x.len(), sample_rate), x.len())?.apply(x))
}

/// Fits q(y) to x − C̃y (eq. 18), `c_tilde_bins` being the low-amplitude FRF at bins 0..=N/2.
pub fn identify_nonlinearity(
    x: &[f64],
    y: &[f64],
    c_tilde_bins: &[Complex64],
    options: &IdentOptions,
) -> Result<Nonlinearity> {
    let (y, r) = linear_inverse_residual(x, y, c_tilde_bins, options.lowpass_hz, options.sample_rate)?;
    let w = options.selection.weights(y.len())?;
    let samples_used = w.iter().filter(|&&v| v > 0.0).count();
    let weight_sum: f64 = w.iter().sum();
    let rms_of = |rss: f64| (rss / weight_sum).sqrt();
    match options.degree {
        DegreeChoice::Fixed(d) => {
            let fit = fit_polynomial(&y, &r, &w, d)?;
            Ok(Nonlinearity {
                residual_rms: rms_of(fit.weighted_rss),
                polynomial: fit.polynomial,
                samples_used,
                scores: Vec::new(),
            })
        }
        DegreeChoice::Bic { max } => {
            if max == 0 {
                return Err(Error::invalid("automatic degree choice needs a maximum degree of at least 1"));
            }
            let mut best: Option<(f64, super::polynomial::PolynomialFit)> = None;
            let mut scores = Vec::new();
            for d in 1..=max {
                let fit = fit_polynomial(&y, &r, &w, d)?;
                // Guard ln(0) for data a polynomial fits exactly.
                let rss = fit.weighted_rss.max(f64::MIN_POSITIVE);
                let bic = weight_sum * (rss / weight_sum).ln() + (d + 1) as f64 * weight_sum.ln();
                scores.push(DegreeScore { degree: d, bic });
                if best.as_ref().is_none_or(|(b, _)| bic < *b) {
                    best = Some((bic, fit));
                }
            }
            let (_, fit) = best.expect("at least one degree tried");
            Ok(Nonlinearity {
                residual_rms: rms_of(fit.weighted_rss),
                polynomial: fit.polynomial,
                samples_used,
                scores,
            })
        }
    }
}

/// Runs the same drive `repeats` times and averages the responses (the paper uses 5), adding
/// independent measurement noise to each run when given. The paper's noise level is relative
/// to the full-amplitude target: pass its rms as `reference_rms` (without it the level is
/// relative to each clean response). Single-channel systems only.
pub fn averaged_response(
    system: &mut dyn System,
    drive: &[f64],
    mode: RunMode,
    repeats: usize,
    noise: Option<MeasurementNoise>,
) -> Result<Vec<f64>> {
    if repeats == 0 {
        return Err(Error::invalid("identification needs at least one repeat"));
    }
    if system.n_inputs() != 1 || system.n_outputs() != 1 {
        return Err(Error::invalid(format!(
            "identification supports one drive and one response channel, the system has {} and {}",
            system.n_inputs(),
            system.n_outputs()
        )));
    }
    let mut sum = vec![0.0; drive.len()];
    let record = vec![drive.to_vec()];
    for r in 0..repeats {
        let mut y = system.run(&record, mode)?.swap_remove(0);
        if let Some(noise) = &noise {
            let sigma = noise_sigma(noise, &y)?;
            add_record_noise(sigma, noise.seed, IDENT_STREAM_BASE + r as u64, &mut y);
        }
        for (s, v) in sum.iter_mut().zip(&y) {
            *s += v;
        }
    }
    Ok(sum.into_iter().map(|s| s / repeats as f64).collect())
}
