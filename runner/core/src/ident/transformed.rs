//! The MIMO nonlinearity in transformed response coordinates:
//! x_i = [C̃y]_i + a_i + Σ_k Σ_m M_m q_ikm(z_k), z_k = L_k y,
//! with L_k and the output shapings M_m linear operators applied by FFT ([`Operator`]).
//!
//! Why: eq. 18 with the static polynomials of [`super::ResponseNonlinearity`] assumes the
//! nonlinear force is a function of the measured responses at the same instant and enters the
//! drive as it is. On the quarter car it is a function of the travel *rate* (the damper) and of
//! the travel (the bump stop), and it reaches the road through the body and wheel dynamics, so
//! the coordinates need a derivative and the terms an output filter. The model stays linear in
//! its coefficients (one SVD least squares on x − C̃y for all drive channels), and its Jacobian
//! C̃e + Σ M_m[q_ikm′(z_k) ⊙ L_k e] costs a few FFTs: no N×N matrix (DESIGN.md note 7).

use nalgebra::DMatrix;

use super::response::{check_identification_records, fit_points};
use super::transform::{Coordinate, Operator, OperatorBank, TermSpec};
use crate::circulant::BandLimiter;
use crate::circulant_block::BlockCirculant;
use crate::error::{Error, Result};
use crate::ident::{IdentOptions, Polynomial};
use crate::signal::Band;
use crate::system::Channels;

/// What to fit: the terms, and the band in which their derivatives and integrals act (derivatives
/// cut above `band.hi`, integrals below `band.lo`; e.g. the drive band with its harmonics).
#[derive(Clone, Debug, PartialEq)]
pub struct TransformedStructure {
    pub terms: Vec<TermSpec>,
    pub band: Band,
    /// If set, x − C̃y and every term are band-passed to it before the least squares: the
    /// iteration band-limits every drive, so only the model inside the drive band matters, and
    /// outside it C̃ = H⁺ can be huge (a travel output has H → 0 at DC, so the mean travel the
    /// asymmetric damper pumps up maps to an enormous residual that swamps the fit).
    pub fit_band: Option<Band>,
}

impl TransformedStructure {
    fn check(&self, n_outputs: usize) -> Result<()> {
        if self.terms.is_empty() {
            return Err(Error::invalid("a transformed nonlinearity needs at least one term"));
        }
        for (k, t) in self.terms.iter().enumerate() {
            let w = &t.coordinate.weights;
            if w.len() != n_outputs {
                return Err(Error::invalid(format!(
                    "term {k}: coordinate has {} channel weights, the rig {n_outputs} response channels",
                    w.len()
                )));
            }
            if w.iter().any(|v| !v.is_finite()) || w.iter().all(|&v| v == 0.0) {
                return Err(Error::invalid(format!("term {k}: channel weights must be finite and not all zero")));
            }
            if t.degree == 0 || t.shaping.is_empty() {
                return Err(Error::invalid(format!("term {k}: needs a degree of at least 1 and a shaping operator")));
            }
        }
        Ok(())
    }
}

/// q(z) = a_1 z + … + a_d z^d + b|z| + Σ_j s_j (z − c_j)₊ (the constant lives in the model's
/// offset).
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Ascending powers; `powers.coefficients[0]` is unused (zero).
    pub powers: Polynomial,
    pub abs: f64,
    /// (knot c_j, slope s_j) of each ramp.
    pub hinges: Vec<(f64, f64)>,
}

impl Curve {
    pub fn new(powers: Vec<f64>, abs: f64) -> Curve {
        Curve { powers: Polynomial::new(powers), abs, hinges: Vec::new() }
    }
    pub fn eval(&self, z: f64) -> f64 {
        let ramps: f64 = self.hinges.iter().map(|&(c, s)| s * (z - c).max(0.0)).sum();
        self.powers.eval(z) + self.abs * z.abs() + ramps
    }
    /// q′(z), with sign(0) = 0 at the kink.
    pub fn derivative(&self, z: f64) -> f64 {
        let sign = if z > 0.0 {
            1.0
        } else if z < 0.0 {
            -1.0
        } else {
            0.0
        };
        let ramps: f64 = self.hinges.iter().filter(|&&(c, _)| z > c).map(|&(_, s)| s).sum();
        self.powers.derivative(z) + self.abs * sign + ramps
    }
    fn coefficients(&self) -> impl Iterator<Item = &f64> {
        let hinges = self.hinges.iter().flat_map(|(c, s)| [c, s]);
        self.powers.coefficients.iter().chain(std::iter::once(&self.abs)).chain(hinges)
    }
}

