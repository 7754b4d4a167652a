//! `squall`, the command-line tool: atmospheric disturbances for flight simulators.
//!
//! Every error is one plain sentence naming the argument (or file and field) and its allowed
//! range, on standard error, with exit code 2.

mod args;
mod commands;
mod error;
mod plot;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    match commands::run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
