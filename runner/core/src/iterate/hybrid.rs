//! The hybrid method: sysid's identified inverse f̂⁻¹(y) = S⁻¹(C̃y + q(y)) as the start, improved
//! by what every run shows.
//!
//! - **Refit of q.** Every run is a full-level identification record for free: its pair (S·x, y)
//!   gives the points (y, S·x − C̃y) of eq. 18 at the target's own amplitudes. After each run q
//!   is fitted again (same degree and coupling) to the identification record's points and every
//!   run's, so the static part of the model is that of the operating point rather than of the
//!   identification sine.
//! - **The model's own step.** The direction is the model's drive difference
//!   f̂⁻¹(y⁽ⁿ⁾ + e) − f̂⁻¹(y⁽ⁿ⁾) = S⁻¹(C̃e + q(y^D) − q(y⁽ⁿ⁾)) rather than its tangent
//!   S⁻¹(C̃ + q′(y⁽ⁿ⁾))e: for a model that is right, x⁽ⁿ⁾ + λp = x⁽ⁿ⁾ + λ(x* − x⁽ⁿ⁾) whatever the
//!   error's size, where the tangent overshoots far from the target.
//! - **Secant corrections.** What the model cannot represent, the runs' secant pairs show: the
//!   part Δr = Δx − (f̂⁻¹(y₊) − f̂⁻¹(y)) of each run-to-run drive change that the model did not
//!   explain. A correction M with MΔy = Δr for the pairs, each the least change (Frobenius) of the
//!   one before along Δy (Broyden's update, of the model's error rather than of the Jacobian),
//!   adds Me to the step. Matrix-free: M = Σ_j u_j v_jᵀ over the most recent [`SECANT_MEMORY`]
//!   pairs, rebuilt with the current q after every refit; for a model that is right, Δr = 0 and M
//!   vanishes. Any number of channels.
//!
//! Before any run it is sysid: x⁽⁰⁾ is eq. 21's. Static polynomials of the responses only.

use super::settling_tail::SettlingTail;
use super::stacked::{axpy, diff, dot, sum};
use super::strategy::{Channels, Strategy};
use crate::circulant::Circulant;
use crate::circulant_block::BlockCirculant;
use crate::error::{Error, Result};
use crate::hold::AppliedHold;
use crate::ident::{Coupling, ResponseNonlinearity, fit_points, fit_response_nonlinearity};
use crate::ident::{DegreeChoice, IdentOptions};

/// Secant pairs kept: the runs of a study (9) less the first.
pub const SECANT_MEMORY: usize = 8;

#[derive(Clone)]
pub struct Hybrid {
    c_tilde: BlockCirculant,
    /// The hold's transfer S (x = S⁻¹(C̃y + q(y))), when C̃ is a continuous-time model.
    hold: Option<Circulant>,
    q: ResponseNonlinearity,
    refit: Refit,
    /// (x, y) of the runs whose pairs the corrections use, oldest first.
    runs: Vec<(Channels, Channels)>,
    /// M = Σ u_j v_jᵀ, rebuilt after every run.
    corrections: Vec<(Channels, Channels)>,
    /// f̂⁻¹ of the latest response, with the current q.
    latest_inverse: Option<Channels>,
    /// Transient mode: the model applied to the record with a settling tail.
    tail: Option<SettlingTail>,
    /// Runs observed, and how many of them the current q was fitted to (0: the identification's q).
    observed: usize,
    fitted_to: usize,
}

/// The points q is fitted to, growing by one record per run: records of any lengths end to end
/// (the identification's may be shorter than the runs'), each with its own selection weights.
#[derive(Clone)]
struct Refit {
    options: IdentOptions,
    coupling: Coupling,
    degree: usize,
    y: Channels,
    r: Channels,
    w: Vec<f64>,
}

impl Hybrid {
    /// `c_tilde` and `q` as sysid's; `ident` the identification record's fit points (y, r, w):
    /// the responses, r = S·x − C̃y as `fit_points` forms them with the C̃ of that record's
    /// length, and its selection weights, which the refits keep; `options` and `coupling` those q
    /// was identified with. The identification record may be shorter than the runs'.
    pub fn new(
        c_tilde: BlockCirculant,
        q: ResponseNonlinearity,
        ident: (Channels, Channels, Vec<f64>),
        options: IdentOptions,
        coupling: Coupling,
        hold: Option<(AppliedHold, f64)>,
    ) -> Result<Hybrid> {
        let (n_in, n_out, n) = (c_tilde.rows(), c_tilde.cols(), c_tilde.len());
        if q.n_inputs() != n_in || q.n_outputs() != n_out {
            return Err(Error::invalid(format!(
                "nonlinearity is {} × {}, the linear inverse {n_in} × {n_out}",
                q.n_inputs(),
                q.n_outputs()
            )));
        }
        if !finite(&q) {
            return Err(Error::invalid("nonlinearity coefficients must be finite"));
        }
        let (y, r, w) = ident;
        if y.len() != n_out || r.len() != n_in || y.iter().chain(&r).any(|c| c.len() != w.len()) {
            return Err(Error::invalid(format!(
                "the identification's fit points must be {n_out} responses and {n_in} residuals of its {} weights",
                w.len()
            )));
        }
        let hold = hold.map(|(h, fs)| Circulant::new(&h.bins(n, fs), n)).transpose()?;
        let degree = q.degree();
        Ok(Hybrid {
            c_tilde,
            hold,
            q,
            refit: Refit { options, coupling, degree, y, r, w },
            runs: Vec::new(),
            corrections: Vec::new(),
            latest_inverse: None,
            tail: None,
            observed: 0,
            fitted_to: 0,
        })
    }

