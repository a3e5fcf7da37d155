//! Per-run records of an iteration on disk, written so that a kill -9 never leaves a torn file
//! and a resume continues bit-exactly.
//!
//! [`RunRecorder`] is the iteration engine's observer that writes them and reads them back for a
//! resume. Layout of the output directory (column names: see [`RecordColumns`]). The time histories are
//! written and read by [`crate::record_io`], like every drive and response file: `time [s]` then
//! `name [unit]` columns, numbers in Rust's shortest round-trip form, so they reload bit-exactly.
//! - `target.csv`: the target y^D (checked on resume).
//! - `drive_NNN.csv`: the drive of run NNN, as applied (band-limited, clipped).
//! - `response_NNN.csv`: the measured response and, when noise is added, the noise-free one.
//! - `convergence.csv`: `run,error_percent[,true_error_percent]`, and with several response
//!   channels `<channel>_error_percent` each; run 0 is the zero drive, whose response is zero, so
//!   its error is 100% (the paper's tables start so). A table, not a time history.
//! - `best_drive.csv`: the drive with the lowest measured error so far, once a run beats the
//!   zero drive (error below 100%); without such a run there is no file.
//! - With [`RecordFormat::Rpc3`] also `target.rsp`, `drive_NNN.drv` and `response_NNN.rsp`: the
//!   same records as RPC III 32-bit floats, for rig software and other tools. They keep f32
//!   only, so the CSV records stay the resume's exact source: a resume never reads a rounded
//!   drive, and continues bit-identically.
//!
//! **Durability.** Every file is written to a temporary name in the same directory and renamed
//! into place, in this order for each run: drive, response (and their RPC III copies), best
//! drive, then `convergence.csv`,
//! the commit point: a resume takes the runs it lists, and their files are in place before it
//! lists them. Nothing is synced per run ([`crate::fs_util::write_renamed`]). That is enough for
//! what a resume must survive, the runner dying (kill -9, a crash, the OOM killer, a lost
//! terminal): a write that returned is in the kernel's page cache, which outlives the process,
//! and a rename is atomic, so the directory holds whole files and a commit point that names only
//! runs whose files are whole. A sync would only add survival of a crash of the operating system
//! or a power cut, at one disk flush per file (four per run); after one, a run's file may be empty
//! or short, and the resume refuses it naming the file (it reads every recorded sample, with the
//! sample count checked), so it is never silently inexact. The study's results (manifest,
//! `best_drive.drv`, report, `summary.json`) are still synced each, once per study.

use std::fs;
use std::path::{Path, PathBuf};

use runner_core::System;
use runner_core::iterate::{Executor, IterationConfig, IterationOutcome, RunObserver, RunRecord, StoredRun, Strategy};
use runner_core::system::Channels;

use crate::csv_io::{Record, split_header};
use crate::error::{Error, Result};
use crate::fs_util::write_renamed;
use crate::record_io::{self, WriteOptions};
use crate::rpc3;

/// The formats the run records are written in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum RecordFormat {
    /// CSV only.
    #[default]
    Csv,
    /// CSV and RPC III 32-bit float copies (`target.rsp`, `drive_NNN.drv`, `response_NNN.rsp`).
    Rpc3,
}

impl RecordFormat {
    pub fn name(self) -> &'static str {
        match self {
            RecordFormat::Csv => "csv",
            RecordFormat::Rpc3 => "rpc3",
        }
    }
}

/// One channel column of a record: its name and unit, written `name [unit]` as drive CSVs are.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    pub name: String,
    pub unit: Option<String>,
}

impl Column {
    pub fn new(name: impl Into<String>, unit: Option<&str>) -> Column {
        Column { name: name.into(), unit: unit.map(str::to_owned) }
    }
    fn plain(name: String) -> Column {
        Column { name, unit: None }
    }
    /// The header cell: `name [unit]`, or the name alone.
    pub fn header(&self) -> String {
        match &self.unit {
            Some(u) => format!("{} [{u}]", self.name),
            None => self.name.clone(),
        }
    }
}

/// The rig's drive and response channels, named in the record files.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ChannelNames {
    pub drives: Vec<Column>,
    pub responses: Vec<Column>,
}

