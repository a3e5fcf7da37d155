//! Argument parsers shared by the study commands, and checks that name the argument.

use std::path::Path;

use crate::csv_io::Record;
use crate::error::{Error, Result};
use crate::ident::DegreeChoice;
use crate::rig::Rig;
use crate::signal::Band;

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

/// The record of `path` at the rig's sample rate.
pub fn read_record(path: &Path, what: &str, rig: &Rig) -> Result<Record> {
    if !path.exists() {
        return Err(Error::invalid(format!("{what} file {} does not exist", path.display())));
    }
    let record = Record::read(path)?;
    record.check_sample_rate(path, rig.config.sample_rate)?;
    Ok(record)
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
