//! The one study plan: [`StudyOptions`] as given (by `runner iterate`'s flags or a rhai
//! `study` options map) become a validated [`StudyPlan`] — setup and iteration configuration —
//! for a rig of any channel count. An option that does not apply to the chosen method,
//! excitation or rig is an error naming it, in the caller's spelling ([`Spelling`]).
//!
//! Defaults, one rule set (the paper's values on a one-channel rig):
//! - band: the band holding 99.9% of the power of the drive that made the target, when known,
//!   else of the target, rounded outwards to one significant digit (0.1–5 Hz for the paper's
//!   target either way; `target_checks`);
//! - full level: `frf_rms`, else the rms of the drive that made the target, else (one-channel
//!   rigs only, where drive and response share units) the target's rms;
//! - sysid's low level: 0.1 × the full level on rigs with several channels, 0.1 on one channel
//!   (the paper's, whose target is made at drive rms 1);
//! - rational fit: denominator 2 × the response channels, numerator one less (1/2 on one
//!   channel, 3/4 on two);
//! - FRF frames: 10 of the target's length, or for a long record of the shortest power of two
//!   with 8 bins below the band's low edge (`default_frame_len`; conventional, Broyden, sysid:
//!   the rational fit is evaluated at the record's bins; not inverse, which uses the raw bins);
//!   `frf_frame_len` chooses another;
//! - identification: on a one-channel rig the paper's sine (amplitude 2.0, 1.4 Hz, the reduced
//!   record); on others periodic noise (rms the full level, the full record), or a sine of
//!   amplitude √2 × the full level, so its rms is the target drive's; 5 runs averaged, a cubic;
//!   on records of the FRF frame when that is shorter than the target (`ident_frame_len`
//!   chooses another; not for transformed coordinates), else of the target.

use super::kept::{KeptFrf, check_kept_for};
use super::method::Method;
use super::settings::StudyOptions;
use super::setup::{IdentExcitation, StudySetup, fit_orders};
use super::target_checks::check_target;
use crate::error::{Error, Result};
use crate::records::{ChannelNames, Column, Recording};
use runner_core::AppliedHold;
use runner_core::circulant_block::PseudoInverse;
use runner_core::ident::{DegreeChoice, RecordSelection};
use runner_core::ident::{SysidStructure, displacement_and_rate};
use runner_core::iterate::{GainPolicy, IterationConfig};
use runner_core::signal::{Band, MeasurementNoise, rms};
use runner_core::system::RunMode;
use runner_rig::rig::Rig;

/// The identification excitation's kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum IdentKind {
    /// A sine (amplitude, frequency moved to whole periods in the record).
    Sine,
    /// Band-limited periodic noise over the band (rms, seed).
    Random,
}

/// The samples the nonlinearity is fitted on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RecordKind {
    /// Every sample.
    Full,
    /// 10% trimmed at each end (the paper's reduced record).
    Reduced,
}

/// How option names are spelled in errors: `--ident-rms` for the CLI, `option 'ident_rms'` for
/// rhai. Names are given in rhai's snake case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spelling {
    Cli,
    Script,
}

impl Spelling {
    pub fn name(self, key: &str) -> String {
        match self {
            Spelling::Cli => format!("--{}", key.replace('_', "-")),
            Spelling::Script => format!("option '{key}'"),
        }
    }

    /// An option with its value: `--method sysid`, `method: "sysid"`.
    pub fn with_value(self, key: &str, value: &str) -> String {
        match self {
            Spelling::Cli => format!("--{} {value}", key.replace('_', "-")),
            Spelling::Script => format!("{key}: \"{value}\""),
        }
    }
}

/// Sub-bands of the adaptive gain: log-spaced, so the paper's 0.1–5 Hz gives bands of about an
/// octave (ratio 1.92), one of them holding the Duffing rig's resonance.
pub const ADAPTIVE_BANDS: usize = 6;

/// What the plan is made for: the rig, its hold, the target and (when known) the drive that
/// made it.
pub struct PlanInputs<'a> {
    pub rig: &'a Rig,
    pub hold: AppliedHold,
    pub target: &'a [Vec<f64>],
    /// The drive the target was made with (`<stem>.drive.csv` beside a target file) and where
    /// it came from.
    pub target_drive: Option<(&'a [Vec<f64>], String)>,
    /// The FRF of `frf_file`, read and checked against the rig ([`super::read_kept_frf`]).
    pub kept_frf: Option<KeptFrf>,
}

