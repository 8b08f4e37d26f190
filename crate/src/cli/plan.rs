//! `planlab plan`: plan a scenario and write cbs_output.yaml.

use super::continuous_args::ContinuousArgs;
use super::files::{load_scenario, report_problems, write_text};
use super::planning::PlanningArgs;
use planlab::check::check_grid_plan;
use planlab::continuous::ContinuousAlgo;
use planlab::io;
use planlab::plan::Plan;
use planlab::planner_choice::Family;
use planlab::robot::collision::{CollisionKind, World};
use planlab::robot::preset::RobotPreset;
use planlab::robot::rollout::Rollout;
use planlab::scenario::Scenario;
use planlab::search::outcome::Outcome;
use planlab::stepper::Stepper;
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
    planlab plan static/scenarios/final_challenge.yaml --algo hybrid --radius 0.2 \
    -o cbs_output_rrt.yaml\n  \
    planlab plan static/scenarios/final_challenge.yaml --algo cbs-rrt-star \
    --preset pybullet-course -o cbs_output_rrt.yaml")]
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
    /// Sampling planners: plan for these robots (the default --radius is the preset's
    /// footprint + tracking margin) and roll the plan out with them afterwards, reporting
    /// any contact.
    #[arg(long, value_parser = super::preset_arg::parser())]
    pub preset: Option<RobotPreset>,
    /// Where to write the plan (`-` for standard output).
    #[arg(short, long, default_value = "cbs_output.yaml")]
    pub output: PathBuf,
}

pub fn run(args: Args) -> ExitCode {
    let scenario = match load_scenario(&args.env, args.agents.as_deref()) {
        Ok(s) => s,
        Err(problems) => return report_problems(&problems),
    };
    if let Family::Continuous(algo) = args.planning.choice() {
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
    let stats = io::grid_statistics(algorithm_name(&args), st, took.as_secs_f64());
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
    report_violations(&args, &scenario, &solution.plan)
}

/// The independent grid check of what was written: a plan with conflicts is written (the user
/// may want to look at it) but never reported as a success. `cbs-staged` is the planner that
/// meets this by design: each stage is conflict-free on its own, the seams need not be.
fn report_violations(args: &Args, scenario: &Scenario, plan: &Plan) -> ExitCode {
    let violations = check_grid_plan(scenario, plan);
    if violations.is_empty() {
        return ExitCode::SUCCESS;
    }
    eprintln!(
        "{}: the plan was written, but the independent check finds {} problem(s):",
        args.output.display(),
        violations.len()
    );
    for v in &violations {
        eprintln!("  {v}");
    }
    if algorithm_name(args) == "cbs-staged" {
        eprintln!(
            "cbs-staged plans each stage on its own, so robots can meet where one stage ends \
             and the next begins; --algo cbs plans all stages together"
        );
    }
    ExitCode::FAILURE
}

fn algorithm_name(args: &Args) -> &'static str {
    args.planning.algo.name()
}

/// Writes the plan with its statistics section.
fn write(args: &Args, plan: &Plan, stats: (&str, Value)) -> Result<(), String> {
    let text = io::write_plan(plan, &[stats]);
    write_text(&args.output, &text)
}

/// The RRT family: float waypoints, one per time step, robots as disks of `--radius`.
fn plan_continuous(args: &Args, scenario: &Scenario, algo: &ContinuousAlgo) -> ExitCode {
    let mut continuous = args.continuous.clone();
    if let (None, Some(preset)) = (continuous.radius, args.preset) {
        continuous.radius = Some(preset.planning_radius_cells());
    }
    let params = match continuous.checked_params() {
        Ok(p) => p,
        Err(mut problems) => {
            if let (None, Some(preset)) = (args.continuous.radius, args.preset) {
                problems.push(format!(
                    "--preset {preset}: its planning radius is {:.3} m = {:.2} cells of {:.3} m; \
                     give --radius to plan with less clearance",
                    preset.planning_radius_m(),
                    preset.planning_radius_cells(),
                    preset.parameters().cell_size_m
                ));
            }
            return report_problems(&problems);
        }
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
    put("algorithm", Value::String(algorithm_name(args).to_owned()));
    put("seed", args.planning.seed.into());
    put("radius", params.radius.into());
    put("path_length", st.path_length.into());
    put("turning_rad", st.turning.into());
    put("lab_cost", plan.lab_cost().into());
    put("makespan", plan.makespan().into());
    put("samples", st.samples.into());
    put("tree_nodes", st.nodes.into());
    put("cbs_nodes", st.cbs_nodes.into());
    put("runtime_s", io::rounded_seconds(took));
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
    // The geometric plan's clearance is not the robot's (the follower cuts corners): drive
    // it with the chosen preset, or the default one, and report every contact.
    match args.preset {
        Some(preset) => roll_out_with(preset, scenario, &plan),
        None => {
            let checked = roll_out_with(DEFAULT_PRESET, scenario, &plan);
            if checked != ExitCode::SUCCESS {
                eprintln!(
                    "(no --preset was given, so the check used {DEFAULT_PRESET}; plan with \
                     --preset {DEFAULT_PRESET} for the clearance its follower needs: radius \
                     {:.2} cells)",
                    DEFAULT_PRESET.planning_radius_cells()
                );
            }
            ExitCode::SUCCESS
        }
    }
}

/// The robots a continuous plan is checked with when `--preset` is not given (`simulate`'s
/// default too).
const DEFAULT_PRESET: RobotPreset = RobotPreset::PybulletCourse;

/// The continuous plan driven by the preset's robots: every contact reported on stderr (the
/// plan is written either way; contacts make the exit status 1 so scripts notice).
fn roll_out_with(preset: RobotPreset, scenario: &Scenario, plan: &Plan) -> ExitCode {
    let world = match World::new(scenario.grid.clone(), preset.parameters().cell_size_m) {
        Ok(w) => w,
        Err(e) => return report_problems(&[e]),
    };
    let report = match Rollout::new(world, plan, preset.rollout_config()) {
        Ok(mut r) => r.run_to_end(),
        Err(e) => {
            let problems: Vec<String> = e.0.iter().map(|p| p.to_string()).collect();
            return report_problems(&problems);
        }
    };
    let unfinished: Vec<String> = report
        .robots
        .iter()
        .filter(|r| !r.finished)
        .map(|r| r.name.to_string())
        .collect();
    for c in &report.collisions {
        let who: Vec<String> = c.who.iter().map(|n| n.to_string()).collect();
        eprintln!(
            "rolled out with {preset}: {} contact at {:.1} s, robot(s) {}, at ({:.2}, {:.2})",
            match c.kind {
                CollisionKind::Wall => "wall",
                CollisionKind::Robot => "robot–robot",
            },
            c.time_s,
            who.join(" and "),
            c.x,
            c.y
        );
    }
    if !unfinished.is_empty() {
        eprintln!(
            "rolled out with {preset}: robot(s) {} did not finish",
            unfinished.join(", ")
        );
    }
    if report.collisions.is_empty() && unfinished.is_empty() {
        eprintln!(
            "rolled out with {preset}: no contact, last robot at its goal at {:.1} s",
            report.score.finish_time_s.unwrap_or(report.end_time_s)
        );
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
