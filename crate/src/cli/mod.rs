//! Subcommands. Each returns its exit code; problems are printed to stderr in plain words.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod bench;
mod bench_ccbs;
mod bench_movingai;
mod bench_rollout;
mod bench_rrt;
mod check;
mod compare;
mod continuous_args;
mod convert;
mod export_real;
mod files;
mod nmpc;
mod numbers;
mod plan;
mod planning;
mod preset_arg;
mod simulate;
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
    /// Plan the robots and write cbs_output.yaml: astar, cbs, cbs-staged, prioritised (grid),
    /// rrt, rrt-star, cbs-rrt, cbs-rrt-star, hybrid (continuous).
    Plan(plan::Args),
    /// Run a planner on every instance of a folder: per instance and per bucket.
    Bench(bench::Args),
    Convert(convert::Args),
    Check(check::Args),
    /// Run several continuous planners on one scenario: table and side-by-side SVG.
    Compare(compare::Args),
    /// Measure RRT* against the exact shortest path, and its time per 10 000 samples.
    BenchRrt(bench_rrt::Args),
    /// Time continuous CBS (cbs-rrt-star, cbs-rrt, hybrid) on generated lab-style maps.
    BenchCcbs(bench_ccbs::Args),
    /// Roll a plan out with the lab's waypoint follower: finish times, collisions, score.
    Simulate(Box<simulate::Args>),
    /// Export the plan's waypoints in the real arena's frame from the corner markers.
    ExportReal(export_real::Args),
    /// Time rollouts in each mode and the fix search (native).
    BenchRollout(bench_rollout::Args),
    /// Drive the robots with model-predictive control: finish times, collisions, score,
    /// solve time.
    Nmpc(nmpc::Args),
}

/// `--stage-names`: the choices of [`planlab::robot::export::StageNames`].
fn stage_names_parser(
) -> impl clap::builder::TypedValueParser<Value = planlab::robot::export::StageNames> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    use planlab::robot::export::StageNames;
    PossibleValuesParser::new(StageNames::ALL.map(|n| PossibleValue::new(n.name()).help(n.help())))
        .map(|name| StageNames::from_name(&name).expect("clap accepts only the listed names"))
}

impl Cli {
    pub fn run(self) -> ExitCode {
        match self.command {
            Command::Validate(args) => validate::run(args),
            Command::Plan(args) => plan::run(args),
            Command::Bench(args) => bench::run(args),
            Command::Convert(args) => convert::run(args),
            Command::Check(args) => check::run(args),
            Command::Compare(args) => compare::run(args),
            Command::BenchRrt(args) => bench_rrt::run(args),
            Command::BenchCcbs(args) => bench_ccbs::run(args),
            Command::Simulate(args) => simulate::run(*args),
            Command::ExportReal(args) => export_real::run(args),
            Command::BenchRollout(args) => bench_rollout::run(args),
            Command::Nmpc(args) => nmpc::run(args),
        }
    }
}
