//! `runner simulate`: a drive file through a rig, responses to a file (CSV or RPC III by
//! extension, both ways).

use std::path::Path;

use super::Mode;
use super::args::OutputFormat;
use runner_core::system::{RunMode, System};
use runner_rig::rig::RigUnits;
use runner_rig::simulate::FmuSystem;
use runner_study::csv_io::Record;
use runner_study::error::Result;
use runner_study::record_io;
use runner_study::rig_records::print_notes;

pub fn run(
    rig_path: &Path,
    drive_path: &Path,
    out_path: &Path,
    mode: Mode,
    lead_in: usize,
    output: &OutputFormat,
    quiet: bool,
) -> Result<()> {
    let mut system = FmuSystem::from_rig_file(rig_path)?;
    let rig = system.rig().clone();
    let units = RigUnits::new(&rig, system.fmu().description())?;
    let loaded = record_io::read_for_rig(drive_path, "drive", &rig, &units)?;
    if !quiet {
        print_notes(&loaded.notes);
    }
    let record = loaded.record;
    let drive = record.columns(drive_path, &rig.drive_names())?;
    let mode = match mode {
        Mode::Transient => RunMode::Transient,
        Mode::Periodic => RunMode::Periodic { lead_in },
    };
    let response = system.run(&drive, mode)?;
    let out = Record {
        names: output.names(rig.config.response.iter().map(|c| (c.name.as_str(), c.variable.as_str()))),
        units: rig.config.response.iter().map(|c| units.channel(&c.name).and_then(|u| u.unit.clone())).collect(),
        time: record.time.clone(),
        data: response,
    };
    let written = record_io::write(out_path, &out, &output.options())?;
    let report = system.last_limit_report();
    if quiet {
        return Ok(());
    }
    let mode_text = match mode {
        RunMode::Transient => "transient from rest".to_owned(),
        RunMode::Periodic { lead_in } => format!("periodic, {lead_in} lead-in periods"),
    };
    println!(
        "{}: {} samples at {} Hz through {} ({mode_text}, {}) -> {}{}{}",
        rig_path.display(),
        record.time.len(),
        system.sample_rate(),
        system.fmu().name(),
        hold_text(system.hold()),
        out_path.display(),
        output.describe(&written),
        if report.any() {
            format!("; limits clipped peak {:?}, rate {:?} samples", report.peak_clipped, report.rate_clipped)
        } else {
            String::new()
        }
    );
    Ok(())
}

/// The hold in words.
pub fn hold_text(hold: runner_core::AppliedHold) -> &'static str {
    use runner_core::AppliedHold;
    match hold {
        AppliedHold::FirstOrder => "first-order hold",
        AppliedHold::ZeroOrderCompensated => "zero-order hold advanced by half a sample",
        AppliedHold::ZeroOrder => "zero-order hold",
    }
}
