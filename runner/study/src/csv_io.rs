//! Drive and response records as CSV: one header row, `time` then one column per channel.
//!
//! A header cell may carry a unit in brackets, `drive [m]`; the channel name is the part before
//! it. Rows are samples; time must advance by 1/fs.

use std::path::Path;

use crate::error::{Error, Result};
use runner_rig::rig::nearest;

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

/// A CSV file as read: the record, and what the time column's text said about its precision.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvFile {
    pub record: Record,
    /// Half a unit in the last printed digit of each time cell, in seconds.
    pub resolution: Vec<f64>,
    /// The file line of each row (1 is the header).
    pub lines: Vec<u64>,
    /// The side note the units came from (fmpy-style CSV, see [`Record::write_fmpy`]).
    pub side_note: Option<std::path::PathBuf>,
}

/// `<file>.units`: where fmpy-style CSV keeps its units.
pub fn side_note_path(path: &Path) -> std::path::PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".units");
    path.with_file_name(name)
}

/// Half a unit in the last digit of a printed number: `0.0156` → 5e-5, `1.5e-3` → 5e-5,
/// `1000` → 0.5. Also at least the double's own rounding of the value.
pub fn printed_resolution(text: &str, value: f64) -> f64 {
    let t = text.trim().trim_start_matches(['+', '-']);
    let (mantissa, exponent) = match t.find(['e', 'E']) {
        Some(i) => (&t[..i], t[i + 1..].parse::<i32>().unwrap_or(0)),
        None => (t, 0),
    };
    let decimals = mantissa.find('.').map_or(0, |i| mantissa.len() - i - 1) as i32;
    (0.5 * 10f64.powi(exponent - decimals)).max(value.abs() * f64::EPSILON)
}

/// Reads a CSV record: `time` (any case, optionally with a time unit, `time [ms]`) then one
/// column per channel, `name [unit]`; `#` lines are comments. Without units in the header, a
/// side note `<file>.units` (fmpy-style CSV) gives them.
pub fn read_csv(path: &Path) -> Result<CsvFile> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if bytes.is_empty() {
        return Err(config_error(path, None, "the file is empty".into()));
    }
    if let Err(e) = std::str::from_utf8(&bytes) {
        let rpc = bytes.starts_with(b"FORMAT");
        return Err(config_error(
            path,
            None,
            format!(
                "not a CSV text file (invalid UTF-8 at byte {}){}",
                e.valid_up_to(),
                if rpc {
                    "; it looks like an RPC III file: give it the extension .drv, .rsp, .rpc or .tim"
                } else {
                    "; drive files are CSV (.csv) or RPC III (.drv, .rsp, .rpc, .tim), chosen by extension"
                }
            ),
        ));
    }
    let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).comment(Some(b'#')).from_reader(bytes.as_slice());
    let header = reader.headers().map_err(|e| csv_error(path, e))?.clone();
    let mut cells: Vec<(String, Option<String>)> = header.iter().map(split_header).collect();
    if !cells.first().is_some_and(|c| c.0.eq_ignore_ascii_case("time")) {
        return Err(config_error(
            path,
            Some(1),
            format!("the first column must be 'time', found '{}'", header.get(0).unwrap_or("")),
        ));
    }
    if cells.len() < 2 {
        return Err(config_error(path, Some(1), "no channel columns after 'time'".into()));
    }
    let mut side_note = None;
    if cells.iter().all(|c| c.1.is_none()) {
        let note = side_note_path(path);
        if note.is_file() {
            let text = std::fs::read_to_string(&note).map_err(|e| Error::io(&note, e))?;
            for line in text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#')) {
                if let Some((name, unit)) = line.split_once('=') {
                    let (name, unit) = (name.trim(), unit.trim());
                    if let Some(cell) = cells.iter_mut().find(|c| c.0 == name) {
                        cell.1 = Some(unit.to_owned()).filter(|u| !u.is_empty());
                    }
                }
            }
            side_note = Some(note);
        }
    }
    let time_scale = time_unit_scale(path, cells[0].1.as_deref())?;
    let channels = &cells[1..];
    let mut time = Vec::new();
    let mut resolution = Vec::new();
    let mut lines = Vec::new();
    let mut data = vec![Vec::new(); channels.len()];
    for row in reader.records() {
        let row = row.map_err(|e| csv_error(path, e))?;
        let line = row.position().map(|p| p.line());
        let mut values = row.iter().enumerate().map(|(i, cell)| {
            cell.parse::<f64>().ok().filter(|v| v.is_finite()).map(|v| (cell, v)).ok_or_else(|| {
                config_error(path, line, format!("column '{}': '{cell}' is not a finite number", cells[i].0))
            })
        });
        let (text, t) = values.next().expect("csv rows have the header's length")?;
        time.push(t * time_scale);
        resolution.push(printed_resolution(text, t) * time_scale);
        lines.push(line.unwrap_or(time.len() as u64 + 1));
        for (c, v) in values.enumerate() {
            data[c].push(v?.1);
        }
    }
    if time.len() < 2 {
        return Err(config_error(path, None, format!("a record needs at least 2 samples, found {}", time.len())));
    }
    let record = Record {
        names: channels.iter().map(|c| c.0.clone()).collect(),
        units: channels.iter().map(|c| c.1.clone()).collect(),
        time,
        data,
    };
    Ok(CsvFile { record, resolution, lines, side_note })
}

