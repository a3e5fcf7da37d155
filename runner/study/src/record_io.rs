//! One reader and one writer of time histories for every command: CSV or RPC III, chosen by
//! the file's extension (`.csv`; `.drv`, `.rsp`, `.rpc`, `.tim` for RPC III; any case; other
//! extensions are refused), with the time checked and the units converted to the rig's channels.
//!
//! - [`read`]: any file, no rig: a CSV time column must be uniform to the precision it was
//!   printed with (see [`crate::csv_io::check_time_column`]); RPC III has its DELTA_T.
//! - [`read_for_rig`]: also the rig's sample rate (to 1e-6 relative), and every column that
//!   names a rig channel (or, as fmpy's files do, the channel's FMU variable) is converted into
//!   the channel's unit: `drive [mm]` on a channel in m is divided by 1000; a column without a
//!   unit takes the channel's; an incompatible unit is an error naming file, column and both
//!   units. What was done is returned as notes for the command's summary.
//! - [`write`]: CSV (`time [s]` and `name [unit]` headers, or fmpy-style plain headers with
//!   the units in a side note) or RPC III (16-bit integers by default, or 32-bit floats).

use std::path::{Path, PathBuf};

use crate::csv_io::{Record, check_time_column, read_csv};
use crate::error::{Error, Result};
use crate::fs_util::write_atomic;
use crate::rpc3;
use crate::time_history::{Channel, TimeHistory};
use runner_rig::rig::{Rig, RigUnits, described};
use runner_rig::units::Conversion;

/// A file format, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Csv,
    Rpc3,
}

impl Format {
    /// RPC III for `.drv`, `.rsp`, `.rpc`, `.tim`, CSV for `.csv` (any case); `None` otherwise.
    pub fn of(path: &Path) -> Option<Format> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("drv" | "rsp" | "rpc" | "tim") => Some(Format::Rpc3),
            Some("csv") => Some(Format::Csv),
            _ => None,
        }
    }

    /// [`Format::of`], or an error naming the file and the extensions.
    pub fn of_file(path: &Path, role: &str) -> Result<Format> {
        Format::of(path).ok_or_else(|| {
            Error::invalid(format!(
                "{role} {}: cannot tell the format from the extension (use .csv, or .drv, .rsp, .rpc, .tim for RPC III)",
                path.display()
            ))
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Format::Csv => "CSV",
            Format::Rpc3 => "RPC III",
        }
    }
}

/// A time history as read.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    /// Channel-major; `time` is `t0 + i·dt` (the first time as written, then uniform).
    pub record: Record,
    /// Sample interval in seconds (the rig's, for [`read_for_rig`]).
    pub dt: f64,
    pub format: Format,
    /// What the reader did that the user should know: units taken or converted, columns renamed.
    pub notes: Vec<String>,
}

fn missing(path: &Path, what: &str) -> Result<()> {
    if path.exists() { Ok(()) } else { Err(Error::invalid(format!("{what} file {} does not exist", path.display()))) }
}

/// Reads a CSV or RPC III time history (by extension) on its own time base.
pub fn read(path: &Path) -> Result<Loaded> {
    missing(path, "time-history")?;
    read_at(path, "input", None)
}

fn read_at(path: &Path, role: &str, fs: Option<f64>) -> Result<Loaded> {
    match Format::of_file(path, role)? {
        Format::Csv => {
            let file = read_csv(path)?;
            let mut record = file.record;
            let dt = check_time_column(path, &record.time, &file.resolution, &file.lines, fs)?;
            let t0 = record.time[0];
            record.time = (0..record.time.len()).map(|i| t0 + i as f64 * dt).collect();
            let mut notes = Vec::new();
            if let Some(note) = file.side_note {
                notes.push(format!("{}: units from the side note {}", path.display(), note.display()));
            }
            Ok(Loaded { record, dt, format: Format::Csv, notes })
        }
        Format::Rpc3 => {
            let history = rpc3::read(path)?;
            if let Some(fs) = fs {
                let rate = 1.0 / history.dt;
                if (rate - fs).abs() > 1e-6 * fs {
                    return Err(Error::FileFormat {
                        path: path.to_owned(),
                        message: format!(
                            "DELTA_T = {} s ({rate} Hz) does not match the rig's sample rate {fs} Hz (every {} s)",
                            history.dt,
                            1.0 / fs
                        ),
                    });
                }
            }
            let dt = fs.map_or(history.dt, |fs| 1.0 / fs);
            let n = history.len();
            let record = Record {
                names: history.channels.iter().map(|c| c.name.clone()).collect(),
                units: history
                    .channels
                    .iter()
                    .map(|c| Some(c.unit.trim().to_owned()).filter(|u| !u.is_empty()))
                    .collect(),
                time: (0..n).map(|i| i as f64 * dt).collect(),
                data: history.channels.into_iter().map(|c| c.data).collect(),
            };
            Ok(Loaded { record, dt, format: Format::Rpc3, notes: Vec::new() })
        }
    }
}

