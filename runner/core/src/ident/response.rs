//! The MIMO nonlinearity: x = C̃ y + q(y) with q_i(y) = Σ_j q_ij(y_j), static polynomials of the
//! response channels, one sum per drive channel.
//!
//! Why this form: eq. 18 generalises channel by channel. The residual r = x − C̃y of drive i is
//! what the linear inverse misses; on a rig whose nonlinear elements sit at the measurement
//! points it is a function of the responses. Allowing every response j to enter drive i's sum
//! ([`Coupling::Full`]) covers a spring whose deflection is seen by several drives and is what a
//! non-square rig needs (the quarter car: one drive, two responses). [`Coupling::Diagonal`]
//! (square rigs only) keeps q_ii alone: the literal "per-channel nonlinearity". Either way the
//! Jacobian is C̃ + [diag q_ij′(y_j)]: a block-circulant plus one diagonal per block, O(N log N).
//! Cross products y_j y_k are not modelled.

use crate::circulant::BandLimiter;
use crate::circulant_block::BlockCirculant;
use crate::error::{Error, Result};
use crate::ident::{DegreeChoice, DegreeScore, IdentOptions, Polynomial, TallLeastSquares, fit_polynomial};
use crate::signal::{Band, MeasurementNoise};
use crate::signal::{IDENT_STREAM_BASE, add_record_noise, noise_sigma};
use crate::system::Channels;
use crate::system::{RunMode, System};

/// Which response channels enter each drive channel's nonlinearity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coupling {
    /// q_i depends on y_i only (square rigs).
    Diagonal,
    /// q_i = Σ_j q_ij(y_j) over every response channel.
    Full,
}

/// `terms[i][j]` is q_ij, `None` where response j does not enter drive i.
#[derive(Clone, Debug, PartialEq)]
pub struct ResponseNonlinearity {
    pub terms: Vec<Vec<Option<Polynomial>>>,
    /// Weighted rms of x_i − [C̃y]_i − q_i(y) per drive channel.
    pub residual_rms: Vec<f64>,
    /// Samples with non-zero weight in the fit.
    pub samples_used: usize,
    /// Total BIC per candidate degree when the degree was chosen automatically.
    pub scores: Vec<DegreeScore>,
}

impl ResponseNonlinearity {
    pub fn n_inputs(&self) -> usize {
        self.terms.len()
    }
    pub fn n_outputs(&self) -> usize {
        self.terms.first().map_or(0, |t| t.len())
    }

    /// q(y) for every drive channel.
    pub fn eval(&self, y: &[Vec<f64>]) -> Channels {
        self.terms
            .iter()
            .map(|row| {
                let mut out = vec![0.0; y[0].len()];
                for (q, yj) in row.iter().zip(y) {
                    if let Some(q) = q {
                        out.iter_mut().zip(yj).for_each(|(o, &v)| *o += q.eval(v));
                    }
                }
                out
            })
            .collect()
    }

    /// [q′(y)] e: drive channel i gets Σ_j q_ij′(y_j) e_j (the diagonal blocks of eq. 23).
    pub fn jacobian_apply(&self, y: &[Vec<f64>], e: &[Vec<f64>]) -> Channels {
        self.terms
            .iter()
            .map(|row| {
                let mut out = vec![0.0; y[0].len()];
                for ((q, yj), ej) in row.iter().zip(y).zip(e) {
                    if let Some(q) = q {
                        for ((o, &v), &d) in out.iter_mut().zip(yj).zip(ej) {
                            *o += q.derivative(v) * d;
                        }
                    }
                }
                out
            })
            .collect()
    }

    /// The degree of the polynomials (every term has the same).
    pub fn degree(&self) -> usize {
        self.terms.iter().flatten().flatten().map(Polynomial::degree).max().unwrap_or(0)
    }
}

