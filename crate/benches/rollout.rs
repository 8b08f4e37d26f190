//! Rollout time per preset, natively: the course's final challenge (two robots, joint CBS
//! plan from tests/fixtures/lab/reference_runs) driven asynchronously from start to goal with
//! contacts simulated, 20 runs each; the figure is the median and the fastest run. The goal
//! (issue 13) is ≤ 20 ms per 2-robot rollout natively. Run with
//! `cargo bench -p planlab --bench rollout`.

use planlab::io;
use planlab::robot::collision::World;
use planlab::robot::preset::RobotPreset;
use planlab::robot::rollout::Rollout;
use planlab::stepper::Stepper;
use std::time::Instant;

const PLANS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../tests/fixtures/lab/reference_runs/plans"
);

fn main() {
    let read = |name: &str| std::fs::read_to_string(format!("{PLANS}/{name}")).unwrap();
    let grid = io::read_map(&read("final_challenge.yaml")).unwrap();
    let plan = io::read_plan(&read("cbs_output.yaml")).unwrap();
    println!("final challenge, 2 robots, joint CBS plan, async, 20 runs per preset");
    for preset in RobotPreset::ALL {
        let world = World::new(grid.clone(), preset.parameters().cell_size_m).unwrap();
        let mut times_ms = Vec::new();
        let mut simulated = 0.0;
        for _ in 0..20 {
            let start = Instant::now();
            let report = Rollout::new(world.clone(), &plan, preset.rollout_config())
                .unwrap()
                .run_to_end();
            times_ms.push(start.elapsed().as_secs_f64() * 1e3);
            simulated = report.end_time_s;
        }
        times_ms.sort_by(f64::total_cmp);
        let ticks = (simulated / preset.parameters().dt).round();
        println!(
            "  {:<17} median {:7.2} ms, fastest {:7.2} ms ({:.1} s simulated, {ticks} ticks)",
            preset.name(),
            times_ms[times_ms.len() / 2],
            times_ms[0],
            simulated
        );
    }
}
