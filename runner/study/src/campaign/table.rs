//! The results table: one CSV row per finished study (its inputs, outcome, errors, wall time).
//!
//! While a campaign runs the table is a journal: each row is appended with one `write` to a
//! file opened for appending, after the study's own files are complete, so a killed campaign
//! leaves whole rows (a torn last line, which only a system crash could leave, is cut off when
//! the journal is opened again). A row is what makes a study finished: a resumed campaign skips
//! every key it finds. When the campaign (or shard) ends the table is rewritten in campaign
//! order, atomically; `wall_s` is the last column so tables compare apart from it with one cut.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::cells::{Cell, CellTarget};
use crate::error::{Error, Result};
use crate::fs_util::write_atomic;
use crate::study::Summary;

/// The table of an unsharded campaign, and the merged one `collect` writes.
pub const RESULTS_FILE: &str = "results.csv";

/// A row of the results table.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Row {
    pub key: String,
    pub rig: String,
    /// `kp=0.3;c=1`
    pub parameters: String,
    /// `seed 7` or the target file as written
    pub target: String,
    /// Drive rms of a generated target.
    pub target_rms: Option<f64>,
    /// `0.1-5` Hz of a generated target.
    pub band: Option<String>,
    pub method: String,
    pub gain: f64,
    pub noise: f64,
    pub frf_seed: Option<u64>,
    pub max_runs: usize,
    pub tol: f64,
    /// `summary.json`'s outcome (`converged`, `runs_used_up`, `diverged`, ..., `error`).
    pub outcome: String,
    /// Runs completed.
    pub runs: usize,
    pub final_error_percent: Option<f64>,
    pub best_run: Option<usize>,
    pub best_error_percent: Option<f64>,
    /// The first run whose error fell below the tolerance.
    pub runs_to_tolerance: Option<usize>,
    /// Error per run in percent, run 0 (100) first, `;`-separated.
    pub errors_percent: String,
    pub message: String,
    /// Seconds the study took (the only column that differs between runs of one campaign).
    pub wall_s: f64,
}

impl Row {
    /// The row of `cell` whose study ended with `summary` (or with an error, `Err(message)`).
    pub fn new(
        cell: &Cell,
        max_runs: usize,
        tol: f64,
        ended: std::result::Result<&Summary, String>,
        wall_s: f64,
    ) -> Row {
        let (target_rms, band) = match &cell.target {
            CellTarget::Generated { rms, band, .. } => (Some(*rms), Some(format!("{}-{}", band.lo, band.hi))),
            CellTarget::File { .. } => (None, None),
        };
        let mut row = Row {
            key: cell.key.clone(),
            rig: cell.rig_label.clone(),
            parameters: cell.parameters_text(),
            target: cell.target.label(),
            target_rms,
            band,
            method: cell.method.to_string(),
            gain: cell.gain,
            noise: cell.noise,
            frf_seed: cell.frf_seed,
            max_runs,
            tol,
            outcome: "error".into(),
            runs: 0,
            final_error_percent: None,
            best_run: None,
            best_error_percent: None,
            runs_to_tolerance: None,
            errors_percent: String::new(),
            message: String::new(),
            wall_s,
        };
        match ended {
            Ok(s) => {
                row.outcome = s.outcome.clone();
                row.runs = s.runs;
                row.final_error_percent = s.final_error_percent;
                row.best_run = s.best_run;
                row.best_error_percent = s.best_error_percent;
                row.runs_to_tolerance = s.errors_percent.iter().skip(1).position(|e| *e < tol * 100.0).map(|i| i + 1);
                row.errors_percent = s.errors_percent.iter().map(f64::to_string).collect::<Vec<_>>().join(";");
                row.message = s.message.clone();
            }
            Err(message) => row.message = message,
        }
        row
    }

    pub fn converged(&self) -> bool {
        self.outcome == "converged"
    }

    /// The errors per run, run 0 first.
    pub fn errors(&self) -> Result<Vec<f64>> {
        if self.errors_percent.is_empty() {
            return Ok(Vec::new());
        }
        self.errors_percent
            .split(';')
            .map(|e| {
                e.parse::<f64>()
                    .map_err(|_| Error::invalid(format!("row {}: errors_percent: '{e}' is not a number", self.key)))
            })
            .collect()
    }
}

/// The header line and one row as CSV bytes.
fn csv_bytes(rows: &[&Row], header: bool) -> Result<Vec<u8>> {
    let mut w = csv::WriterBuilder::new().has_headers(header).from_writer(Vec::new());
    if header && rows.is_empty() {
        w.write_record(HEADER).map_err(|e| Error::invalid(format!("results table: {e}")))?;
    }
    for r in rows {
        w.serialize(r).map_err(|e| Error::invalid(format!("results table: {e}")))?;
    }
    w.into_inner().map_err(|e| Error::invalid(format!("results table: {e}")))
}

/// The columns, in order (also written into an empty journal).
const HEADER: [&str; 21] = [
    "key",
    "rig",
    "parameters",
    "target",
    "target_rms",
    "band",
    "method",
    "gain",
    "noise",
    "frf_seed",
    "max_runs",
    "tol",
    "outcome",
    "runs",
    "final_error_percent",
    "best_run",
    "best_error_percent",
    "runs_to_tolerance",
    "errors_percent",
    "message",
    "wall_s",
];

