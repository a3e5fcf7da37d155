//! The measurements each iteration method needs, and the strategy built from them, on a rig of
//! any channel count: a one-channel rig is the 1 × 1 case of the same FRF matrix, fit,
//! identification and strategy.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::kept::KeptFrf;
use super::method::Method;
use crate::error::{Error, Result};
use runner_core::AppliedHold;
use runner_core::circulant_block::{BlockCirculant, IllConditionedBin, PseudoInverse, truncated_pseudo_inverse};
use runner_core::frf::{FitConfig, FrfMatrix, FrfMatrixConfig, RationalMatrix, measure_matrix};
use runner_core::ident::{
    Coupling, ResponseNonlinearity, SysidStructure, averaged_response_mimo, fit_points, fit_response_nonlinearity,
    identify_transformed_nonlinearity,
};
use runner_core::ident::{DegreeChoice, IdentOptions, Polynomial, RecordSelection, held_drive};
use runner_core::iterate::{Channels, Hybrid, InverseNonlinearity, Strategy, SystemIdentification};
use runner_core::signal::{Band, MeasurementNoise, PeriodicNoise, RandomSpec, signal_rng, sine};
use runner_core::system::{RunMode, System};

/// Relative singular-value cutoff of the Syy pseudo-inverse in G = Sxy Syy⁺: far below the
/// C_h⁺ cutoff, because with fewer inputs than outputs Syy is nearly rank-deficient and its small
/// singular values carry the nonlinear part G must see. On one channel G is 1/H2.
pub const INVERSE_ESTIMATE_CUTOFF: f64 = 1e-6;

/// The orders of the rational fit smoothing every FRF entry, as given or by default: a
/// denominator of 2 × the response channels (a mass per response) and a numerator one below the
/// denominator (1/2 on a one-channel rig, the paper's; 3/4 on two responses).
pub fn fit_orders(responses: usize, num: Option<usize>, den: Option<usize>) -> (usize, usize) {
    let den = den.unwrap_or(2 * responses);
    (num.unwrap_or(den.saturating_sub(1)), den)
}

/// The excitation the nonlinearity is identified from (paper section 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IdentExcitation {
    /// A sine on every drive; its frequency is moved to the nearest DFT bin of the record
    /// ([`whole_period_frequency`]) so the record holds whole periods and has no end outliers.
    Sine { amplitude: f64, frequency_hz: f64 },
    /// Band-limited periodic noise over the study band; drive c uses seed + c.
    Random { rms: f64, seed: u64 },
}

impl IdentExcitation {
    /// The excitation in words, for reports (`drives`: the rig's drive channel count).
    pub fn describe(self, frequency_used: Option<f64>, drives: usize) -> String {
        match self {
            IdentExcitation::Sine { amplitude, frequency_hz } => {
                let f = frequency_used.unwrap_or(frequency_hz);
                let phases = if drives > 1 {
                    format!(" on every drive, drive c at phase c·180°/{drives}")
                } else {
                    String::new()
                };
                format!(
                    "sine of amplitude {} at {f} Hz (asked {frequency_hz} Hz, moved to whole periods in the record){phases}",
                    significant(amplitude)
                )
            }
            IdentExcitation::Random { rms, seed } => {
                let per = if drives > 1 { " per drive, seed + channel" } else { "" };
                format!("band-limited periodic noise of rms {}, seed {seed}{per}", significant(rms))
            }
        }
    }
}

/// `x` to five significant digits, without trailing zeros (2, 0.042426, 1.2346e-7).
pub fn significant(x: f64) -> String {
    let rounded: f64 = format!("{x:.4e}").parse().unwrap_or(x);
    if rounded == 0.0 || (1e-4..1e6).contains(&rounded.abs()) { rounded.to_string() } else { format!("{rounded:e}") }
}

