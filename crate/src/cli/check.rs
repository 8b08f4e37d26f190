//! `planlab check`: the plan validator, sharing no code with the planners.

use super::files::{load_scenario, located, read_text, report_problems};
use super::numbers::RADIUS_CELLS;
use planlab::check::{check_continuous_plan, check_grid_plan};
use planlab::io;
use planlab::plan::Coords;
use std::path::PathBuf;
use std::process::ExitCode;

/// Check a plan (cbs_output.yaml) against its scenario and print every violation.
///
/// Grid plans (integer x, y) are checked by the lab's rules: one waypoint per time step from
/// t = 0, moves to a neighbouring cell or waits, no obstacles, start and goal right, fetch
/// points in order, no two robots in one cell at once and no swaps; robots stay on their goal
/// after their path ends. Continuous plans (float x, y, RRT family) are checked in continuous
/// time for robots that are disks of radius R: no robot closer than R to a wall, no two robots
/// closer than 2R at any time. A grid plan given --radius gets both checks.
#[derive(clap::Args)]
#[command(after_help = "Examples (from the repository's folder):\n  \
    planlab plan static/scenarios/final_challenge.yaml -o cbs_output.yaml\n  \
    planlab check static/scenarios/final_challenge.yaml cbs_output.yaml\n  \
    planlab check static/scenarios/final_challenge.yaml cbs_output.yaml --radius 0.2")]
pub struct Args {
    /// The scenario the plan is for (or its map, with --agents).
    pub env: PathBuf,
    /// The plan: a cbs_output.yaml schedule.
    pub plan: PathBuf,
    /// An agents file (actors.yaml) whose robots are placed on ENV's map.
    #[arg(long, value_name = "AGENTS_FILE")]
    pub agents: Option<PathBuf>,
    /// Robot radius in cells for the continuous-time check [default: 0.2 for continuous plans].
    #[arg(long, value_name = "R", value_parser = RADIUS_CELLS.parser())]
    pub radius: Option<f64>,
}

pub fn run(args: Args) -> ExitCode {
    let scenario = match load_scenario(&args.env, args.agents.as_deref()) {
        Ok(s) => s,
        Err(problems) => return report_problems(&problems),
    };
    let plan = match read_text(&args.plan)
        .and_then(|text| io::read_plan(&text).map_err(|e| located(&args.plan, e)))
    {
        Ok(p) => p,
        Err(e) => return report_problems(&[e]),
    };
    let mut violations = Vec::new();
    if plan.coords == Coords::Grid {
        violations.extend(check_grid_plan(&scenario, &plan));
    }
    let radius = match (plan.coords, args.radius) {
        (_, Some(r)) => Some(r),
        (Coords::Continuous, None) => Some(0.2),
        (Coords::Grid, None) => None,
    };
    if let Some(r) = radius {
        violations.extend(check_continuous_plan(&scenario, &plan, r));
    }
    let shown = args.plan.display();
    if violations.is_empty() {
        println!(
            "{shown}: ok: {} robots, makespan {}, cost {}{}",
            plan.agents.len(),
            plan.makespan(),
            plan.lab_cost(),
            radius.map_or(String::new(), |r| format!(", clear at radius {r}"))
        );
        ExitCode::SUCCESS
    } else {
        let lines: Vec<String> = violations.iter().map(|v| format!("{shown}: {v}")).collect();
        report_problems(&lines)
    }
}