/// A validated study: what to measure and build, and how to iterate.
#[derive(Clone, Debug)]
pub struct StudyPlan {
    pub setup: StudySetup,
    pub config: IterationConfig,
    /// How the run records are written.
    pub recording: Recording,
    /// The full-level drive rms and where it came from.
    pub full_level: (f64, String),
    /// Where the band came from, in words.
    pub band_source: String,
    /// What the target and options get wrong without being invalid (power outside the band, a
    /// target that does not wrap in periodic mode), with their figures.
    pub warnings: Vec<String>,
    /// The options the plan was made from (for the report).
    pub options: StudyOptions,
}

/// Rms over every sample of every channel.
pub fn pooled_rms(channels: &[Vec<f64>]) -> f64 {
    let (sum, count) = channels.iter().flatten().fold((0.0, 0usize), |(s, c), v| (s + v * v, c + 1));
    if count == 0 { 0.0 } else { (sum / count as f64).sqrt() }
}

fn positive(spell: Spelling, key: &str, v: f64) -> Result<f64> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(Error::invalid(format!("{} must be positive and finite, got {v}", spell.name(key))))
    }
}

/// The checks that need only the options and the rig (callers make them before reading any
/// file): every option applies, and gain, runs, frames and band are valid on this rig.
pub fn check_options(o: &StudyOptions, rig: &Rig, spell: Spelling) -> Result<()> {
    let (n_drives, n_responses) = (rig.config.drive.len(), rig.config.response.len());
    check_applicable(o, n_drives, n_responses, spell)?;
    positive(spell, "gain", o.gain)?;
    if o.line_search && o.adaptive_gain {
        return Err(Error::invalid(format!(
            "{} and {} are two methods of setting the gain; give one",
            spell.name("line_search"),
            spell.name("adaptive_gain")
        )));
    }
    if o.continuation == 0 {
        return Err(Error::invalid(format!("{} must be at least 1 (1: no continuation)", spell.name("continuation"))));
    }
    if o.runs == 0 {
        return Err(Error::invalid(format!("{} must be at least 1", spell.name("runs"))));
    }
    if let Some(frames) = o.frf_frames
        && frames < n_drives
    {
        return Err(Error::invalid(format!(
            "{} must be at least the rig's {n_drives} drive channels, got {frames}",
            spell.name("frf_frames"),
        )));
    }
    let fs = rig.config.sample_rate;
    if let Some(band) = o.band {
        band.check_nyquist(fs).map_err(|_| {
            Error::invalid(format!(
                "{} {}:{} extends beyond the Nyquist frequency {} Hz of rig {} (sample rate {fs} Hz)",
                spell.name("band"),
                band.lo,
                band.hi,
                fs / 2.0,
                rig.path.display(),
            ))
        })?;
    }
    Ok(())
}