    /// For records from rest (transient mode): the model applies `c_tilde_2n` (the same linear
    /// inverse at twice the record length, e.g. the rational fit evaluated at 2N bins) to each
    /// record extended by a settling tail of `decay` samples ([`SettlingTail`]).
    pub fn with_settling_tail(
        mut self,
        c_tilde_2n: BlockCirculant,
        decay: usize,
        hold: Option<(AppliedHold, f64)>,
    ) -> Result<Hybrid> {
        let c = &self.c_tilde;
        self.tail = Some(SettlingTail::new(c_tilde_2n, (c.rows(), c.cols(), c.len()), decay, hold)?);
        Ok(self)
    }

    /// The current q (refitted after every run).
    pub fn nonlinearity(&self) -> &ResponseNonlinearity {
        &self.q
    }

    /// Rank-one terms of the correction M in use.
    pub fn corrections(&self) -> usize {
        self.corrections.len()
    }

    /// f̂⁻¹(y) = S⁻¹(C̃y + q(y)), on the record with its settling tail in transient mode.
    fn model_inverse(&mut self, y: &[Vec<f64>]) -> Channels {
        if let Some(tail) = self.tail.as_mut() {
            let ext = tail.extend_all(y);
            let qv = self.q.eval(&ext);
            return tail.inverse_of_extended(&ext, &qv, y[0].len());
        }
        let mut x = self.c_tilde.apply(y);
        axpy(1.0, &self.q.eval(y), &mut x);
        match self.hold.as_mut() {
            Some(s) => x.iter().map(|c| s.apply_inverse(c)).collect(),
            None => x,
        }
    }

    /// M v.
    fn correct(&self, v: &[Vec<f64>]) -> Option<Channels> {
        let (u0, _) = self.corrections.first()?;
        let mut out: Channels = u0.iter().map(|c| vec![0.0; c.len()]).collect();
        for (u, w) in &self.corrections {
            axpy(dot(w, v), u, &mut out);
        }
        Some(out)
    }

    /// Fits q again to the identification record's points and every run's so far; a fit that
    /// fails (too few distinct points for the degree) keeps the current q.
    fn refit(&mut self, drive: &[Vec<f64>], response: &[Vec<f64>]) -> Result<()> {
        let n = self.c_tilde.len();
        let fitted: Channels = match self.hold.as_mut() {
            Some(s) => drive.iter().map(|c| s.apply(c)).collect(),
            None => drive.to_vec(),
        };
        let (y, r) = fit_points(&fitted, response, &mut self.c_tilde, &self.refit.options, n)?;
        let f = &mut self.refit;
        f.y.iter_mut().zip(y).for_each(|(a, b)| a.extend(b));
        f.r.iter_mut().zip(r).for_each(|(a, b)| a.extend(b));
        f.w.extend(f.options.selection.weights(n)?);
        if let Ok(q) = fit_response_nonlinearity(&f.y, &f.r, &f.w, DegreeChoice::Fixed(f.degree), f.coupling)
            && finite(&q)
        {
            self.q = q;
            self.fitted_to = self.observed;
        }
        Ok(())
    }

    /// M from the stored runs' pairs with the current model: u_j = (Δr_j − M_jΔy_j), v_j =
    /// Δy_j / (Δy_jᵀΔy_j), M_j the correction of the pairs before j.
    fn rebuild_corrections(&mut self) {
        self.corrections.clear();
        let runs = std::mem::take(&mut self.runs);
        // f̂⁻¹ of every stored response once (each enters two pairs); the latest is the step's base.
        let inverses: Vec<Channels> = runs.iter().map(|(_, y)| self.model_inverse(y)).collect();
        for (pair, inverse) in runs.windows(2).zip(inverses.windows(2)) {
            let ((x0, y0), (x1, y1)) = (&pair[0], &pair[1]);
            let dy = diff(y1, y0);
            let dd = dot(&dy, &dy);
            let explained = diff(&inverse[1], &inverse[0]);
            let mut u = diff(&diff(x1, x0), &explained);
            if let Some(m_dy) = self.correct(&dy) {
                u = diff(&u, &m_dy);
            }
            if !(dd > 0.0 && dd.is_finite()) || u.iter().flatten().any(|v| !v.is_finite()) {
                continue;
            }
            let v: Channels = dy.iter().map(|c| c.iter().map(|d| d / dd).collect()).collect();
            self.corrections.push((u, v));
        }
        self.runs = runs;
        self.latest_inverse = inverses.into_iter().last();
    }
}

