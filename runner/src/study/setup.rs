//! The measurements each iteration method needs, and the strategy built from them.

use num_complex::Complex64;

use super::method::Method;
use crate::circulant_block::PseudoInverse;
use crate::error::Result;
use crate::frf::{FitConfig, Frf, FrfConfig, FrfMode, RationalModel, fit_rational_divided, measure};
use crate::ident::{
    DegreeChoice, IdentOptions, Nonlinearity, RecordSelection, averaged_response, held_drive, identify_nonlinearity,
};
use crate::iterate::{Strategy, SystemIdentification, one_by_one};
use crate::signal::{Band, MeasurementNoise, PeriodicNoise, RandomSpec, signal_rng, sine};
use crate::simulate::AppliedHold;
use crate::system::{RunMode, System};

/// The excitation the nonlinearity is identified from (paper section 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IdentExcitation {
    /// A sine; its frequency is moved to the nearest DFT bin of the record
    /// ([`whole_period_frequency`]) so the record holds whole periods and has no end outliers.
    Sine { amplitude: f64, frequency_hz: f64 },
    /// Band-limited periodic noise over the study band.
    Random { rms: f64, seed: u64 },
}

/// Everything [`build_strategy`] needs beyond the rig and the record length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StudySetup {
    pub method: Method,
    /// The target's band: FRF excitation and fit band, and the iteration's drive band.
    pub band: Band,
    /// How identification runs are made (the iteration's mode).
    pub mode: RunMode,
    /// Drive rms of the FRF measurement: the full level for conventional and Broyden, the low
    /// level (paper: 0.1) for sysid.
    pub frf_rms: f64,
    pub frf_frames: usize,
    pub frf_seed: u64,
    /// Numerator and denominator orders of the rational fit smoothing the FRF (paper: 1 and 2).
    pub fit_orders: (usize, usize),
    /// Measurement noise on every measured response; give `reference_rms` = the target's rms for
    /// the paper's convention (the same absolute noise at every level).
    pub noise: Option<MeasurementNoise>,
    pub ident: IdentExcitation,
    /// Identification runs averaged (paper: 5).
    pub ident_repeats: usize,
    pub degree: DegreeChoice,
    pub selection: RecordSelection,
    /// The rig's hold, when known: sysid then fits the FRF without it (H1/S, the continuous-time
    /// plant), q to S·x − C̃y, and models x = S⁻¹(C̃y + q(y)) (see `ident::held_drive`). `None`:
    /// the fit of H1 and the bare x, as before (right only when the hold is negligible).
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
            frf_rms: if method == Method::Sysid { 0.1 } else { full_level_rms },
            frf_frames: 10,
            frf_seed: 1000,
            fit_orders: (1, 2),
            noise: None,
            ident: IdentExcitation::Sine { amplitude: 2.0, frequency_hz: 1.4 },
            ident_repeats: 5,
            degree: DegreeChoice::Fixed(3),
            selection: RecordSelection::Trim { fraction: 0.1 },
            hold: None,
        }
    }

    /// The low-pass applied before identifying under noise (DESIGN.md note 3): the band and its
    /// second and third harmonics, below Nyquist.
    pub fn ident_lowpass_hz(&self, fs: f64) -> Option<f64> {
        self.noise.map(|_| (3.0 * self.band.hi).min(0.49 * fs))
    }
}

/// An FRF measured and smoothed, with the smoothed model at every DFT bin of the record.
#[derive(Clone, Debug)]
pub struct MeasuredFrf {
    pub frf: Frf,
    pub model: RationalModel,
    /// The model at bins 0..=N/2 (DC included, DESIGN.md note 2).
    pub bins: Vec<Complex64>,
    pub rms: f64,
}

/// The identified nonlinearity with the data it came from (for the scatter figure).
#[derive(Clone, Debug)]
pub struct Identification {
    pub excitation: IdentExcitation,
    /// For a sine: the frequency actually used (whole periods in the record).
    pub frequency_hz: Option<f64>,
    pub drive: Vec<f64>,
    /// The averaged response.
    pub response: Vec<f64>,
    pub options: IdentOptions,
    /// The hold the fit accounted for: q was fitted against S·drive.
    pub hold: Option<AppliedHold>,
    pub nonlinearity: Nonlinearity,
}

impl Identification {
    /// The drive the fit used: the held drive S·x with a hold, else x.
    pub fn fitted_drive(&self) -> Result<Vec<f64>> {
        fitted_drive(&self.drive, self.hold, self.options.sample_rate)
    }
}

fn fitted_drive(drive: &[f64], hold: Option<AppliedHold>, fs: f64) -> Result<Vec<f64>> {
    match hold {
        Some(hold) => held_drive(drive, hold, fs),
        None => Ok(drive.to_vec()),
    }
}

/// A strategy and what it was built from.
pub struct BuiltStrategy {
    pub strategy: Box<dyn Strategy>,
    pub frf: MeasuredFrf,
    pub identification: Option<Identification>,
}

/// The frequency nearest `f_hz` that has a whole number of periods (at least one) in `n`
/// samples at `fs`: a DFT bin, so the sine is periodic over the record.
pub fn whole_period_frequency(f_hz: f64, n: usize, fs: f64) -> f64 {
    let df = fs / n as f64;
    (f_hz / df).round().max(1.0) * df
}

