//! Plans that are clear must stay clear under every preset whose robot fits a cell: each
//! example scenario's CBS plan rolled out in timed mode (the plan's schedule kept at the
//! preset's default pace; async ignores the waits the corridor swap needs, and there the two
//! robots now meet head-on and jam) touches neither a wall nor another robot, and a sampling plan made with a preset's planning radius is contact-free under
//! that preset (async, as the scripts drive it).
//!
//! turtlebot3-lab is left out of the first: on the lab's 9 cm cells a 21 cm robot is wider
//! than two cells, so grid plans whose robots pass one cell apart touch there — which is what
//! the preset is for (docs/rollouts.md).

use planlab::continuous::{ContinuousAlgo, Params};
use planlab::io::read_scenario;
use planlab::plan::Plan;
use planlab::robot::collision::World;
use planlab::robot::preset::RobotPreset;
use planlab::robot::rollout::{Mode, Rollout, RolloutReport};
use planlab::scenario::Scenario;
use planlab::search::cbs::{Cbs, CbsOptions};
use planlab::search::distance::SearchInstance;
use planlab::search::outcome::Outcome;
use planlab::stepper::Stepper;
use std::rc::Rc;

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../static/scenarios");

fn example(name: &str) -> Scenario {
    let path = format!("{EXAMPLES}/{name}.yaml");
    read_scenario(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn cbs_plan(scenario: &Scenario) -> Plan {
    let instance = SearchInstance::new(scenario).unwrap();
    match Cbs::new(Rc::new(instance), CbsOptions::default()).run_to_end() {
        Outcome::Solved(solution) => solution.plan,
        other => panic!("{}", other.describe()),
    }
}

/// `timed`: keep the plan's schedule at the preset's default pace; else async.
fn roll(scenario: &Scenario, plan: &Plan, preset: RobotPreset, timed: bool) -> RolloutReport {
    let cell = preset.parameters().cell_size_m;
    let world = World::new(scenario.grid.clone(), cell).unwrap();
    let mut config = preset.rollout_config();
    if timed {
        config.mode = Mode::Timed {
            seconds_per_step: config.default_seconds_per_step(cell),
        };
    }
    Rollout::new(world, plan, config).unwrap().run_to_end()
}

#[test]
fn every_example_cbs_plan_is_contact_free_under_every_preset() {
    let mut failures = Vec::new();
    for name in [
        "final_challenge",
        "corridor_swap",
        "room_four_robots",
        "two_rooms_one_door",
    ] {
        let scenario = example(name);
        let plan = cbs_plan(&scenario);
        let fits =
            |p: &RobotPreset| 2.0 * p.parameters().robot.radius_m < p.parameters().cell_size_m;
        for preset in RobotPreset::ALL.into_iter().filter(fits) {
            let r = roll(&scenario, &plan, preset, true);
            eprintln!(
                "{name} / {preset}: finish {:?}, {} contact(s)",
                r.robots.iter().map(|r| r.finish_time_s).collect::<Vec<_>>(),
                r.collisions.len()
            );
            if !r.collisions.is_empty() || r.timed_out {
                failures.push(format!("{name} / {preset}: {:?}", r.collisions));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn a_sampling_plan_with_the_presets_clearance_is_contact_free_under_it() {
    let scenario = example("final_challenge");
    for preset in [RobotPreset::PybulletCourse, RobotPreset::PybulletStudent] {
        let params = Params {
            radius: preset.planning_radius_cells(),
            samples: 4000,
            ..Params::default()
        };
        let (plan, _) =
            planlab::continuous::plan(&scenario, &ContinuousAlgo::CbsRrtStar, &params, 1).unwrap();
        let r = roll(&scenario, &plan, preset, false);
        assert_eq!(r.collisions, vec![], "{preset}");
        assert!(
            r.robots.iter().all(|r| r.finished),
            "{preset}: {:?}",
            r.robots
        );
    }
}
