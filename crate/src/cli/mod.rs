//! Subcommands. Each returns its exit code; problems are printed to stderr in plain words.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod bench_rrt;
mod check;
mod compare;
mod continuous_args;
mod convert;
mod files;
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
    Check(check::Args),
    Compare(compare::Args),
    BenchRrt(bench_rrt::Args),
}

impl Cli {
    pub fn run(self) -> ExitCode {
        match self.command {
            Command::Validate(args) => validate::run(args),
            Command::Convert(args) => convert::run(args),
            Command::Check(args) => check::run(args),
            Command::Compare(args) => compare::run(args),
            Command::BenchRrt(args) => bench_rrt::run(args),
        }
    }
}