/// Reads a results table; errors name the file and line.
pub fn read_rows(path: &Path) -> Result<Vec<Row>> {
    let mut r = csv::Reader::from_path(path)
        .map_err(|e| Error::FileFormat { path: path.to_owned(), message: e.to_string() })?;
    let header = r.headers().map_err(|e| Error::FileFormat { path: path.to_owned(), message: e.to_string() })?.clone();
    if header.iter().ne(HEADER) {
        return Err(Error::FileFormat {
            path: path.to_owned(),
            message: format!(
                "not a campaign results table: its header is '{}', expected '{}'",
                header.iter().collect::<Vec<_>>().join(","),
                HEADER.join(",")
            ),
        });
    }
    r.deserialize()
        .map(|row| {
            row.map_err(|e| Error::FileFormat {
                path: path.to_owned(),
                message: match e.position() {
                    Some(p) => format!("line {}: {e}", p.line()),
                    None => e.to_string(),
                },
            })
        })
        .collect()
}

/// Writes `rows` as a whole table, atomically.
pub fn write_rows(path: &Path, rows: &[Row]) -> Result<()> {
    let refs: Vec<&Row> = rows.iter().collect();
    write_atomic(path, &csv_bytes(&refs, true)?)
}

/// The journal a campaign appends its rows to (see the module documentation).
pub struct Journal {
    path: PathBuf,
    file: Mutex<std::fs::File>,
}

impl Journal {
    /// Opens (or creates) the journal at `path`, returning it with the rows it already holds.
    pub fn open(path: &Path) -> Result<(Journal, Vec<Row>)> {
        let io = |e| Error::io(path, e);
        let rows = match std::fs::read(path) {
            Ok(bytes) if !bytes.is_empty() => {
                if !bytes.ends_with(b"\n") {
                    let whole = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
                    eprintln!(
                        "warning: {}: its last row was cut off ({} bytes after the last whole line); that study runs again",
                        path.display(),
                        bytes.len() - whole
                    );
                    let f = OpenOptions::new().write(true).open(path).map_err(io)?;
                    f.set_len(whole as u64).map_err(io)?;
                }
                if std::fs::metadata(path).map_err(io)?.len() == 0 { Vec::new() } else { read_rows(path)? }
            }
            Ok(_) => Vec::new(),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
            Err(e) => return Err(io(e)),
        };
        let mut file = OpenOptions::new().create(true).append(true).open(path).map_err(io)?;
        if file.metadata().map_err(io)?.len() == 0 {
            file.write_all(&csv_bytes(&[], true)?).map_err(io)?;
        }
        Ok((Journal { path: path.to_owned(), file: Mutex::new(file) }, rows))
    }

    /// Appends one row with a single write.
    pub fn append(&self, row: &Row) -> Result<()> {
        let bytes = csv_bytes(&[row], false)?;
        let mut file = self.file.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        file.write_all(&bytes).map_err(|e| Error::io(&self.path, e))
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(key: &str) -> Row {
        Row {
            key: key.into(),
            rig: "duffing.yaml".into(),
            parameters: "kp=0.3".into(),
            target: "seed 1".into(),
            target_rms: Some(1.0),
            band: Some("0.1-5".into()),
            method: "sysid".into(),
            gain: 0.5,
            noise: 0.0,
            frf_seed: None,
            max_runs: 9,
            tol: 1e-3,
            outcome: "converged".into(),
            runs: 2,
            final_error_percent: Some(0.01),
            best_run: Some(2),
            best_error_percent: Some(0.01),
            runs_to_tolerance: Some(2),
            errors_percent: "100;1.990123456789;0.01".into(),
            message: "converged: the error fell below the tolerance, \"quoted\"".into(),
            wall_s: 0.25,
        }
    }

    #[test]
    fn rows_survive_the_journal_exactly_and_a_torn_line_is_cut() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(RESULTS_FILE);
        let (j, rows) = Journal::open(&path).unwrap();
        assert!(rows.is_empty());
        j.append(&row("a")).unwrap();
        j.append(&row("b")).unwrap();
        drop(j);
        // a torn third row, as a crash in the middle of a write would leave
        std::fs::OpenOptions::new().append(true).open(&path).unwrap().write_all(b"c,duffing.yaml,kp").unwrap();
        let (_, rows) = Journal::open(&path).unwrap();
        assert_eq!(rows, vec![row("a"), row("b")]);
        assert_eq!(rows[0].errors().unwrap(), vec![100.0, 1.990123456789, 0.01]);
        assert!(std::fs::read_to_string(&path).unwrap().ends_with("0.25\n"));
    }

    #[test]
    fn a_foreign_table_is_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.csv");
        std::fs::write(&path, "time,y\n0,1\n").unwrap();
        let e = read_rows(&path).unwrap_err().to_string();
        assert!(e.contains("x.csv: not a campaign results table"), "{e}");
    }
}
