//! `planlab simulate`: drive a plan with the lab's waypoint follower and report what the
//! robots would really do — finish times, collisions, the challenge score — and with `--fix`
//! the holds that remove robot–robot collisions.

use super::files::{finish, located, read_text as read, write_text};
use super::numbers::{
    CELL_METRES, GAIN, LATENCY_SECONDS, METRES, NOISE_METRES, NOISE_RADIANS, PID_GAIN,
    SIMULATED_SECONDS, SPEED, STEP_SECONDS, TICK_SECONDS,
};
use planlab::io;
use planlab::plan::Plan;
use planlab::robot::arena::{parse_markers, Arena};
use planlab::robot::collision::{Collision, CollisionKind, World};
use planlab::robot::controller::{Disturbance, FollowerLaw, PidGains};
use planlab::robot::fix::{self, FixGoal, FixOptions};
use planlab::robot::preset::RobotPreset;
use planlab::robot::rollout::{join_stages, Hold, Mode, Rollout, RolloutConfig, RolloutReport};
use planlab::stepper::Stepper;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ModeArg {
    /// Each robot follows its waypoints ignoring t (what the lab's script does).
    Async,
    /// A robot does not leave waypoint k before t_k × --step-seconds.
    Timed,
    /// A robot enters a cell only after every robot planned there earlier has left it.
    Dependency,
    /// All three, one after the other.
    All,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FixGoalArg {
    /// The shortest hold that removes each collision.
    Shortest,
    /// The hold after which the last robot reaches its goal soonest.
    EarliestFinish,
}

/// Roll a plan out with the lab's P+D waypoint follower and score it like the challenge.
#[derive(clap::Args)]
#[command(after_help = "Examples (from the repository's folder):\n  \
    planlab plan static/scenarios/final_challenge.yaml -o cbs_output.yaml\n  \
    planlab simulate static/scenarios/final_challenge.yaml cbs_output.yaml --mode all\n  \
    planlab simulate static/scenarios/final_challenge.yaml cbs_output.yaml --fix -o fixed.yaml\n  \
    planlab simulate static/scenarios/final_challenge.yaml cbs_output.yaml \
    --markers examples/markers.yaml --preset turtlebot3-lab --json")]
pub struct Args {
    /// Scenario or map file (env.yaml); only its map is used.
    pub env: PathBuf,
    /// Schedule file(s) (cbs_output.yaml). Several are joined per robot as stages, as the
    /// lab's script appends cbs_output_fetch_1.yaml and cbs_output_fetch_2.yaml. Holds
    /// written by --fix (key `holds`) are applied.
    #[arg(required = true, num_args = 1..)]
    pub plan: Vec<PathBuf>,
    #[arg(long, value_enum, default_value = "async")]
    pub mode: ModeArg,
    /// Seconds per plan step in timed mode [default: 1.25 × cell size / linear cap].
    #[arg(long, value_parser = STEP_SECONDS.parser())]
    pub step_seconds: Option<f64>,
    /// The robots and their follower: sets every parameter below that is not given.
    #[arg(long, value_parser = super::preset_arg::parser(), default_value = "pybullet-course")]
    pub preset: RobotPreset,
    /// Sim law (pybullet-*, burger-sim): K1 in linear = K1·cos θ (m/s).
    #[arg(long, value_parser = GAIN.parser())]
    pub k1: Option<f64>,
    /// Sim law: K2 in angular = K2·θ (1/s).
    #[arg(long, value_parser = GAIN.parser())]
    pub k2: Option<f64>,
    /// Real law (turtlebot3-lab, burger-real): k in linear = k·d·cos θ (1/s).
    #[arg(long, value_parser = GAIN.parser())]
    pub k_linear: Option<f64>,
    /// Real law: k_θ in angular = k_θ·θ (1/s).
    #[arg(long, value_parser = GAIN.parser())]
    pub k_angular: Option<f64>,
    /// PID law (burger-pid): gains on the distance, as KP,KI,KD.
    #[arg(long, value_parser = parse_gains)]
    pub pid_linear: Option<PidGains>,
    /// PID law: gains on the heading error, as KP,KI,KD.
    #[arg(long, value_parser = parse_gains)]
    pub pid_angular: Option<PidGains>,
    /// Cap on the commanded forward speed (m/s).
    #[arg(long, value_parser = SPEED.parser())]
    pub max_linear: Option<f64>,
    /// Cap on the commanded turn rate (rad/s).
    #[arg(long, value_parser = SPEED.parser())]
    pub max_angular: Option<f64>,
    /// A waypoint counts as reached within this distance (m; the square's half-width for
    /// the presets that test a square).
    #[arg(long, value_parser = METRES.parser())]
    pub tolerance: Option<f64>,
    /// Robot footprint radius (m).
    #[arg(long, value_parser = METRES.parser())]
    pub radius: Option<f64>,
    /// Metres per cell [default: the preset's arena (1 m in PyBullet, 1/11 m in the lab)].
    #[arg(long, value_parser = CELL_METRES.parser(), conflicts_with = "markers")]
    pub cell_size: Option<f64>,
    /// Corner-marker file: run on the real arena, every point mapped through the markers'
    /// homography (skewed marker sets too); needs a preset whose walls are drawn only.
    #[arg(long)]
    pub markers: Option<PathBuf>,
    /// Control tick (s) [default: the preset's, 1/240 s in PyBullet, 0.05 s on ROS].
    #[arg(long, value_parser = TICK_SECONDS.parser())]
    pub dt: Option<f64>,
    /// Stop after this much simulated time (s) [default: generous, from the plan].
    #[arg(long, value_parser = SIMULATED_SECONDS.parser())]
    pub time_limit: Option<f64>,
    /// Noise on the sensed position (m, standard deviation per axis).
    #[arg(long, default_value_t = 0.0, value_parser = NOISE_METRES.parser())]
    pub noise_position: f64,
    /// Noise on the sensed heading (rad, standard deviation).
    #[arg(long, default_value_t = 0.0, value_parser = NOISE_RADIANS.parser())]
    pub noise_heading: f64,
    /// Delay between deciding and applying a command (s) [default: the preset's, one pose
    /// frame (0.05) for turtlebot3-lab, else 0].
    #[arg(long, value_parser = LATENCY_SECONDS.parser())]
    pub latency: Option<f64>,
    /// Seed for the noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Search the shortest holds that make the async rollout free of robot–robot
    /// collisions, print them as advice and (with -o) write them.
    #[arg(long)]
    pub fix: bool,
    /// With --fix: which holds count as smallest.
    #[arg(long, value_enum, default_value = "shortest")]
    pub fix_goal: FixGoalArg,
    /// With --fix: write the (joined) plan with the holds under the extra key `holds`.
    #[arg(short, long, requires = "fix")]
    pub output: Option<PathBuf>,
    /// Print one JSON object per mode instead of text.
    #[arg(long)]
    pub json: bool,
}

fn parse_gains(text: &str) -> Result<PidGains, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [kp, ki, kd] = parts[..] else {
        return Err(format!("expected KP,KI,KD (three numbers), got {text:?}"));
    };
    let num = |s: &str| PID_GAIN.parse(s).map_err(|e| format!("{e} in {text:?}"));
    Ok(PidGains {
        kp: num(kp)?,
        ki: num(ki)?,
        kd: num(kd)?,
    })
}

