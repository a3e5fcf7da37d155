//! `runner campaign run | collect | sbatch`: the campaign module's commands (see README,
//! "Campaigns").

use std::path::PathBuf;

use clap::{Args, Subcommand};

use runner_study::campaign::report::convergence_rows;
use runner_study::campaign::stats::groups;
use runner_study::campaign::{Campaign, RunOptions, Shard, collect, run as run_campaign, sbatch_script, write_report};
use runner_study::error::{Error, Result};
use runner_study::study::text_table;

#[derive(Debug, Args)]
pub struct CampaignArgs {
    #[command(subcommand)]
    command: CampaignCommand,
}

#[derive(Debug, Subcommand)]
enum CampaignCommand {
    /// Run the campaign's studies (or one shard's) on this machine, in parallel.
    Run {
        /// The campaign file (YAML).
        campaign: PathBuf,
        /// Output directory: campaign.json, results table, report, studies/<key>/.
        #[arg(long)]
        out: PathBuf,
        /// Studies run side by side [default: the cores available].
        #[arg(long)]
        workers: Option<usize>,
        /// Run only shard I of N (0 <= I < N) [default: from SLURM_ARRAY_TASK_ID and
        /// SLURM_ARRAY_TASK_COUNT in a Slurm array job, else all].
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Continue a campaign in --out: studies with a row in its results are not run again.
        #[arg(long)]
        resume: bool,
    },
    /// Merge the shards' results tables into results.csv and write the report.
    Collect {
        campaign: PathBuf,
        #[arg(long)]
        out: PathBuf,
    },
    /// Write an sbatch script: an array job of N tasks, one shard each.
    Sbatch {
        campaign: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Array tasks (shards).
        #[arg(long)]
        shards: usize,
        /// The runner binary the tasks run [default: this one].
        #[arg(long)]
        runner: Option<PathBuf>,
        /// Write the script here instead of stdout.
        #[arg(long)]
        script: Option<PathBuf>,
    },
}

/// Runs the subcommand; the exit code is 0, or 130 / 143 when a signal stopped `run`.
pub fn run(args: &CampaignArgs, quiet: bool) -> Result<i32> {
    match &args.command {
        CampaignCommand::Run { campaign, out, workers, shard, resume } => {
            let campaign = Campaign::load(campaign)?;
            let shard = match shard {
                Some(s) => Some(Shard::parse(s)?),
                None => Shard::from_slurm(|k| std::env::var(k).ok())?,
            };
            let workers =
                workers.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get));
            let summary = run_campaign(&campaign, out, RunOptions { workers, shard, resume: *resume, quiet })?;
            if let Some(signal) = summary.stopped_by {
                eprintln!(
                    "campaign stopped by {signal}: {} of {} studies finished ({} in this run) and recorded in {}; --resume continues",
                    summary.done_before + summary.ran,
                    summary.total,
                    summary.ran,
                    summary.table.display()
                );
                return Ok(signal.exit_code());
            }
            if !quiet {
                println!(
                    "{} studies finished ({} in this run, {} failed) -> {}",
                    summary.total,
                    summary.ran,
                    summary.failed,
                    summary.table.display()
                );
            }
            if shard.is_none() {
                let rows = runner_study::campaign::read_rows(&summary.table)?;
                let report = write_report(&campaign, &rows, out)?;
                if !quiet {
                    let (h, r) = convergence_rows(&groups(&rows)?);
                    print!("{}", text_table(&h, &r));
                    println!("report -> {}", report.display());
                }
            } else if !quiet {
                println!(
                    "after every shard: runner campaign collect {} --out {}",
                    campaign.path.display(),
                    out.display()
                );
            }
            Ok(0)
        }
        CampaignCommand::Collect { campaign, out } => {
            let campaign = Campaign::load(campaign)?;
            let c = collect(&campaign, out)?;
            if !quiet {
                let rows = runner_study::campaign::read_rows(&c.table)?;
                let (h, r) = convergence_rows(&groups(&rows)?);
                print!("{}", text_table(&h, &r));
                println!(
                    "{} studies from {} tables -> {}; report -> {}",
                    c.studies,
                    c.journals.len(),
                    c.table.display(),
                    c.report.display()
                );
            }
            Ok(0)
        }
        CampaignCommand::Sbatch { campaign, out, shards, runner, script } => {
            let campaign = Campaign::load(campaign)?;
            let runner = match runner {
                Some(r) => r.clone(),
                None => std::env::current_exe()
                    .map_err(|e| Error::invalid(format!("cannot find the runner binary: {e}")))?,
            };
            // Slurm writes the tasks' logs into --out, which must exist when they start.
            runner_study::campaign::out_dir::claim(out, &campaign, true, None)?;
            let text = sbatch_script(&campaign, out, *shards, &runner)?;
            match script {
                Some(path) => {
                    runner_study::fs_util::write_atomic(path, text.as_bytes())?;
                    if !quiet {
                        println!("sbatch script -> {}; submit with: sbatch {}", path.display(), path.display());
                    }
                }
                None => print!("{text}"),
            }
            Ok(0)
        }
    }
}
