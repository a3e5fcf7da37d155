//! Running a campaign (or one shard of it) on this machine: a pool of worker threads, each
//! taking the next unfinished cell, running its study on its own FMU instance (with the rig's
//! default `isolation: process`, its own host process) and appending its row to the journal.
//!
//! The whole run is one stoppable section (`runner_core::stop`): SIGINT or SIGTERM stops every study
//! in flight (they write what they have, but get no row, so a resume runs them again) and no
//! new one starts. A killed campaign loses only the studies in flight.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::cell_study::{CellEnd, WorkerRig, run_cell};
use super::cells::Campaign;
use super::out_dir::{all_rows, claim};
use super::progress::{Progress, failed};
use super::shard::Shard;
use super::table::{Journal, RESULTS_FILE, Row, write_rows};
use crate::error::{Error, Result};
use runner_core::stop::Signal;

/// How a campaign runs here.
#[derive(Clone, Copy, Debug)]
pub struct RunOptions {
    pub workers: usize,
    pub shard: Option<Shard>,
    pub resume: bool,
    pub quiet: bool,
}

/// What a run did.
#[derive(Debug)]
pub struct RunSummary {
    /// Studies in this run's share (the shard's, or all).
    pub total: usize,
    /// Of those, finished before this run (resumed).
    pub done_before: usize,
    /// Finished in this run.
    pub ran: usize,
    /// Failed, of all finished in the share.
    pub failed: usize,
    /// The signal that stopped the run before its share was done.
    pub stopped_by: Option<Signal>,
    /// The journal, rewritten in campaign order when the share is complete.
    pub table: PathBuf,
}

/// Runs the cells of `options.shard` (or all) not yet finished in `out`.
pub fn run(campaign: &Campaign, out: &Path, options: RunOptions) -> Result<RunSummary> {
    if options.workers == 0 {
        return Err(Error::invalid("--workers must be at least 1".to_owned()));
    }
    let journal_path = out.join(options.shard.map_or(RESULTS_FILE.to_owned(), Shard::journal_name));
    claim(out, campaign, options.resume, options.shard.is_some().then_some(journal_path.as_path()))?;
    let (journal, _) = Journal::open(&journal_path)?;
    let finished = all_rows(out)?;
    let share = campaign.shard_cells(options.shard);
    let pending: Vec<_> = share.iter().filter(|c| !finished.contains_key(&c.key)).copied().collect();
    let done_before = share.len() - pending.len();
    let failed_before = share.iter().filter(|c| finished.get(&c.key).is_some_and(|r| failed(&r.outcome))).count();
    let workers = options.workers.min(pending.len()).max(1);
    if !options.quiet {
        eprintln!(
            "campaign {}: {} studies{}, {done_before} finished before, {} to run on {workers} worker{}; results -> {}",
            campaign.name,
            share.len(),
            options.shard.map_or(String::new(), |s| format!(" in shard {s} of {}", campaign.cells.len())),
            pending.len(),
            if workers == 1 { "" } else { "s" },
            journal.path().display()
        );
    }
    let progress = Progress::new(share.len(), done_before, failed_before, options.quiet);
    let next = AtomicUsize::new(0);
    let ran = AtomicUsize::new(0);
    let first_error: Mutex<Option<Error>> = Mutex::new(None);
    let _stoppable = runner_core::stop::stoppable();
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                let mut rig = WorkerRig::default();
                loop {
                    if runner_core::stop::requested().is_some() || lock(&first_error).is_some() {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(cell) = pending.get(i) else { break };
                    progress.started();
                    let ended = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        run_cell(&mut rig, campaign, cell, out)
                    }))
                    .unwrap_or_else(|panic| {
                        rig = WorkerRig::default();
                        let what = panic
                            .downcast_ref::<&str>()
                            .map(|s| (*s).to_owned())
                            .or_else(|| panic.downcast_ref::<String>().cloned())
                            .unwrap_or_else(|| "a panic".to_owned());
                        CellEnd::Row(Box::new(Row::new(
                            cell,
                            campaign.file.runs.0,
                            campaign.file.tol.0,
                            Err(format!("internal error (panic) in the study: {what}")),
                            0.0,
                        )))
                    });
                    match ended {
                        CellEnd::Row(row) => {
                            if let Err(e) = journal.append(&row) {
                                lock(&first_error).get_or_insert(e);
                                progress.stopped();
                                break;
                            }
                            ran.fetch_add(1, Ordering::SeqCst);
                            progress.finished(&row);
                        }
                        CellEnd::Interrupted => {
                            progress.stopped();
                            break;
                        }
                    }
                }
            });
        }
    });
    if let Some(e) = lock(&first_error).take() {
        return Err(e);
    }
    let ran = ran.into_inner();
    let stopped_by = runner_core::stop::requested().filter(|_| done_before + ran < share.len());
    let rows = all_rows(out)?;
    if stopped_by.is_none() {
        // The journal in campaign order: the shard's rows, or (unsharded) every row found.
        let ordered = ordered_rows(campaign, &rows, options.shard);
        write_rows(&journal_path, &ordered)?;
    }
    let failed = share.iter().filter(|c| rows.get(&c.key).is_some_and(|r| failed(&r.outcome))).count();
    Ok(RunSummary { total: share.len(), done_before, ran, failed, stopped_by, table: journal_path })
}

/// The rows of `shard`'s cells (or every cell) that `rows` holds, in campaign order.
pub fn ordered_rows(campaign: &Campaign, rows: &BTreeMap<String, Row>, shard: Option<Shard>) -> Vec<Row> {
    campaign.shard_cells(shard).iter().filter_map(|c| rows.get(&c.key).cloned()).collect()
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}