/// Builds the plan, or the first error naming an option that is invalid or does not apply.
pub fn plan(o: &StudyOptions, inputs: &PlanInputs, spell: Spelling) -> Result<StudyPlan> {
    let rig = inputs.rig;
    let fs = rig.config.sample_rate;
    let (n_drives, n_responses) = (rig.config.drive.len(), rig.config.response.len());
    let one_channel = n_drives == 1 && n_responses == 1;
    check_options(o, rig, spell)?;
    let target = inputs.target;
    let names: Vec<&str> = rig.config.response.iter().map(|c| c.name.as_str()).collect();
    let drive = inputs.target_drive.as_ref().map(|(d, source)| (*d, source.as_str()));
    let checks = check_target(target, &names, fs, o.band, drive, o.mode, spell)?;
    let band = checks.band;
    let kept = &inputs.kept_frf;
    // a kept FRF leaves the full level to sysid's identification defaults on several channels
    let level_unused = kept.is_some() && (one_channel || !o.method.identifies());
    let full_level = match (o.frf_rms, &inputs.target_drive) {
        _ if level_unused => {
            let k = kept.as_ref().expect("kept");
            (k.provenance.drive_rms, format!("the level of {}", k.path.display()))
        }
        (Some(r), _) => (positive(spell, "frf_rms", r)?, spell.name("frf_rms")),
        (None, Some((drive, source))) => (pooled_rms(drive), format!("rms of {source}")),
        (None, None) if one_channel => (rms(&target[0]), "rms of the target (no drive beside it)".to_owned()),
        (None, None) => {
            return Err(Error::invalid(format!(
                "the drive that made the target is not known: give {} (the drive rms per channel)",
                spell.name("frf_rms")
            )));
        }
    };
    let full = full_level.0;
    let method = o.method;
    let frf_rms = match method {
        _ if kept.is_some() => kept.as_ref().expect("kept").provenance.drive_rms,
        Method::Sysid | Method::Hybrid => {
            let default = if one_channel { 0.1 } else { 0.1 * full };
            positive(spell, "sysid_frf_rms", o.sysid_frf_rms.unwrap_or(default))?
        }
        _ => full,
    };
    let (num, den) = fit_orders(n_responses, o.fit_num, o.fit_den);
    let ident_kind = ident_kind(o, one_channel);
    let ident = match ident_kind {
        IdentKind::Sine => IdentExcitation::Sine {
            amplitude: positive(
                spell,
                "ident_amplitude",
                o.ident_amplitude.unwrap_or(if one_channel { 2.0 } else { 2f64.sqrt() * full }),
            )?,
            frequency_hz: positive(spell, "ident_frequency", o.ident_frequency.unwrap_or(1.4))?,
        },
        IdentKind::Random => IdentExcitation::Random {
            rms: positive(spell, "ident_rms", o.ident_rms.unwrap_or(if one_channel { 1.0 } else { full }))?,
            seed: o.ident_seed.unwrap_or(99),
        },
    };
    let ident_repeats = o.ident_repeats.unwrap_or(5);
    if ident_repeats == 0 {
        return Err(Error::invalid(format!("{} must be at least 1", spell.name("ident_repeats"))));
    }
    let default_record = if one_channel { RecordKind::Reduced } else { RecordKind::Full };
    let selection = match o.ident_record.unwrap_or(default_record) {
        RecordKind::Full => RecordSelection::Full,
        RecordKind::Reduced => RecordSelection::Trim { fraction: 0.1 },
    };
    let degree = o.degree.unwrap_or(DegreeChoice::Fixed(3));
    let structure = match &o.sysid_rate_of {
        None => SysidStructure::default(),
        Some(name) => {
            let names: Vec<&str> = rig.config.response.iter().map(|c| c.name.as_str()).collect();
            let channel = names.iter().position(|r| r == name).ok_or_else(|| {
                Error::invalid(format!(
                    "{}: no response channel '{name}' (rig has {names:?})",
                    spell.name("sysid_rate_of")
                ))
            })?;
            let DegreeChoice::Fixed(degree) = degree else {
                return Err(Error::invalid(format!(
                    "{} auto does not apply to {}; give a degree",
                    spell.name("degree"),
                    spell.name("sysid_rate_of")
                )));
            };
            SysidStructure::Transformed(displacement_and_rate(channel, n_responses, degree, band, fs)?)
        }
    };
    let noise = o.noise.map(|level| MeasurementNoise {
        level,
        seed: o.noise_seed,
        // The paper's convention on one channel: the same absolute noise at every level.
        reference_rms: one_channel.then(|| rms(&target[0])),
    });
    let n = target.first().map_or(0, Vec::len);
    if let Some(k) = kept {
        check_kept_for(k, &spell.name("frf"), method, band, n)?;
    }
    let frf_frame_len = frame_len(o, band, fs, n, spell)?;
    let setup = StudySetup {
        method,
        band,
        mode: o.mode,
        frf_rms,
        frf_frames: kept.as_ref().map_or(o.frf_frames.unwrap_or(10), |k| k.frf.frames),
        frf_frame_len,
        ident_frame_len: ident_frame_len(o, band, fs, n, frf_frame_len, spell)?,
        settling_tail: settling_tail(o, spell)?,
        frf_seed: o.frf_seed.unwrap_or(1000),
        frf_file: kept.clone(),
        fit_orders: (num, den),
        noise,
        ident,
        ident_repeats,
        degree,
        selection,
        structure,
        pseudo_inverse: PseudoInverse::default(),
        hold: Some(inputs.hold),
    };
    let mut config = IterationConfig::new(band, o.mode);
    config.gain = o.gain;
    config.gain_policy = if o.line_search {
        GainPolicy::Backtracking { min_gain: o.gain / 16.0 }
    } else if o.adaptive_gain {
        GainPolicy::PerBand { bands: ADAPTIVE_BANDS, min_gain: o.gain / 16.0, max_gain: o.gain.max(1.0) }
    } else {
        GainPolicy::Fixed
    };
    config.band_limited_update = o.band_limited_update;
    config.continuation = o.continuation;
    config.max_runs = o.runs;
    config.tolerance = o.tol;
    config.divergence_runs = o.divergence_runs;
    config.noise = noise;
    config.drive_limit = rig.config.drive.iter().map(|c| c.limits.peak).reduce(f64::min);
    let recording = Recording {
        format: o.records,
        channel_names: Some(ChannelNames {
            drives: rig.config.drive.iter().map(|c| Column::new(&c.name, c.unit.as_deref())).collect(),
            responses: rig.config.response.iter().map(|c| Column::new(&c.name, c.unit.as_deref())).collect(),
        }),
    };
    Ok(StudyPlan {
        setup,
        config,
        recording,
        full_level,
        band_source: checks.band_source,
        warnings: checks.warnings,
        options: o.clone(),
    })
}

