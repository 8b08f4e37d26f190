//! Rollouts of the course's own files: what the robots would really do with the student's
//! plans, what each execution mode predicts, and that the fix holds up when re-checked.

use planlab::io;
use planlab::plan::Plan;
use planlab::robot::collision::{CollisionKind, World};
use planlab::robot::controller::{ControllerConfig, FollowerLaw};
use planlab::robot::fix::{find_holds, FixGoal, FixOptions};
use planlab::robot::rollout::{join_stages, Mode, Rollout, RolloutConfig, RolloutReport};
use planlab::scenario::AgentName;
use planlab::stepper::Stepper;

const STUDENT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/lab/student");

fn text(rel: &str) -> String {
    let path = format!("{STUDENT}/{rel}");
    std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("cannot read {path} ({e}); tests/fixtures/ is part of the repository")
    })
}

fn final_challenge_world() -> World {
    let grid = io::read_map(&text(
        "turtlebot_simulation_pybullet/final_challenge/env_2.yaml",
    ))
    .expect("env_2.yaml loads");
    World::new(grid, 1.0).unwrap()
}

fn stages(files: &[&str]) -> Plan {
    let plans: Vec<Plan> = files
        .iter()
        .map(|f| io::read_plan(&text(f)).expect("schedule loads"))
        .collect();
    join_stages(&plans).unwrap()
}

fn roll(world: &World, plan: &Plan, config: RolloutConfig) -> RolloutReport {
    Rollout::new(world.clone(), plan, config)
        .unwrap()
        .run_to_end()
}

fn robot_collisions(r: &RolloutReport) -> usize {
    r.collisions
        .iter()
        .filter(|c| c.kind == CollisionKind::Robot)
        .count()
}

fn real_controller() -> RolloutConfig {
    RolloutConfig {
        controller: ControllerConfig {
            law: FollowerLaw::real(),
            ..ControllerConfig::default()
        },
        ..RolloutConfig::default()
    }
}

#[test]
fn the_students_two_stage_plan_rolled_out_async() {
    let plan = stages(&[
        "turtlebot_simulation_pybullet/final_challenge/cbs_output_fetch_1.yaml",
        "turtlebot_simulation_pybullet/final_challenge/cbs_output_fetch_2.yaml",
    ]);
    let world = final_challenge_world();
    let report = roll(&world, &plan, RolloutConfig::default());
    assert!(report.robots.iter().all(|r| r.finished), "{report:?}");
    // Stage 1 leaves robot 1 at (8, 6) but its stage 2 starts at (6, 8), an obstacle: it
    // drives past the corner of (7, 6) and into (6, 8). Those are its wall contacts.
    let walls: Vec<_> = report
        .collisions
        .iter()
        .filter(|c| c.kind == CollisionKind::Wall)
        .collect();
    assert!(!walls.is_empty());
    for c in &walls {
        assert_eq!(c.who, vec![AgentName::Int(1)]);
        assert!(
            (6.0..=8.0).contains(&c.x) && (6.0..=8.0).contains(&c.y),
            "{c:?}"
        );
    }
    // With the sim controller at the caps, robot 2 is through the shared corridor before
    // robot 1 arrives: no robot–robot contact, so the fix has nothing to do.
    assert_eq!(robot_collisions(&report), 0);
    let finish = report.score.finish_time_s.unwrap();
    assert_eq!(
        report.score.total_s,
        Some(finish + 10.0 * walls.len() as f64)
    );
    let fix = find_holds(
        &world,
        &plan,
        &RolloutConfig::default(),
        &FixOptions::default(),
    )
    .unwrap();
    assert!(fix.holds.is_empty());
}

