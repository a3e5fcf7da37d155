//! Collecting a campaign run in shards: every journal in the output directory (one per shard,
//! and any unsharded one) merged into `results.csv` in campaign order, checked to hold each of
//! the campaign's studies exactly once and nothing else, and the report written from it.

use std::path::{Path, PathBuf};

use super::cells::Campaign;
use super::out_dir::{all_rows, journals};
use super::pool::ordered_rows;
use super::report::write_report;
use super::table::{RESULTS_FILE, write_rows};
use crate::error::{Error, Result};

pub struct Collected {
    pub studies: usize,
    pub journals: Vec<PathBuf>,
    pub table: PathBuf,
    pub report: PathBuf,
}

pub fn collect(campaign: &Campaign, out: &Path) -> Result<Collected> {
    let found = journals(out)?;
    if found.is_empty() {
        return Err(Error::invalid(format!("{} holds no results table (results*.csv) to collect", out.display())));
    }
    let rows = all_rows(out)?;
    let unknown: Vec<&String> = rows.keys().filter(|k| !campaign.cells.iter().any(|c| &c.key == *k)).collect();
    if !unknown.is_empty() {
        return Err(Error::invalid(format!(
            "{} holds {} results of studies not in {} (first: {}): collect only with the campaign that made them",
            out.display(),
            unknown.len(),
            campaign.path.display(),
            unknown[0]
        )));
    }
    let missing: Vec<&str> =
        campaign.cells.iter().filter(|c| !rows.contains_key(&c.key)).map(|c| c.key.as_str()).collect();
    if !missing.is_empty() {
        return Err(Error::invalid(format!(
            "{} of {} studies have no row in {} ({}; first missing: {}): run the missing shards (with --resume) before collecting",
            missing.len(),
            campaign.cells.len(),
            out.display(),
            found
                .iter()
                .filter_map(|p| p.file_name())
                .map(|n| n.to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join(", "),
            missing[0]
        )));
    }
    let ordered = ordered_rows(campaign, &rows, None);
    let table = out.join(RESULTS_FILE);
    write_rows(&table, &ordered)?;
    let report = write_report(campaign, &ordered, out)?;
    Ok(Collected { studies: ordered.len(), journals: found, table, report })
}