/// Fits q to r = x − C̃y (eq. 18 per drive channel). `c_tilde` is the linear inverse model
/// (n_in × n_out, e.g. the pseudo-inverse of the low-level FRF matrix). With
/// [`DegreeChoice::Bic`] one degree serves every term: the one with the lowest total BIC,
/// Σ_i [W ln(RSS_i/W) + k ln W] over the drive channels, k the coefficients of drive i's q_i.
pub fn identify_response_nonlinearity(
    x: &[Vec<f64>],
    y: &[Vec<f64>],
    c_tilde: &mut BlockCirculant,
    options: &IdentOptions,
    coupling: Coupling,
) -> Result<ResponseNonlinearity> {
    let (n_in, n_out) = (c_tilde.rows(), c_tilde.cols());
    let n = c_tilde.len();
    check_identification_records(x, y, n_in, n_out, n)?;
    let (y, residuals) = fit_points(x, y, c_tilde, options, n)?;
    let w = options.selection.weights(n)?;
    fit_response_nonlinearity(&y, &residuals, &w, options.degree, coupling)
}

/// Fits q to fit points already formed (`y[j]` and `residuals[i]`, all as long as the weights
/// `w`): one record's, or several records' end to end (the hybrid method's refit).
pub fn fit_response_nonlinearity(
    y: &[Vec<f64>],
    residuals: &[Vec<f64>],
    w: &[f64],
    degree: DegreeChoice,
    coupling: Coupling,
) -> Result<ResponseNonlinearity> {
    let degrees = match degree {
        DegreeChoice::Fixed(d) => d..=d,
        DegreeChoice::Bic { max: 0 } => {
            return Err(Error::invalid("automatic degree choice needs a maximum degree of at least 1"));
        }
        DegreeChoice::Bic { max } => 1..=max,
    };
    let (n_in, n_out) = (residuals.len(), y.len());
    if coupling == Coupling::Diagonal && n_in != n_out {
        return Err(Error::invalid(format!("diagonal coupling needs a square rig, this one is {n_out} × {n_in}")));
    }
    let weight_sum: f64 = w.iter().sum();
    let samples_used = w.iter().filter(|&&wi| wi > 0.0).count();
    let automatic = matches!(degree, DegreeChoice::Bic { .. });
    let mut scores = Vec::new();
    let mut best: Option<(f64, ResponseNonlinearity)> = None;
    for degree in degrees {
        let mut terms = Vec::with_capacity(n_in);
        let mut residual_rms = Vec::with_capacity(n_in);
        let mut bic = 0.0;
        for (i, r) in residuals.iter().enumerate() {
            let channels: Vec<usize> = match coupling {
                Coupling::Diagonal => vec![i],
                Coupling::Full => (0..n_out).collect(),
            };
            let (polys, rss) = if let [j] = channels[..] {
                let fit = fit_polynomial(&y[j], r, w, degree)?;
                (vec![(j, fit.polynomial)], fit.weighted_rss)
            } else {
                fit_additive(y, &channels, r, w, degree)?
            };
            let coefficients = 1 + channels.len() * degree;
            // Guard ln(0) for data the polynomials fit exactly.
            bic += weight_sum * (rss.max(f64::MIN_POSITIVE) / weight_sum).ln() + coefficients as f64 * weight_sum.ln();
            let mut row = vec![None; n_out];
            for (j, p) in polys {
                row[j] = Some(p);
            }
            terms.push(row);
            residual_rms.push((rss / weight_sum).sqrt());
        }
        if automatic {
            scores.push(DegreeScore { degree, bic });
        }
        if best.as_ref().is_none_or(|(b, _)| bic < *b) {
            best = Some((bic, ResponseNonlinearity { terms, residual_rms, samples_used, scores: Vec::new() }));
        }
    }
    let mut q = best.expect("at least one degree tried").1;
    q.scores = scores;
    Ok(q)
}

/// Checks the identification records: `n_in` drive and `n_out` response channels of `n` samples.
pub(super) fn check_identification_records(
    x: &[Vec<f64>],
    y: &[Vec<f64>],
    n_in: usize,
    n_out: usize,
    n: usize,
) -> Result<()> {
    if x.len() != n_in || y.len() != n_out || x.iter().chain(y).any(|c| c.len() != n) {
        return Err(Error::invalid(format!(
            "identification needs {n_in} drive and {n_out} response channels of {n} samples, got {} and {}",
            x.len(),
            y.len()
        )));
    }
    Ok(())
}

