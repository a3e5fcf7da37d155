//! Per-run records of an iteration on disk, written so a kill -9 never leaves a torn file.
//!
//! Layout of the output directory:
//! - `target.csv`: the target y^D (checked on resume).
//! Every record has a `time` column (seconds) first, so drive files load like any drive CSV.
//! - `drive_NNN.csv`: the drive of run NNN (column `drive`), as applied (band-limited, clipped).
//! - `response_NNN.csv`: the measured response (`response`) and, when noise is added, the
//!   noise-free one (`response_true`).
//! - `convergence.csv`: `run,error_percent[,true_error_percent]`; run 0 is the zero drive,
//!   whose response is zero, so its error is 100% (the paper's tables start so).
//! - `best_drive.csv`: the drive with the lowest measured error so far.
//!
//! Every file is written to a temporary name in the same directory and renamed into place.
//! `convergence.csv` is written last for each run: it is the commit point that resume reads.
//! Numbers are written in Rust's shortest round-trip form, so records reload bit-exactly.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::fs_util::write_atomic;

pub struct RunFiles {
    dir: PathBuf,
}

impl RunFiles {
    pub fn create(dir: &Path) -> Result<RunFiles> {
        fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        Ok(RunFiles { dir: dir.to_path_buf() })
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }
    pub fn target(&self) -> PathBuf {
        self.dir.join("target.csv")
    }
    pub fn drive(&self, run: usize) -> PathBuf {
        self.dir.join(format!("drive_{run:03}.csv"))
    }
    pub fn response(&self, run: usize) -> PathBuf {
        self.dir.join(format!("response_{run:03}.csv"))
    }
    pub fn convergence(&self) -> PathBuf {
        self.dir.join("convergence.csv")
    }
    pub fn best_drive(&self) -> PathBuf {
        self.dir.join("best_drive.csv")
    }
}

/// Writes equal-length numeric columns with a header row, atomically (temp file + rename).
pub fn write_columns(path: &Path, headers: &[&str], columns: &[&[f64]]) -> Result<()> {
    let rows = columns.first().map_or(0, |c| c.len());
    if headers.len() != columns.len() || columns.iter().any(|c| c.len() != rows) {
        return Err(Error::invalid(format!("{}: columns and headers do not match", path.display())));
    }
    let mut w = csv::Writer::from_writer(Vec::with_capacity(rows * columns.len() * 24));
    let render = |w: &mut csv::Writer<Vec<u8>>| -> csv::Result<()> {
        w.write_record(headers)?;
        let mut row = Vec::with_capacity(columns.len());
        for i in 0..rows {
            row.clear();
            row.extend(columns.iter().map(|c| c[i].to_string()));
            w.write_record(&row)?;
        }
        w.flush()?;
        Ok(())
    };
    render(&mut w).map_err(|e| Error::io(path, std::io::Error::other(e)))?;
    let bytes = w.into_inner().map_err(|e| Error::io(path, e.into_error()))?;
    write_atomic(path, &bytes)
}

/// Reads a numeric CSV with a header row into its headers and columns.
pub fn read_columns(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
    let mut r = csv::Reader::from_path(path).map_err(|e| csv_error(path, e))?;
    let headers: Vec<String> = r.headers().map_err(|e| csv_error(path, e))?.iter().map(str::to_string).collect();
    let mut columns = vec![Vec::new(); headers.len()];
    for (row, record) in r.records().enumerate() {
        let record = record.map_err(|e| csv_error(path, e))?;
        for (c, field) in record.iter().enumerate() {
            let v = field.trim().parse::<f64>().map_err(|_| Error::Config {
                path: path.to_path_buf(),
                line: Some(row + 2),
                column: Some(c + 1),
                message: format!("'{field}' is not a number"),
            })?;
            columns[c].push(v);
        }
    }
    Ok((headers, columns))
}

/// The column named `name` of a file read by [`read_columns`].
pub fn column(path: &Path, headers: &[String], columns: &mut [Vec<f64>], name: &str) -> Result<Vec<f64>> {
    let i = headers.iter().position(|h| h == name).ok_or_else(|| Error::Config {
        path: path.to_path_buf(),
        line: Some(1),
        column: None,
        message: format!("no column '{name}' (columns: {})", headers.join(", ")),
    })?;
    Ok(std::mem::take(&mut columns[i]))
}

fn csv_error(path: &Path, e: csv::Error) -> Error {
    let line = e.position().map(|p| p.line() as usize);
    match e.into_kind() {
        csv::ErrorKind::Io(source) => Error::io(path, source),
        other => Error::Config { path: path.to_path_buf(), line, column: None, message: format!("{other:?}") },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_round_trip_bit_exactly_and_leave_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.csv");
        let a = [0.1, 1.0 / 3.0, -2.5e-300, 12345.678901234567];
        let b = [f64::MIN_POSITIVE, 0.0, -0.0, 7.0];
        write_columns(&path, &["a", "b"], &[&a, &b]).unwrap();
        let (h, mut c) = read_columns(&path).unwrap();
        assert_eq!(column(&path, &h, &mut c, "a").unwrap(), a);
        assert_eq!(column(&path, &h, &mut c, "b").unwrap(), b);
        assert!(column(&path, &h, &mut c, "zz").is_err());
        assert!(!path.with_extension("csv.tmp").exists());
    }

    #[test]
    fn bad_number_names_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.csv");
        fs::write(&path, "drive\n1.0\nabc\n").unwrap();
        let msg = read_columns(&path).unwrap_err().to_string();
        assert!(msg.contains("bad.csv:3:1") && msg.contains("abc"), "{msg}");
    }
}
