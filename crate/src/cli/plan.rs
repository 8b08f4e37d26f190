//! `planlab plan`: plan a scenario and write cbs_output.yaml.

use super::continuous_args::ContinuousArgs;
use super::files::{load_scenario, report_problems, write_text};
use super::planning::{Choice, PlanningArgs};
use planlab::continuous::ContinuousAlgo;
use planlab::io;
use planlab::plan::Plan;
use planlab::scenario::Scenario;
use planlab::search::outcome::Outcome;
use serde_yaml::{Mapping, Value};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Plan every robot (start → fetch points → goal) and write the schedule the lab scripts read,
/// with `cost` (Σ path lengths counting the start) and a `statistics` section.
#[derive(clap::Args)]
#[command(after_help = "Examples (from the repository's folder):\n  \
    planlab plan static/scenarios/final_challenge.yaml -o cbs_output.yaml\n  \
    planlab plan static/scenarios/room_four_robots.yaml --algo cbs-staged -o staged.yaml\n  \
    planlab plan static/scenarios/room_four_robots.yaml --algo prioritised --time-limit 5 -o -\n  \
    planlab plan static/scenarios/final_challenge.yaml --algo hybrid --seed 7 --radius 0.2 \
    -o cbs_output_rrt.yaml")]
pub struct Args {
    /// The scenario (or its map, with --agents).
    pub env: PathBuf,
    /// An agents file whose robots are placed on ENV's map.
    #[arg(long, value_name = "AGENTS_FILE")]
    pub agents: Option<PathBuf>,
    #[command(flatten)]
    pub planning: PlanningArgs,
    #[command(flatten)]
    pub continuous: ContinuousArgs,
    /// Where to write the plan (`-` for standard output).
    #[arg(short, long, default_value = "cbs_output.yaml")]
    pub output: PathBuf,
}

pub fn run(args: Args) -> ExitCode {
    let scenario = match load_scenario(&args.env, args.agents.as_deref()) {
        Ok(s) => s,
        Err(problems) => return report_problems(&problems),
    };
    if let Choice::Continuous(algo) = args.planning.choice() {
        return plan_continuous(&args, &scenario, &algo);
    }
    let (outcome, took) = match args.planning.run(&scenario) {
        Ok(r) => r,
        Err(problems) => return report_problems(&problems),
    };
    let solution = match outcome {
        Outcome::Solved(s) => s,
        other => {
            return report_problems(&[format!("{}: {}", args.env.display(), other.describe())])
        }
    };
    let st = &solution.statistics;
    let stats = io::grid_statistics(&algorithm_name(&args), st, took.as_secs_f64());
    if let Err(e) = write(&args, &solution.plan, stats) {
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

fn algorithm_name(args: &Args) -> String {
    use clap::ValueEnum;
    args.planning
        .algo
        .to_possible_value()
        .map_or_else(String::new, |v| v.get_name().to_owned())
}

/// Writes the plan with its statistics section.
fn write(args: &Args, plan: &Plan, stats: (&str, Value)) -> Result<(), String> {
    let text = io::write_plan(plan, &[stats]);
    write_text(&args.output, &text)
}

/// The RRT family: float waypoints, one per time step, robots as disks of `--radius`.
fn plan_continuous(args: &Args, scenario: &Scenario, algo: &ContinuousAlgo) -> ExitCode {
    let params = match args.continuous.checked_params() {
        Ok(p) => p,
        Err(problems) => return report_problems(&problems),
    };
    let clock = Instant::now();
    let limit = args.planning.limit();
    let mut keep_going = || clock.elapsed() < limit;
    let seed = args.planning.seed;
    let (plan, st) =
        match planlab::continuous::plan_within(scenario, algo, &params, seed, &mut keep_going) {
            Ok(r) => r,
            Err(failure) => {
                return report_problems(&[format!("{}: {failure}", args.env.display())])
            }
        };
    let took = clock.elapsed().as_secs_f64();
    let mut stats = Mapping::new();
    let mut put = |k: &str, v: Value| {
        stats.insert(Value::String(k.into()), v);
    };
    put("algorithm", Value::String(algorithm_name(args)));
    put("seed", args.planning.seed.into());
    put("radius", params.radius.into());
    put("path_length", st.path_length.into());
    put("turning_rad", st.turning.into());
    put("lab_cost", plan.lab_cost().into());
    put("makespan", plan.makespan().into());
    put("samples", st.samples.into());
    put("tree_nodes", st.nodes.into());
    put("cbs_nodes", st.cbs_nodes.into());
    put("runtime_s", took.into());
    if let Err(e) = write(args, &plan, ("statistics", Value::Mapping(stats))) {
        return report_problems(&[e]);
    }
    if args.output != std::path::Path::new("-") {
        eprintln!(
            "{}: cost {}, path length {:.3}, makespan {}, {} samples, {:.3} s",
            args.output.display(),
            plan.lab_cost(),
            st.path_length,
            plan.makespan(),
            st.samples,
            took
        );
    }
    ExitCode::SUCCESS
}
