//! Linear coordinate transforms of response records for the MIMO nonlinearity: z = L(Σ_j w_j y_j)
//! with L diagonal in the DFT basis (identity, derivative, integral), applied by FFT.
//!
//! Why: a rig's nonlinear elements are often functions of a *rate* or of a filtered response
//! (the quarter car's damper is a function of travel rate), which no static polynomial of the
//! measured channels represents. Derivatives act only up to `band.hi` (they amplify noise like ω)
//! and integrals only from `band.lo` (they blow up at DC), so every operator is bounded.

use std::f64::consts::PI;

use num_complex::Complex64;

use crate::circulant::Spectral;
use crate::error::{Error, Result};
use crate::signal::Band;

/// A linear operator on a record, one complex gain per DFT bin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Operator {
    Identity,
    /// d/dt: jω for bins at or below the band's upper edge, zero above.
    Derivative,
    /// d²/dt²: −ω² at or below the upper edge.
    SecondDerivative,
    /// ∫dt: 1/(jω) for bins at or above the band's lower edge (and above DC), zero below.
    Integral,
    /// ∫∫dt²: −1/ω² at or above the lower edge.
    DoubleIntegral,
}

impl Operator {
    /// The gain at `f` Hz; `band` bounds where derivatives and integrals act.
    pub fn gain(self, f: f64, band: Band) -> Complex64 {
        let jw = Complex64::new(0.0, 2.0 * PI * f);
        let (low_ok, high_ok) = (f > 0.0 && f >= band.lo, f <= band.hi);
        match self {
            Operator::Identity => Complex64::new(1.0, 0.0),
            Operator::Derivative if high_ok => jw,
            Operator::SecondDerivative if high_ok => jw * jw,
            Operator::Integral if low_ok => 1.0 / jw,
            Operator::DoubleIntegral if low_ok => 1.0 / (jw * jw),
            _ => Complex64::new(0.0, 0.0),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Operator::Identity => "identity",
            Operator::Derivative => "derivative",
            Operator::SecondDerivative => "second derivative",
            Operator::Integral => "integral",
            Operator::DoubleIntegral => "double integral",
        }
    }
}

/// A scalar coordinate of the responses: L applied to the channel combination Σ_j w_j y_j.
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinate {
    /// One weight per response channel.
    pub weights: Vec<f64>,
    pub operator: Operator,
}

impl Coordinate {
    /// Response channel `channel` of `n_outputs`, transformed by `operator`.
    pub fn channel(channel: usize, n_outputs: usize, operator: Operator) -> Coordinate {
        let mut weights = vec![0.0; n_outputs];
        if let Some(w) = weights.get_mut(channel) {
            *w = 1.0;
        }
        Coordinate { weights, operator }
    }
}

/// One term of the transformed nonlinearity: a polynomial of `degree` (no constant) in the
/// coordinate, plus b|z| if `abs`, plus `hinges` ramps (z − c_j)₊ with knots at quantiles of the
/// identification data (a linear spline), whose output is passed through each operator of
/// `shaping` with its own coefficients per drive channel (`[Operator::Identity]` is the paper's
/// static form).
#[derive(Clone, Debug, PartialEq)]
pub struct TermSpec {
    pub coordinate: Coordinate,
    pub degree: usize,
    /// Adds |z| to the basis: the kink of a law whose slope differs on the two sides of zero
    /// (an asymmetric damper), which low even powers only smear.
    pub abs: bool,
    /// Ramps (z − c_j)₊ at the j/(hinges + 1) quantiles of z: a blow-off knee or a bump stop's
    /// onset, and linear (not polynomial) growth beyond the data, so q′ stays bounded where the
    /// iteration leaves the identified range.
    pub hinges: usize,
    pub shaping: Vec<Operator>,
}

impl TermSpec {
    /// A polynomial of `degree` in the coordinate, added to every drive channel as it is.
    pub fn new(coordinate: Coordinate, degree: usize) -> TermSpec {
        TermSpec { coordinate, degree, abs: false, hinges: 0, shaping: vec![Operator::Identity] }
    }
}