/// The map, the joined plan and the holds already written into the plan files. A plan with
/// a waypoint off the map is refused at that waypoint.
pub(crate) fn load(
    env: &Path,
    plans: &[PathBuf],
) -> Result<(planlab::grid::Grid, Plan, Vec<Hold>), String> {
    let grid = io::read_map(&read(env)?).map_err(|e| located(env, e))?;
    let mut stages = Vec::new();
    let mut holds = Vec::new();
    for path in plans {
        let text = read(path)?;
        let stage = io::read_plan(&text).map_err(|e| located(path, e))?;
        io::check_plan_on_map(&stage, &grid).map_err(|e| located(path, e))?;
        stages.push(stage);
        holds.extend(fix::holds_from_yaml(&text).map_err(|e| format!("{}: {e}", path.display()))?);
    }
    let plan = join_stages(&stages).map_err(|e| e.to_string())?;
    Ok((grid, plan, holds))
}

/// Where the plan runs: on the real arena of a marker file (through its homography), or at
/// a cell size (given, else the preset's).
fn world(args: &Args, grid: planlab::grid::Grid) -> Result<World, String> {
    match (&args.markers, args.cell_size) {
        (Some(path), _) => {
            let (real, sim) =
                parse_markers(&read(path)?).map_err(|e| format!("{}: {e}", path.display()))?;
            let arena = Arena::new(real, sim).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(World::on_arena(grid, arena))
        }
        (None, s) => World::new(grid, s.unwrap_or(args.preset.parameters().cell_size_m)),
    }
}

