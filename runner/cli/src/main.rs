#![deny(unsafe_code)]
use clap::Parser;
use runner::{Cli, Command, exit_code, run};

fn main() {
    let cli = Cli::parse();
    if matches!(cli.command, Command::FmuHost) {
        std::process::exit(runner_rig::simulate::host::serve());
    }
    // FMUs run in child processes of this binary (see runner_rig::simulate::host)
    match std::env::current_exe() {
        Ok(me) => runner_rig::simulate::host::set_host_program(me),
        Err(e) => eprintln!("warning: cannot find the runner binary ({e}); FMUs run in-process"),
    }
    if let Err(e) = runner_rig::fmu::cleanup::install_signal_cleanup() {
        eprintln!("warning: cannot install the SIGINT/SIGTERM cleanup: {e}");
    }
    // what a runner killed outright left behind
    runner_rig::fmu::extraction::reap_stale_once();
    let error = match run(cli) {
        Ok(code) => std::process::exit(code),
        Err(error) => error,
    };
    let mut shown = error.to_string();
    eprintln!("error: {shown}");
    let mut source = std::error::Error::source(&error);
    while let Some(cause) = source {
        let text = cause.to_string();
        // some messages already end with their cause; print each text once
        if !shown.contains(&text) {
            eprintln!("  caused by: {text}");
        }
        shown = text;
        source = cause.source();
    }
    // A stopped study ends with the signal's code, also when a script reported the stop as
    // its own error.
    std::process::exit(runner_core::stop::requested().map_or_else(|| exit_code(&error), |s| s.exit_code()));
}
