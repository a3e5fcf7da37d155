//! FRF matrices of multi-input, multi-output rigs: H1 = Syx Sxx⁻¹ per bin, multiple coherence,
//! condition number, and entry-wise rational smoothing.
//!
//! Every input is driven at once with its own periodic-noise realisation (independent random
//! phases from its own ChaCha stream), so the inputs are uncorrelated and Sxx, averaged over at
//! least n_inputs frames, is invertible in the band. Spectra use Sxx = ⟨X Xᴴ⟩ (n_in × n_in) and
//! Syx = ⟨Y Xᴴ⟩ (n_out × n_in), so H1 = Syx Sxx⁻¹ minimises the output noise in least squares.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::fit::{FitConfig, fit_rational_points};
use super::rational::RationalModel;
use super::spectra::Frf;
use crate::circulant::Spectral;
use crate::error::{Error, Result};
use crate::signal::{Band, MeasurementNoise, NoiseSource, PeriodicNoise, RandomSpec, signal_rng};
use crate::system::{RunMode, System};

/// A multi-input periodic-random FRF measurement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrfMatrixConfig {
    /// Band, rms and shape of each input's excitation (the same spec for every input).
    pub excitation: RandomSpec,
    pub frame_len: usize,
    /// Frames averaged; at least the number of inputs, or Sxx is singular.
    pub frames: usize,
    /// Periods discarded before each measured frame (periodic steady state).
    pub lead_in: usize,
    /// Input c draws its phases from stream c of this seed.
    pub seed: u64,
    /// Noise added to every response channel (one generator, channels in turn).
    pub noise: Option<MeasurementNoise>,
}

/// Frame-averaged spectral matrices at bins 0..=N/2.
#[derive(Clone, Debug)]
pub struct FrfMatrix {
    pub fs: f64,
    pub frame_len: usize,
    pub frames: usize,
    pub band: Band,
    /// ⟨X Xᴴ⟩ per bin.
    pub sxx: Vec<DMatrix<Complex64>>,
    /// ⟨Y Xᴴ⟩ per bin.
    pub syx: Vec<DMatrix<Complex64>>,
    /// ⟨Y Yᴴ⟩ per bin.
    pub syy: Vec<DMatrix<Complex64>>,
}

/// Measures the FRF matrix of every output against every input.
pub fn measure_matrix(system: &mut dyn System, cfg: &FrfMatrixConfig) -> Result<FrfMatrix> {
    let (n_in, n_out, n) = (system.n_inputs(), system.n_outputs(), cfg.frame_len);
    if cfg.frames < n_in {
        return Err(Error::invalid(format!(
            "an FRF matrix of {n_in} inputs needs at least {n_in} frames, got {}",
            cfg.frames
        )));
    }
    let fs = system.sample_rate();
    let mut generator = PeriodicNoise::new(n, fs, &cfg.excitation)?;
    let mut rngs: Vec<_> = (0..n_in)
        .map(|c| {
            let mut rng = signal_rng(cfg.seed);
            rng.set_stream(c as u64);
            rng
        })
        .collect();
    let mut noise = cfg.noise.as_ref().map(NoiseSource::new).transpose()?;
    let mut spectral = Spectral::new(n)?;
    let bins = n / 2 + 1;
    let mut sxx = vec![DMatrix::<Complex64>::zeros(n_in, n_in); bins];
    let mut syx = vec![DMatrix::<Complex64>::zeros(n_out, n_in); bins];
    let mut syy = vec![DMatrix::<Complex64>::zeros(n_out, n_out); bins];
    let mut drive = vec![vec![0.0; n]; n_in];
    for _ in 0..cfg.frames {
        for (d, rng) in drive.iter_mut().zip(rngs.iter_mut()) {
            generator.fill(rng, d)?;
        }
        let mut response = system.run(&drive, RunMode::Periodic { lead_in: cfg.lead_in })?;
        if response.len() != n_out || response.iter().any(|y| y.len() != n) {
            return Err(Error::Numeric(format!(
                "system returned a response that is not {n_out} channels of {n} samples"
            )));
        }
        if let Some(noise) = noise.as_mut() {
            response.iter_mut().for_each(|y| {
                noise.add(y);
            });
        }
        let x: Vec<Vec<Complex64>> = drive.iter().map(|d| spectral.half_spectrum(d)).collect();
        let y: Vec<Vec<Complex64>> = response.iter().map(|r| spectral.half_spectrum(r)).collect();
        for l in 0..bins {
            for i in 0..n_in {
                for j in 0..n_in {
                    sxx[l][(i, j)] += x[i][l] * x[j][l].conj();
                }
            }
            for i in 0..n_out {
                for j in 0..n_in {
                    syx[l][(i, j)] += y[i][l] * x[j][l].conj();
                }
                for j in 0..n_out {
                    syy[l][(i, j)] += y[i][l] * y[j][l].conj();
                }
            }
        }
    }
    let m = cfg.frames as f64;
    sxx.iter_mut().chain(syx.iter_mut()).chain(syy.iter_mut()).for_each(|s| s.unscale_mut(m));
    Ok(FrfMatrix { fs, frame_len: n, frames: cfg.frames, band: cfg.excitation.band, sxx, syx, syy })
}