/// Everything [`build_strategy`] needs beyond the rig and the record length.
#[derive(Clone, Debug, PartialEq)]
pub struct StudySetup {
    pub method: Method,
    /// The target's band: FRF excitation and fit band, and the iteration's drive band.
    pub band: Band,
    /// How identification runs are made (the iteration's mode).
    pub mode: RunMode,
    /// Drive rms per input of the FRF measurement: the full level for conventional, Broyden and
    /// inverse, the low level (paper: 0.1) for sysid.
    pub frf_rms: f64,
    pub frf_frames: usize,
    /// Samples per FRF frame when they differ from the record's (`None`: the record length).
    /// Sound for the methods that fit a rational model, which is evaluated at the record's
    /// bins whatever the frame; a long record then needs far fewer simulated samples.
    pub frf_frame_len: Option<usize>,
    /// Input c draws its phases from stream c of this seed.
    pub frf_seed: u64,
    /// An FRF measured before and reused: `frf_rms`, `frf_frames` and `frf_seed` then describe
    /// it, and none is measured.
    pub frf_file: Option<KeptFrf>,
    /// Numerator and denominator orders of the rational fit smoothing every FRF entry.
    pub fit_orders: (usize, usize),
    /// Measurement noise on every measured response; give `reference_rms` = the target's rms for
    /// the paper's convention (the same absolute noise at every level).
    pub noise: Option<MeasurementNoise>,
    pub ident: IdentExcitation,
    /// Identification runs averaged (paper: 5).
    pub ident_repeats: usize,
    /// Samples of the identification record when they differ from the record's (`None`: the
    /// record length). q is fitted with C̃ evaluated at this record's bins, so a long record's
    /// identification runs need not be long; the strategy's C̃ stays at the record's bins. Not
    /// for transformed coordinates, whose fit refines the strategy's C̃ itself.
    pub ident_frame_len: Option<usize>,
    /// Transient mode: the strategy's model (conventional, Broyden, sysid) acts on each record
    /// extended by a settling tail (the hybrid method always does in transient mode).
    pub settling_tail: bool,
    pub degree: DegreeChoice,
    pub selection: RecordSelection,
    /// Static polynomials of the responses (`degree` applies) or of transformed coordinates.
    pub structure: SysidStructure,
    pub pseudo_inverse: PseudoInverse,
    /// The rig's hold, when known: sysid then fits the FRF without it (H1/S, the continuous-time
    /// plant), q to S·x − C̃y, and models x = S⁻¹(C̃y + q(y)) (see `ident::held_drive`). `None`:
    /// the fit of H1 and the bare x (right only when the hold is negligible).
    pub hold: Option<AppliedHold>,
}

impl StudySetup {
    /// The paper's procedure (DESIGN.md): 10 periodic-noise frames; for sysid the FRF at rms 0.1
    /// and a cubic from the sine 2.0 at 1.4 Hz averaged over 5 runs, fitted on the reduced record
    /// (10% trimmed at each end). `full_level_rms` is the drive rms the target was made with.
    pub fn paper(method: Method, band: Band, mode: RunMode, full_level_rms: f64) -> StudySetup {
        StudySetup {
            method,
            band,
            mode,
            frf_rms: if method.identifies() { 0.1 } else { full_level_rms },
            frf_frames: 10,
            frf_frame_len: None,
            frf_seed: 1000,
            frf_file: None,
            fit_orders: (1, 2),
            noise: None,
            ident: IdentExcitation::Sine { amplitude: 2.0, frequency_hz: 1.4 },
            ident_repeats: 5,
            ident_frame_len: None,
            settling_tail: false,
            degree: DegreeChoice::Fixed(3),
            selection: RecordSelection::Trim { fraction: 0.1 },
            structure: SysidStructure::default(),
            pseudo_inverse: PseudoInverse::default(),
            hold: None,
        }
    }

    /// The low-pass applied before identifying under noise (DESIGN.md note 3): the band and its
    /// second and third harmonics, below Nyquist.
    pub fn ident_lowpass_hz(&self, fs: f64) -> Option<f64> {
        self.noise.map(|_| (3.0 * self.band.hi).min(0.49 * fs))
    }

    /// The hold the FRF fit and the sysid model account for: only sysid's model is
    /// continuous-time (x = S⁻¹(C̃y + q(y))); C_h is the sampled FRF.
    fn modelled_hold(&self) -> Option<AppliedHold> {
        self.hold.filter(|_| self.method.identifies())
    }