/// H1 of `frames` periodic-noise frames of `n` samples over `band` at drive rms `rms` (two
/// lead-in periods discarded), smoothed by the rational fit of `fit_orders` (numerator,
/// denominator; the paper's 1/2) over the band. With a `hold` the fit is of H1/S: the
/// continuous-time plant without the hold.
#[allow(clippy::too_many_arguments)]
pub fn measure_smoothed_frf(
    system: &mut dyn System,
    n: usize,
    band: Band,
    rms: f64,
    frames: usize,
    seed: u64,
    noise: Option<MeasurementNoise>,
    hold: Option<AppliedHold>,
    fit_orders: (usize, usize),
) -> Result<MeasuredFrf> {
    let cfg = FrfConfig {
        excitation: RandomSpec::white(band.lo, band.hi, rms),
        frame_len: n,
        frames,
        mode: FrfMode::PeriodicRandom { lead_in: 2 },
        seed,
        noise,
        ..FrfConfig::default()
    };
    let frf = measure(system, &cfg)?;
    let fs = system.sample_rate();
    let fit = FitConfig { num_order: fit_orders.0, den_order: fit_orders.1, ..FitConfig::default() };
    let model = fit_rational_divided(&frf, &fit, |f| match hold {
        Some(hold) => hold.transfer(f, fs),
        None => Complex64::new(1.0, 0.0),
    })?;
    let bins = model.eval_bins(n, fs);
    Ok(MeasuredFrf { frf, model, bins, rms })
}

/// Identifies q from the setup's excitation: `ident_repeats` runs averaged, x − C̃y fitted on the
/// setup's record selection, low-passed first under noise.
pub fn identify(
    system: &mut dyn System,
    c_tilde_bins: &[Complex64],
    n: usize,
    setup: &StudySetup,
) -> Result<Identification> {
    let fs = system.sample_rate();
    let (drive, frequency_hz) = match setup.ident {
        IdentExcitation::Sine { amplitude, frequency_hz } => {
            let f = whole_period_frequency(frequency_hz, n, fs);
            (sine(n, fs, amplitude, f, 0.0)?, Some(f))
        }
        IdentExcitation::Random { rms, seed } => {
            let spec = RandomSpec::white(setup.band.lo, setup.band.hi, rms);
            (PeriodicNoise::new(n, fs, &spec)?.generate(&mut signal_rng(seed)), None)
        }
    };
    let response = averaged_response(system, &drive, setup.mode, setup.ident_repeats, setup.noise)?;
    let options = IdentOptions {
        degree: setup.degree,
        selection: setup.selection,
        lowpass_hz: setup.ident_lowpass_hz(fs),
        sample_rate: fs,
    };
    let fitted = fitted_drive(&drive, setup.hold, fs)?;
    let nonlinearity = identify_nonlinearity(&fitted, &response, c_tilde_bins, &options)?;
    Ok(Identification {
        excitation: setup.ident,
        frequency_hz,
        drive,
        response,
        options,
        hold: setup.hold,
        nonlinearity,
    })
}

/// G = Syx/Syy (1/H2) at the excited bins, zero elsewhere: the one-channel case of
/// [`crate::frf::FrfMatrix::inverse_estimate_bins`] (the iteration band-limits every update).
fn inverse_estimate(frf: &Frf, band: Band) -> Vec<Complex64> {
    let excited = band.bins(frf.frame_len, frf.fs);
    (0..frf.n_bins())
        .map(|l| {
            if excited.contains(&l) && frf.syy[l] > 0.0 { frf.sxy[l].conj() / frf.syy[l] } else { Complex64::default() }
        })
        .collect()
}

/// Measures what `setup.method` needs on `system` and builds the strategy for `n`-sample records.
pub fn build_strategy(system: &mut dyn System, n: usize, setup: &StudySetup) -> Result<BuiltStrategy> {
    setup.band.check_nyquist(system.sample_rate())?;
    // Only sysid's model is continuous-time (x = S⁻¹(C̃y + q(y))); C_h is the sampled FRF.
    let fit_hold = setup.hold.filter(|_| setup.method == Method::Sysid);
    let frf = measure_smoothed_frf(
        system,
        n,
        setup.band,
        setup.frf_rms,
        setup.frf_frames,
        setup.frf_seed,
        setup.noise,
        fit_hold,
        setup.fit_orders,
    )?;
    let (strategy, identification): (Box<dyn Strategy>, _) = match setup.method {
        Method::Sysid => {
            let ident = identify(system, &frf.bins, n, setup)?;
            let mut s = SystemIdentification::single_channel(&frf.bins, ident.nonlinearity.polynomial.clone(), n)?;
            if let Some(hold) = setup.hold {
                s = s.with_hold(hold, system.sample_rate())?;
            }
            (Box::new(s), Some(ident))
        }
        method => {
            let bins =
                if method.uses_inverse_estimate() { inverse_estimate(&frf.frf, setup.band) } else { frf.bins.clone() };
            (method.frf_strategy(&one_by_one(&bins), n, PseudoInverse::default())?.0, None)
        }
    };
    Ok(BuiltStrategy { strategy, frf, identification })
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