/// Columns of the record files.
///
/// One unnamed channel keeps the paper's single-channel layout (`drive`, `response`,
/// `response_true`, `target`). Named channels, or several, use the channel names: drives for the
/// drive files, responses for the response and target files, `<response>_true` for the
/// noise-free response; unnamed channel c of several is `drive_c` / `response_c`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RecordColumns {
    pub drive: Vec<Column>,
    pub response: Vec<Column>,
    pub response_true: Vec<Column>,
    pub target: Vec<Column>,
}

impl RecordColumns {
    pub fn new(n_inputs: usize, n_outputs: usize, names: Option<&ChannelNames>) -> Result<RecordColumns> {
        let numbered = |base: &str, n: usize| -> Vec<Column> {
            if n == 1 {
                vec![Column::plain(base.to_owned())]
            } else {
                (0..n).map(|c| Column::plain(format!("{base}_{c}"))).collect()
            }
        };
        let truth = |responses: &[Column]| -> Vec<Column> {
            responses.iter().map(|r| Column { name: format!("{}_true", r.name), unit: r.unit.clone() }).collect()
        };
        let Some(names) = names else {
            let response = numbered("response", n_outputs);
            let target = if n_outputs == 1 { vec![Column::plain("target".to_owned())] } else { response.clone() };
            return Ok(RecordColumns {
                drive: numbered("drive", n_inputs),
                response_true: truth(&response),
                response,
                target,
            });
        };
        if names.drives.len() != n_inputs || names.responses.len() != n_outputs {
            return Err(Error::invalid(format!(
                "record column names: {} drive and {} response names for a system with {n_inputs} and {n_outputs}",
                names.drives.len(),
                names.responses.len()
            )));
        }
        let response_true = truth(&names.responses);
        for group in [&names.drives, &names.responses] {
            let mut all: Vec<&str> = group.iter().map(|c| c.name.as_str()).collect();
            if group == &names.responses {
                all.extend(response_true.iter().map(|c| c.name.as_str()));
            }
            for (i, name) in all.iter().enumerate() {
                let bad =
                    name.is_empty() || *name == "time" || name.contains(['[', ']', ',']) || all[..i].contains(name);
                if bad {
                    return Err(Error::invalid(format!(
                        "record column names: '{name}' is empty, 'time', contains [ ] or a comma, or is used twice ({})",
                        all.join(", ")
                    )));
                }
            }
        }
        Ok(RecordColumns {
            drive: names.drives.clone(),
            response: names.responses.clone(),
            response_true,
            target: names.responses.clone(),
        })
    }
}

pub struct RunFiles {
    dir: PathBuf,
    format: RecordFormat,
}

impl RunFiles {
    pub fn create(dir: &Path, format: RecordFormat) -> Result<RunFiles> {
        fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        Ok(RunFiles { dir: dir.to_path_buf(), format })
    }

    /// The RPC III copy of the target or a run's record (`.drv` for drives, `.rsp` for the
    /// target and responses) when the records are written in RPC III too; the best drive has
    /// none (the study writes `best_drive.drv`).
    pub fn rpc3_copy(&self, csv: &Path) -> Option<PathBuf> {
        let stem = csv.file_stem()?.to_str()?;
        let extension = if stem.starts_with("drive_") {
            "drv"
        } else if stem == "target" || stem.starts_with("response_") {
            "rsp"
        } else {
            return None;
        };
        (self.format == RecordFormat::Rpc3).then(|| csv.with_extension(extension))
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

/// How a study's run records are written: the formats and the column names.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    pub format: RecordFormat,
    /// Without names one channel is `drive`/`response`/`target` and channel c of several is
    /// `drive_c`/`response_c`.
    pub channel_names: Option<ChannelNames>,
}

/// The iteration's records in one directory: written run by run as the engine reports them
/// (see the module documentation for the order and why it is safe), and read back for a resume.
pub struct RunRecorder {
    files: RunFiles,
    columns: RecordColumns,
    /// Sample times of the record, the first column of every record file.
    time: Vec<f64>,
    fs: f64,
    /// Whether responses carry measurement noise (and so a noise-free copy).
    noisy: bool,
}

impl RunRecorder {
    /// Records of an iteration of `n_inputs` drive and `n_outputs` response channels of `len`
    /// samples at `fs` Hz into `dir` (created if need be).
    pub fn new(
        dir: &Path,
        recording: &Recording,
        (n_inputs, n_outputs): (usize, usize),
        len: usize,
        fs: f64,
        noisy: bool,
    ) -> Result<RunRecorder> {
        let columns = RecordColumns::new(n_inputs, n_outputs, recording.channel_names.as_ref())?;
        let files = RunFiles::create(dir, recording.format)?;
        let time = (0..len).map(|i| i as f64 / fs).collect();
        Ok(RunRecorder { files, columns, time, fs, noisy })
    }