/// The fitted model. `curves[i][k][m]` is q_ikm (drive i, term k, the term's m-th shaping),
/// with no constant: the constant of drive i is `offset[i]`.
#[derive(Clone)]
pub struct TransformedNonlinearity {
    pub structure: TransformedStructure,
    pub curves: Vec<Vec<Vec<Curve>>>,
    pub offset: Vec<f64>,
    /// Weighted rms of x_i − [C̃y]_i − (model)_i per drive channel.
    pub residual_rms: Vec<f64>,
    bank: OperatorBank,
    /// The distinct shaping operators, each applied once per drive channel.
    shapings: Vec<Operator>,
}

impl TransformedNonlinearity {
    /// A model with given coefficients (`curves[i][k][m]` as in the struct), on `n`-sample
    /// records at `fs`.
    pub fn new(
        structure: TransformedStructure,
        curves: Vec<Vec<Vec<Curve>>>,
        offset: Vec<f64>,
        n: usize,
        fs: f64,
    ) -> Result<TransformedNonlinearity> {
        let n_out = structure.terms.first().map_or(0, |t| t.coordinate.weights.len());
        structure.check(n_out)?;
        if curves.len() != offset.len()
            || curves.iter().any(|row| {
                row.len() != structure.terms.len()
                    || row.iter().zip(&structure.terms).any(|(p, t)| p.len() != t.shaping.len())
            })
        {
            return Err(Error::invalid("transformed nonlinearity: coefficients do not match the terms"));
        }
        let mut shapings: Vec<Operator> = Vec::new();
        for op in structure.terms.iter().flat_map(|t| &t.shaping) {
            if !shapings.contains(op) {
                shapings.push(*op);
            }
        }
        let bank = OperatorBank::new(n, fs, structure.band)?;
        let residual_rms = vec![0.0; offset.len()];
        Ok(TransformedNonlinearity { structure, curves, offset, residual_rms, bank, shapings })
    }

    pub fn n_inputs(&self) -> usize {
        self.offset.len()
    }
    pub fn n_outputs(&self) -> usize {
        self.structure.terms[0].coordinate.weights.len()
    }
    pub fn record_len(&self) -> usize {
        self.bank.len()
    }

    /// z_k = L_k y for every term.
    pub fn coordinates(&mut self, y: &[Vec<f64>]) -> Result<Channels> {
        self.check_record(y, "response")?;
        let terms = &self.structure.terms;
        terms.iter().map(|t| self.bank.coordinate(&t.coordinate, y)).collect()
    }

    /// The nonlinear part a + Σ M q(L y) for every drive channel.
    pub fn eval(&mut self, y: &[Vec<f64>]) -> Result<Channels> {
        let z = self.coordinates(y)?;
        Ok(self.shaped_sum(&z, None))
    }

    /// Σ_k Σ_m M_m[q_ikm′(z_k) ⊙ L_k e]: the nonlinear part of the Jacobian at y applied to e.
    pub fn jacobian_apply(&mut self, y: &[Vec<f64>], e: &[Vec<f64>]) -> Result<Channels> {
        let z = self.coordinates(y)?;
        self.check_record(e, "error")?;
        let terms = &self.structure.terms;
        let d: Channels = terms.iter().map(|t| self.bank.coordinate(&t.coordinate, e)).collect::<Result<_>>()?;
        Ok(self.shaped_sum(&z, Some(&d)))
    }

    pub fn is_finite(&self) -> bool {
        self.offset
            .iter()
            .chain(self.curves.iter().flatten().flatten().flat_map(Curve::coefficients))
            .all(|a| a.is_finite())
    }

    fn check_record(&self, r: &[Vec<f64>], what: &str) -> Result<()> {
        let (c, n) = (self.n_outputs(), self.record_len());
        if r.len() != c || r.iter().any(|x| x.len() != n) {
            return Err(Error::invalid(format!(
                "the nonlinearity needs {c} {what} channels of {n} samples, got {} channels",
                r.len()
            )));
        }
        Ok(())
    }