#[test]
fn the_plan_driven_on_the_day_collides_after_the_fetch_point_and_the_fix_removes_it() {
    // The files the report's real-robot run appended: CBS with A* to the fetch points, then
    // CBS with RRT* to the goals, driven by the real robots' distance-proportional follower.
    let plan = stages(&[
        "real_world/cbs_output_1_fetch.yaml",
        "real_world/cbs_output_rrt_2.yaml",
    ]);
    let world = final_challenge_world();
    let mut traced = Rollout::new(
        world.clone(),
        &plan,
        RolloutConfig {
            record_trace: true,
            ..real_controller()
        },
    )
    .unwrap();
    let before = traced.run_to_end();
    assert_eq!(robot_collisions(&before), 1, "{before:?}");
    let hit = before
        .collisions
        .iter()
        .find(|c| c.kind == CollisionKind::Robot)
        .unwrap();
    // Both robots are past their fetch points: stage 1 has 14 and 10 waypoints, so their
    // targets are in stage 2 when they touch.
    for (robot, stage_one_len) in [(0, 14), (1, 10)] {
        let target = traced.trace()[robot]
            .iter()
            .take_while(|s| s.time_s <= hit.time_s)
            .last()
            .unwrap()
            .target;
        assert!(
            target >= stage_one_len,
            "robot {robot} heading for {target}"
        );
    }
    assert_eq!(before.score.robot_collisions, 1);

    let fix = find_holds(&world, &plan, &real_controller(), &FixOptions::default()).unwrap();
    assert!(!fix.holds.is_empty());
    let total_hold: f64 = fix.holds.iter().map(|h| h.seconds).sum();
    assert!(total_hold <= 10.0, "{:?}", fix.holds);
    // Re-checked independently: a fresh rollout of the same plan with only the holds added.
    let after = roll(
        &world,
        &plan,
        RolloutConfig {
            holds: fix.holds.clone(),
            ..real_controller()
        },
    );
    assert_eq!(robot_collisions(&after), 0, "{after:?}");
    assert!(after.robots.iter().all(|r| r.finished));
    // The holds cost time but less than the 20 s penalty they remove.
    assert!(after.score.total_s.unwrap() < before.score.total_s.unwrap());

    // Asked for the earliest finish instead, the search may make the other robot wait
    // longer, as long as the last robot home is home sooner.
    let soonest = find_holds(
        &world,
        &plan,
        &real_controller(),
        &FixOptions {
            goal: FixGoal::EarliestFinish,
            ..FixOptions::default()
        },
    )
    .unwrap();
    let rerun = roll(
        &world,
        &plan,
        RolloutConfig {
            holds: soonest.holds.clone(),
            ..real_controller()
        },
    );
    assert_eq!(robot_collisions(&rerun), 0, "{rerun:?}");
    assert!(rerun.score.total_s.unwrap() <= after.score.total_s.unwrap());
    // Here it costs no time at all: the robot that waits is home before the other anyway.
    assert!(rerun.score.finish_time_s.unwrap() <= before.score.finish_time_s.unwrap() + 0.05);
}

#[test]
fn the_joint_cbs_plan_in_each_mode() {
    // The student's CBS plan over both stages at once (start → fetch point → goal).
    let plan = stages(&["turtlebot_simulation_pybullet/final_challenge/cbs_output.yaml"]);
    let world = final_challenge_world();
    let timed = Mode::Timed {
        seconds_per_step: RolloutConfig::default().default_seconds_per_step(1.0),
    };
    let mut scores = Vec::new();
    for mode in [Mode::Async, timed, Mode::Dependency] {
        for config in [RolloutConfig::default(), real_controller()] {
            let report = roll(&world, &plan, RolloutConfig { mode, ..config });
            assert!(report.robots.iter().all(|r| r.finished), "{report:?}");
            assert_eq!(report.collisions, vec![], "{} {report:?}", mode.name());
            scores.push(report.score.total_s.unwrap());
        }
    }
    // Timed keeps the schedule's pace (22 steps at 6.25 s), so it is the slowest.
    assert!(scores[2] >= 22.0 * 6.25 - 1.0 && scores[2] > scores[0] && scores[2] > scores[4]);
}