/// The preset's configuration with every option given on the command line applied.
fn config(args: &Args, cell_size_m: f64, holds: Vec<Hold>) -> Result<RolloutConfig, String> {
    let mut c = args.preset.rollout_config();
    let wrong_law = |flags: &str, law: &str| {
        format!(
            "{flags} set the {law} law's gains, but preset {} uses another law",
            args.preset
        )
    };
    match &mut c.controller.law {
        FollowerLaw::Sim { k1, k2 } => {
            *k1 = args.k1.unwrap_or(*k1);
            *k2 = args.k2.unwrap_or(*k2);
        }
        FollowerLaw::Real {
            k_linear,
            k_angular,
        } => {
            *k_linear = args.k_linear.unwrap_or(*k_linear);
            *k_angular = args.k_angular.unwrap_or(*k_angular);
        }
        FollowerLaw::Pid { linear, angular } => {
            *linear = args.pid_linear.unwrap_or(*linear);
            *angular = args.pid_angular.unwrap_or(*angular);
        }
    }
    let law = c.controller.law;
    if !matches!(law, FollowerLaw::Sim { .. }) && (args.k1.is_some() || args.k2.is_some()) {
        return Err(wrong_law("--k1/--k2", "sim"));
    }
    if !matches!(law, FollowerLaw::Real { .. })
        && (args.k_linear.is_some() || args.k_angular.is_some())
    {
        return Err(wrong_law("--k-linear/--k-angular", "real"));
    }
    if !matches!(law, FollowerLaw::Pid { .. })
        && (args.pid_linear.is_some() || args.pid_angular.is_some())
    {
        return Err(wrong_law("--pid-linear/--pid-angular", "PID"));
    }
    let ctl = &mut c.controller;
    ctl.max_linear = args.max_linear.unwrap_or(ctl.max_linear);
    ctl.max_angular = args.max_angular.unwrap_or(ctl.max_angular);
    ctl.tolerance_m = args.tolerance.unwrap_or(ctl.tolerance_m);
    ctl.disturbance = Disturbance {
        position_sigma_m: args.noise_position,
        heading_sigma_rad: args.noise_heading,
        latency_s: args.latency.unwrap_or(ctl.disturbance.latency_s),
        seed: args.seed,
    };
    c.robot.radius_m = args.radius.unwrap_or(c.robot.radius_m);
    c.dt = args.dt.unwrap_or(c.dt);
    c.time_limit_s = args.time_limit;
    c.holds = holds;
    let step = args
        .step_seconds
        .unwrap_or_else(|| c.default_seconds_per_step(cell_size_m));
    c.mode = Mode::Timed {
        seconds_per_step: step,
    };
    Ok(c)
}

fn modes(arg: ModeArg, timed: Mode) -> Vec<Mode> {
    match arg {
        ModeArg::Async => vec![Mode::Async],
        ModeArg::Timed => vec![timed],
        ModeArg::Dependency => vec![Mode::Dependency],
        ModeArg::All => vec![Mode::Async, timed, Mode::Dependency],
    }
}

pub fn run(args: Args) -> ExitCode {
    finish(simulate(&args))
}

/// One problem, as [`finish`] lists them.
fn one(problem: String) -> Vec<String> {
    vec![problem]
}

