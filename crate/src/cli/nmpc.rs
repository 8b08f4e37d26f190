//! `planlab nmpc`: drive every robot with NMPC along a plan (or, as the seed did, straight at
//! its next stop) and report who reached the goal when, collisions, the score and how long
//! the solver took.

use super::files::{finish, load_scenario, located, read_text};
use super::numbers::{whole, CELL_METRES, SIMULATED_SECONDS, STEP_SECONDS, TICK_SECONDS};
use super::planning::PlanningArgs;
use clap::ValueEnum;
use planlab::io;
use planlab::nmpc::controller::MAX_HORIZON;
use planlab::nmpc::controller::{NmpcController, NmpcReport, NmpcSettings};
use planlab::nmpc::reference::ReferenceMode;
use planlab::plan::Plan;
use planlab::robot::collision::World;
use planlab::robot::preset::RobotPreset;
use planlab::scenario::Scenario;
use planlab::search::outcome::Outcome;
use planlab::stepper::{Step, Stepper};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Reference {
    /// Track the plan's timed path (through its fetch points).
    Plan,
    /// The seed's setup: head straight for the next fetch point or goal.
    Straight,
}

/// Drive the robots with model-predictive control and score the run.
#[derive(clap::Args)]
#[command(after_help = "Examples (from the repository's folder):\n  \
    planlab nmpc static/scenarios/final_challenge.yaml\n  \
    planlab nmpc static/scenarios/final_challenge.yaml --algo prioritised\n  \
    planlab nmpc static/scenarios/final_challenge.yaml --reference straight --horizon 4 --max-time 60\n  \
    planlab plan static/scenarios/final_challenge.yaml -o cbs_output.yaml\n  \
    planlab nmpc static/scenarios/final_challenge.yaml cbs_output.yaml --horizon 50 --json")]
pub struct Args {
    /// The scenario (env.yaml with fetch points; make one from a two-stage pair with
    /// `planlab convert --stages`).
    pub env: PathBuf,
    /// The plan to follow (cbs_output.yaml). Without it, plan mode plans the scenario first
    /// with --algo (CBS by default: start → fetch points → goal for every robot, jointly).
    pub plan: Option<PathBuf>,
    /// Steps in the prediction horizon.
    #[arg(long, default_value_t = 20, value_parser = whole(1..=MAX_HORIZON))]
    pub horizon: usize,
    /// What the robots track.
    #[arg(long, value_enum, default_value_t = Reference::Plan)]
    reference: Reference,
    /// Control tick and horizon step, seconds (0.001 ≤ DT ≤ 1).
    #[arg(long, default_value_t = 0.1, value_parser = TICK_SECONDS.parser())]
    pub dt: f64,
    /// Solver iterations per robot per tick, at most.
    #[arg(long, default_value_t = NmpcSettings::default().max_iterations,
          value_parser = whole(1usize..=1000))]
    pub iterations: usize,
    /// Seconds per plan time step [default: the plan's longest one-step move takes 1.25 × its
    /// time at full speed; 5.7 s per cell for a grid plan].
    #[arg(long, value_parser = STEP_SECONDS.parser())]
    pub seconds_per_step: Option<f64>,
    /// The robots: body radius and the speed and turn-rate limits NMPC plans within.
    #[arg(long, value_parser = super::preset_arg::parser(), default_value = "burger-sim")]
    pub preset: RobotPreset,
    /// Metres per grid cell (0.001 ≤ M ≤ 10) [default: the preset's arena].
    #[arg(long, value_parser = CELL_METRES.parser())]
    pub cell_size: Option<f64>,
    /// Stop the run after this many simulated seconds [default: twice the longest
    /// reference plus a minute].
    #[arg(long, value_name = "S", value_parser = SIMULATED_SECONDS.parser())]
    pub max_time: Option<f64>,
    /// How to plan when no PLAN is given.
    #[command(flatten)]
    pub planning: PlanningArgs,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> ExitCode {
    finish(run_checked(&args))
}

/// Solve time per robot per control step (ms): mean and max over the run.
struct SolveTimes {
    mean: f64,
    max: f64,
}

