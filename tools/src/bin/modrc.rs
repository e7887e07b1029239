//! The `modrc` command line (see `modrc --help`).

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = modrc_tools::cli::Cli::parse();
    match modrc_tools::cli::run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