    /// Whether the strategy's model sees each record with a settling tail: records from rest,
    /// with the hybrid method or when asked.
    pub fn uses_settling_tail(&self) -> bool {
        self.mode == RunMode::Transient && (self.method == Method::Hybrid || self.settling_tail)
    }

    /// Samples of the identification record for `n`-sample records.
    pub fn ident_len(&self, n: usize) -> usize {
        self.ident_frame_len.unwrap_or(n)
    }
}

/// The identified nonlinearity with the data it came from (for the tables and the figure).
#[derive(Clone, Debug)]
pub struct Identification {
    pub excitation: IdentExcitation,
    /// For a sine: the frequency actually used (whole periods in the record).
    pub frequency_hz: Option<f64>,
    /// The identification drive of every input.
    pub drive: Channels,
    /// The averaged response of every output.
    pub response: Channels,
    pub options: IdentOptions,
    /// The hold the fit accounted for: q was fitted against S·drive.
    pub hold: Option<AppliedHold>,
    /// The points q was fitted to (eq. 18, the paper's Figs. 6–8): the responses and
    /// r_i = (S·x)_i − [C̃y]_i per drive, both low-passed as the fit saw them.
    pub fit_response: Channels,
    pub residual: Channels,
    /// The static polynomials q_ij(y_j); `None` for transformed coordinates, whose curves are
    /// not tabulated.
    pub nonlinearity: Option<ResponseNonlinearity>,
}

impl Identification {
    /// The drive the fit used: S·x per channel with a hold, else x.
    pub fn fitted_drive(&self) -> Result<Channels> {
        fitted_drive(&self.drive, self.hold, self.options.sample_rate)
    }

    /// q_ij, when the nonlinearity is a static polynomial that has that term.
    pub fn polynomial(&self, drive: usize, response: usize) -> Option<&Polynomial> {
        self.nonlinearity.as_ref()?.terms.get(drive)?.get(response)?.as_ref()
    }
}

fn fitted_drive(drive: &[Vec<f64>], hold: Option<AppliedHold>, fs: f64) -> Result<Channels> {
    match hold {
        Some(hold) => Ok(drive.iter().map(|x| held_drive(x, hold, fs)).collect::<runner_core::Result<_>>()?),
        None => Ok(drive.to_vec()),
    }
}

/// A strategy and what it was built from.
pub struct BuiltStrategy {
    pub strategy: Box<dyn Strategy>,
    /// The measured spectra (H1, coherence, condition number per bin).
    pub frf: FrfMatrix,
    /// The rational fit of every entry (all methods but the direct inverse estimate); for
    /// sysid with a hold, of H1/S.
    pub fit: Option<RationalMatrix>,
    /// The fit at bins 0..=N/2 (DC included, DESIGN.md note 2); empty without a fit.
    pub bins: Vec<DMatrix<Complex64>>,
    /// Bins the pseudo-inverse regularised or warned about.
    pub ill_conditioned: Vec<IllConditionedBin>,
    pub identification: Option<Identification>,
}

/// The frequency nearest `f_hz` that has a whole number of periods (at least one) in `n`
/// samples at `fs`: a DFT bin, so the sine is periodic over the record.
pub fn whole_period_frequency(f_hz: f64, n: usize, fs: f64) -> f64 {
    let df = fs / n as f64;
    (f_hz / df).round().max(1.0) * df
}

/// The identification drive of every input channel, with the sine frequency used. Random:
/// channel c is the periodic noise of `seed + c`. Sine: every channel at the same frequency
/// (moved to whole periods in the record, so a static q sees y'' = −ω² y), channel c at phase
/// c·π/n_inputs (two drives: in quadrature), so the responses are not proportional and the
/// additive fit can tell the channels apart.
pub fn ident_drive(
    excitation: IdentExcitation,
    n_inputs: usize,
    n: usize,
    fs: f64,
    band: Band,
) -> Result<(Channels, Option<f64>)> {
    match excitation {
        IdentExcitation::Random { rms, seed } => {
            let mut generator = PeriodicNoise::new(n, fs, &RandomSpec::white(band.lo, band.hi, rms))?;
            Ok(((0..n_inputs).map(|c| generator.generate(&mut signal_rng(seed + c as u64))).collect(), None))
        }
        IdentExcitation::Sine { amplitude, frequency_hz } => {
            let f = whole_period_frequency(frequency_hz, n, fs);
            let phase = |c: usize| c as f64 * std::f64::consts::PI / n_inputs as f64;
            let x = (0..n_inputs).map(|c| sine(n, fs, amplitude, f, phase(c))).collect::<runner_core::Result<_>>()?;
            Ok((x, Some(f)))
        }
    }
}