fn run_checked(args: &Args) -> Result<(), Vec<String>> {
    let scenario = load_scenario(&args.env, None)?;
    let plan = match &args.plan {
        Some(path) => Some(load_plan(path, &scenario)?),
        None => None,
    };
    let reference = match args.reference {
        Reference::Plan => ReferenceMode::Plan,
        Reference::Straight => ReferenceMode::Straight,
    };
    let plan = match plan {
        None if reference == ReferenceMode::Plan => Some(
            plan_scenario(&args.planning, &scenario).map_err(|problems| {
                let env = args.env.display();
                problems
                    .iter()
                    .map(|p| format!("{env}: {p}"))
                    .collect::<Vec<_>>()
            })?,
        ),
        given => given,
    };
    let settings = NmpcSettings {
        reference,
        horizon: args.horizon,
        dt: args.dt,
        max_iterations: args.iterations,
        seconds_per_step: args.seconds_per_step,
        time_limit_s: args.max_time,
        ..NmpcSettings::default()
    };
    let cell_size = args
        .cell_size
        .unwrap_or(args.preset.parameters().cell_size_m);
    let world = World::new(scenario.grid.clone(), cell_size)
        .map_err(|e| vec![format!("--cell-size: {e}")])?;
    let mut controller = NmpcController::new(
        &scenario,
        world,
        plan.as_ref(),
        args.preset.parameters().robot,
        settings,
    )
    .map_err(|e| {
        let source = args.plan.as_ref().unwrap_or(&args.env).display();
        e.0.iter()
            .map(|p| format!("{source}: {p}"))
            .collect::<Vec<_>>()
    })?;
    let robots = scenario.agents.len() as f64;
    let (mut total_ms, mut max_ms, mut ticks) = (0.0f64, 0.0f64, 0u64);
    let report = loop {
        let start = Instant::now();
        let step = controller.step();
        let per_robot_ms = start.elapsed().as_secs_f64() * 1e3 / robots;
        match step {
            Step::Finished(report) => break report,
            Step::Working(_) => {
                total_ms += per_robot_ms;
                max_ms = max_ms.max(per_robot_ms);
                ticks += 1;
            }
        }
    };
    let times = SolveTimes {
        mean: if ticks > 0 {
            total_ms / ticks as f64
        } else {
            0.0
        },
        max: max_ms,
    };
    if args.json {
        println!("{}", as_json(&report, &times));
    } else {
        print!("{}", as_text(&report, &controller, &times));
    }
    Ok(())
}

/// The plan to follow when none is given, from the planner the user chose.
fn plan_scenario(planning: &PlanningArgs, scenario: &Scenario) -> Result<Plan, Vec<String>> {
    match planning.run(scenario)? {
        (Outcome::Solved(solution), _) => Ok(solution.plan),
        (other, _) => Err(vec![format!(
            "planning the scenario: {}; give a PLAN file",
            other.describe()
        )]),
    }
}

/// The plan to follow; a waypoint off the scenario's map is refused at its place.
fn load_plan(path: &Path, scenario: &Scenario) -> Result<Plan, Vec<String>> {
    let text = read_text(path).map_err(|e| vec![e])?;
    let plan = io::read_plan(&text).map_err(|e| vec![located(path, e)])?;
    io::check_plan_on_map(&plan, &scenario.grid).map_err(|e| vec![located(path, e)])?;
    Ok(plan)
}

fn as_json(report: &NmpcReport, times: &SolveTimes) -> serde_json::Value {
    json!({
        "score_s": report.score.total_s,
        "robots": report.robots,
        "collisions": report.collisions,
        "solve_ms": {"mean": times.mean, "max": times.max},
    })
}

fn as_text(report: &NmpcReport, controller: &NmpcController, times: &SolveTimes) -> String {
    let s = controller.settings();
    let mut out = format!(
        "NMPC, {} reference, horizon {} × {} s, at most {} iterations per tick\n",
        match report.reference {
            ReferenceMode::Plan => "plan",
            ReferenceMode::Straight => "straight-line",
        },
        s.horizon,
        s.dt,
        s.max_iterations
    );
    let cell = controller.world().cell_size_m();
    for robot in controller.robots() {
        let fetch = format!(
            "fetch points {}/{}",
            robot.fetch_visited(),
            robot.fetch_total()
        );
        let line = match robot.finish_time_s() {
            Some(t) => format!("robot {}: at its goal at {t:.1} s ({fetch})", robot.name()),
            None => {
                let p = robot.pose();
                format!(
                    "robot {}: did not finish ({fetch}); at ({:.2}, {:.2}) when the run ended",
                    robot.name(),
                    p.x / cell,
                    p.y / cell
                )
            }
        };
        out.push_str(&line);
        out.push('\n');
    }
    if report.collisions.is_empty() {
        out.push_str("collisions: none\n");
    } else {
        for c in &report.collisions {
            let who: Vec<String> = c.who.iter().map(|n| n.to_string()).collect();
            out.push_str(&format!(
                "collision: {} {} at {:.1} s near ({:.2}, {:.2})\n",
                match c.kind {
                    planlab::robot::collision::CollisionKind::Wall => "wall,",
                    planlab::robot::collision::CollisionKind::Robot => "robots",
                },
                who.join(" and "),
                c.time_s,
                c.x,
                c.y
            ));
        }
    }
    match report.score.total_s {
        Some(score) => out.push_str(&format!(
            "score: {score:.1} s ({} wall, {} robot collisions)\n",
            report.score.wall_collisions, report.score.robot_collisions
        )),
        None => out.push_str(&format!(
            "score: none (not every robot finished by {:.1} s)\n",
            report.end_time_s
        )),
    }
    out.push_str(&format!(
        "solve time per robot per step: mean {:.3} ms, max {:.3} ms\n",
        times.mean, times.max
    ));
    out
}
