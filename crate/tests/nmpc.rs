//! NMPC on the course's own maps: every robot reaches its goal through its fetch points
//! without a collision when it tracks the CBS plan, and the seed's straight-line setup
//! stalls at a wall on the final-challenge map.

use planlab::check::{check_continuous_plan, check_grid_plan};
use planlab::io::{read_scenario, read_two_stage};
use planlab::nmpc::controller::{NmpcController, NmpcSettings};
use planlab::nmpc::reference::ReferenceMode;
use planlab::plan::Plan;
use planlab::robot::collision::World;
use planlab::robot::model::RobotModel;
use planlab::scenario::Agent;
use planlab::scenario::Scenario;
use planlab::search::cbs::{Cbs, CbsOptions};
use planlab::search::distance::SearchInstance;
use planlab::search::outcome::Outcome;
use planlab::stepper::{Step, Stepper};
use std::rc::Rc;

const LAB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/lab");

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{LAB}/{path}")).unwrap_or_else(|e| panic!("{path}: {e}"))
}

const FINAL: &str = "student/turtlebot_simulation_pybullet/final_challenge";

/// Robot 1 (9, 9) → fetch (9, 6) → goal (3, 0); robot 2 (0, 9) → fetch (0, 6) → goal (6, 0).
fn final_challenge() -> Scenario {
    read_two_stage(
        &read(&format!("{FINAL}/env_2.yaml")),
        &read(&format!("{FINAL}/env_2_stage.yaml")),
    )
    .unwrap()
}

/// The course's 4-robot room (scene/room_scene_4_bots: the 12 × 7 grid of
/// room_scene_4_bots.yaml). Its stage 1 sends robot 1 to (0, 5), which that grid blocks, so
/// the task is taken from stage 2 alone: each robot starts at home (stage 2's goal), fetches
/// at stage 2's start and comes home.
fn room_4_bots() -> Scenario {
    const ROOM: &str = "course/turtlebot_simulation_pybullet/scene/room_scene_4_bots";
    let map = read_scenario(&read(&format!("{ROOM}/room_scene_4_bots.yaml"))).unwrap();
    let stage2 = read_scenario(&read(&format!("{ROOM}/room_scene_4_bots_stage_2.yaml"))).unwrap();
    let agents = stage2
        .agents
        .iter()
        .map(|a| Agent::new(a.name.clone(), a.goal, a.goal).with_fetch(vec![a.start]))
        .collect();
    let scenario = Scenario::new(map.grid, agents);
    assert_eq!(scenario.validate(), vec![]);
    scenario
}

/// The scenario's joint plan by CBS, checked by the plan checks (which share no code with
/// the planner) before NMPC is asked to follow it.
fn cbs_plan(scenario: &Scenario) -> Plan {
    let instance = SearchInstance::new(scenario).unwrap();
    let plan = match Cbs::new(Rc::new(instance), CbsOptions::default()).run_to_end() {
        Outcome::Solved(solution) => solution.plan,
        other => panic!("{}", other.describe()),
    };
    assert_eq!(check_grid_plan(scenario, &plan), vec![]);
    assert_eq!(
        check_continuous_plan(scenario, &plan, RobotModel::default().radius_m),
        vec![]
    );
    plan
}

/// Follows `plan` with the default settings; asserts every robot reached its goal through
/// all its fetch points, with no collision.
fn assert_plan_is_driven_cleanly(scenario: &Scenario, plan: &Plan) {
    let mut c = controller(scenario, Some(plan), NmpcSettings::default());
    let report = c.run_to_end();
    for r in c.robots() {
        println!(
            "robot {}: {:?}, finished {:?}",
            r.name(),
            r.pose(),
            r.finish_time_s()
        );
    }
    println!("score {:?}", report.score);
    assert!(report.robots.iter().all(|r| r.finished), "{report:?}");
    for (robot, agent) in c.robots().iter().zip(&scenario.agents) {
        assert_eq!(
            robot.fetch_visited(),
            agent.fetch.len(),
            "robot {}",
            agent.name
        );
    }
    assert!(report.collisions.is_empty(), "{:?}", report.collisions);
    assert!(report.score.total_s.is_some());
}

// The two runs below are minutes of robot time (about 3 000 and 9 000 horizon solves):
// seconds in release, too slow unoptimised, so a debug `cargo test` skips them.
// Run them with `cargo test --release -p planlab --test nmpc`.

#[test]
#[cfg_attr(debug_assertions, ignore = "slow unoptimised; cargo test --release")]
fn final_challenge_tracking_the_plan_reaches_every_goal_without_collision() {
    let scenario = final_challenge();
    let plan = cbs_plan(&scenario);
    assert_plan_is_driven_cleanly(&scenario, &plan);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "slow unoptimised; cargo test --release")]
fn four_robots_in_the_room_reach_every_goal_without_collision() {
    let scenario = room_4_bots();
    let plan = cbs_plan(&scenario);
    assert_plan_is_driven_cleanly(&scenario, &plan);
}

fn controller(scenario: &Scenario, plan: Option<&Plan>, settings: NmpcSettings) -> NmpcController {
    let world = World::new(scenario.grid.clone(), 1.0).unwrap();
    NmpcController::new(scenario, world, plan, RobotModel::default(), settings).unwrap()
}

/// The seed's setup: the reference runs straight at the fetch point, and for both robots a
/// wall row (y = 8) is in the way. The solver keeps the robot off the wall, so it stops in
/// front of it and stays there: stalled, not merely slow.
#[test]
fn final_challenge_in_straight_line_mode_stalls_at_a_wall() {
    let scenario = final_challenge();
    let settings = NmpcSettings {
        reference: ReferenceMode::Straight,
        time_limit_s: Some(40.0),
        ..NmpcSettings::default()
    };
    let mut c = controller(&scenario, None, settings);
    let mut positions_at_30s = Vec::new();
    let report = loop {
        match c.step() {
            Step::Finished(report) => break report,
            Step::Working(tick) if (tick.time_s - 30.0).abs() < 1e-6 => {
                positions_at_30s = c.robots().iter().map(|r| r.pose()).collect();
            }
            Step::Working(_) => {}
        }
    };
    assert!(
        report.timed_out && report.score.total_s.is_none(),
        "{report:?}"
    );
    let stalled: Vec<_> = c
        .robots()
        .iter()
        .zip(&positions_at_30s)
        .filter(|(r, before)| {
            let p = r.pose();
            let moved = (p.x - before.x).hypot(p.y - before.y);
            r.finish_time_s().is_none() && r.fetch_visited() == 0 && moved < 0.01
        })
        .map(|(r, _)| r.name().to_string())
        .collect();
    assert!(!stalled.is_empty(), "no robot stalled: {report:?}");
    for r in c.robots() {
        println!("robot {} stopped at {:?}", r.name(), r.pose());
    }
    // It stalled in front of the wall, not in it.
    assert!(report.collisions.is_empty(), "{:?}", report.collisions);
}