impl FrfMatrix {
    /// A one-channel measurement as the 1 × 1 matrix; `None` without a known band.
    pub fn from_single(frf: &Frf) -> Option<FrfMatrix> {
        let one = |z: Complex64| DMatrix::from_element(1, 1, z);
        Some(FrfMatrix {
            fs: frf.fs,
            frame_len: frf.frame_len,
            frames: frf.frames,
            band: frf.band?,
            sxx: frf.sxx.iter().map(|&s| one(Complex64::new(s, 0.0))).collect(),
            syx: frf.sxy.iter().map(|&s| one(s)).collect(),
            syy: frf.syy.iter().map(|&s| one(Complex64::new(s, 0.0))).collect(),
        })
    }

    pub fn n_inputs(&self) -> usize {
        self.sxx[0].nrows()
    }
    pub fn n_outputs(&self) -> usize {
        self.syx[0].nrows()
    }
    pub fn frequency(&self, bin: usize) -> f64 {
        bin as f64 * self.fs / self.frame_len as f64
    }
    /// The excited bins (DC excluded).
    pub fn band_bins(&self) -> std::ops::RangeInclusive<usize> {
        self.band.bins(self.frame_len, self.fs)
    }

    /// H1(l) = Syx Sxx⁻¹ at an excited bin; None outside the excitation band (where Sxx holds
    /// only rounding) or where Sxx is singular.
    pub fn h1_at(&self, l: usize) -> Option<DMatrix<Complex64>> {
        if !self.band_bins().contains(&l) {
            return None;
        }
        let inv = self.sxx[l].clone().try_inverse()?;
        let h = &self.syx[l] * inv;
        h.iter().all(|v| v.re.is_finite() && v.im.is_finite()).then_some(h)
    }

    /// Multiple coherence of output i at bin l: the fraction of its power the inputs explain
    /// linearly, (Syx Sxx⁻¹ Sxy)_ii / Syy_ii, in [0, 1] (0 where H1 does not exist).
    pub fn multiple_coherence(&self, output: usize, l: usize) -> f64 {
        let Some(h) = self.h1_at(l) else { return 0.0 };
        let explained = (&h * self.syx[l].adjoint())[(output, output)].re;
        let total = self.syy[l][(output, output)].re;
        if total > 0.0 { (explained / total).clamp(0.0, 1.0) } else { 0.0 }
    }

    /// σ_max/σ_min of H1 at bin l (infinite where H1 does not exist or is rank-deficient).
    pub fn condition(&self, l: usize) -> f64 {
        let Some(h) = self.h1_at(l) else { return f64::INFINITY };
        let s = h.svd(false, false).singular_values;
        let (max, min) = (s.max(), s.min());
        if min > 0.0 { max / min } else { f64::INFINITY }
    }