/// The points every fit of q works on (eq. 18): the responses y and the residuals
/// r_i = x_i − [C̃y]_i, both low-passed as the fit sees them ([`lowpassed`]).
pub fn fit_points(
    x: &[Vec<f64>],
    y: &[Vec<f64>],
    c_tilde: &mut BlockCirculant,
    options: &IdentOptions,
    n: usize,
) -> Result<(Channels, Channels)> {
    let (x, y) = lowpassed(x, y, options, n)?;
    let cy = c_tilde.apply(&y);
    let r = x.iter().zip(&cy).map(|(x, cy)| x.iter().zip(cy).map(|(a, b)| a - b).collect()).collect();
    Ok((y, r))
}

/// Drive and response low-passed to `options.lowpass_hz` (DESIGN.md note 3), or as they are.
fn lowpassed(x: &[Vec<f64>], y: &[Vec<f64>], options: &IdentOptions, n: usize) -> Result<(Channels, Channels)> {
    Ok(match options.lowpass_hz {
        Some(cut) => {
            let mut lp = BandLimiter::new(Band::new(0.0, cut)?, n, options.sample_rate)?;
            (x.iter().map(|c| lp.apply(c)).collect(), y.iter().map(|c| lp.apply(c)).collect())
        }
        None => (x.to_vec(), y.to_vec()),
    })
}

/// Weighted least squares of r ≈ a0 + Σ_j Σ_{k=1..d} a_jk y_j^k, each y_j scaled to [-1, 1],
/// solved by SVD. The constant goes to the first channel's polynomial.
fn fit_additive(
    y: &[Vec<f64>],
    channels: &[usize],
    r: &[f64],
    w: &[f64],
    degree: usize,
) -> Result<(Vec<(usize, Polynomial)>, f64)> {
    let used: Vec<usize> = (0..r.len()).filter(|&i| w[i] > 0.0).collect();
    let cols = 1 + channels.len() * degree;
    if used.len() <= cols {
        return Err(Error::invalid(format!(
            "an additive fit of {cols} coefficients needs more samples, got {}",
            used.len()
        )));
    }
    let scales: Vec<f64> = channels.iter().map(|&j| used.iter().map(|&i| y[j][i].abs()).fold(0.0, f64::max)).collect();
    if let Some(k) = scales.iter().position(|&s| !(s > 0.0 && s.is_finite())) {
        return Err(Error::Numeric(format!("response channel {} is zero or non-finite: nothing to fit", channels[k])));
    }
    let mut ls = TallLeastSquares::new(cols);
    for &i in &used {
        let sw = w[i].sqrt();
        let powers =
            channels.iter().zip(&scales).flat_map(|(&j, s)| (1..=degree).map(move |k| (y[j][i] / s).powi(k as i32)));
        ls.push(std::iter::once(sw).chain(powers.map(|v| sw * v)), sw * r[i]);
    }
    let (c, rss) = ls.solve().map_err(|e| Error::Numeric(format!("nonlinearity {e}")))?;
    let polys = channels
        .iter()
        .enumerate()
        .map(|(ci, &j)| {
            let mut coefficients = vec![if ci == 0 { c[0] } else { 0.0 }];
            coefficients.extend((1..=degree).map(|k| c[1 + ci * degree + k - 1] / scales[ci].powi(k as i32)));
            (j, Polynomial::new(coefficients))
        })
        .collect();
    Ok((polys, rss))
}

