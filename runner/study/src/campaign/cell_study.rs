//! One cell's study: its rig with the cell's parameters, its target (generated or read), the
//! study's plan, and `study::execute` into `studies/<key>/` (manifest, records, report,
//! `summary.json`, as `runner iterate` writes them). A worker keeps the rig it last used, so
//! cells that share a rig and parameters share one FMU instance (or isolated host process).

use std::path::Path;
use std::time::Instant;

use super::cells::{Campaign, Cell, CellTarget};
use super::table::Row;
use crate::error::{Error, Result};
use crate::rig_records::{find_drive_beside, read_record_with};
use crate::study::{PlanInputs, Silent, Spelling, StudyRun, check_options, execute, make_target, plan};
use runner_rig::rig::RigUnits;
use runner_rig::simulate::FmuSystem;

/// Where the studies' directories go, inside the campaign's output directory.
pub const STUDIES_DIR: &str = "studies";

/// The directory of a cell's study.
pub fn study_dir(out: &Path, cell: &Cell) -> std::path::PathBuf {
    out.join(STUDIES_DIR).join(&cell.key)
}

/// A worker's FMU instance, kept while the next cell uses the same rig and parameters.
#[derive(Default)]
pub struct WorkerRig {
    current: Option<((usize, String), FmuSystem)>,
}

impl WorkerRig {
    fn system(&mut self, campaign: &Campaign, cell: &Cell) -> Result<&mut FmuSystem> {
        let id = (cell.grid, cell.parameters_text());
        if self.current.as_ref().is_none_or(|(k, _)| *k != id) {
            self.current = None;
            let system = FmuSystem::new(cell.rig(&campaign.rigs[cell.grid]))?;
            self.current = Some((id, system));
        }
        Ok(&mut self.current.as_mut().expect("just set").1)
    }
}

/// How a cell's study ended: with a row, or stopped by a signal (no row: it runs again).
pub enum CellEnd {
    Row(Box<Row>),
    Interrupted,
}

/// Runs `cell`'s study into its directory under `out`.
pub fn run_cell(rig: &mut WorkerRig, campaign: &Campaign, cell: &Cell, out: &Path) -> CellEnd {
    let started = Instant::now();
    let (runs, tol) = (campaign.file.runs.0, campaign.file.tol.0);
    let ended = study(rig, campaign, cell, out);
    let wall = started.elapsed().as_secs_f64();
    match ended {
        Err(Error::Interrupted(_)) => CellEnd::Interrupted,
        Ok(summary) if summary.outcome == "interrupted" => CellEnd::Interrupted,
        Ok(summary) => CellEnd::Row(Box::new(Row::new(cell, runs, tol, Ok(&summary), wall))),
        Err(e) => {
            // a failed instance may be in any state; the next cell starts a new one
            rig.current = None;
            CellEnd::Row(Box::new(Row::new(cell, runs, tol, Err(e.to_string()), wall)))
        }
    }
}

fn study(rig: &mut WorkerRig, campaign: &Campaign, cell: &Cell, out: &Path) -> Result<crate::study::Summary> {
    runner_core::stop::check()?;
    let system = rig.system(campaign, cell)?;
    let rig_file = system.rig().clone();
    let units = RigUnits::new(&rig_file, system.fmu().description())?;
    let responses = rig_file.response_names();
    let drives = rig_file.drive_names();
    let mode = cell.method.mode();
    let mut options = cell.method.options();
    options.gain = cell.gain;
    options.runs = campaign.file.runs.0;
    options.tol = campaign.file.tol.0;
    options.divergence_runs = campaign.file.divergence_runs.0;
    options.noise = (cell.noise > 0.0).then_some(cell.noise);
    options.frf_seed = cell.frf_seed;
    options.mode = mode;
    let (target, target_drive, source) = match &cell.target {
        CellTarget::Generated { seed, rms, band } => {
            options.band = Some(*band);
            let n = rig_file.config.record_length;
            let t = make_target(system, n, *band, *rms, *seed, mode)?;
            let source =
                format!("generated: white periodic noise {}–{} Hz, drive rms {rms}, seed {seed}", band.lo, band.hi);
            (t.response, Some((t.drive, format!("the drive of seed {seed}"))), source)
        }
        CellTarget::File { path, .. } => {
            let target = read_record_with(path, "target", &rig_file, &units)?.columns(path, &responses)?;
            let drive = match find_drive_beside(path) {
                Some(d) => Some((
                    read_record_with(&d, "target drive", &rig_file, &units)?.columns(&d, &drives)?,
                    d.display().to_string(),
                )),
                None => None,
            };
            (target, drive, path.display().to_string())
        }
    };
    check_options(&options, &rig_file, Spelling::Cli)?;
    let plan = plan(
        &options,
        &PlanInputs {
            rig: &rig_file,
            hold: system.hold(),
            target: &target,
            target_drive: target_drive.as_ref().map(|(d, s)| (d.as_slice(), s.clone())),
            kept_frf: None,
        },
        Spelling::Cli,
    )?;
    // A study without a row starts from nothing: what a killed campaign left of it (records,
    // a temporary file of an atomic write) goes, and the directory is the campaign's own.
    let dir = study_dir(out, cell);
    match std::fs::remove_dir_all(&dir) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(Error::io(&dir, e)),
        _ => {}
    }
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let result = execute(
        system,
        &StudyRun {
            plan: &plan,
            target: &target,
            target_source: source,
            out_dir: &dir,
            resume: false,
            resume_option: "--resume",
            force: (false, "--force"),
            window_s: (0.0, 8.0),
        },
        &mut Silent,
    )?;
    Ok(result.summary)
}
