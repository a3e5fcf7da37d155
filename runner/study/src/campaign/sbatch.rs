//! The sbatch script of a campaign: an array job, one shard per task (the task reads its
//! shard from `SLURM_ARRAY_TASK_ID` / `SLURM_ARRAY_TASK_COUNT`), each task running as many
//! workers as it has cores, with the resources of the campaign's `slurm:` section. Every task
//! runs with `--resume`, so a resubmitted array finishes only what is missing; then
//! `runner campaign collect` merges the shards' tables.

use std::path::Path;

use super::cells::Campaign;
use crate::error::{Error, Result};

/// Single-quotes `s` for the shell.
fn quoted(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// The script for `shards` array tasks running `runner` on the campaign into `out`.
pub fn sbatch_script(campaign: &Campaign, out: &Path, shards: usize, runner: &Path) -> Result<String> {
    if shards == 0 {
        return Err(Error::invalid("--shards must be at least 1".to_owned()));
    }
    let shards = shards.min(campaign.cells.len().max(1));
    let slurm = &campaign.file.slurm;
    let absolute = |p: &Path| std::path::absolute(p).map_err(|e| Error::io(p, e));
    let (file, out, runner) = (absolute(&campaign.path)?, absolute(out)?, absolute(runner)?);
    let job_name: String = campaign
        .name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' })
        .collect();
    let mut s = String::from("#!/bin/bash\n");
    s += &format!(
        "# campaign {} ({} studies) in {shards} array tasks; written by runner campaign sbatch\n",
        campaign.name,
        campaign.cells.len()
    );
    s += &format!("#SBATCH --job-name=campaign-{job_name}\n");
    s += &format!("#SBATCH --array=0-{}\n", shards - 1);
    s += &format!("#SBATCH --cpus-per-task={}\n", slurm.cpus_per_task.map_or(1, |c| c.0));
    s += "#SBATCH --ntasks=1\n";
    if let Some(t) = &slurm.time {
        s += &format!("#SBATCH --time={t}\n");
    }
    if let Some(m) = &slurm.mem_per_cpu {
        s += &format!("#SBATCH --mem-per-cpu={m}\n");
    }
    if let Some(p) = &slurm.partition {
        s += &format!("#SBATCH --partition={p}\n");
    }
    s += &format!("#SBATCH --output={}/slurm-%A_%a.log\n", out.display());
    s += "set -euo pipefail\n";
    s += &format!(
        "exec {} campaign run {} --out {} --resume --workers \"${{SLURM_CPUS_PER_TASK:-1}}\"\n",
        quoted(&runner.display().to_string()),
        quoted(&file.display().to_string()),
        quoted(&out.display().to_string())
    );
    s += &format!(
        "# when every task has ended: {} campaign collect {} --out {}\n",
        quoted(&runner.display().to_string()),
        quoted(&file.display().to_string()),
        quoted(&out.display().to_string())
    );
    Ok(s)
}

#[cfg(test)]
mod tests {
    #[test]
    fn quoting_survives_a_single_quote() {
        assert_eq!(super::quoted("a b'c"), r"'a b'\''c'");
    }
}
