//! `planlab plan`: plan a scenario and write cbs_output.yaml.

use super::files::{load_scenario, report_problems, write_text};
use super::planning::PlanningArgs;
use planlab::io;
use planlab::search::outcome::Outcome;
use serde_yaml::{Mapping, Value};
use std::path::PathBuf;
use std::process::ExitCode;

/// Plan every robot (start → fetch points → goal) and write the schedule the lab scripts read,
/// with `cost` (Σ path lengths counting the start) and a `statistics` section.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  \
    planlab plan env.yaml -o cbs_output.yaml\n  \
    planlab plan map.yaml --agents actors.yaml --algo cbs-staged -o staged.yaml\n  \
    planlab plan big.yaml --algo prioritised --time-limit 5 -o -")]
pub struct Args {
    /// The scenario (or its map, with --agents).
    pub env: PathBuf,
    /// An agents file whose robots are placed on ENV's map.
    #[arg(long, value_name = "AGENTS_FILE")]
    pub agents: Option<PathBuf>,
    #[command(flatten)]
    pub planning: PlanningArgs,
    /// Where to write the plan (`-` for standard output).
    #[arg(short, long, default_value = "cbs_output.yaml")]
    pub output: PathBuf,
}

pub fn run(args: Args) -> ExitCode {
    let scenario = match load_scenario(&args.env, args.agents.as_deref()) {
        Ok(s) => s,
        Err(problems) => return report_problems(&problems),
    };
    let (outcome, took) = match args.planning.run(&scenario) {
        Ok(r) => r,
        Err(problems) => return report_problems(&problems),
    };
    let solution = match outcome {
        Outcome::Solved(s) => s,
        other => {
            eprintln!("{}: {}", args.env.display(), other.describe());
            return ExitCode::FAILURE;
        }
    };
    let st = &solution.statistics;
    let mut stats = Mapping::new();
    let mut put = |k: &str, v: Value| {
        stats.insert(Value::String(k.into()), v);
    };
    put(
        "algorithm",
        Value::String(args.planning.algorithm().name().into()),
    );
    put("sum_of_costs", st.sum_of_costs.into());
    put("lab_cost", st.lab_cost.into());
    put("makespan", st.makespan.into());
    put("high_level_expanded", st.high_level_expanded.into());
    put("high_level_generated", st.high_level_generated.into());
    put("low_level_expanded", st.low_level_expanded.into());
    put("runtime_s", took.as_secs_f64().into());
    let text = io::write_plan(&solution.plan, &[("statistics", Value::Mapping(stats))]);
    if let Err(e) = write_text(&args.output, &text) {
        return report_problems(&[e]);
    }
    if args.output != std::path::Path::new("-") {
        eprintln!(
            "{}: cost {}, sum of costs {}, makespan {}, {} high-level / {} low-level expansions, {:.3} s",
            args.output.display(),
            st.lab_cost,
            st.sum_of_costs,
            st.makespan,
            st.high_level_expanded,
            st.low_level_expanded,
            took.as_secs_f64()
        );
    }
    ExitCode::SUCCESS
}