fn simulate(args: &Args) -> Result<(), Vec<String>> {
    let (grid, plan, holds) = load(&args.env, &args.plan).map_err(one)?;
    let world = world(args, grid).map_err(one)?;
    let base = config(args, world.cell_size_m(), holds).map_err(one)?;
    if !args.json {
        println!("preset {}: {}", args.preset, args.preset.help());
    }
    let timed = base.mode;
    for mode in modes(args.mode, timed) {
        let report = Rollout::new(
            world.clone(),
            &plan,
            RolloutConfig {
                mode,
                ..base.clone()
            },
        )
        // Every problem on its own line, each at the setting or plan place it is about.
        .map_err(|e| e.0.iter().map(|p| p.to_string()).collect::<Vec<_>>())?
        .run_to_end();
        print_report(args, &report, &base.holds, mode);
    }
    if !args.fix {
        return Ok(());
    }
    let options = FixOptions {
        goal: match args.fix_goal {
            FixGoalArg::Shortest => FixGoal::ShortestHolds,
            FixGoalArg::EarliestFinish => FixGoal::EarliestFinish,
        },
        ..FixOptions::default()
    };
    let found =
        fix::find_holds(&world, &plan, &base, &options).map_err(|e| one(format!("fix: {e}")))?;
    let mut all_holds = base.holds.clone();
    all_holds.extend(found.holds.iter().cloned());
    if !args.json {
        println!();
        if found.holds.is_empty() {
            println!("fix: no holds needed, the async rollout has no robot–robot collision");
        } else {
            println!("fix ({} rollouts searched):", found.rollouts);
            for h in &found.holds {
                let at = plan
                    .agent(&h.robot)
                    .and_then(|a| a.waypoints.get(h.waypoint))
                    .map_or(String::new(), |w| format!(" ({:.2}, {:.2})", w.x, w.y));
                println!("  {h}{at}");
            }
            println!("with the fix, re-run from scratch:");
        }
    }
    print_report(args, &found.verified, &all_holds, Mode::Async);
    if let Some(out) = &args.output {
        let text = io::write_plan(&plan, &[(fix::HOLDS_KEY, fix::holds_to_yaml(&all_holds))]);
        write_text(out, &text).map_err(one)?;
        if !args.json {
            println!(
                "wrote {} (the plan with key `{}`)",
                out.display(),
                fix::HOLDS_KEY
            );
        }
    } else if !args.json && !all_holds.is_empty() {
        // No file asked for: show the key to paste into the schedule file.
        let mut key = serde_yaml::Mapping::new();
        key.insert(fix::HOLDS_KEY.into(), fix::holds_to_yaml(&all_holds));
        let yaml = serde_yaml::to_string(&key).map_err(|e| one(e.to_string()))?;
        println!("add to the schedule file (or use -o FILE to write it):\n{yaml}");
    }
    Ok(())
}

fn print_report(args: &Args, report: &RolloutReport, holds: &[Hold], mode: Mode) {
    if args.json {
        let value = serde_json::json!({
            "preset": args.preset.name(),
            "mode": report.mode,
            "score_s": report.score.total_s,
            "robots": report.robots,
            "collisions": report.collisions,
            "holds": holds,
        });
        println!("{value}");
        return;
    }
    let mode_text = match mode {
        Mode::Timed { seconds_per_step } => format!("timed ({seconds_per_step:.2} s per step)"),
        other => other.name().to_string(),
    };
    println!("mode {mode_text}:");
    for r in &report.robots {
        let own: Vec<&Collision> = report
            .collisions
            .iter()
            .filter(|c| c.who.contains(&r.name))
            .collect();
        let finish = match r.finish_time_s {
            Some(t) => format!("at its goal at {t:.1} s"),
            None => format!("NOT at its goal after {:.1} s", report.end_time_s),
        };
        println!("  robot {}: {finish}, {} collision(s)", r.name, own.len());
    }
    for c in &report.collisions {
        let what = match c.kind {
            CollisionKind::Wall => format!("robot {} hits a wall", c.who[0]),
            CollisionKind::Robot => format!("robots {} and {} collide", c.who[0], c.who[1]),
        };
        println!("  {:7.1} s  {what} at ({:.2}, {:.2})", c.time_s, c.x, c.y);
    }
    if !report.deadlock.is_empty() {
        let waits: Vec<String> = report
            .deadlock
            .iter()
            .map(|(who, whom)| format!("robot {who} waits for robot {whom}"))
            .collect();
        println!(
            "  deadlock at {:.1} s: {}",
            report.end_time_s,
            waits.join(", ")
        );
    }
    let s = &report.score;
    match (s.finish_time_s, s.total_s) {
        (Some(t), Some(total)) => println!(
            "  score: {t:.1} s + {} × 10 s + {} × 20 s = {total:.1} s",
            s.wall_collisions, s.robot_collisions
        ),
        _ => println!(
            "  score: none (not every robot reached its goal); {} wall and {} robot collision(s)",
            s.wall_collisions, s.robot_collisions
        ),
    }
    for h in holds {
        println!("  hold applied: {h}");
    }
}
