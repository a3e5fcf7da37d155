//! `runner simulate`: a drive CSV through a rig, responses to CSV.

use std::path::Path;

use super::Mode;
use crate::csv_io::Record;
use crate::error::Result;
use crate::simulate::FmuSystem;
use crate::system::{RunMode, System};

pub fn run(rig_path: &Path, drive_path: &Path, out_path: &Path, mode: Mode, lead_in: usize, quiet: bool) -> Result<()> {
    let mut system = FmuSystem::from_rig_file(rig_path)?;
    let rig = system.rig().clone();
    let record = Record::read(drive_path)?;
    record.check_sample_rate(drive_path, rig.config.sample_rate)?;
    let drive = record.columns(drive_path, &rig.drive_names())?;
    let mode = match mode {
        Mode::Transient => RunMode::Transient,
        Mode::Periodic => RunMode::Periodic { lead_in },
    };
    let response = system.run(&drive, mode)?;
    let out = Record {
        names: rig.config.response.iter().map(|c| c.name.clone()).collect(),
        units: rig.config.response.iter().map(|c| c.unit.clone()).collect(),
        time: record.time.clone(),
        data: response,
    };
    out.write(out_path)?;
    let report = system.last_limit_report();
    if quiet {
        return Ok(());
    }
    println!(
        "{}: {} samples at {} Hz through {} ({:?}, {:?} hold) -> {}{}",
        rig_path.display(),
        record.time.len(),
        system.sample_rate(),
        system.fmu().name(),
        mode,
        system.hold(),
        out_path.display(),
        if report.any() {
            format!("; limits clipped peak {:?}, rate {:?} samples", report.peak_clipped, report.rate_clipped)
        } else {
            String::new()
        }
    );
    Ok(())
}
