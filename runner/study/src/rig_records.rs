//! Drive and target files as a rig reads them: the one entry point for every command, script
//! and campaign, and where `runner target` puts a target's drive.

use std::path::Path;

use runner_rig::rig::{Rig, RigUnits};

use crate::csv_io::Record;
use crate::error::Result;
use crate::record_io;

/// `path` with its extension replaced by `suffix` (which includes any dots): `target.csv` →
/// `target.drive.csv`.
pub fn beside(path: &Path, suffix: &str) -> std::path::PathBuf {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!("{stem}{suffix}"))
}

/// The record of `path` for `rig`: CSV or RPC III by extension, at the rig's sample rate, every
/// channel column in its channel's unit (see [`runner_study::record_io::read_for_rig`]). What was
/// converted or assumed is printed as `note:` lines on stderr (not with --quiet). This is the
/// one entry point for drive and target files of every command.
pub fn read_record(path: &Path, what: &str, rig: &Rig) -> Result<Record> {
    let units = RigUnits::of_rig(rig)?;
    read_record_with(path, what, rig, &units)
}

/// [`read_record`] with the rig's units already known (from a loaded FMU's description).
pub fn read_record_with(path: &Path, what: &str, rig: &Rig, units: &RigUnits) -> Result<Record> {
    let loaded = record_io::read_for_rig(path, what, rig, units)?;
    print_notes(&loaded.notes);
    Ok(loaded.record)
}

/// Notes go to stderr beside the warnings, unless --quiet.
pub fn print_notes(notes: &[String]) {
    if runner_rig::fmu::log_verbosity() != runner_rig::fmu::LogVerbosity::Quiet {
        for note in notes {
            eprintln!("note: {note}");
        }
    }
}

/// Where the drive of a target goes: `<stem>.drive.csv` beside a CSV target,
/// `<stem>.drive.drv` beside an RPC III one (`t.rsp` → `t.drive.drv`).
pub fn drive_beside(target: &Path) -> std::path::PathBuf {
    match record_io::Format::of(target) {
        Some(record_io::Format::Rpc3) => beside(target, ".drive.drv"),
        _ => beside(target, ".drive.csv"),
    }
}

/// The drive `runner target` wrote beside `target`, if there is one: `<stem>.drive.csv` or
/// `<stem>.drive.drv` (the one of the target's format first).
pub fn find_drive_beside(target: &Path) -> Option<std::path::PathBuf> {
    let first = drive_beside(target);
    let other = match record_io::Format::of(target) {
        Some(record_io::Format::Rpc3) => beside(target, ".drive.csv"),
        _ => beside(target, ".drive.drv"),
    };
    [first, other].into_iter().find(|p| p.exists())
}
