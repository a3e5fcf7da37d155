//! `runner target`: the rig's response to band-limited periodic noise, and the drive beside it.

use std::path::PathBuf;

use clap::Args;

use super::Mode;
use super::args::{beside, checked_band, parse_band, positive};
use super::progress::spinner;
use crate::csv_io::Record;
use crate::error::{Error, Result};
use crate::signal::{Band, rms};
use crate::simulate::FmuSystem;
use crate::study::{make_target, make_target_per_channel};
use crate::system::RunMode;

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
    /// Target CSV to write (time + response channels); the drive goes beside it as
    /// <stem>.drive.csv.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: &TargetArgs, quiet: bool) -> Result<()> {
    let mut system = FmuSystem::from_rig_file(&args.rig)?;
    let rig = system.rig().clone();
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
    let time: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
    let response = Record {
        names: rig.config.response.iter().map(|c| c.name.clone()).collect(),
        units: rig.config.response.iter().map(|c| c.unit.clone()).collect(),
        time: time.clone(),
        data: target.response,
    };
    let drive = Record {
        names: rig.config.drive.iter().map(|c| c.name.clone()).collect(),
        units: rig.config.drive.iter().map(|c| c.unit.clone()).collect(),
        time,
        data: target.drive,
    };
    let drive_path = beside(&args.out, ".drive.csv");
    response.write(&args.out)?;
    drive.write(&drive_path)?;
    if !quiet {
        let rms_of = |r: &Record| {
            r.names.iter().zip(&r.data).map(|(n, d)| format!("{n} {:.4}", rms(d))).collect::<Vec<_>>().join(", ")
        };
        println!(
            "target: {n} samples at {fs} Hz, {:?}, drive band {}–{} Hz rms {} seed {} through {}",
            args.mode,
            band.lo,
            band.hi,
            args.rms,
            args.seed,
            rig.path.display()
        );
        println!("response rms: {} -> {}", rms_of(&response), args.out.display());
        println!("drive rms: {} -> {}", rms_of(&drive), drive_path.display());
    }
    Ok(())
}
