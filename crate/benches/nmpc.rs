//! Solve time per robot per control step, natively, at N = 20 and N = 50: the final
//! challenge (env_2.yaml + env_2_stage.yaml: two robots through the maze, each via its fetch
//! point), planned by CBS and driven by NMPC from start to goal. Each control tick solves
//! every robot's horizon; the tick's time divided by the number of robots is one sample. Run with `cargo bench -p planlab --bench nmpc`. (A plain harness: the figures
//! are the distribution over the ticks of a whole run, which is what real time needs.)

use planlab::io::read_two_stage;
use planlab::nmpc::controller::{NmpcController, NmpcSettings};
use planlab::robot::collision::World;
use planlab::robot::model::RobotModel;
use planlab::search::cbs::{Cbs, CbsOptions};
use planlab::search::distance::SearchInstance;
use planlab::stepper::{Step, Stepper};
use std::rc::Rc;
use std::time::Instant;

const FINAL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../tests/fixtures/lab/student/turtlebot_simulation_pybullet/final_challenge"
);

fn main() {
    let read = |name: &str| std::fs::read_to_string(format!("{FINAL}/{name}")).unwrap();
    let scenario = read_two_stage(&read("env_2.yaml"), &read("env_2_stage.yaml")).unwrap();
    let instance = SearchInstance::new(&scenario).unwrap();
    let outcome = Cbs::new(Rc::new(instance), CbsOptions::default()).run_to_end();
    let plan = outcome
        .solution()
        .expect("CBS plans the final challenge")
        .plan
        .clone();
    for horizon in [20, 50] {
        let settings = NmpcSettings {
            horizon,
            ..NmpcSettings::default()
        };
        let world = World::new(scenario.grid.clone(), 1.0).unwrap();
        let mut c = NmpcController::new(
            &scenario,
            world,
            Some(&plan),
            RobotModel::default(),
            settings,
        )
        .unwrap();
        let robots = scenario.agents.len() as f64;
        let mut samples_ms = Vec::new();
        let report = loop {
            let start = Instant::now();
            let step = c.step();
            let ms = start.elapsed().as_secs_f64() * 1e3 / robots;
            match step {
                Step::Finished(report) => break report,
                Step::Working(_) => samples_ms.push(ms),
            }
        };
        samples_ms.sort_by(f64::total_cmp);
        let mean = samples_ms.iter().sum::<f64>() / samples_ms.len() as f64;
        let pct = |p: f64| samples_ms[((samples_ms.len() - 1) as f64 * p) as usize];
        println!(
            "nmpc N = {horizon}: {} ticks x {robots} robots, solve per robot per step: \
             mean {mean:.3} ms, median {:.3} ms, p99 {:.3} ms, max {:.3} ms \
             (score {:?} s, {} collisions)",
            samples_ms.len(),
            pct(0.5),
            pct(0.99),
            samples_ms[samples_ms.len() - 1],
            report.score.total_s,
            report.collisions.len()
        );
    }
}