/// Seconds per unit of the time column: 1 for `s` or no unit, 1e-3 for `ms`, ...
fn time_unit_scale(path: &Path, unit: Option<&str>) -> Result<f64> {
    let Some(unit) = unit.filter(|u| *u != "s") else { return Ok(1.0) };
    let units = runner_rig::units::Units::table();
    let second = units.parse("s").expect("s is a unit");
    match units.parse(unit) {
        Ok(u) if u.compatible(&second) && u.offset == 0.0 => Ok(u.factor),
        Ok(u) => Err(config_error(
            path,
            Some(1),
            format!("column 'time': unit '{unit}' ({}) is not a unit of time", u.dimension()),
        )),
        Err(e) => Err(config_error(path, Some(1), format!("column 'time': {e}"))),
    }
}

/// `x` to 9 significant digits, trailing zeros dropped: `0.00333333335`, `300`.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (8 - x.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{x:.decimals$}");
    if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_owned() } else { text }
}

/// The sample interval of a time column that is uniform to the precision it was printed
/// with: each time may differ from the least-squares line `t0 + i·dt` by its printed
/// resolution plus the column's typical one, or by 1% of a sample, whichever is larger. With `fs`, the column's rate must be
/// the rig's to 1e-6 relative, beyond what the printed times can resolve; the result is then
/// 1/fs. Without it, the simplest rate (fewest significant digits) the times allow is chosen.
/// Errors name the file and the line.
pub fn check_time_column(path: &Path, time: &[f64], resolution: &[f64], lines: &[u64], fs: Option<f64>) -> Result<f64> {
    let n = time.len();
    let line = |i: usize| Some(lines.get(i).copied().unwrap_or(i as u64 + 2));
    for i in 1..n {
        if !(time[i] > time[i - 1]) {
            return Err(config_error(
                path,
                line(i),
                format!(
                    "time {} does not advance (the row before has {}): the time column must increase",
                    time[i],
                    time[i - 1]
                ),
            ));
        }
    }
    // least-squares line through (i, t_i): an irregular row shows as the largest residual
    let nf = n as f64;
    let mean_i = (nf - 1.0) / 2.0;
    let mean_t = time.iter().sum::<f64>() / nf;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, t) in time.iter().enumerate() {
        let di = i as f64 - mean_i;
        sxy += di * (t - mean_t);
        sxx += di * di;
    }
    let dt = sxy / sxx;
    let t0 = mean_t - dt * mean_i;
    // A printer that drops trailing zeros (shortest round-trip forms, %g) makes a time such as
    // "1" look coarse although it is exact: the typical (median) resolution of the column stands
    // for every row's reference, and no row's own resolution counts for more than a quarter sample.
    let mut sorted: Vec<f64> = resolution.iter().map(|r| r.min(0.25 * dt)).collect();
    sorted.sort_by(f64::total_cmp);
    let typical = sorted[n / 2];
    let mut worst = typical;
    let mut irregular: Option<(usize, f64, f64, f64)> = None;
    for i in 0..n {
        let want = t0 + i as f64 * dt;
        let printed = resolution[i].min(0.25 * dt) + typical;
        let allowed = printed.max(0.01 * dt) + 4.0 * f64::EPSILON * want.abs().max(time[i].abs());
        let off = (time[i] - want).abs();
        if off > allowed && irregular.is_none_or(|(_, o, a, _)| off / allowed > o / a) {
            irregular = Some((i, off, allowed, printed));
        }
        worst = worst.max(off);
    }
    if let Some((i, off, _, printed)) = irregular {
        return Err(config_error(
            path,
            line(i),
            format!(
                "time {} is {:.3}% of a sample off the uniform spacing of {} s (row {i} of {n}): the time column is \
                 irregular beyond its printed precision (± {:.1e} s) and 1% of a sample",
                time[i],
                100.0 * off / dt,
                short(dt),
                printed
            ),
        ));
    }
    // what the first and last times can resolve of the sample interval
    let uncertainty = 3.0 * worst / (n - 1) as f64 + 4.0 * f64::EPSILON * dt;
    match fs {
        Some(fs) => {
            let h = 1.0 / fs;
            if (dt - h).abs() > 1e-6 * h + uncertainty {
                return Err(config_error(
                    path,
                    None,
                    format!(
                        "the time column advances by {} s a sample ({} Hz), not at the rig's sample rate {fs} Hz (every {h} s)",
                        short(dt),
                        short(1.0 / dt)
                    ),
                ));
            }
            Ok(h)
        }
        None => {
            let rate = 1.0 / dt;
            for digits in 1..=15 {
                let scale = 10f64.powi(digits - 1 - rate.abs().log10().floor() as i32);
                let round = (rate * scale).round() / scale;
                if round > 0.0 && (1.0 / round - dt).abs() <= uncertainty {
                    return Ok(1.0 / round);
                }
            }
            Ok(dt)
        }
    }
}