/// The FRF frame length when it differs from the record's `n` (`None`: frames of the record).
/// Only a rational fit can be evaluated at another record's bins, so the inverse estimate is
/// refused; a frame must resolve the band's low edge, or the fit would have no bin below it.
/// Unset, a fitting method measures on [`default_frame_len`] samples.
fn frame_len(o: &StudyOptions, band: Band, fs: f64, n: usize, spell: Spelling) -> Result<Option<usize>> {
    let Some(given) = o.frf_frame_len else {
        let fitted = !o.method.uses_inverse_estimate() && o.frf_file.is_none();
        return Ok(default_frame_len(band, fs, n).filter(|_| fitted));
    };
    let Some(len) = Some(given).filter(|&len| len != n) else { return Ok(None) };
    let name = spell.name("frf_frame_len");
    if o.method.uses_inverse_estimate() {
        return Err(Error::invalid(format!(
            "{name} {len} does not apply to {}: it inverts the raw FRF bins, which must be those of the target's \
             {n} samples; leave {name} out (or use a method that fits a rational model: conventional, broyden, sysid)",
            spell.with_value("method", o.method.name())
        )));
    }
    check_resolves_band(&name, len, band, fs)?;
    Ok(Some(len))
}

/// A record of `len` samples must resolve the band's low edge (`name`: the option giving it).
fn check_resolves_band(name: &str, len: usize, band: Band, fs: f64) -> Result<()> {
    let shortest = if band.lo > 0.0 { (fs / band.lo).ceil() as usize } else { 0 }.max(4);
    if len < shortest {
        return Err(Error::invalid(format!(
            "{name} {len} is too short: its bins are {} Hz apart, coarser than the band's low edge {} Hz; give at \
             least {shortest} samples",
            fs / len as f64,
            band.lo,
        )));
    }
    Ok(())
}

/// The identification record's length when it differs from the record's `n` (`None`: the
/// record). q is fitted with C̃ evaluated at the identification's own bins, so its length is
/// free; the record must resolve the band's low edge, where the sine or noise drives. Unset, it
/// follows a shorter FRF frame (`frf_frame_len`: a long record whose FRF needs no whole record
/// needs none for q either), except for transformed coordinates, whose fit refines C̃ itself
/// on the identification record (refused there by [`check_applicable`]).
fn ident_frame_len(
    o: &StudyOptions,
    band: Band,
    fs: f64,
    n: usize,
    frf_frame_len: Option<usize>,
    spell: Spelling,
) -> Result<Option<usize>> {
    if !o.method.identifies() || o.sysid_rate_of.is_some() {
        return Ok(None);
    }
    let Some(given) = o.ident_frame_len else { return Ok(frf_frame_len.filter(|&len| len < n)) };
    let Some(len) = Some(given).filter(|&len| len != n) else { return Ok(None) };
    check_resolves_band(&spell.name("ident_frame_len"), len, band, fs)?;
    Ok(Some(len))
}