/// Reads `path` for `rig`: at the rig's sample rate, with every channel column in the
/// channel's unit (see the module comment). `what` names the file in errors ("drive",
/// "target"). Columns that name no channel are returned as they are.
pub fn read_for_rig(path: &Path, what: &str, rig: &Rig, units: &RigUnits) -> Result<Loaded> {
    missing(path, what)?;
    let mut loaded = read_at(path, &format!("{what} file"), Some(rig.config.sample_rate))?;
    let file = path.display().to_string();
    let format = loaded.format;
    let column_name = |i: usize, name: &str| match format {
        Format::Csv => format!("column '{name}'"),
        Format::Rpc3 => format!("channel {} '{name}' (UNITS.CHAN_{})", i + 1, i + 1),
    };
    let line = match format {
        Format::Csv => Some(1),
        Format::Rpc3 => None,
    };
    let fail = |message: String| Error::Config { path: path.to_owned(), line, column: None, message };
    let record = &mut loaded.record;
    let names = record.names.clone();
    for (i, name) in names.iter().enumerate() {
        // fmpy names columns by FMU variable: map one to its channel when that is unambiguous
        let channel = match units.channel(name) {
            Some(c) => c,
            None => match units.by_variable(name).filter(|c| !names.contains(&c.channel)) {
                Some(c) => {
                    loaded.notes.push(format!(
                        "{file}: {} is the FMU variable of {} channel '{}'; read as that channel",
                        column_name(i, name),
                        c.role.name(),
                        c.channel
                    ));
                    record.names[i] = c.channel.clone();
                    c
                }
                None => continue,
            },
        };
        let role = channel.role.name();
        let column = column_name(i, name);
        match (record.units[i].clone(), channel.unit.clone()) {
            (None, None) => {}
            (None, Some(unit)) => {
                loaded.notes.push(format!("{file}: {column} has no unit; taken as the {role} channel's unit '{unit}'"));
                record.units[i] = Some(unit);
            }
            (Some(given), None) => loaded.notes.push(format!(
                "{file}: {column} is in '{given}' and {role} channel '{}' has no unit (neither the rig file nor \
                 the FMU declares one); values used as written",
                channel.channel
            )),
            (Some(given), Some(unit)) if given == unit => {}
            (Some(given), Some(unit)) => {
                let table = units.units();
                let from = table.parse(&given).map_err(|e| {
                    fail(format!(
                        "{column}: unit '{given}' cannot be converted to the unit '{unit}' of {role} channel '{}': {e}",
                        channel.channel
                    ))
                })?;
                let Some(to) = channel.resolved else {
                    return Err(fail(format!(
                        "{column}: unit '{given}' differs from the unit '{unit}' of {role} channel '{}', which is \
                         not a unit the runner knows, so it cannot convert",
                        channel.channel
                    )));
                };
                let Some(conversion) = Conversion::between(&from, &to) else {
                    return Err(fail(format!(
                        "{column}: unit {} is incompatible with the unit {} of {role} channel '{}'",
                        described(&table, &given),
                        described(&table, &unit),
                        channel.channel
                    )));
                };
                if !conversion.is_identity() {
                    for x in &mut record.data[i] {
                        *x = conversion.apply(*x);
                    }
                    loaded.notes.push(format!(
                        "{file}: {column} converted from {given} to {unit} ({}), the {role} channel's unit",
                        conversion.describe()
                    ));
                }
                record.units[i] = Some(unit);
            }
        }
    }
    Ok(loaded)
}

