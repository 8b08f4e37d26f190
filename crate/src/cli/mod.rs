//! Subcommands. Each returns its exit code; problems are printed to stderr in plain words.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod convert;
mod files;
mod nmpc;
mod validate;

#[derive(Parser)]
#[command(
    name = "planlab",
    version,
    about = "Multi-robot path planning for the lab's arena: load, validate, convert, plan, check."
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    Validate(validate::Args),
    Convert(convert::Args),
    Nmpc(nmpc::Args),
}

impl Cli {
    pub fn run(self) -> ExitCode {
        match self.command {
            Command::Validate(args) => validate::run(args),
            Command::Convert(args) => convert::run(args),
            Command::Nmpc(args) => nmpc::run(args),
        }
    }
}
