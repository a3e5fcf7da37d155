//! `runner convert`: time histories between CSV and RPC III, chosen by file extension, through
//! the one reader and writer of every command (`record_io`).

use std::path::PathBuf;

use clap::Args;

use super::args::{CsvStyleArg, OutputFormat};
use runner_study::error::{Error, Result};
use runner_study::record_io::{self, Format};
use runner_study::rig_records::print_notes;

#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Input: .csv (time + channels, units in brackets or in a `<file>.units` side note) or
    /// RPC III (.drv, .rsp, .rpc, .tim). RPC III keeps the sample interval, not the start time:
    /// RPC III written from CSV, and CSV written from it, start at 0 s.
    input: PathBuf,
    /// Output, format by extension as for the input (any other extension is CSV).
    output: PathBuf,
    #[command(flatten)]
    format: OutputFormat,
}

pub fn run(args: &ConvertArgs, quiet: bool) -> Result<()> {
    let to = Format::of_file(&args.output, "output")?;
    Format::of_file(&args.input, "input")?;
    if args.format.float && to != Format::Rpc3 {
        return Err(Error::invalid("--float applies to RPC III output only"));
    }
    if args.format.csv_style != CsvStyleArg::Units && to != Format::Csv {
        return Err(Error::invalid("--csv-style applies to CSV output only"));
    }
    let mut loaded = record_io::read(&args.input)?;
    if to == Format::Rpc3 || loaded.format == Format::Rpc3 {
        // RPC III has no start time
        let dt = loaded.dt;
        loaded.record.time = (0..loaded.record.time.len()).map(|i| i as f64 * dt).collect();
    }
    if !quiet {
        print_notes(&loaded.notes);
    }
    let record = &loaded.record;
    let written = record_io::write(&args.output, record, &args.format.options())?;
    if quiet {
        return Ok(());
    }
    let summary = format!(
        "{} -> {}: {} channels, {} samples at {} Hz",
        args.input.display(),
        args.output.display(),
        record.names.len(),
        record.time.len(),
        1.0 / loaded.dt
    );
    match written.rpc3 {
        None => println!("{summary}{}", args.format.describe(&written)),
        Some(report) => {
            let data_type = args.format.options().rpc3.data_type;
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
    Ok(())
}