    /// The runs `convergence.csv` lists, read back for a resume towards `target`; the target
    /// must be the one recorded.
    pub fn stored_runs(&self, target: &[Vec<f64>]) -> Result<Vec<StoredRun>> {
        let (files, columns) = (&self.files, &self.columns);
        let (len, fs) = (self.time.len(), self.fs);
        let path = files.target();
        let recorded =
            read_record(&path, &columns.target, len, fs).map_err(|e| Error::invalid(format!("resume: {e}")))?;
        if recorded != target {
            return Err(Error::invalid(format!(
                "resume: the target differs from the one recorded in {}",
                path.display()
            )));
        }
        let path = files.convergence();
        let (h, mut c) = read_columns(&path)?;
        let completed = column(&path, &h, &mut c, "run")?.into_iter().filter(|&r| r >= 1.0).count();
        let noisy = self.noisy;
        if h.iter().any(|x| x == "true_error_percent") != noisy {
            return Err(Error::invalid(format!(
                "resume: {} was recorded {} measurement noise, but the iteration is configured {}",
                path.display(),
                if noisy { "without" } else { "with" },
                if noisy { "with" } else { "without" }
            )));
        }
        (1..=completed)
            .map(|run| {
                let drive = stored(&files.drive(run), &columns.drive, len, fs, "drive", run)?;
                let response = stored(&files.response(run), &columns.response, len, fs, "response", run)?;
                let response_true = if noisy {
                    Some(stored(&files.response(run), &columns.response_true, len, fs, "response", run)?)
                } else {
                    None
                };
                Ok(StoredRun { drive, response, response_true })
            })
            .collect()
    }

    /// Writes `time` + one column per channel (+ the noise-free channels), and its RPC III copy.
    fn write(
        &self,
        path: &Path,
        names: &[Column],
        data: &[Vec<f64>],
        truth: Option<(&[Column], &[Vec<f64>])>,
    ) -> Result<()> {
        let record = record(&self.time, names, data, truth);
        write_record(path, &record)?;
        match self.files.rpc3_copy(path) {
            Some(copy) => write_record(&copy, &record),
            None => Ok(()),
        }
    }

    /// `run,error_percent[,true_error_percent][,<response>_error_percent...]`, run 0 = 100%.
    fn write_convergence(&self, runs: &[RunRecord]) -> Result<()> {
        let percent = |f: &dyn Fn(&RunRecord) -> f64| -> Vec<f64> {
            std::iter::once(100.0).chain(runs.iter().map(|r| 100.0 * f(r))).collect()
        };
        let mut headers = vec!["run".to_owned(), "error_percent".to_owned()];
        let mut columns =
            vec![std::iter::once(0.0).chain(runs.iter().map(|r| r.run as f64)).collect(), percent(&|r| r.error)];
        if self.noisy {
            headers.push("true_error_percent".into());
            columns.push(percent(&|r| r.true_error.unwrap_or(f64::NAN)));
        }
        if self.columns.response.len() > 1 {
            for (c, col) in self.columns.response.iter().enumerate() {
                headers.push(format!("{}_error_percent", col.name));
                columns.push(percent(&|r| r.channel_errors[c]));
            }
        }
        let headers: Vec<&str> = headers.iter().map(String::as_str).collect();
        let columns: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
        write_columns(&self.files.convergence(), &headers, &columns)
    }
}

impl RunObserver for RunRecorder {
    fn started(&mut self, target: &[Vec<f64>]) -> runner_core::Result<()> {
        // A best drive left by an earlier study in this directory is not this study's.
        let stale = self.files.best_drive();
        if stale.exists() {
            fs::remove_file(&stale).map_err(|e| Error::io(&stale, e))?;
        }
        self.write(&self.files.target(), &self.columns.target, target, None)?;
        Ok(self.write_convergence(&[])?)
    }

