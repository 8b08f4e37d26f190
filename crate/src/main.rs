//! The `planlab` command line. Each subcommand lives in its own file under `cli/`.

mod cli;

use clap::Parser;
use std::process::ExitCode;

/// Exit codes are 0 (done, or `--help`) and 1 (any problem, a bad option included), so a
/// script needs to tell only the two apart.
fn main() -> ExitCode {
    match cli::Cli::try_parse() {
        Ok(cli) => cli.run(),
        Err(e) => {
            // clap prints help and version to stdout, errors to stderr, in its own words.
            let _ = e.print();
            if e.use_stderr() {
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            }
        }
    }
}