    /// Per drive channel: for each shaping operator, the sum of q (or q′ ⊙ d) over the terms that
    /// use it, filtered once; plus the offset when evaluating the model.
    fn shaped_sum(&mut self, z: &[Vec<f64>], d: Option<&[Vec<f64>]>) -> Channels {
        let n = self.record_len();
        let (mut acc, mut filtered) = (vec![0.0; n], vec![0.0; n]);
        let mut out = Vec::with_capacity(self.n_inputs());
        for (i, rows) in self.curves.iter().enumerate() {
            let mut x = vec![if d.is_none() { self.offset[i] } else { 0.0 }; n];
            for &op in &self.shapings {
                acc.iter_mut().for_each(|a| *a = 0.0);
                for (k, (term, polys)) in self.structure.terms.iter().zip(rows).enumerate() {
                    for (_, q) in term.shaping.iter().zip(polys).filter(|(o, _)| **o == op) {
                        match d {
                            None => acc.iter_mut().zip(&z[k]).for_each(|(a, &v)| *a += q.eval(v)),
                            Some(d) => {
                                acc.iter_mut().zip(&z[k]).zip(&d[k]).for_each(|((a, &v), &e)| *a += q.derivative(v) * e)
                            }
                        }
                    }
                }
                self.bank.apply_into(op, &acc, &mut filtered);
                x.iter_mut().zip(&filtered).for_each(|(a, b)| *a += b);
            }
            out.push(x);
        }
        out
    }
}

/// One basis function of the least squares, in the coordinate scaled to [-1, 1].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Basis {
    Constant,
    Power(usize),
    Abs,
    /// The j-th ramp.
    Hinge(usize),
}