impl Record {
    pub fn read(path: &Path) -> Result<Record> {
        read_csv(path).map(|f| f.record)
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
        crate::fs_util::write_atomic(path, &self.to_csv(path)?)
    }

    /// The CSV text: `time [s]` and `name [unit]` headers, numbers in the
    /// shortest text that reads back to the same bits (`float_text`), so a record reloads bit-exactly. `path` names errors.
    pub fn to_csv(&self, path: &Path) -> Result<Vec<u8>> {
        let mut writer = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["time [s]".to_owned()];
        header.extend(self.names.iter().zip(&self.units).map(|(n, u)| match u {
            Some(u) => format!("{n} [{u}]"),
            None => n.clone(),
        }));
        writer.write_record(&header).map_err(|e| csv_error(path, e))?;
        let mut text = writer.into_inner().map_err(|e| Error::io(path, e.into_error()))?;
        // numbers never need quoting: the rows are written directly
        self.push_rows(&mut text);
        Ok(text)
    }

    /// Writes the record as fmpy reads CSV (`fmpy.util.read_csv`, and so `simulate_fmu`'s input):
    /// a header of plain names, `time` then the channels, no comments, and the units in a side
    /// note `<file>.units` (`name = unit` lines) that [`Record::read`] takes them from. Returns
    /// the side note's path.
    pub fn write_fmpy(&self, path: &Path) -> Result<std::path::PathBuf> {
        let (text, note_path, note) = self.to_fmpy(path);
        crate::fs_util::write_atomic(path, &text)?;
        crate::fs_util::write_atomic(&note_path, &note)?;
        Ok(note_path)
    }

    /// The fmpy-style text of [`Record::write_fmpy`], the side note's path and its text.
    pub fn to_fmpy(&self, path: &Path) -> (Vec<u8>, std::path::PathBuf, Vec<u8>) {
        let mut text = String::from("time");
        for name in &self.names {
            text.push(',');
            text.push_str(name);
        }
        text.push('\n');
        let mut text = text.into_bytes();
        self.push_rows(&mut text);
        let file = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let mut note = format!(
            "# Units of the columns of {file} (fmpy-style CSV: plain header names), one 'column = unit' a line.\ntime = s\n"
        );
        for (name, unit) in self.names.iter().zip(&self.units) {
            note.push_str(&format!("{name} = {}\n", unit.as_deref().unwrap_or("")));
        }
        (text, side_note_path(path), note.into_bytes())
    }

