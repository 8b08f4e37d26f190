//! `planlab bench-rollout`: how fast rollouts and the fix search run on this machine
//! (native), in ticks per second and simulated seconds per wall-clock second.

use super::files::finish;
use super::numbers::whole;
use super::simulate::load;
use planlab::robot::collision::World;
use planlab::robot::fix::{find_holds, FixOptions};
use planlab::robot::preset::RobotPreset;
use planlab::robot::rollout::{Mode, Rollout, RolloutConfig};
use planlab::stepper::Stepper;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Time rollouts of a plan in each mode, and the fix search, with default settings.
#[derive(clap::Args)]
#[command(after_help = "Example (from the repository's folder):\n  \
    planlab plan static/scenarios/final_challenge.yaml -o cbs_output.yaml\n  \
    planlab bench-rollout static/scenarios/final_challenge.yaml cbs_output.yaml --repeat 5")]
pub struct Args {
    /// Scenario or map file (env.yaml).
    pub env: PathBuf,
    /// Schedule file(s), joined as stages.
    #[arg(required = true, num_args = 1..)]
    pub plan: Vec<PathBuf>,
    /// The robots and their follower (tick, speeds, contacts).
    #[arg(long, value_parser = super::preset_arg::parser(), default_value = "pybullet-course")]
    pub preset: RobotPreset,
    /// Rollouts per mode (1..=10000).
    #[arg(long, default_value_t = 20, value_parser = whole(1u32..=10_000))]
    pub repeat: u32,
}

pub fn run(args: Args) -> ExitCode {
    finish(bench(&args).map_err(|e| vec![e]))
}

fn bench(args: &Args) -> Result<(), String> {
    let (grid, plan, _) = load(&args.env, &args.plan)?;
    let cell_size_m = args.preset.parameters().cell_size_m;
    let world = World::new(grid, cell_size_m)?;
    let base: RolloutConfig = args.preset.rollout_config();
    let timed = Mode::Timed {
        seconds_per_step: base.default_seconds_per_step(cell_size_m),
    };
    println!(
        "{} robots, {} rollouts per mode, preset {}, tick {:.4} s",
        plan.agents.len(),
        args.repeat,
        args.preset,
        base.dt
    );
    for mode in [Mode::Async, timed, Mode::Dependency] {
        let config = RolloutConfig {
            mode,
            ..base.clone()
        };
        let mut ticks = 0u64;
        let mut simulated = 0.0;
        let start = Instant::now();
        for _ in 0..args.repeat {
            let mut rollout =
                Rollout::new(world.clone(), &plan, config.clone()).map_err(|e| e.to_string())?;
            let report = rollout.run_to_end();
            simulated += report.end_time_s;
            ticks += (report.end_time_s / config.dt).round() as u64;
        }
        let wall = start.elapsed().as_secs_f64();
        println!(
            "  {:<10} {:8.2} ms per rollout, {:9.0} ticks/s, {:7.0}× real time",
            mode.name(),
            1e3 * wall / args.repeat as f64,
            ticks as f64 / wall,
            simulated / wall
        );
    }
    let start = Instant::now();
    let fix =
        find_holds(&world, &plan, &base, &FixOptions::default()).map_err(|e| e.to_string())?;
    println!(
        "  fix search {:8.1} ms, {} rollouts, {} hold(s)",
        1e3 * start.elapsed().as_secs_f64(),
        fix.rollouts,
        fix.holds.len()
    );
    Ok(())
}