/// Bins below the band's low edge that a default FRF frame resolves: enough for the rational
/// fit to follow the FRF through the edge (4096 samples at 64 Hz, 6.4 bins below 0.1 Hz, fitted
/// a long record to within 2.5% of the whole-record FRF's error at every run; README).
const FRAME_BINS_BELOW_BAND: f64 = 8.0;

/// Whether the strategy's model gets the settling tail: only for records from rest, a smoothed
/// FRF (not the inverse method's raw bins) and a static nonlinearity; the hybrid method has it
/// in transient mode already.
fn settling_tail(o: &StudyOptions, spell: Spelling) -> Result<bool> {
    if !o.settling_tail {
        return Ok(false);
    }
    let name = spell.name("settling_tail");
    let why = if o.method == Method::Hybrid {
        Some("the hybrid method extends every record by the settling tail in transient mode already".to_owned())
    } else if o.method.uses_inverse_estimate() {
        Some(format!(
            "{} inverts the raw FRF bins of the record, which have no counterpart at twice its length",
            spell.with_value("method", o.method.name())
        ))
    } else if o.mode != RunMode::Transient {
        Some(format!(
            "it models records from rest; give {} (periodic records wrap around by themselves)",
            spell.with_value("mode", "transient")
        ))
    } else if o.sysid_rate_of.is_some() {
        Some(format!(
            "the transformed coordinates of {} are planned for the record's length",
            spell.name("sysid_rate_of")
        ))
    } else {
        None
    };
    match why {
        Some(why) => Err(Error::invalid(format!("{name} does not apply: {why}"))),
        None => Ok(true),
    }
}

/// The default FRF frame of a fitting method: the shortest power of two with
/// [`FRAME_BINS_BELOW_BAND`] bins below the band's low edge, when that is shorter than the
/// record (`None`: frames of the record, as on the paper's 2048 samples at 64 Hz for 0.1 Hz,
/// where 8192 would be needed). A long record is simulated only in its runs, not ten times over.
pub fn default_frame_len(band: Band, fs: f64, n: usize) -> Option<usize> {
    if !(band.lo > 0.0) {
        return None;
    }
    let len = ((FRAME_BINS_BELOW_BAND * fs / band.lo).ceil() as usize).next_power_of_two();
    (len < n).then_some(len)
}

/// The identification excitation the study uses: the given one, else a sine on a one-channel
/// rig (the paper's) and random on others.
fn ident_kind(o: &StudyOptions, one_channel: bool) -> IdentKind {
    o.ident.unwrap_or(if one_channel { IdentKind::Sine } else { IdentKind::Random })
}

