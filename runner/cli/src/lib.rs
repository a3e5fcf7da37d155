//! The `runner` command line: argument definitions and dispatch, a thin layer over
//! `runner_study`.
#![deny(unsafe_code)]

pub mod args;
mod campaign;
mod convert;

mod frf;
mod info;
mod init;
mod iterate;
mod progress;
mod run;
mod simulate;
mod target;

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

use runner_study::error::Result;
pub use runner_study::exit::{self, exit_code};

#[derive(Debug, Parser)]
#[command(
    name = "runner",
    version,
    about = "Drive-file iteration for servo-hydraulic test rigs on FMI 2.0 and 3.0 co-simulation FMUs",
    after_help = "Exit codes: 0 success (iterate: the tolerance was reached), 1 bad input (rig file, drive \
                  file, FMU archive, argument, a resume that does not match the study's manifest), 2 usage \
                  error, 3 the FMU failed, 4 numerical failure; iterate also: 5 runs used up without reaching \
                  the tolerance, 6 stopped by the divergence guard, 7 the rig refused a drive; 8 the FMU \
                  crashed its host process (signal, abort, exit), 9 an FMI call hung past the watchdog, \
                  130/143 stopped by SIGINT/SIGTERM (a study first writes its completed runs, best drive, \
                  report and summary.json; --resume continues; a second signal stops at once)."
)]
pub struct Cli {
    /// Print only errors and runner warnings: no summary lines, progress bars or FMU log messages.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// Show FMU log messages: -v every message the FMU logs (warnings are shown without it),
    /// -vv also instantiates with loggingOn so FMUs that trace their calls do so.
    #[arg(long, short, global = true, action = clap::ArgAction::Count, conflicts_with = "quiet")]
    pub verbose: u8,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print an FMU's model description: capabilities, default experiment and variables.
    Info {
        /// The .fmu archive.
        fmu: PathBuf,
    },
    /// Write a commented rig file for an FMU: its Real inputs and outputs as channel candidates,
    /// its parameters at their start values, FILL_IN where only you know the value (limits).
    Init(init::InitArgs),
    /// Run a drive file through a rig and write the responses.
    Simulate {
        /// Rig YAML (FMU, channels, sample rate, start values, limits).
        #[arg(long)]
        rig: PathBuf,
        /// Drive file: CSV (`time` then one column per drive channel, units in brackets, converted
        /// to the channels' units) or RPC III (.drv, .rsp, .rpc, .tim), by extension.
        #[arg(long)]
        drive: PathBuf,
        /// Response file to write, CSV or RPC III by extension: `time` then one column per
        /// response channel.
        #[arg(long)]
        out: PathBuf,
        /// Transient from rest, or periodic steady state.
        #[arg(long, value_enum, default_value_t = Mode::Transient)]
        mode: Mode,
        /// Periodic mode: repetitions of the record run and discarded before the one returned.
        #[arg(long, default_value_t = 2)]
        lead_in: usize,
        #[command(flatten)]
        output: args::OutputFormat,
    },
    /// Measure a rig's FRF (H1, coherence), smooth it by a rational fit, write CSV and SVG.
    Frf(frf::FrfArgs),
    /// Make a target response the paper's way: the rig's response to band-limited noise.
    Target(target::TargetArgs),
    /// Iterate a drive until the rig reproduces a target response; records, plots and a report.
    Iterate(Box<iterate::IterateArgs>),
    /// Run many studies from a campaign file: in parallel here, or in shards on Slurm.
    Campaign(campaign::CampaignArgs),
    /// Convert a time history between CSV and RPC III (.drv, .rsp, .rpc, .tim), by extension.
    Convert(convert::ConvertArgs),
    /// Run an experiment script (rhai; API in scripts/README.md).
    Run {
        /// The .rhai script.
        script: PathBuf,
        /// A constant for the script, `key=value` (integers and floats are numbers, else strings); repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Directory every file the script writes goes into (default: out/<script name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Scripts `run_scripts` runs at once (default: the machine's cores).
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
        jobs: Option<u32>,
        #[command(flatten)]
        limits: run::LimitArgs,
    },
    /// The isolated FMU host (started by the runner itself; protocol on stdin/stdout).
    #[command(name = "fmu-host", hide = true)]
    FmuHost,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Mode {
    Transient,
    Periodic,
}

/// Runs a parsed command; output goes to stdout. Returns the exit code of a command that ran
/// (see [`exit`]): 0, or `iterate`'s outcome.
pub fn run(cli: Cli) -> Result<i32> {
    use runner_rig::fmu::{LogVerbosity, set_log_verbosity};
    set_log_verbosity(match (cli.quiet, cli.verbose) {
        (true, _) => LogVerbosity::Quiet,
        (false, 0) => LogVerbosity::Warnings,
        (false, 1) => LogVerbosity::All,
        (false, _) => LogVerbosity::Debug,
    });
    let done = |r: Result<()>| r.map(|()| exit::SUCCESS);
    match cli.command {
        Command::Info { fmu } => done(info::run(&fmu)),
        Command::Init(args) => done(init::run(&args, cli.quiet)),
        Command::Simulate { rig, drive, out, mode, lead_in, output } => {
            done(simulate::run(&rig, &drive, &out, mode, lead_in, &output, cli.quiet))
        }
        Command::Frf(args) => done(frf::run(&args, cli.quiet)),
        Command::Target(args) => done(target::run(&args, cli.quiet)),
        Command::Iterate(args) => iterate::run(&args, cli.quiet),
        Command::Campaign(args) => campaign::run(&args, cli.quiet),
        Command::Convert(args) => done(convert::run(&args, cli.quiet)),
        Command::Run { script, set, out, jobs, limits } => {
            let jobs = jobs.map_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()), |j| j as usize);
            done(run::run(&script, &set, out.as_deref(), jobs, &limits, cli.quiet))
        }
        Command::FmuHost => std::process::exit(runner_rig::simulate::host::serve()),
    }
}