    /// The inverse FRF estimated directly by regressing the drive on the response:
    /// G(l) = Sxy Syy⁺ (n_in × n_out) at the excited bins, zero elsewhere (the iteration
    /// band-limits every drive update, so only in-band bins act), with Syy inverted by the
    /// truncated SVD of `relative_cutoff`. For a rig whose inverse is linear in the measured
    /// responses even though the rig is not (the quarter car seen through body acceleration and
    /// travel), this is the exact inverse where C_h⁺ is only the least-squares one.
    pub fn inverse_estimate_bins(&self, relative_cutoff: f64) -> Vec<DMatrix<Complex64>> {
        (0..self.sxx.len())
            .map(|l| {
                if !self.band_bins().contains(&l) {
                    return DMatrix::zeros(self.n_inputs(), self.n_outputs());
                }
                let (syy_pinv, _, _) = crate::circulant_block::truncated_pseudo_inverse(&self.syy[l], relative_cutoff);
                self.syx[l].adjoint() * syy_pinv
            })
            .collect()
    }

    /// Fits every entry H_ij over the band with `cfg` (orders, iterations), weighting each bin by
    /// the multiple coherence of output i.
    pub fn fit_rational(&self, cfg: &FitConfig) -> Result<RationalMatrix> {
        self.fit_rational_divided(cfg, |_| Complex64::new(1.0, 0.0))
    }

    /// [`FrfMatrix::fit_rational`] of H/S, a known scalar factor S(f) (Hz) removed from every
    /// entry: with S the rig's hold the models are the continuous-time plant (see
    /// [`super::fit_rational_divided`]).
    pub fn fit_rational_divided(&self, cfg: &FitConfig, divisor: impl Fn(f64) -> Complex64) -> Result<RationalMatrix> {
        let bins: Vec<usize> = self.band_bins().collect();
        let freq: Vec<f64> = bins.iter().map(|&l| self.frequency(l)).collect();
        let h: Vec<Option<DMatrix<Complex64>>> = bins.iter().map(|&l| self.h1_at(l)).collect();
        let mut models = Vec::with_capacity(self.n_outputs() * self.n_inputs());
        for i in 0..self.n_outputs() {
            let weights: Vec<f64> = bins
                .iter()
                .zip(&h)
                .map(|(&l, h)| if h.is_some() { self.multiple_coherence(i, l) } else { 0.0 })
                .collect();
            for j in 0..self.n_inputs() {
                let values: Vec<Complex64> = h
                    .iter()
                    .zip(&freq)
                    .map(|(h, &f)| h.as_ref().map_or(Complex64::new(f64::NAN, 0.0), |h| h[(i, j)] / divisor(f)))
                    .collect();
                let model = fit_rational_points(&freq, &values, &weights, cfg)
                    .map_err(|e| Error::Numeric(format!("rational fit of FRF entry (output {i}, input {j}): {e}")))?;
                models.push(model);
            }
        }
        Ok(RationalMatrix { rows: self.n_outputs(), cols: self.n_inputs(), models })
    }
}

/// A matrix of rational transfer functions: the smoothed FRF matrix, evaluable at any bin.
#[derive(Clone, Debug)]
pub struct RationalMatrix {
    pub rows: usize,
    pub cols: usize,
    /// Row-major entries.
    pub models: Vec<RationalModel>,
}

impl RationalMatrix {
    pub fn entry(&self, i: usize, j: usize) -> &RationalModel {
        &self.models[i * self.cols + j]
    }

    pub fn eval(&self, f_hz: f64) -> DMatrix<Complex64> {
        DMatrix::from_fn(self.rows, self.cols, |i, j| self.entry(i, j).eval(f_hz))
    }

    /// H(l) at every bin 0..=n/2 of an n-sample record at fs (DESIGN.md note 2).
    pub fn eval_bins(&self, n: usize, fs: f64) -> Vec<DMatrix<Complex64>> {
        (0..=n / 2).map(|l| self.eval(l as f64 * fs / n as f64)).collect()
    }
}
