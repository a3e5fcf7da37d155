//! `runner convert`: time histories between CSV and RPC III, chosen by file extension.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::csv_io::Record;
use crate::error::{Error, Result};
use crate::rpc3::{self, DataType, WriteOptions};
use crate::time_history::{Channel, TimeHistory};

#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Input: .csv (time + channels, units in brackets) or RPC III (.drv, .rsp, .rpc, .tim).
    /// RPC III keeps the sample interval, not the start time: CSV written from it starts at 0 s.
    input: PathBuf,
    /// Output, format by extension as for the input.
    output: PathBuf,
    /// Write RPC III data as 32-bit floats instead of 16-bit integers with a per-channel scale.
    #[arg(long)]
    float: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Csv,
    Rpc3,
}

fn format_of(path: &Path, role: &str) -> Result<Format> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("csv") => Ok(Format::Csv),
        Some("drv" | "rsp" | "rpc" | "tim") => Ok(Format::Rpc3),
        _ => Err(Error::invalid(format!(
            "{role} {}: cannot tell the format from the extension (use .csv, or .drv, .rsp, .rpc, .tim for RPC III)",
            path.display()
        ))),
    }
}

/// A CSV record as a time history: dt from the first two samples, checked over the record.
fn read_csv(path: &Path) -> Result<TimeHistory> {
    let record = Record::read(path)?;
    let dt = record.time[1] - record.time[0];
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(Error::Config {
            path: path.to_owned(),
            line: Some(3),
            column: None,
            message: format!("time must increase, got a step of {dt} s"),
        });
    }
    record.check_sample_rate(path, 1.0 / dt)?;
    let channels = record
        .names
        .into_iter()
        .zip(record.units)
        .zip(record.data)
        .map(|((name, unit), data)| Channel::new(name, unit.unwrap_or_default(), data))
        .collect();
    TimeHistory::new(dt, channels)
}

fn write_csv(path: &Path, history: &TimeHistory) -> Result<()> {
    Record {
        names: history.channels.iter().map(|c| c.name.clone()).collect(),
        units: history.channels.iter().map(|c| Some(c.unit.clone()).filter(|u| !u.is_empty())).collect(),
        time: (0..history.len()).map(|i| i as f64 * history.dt).collect(),
        data: history.channels.iter().map(|c| c.data.clone()).collect(),
    }
    .write(path)
}

pub fn run(args: &ConvertArgs, quiet: bool) -> Result<()> {
    let (from, to) = (format_of(&args.input, "input")?, format_of(&args.output, "output")?);
    if args.float && to != Format::Rpc3 {
        return Err(Error::invalid("--float applies to RPC III output only"));
    }
    let history = match from {
        Format::Csv => read_csv(&args.input)?,
        Format::Rpc3 => rpc3::read(&args.input)?,
    };
    let summary = format!(
        "{} -> {}: {} channels, {} samples at {} Hz",
        args.input.display(),
        args.output.display(),
        history.channels.len(),
        history.len(),
        1.0 / history.dt
    );
    match to {
        Format::Csv => {
            write_csv(&args.output, &history)?;
            if !quiet {
                println!("{summary}");
            }
        }
        Format::Rpc3 => {
            let data_type = if args.float { DataType::FloatingPoint } else { DataType::ShortInteger };
            let report = rpc3::write(&args.output, &history, &WriteOptions { data_type, ..WriteOptions::default() })?;
            if !quiet {
                println!(
                    "{summary}, {} ({} frames, {} groups, {} points padded)",
                    data_type.header_name(),
                    report.frames,
                    report.groups,
                    report.padded_points
                );
                println!("quantisation (stored − given):");
                println!(
                    "{:<16} {:>12} {:>12} {:>12} {:>12} {:>10}",
                    "channel", "scale", "peak", "max error", "rms error", "max/peak"
                );
                for c in &report.channels {
                    let relative = if c.peak > 0.0 { c.max_abs_error / c.peak } else { 0.0 };
                    println!(
                        "{:<16} {:>12.4e} {:>12.4e} {:>12.3e} {:>12.3e} {:>10.2e}",
                        c.name, c.scale, c.peak, c.max_abs_error, c.rms_error, relative
                    );
                }
            }
        }
    }
    Ok(())
}