/// The FRF matrix from `frames` periodic frames (two lead-in periods each), every input driven
/// at once with its own stream; on one channel, the ordinary H1 measurement.
pub fn measure_frf_matrix(
    system: &mut dyn System,
    n: usize,
    band: Band,
    rms: f64,
    frames: usize,
    seed: u64,
    noise: Option<MeasurementNoise>,
) -> Result<FrfMatrix> {
    let cfg = FrfMatrixConfig {
        excitation: RandomSpec::white(band.lo, band.hi, rms),
        frame_len: n,
        frames,
        lead_in: 2,
        seed,
        noise,
    };
    Ok(measure_matrix(system, &cfg)?)
}

/// Excited bins whose raw H1 the truncated-SVD pseudo-inverse of `cfg` would regularise (a
/// singular value cut) or warn about: what `runner frf` marks without building a strategy.
pub fn ill_conditioned_raw_bins(frf: &FrfMatrix, cfg: PseudoInverse) -> Vec<usize> {
    frf.band_bins()
        .filter(|&l| {
            frf.h1_at(l).is_some_and(|h| {
                let (_, condition, rank) = truncated_pseudo_inverse(&h, cfg.relative_cutoff);
                rank < h.nrows().min(h.ncols()) || condition > cfg.warn_condition
            })
        })
        .collect()
}

/// Sysid of `c_tilde` and `q`, modelling `hold` when given.
fn sysid<Q: InverseNonlinearity + 'static>(
    c_tilde: BlockCirculant,
    q: Q,
    hold: Option<AppliedHold>,
    fs: f64,
) -> Result<Box<dyn Strategy>> {
    let s = SystemIdentification::new(c_tilde, q)?;
    Ok(match hold {
        Some(h) => Box::new(s.with_hold(h, fs)?),
        None => Box::new(s),
    })
}

/// The settling tail's decay: one period of the band's lowest frequency, smooth on the band's
/// scale (its content lies below the band), at most the record.
fn settling_decay(band: Band, n: usize, fs: f64) -> usize {
    ((fs / band.lo.max(fs / n as f64)).round() as usize).clamp(3, n)
}

