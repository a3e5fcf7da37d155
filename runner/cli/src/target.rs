//! `runner target`: the rig's response to band-limited periodic noise, and the drive beside it.

use std::path::PathBuf;

use clap::Args;

use super::Mode;
use super::args::{OutputFormat, checked_band, parse_band, positive};
use super::progress::spinner;
use runner_core::signal::{Band, rms};
use runner_core::system::RunMode;
use runner_rig::rig::RigUnits;
use runner_rig::simulate::FmuSystem;
use runner_study::csv_io::Record;
use runner_study::error::{Error, Result};
use runner_study::record_io;
use runner_study::rig_records::drive_beside;
use runner_study::study::{make_target, make_target_per_channel};

#[derive(Debug, Args)]
pub struct TargetArgs {
    /// Rig YAML.
    #[arg(long)]
    rig: PathBuf,
    /// Band LO:HI in Hz of the white periodic noise driving the rig.
    #[arg(long, default_value = "0.1:5", value_parser = parse_band)]
    band: Band,
    /// Drive rms ("a standard deviation of unity" in the paper).
    #[arg(long, default_value_t = 1.0)]
    rms: f64,
    /// Seed of the drive noise; on a rig with several channels drive channel c uses seed + c.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Periodic steady state (two lead-in periods) or transient from rest.
    #[arg(long, value_enum, default_value_t = Mode::Periodic)]
    mode: Mode,
    /// Samples [default: the rig's record_length].
    #[arg(long)]
    record_length: Option<usize>,
    /// Target file to write (time + response channels), CSV or RPC III (.rsp, .drv, .rpc, .tim)
    /// by extension; the drive goes beside it as <stem>.drive.csv, or <stem>.drive.drv beside
    /// an RPC III target.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    output: OutputFormat,
}

pub fn run(args: &TargetArgs, quiet: bool) -> Result<()> {
    let mut system = FmuSystem::from_rig_file(&args.rig)?;
    let rig = system.rig().clone();
    let units = RigUnits::new(&rig, system.fmu().description())?;
    let band = checked_band(args.band, &rig)?;
    positive("--rms", args.rms)?;
    let n = args.record_length.unwrap_or(rig.config.record_length);
    if n < 2 {
        return Err(Error::invalid(format!("--record-length must be at least 2 samples, got {n}")));
    }
    let mode = match args.mode {
        Mode::Periodic => RunMode::Periodic { lead_in: 2 },
        Mode::Transient => RunMode::Transient,
    };
    let progress = spinner("running the target drive", quiet);
    let siso = rig.config.drive.len() == 1 && rig.config.response.len() == 1;
    let target = if siso {
        make_target(&mut system, n, band, args.rms, args.seed, mode)
    } else {
        make_target_per_channel(&mut system, n, band, args.rms, args.seed, mode)
    };
    progress.finish_and_clear();
    let target = target?;
    let fs = rig.config.sample_rate;
    let unit_of = |name: &str| units.channel(name).and_then(|c| c.unit.clone());
    let time: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
    let response = Record {
        names: args.output.names(rig.config.response.iter().map(|c| (c.name.as_str(), c.variable.as_str()))),
        units: rig.config.response.iter().map(|c| unit_of(&c.name)).collect(),
        time: time.clone(),
        data: target.response,
    };
    let drive = Record {
        names: args.output.names(rig.config.drive.iter().map(|c| (c.name.as_str(), c.variable.as_str()))),
        units: rig.config.drive.iter().map(|c| unit_of(&c.name)).collect(),
        time,
        data: target.drive,
    };
    let drive_path = drive_beside(&args.out);
    let options = args.output.options();
    let written_response = record_io::write(&args.out, &response, &options)?;
    let written_drive = record_io::write(&drive_path, &drive, &options)?;
    if !quiet {
        let rms_of = |r: &Record| {
            r.names.iter().zip(&r.data).map(|(n, d)| format!("{n} {:.4}", rms(d))).collect::<Vec<_>>().join(", ")
        };
        println!(
            "target: {n} samples at {fs} Hz, {}, drive band {}–{} Hz rms {} seed {} through {}",
            match args.mode {
                Mode::Periodic => "periodic steady state (2 lead-in periods)",
                Mode::Transient => "transient from rest",
            },
            band.lo,
            band.hi,
            args.rms,
            args.seed,
            rig.path.display()
        );
        println!(
            "response rms: {} -> {}{}",
            rms_of(&response),
            args.out.display(),
            args.output.describe(&written_response)
        );
        println!("drive rms: {} -> {}{}", rms_of(&drive), drive_path.display(), args.output.describe(&written_drive));
    }
    Ok(())
}
