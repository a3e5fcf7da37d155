//! Argument parsers shared by the study commands, and checks that name the argument.

use std::path::Path;

use crate::csv_io::Record;
use crate::error::{Error, Result};
use crate::ident::DegreeChoice;
use crate::record_io;
use crate::rig::{Rig, RigUnits};
use crate::signal::Band;

/// How a command writes its time histories (`--csv-style`, `--float`).
#[derive(Clone, Debug, Default, clap::Args)]
pub struct OutputFormat {
    /// CSV written: `units` (`time [s],y [m]`, read back by the runner) or `fmpy` (header of plain
    /// names, the FMU's variable names for rig channels, as fmpy's read_csv and simulate_fmu's
    /// input want; the units go in a side note `<file>.units`, which the runner reads back).
    #[arg(long, value_enum, default_value_t = CsvStyleArg::Units)]
    pub csv_style: CsvStyleArg,
    /// Write RPC III files (.drv, .rsp, .rpc, .tim) as 32-bit floats instead of 16-bit integers
    /// with a per-channel scale.
    #[arg(long)]
    pub float: bool,
}

/// `--csv-style`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum CsvStyleArg {
    #[default]
    Units,
    Fmpy,
}

impl OutputFormat {
    pub fn options(&self) -> record_io::WriteOptions {
        let data_type =
            if self.float { crate::rpc3::DataType::FloatingPoint } else { crate::rpc3::DataType::ShortInteger };
        record_io::WriteOptions {
            csv: match self.csv_style {
                CsvStyleArg::Units => record_io::CsvStyle::Units,
                CsvStyleArg::Fmpy => record_io::CsvStyle::Fmpy,
            },
            rpc3: crate::rpc3::WriteOptions { data_type, ..crate::rpc3::WriteOptions::default() },
        }
    }

    /// Column names for (channel, FMU variable) pairs: the channel names, or with
    /// `--csv-style fmpy` the variable names (fmpy matches input columns by variable).
    pub fn names<'a>(&self, channels: impl Iterator<Item = (&'a str, &'a str)>) -> Vec<String> {
        channels
            .map(|(channel, variable)| match self.csv_style {
                CsvStyleArg::Units => channel.to_owned(),
                CsvStyleArg::Fmpy => variable.to_owned(),
            })
            .collect()
    }

    /// What else was written, for a summary line: ` (units in x.units)`, ` (RPC III, 16-bit, ...)`.
    pub fn describe(&self, written: &record_io::Written) -> String {
        if let Some(note) = &written.side_note {
            return format!(" (fmpy-style CSV, units in {})", note.display());
        }
        match &written.rpc3 {
            Some(report) => {
                let worst = report
                    .channels
                    .iter()
                    .map(|c| if c.peak > 0.0 { c.max_abs_error / c.peak } else { 0.0 })
                    .fold(0.0, f64::max);
                let kind = if self.float { "32-bit floats" } else { "16-bit integers" };
                format!(" (RPC III, {kind}, storage error at most {worst:.1e} of each channel's peak)")
            }
            None => String::new(),
        }
    }
}

/// `LO:HI` in Hz, e.g. `0.1:5`.
pub fn parse_band(s: &str) -> Result<Band, String> {
    let (lo, hi) = s.split_once(':').ok_or_else(|| format!("expected LO:HI in Hz, e.g. 0.1:5, got '{s}'"))?;
    let num = |v: &str| v.trim().parse::<f64>().map_err(|_| format!("'{v}' is not a number (expected LO:HI in Hz)"));
    Band::new(num(lo)?, num(hi)?).map_err(|e| e.to_string())
}

/// `T0:T1` in seconds.
pub fn parse_window(s: &str) -> Result<(f64, f64), String> {
    let band = parse_band(s).map_err(|e| e.replace("in Hz", "in s"))?;
    Ok((band.lo, band.hi))
}

/// A polynomial degree, or `auto` (BIC over degrees 1..=7).
pub fn parse_degree(s: &str) -> Result<DegreeChoice, String> {
    if s == "auto" {
        return Ok(DegreeChoice::Bic { max: 7 });
    }
    match s.parse::<usize>() {
        Ok(d) if d >= 1 => Ok(DegreeChoice::Fixed(d)),
        _ => Err(format!("expected a degree >= 1 or 'auto', got '{s}'")),
    }
}