/// Fits the transformed model to r = x − C̃y (eq. 18 generalised) by one SVD least squares shared
/// by all drive channels. Low-pass and record selection as in
/// [`super::identify_response_nonlinearity`]; the degree is each term's own.
pub fn identify_transformed_nonlinearity(
    x: &[Vec<f64>],
    y: &[Vec<f64>],
    c_tilde: &mut BlockCirculant,
    options: &IdentOptions,
    structure: &TransformedStructure,
) -> Result<TransformedNonlinearity> {
    let (n_in, n_out, n) = (c_tilde.rows(), c_tilde.cols(), c_tilde.len());
    check_identification_records(x, y, n_in, n_out, n)?;
    structure.check(n_out)?;
    let (y, r) = fit_points(x, y, c_tilde, options, n)?;
    let mut fit_pass = structure.fit_band.map(|b| BandLimiter::new(b, n, options.sample_rate)).transpose()?;
    let mut project = |v: Vec<f64>| match fit_pass.as_mut() {
        Some(p) => p.apply(&v),
        None => v,
    };
    let r: Channels = r.into_iter().map(&mut project).collect();
    let w = options.selection.weights(n)?;
    let used: Vec<usize> = (0..n).filter(|&i| w[i] > 0.0).collect();
    let zero = |t: &TermSpec| vec![Curve::new(vec![0.0; t.degree + 1], 0.0); t.shaping.len()];
    let mut model = TransformedNonlinearity::new(
        structure.clone(),
        (0..n_in).map(|_| structure.terms.iter().map(zero).collect()).collect(),
        vec![0.0; n_in],
        n,
        options.sample_rate,
    )?;
    let z = model.coordinates(&y)?;

    // Columns: the constant, then M_m(φ(z_k/s_k)) for every term k, shaping m and basis function φ.
    let mut columns: Vec<(usize, usize, Basis, Vec<f64>)> =
        vec![(usize::MAX, 0, Basis::Constant, project(vec![1.0; n]))];
    let mut scales = Vec::with_capacity(z.len());
    for (k, (term, zk)) in structure.terms.iter().zip(&z).enumerate() {
        let s = used.iter().map(|&i| zk[i].abs()).fold(0.0, f64::max);
        if !(s > 0.0 && s.is_finite()) {
            return Err(Error::Numeric(format!(
                "term {k}: the coordinate ({} of the channel combination) is zero or non-finite: nothing to fit",
                term.coordinate.operator.name()
            )));
        }
        scales.push(s);
        let mut sorted: Vec<f64> = used.iter().map(|&i| zk[i]).collect();
        sorted.sort_by(f64::total_cmp);
        let knots: Vec<f64> = (1..=term.hinges).map(|j| sorted[j * sorted.len() / (term.hinges + 1)]).collect();
        for curve in model.curves.iter_mut().flat_map(|row| &mut row[k]) {
            curve.hinges = knots.iter().map(|&c| (c, 0.0)).collect();
        }
        let mut basis: Vec<Basis> = (1..=term.degree).map(Basis::Power).collect();
        basis.extend(term.abs.then_some(Basis::Abs));
        basis.extend((0..term.hinges).map(Basis::Hinge));
        for (m, &op) in term.shaping.iter().enumerate() {
            for &b in &basis {
                let phi: Vec<f64> = zk
                    .iter()
                    .map(|v| match b {
                        Basis::Power(p) => (v / s).powi(p as i32),
                        Basis::Abs => (v / s).abs(),
                        Basis::Hinge(j) => ((v - knots[j]) / s).max(0.0),
                        Basis::Constant => 1.0,
                    })
                    .collect();
                let mut col = vec![0.0; n];
                model.bank.apply_into(op, &phi, &mut col);
                columns.push((k, m, b, project(col)));
            }
        }
    }
    let sqrt_w: Vec<f64> = used.iter().map(|&i| w[i].sqrt()).collect();
    let norms: Vec<f64> = columns
        .iter()
        .map(|(_, _, _, c)| used.iter().zip(&sqrt_w).map(|(&i, sw)| (sw * c[i]).powi(2)).sum::<f64>().sqrt())
        .collect();
    // Columns the operators annihilate (e.g. content outside the band) carry nothing.
    let keep: Vec<usize> = (0..columns.len()).filter(|&c| norms[c] > 0.0 && norms[c].is_finite()).collect();
    if used.len() <= keep.len() {
        return Err(Error::invalid(format!(
            "a transformed fit of {} coefficients needs more samples, got {}",
            keep.len(),
            used.len()
        )));
    }
    let a =
        DMatrix::from_fn(used.len(), keep.len(), |row, c| sqrt_w[row] * columns[keep[c]].3[used[row]] / norms[keep[c]]);
    let b = DMatrix::from_fn(used.len(), n_in, |row, i| sqrt_w[row] * r[i][used[row]]);
    let solution = a
        .clone()
        .svd(true, true)
        .solve(&b, 1e-12)
        .map_err(|e| Error::Numeric(format!("transformed nonlinearity least squares: {e}")))?;
    let residual = &a * &solution - &b;
    let weight_sum: f64 = sqrt_w.iter().map(|s| s * s).sum();
    for i in 0..n_in {
        let mut offset = 0.0;
        for (c, &col) in keep.iter().enumerate() {
            let value = solution[(c, i)] / norms[col];
            let (k, m, b, _) = columns[col];
            if b == Basis::Constant {
                offset = value;
                continue;
            }
            let curve = &mut model.curves[i][k][m];
            match b {
                Basis::Power(p) => curve.powers.coefficients[p] = value / scales[k].powi(p as i32),
                Basis::Abs => curve.abs = value / scales[k],
                Basis::Hinge(j) => curve.hinges[j].1 = value / scales[k],
                Basis::Constant => {}
            }
        }
        model.offset[i] = offset;
        model.residual_rms[i] = (residual.column(i).norm_squared() / weight_sum).sqrt();
    }
    Ok(model)
}

/// The nonlinearity structure of MIMO sysid.
#[derive(Clone, Debug, PartialEq)]
pub enum SysidStructure {
    /// Static polynomials of the response channels ([`super::ResponseNonlinearity`]).
    Static(super::Coupling),
    /// Polynomials of transformed coordinates with output shaping ([`TransformedNonlinearity`]).
    Transformed(TransformedStructure),
}

impl Default for SysidStructure {
    fn default() -> SysidStructure {
        SysidStructure::Static(super::Coupling::Full)
    }
}