    /// One line a sample: time, then the channels, comma-separated, each number in its shortest text.
    fn push_rows(&self, text: &mut Vec<u8>) {
        let columns = 1 + self.data.len();
        text.reserve(self.time.len() * columns * 24);
        for (i, &t) in self.time.iter().enumerate() {
            crate::float_text::push_shortest(text, t);
            for c in &self.data {
                text.push(b',');
                crate::float_text::push_shortest(text, c[i]);
            }
            text.push(b'\n');
        }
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

    fn times(n: usize, fs: f64, t0: f64, print: impl Fn(f64) -> String) -> (Vec<f64>, Vec<f64>, Vec<u64>) {
        let text: Vec<String> = (0..n).map(|i| print(t0 + i as f64 / fs)).collect();
        let time: Vec<f64> = text.iter().map(|t| t.parse().unwrap()).collect();
        let res = text.iter().zip(&time).map(|(s, t)| printed_resolution(s, *t)).collect();
        (time, res, (0..n as u64).map(|i| i + 2).collect())
    }

    #[test]
    fn time_columns_as_people_print_them() {
        let p = Path::new("t.csv");
        let check = |(t, r, l): (Vec<f64>, Vec<f64>, Vec<u64>), fs: Option<f64>| check_time_column(p, &t, &r, &l, fs);
        assert_eq!(printed_resolution("0.0156", 0.0156), 5e-5);
        assert_eq!(printed_resolution("1.5e-3", 1.5e-3), 0.5e-4);
        // %.6f at 300 Hz, %.4f at 64 Hz, %.9g past 1000 s, shortest forms at 64 Hz
        assert_eq!(check(times(3000, 300.0, 0.0, |t| format!("{t:.6}")), Some(300.0)).unwrap(), 1.0 / 300.0);
        assert_eq!(check(times(2048, 64.0, 0.0, |t| format!("{t:.4}")), Some(64.0)).unwrap(), 1.0 / 64.0);
        let g9 = |t: f64| format!("{:.*}", 8usize.saturating_sub(t.log10().floor() as usize), t);
        assert_eq!(check(times(3000, 300.0, 1000.0, g9), Some(300.0)).unwrap(), 1.0 / 300.0);
        assert_eq!(check(times(100, 64.0, 0.0, |t| format!("{t}")), Some(64.0)).unwrap(), 1.0 / 64.0);
        // without a rig, the simplest rate the printed times allow
        assert_eq!(check(times(2048, 64.0, 0.0, |t| format!("{t:.4}")), None).unwrap(), 1.0 / 64.0);
        assert_eq!(check(times(3000, 300.0, 0.0, |t| format!("{t:.6}")), None).unwrap(), 1.0 / 300.0);
        // a rate 1e-5 off the rig's is refused
        let err = check(times(2048, 64.0 * (1.0 + 1e-5), 0.0, |t| format!("{t}")), Some(64.0)).unwrap_err().to_string();
        assert!(err.contains("not at the rig's sample rate 64 Hz"), "{err}");
        // one row 3% of a sample off: refused, naming its line
        let (mut t, r, l) = times(500, 64.0, 0.0, |t| format!("{t:.6}"));
        t[200] += 0.03 / 64.0;
        let err = check_time_column(p, &t, &r, &l, Some(64.0)).unwrap_err().to_string();
        assert!(err.starts_with("t.csv:202: time 3.125") && err.contains("irregular"), "{err}");
        // non-increasing
        let (mut t, r, l) = times(10, 64.0, 0.0, |t| format!("{t}"));
        t[5] = t[4];
        assert!(check_time_column(p, &t, &r, &l, None).unwrap_err().to_string().contains("t.csv:7: time"));
    }

    #[test]
    fn fmpy_style_writes_plain_names_and_a_side_note() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        let rec = Record {
            names: vec!["y".into(), "v".into()],
            units: vec![Some("m".into()), Some("m/s".into())],
            time: vec![0.0, 0.25, 0.5],
            data: vec![vec![1.0, 2.0, 3.0], vec![-1.0, 0.1, 1e-17]],
        };
        let note = rec.write_fmpy(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("time,y,v\n0.0,1.0,-1.0\n"), "{text}");
        assert_eq!(note, dir.path().join("r.csv.units"));
        let back = read_csv(&path).unwrap();
        assert_eq!(back.record, rec);
        assert_eq!(back.side_note, Some(note));
    }

    #[test]
    fn binary_files_get_a_hint() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.csv");
        std::fs::write(&path, b"FORMAT\0\0\0BINARY\xff\xfe").unwrap();
        let err = Record::read(&path).unwrap_err().to_string();
        assert!(err.contains("not a CSV text file") && err.contains("extension .drv, .rsp, .rpc or .tim"), "{err}");
    }
}
