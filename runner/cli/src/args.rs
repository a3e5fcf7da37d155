//! Argument parsers shared by the study commands, and checks that name the argument.

use runner_core::ident::DegreeChoice;
use runner_core::signal::Band;
use runner_rig::rig::Rig;
use runner_study::error::{Error, Result};
use runner_study::record_io;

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
        let data_type = if self.float {
            runner_study::rpc3::DataType::FloatingPoint
        } else {
            runner_study::rpc3::DataType::ShortInteger
        };
        record_io::WriteOptions {
            csv: match self.csv_style {
                CsvStyleArg::Units => record_io::CsvStyle::Units,
                CsvStyleArg::Fmpy => record_io::CsvStyle::Fmpy,
            },
            rpc3: runner_study::rpc3::WriteOptions { data_type, ..runner_study::rpc3::WriteOptions::default() },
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
    }
}