/// The band checked against the rig's Nyquist frequency, the error naming `--band`.
pub fn checked_band(band: Band, rig: &Rig) -> Result<Band> {
    band.check_nyquist(rig.config.sample_rate).map_err(|_| {
        Error::invalid(format!(
            "--band {}:{} extends beyond the Nyquist frequency {} Hz of rig {} (sample rate {} Hz)",
            band.lo,
            band.hi,
            rig.config.sample_rate / 2.0,
            rig.path.display(),
            rig.config.sample_rate
        ))
    })?;
    Ok(band)
}

/// A positive finite value of argument `name`.
pub fn positive(name: &str, v: f64) -> Result<f64> {
    if v > 0.0 && v.is_finite() { Ok(v) } else { Err(Error::invalid(format!("{name} must be positive, got {v}"))) }
}

/// `path` with its extension replaced by `suffix` (which includes any dots): `target.csv` →
/// `target.drive.csv`.
pub fn beside(path: &Path, suffix: &str) -> std::path::PathBuf {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!("{stem}{suffix}"))
}

/// The record of `path` for `rig`: CSV or RPC III by extension, at the rig's sample rate, every
/// channel column in its channel's unit (see [`crate::record_io::read_for_rig`]). What was
/// converted or assumed is printed as `note:` lines on stderr (not with --quiet). This is the
/// one entry point for drive and target files of every command.
pub fn read_record(path: &Path, what: &str, rig: &Rig) -> Result<Record> {
    let units = RigUnits::of_rig(rig)?;
    read_record_with(path, what, rig, &units)
}

/// [`read_record`] with the rig's units already known (from a loaded FMU's description).
pub fn read_record_with(path: &Path, what: &str, rig: &Rig, units: &RigUnits) -> Result<Record> {
    let loaded = record_io::read_for_rig(path, what, rig, units)?;
    print_notes(&loaded.notes);
    Ok(loaded.record)
}

/// Notes go to stderr beside the warnings, unless --quiet.
pub fn print_notes(notes: &[String]) {
    if crate::fmu::log_verbosity() != crate::fmu::LogVerbosity::Quiet {
        for note in notes {
            eprintln!("note: {note}");
        }
    }
}

/// Where the drive of a target goes: `<stem>.drive.csv` beside a CSV target,
/// `<stem>.drive.drv` beside an RPC III one (`t.rsp` → `t.drive.drv`).
pub fn drive_beside(target: &Path) -> std::path::PathBuf {
    match record_io::Format::of(target) {
        Some(record_io::Format::Rpc3) => beside(target, ".drive.drv"),
        _ => beside(target, ".drive.csv"),
    }
}

/// The drive `runner target` wrote beside `target`, if there is one: `<stem>.drive.csv` or
/// `<stem>.drive.drv` (the one of the target's format first).
pub fn find_drive_beside(target: &Path) -> Option<std::path::PathBuf> {
    let first = drive_beside(target);
    let other = match record_io::Format::of(target) {
        Some(record_io::Format::Rpc3) => beside(target, ".drive.csv"),
        _ => beside(target, ".drive.drv"),
    };
    [first, other].into_iter().find(|p| p.exists())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_bands_windows_and_degrees() {
        assert_eq!(parse_band("0.1:5").unwrap(), Band { lo: 0.1, hi: 5.0 });
        assert!(parse_band("5").unwrap_err().contains("LO:HI"));
        assert!(parse_band("5:1").unwrap_err().contains("lo < hi"));
        assert_eq!(parse_window("0:8").unwrap(), (0.0, 8.0));
        assert_eq!(parse_degree("auto").unwrap(), DegreeChoice::Bic { max: 7 });
        assert_eq!(parse_degree("3").unwrap(), DegreeChoice::Fixed(3));
        assert!(parse_degree("0").is_err());
        assert_eq!(beside(Path::new("a/target.csv"), ".drive.csv"), Path::new("a/target.drive.csv"));
    }
}
