//! The `ringtire` binary: parses the command line, runs it, prints any error as one line and
//! exits non-zero.

use clap::Parser;
use ringtire_host_sim::cli::Cli;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match ringtire_host_sim::commands::run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