/// Fits q of `setup` to the averaged identification `response`: S·x − C̃y fitted on the record
/// selection, low-passed first under noise, with C̃ = `framed` (the same inverse at the
/// identification record's bins, [`StudySetup::ident_frame_len`]) or else `c_tilde` (which the
/// transformed fit may refine). The strategy uses `c_tilde`, at the `n` bins of the record.
fn identify(
    response: Channels,
    mut c_tilde: BlockCirculant,
    mut framed: Option<BlockCirculant>,
    tail: Option<BlockCirculant>,
    n: usize,
    fs: f64,
    setup: &StudySetup,
) -> Result<(Box<dyn Strategy>, Identification)> {
    let len = setup.ident_len(n);
    let (drive, frequency_hz) = ident_drive(setup.ident, c_tilde.rows(), len, fs, setup.band)?;
    if response.len() != c_tilde.cols() || response.iter().any(|c| c.len() != len) {
        return Err(Error::invalid(format!(
            "the identification response must have {} channels of {len} samples (the identification record), got \
             {} channels of {} samples",
            c_tilde.cols(),
            response.len(),
            response.first().map_or(0, Vec::len)
        )));
    }
    let options = IdentOptions {
        degree: setup.degree,
        selection: setup.selection,
        lowpass_hz: setup.ident_lowpass_hz(fs),
        sample_rate: fs,
    };
    let hold = setup.modelled_hold();
    let fitted = fitted_drive(&drive, hold, fs)?;
    let ident_op = framed.as_mut().unwrap_or(&mut c_tilde);
    let (fit_response, residual) = fit_points(&fitted, &response, ident_op, &options, len)?;
    // q of static polynomials from these points (identify_response_nonlinearity would form them again)
    let weights = options.selection.weights(len)?;
    let static_q =
        |coupling: Coupling| fit_response_nonlinearity(&fit_response, &residual, &weights, options.degree, coupling);
    let (strategy, nonlinearity) = match &setup.structure {
        SysidStructure::Static(coupling) if setup.method == Method::Hybrid => {
            let q = static_q(*coupling)?;
            let points = (fit_response.clone(), residual.clone(), weights.clone());
            let mut hybrid = Hybrid::new(c_tilde, q.clone(), points, options, *coupling, hold.map(|h| (h, fs)))?;
            if let Some(c_tilde_2n) = tail {
                hybrid =
                    hybrid.with_settling_tail(c_tilde_2n, settling_decay(setup.band, n, fs), hold.map(|h| (h, fs)))?;
            }
            (Box::new(hybrid) as Box<dyn Strategy>, Some(q))
        }
        SysidStructure::Transformed(_) if setup.method == Method::Hybrid => {
            return Err(Error::invalid(
                "the hybrid method refits static polynomials of the responses; the transformed coordinates \
                 (--sysid-rate-of) are sysid's only",
            ));
        }
        SysidStructure::Static(coupling) => {
            let q = static_q(*coupling)?;
            let strategy: Box<dyn Strategy> = match tail {
                Some(c_tilde_2n) => Box::new(SystemIdentification::new(c_tilde, q.clone())?.with_settling_tail(
                    c_tilde_2n,
                    settling_decay(setup.band, n, fs),
                    hold.map(|h| (h, fs)),
                )?),
                None => sysid(c_tilde, q.clone(), hold, fs)?,
            };
            (strategy, Some(q))
        }
        SysidStructure::Transformed(_) if framed.is_some() => {
            return Err(Error::invalid(
                "the transformed coordinates (--sysid-rate-of) refine the strategy's C̃ on the identification \
                 record, which must then be the target's length: leave the identification frame length out",
            ));
        }
        SysidStructure::Transformed(structure) => {
            let q = identify_transformed_nonlinearity(&fitted, &response, &mut c_tilde, &options, structure)?;
            (sysid(c_tilde, q, hold, fs)?, None)
        }
    };
    let identification = Identification {
        excitation: setup.ident,
        frequency_hz,
        drive,
        response,
        options,
        hold,
        fit_response,
        residual,
        nonlinearity,
    };
    Ok((strategy, identification))
}

/// What a strategy is built from: every rig run of a study before its iteration.
#[derive(Clone, Debug)]
pub struct Measurements {
    pub frf: FrfMatrix,
    /// Sysid: the identification drive's averaged response (the drive follows from the setup).
    pub ident_response: Option<Channels>,
}

/// Measures on `system` what `setup.method` needs for `n`-sample records (the FRF in frames of
/// `setup.frf_frame_len`, the identification on records of `setup.ident_frame_len`, each the
/// whole record when not given); the FRF only when none is `given` (a kept one), the
/// identification response only when none is given either.
pub fn measure(
    system: &mut dyn System,
    n: usize,
    setup: &StudySetup,
    given: (Option<FrfMatrix>, Option<Channels>),
) -> Result<Measurements> {
    let fs = system.sample_rate();
    setup.band.check_nyquist(fs)?;
    if setup.ident_repeats == 0 {
        return Err(Error::invalid("identification needs at least one repeat"));
    }
    let frf = match given.0 {
        Some(frf) => frf,
        None => {
            let frame_len = setup.frf_frame_len.unwrap_or(n);
            measure_frf_matrix(
                system,
                frame_len,
                setup.band,
                setup.frf_rms,
                setup.frf_frames,
                setup.frf_seed,
                setup.noise,
            )?
        }
    };
    let ident_response = match (setup.method, given.1) {
        (Method::Sysid | Method::Hybrid, Some(response)) => Some(response),
        (Method::Sysid | Method::Hybrid, None) => {
            let (drive, _) = ident_drive(setup.ident, system.n_inputs(), setup.ident_len(n), fs, setup.band)?;
            Some(averaged_response_mimo(system, &drive, setup.mode, setup.ident_repeats, setup.noise)?)
        }
        _ => None,
    };
    Ok(Measurements { frf, ident_response })
}