/// How CSV is written.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CsvStyle {
    /// `time [s],drive [m]`: units in the header, which the runner reads back.
    #[default]
    Units,
    /// `time,drive` as fmpy's `read_csv` (and `simulate_fmu`'s input) wants it; the units go in
    /// a side note `<file>.units`, from which the runner reads them back.
    Fmpy,
}

/// How to write a time history.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WriteOptions {
    pub csv: CsvStyle,
    pub rpc3: rpc3::WriteOptions,
}

/// What [`write`] wrote besides the file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Written {
    pub format: Option<Format>,
    /// RPC III: the storage (quantisation) error of each channel.
    pub rpc3: Option<rpc3::WriteReport>,
    /// fmpy-style CSV: the side note with the units.
    pub side_note: Option<PathBuf>,
}

/// Writes `record` to `path` in the format its extension names, atomically (each file synced
/// and renamed into place). RPC III keeps the sample interval, not the start time; the interval
/// is the record's (its times must be uniform).
pub fn write(path: &Path, record: &Record, options: &WriteOptions) -> Result<Written> {
    let encoded = encode(path, record, options)?;
    for (file, bytes) in &encoded.files {
        write_atomic(file, bytes)?;
    }
    Ok(encoded.written)
}

/// What [`write`] would put on disk: every file (the record, and an fmpy-style CSV's side note)
/// with its bytes, for callers that decide themselves when to sync (the run records).
pub struct Encoded {
    pub files: Vec<(PathBuf, Vec<u8>)>,
    pub written: Written,
}

/// Encodes `record` for `path` as [`write`] would, writing nothing.
pub fn encode(path: &Path, record: &Record, options: &WriteOptions) -> Result<Encoded> {
    let csv = Written { format: Some(Format::Csv), ..Written::default() };
    match Format::of_file(path, "output")? {
        Format::Csv => match options.csv {
            CsvStyle::Units => Ok(Encoded { files: vec![(path.to_owned(), record.to_csv(path)?)], written: csv }),
            CsvStyle::Fmpy => {
                let (text, note_path, note) = record.to_fmpy(path);
                Ok(Encoded {
                    files: vec![(path.to_owned(), text), (note_path.clone(), note)],
                    written: Written { side_note: Some(note_path), ..csv },
                })
            }
        },
        Format::Rpc3 => {
            let dt = sample_interval(path, &record.time)?;
            let channels = record
                .names
                .iter()
                .zip(&record.units)
                .zip(&record.data)
                .map(|((n, u), d)| Channel::new(n.clone(), u.clone().unwrap_or_default(), d.clone()))
                .collect();
            let history = TimeHistory::new(dt, channels)?;
            let (bytes, report) = rpc3::encode(path, &history, &options.rpc3)?;
            Ok(Encoded {
                files: vec![(path.to_owned(), bytes)],
                written: Written { format: Some(Format::Rpc3), rpc3: Some(report), ..Written::default() },
            })
        }
    }
}

/// The uniform interval of computed times (to their rounding), the simplest rate they allow.
fn sample_interval(path: &Path, time: &[f64]) -> Result<f64> {
    if time.len() < 2 {
        return Err(Error::invalid(format!("writing {}: a record needs at least 2 samples", path.display())));
    }
    let resolution: Vec<f64> = time.iter().map(|t| t.abs().max(1e-300) * 4.0 * f64::EPSILON).collect();
    let lines: Vec<u64> = (0..time.len() as u64).map(|i| i + 2).collect();
    check_time_column(path, time, &resolution, &lines, None)
}

/// A record of the rig's channels in their units, on the rig's time base.
pub fn channel_record(names: &[&str], units: &RigUnits, fs: f64, data: Vec<Vec<f64>>) -> Record {
    let n = data.first().map_or(0, Vec::len);
    Record {
        names: names.iter().map(|n| (*n).to_owned()).collect(),
        units: names.iter().map(|n| units.channel(n).and_then(|c| c.unit.clone())).collect(),
        time: (0..n).map(|i| i as f64 / fs).collect(),
        data,
    }
}
