//! The `runner` command line: argument definitions and dispatch.

mod info;
mod run;
mod simulate;

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

use crate::error::{Error, Result};

#[derive(Debug, Parser)]
#[command(
    name = "runner",
    version,
    about = "Drive-file iteration for servo-hydraulic test rigs on FMI 2.0 co-simulation FMUs",
    after_help = "Exit codes: 0 success, 1 bad input (rig file, drive file, FMU archive, argument), \
                  2 usage error, 3 the FMU failed during simulation, 4 numerical failure."
)]
pub struct Cli {
    /// Print only errors and warnings (no summary lines).
    #[arg(long, short, global = true)]
    pub quiet: bool,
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
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Mode {
    Transient,
    Periodic,
}

/// Runs a parsed command; output goes to stdout.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Info { fmu } => info::run(&fmu),
        Command::Simulate { rig, drive, out, mode, lead_in } => simulate::run(&rig, &drive, &out, mode, lead_in, cli.quiet),
        Command::Run { script, set, out } => run::run(&script, &set, out.as_deref(), cli.quiet),
    }
}

/// The process exit code for an error (see the `--help` text).
pub fn exit_code(error: &Error) -> i32 {
    match error {
        Error::Fmu { .. } => 3,
        Error::Numeric(_) => 4,
        Error::Import { .. } | Error::Config { .. } | Error::FileFormat { .. } | Error::InvalidArgument(_) | Error::Io { .. } => 1,
    }
}