/// Measures what `setup.method` needs on `system` and builds the strategy for `n`-sample records.
pub fn build_strategy(system: &mut dyn System, n: usize, setup: &StudySetup) -> Result<BuiltStrategy> {
    let fs = system.sample_rate();
    build_from(measure(system, n, setup, (None, None))?, n, fs, setup)
}

/// Builds the strategy of `setup` for `n`-sample records at `fs` from its measurements.
pub fn build_from(measured: Measurements, n: usize, fs: f64, setup: &StudySetup) -> Result<BuiltStrategy> {
    let Measurements { frf, ident_response } = measured;
    if setup.method.uses_inverse_estimate() {
        if frf.frame_len != n {
            return Err(Error::invalid(format!(
                "the inverse method uses the raw FRF bins and needs frames of the record's {n} samples; the FRF has \
                 frames of {}",
                frf.frame_len
            )));
        }
        let bins = frf.inverse_estimate_bins(INVERSE_ESTIMATE_CUTOFF);
        let (strategy, ill_conditioned) = setup.method.frf_strategy(&bins, n, setup.pseudo_inverse, None)?;
        return Ok(BuiltStrategy { strategy, frf, fit: None, bins: Vec::new(), ill_conditioned, identification: None });
    }
    let fit_config = FitConfig { num_order: setup.fit_orders.0, den_order: setup.fit_orders.1, ..FitConfig::default() };
    let fit = frf.fit_rational_divided(&fit_config, |f| match setup.modelled_hold() {
        Some(hold) => hold.transfer(f, fs),
        None => Complex64::new(1.0, 0.0),
    })?;
    let bins = fit.eval_bins(n, fs);
    // Records from rest: the hybrid's model, and the others' when asked, see them with a
    // settling tail, through the fit's inverse at 2N bins.
    let tail = if setup.uses_settling_tail() {
        let op = BlockCirculant::new(&fit.eval_bins(2 * n, fs), 2 * n)?.pseudo_inverse(setup.pseudo_inverse)?;
        Some(op.operator)
    } else {
        None
    };
    let (strategy, ill_conditioned, identification) = match setup.method {
        Method::Sysid | Method::Hybrid => {
            let inverted = BlockCirculant::new(&bins, n)?.pseudo_inverse(setup.pseudo_inverse)?;
            let response = ident_response.ok_or_else(|| Error::invalid("sysid needs the identification response"))?;
            // The identification's own C̃ when its record is shorter (or longer); the strategy's
            // bins are the record's, and their warnings are the ones reported.
            let framed = match setup.ident_frame_len.filter(|&len| len != n) {
                Some(len) => Some(
                    BlockCirculant::new(&fit.eval_bins(len, fs), len)?.pseudo_inverse(setup.pseudo_inverse)?.operator,
                ),
                None => None,
            };
            let (strategy, identification) = identify(response, inverted.operator, framed, tail, n, fs, setup)?;
            (strategy, inverted.warnings, Some(identification))
        }
        method => {
            let tail = tail.map(|op| (op, settling_decay(setup.band, n, fs)));
            let (strategy, warnings) = method.frf_strategy(&bins, n, setup.pseudo_inverse, tail)?;
            (strategy, warnings, None)
        }
    };
    Ok(BuiltStrategy { strategy, frf, fit: Some(fit), bins, ill_conditioned, identification })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_period_frequency_is_a_bin() {
        // N = 2048 at 64 Hz: bins are 1/32 Hz apart, 1.4 Hz lies nearest bin 45.
        assert_eq!(whole_period_frequency(1.4, 2048, 64.0), 45.0 / 32.0);
        assert_eq!(whole_period_frequency(0.0, 2048, 64.0), 1.0 / 32.0);
    }
}