/// Displacement-and-rate coordinates of response channel `channel` (of `n_outputs`): a polynomial
/// of `degree` in the channel and one in its derivative plus |rate|, each shaped by the identity
/// and a double integral, derivatives up to three times the drive band's top (its harmonics,
/// below 0.49 fs), fitted in the drive band.
///
/// Why this form: a force between two masses that reaches a base drive (the quarter car's damper
/// and bump stop, between body and wheel, with the road under the tyre) enters the road as
/// ∬F/m_s + F (m_s + m_u)/(m_s k_t): a double integral plus a constant. |rate| is the kink of a
/// damper that is stiffer in rebound than in bump.
pub fn displacement_and_rate(
    channel: usize,
    n_outputs: usize,
    degree: usize,
    drive_band: Band,
    fs: f64,
) -> Result<TransformedStructure> {
    let band = Band::new(drive_band.lo, (3.0 * drive_band.hi).min(0.49 * fs))?;
    if channel >= n_outputs {
        return Err(Error::invalid(format!("response channel {channel} does not exist (the rig has {n_outputs})")));
    }
    let term = |op, abs| TermSpec {
        coordinate: Coordinate::channel(channel, n_outputs, op),
        degree,
        abs,
        hinges: 0,
        shaping: vec![Operator::Identity, Operator::DoubleIntegral],
    };
    Ok(TransformedStructure {
        terms: vec![term(Operator::Identity, false), term(Operator::Derivative, true)],
        band,
        fit_band: Some(drive_band),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ident::RecordSelection;
    use crate::iterate::Strategy;
    use crate::iterate::SystemIdentification;
    use nalgebra::DMatrix;
    use num_complex::Complex64;
    use std::f64::consts::PI;

    const N: usize = 512;
    const FS: f64 = 64.0;

    fn band() -> Band {
        Band::new(0.25, 20.0).unwrap()
    }

    /// Two response channels, sums of in-band sines.
    fn responses() -> Channels {
        let t = |i: usize| i as f64 / FS;
        vec![
            (0..N).map(|i| (2.0 * PI * 1.0 * t(i)).sin() + 0.4 * (2.0 * PI * 3.5 * t(i) + 0.3).cos()).collect(),
            (0..N).map(|i| 0.6 * (2.0 * PI * 2.0 * t(i) + 1.0).sin() - 0.2 * (2.0 * PI * 5.25 * t(i)).cos()).collect(),
        ]
    }

    /// z0 = y1 (static), z1 = d/dt (y0 − 0.5 y1), shaped by identity and double integral.
    fn structure() -> TransformedStructure {
        use Operator::*;
        TransformedStructure {
            terms: vec![
                TermSpec {
                    coordinate: Coordinate::channel(1, 2, Identity),
                    degree: 3,
                    abs: false,
                    hinges: 0,
                    shaping: vec![Identity],
                },
                TermSpec {
                    coordinate: Coordinate { weights: vec![1.0, -0.5], operator: Derivative },
                    degree: 2,
                    abs: true,
                    hinges: 2,
                    shaping: vec![Identity, DoubleIntegral],
                },
            ],
            band: band(),
            fit_band: None,
        }
    }

    fn curves() -> Vec<Vec<Vec<Curve>>> {
        vec![
            vec![
                vec![Curve::new(vec![0.0, 0.2, -0.3, 0.5], 0.0)],
                vec![Curve::new(vec![0.0, 0.01, 0.02], 0.03), Curve::new(vec![0.0, -0.4, 0.7], -0.2)],
            ],
            vec![
                vec![Curve::new(vec![0.0, 0.0, 0.1, 0.0], 0.0)],
                vec![Curve::new(vec![0.0, 0.0, -0.03], 0.0), Curve::new(vec![0.0, 0.5, 0.0], 0.1)],
            ],
        ]
    }

    /// A 2 × 2 linear inverse with frequency-dependent, coupled bins.
    fn c_tilde() -> BlockCirculant {
        let bins: Vec<DMatrix<Complex64>> = (0..=N / 2)
            .map(|l| {
                let s = Complex64::new(0.0, l as f64 / 40.0);
                DMatrix::from_row_slice(2, 2, &[1.0 + s * s * 0.1, s * 0.2, Complex64::new(0.3, 0.0), 1.0 / (1.0 + s)])
            })
            .collect();
        BlockCirculant::new(&bins, N).unwrap()
    }

    /// The known curves with ramps at the terciles of z1 (where the fit puts its knots) + `shift`.
    fn curves_with_ramps(y: &[Vec<f64>], shift: f64) -> Vec<Vec<Vec<Curve>>> {
        let mut bank = OperatorBank::new(N, FS, band()).unwrap();
        let mut z1 = bank.coordinate(&structure().terms[1].coordinate, y).unwrap();
        z1.sort_by(f64::total_cmp);
        let knots = [z1[N / 3] + shift, z1[2 * N / 3] + shift];
        let mut c = curves();
        for (i, row) in c.iter_mut().enumerate() {
            for (m, curve) in row[1].iter_mut().enumerate() {
                curve.hinges = knots.iter().enumerate().map(|(j, &k)| (k, 0.1 * (1 + i + j + m) as f64)).collect();
            }
        }
        c
    }

    #[test]
    fn fit_recovers_known_coefficients() {
        let y = responses();
        let mut truth =
            TransformedNonlinearity::new(structure(), curves_with_ramps(&y, 0.0), vec![0.05, -0.02], N, FS).unwrap();
        let mut c = c_tilde();
        let cy = c.apply(&y);
        let q = truth.eval(&y).unwrap();
        let x: Channels = cy.iter().zip(&q).map(|(a, b)| a.iter().zip(b).map(|(u, v)| u + v).collect()).collect();
        let opts = IdentOptions { selection: RecordSelection::Full, ..IdentOptions::new(FS) };
        let fit = identify_transformed_nonlinearity(&x, &y, &mut c, &opts, &structure()).unwrap();
        for (i, (got, want)) in fit.curves.iter().zip(curves_with_ramps(&y, 0.0)).enumerate() {
            for (a, b) in got.iter().flatten().zip(want.iter().flatten()) {
                for (u, v) in a.coefficients().zip(b.coefficients()) {
                    assert!((u - v).abs() < 1e-8, "drive {i}: {a:?} vs {b:?}");
                }
            }
            assert!((fit.offset[i] - [0.05, -0.02][i]).abs() < 1e-9, "offset {i}");
            assert!(fit.residual_rms[i] < 1e-9, "residual {i}: {}", fit.residual_rms[i]);
        }
    }

    /// The strategy's direction C̃e + Σ M[q′(Ly) ⊙ Le] against the central difference
    /// (x(y + εe) − x(y − εe)) / 2ε of its model x(y) = C̃y + q(y). Knots sit off the samples:
    /// at a kink the difference quotient is not the derivative.
    #[test]
    fn jacobian_matches_finite_difference_of_the_model() {
        let y = responses();
        let e: Channels = vec![
            (0..N).map(|i| (2.0 * PI * 2.5 * i as f64 / FS + 0.7).sin()).collect(),
            (0..N).map(|i| 0.3 * (2.0 * PI * 0.75 * i as f64 / FS).cos()).collect(),
        ];
        let q =
            TransformedNonlinearity::new(structure(), curves_with_ramps(&y, 1e-3), vec![0.05, -0.02], N, FS).unwrap();
        let mut s = SystemIdentification::new(c_tilde(), q).unwrap();
        s.observe(&[vec![0.0; N], vec![0.0; N]], &y).unwrap();
        let jacobian = s.direction(&e).unwrap();
        let eps = 1e-5;
        let shifted = |sign: f64| -> Channels {
            y.iter().zip(&e).map(|(a, b)| a.iter().zip(b).map(|(u, v)| u + sign * eps * v).collect()).collect()
        };
        let (plus, minus) = (s.initial_drive(&shifted(1.0)).unwrap(), s.initial_drive(&shifted(-1.0)).unwrap());
        let scale = jacobian.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
        for c in 0..2 {
            for i in 0..N {
                let fd = (plus[c][i] - minus[c][i]) / (2.0 * eps);
                assert!(
                    (fd - jacobian[c][i]).abs() < 1e-7 * scale,
                    "channel {c} sample {i}: {fd} vs {}",
                    jacobian[c][i]
                );
            }
        }
        let nonlinear = s.nonlinearity().clone().jacobian_apply(&y, &e).unwrap();
        assert!(nonlinear.iter().flatten().any(|v| v.abs() > 1e-2 * scale), "the nonlinear part is exercised");
    }
}
