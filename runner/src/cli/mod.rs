//! The `runner` command line: argument definitions and dispatch.

mod args;
mod convert;
mod frf;
mod info;
mod iterate;
mod progress;
mod run;
mod simulate;
mod target;

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

use crate::error::{Error, Result};

#[derive(Debug, Parser)]
#[command(
    name = "runner",
    version,
    about = "Drive-file iteration for servo-hydraulic test rigs on FMI 2.0 co-simulation FMUs",
    after_help = "Exit codes: 0 success, 1 bad input (rig file, drive file, FMU archive, argument), \
                  2 usage error, 3 the FMU failed during simulation, 4 numerical failure, 5 the FMU \
                  crashed its host process (signal, abort, exit), 6 an FMI call hung past the watchdog, \
                  130/143 stopped by SIGINT/SIGTERM."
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
    /// Run a drive file through a rig and write the responses.
    Simulate {
        /// Rig YAML (FMU, channels, sample rate, start values, limits).
        #[arg(long)]
        rig: PathBuf,
        /// Drive CSV: `time` then one column per drive channel of the rig.
        #[arg(long)]
        drive: PathBuf,
        /// Response CSV to write: `time` then one column per response channel.
        #[arg(long)]
        out: PathBuf,
        /// Transient from rest, or periodic steady state.
        #[arg(long, value_enum, default_value_t = Mode::Transient)]
        mode: Mode,
        /// Periodic mode: repetitions of the record run and discarded before the one returned.
        #[arg(long, default_value_t = 2)]
        lead_in: usize,
    },
    /// Measure a rig's FRF (H1, coherence), smooth it by a rational fit, write CSV and SVG.
    Frf(frf::FrfArgs),
    /// Make a target response the paper's way: the rig's response to band-limited noise.
    Target(target::TargetArgs),
    /// Iterate a drive until the rig reproduces a target response; records, plots and a report.
    Iterate(iterate::IterateArgs),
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

/// Runs a parsed command; output goes to stdout.
pub fn run(cli: Cli) -> Result<()> {
    use crate::fmu::{LogVerbosity, set_log_verbosity};
    set_log_verbosity(match (cli.quiet, cli.verbose) {
        (true, _) => LogVerbosity::Quiet,
        (false, 0) => LogVerbosity::Warnings,
        (false, 1) => LogVerbosity::All,
        (false, _) => LogVerbosity::Debug,
    });
    match cli.command {
        Command::Info { fmu } => info::run(&fmu),
        Command::Simulate { rig, drive, out, mode, lead_in } => {
            simulate::run(&rig, &drive, &out, mode, lead_in, cli.quiet)
        }
        Command::Frf(args) => frf::run(&args, cli.quiet),
        Command::Target(args) => target::run(&args, cli.quiet),
        Command::Iterate(args) => iterate::run(&args, cli.quiet),
        Command::Convert(args) => convert::run(&args, cli.quiet),
        Command::Run { script, set, out } => run::run(&script, &set, out.as_deref(), cli.quiet),
        Command::FmuHost => std::process::exit(crate::simulate::host::serve()),
    }
}

/// The process exit code for an error (see the `--help` text).
pub fn exit_code(error: &Error) -> i32 {
    match error {
        Error::Fmu { .. } => 3,
        Error::Numeric(_) => 4,
        Error::FmuCrashed { .. } => 5,
        Error::FmuHung { .. } => 6,
        Error::Import { .. }
        | Error::Config { .. }
        | Error::FileFormat { .. }
        | Error::InvalidArgument(_)
        | Error::Io { .. } => 1,
    }
}
