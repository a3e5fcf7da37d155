//! Drive and response records as CSV: one header row, `time` then one column per channel.
//!
//! A header cell may carry a unit in brackets, `drive [m]`; the channel name is the part before
//! it. Rows are samples; time must advance by 1/fs.

use std::path::Path;

use crate::error::{Error, Result};
use crate::rig::nearest;

/// A channel-major record read from or written to CSV.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub names: Vec<String>,
    pub units: Vec<Option<String>>,
    pub time: Vec<f64>,
    /// `data[channel][sample]`
    pub data: Vec<Vec<f64>>,
}

/// Splits `name [unit]` into its parts.
pub fn split_header(cell: &str) -> (String, Option<String>) {
    let cell = cell.trim();
    match (cell.find('['), cell.ends_with(']')) {
        (Some(open), true) => (cell[..open].trim().to_owned(), Some(cell[open + 1..cell.len() - 1].trim().to_owned())),
        _ => (cell.to_owned(), None),
    }
}

fn config_error(path: &Path, line: Option<u64>, message: String) -> Error {
    Error::Config { path: path.to_owned(), line: line.map(|l| l as usize), column: None, message }
}

impl Record {
    pub fn read(path: &Path) -> Result<Record> {
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_path(path)
            .map_err(|e| csv_error(path, e))?;
        let header = reader.headers().map_err(|e| csv_error(path, e))?.clone();
        let cells: Vec<(String, Option<String>)> = header.iter().map(split_header).collect();
        if cells.first().map(|c| c.0.as_str()) != Some("time") {
            return Err(config_error(
                path,
                Some(1),
                format!("the first column must be 'time', found '{}'", header.get(0).unwrap_or("")),
            ));
        }
        if cells.len() < 2 {
            return Err(config_error(path, Some(1), "no channel columns after 'time'".into()));
        }
        let channels = &cells[1..];
        let mut time = Vec::new();
        let mut data = vec![Vec::new(); channels.len()];
        for row in reader.records() {
            let row = row.map_err(|e| csv_error(path, e))?;
            let line = row.position().map(|p| p.line());
            let mut values = row.iter().enumerate().map(|(i, cell)| {
                cell.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                    config_error(path, line, format!("column '{}': '{cell}' is not a finite number", cells[i].0))
                })
            });
            time.push(values.next().expect("csv rows have the header's length")?);
            for (c, v) in values.enumerate() {
                data[c].push(v?);
            }
        }
        if time.len() < 2 {
            return Err(config_error(path, None, format!("a record needs at least 2 samples, found {}", time.len())));
        }
        Ok(Record {
            names: channels.iter().map(|c| c.0.clone()).collect(),
            units: channels.iter().map(|c| c.1.clone()).collect(),
            time,
            data,
        })
    }

    /// Checks that time advances by 1/fs (to 1e-6 of a sample) from its first value.
    pub fn check_sample_rate(&self, path: &Path, fs: f64) -> Result<()> {
        let h = 1.0 / fs;
        for (i, t) in self.time.iter().enumerate() {
            let want = self.time[0] + i as f64 * h;
            if (t - want).abs() > 1e-6 * h.max(want.abs() * 1e-3) {
                return Err(config_error(
                    path,
                    Some(i as u64 + 2),
                    format!("time {t} at sample {i} does not follow the rig's sample rate {fs} Hz (expected {want})"),
                ));
            }
        }
        Ok(())
    }

    /// The columns for `channels`, in that order; an unknown or missing name is an error.
    pub fn columns(&self, path: &Path, channels: &[&str]) -> Result<Vec<Vec<f64>>> {
        for name in &self.names {
            if !channels.contains(&name.as_str()) {
                let hint = nearest(name, channels.iter().copied())
                    .map(|n| format!("; did you mean '{n}'?"))
                    .unwrap_or_default();
                return Err(config_error(
                    path,
                    Some(1),
                    format!("column '{name}' is not a drive channel of the rig ({}){hint}", channels.join(", ")),
                ));
            }
        }
        channels
            .iter()
            .map(|ch| {
                self.names.iter().position(|n| n == ch).map(|i| self.data[i].clone()).ok_or_else(|| {
                    config_error(
                        path,
                        Some(1),
                        format!("no column for drive channel '{ch}' (columns: {})", self.names.join(", ")),
                    )
                })
            })
            .collect()
    }

    /// Writes the record atomically (temporary file, then rename).
    pub fn write(&self, path: &Path) -> Result<()> {
        let mut writer = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["time [s]".to_owned()];
        header.extend(self.names.iter().zip(&self.units).map(|(n, u)| match u {
            Some(u) => format!("{n} [{u}]"),
            None => n.clone(),
        }));
        writer.write_record(&header).map_err(|e| csv_error(path, e))?;
        for (i, t) in self.time.iter().enumerate() {
            let row = std::iter::once(*t).chain(self.data.iter().map(|c| c[i])).map(|v| format!("{v:e}"));
            writer.write_record(row).map_err(|e| csv_error(path, e))?;
        }
        let bytes = writer.into_inner().map_err(|e| Error::io(path, e.into_error()))?;
        crate::fs_util::write_atomic(path, &bytes)
    }
}

fn csv_error(path: &Path, e: csv::Error) -> Error {
    let line = e.position().map(|p| p.line() as usize);
    let message = e.to_string();
    match e.into_kind() {
        csv::ErrorKind::Io(io) => Error::io(path, io),
        _ => Error::Config { path: path.to_owned(), line, column: None, message },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_units_are_split() {
        assert_eq!(split_header(" drive [m] "), ("drive".into(), Some("m".into())));
        assert_eq!(split_header("y"), ("y".into(), None));
    }

    #[test]
    fn round_trip_and_column_mapping() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        let rec = Record {
            names: vec!["b".into(), "a".into()],
            units: vec![Some("m".into()), None],
            time: vec![0.0, 0.5, 1.0],
            data: vec![vec![1.0, 2.0, 3.0], vec![-1.0, 0.1, 1e-17]],
        };
        rec.write(&path).unwrap();
        let back = Record::read(&path).unwrap();
        assert_eq!(back.names, rec.names);
        assert_eq!(back.units, rec.units);
        assert_eq!(back.data, rec.data);
        back.check_sample_rate(&path, 2.0).unwrap();
        assert!(back.check_sample_rate(&path, 4.0).unwrap_err().to_string().contains("sample rate 4 Hz"));
        assert_eq!(back.columns(&path, &["a", "b"]).unwrap(), vec![rec.data[1].clone(), rec.data[0].clone()]);
        let err = back.columns(&path, &["a", "bb"]).unwrap_err().to_string();
        assert!(err.contains("column 'b' is not a drive channel") && err.contains("did you mean 'bb'?"), "{err}");
    }

    #[test]
    fn bad_cells_name_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.csv");
        std::fs::write(&path, "time,x\n0,1\n0.5,abc\n").unwrap();
        let err = Record::read(&path).unwrap_err().to_string();
        assert!(err.contains("bad.csv:3") && err.contains("column 'x': 'abc'"), "{err}");
        std::fs::write(&path, "t,x\n0,1\n").unwrap();
        assert!(Record::read(&path).unwrap_err().to_string().contains("first column must be 'time'"));
    }
}