/// Refuses every given option that would not affect the study.
fn check_applicable(o: &StudyOptions, n_drives: usize, n_responses: usize, spell: Spelling) -> Result<()> {
    let method = o.method;
    let given = |key: &'static str, set: bool| set.then_some(key);
    let refuse = |key: &str, why: String| Err(Error::invalid(format!("{} does not apply: {why}", spell.name(key))));
    if o.frf_file.is_some() {
        let several = n_drives * n_responses > 1;
        let measuring = [
            given("frf_frames", o.frf_frames.is_some()),
            given("frf_frame_len", o.frf_frame_len.is_some()),
            given("frf_seed", o.frf_seed.is_some()),
            given("sysid_frf_rms", o.sysid_frf_rms.is_some()),
            given("frf_rms", o.frf_rms.is_some() && !(method.identifies() && several)),
        ];
        if let Some(key) = measuring.into_iter().flatten().next() {
            return refuse(key, format!("{} gives the FRF, none is measured", spell.name("frf")));
        }
    }
    if !method.identifies() {
        let sysid_only = [
            given("sysid_frf_rms", o.sysid_frf_rms.is_some()),
            given("sysid_rate_of", o.sysid_rate_of.is_some()),
            given("ident", o.ident.is_some()),
            given("ident_amplitude", o.ident_amplitude.is_some()),
            given("ident_frequency", o.ident_frequency.is_some()),
            given("ident_rms", o.ident_rms.is_some()),
            given("ident_seed", o.ident_seed.is_some()),
            given("ident_repeats", o.ident_repeats.is_some()),
            given("ident_record", o.ident_record.is_some()),
            given("ident_frame_len", o.ident_frame_len.is_some()),
            given("degree", o.degree.is_some()),
        ];
        if let Some(key) = sysid_only.into_iter().flatten().next() {
            return refuse(
                key,
                format!(
                    "it sets the identification of {}, this study is {}",
                    spell.with_value("method", "sysid"),
                    method.name()
                ),
            );
        }
    }
    if o.ident_frame_len.is_some() && o.sysid_rate_of.is_some() {
        return refuse(
            "ident_frame_len",
            format!(
                "with {} the fit of q refines C̃ itself on the identification record, so that record must be the \
                 target's; leave {} out",
                spell.name("sysid_rate_of"),
                spell.name("ident_frame_len")
            ),
        );
    }
    if method == Method::Inverse
        && let Some(key) =
            [given("fit_num", o.fit_num.is_some()), given("fit_den", o.fit_den.is_some())].into_iter().flatten().next()
    {
        return refuse(
            key,
            format!(
                "{} estimates the inverse FRF directly, without a rational fit",
                spell.with_value("method", "inverse")
            ),
        );
    }
    if n_drives == 1 && n_responses == 1 && method.identifies() && o.frf_rms.is_some() {
        return refuse(
            "frf_rms",
            format!(
                "sysid on a one-channel rig measures only the low-level FRF ({}) and takes its defaults from the \
                 paper, not from the full level",
                spell.name("sysid_frf_rms")
            ),
        );
    }
    if method.identifies() {
        let kind = ident_kind(o, n_drives == 1 && n_responses == 1);
        let (excitation, unused) = match kind {
            IdentKind::Sine => {
                ("sine", [given("ident_rms", o.ident_rms.is_some()), given("ident_seed", o.ident_seed.is_some())])
            }
            IdentKind::Random => (
                "random",
                [
                    given("ident_amplitude", o.ident_amplitude.is_some()),
                    given("ident_frequency", o.ident_frequency.is_some()),
                ],
            ),
        };
        if let Some(key) = unused.into_iter().flatten().next() {
            let default = if o.ident.is_none() { ", the default on this rig" } else { "" };
            return refuse(
                key,
                format!(
                    "the identification excitation is {excitation} ({}{default})",
                    spell.with_value("ident", excitation)
                ),
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const BAND: Band = Band { lo: 0.1, hi: 6.0 };

    fn resolve(method: Method, given: Option<usize>, rate_of: bool, n: usize) -> Result<Option<usize>> {
        let mut o = StudyOptions::new(method);
        o.ident_frame_len = given;
        o.sysid_rate_of = rate_of.then(|| "y".to_owned());
        let frf = frame_len(&o, BAND, 64.0, n, Spelling::Cli)?;
        ident_frame_len(&o, BAND, 64.0, n, frf, Spelling::Cli)
    }

    #[test]
    fn the_identification_follows_a_shorter_frf_frame_unless_told_otherwise() {
        // A long record: the FRF's default frame (8192 at 64 Hz for 0.1 Hz), for both methods
        // that identify; the paper's 2048 samples keep the whole record, as before the option.
        for method in [Method::Sysid, Method::Hybrid] {
            assert_eq!(resolve(method, None, false, 307_200).unwrap(), Some(8192));
        }
        assert_eq!(resolve(Method::Sysid, None, false, 2048).unwrap(), None);
        assert_eq!(resolve(Method::Conventional, None, false, 307_200).unwrap(), None);
        // Given: its value, the record's own length meaning none; a record that does not
        // resolve the band's low edge is refused by name.
        assert_eq!(resolve(Method::Sysid, Some(4096), false, 307_200).unwrap(), Some(4096));
        assert_eq!(resolve(Method::Sysid, Some(307_200), false, 307_200).unwrap(), None);
        let short = resolve(Method::Sysid, Some(512), false, 307_200).unwrap_err().to_string();
        assert!(short.contains("--ident-frame-len 512 is too short") && short.contains("at least 640"), "{short}");
        // Transformed coordinates refine C̃ on the identification record: the whole record.
        assert_eq!(resolve(Method::Sysid, None, true, 307_200).unwrap(), None);
    }
}