    fn played(
        &mut self,
        run: usize,
        drive: &[Vec<f64>],
        response: &[Vec<f64>],
        response_true: Option<&[Vec<f64>]>,
    ) -> runner_core::Result<()> {
        self.write(&self.files.drive(run), &self.columns.drive, drive, None)?;
        let truth = response_true.map(|t| (self.columns.response_true.as_slice(), t));
        Ok(self.write(&self.files.response(run), &self.columns.response, response, truth)?)
    }

    fn best_drive(&mut self, _run: usize, drive: &[Vec<f64>]) -> runner_core::Result<()> {
        Ok(self.write(&self.files.best_drive(), &self.columns.drive, drive, None)?)
    }

    fn committed(&mut self, runs: &[RunRecord]) -> runner_core::Result<()> {
        Ok(self.write_convergence(runs)?)
    }
}

/// An iteration whose runs are recorded in `dir`: the engine with a [`RunRecorder`], from x⁽⁰⁾ or,
/// with `resume`, after the runs recorded there. `progress` sees every completed run.
pub fn iterate_recorded(
    system: &mut dyn System,
    target: &[Vec<f64>],
    strategy: &mut dyn Strategy,
    config: &IterationConfig,
    (dir, recording): (&Path, &Recording),
    resume: bool,
    progress: Option<&mut dyn FnMut(&RunRecord)>,
) -> Result<IterationOutcome> {
    let shape = (system.n_inputs(), system.n_outputs());
    let fs = system.sample_rate();
    let mut recorder = RunRecorder::new(dir, recording, shape, strategy.record_len(), fs, config.noise.is_some())?;
    let stored = if resume { Some(recorder.stored_runs(target)?) } else { None };
    let mut executor = Executor::new(system, target, strategy, config)?.with_observer(&mut recorder);
    if let Some(progress) = progress {
        executor = executor.with_progress(progress);
    }
    Ok(match stored {
        Some(stored) => executor.resume(stored),
        None => executor.run(),
    }?)
}

/// The run's record `path` as the resume needs it; a failure says which run and file.
fn stored(path: &Path, columns: &[Column], len: usize, fs: f64, what: &str, run: usize) -> Result<Channels> {
    read_record(path, columns, len, fs).map_err(|e| {
        Error::invalid(format!(
            "resume: the {what} of run {run}, which convergence.csv lists, does not read back: {e} (a system crash \
             before the kernel wrote it back can leave a run's file short; see the records' durability)"
        ))
    })
}

/// A record file: `time` then one column per channel, and the noise-free channels after them.
pub fn record(time: &[f64], columns: &[Column], data: &[Vec<f64>], truth: Option<(&[Column], &[Vec<f64>])>) -> Record {
    let mut record = Record { names: Vec::new(), units: Vec::new(), time: time.to_vec(), data: Vec::new() };
    for (columns, data) in std::iter::once((columns, data)).chain(truth) {
        record.names.extend(columns.iter().map(|c| c.name.clone()));
        record.units.extend(columns.iter().map(|c| c.unit.clone()));
        record.data.extend(data.iter().cloned());
    }
    record
}

/// Writes a record file through [`record_io`] in the format its extension names (RPC III as
/// 32-bit floats, the closest it comes to the values), renamed into place unsynced (see the
/// module comment).
pub fn write_record(path: &Path, record: &Record) -> Result<()> {
    let rpc3 = rpc3::WriteOptions { data_type: rpc3::DataType::FloatingPoint, ..rpc3::WriteOptions::default() };
    let options = WriteOptions { rpc3, ..WriteOptions::default() };
    for (file, bytes) in record_io::encode(path, record, &options)?.files {
        write_renamed(&file, &bytes)?;
    }
    Ok(())
}

/// The channels `columns` of a record file read through [`record_io`], each of `len` samples at
/// `fs` Hz; any failure names the file and says what was expected.
pub fn read_record(path: &Path, columns: &[Column], len: usize, fs: f64) -> Result<Channels> {
    let loaded = record_io::read(path)?;
    let mut record = loaded.record;
    if ((1.0 / loaded.dt) - fs).abs() > 1e-9 * fs {
        return Err(Error::invalid(format!(
            "{}: {} Hz, the iteration runs at {fs} Hz",
            path.display(),
            1.0 / loaded.dt
        )));
    }
    columns
        .iter()
        .map(|col| {
            let i = record.names.iter().position(|n| *n == col.name).ok_or_else(|| {
                Error::invalid(format!(
                    "{}: no column '{}' (columns: {})",
                    path.display(),
                    col.name,
                    record.names.join(", ")
                ))
            })?;
            if record.units[i] != col.unit {
                return Err(Error::invalid(format!(
                    "{}: column '{}' is in {}, the iteration's channel in {}",
                    path.display(),
                    col.name,
                    unit_text(record.units[i].as_deref()),
                    unit_text(col.unit.as_deref())
                )));
            }
            let data = std::mem::take(&mut record.data[i]);
            if data.len() != len {
                return Err(Error::invalid(format!(
                    "{}: column '{}' has {} samples, the target {len}",
                    path.display(),
                    col.name,
                    data.len()
                )));
            }
            Ok(data)
        })
        .collect()
}

fn unit_text(unit: Option<&str>) -> String {
    unit.map_or("no unit".to_owned(), |u| format!("'{u}'"))
}

/// Writes equal-length numeric columns with a header row (the convergence table), renamed into
/// place unsynced (see the module comment).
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
    write_renamed(path, &bytes)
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

/// The column named `name` (with or without a `[unit]`) of a file read by [`read_columns`].
pub fn column(path: &Path, headers: &[String], columns: &mut [Vec<f64>], name: &str) -> Result<Vec<f64>> {
    let i = headers.iter().position(|h| split_header(h).0 == name).ok_or_else(|| Error::Config {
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
        write_columns(&path, &["time", "y [m]"], &[&a, &b]).unwrap();
        let (h, mut c) = read_columns(&path).unwrap();
        assert_eq!(column(&path, &h, &mut c, "y").unwrap(), b, "a unit in the header is not part of the name");
        assert!(!path.with_extension("csv.tmp").exists());
    }

    #[test]
    fn column_names_keep_the_single_channel_layout_and_name_several() {
        let headers = |c: &[Column]| -> Vec<String> { c.iter().map(Column::header).collect() };
        let one = RecordColumns::new(1, 1, None).unwrap();
        assert_eq!(headers(&one.drive), ["drive"]);
        assert_eq!(headers(&one.response), ["response"]);
        assert_eq!(headers(&one.response_true), ["response_true"]);
        assert_eq!(headers(&one.target), ["target"]);
        let two = RecordColumns::new(2, 2, None).unwrap();
        assert_eq!(headers(&two.drive), ["drive_0", "drive_1"]);
        assert_eq!(headers(&two.target), ["response_0", "response_1"]);
        let names = ChannelNames {
            drives: vec![Column::new("front", Some("m"))],
            responses: vec![Column::new("acc", Some("m/s2")), Column::new("travel", None)],
        };
        let named = RecordColumns::new(1, 2, Some(&names)).unwrap();
        assert_eq!(headers(&named.response_true), ["acc_true [m/s2]", "travel_true"]);
        assert_eq!(headers(&named.drive), ["front [m]"]);
        assert!(RecordColumns::new(2, 2, Some(&names)).unwrap_err().to_string().contains("1 drive"));
        let plain = |n: &[&str]| n.iter().map(|n| Column::new(*n, None)).collect::<Vec<_>>();
        let clash = ChannelNames { drives: plain(&["x"]), responses: plain(&["a", "a_true"]) };
        assert!(RecordColumns::new(1, 2, Some(&clash)).unwrap_err().to_string().contains("a_true"));
        let time = ChannelNames { drives: plain(&["time"]), responses: plain(&["a"]) };
        assert!(RecordColumns::new(1, 1, Some(&time)).is_err());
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