/// Runs the same multichannel drive `repeats` times and averages the responses, adding
/// independent noise per run and channel (stream IDENT_STREAM_BASE + repeat + channel·2²⁰).
pub fn averaged_response_mimo(
    system: &mut dyn System,
    drive: &[Vec<f64>],
    mode: RunMode,
    repeats: usize,
    noise: Option<MeasurementNoise>,
) -> Result<Channels> {
    if repeats == 0 {
        return Err(Error::invalid("identification needs at least one repeat"));
    }
    let mut sum: Option<Channels> = None;
    for r in 0..repeats {
        let mut y = system.run(drive, mode)?;
        if let Some(noise) = &noise {
            for (c, yc) in y.iter_mut().enumerate() {
                let sigma = noise_sigma(noise, yc)?;
                add_record_noise(sigma, noise.seed, IDENT_STREAM_BASE + r as u64 + ((c as u64) << 20), yc);
            }
        }
        match sum.as_mut() {
            None => sum = Some(y),
            Some(s) => s.iter_mut().flatten().zip(y.iter().flatten()).for_each(|(a, b)| *a += b),
        }
    }
    let mut sum = sum.expect("repeats >= 1");
    sum.iter_mut().flatten().for_each(|v| *v /= repeats as f64);
    Ok(sum)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ident::RecordSelection;
    use nalgebra::DMatrix;
    use num_complex::Complex64;

    /// With C̃ = I (identity bins) the fit sees r = x − y exactly: an additive cubic in two
    /// responses is recovered.
    #[test]
    fn additive_fit_recovers_known_polynomials() {
        let n = 256;
        let bins = vec![DMatrix::<Complex64>::identity(2, 2); n / 2 + 1];
        let mut c = BlockCirculant::new(&bins, n).unwrap();
        let y: Channels = vec![
            (0..n).map(|i| (0.05 * i as f64).sin()).collect(),
            (0..n).map(|i| 0.5 * (0.13 * i as f64 + 1.0).cos()).collect(),
        ];
        let x: Channels = (0..2)
            .map(|d| {
                (0..n)
                    .map(|i| {
                        let (a, b) = (y[0][i], y[1][i]);
                        y[d][i] + if d == 0 { 0.1 + 0.4 * a.powi(3) - 0.2 * b * b } else { 0.3 * b.powi(3) + 0.05 * a }
                    })
                    .collect()
            })
            .collect();
        let opts = IdentOptions { selection: RecordSelection::Full, ..IdentOptions::new(64.0) };
        let q = identify_response_nonlinearity(&x, &y, &mut c, &opts, Coupling::Full).unwrap();
        let expect = [
            [vec![0.1, 0.0, 0.0, 0.4], vec![0.0, 0.0, -0.2, 0.0]],
            [vec![0.0, 0.05, 0.0, 0.0], vec![0.0, 0.0, 0.0, 0.3]],
        ];
        for (i, row) in expect.iter().enumerate() {
            for (j, want) in row.iter().enumerate() {
                let got = &q.terms[i][j].as_ref().unwrap().coefficients;
                for (a, b) in got.iter().zip(want) {
                    assert!((a - b).abs() < 1e-9, "q_{i}{j}: {got:?}");
                }
            }
            assert!(q.residual_rms[i] < 1e-10);
        }
        let d = identify_response_nonlinearity(&x, &y, &mut c, &opts, Coupling::Diagonal).unwrap();
        assert!(d.terms[0][1].is_none() && d.terms[1][1].is_some());

        // BIC over degrees 1..=7 with a little wideband disturbance (sin of i², deterministic)
        // picks the cubic the data were made with, and its coefficients.
        let noisy: Channels = x
            .iter()
            .map(|c| c.iter().enumerate().map(|(i, v)| v + 1e-3 * (0.7 * (i * i) as f64).sin()).collect())
            .collect();
        let auto = IdentOptions { degree: DegreeChoice::Bic { max: 7 }, ..opts };
        let q = identify_response_nonlinearity(&noisy, &y, &mut c, &auto, Coupling::Full).unwrap();
        let degrees: Vec<usize> = q.terms.iter().flatten().flatten().map(|p| p.coefficients.len() - 1).collect();
        assert_eq!(degrees, [3, 3, 3, 3], "BIC chose {degrees:?}");
        let a3 = q.terms[0][0].as_ref().unwrap().coefficients[3];
        assert!((a3 - 0.4).abs() < 0.01, "a3 {a3}");
        let zero = IdentOptions { degree: DegreeChoice::Bic { max: 0 }, ..opts };
        assert!(identify_response_nonlinearity(&noisy, &y, &mut c, &zero, Coupling::Full).is_err());
    }
}
