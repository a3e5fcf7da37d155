//! A campaign's output directory: `campaign.json` (the campaign's name and every cell's key,
//! written first), the journals (`results.csv`, or `results.shard-I-of-N.csv` per shard), and
//! `studies/<key>/`. A directory holding another campaign, or files no campaign writes, is
//! refused; one holding this campaign's results is refused without `--resume` (which never
//! repeats a study that has a row in any of the directory's journals).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::cells::Campaign;
use super::table::{Row, read_rows};
use crate::error::{Error, Result};
use crate::fs_util::write_atomic;

pub const CAMPAIGN_FILE: &str = "campaign.json";

#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct CampaignRecord {
    name: String,
    campaign_file: String,
    /// Every cell's key, in campaign order.
    cells: Vec<String>,
}

/// Whether a campaign writes a file of this name into its output directory (hidden files and
/// Slurm logs are left to their owners).
fn campaign_owned(name: &str) -> bool {
    name == CAMPAIGN_FILE
        || name == super::cell_study::STUDIES_DIR
        || name == "report.html"
        || name == super::report::FIGURES_DIR
        || name.ends_with(".svg")
        || (name.starts_with("results") && name.ends_with(".csv"))
        || name.starts_with('.')
        || name.starts_with("slurm")
}

/// Makes `out` this campaign's directory (see the module documentation). Without `resume`,
/// results in `journal` (a shard's own table), or in any table when `journal` is `None`
/// (an unsharded run), are refused; other shards' tables are theirs.
pub fn claim(out: &Path, campaign: &Campaign, resume: bool, journal: Option<&Path>) -> Result<()> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let record = CampaignRecord {
        name: campaign.name.clone(),
        campaign_file: campaign.path.display().to_string(),
        cells: campaign.cells.iter().map(|c| c.key.clone()).collect(),
    };
    let path = out.join(CAMPAIGN_FILE);
    match std::fs::read(&path) {
        Ok(bytes) => {
            let stored: CampaignRecord = serde_json::from_slice(&bytes).map_err(|e| Error::FileFormat {
                path: path.clone(),
                message: format!("not a campaign record: {e}"),
            })?;
            if stored.cells != record.cells {
                let first = stored
                    .cells
                    .iter()
                    .zip(&record.cells)
                    .position(|(a, b)| a != b)
                    .unwrap_or(stored.cells.len().min(record.cells.len()));
                return Err(Error::invalid(format!(
                    "{} holds another campaign ('{}', {} studies; this one has {}; they first differ at study {}: {} against {}): give a new output directory",
                    out.display(),
                    stored.name,
                    stored.cells.len(),
                    record.cells.len(),
                    first + 1,
                    stored.cells.get(first).map_or("none", String::as_str),
                    record.cells.get(first).map_or("none", String::as_str),
                )));
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let foreign: Vec<String> = std::fs::read_dir(out)
                .map_err(|e| Error::io(out, e))?
                .flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| !campaign_owned(n))
                .collect();
            if !foreign.is_empty() {
                return Err(Error::invalid(format!(
                    "{} is not empty and holds no campaign ({}): give a new or empty output directory",
                    out.display(),
                    foreign.join(", ")
                )));
            }
        }
        Err(e) => return Err(Error::io(&path, e)),
    }
    if !resume {
        let tables = match journal {
            Some(own) => vec![own.to_path_buf()].into_iter().filter(|p| p.exists()).collect(),
            None => journals(out)?,
        };
        let rows: usize = tables.iter().map(|j| read_rows(j).map(|r| r.len())).sum::<Result<usize>>()?;
        if rows > 0 {
            return Err(Error::invalid(format!(
                "{} holds this campaign's results ({rows} of {} studies finished): --resume continues it, or give a new output directory",
                out.display(),
                record.cells.len()
            )));
        }
    }
    let json = serde_json::to_string_pretty(&record).map_err(|e| Error::invalid(format!("campaign record: {e}")))?;
    write_atomic(&path, json.as_bytes())
}

/// The journals in `out`, sorted by name.
pub fn journals(out: &Path) -> Result<Vec<PathBuf>> {
    let mut found: Vec<PathBuf> = match std::fs::read_dir(out) {
        Ok(entries) => entries
            .flatten()
            .map(|e| e.path())
            .filter(|p| {
                p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("results") && n.ends_with(".csv"))
            })
            .collect(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
        Err(e) => return Err(Error::io(out, e)),
    };
    found.sort();
    Ok(found)
}

/// Every row of every journal in `out`, by key. Two journals with a row of one study (a
/// study run twice, by two shards of different splits) keep the first, by journal name.
pub fn all_rows(out: &Path) -> Result<BTreeMap<String, Row>> {
    let mut rows = BTreeMap::new();
    for j in journals(out)? {
        if std::fs::metadata(&j).map_err(|e| Error::io(&j, e))?.len() == 0 {
            continue;
        }
        for r in read_rows(&j)? {
            rows.entry(r.key.clone()).or_insert(r);
        }
    }
    Ok(rows)
}