fn finite(q: &ResponseNonlinearity) -> bool {
    q.terms.iter().flatten().flatten().all(|p| p.coefficients.iter().all(|a| a.is_finite()))
}

impl Strategy for Hybrid {
    fn name(&self) -> &'static str {
        "hybrid"
    }
    fn record_len(&self) -> usize {
        self.c_tilde.len()
    }
    fn n_inputs(&self) -> usize {
        self.c_tilde.rows()
    }
    fn n_outputs(&self) -> usize {
        self.c_tilde.cols()
    }
    fn initial_drive(&mut self, target: &[Vec<f64>]) -> Result<Channels> {
        Ok(self.model_inverse(target))
    }
    fn observe(&mut self, drive: &[Vec<f64>], response: &[Vec<f64>]) -> Result<()> {
        self.observed += 1;
        self.refit(drive, response)?;
        if self.runs.len() == SECANT_MEMORY + 1 {
            self.runs.remove(0);
        }
        self.runs.push((drive.to_vec(), response.to_vec()));
        self.rebuild_corrections();
        Ok(())
    }
    fn direction(&mut self, error: &[Vec<f64>]) -> Result<Channels> {
        let aim = match self.runs.last() {
            Some((_, y)) => sum(y, error),
            None => return Err(Error::invalid("hybrid direction requested before any run")),
        };
        let mut p = self.model_inverse(&aim);
        let base = self.latest_inverse.as_ref().expect("set with the latest run");
        p = diff(&p, base);
        if let Some(m_e) = self.correct(error) {
            axpy(1.0, &m_e, &mut p);
        }
        Ok(p)
    }
    fn refitted_nonlinearity(&self) -> Option<(&ResponseNonlinearity, usize)> {
        Some((&self.q, self.fitted_to))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ident::{Polynomial, RecordSelection};
    use nalgebra::DMatrix;
    use num_complex::Complex64;

    fn bins(n: usize) -> Vec<DMatrix<Complex64>> {
        (0..=n / 2)
            .map(|l| {
                let t = l as f64 / n as f64;
                DMatrix::from_element(1, 1, Complex64::new(1.0 + 2.0 * t, 0.3 * t))
            })
            .collect()
    }

    fn cubic(a1: f64, a3: f64) -> ResponseNonlinearity {
        ResponseNonlinearity {
            terms: vec![vec![Some(Polynomial::new(vec![0.0, a1, 0.0, a3]))]],
            residual_rms: vec![0.0],
            samples_used: 0,
            scores: Vec::new(),
        }
    }

    fn record(n: usize, f: f64, s: f64) -> Channels {
        vec![(0..n).map(|i| s * (f * i as f64).sin() + 0.3 * s * (2.3 * f * i as f64).cos()).collect()]
    }

    /// x = C̃y + 0.4y³: a plant whose inverse is the model's form exactly.
    fn plant_inverse(c: &mut BlockCirculant, y: &Channels) -> Channels {
        let mut x = c.apply(y);
        x[0].iter_mut().zip(&y[0]).for_each(|(x, y)| *x += 0.4 * y * y * y);
        x
    }

    fn options() -> IdentOptions {
        IdentOptions { selection: RecordSelection::Full, ..IdentOptions::new(1.0) }
    }

    /// The hybrid on `n`-sample runs, its identification record `ident` (x, y) of its own length.
    fn hybrid(n: usize, q: ResponseNonlinearity, ident: (&Channels, &Channels)) -> Hybrid {
        let len = ident.1[0].len();
        let mut c_ident = BlockCirculant::new(&bins(len), len).unwrap();
        let (y, r) = fit_points(ident.0, ident.1, &mut c_ident, &options(), len).unwrap();
        let c = BlockCirculant::new(&bins(n), n).unwrap();
        Hybrid::new(c, q, (y, r, vec![1.0; len]), options(), Coupling::Diagonal, None).unwrap()
    }

    #[test]
    fn the_refit_recovers_the_cubic_of_the_runs() {
        // A plant whose inverse is exactly x = C̃y + 0.4 y³, started from a wrong a3 = 0.1: the
        // first refit (identification record and run 1, both exact points) recovers 0.4.
        let n = 64;
        let mut c = BlockCirculant::new(&bins(n), n).unwrap();
        let y_ident = record(n, 0.3, 0.5);
        let x_ident = plant_inverse(&mut c, &y_ident);
        let mut h = hybrid(n, cubic(0.0, 0.1), (&x_ident, &y_ident));
        let y1 = record(n, 0.2, 1.5);
        h.observe(&plant_inverse(&mut c, &y1), &y1).unwrap();
        let a = &h.nonlinearity().terms[0][0].as_ref().unwrap().coefficients;
        assert!((a[3] - 0.4).abs() < 1e-9 && a[1].abs() < 1e-9, "{a:?}");
    }

    #[test]
    fn the_refit_pools_a_shorter_identification_record_with_the_runs() {
        // Identification on 32 samples (its points formed with C̃ at 32 bins), runs on 64: the
        // refit fits both records end to end, and their exact points recover a3 = 0.4.
        let (n, len) = (64, 32);
        let mut c_ident = BlockCirculant::new(&bins(len), len).unwrap();
        let y_ident = record(len, 0.3, 0.5);
        let x_ident = plant_inverse(&mut c_ident, &y_ident);
        let mut h = hybrid(n, cubic(0.0, 0.1), (&x_ident, &y_ident));
        let mut c = BlockCirculant::new(&bins(n), n).unwrap();
        let y1 = record(n, 0.2, 1.5);
        h.observe(&plant_inverse(&mut c, &y1), &y1).unwrap();
        assert!(h.refit.y[0].len() == len + n && h.refit.r[0].len() == len + n && h.refit.w.len() == len + n);
        let a = &h.nonlinearity().terms[0][0].as_ref().unwrap().coefficients;
        assert!((a[3] - 0.4).abs() < 1e-9 && a[1].abs() < 1e-9, "{a:?}");
        // Points and weights of different lengths are refused, not fitted misaligned.
        let points = (y_ident.clone(), x_ident, vec![1.0; n]);
        let err = Hybrid::new(c, cubic(0.0, 0.1), points, options(), Coupling::Diagonal, None).err().unwrap();
        assert!(err.to_string().contains("of its 64 weights"), "{err}");
    }

    #[test]
    fn the_corrections_explain_what_the_model_did_not() {
        // A linear model q(y) = 0.1y: f̂⁻¹ is linear, so the step for e = Δy at the latest
        // response is the model's f̂⁻¹(Δy) plus MΔy, and M makes it the run's Δx exactly.
        let n = 32;
        let y0 = record(n, 0.4, 1.0);
        let x0 = record(n, 0.7, 1.0);
        let mut h = hybrid(n, cubic(0.1, 0.0), (&x0, &y0));
        h.refit.degree = 1;
        let (x1, y1) = (record(n, 0.9, 0.8), record(n, 0.5, 1.2));
        let (x2, y2) = (record(n, 0.35, 1.1), record(n, 0.6, 0.7));
        h.observe(&x1, &y1).unwrap();
        h.observe(&x2, &y2).unwrap();
        assert_eq!(h.corrections(), 1);
        let p = h.direction(&diff(&y2, &y1)).unwrap();
        for (a, b) in p.iter().flatten().zip(diff(&x2, &x1).iter().flatten()) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    }

    #[test]
    fn a_model_that_is_right_needs_no_correction_and_steps_to_the_answer() {
        // Runs of a plant whose inverse is the model's: every Δr is 0, M is 0, and the step from
        // any response y towards y^D = y + e is exactly f̂⁻¹(y^D) − f̂⁻¹(y), however large e.
        let n = 64;
        let mut c = BlockCirculant::new(&bins(n), n).unwrap();
        let y_ident = record(n, 0.3, 0.5);
        let x_ident = plant_inverse(&mut c, &y_ident);
        let mut h = hybrid(n, cubic(0.0, 0.4), (&x_ident, &y_ident));
        let (y1, y2, yd) = (record(n, 0.2, 1.5), record(n, 0.25, 1.4), record(n, 0.3, 2.5));
        h.observe(&plant_inverse(&mut c, &y1), &y1).unwrap();
        h.observe(&plant_inverse(&mut c, &y2), &y2).unwrap();
        let p = h.direction(&diff(&yd, &y2)).unwrap();
        let expected = diff(&plant_inverse(&mut c, &yd), &plant_inverse(&mut c, &y2));
        for (a, b) in p.iter().flatten().zip(expected.iter().flatten()) {
            assert!((a - b).abs() < 1e-8, "{a} vs {b}");
        }
        assert!(h.corrections.iter().all(|(u, _)| u.iter().flatten().all(|v| v.abs() < 1e-9)));
    }
}
