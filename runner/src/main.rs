#![deny(unsafe_code)]
use clap::Parser;
use runner::cli::{Cli, exit_code, run};

fn main() {
    let cli = Cli::parse();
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
    std::process::exit(exit_code(&error));
}
