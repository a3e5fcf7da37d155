//! What the target tells a study before anything runs: the drive band when none is given, and
//! the traps a target sets for the chosen options (power outside the band, a record that does
//! not wrap in periodic mode), reported as warnings with their figures.
//!
//! The default band is the band holding 99.9% of the power of the drive that made the target
//! when that drive is known (`<stem>.drive.csv` beside it), else of the target itself; edges
//! rounded outwards to one significant digit. The drive's band is the better guess where it
//! is known: a rig's responses hold power the rig makes outside the drive's band (harmonics,
//! and accelerations weigh high frequencies up), which a wider drive band would only excite.

use super::plan::Spelling;
use crate::error::{Error, Result};
use runner_core::signal::{Band, PowerSpectrum, wrap_mismatch};
use runner_core::system::RunMode;

/// The default band holds all but this fraction of the target's power (half below, half above),
/// its edges rounded outwards to one significant digit.
pub const DEFAULT_BAND_LEFT_OUT: f64 = 1e-3;
/// A given band leaving out more than this fraction of the target's power gets a warning.
pub const OUTSIDE_POWER_WARNING: f64 = 1e-3;
/// Periodic mode warns above this [`wrap_mismatch`] (whole periods of band-limited targets
/// score below 2, transient records 10 and more).
pub const WRAP_WARNING: f64 = 5.0;

/// The study's band and what was found on the way.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetChecks {
    pub band: Band,
    /// Where the band came from, in words: `given by --band`, or the rule.
    pub band_source: String,
    pub warnings: Vec<String>,
}

/// `lo–hi Hz` as a user would write it.
pub fn band_text(band: Band) -> String {
    format!("{}–{} Hz", band.lo, band.hi)
}

/// Checks `target` (channel-major, response `names`) at rate `fs` against the given band (or
/// chooses it, from `drive` when the drive that made the target is known) and the run mode.
pub fn check_target(
    target: &[Vec<f64>],
    names: &[&str],
    fs: f64,
    given: Option<Band>,
    drive: Option<(&[Vec<f64>], &str)>,
    mode: RunMode,
    spell: Spelling,
) -> Result<TargetChecks> {
    let spectrum = PowerSpectrum::of(target, fs).map_err(|e| Error::invalid(format!("target: {e}")))?;
    let holding = spectrum.band_holding(DEFAULT_BAND_LEFT_OUT, fs / 2.0);
    let percent = 100.0 * (1.0 - DEFAULT_BAND_LEFT_OUT);
    let mut warnings = Vec::new();
    let (band, band_source) = match (given, drive) {
        (None, Some((drive, source))) => {
            let spectrum = PowerSpectrum::of(drive, fs).map_err(|e| Error::invalid(format!("{source}: {e}")))?;
            (
                spectrum.band_holding(DEFAULT_BAND_LEFT_OUT, fs / 2.0),
                format!(
                    "the band holding {percent}% of the power of the drive that made the target ({source}), rounded \
                     outwards ({} not given)",
                    spell.name("band")
                ),
            )
        }
        (None, None) => (
            holding,
            format!(
                "the band holding {percent}% of the target's power, rounded outwards ({} not given)",
                spell.name("band")
            ),
        ),
        (Some(band), _) => {
            let outside = spectrum.fraction_outside(band);
            if outside > OUTSIDE_POWER_WARNING {
                warnings.push(format!(
                    "{:.3}% of the target's power lies outside the drive band {} ({}): unless the rig makes it \
                     from the drive in the band (harmonics), the error cannot fall below about {:.2}% (its square \
                     root); {percent}% of the power lies in {}",
                    100.0 * outside,
                    band_text(band),
                    spell.name("band"),
                    100.0 * outside.sqrt(),
                    band_text(holding)
                ));
            }
            (band, format!("given by {}", spell.name("band")))
        }
    };
    if let RunMode::Periodic { .. } = mode {
        for (channel, name) in target.iter().zip(names) {
            if let Some(m) = wrap_mismatch(channel).filter(|&m| m > WRAP_WARNING) {
                warnings.push(format!(
                    "the target's channel {name} does not wrap around: continuing its last samples misses its \
                     first by {m:.1} × its rms change of slope per sample (whole periods stay below 2); periodic \
                     mode repeats the record, so that jump stays in the error: give a target of whole periods or {}",
                    spell.with_value("mode", "transient")
                ));
            }
        }
    }
    Ok(TargetChecks { band, band_source, warnings })
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    fn tone(f: f64, n: usize, fs: f64) -> Vec<f64> {
        (0..n).map(|k| (2.0 * PI * f * k as f64 / fs).sin()).collect()
    }

    #[test]
    fn band_from_the_target_and_a_warning_for_power_outside() {
        let (n, fs) = (2048, 64.0);
        let target: Vec<f64> = tone(1.0, n, fs).iter().zip(tone(7.0, n, fs)).map(|(a, b)| a + 0.5 * b).collect();
        let chosen =
            check_target(std::slice::from_ref(&target), &["y"], fs, None, None, RunMode::Transient, Spelling::Cli)
                .unwrap();
        assert_eq!(chosen.band, Band { lo: 1.0, hi: 7.0 });
        assert!(chosen.warnings.is_empty(), "{:?}", chosen.warnings);
        let given = Band { lo: 0.1, hi: 5.0 };
        let checked = check_target(
            std::slice::from_ref(&target),
            &["y"],
            fs,
            Some(given),
            None,
            RunMode::Transient,
            Spelling::Cli,
        )
        .unwrap();
        assert_eq!(checked.band, given);
        // 0.25 of 1.25 of the power is at 7 Hz
        assert!(
            checked.warnings[0]
                .starts_with("20.000% of the target's power lies outside the drive band 0.1–5 Hz (--band)")
        );
        assert!(checked.warnings[0].contains("below about 44.72% (its square root)"), "{}", checked.warnings[0]);
        assert!(checked.warnings[0].contains("lies in 1–7 Hz"), "{}", checked.warnings[0]);
        // the drive that made it, when known, sets the default band
        let drive: Vec<f64> = tone(1.0, n, fs).iter().zip(tone(3.0, n, fs)).map(|(a, b)| a + b).collect();
        let from_drive =
            check_target(&[target], &["y"], fs, None, Some((&[drive], "d.csv")), RunMode::Transient, Spelling::Cli)
                .unwrap();
        assert_eq!(from_drive.band, Band { lo: 1.0, hi: 3.0 });
        assert!(
            from_drive.band_source.contains("the drive that made the target (d.csv)"),
            "{}",
            from_drive.band_source
        );
    }

    #[test]
    fn periodic_mode_warns_when_the_target_does_not_wrap() {
        let (n, fs) = (2048, 64.0);
        let whole = tone(1.0, n, fs);
        let cut = tone(1.01, n, fs);
        let mode = RunMode::Periodic { lead_in: 2 };
        assert!(check_target(&[whole], &["y"], fs, None, None, mode, Spelling::Cli).unwrap().warnings.is_empty());
        let w =
            check_target(std::slice::from_ref(&cut), &["y"], fs, None, None, mode, Spelling::Script).unwrap().warnings;
        assert!(w[0].starts_with("the target's channel y does not wrap around"), "{w:?}");
        assert!(w[0].ends_with("mode: \"transient\""), "{w:?}");
        assert!(
            check_target(&[cut], &["y"], fs, None, None, RunMode::Transient, Spelling::Cli)
                .unwrap()
                .warnings
                .is_empty()
        );
    }
}