/// Applies [`Operator`]s and [`Coordinate`]s to records of one length with one FFT plan.
#[derive(Clone)]
pub struct OperatorBank {
    spectral: Spectral,
    band: Band,
    fs: f64,
}

impl OperatorBank {
    pub fn new(n: usize, fs: f64, band: Band) -> Result<OperatorBank> {
        if !(fs > 0.0 && fs.is_finite()) {
            return Err(Error::invalid(format!("sample rate must be positive, got {fs}")));
        }
        Band::new(band.lo, band.hi)?;
        Ok(OperatorBank { spectral: Spectral::new(n)?, band, fs })
    }

    pub fn len(&self) -> usize {
        self.spectral.len()
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    pub fn band(&self) -> Band {
        self.band
    }

    /// L x into `out` (copied for the identity, no FFT).
    pub fn apply_into(&mut self, operator: Operator, x: &[f64], out: &mut [f64]) {
        if operator == Operator::Identity {
            out.copy_from_slice(x);
            return;
        }
        let (band, df) = (self.band, self.fs / self.spectral.len() as f64);
        self.spectral.filter_into(x, out, |l| operator.gain(l as f64 * df, band));
    }

    /// z = L(Σ_j w_j y_j); `y` holds one record per response channel.
    pub fn coordinate(&mut self, c: &Coordinate, y: &[Vec<f64>]) -> Result<Vec<f64>> {
        if c.weights.len() != y.len() {
            return Err(Error::invalid(format!(
                "coordinate has {} channel weights, the record {} channels",
                c.weights.len(),
                y.len()
            )));
        }
        let n = self.len();
        let mut mix = vec![0.0; n];
        for (&w, yj) in c.weights.iter().zip(y).filter(|(w, _)| **w != 0.0) {
            mix.iter_mut().zip(yj).for_each(|(m, &v)| *m += w * v);
        }
        let mut z = vec![0.0; n];
        self.apply_into(c.operator, &mix, &mut z);
        Ok(z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spectral derivative and integral of an in-band sine are exact; out of band they vanish.
    #[test]
    fn operators_on_sines() {
        let (n, fs) = (512, 64.0);
        let mut bank = OperatorBank::new(n, fs, Band::new(0.5, 10.0).unwrap()).unwrap();
        let f = 4.0; // bin 32
        let w = 2.0 * PI * f;
        let t = |i: usize| i as f64 / fs;
        let x: Vec<f64> = (0..n).map(|i| (w * t(i)).sin()).collect();
        let mut out = vec![0.0; n];
        type Expected<'a> = Box<dyn Fn(usize) -> f64 + 'a>;
        let cases: [(Operator, Expected); 4] = [
            (Operator::Derivative, Box::new(|i| w * (w * t(i)).cos())),
            (Operator::SecondDerivative, Box::new(|i| -w * w * (w * t(i)).sin())),
            (Operator::Integral, Box::new(|i| -(w * t(i)).cos() / w)),
            (Operator::DoubleIntegral, Box::new(|i| -(w * t(i)).sin() / (w * w))),
        ];
        for (op, expect) in cases {
            bank.apply_into(op, &x, &mut out);
            let scale = (0..n).map(|i| expect(i).abs()).fold(0.0, f64::max);
            for (i, o) in out.iter().enumerate() {
                assert!((o - expect(i)).abs() < 1e-10 * scale, "{op:?} at {i}");
            }
        }
        let high: Vec<f64> = (0..n).map(|i| (2.0 * PI * 16.0 * t(i)).sin() + 0.3).collect();
        bank.apply_into(Operator::Derivative, &high, &mut out);
        assert!(out.iter().all(|v| v.abs() < 1e-10), "above band.hi the derivative is cut");
        bank.apply_into(Operator::Integral, &vec![0.3; n], &mut out);
        assert!(out.iter().all(|v| v.abs() < 1e-12), "DC is not integrated");
    }
}
