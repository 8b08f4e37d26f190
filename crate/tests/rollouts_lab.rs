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
    // Stage 1 leaves robot 1 at (8, 6) but its stage 2 starts at (6, 8), an obstacle: it
    // drives past the corner of (7, 6) and into (6, 8). Contacts are simulated, so it
    // stays pinned against that cube and never finishes; robot 2 does.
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
    assert!(!report.robots[0].finished, "{report:?}");
    assert!(report.robots[1].finished, "{report:?}");
    assert!(report.timed_out);
    // The challenge gives no score to an unfinished run, whatever the penalties.
    assert_eq!(report.score.total_s, None);
    assert_eq!(report.score.wall_collisions, walls.len());
    // With the sim controller at the caps, robot 2 is through the shared corridor before
    // robot 1 arrives: no robot–robot contact, so the fix has nothing to do.
    assert_eq!(robot_collisions(&report), 0);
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

/// `simulate --markers`: on a skewed marker set (cells 0.074 m across, 0.086–0.091 m up)
/// the plan is followed through the markers' homography, not at a mean cell size. Checked
/// against the plan mapped to metres first (as `export-real` writes it) and rolled out in
/// metres: the same run, every contact at the image of the other's place.
#[test]
fn a_skewed_marker_set_maps_every_point_through_the_homography() {
    use planlab::robot::arena::Arena;
    use planlab::robot::preset::RobotPreset;
    use planlab::robot::rollout::Hold;

    let skewed = [(-0.41, 0.47), (0.40, 0.49), (0.44, -0.52), (-0.39, -0.48)];
    let arena = Arena::lab(skewed).unwrap();
    let grid = final_challenge_world().grid().clone();
    let plan = stages(&[
        "real_world/cbs_output_1_fetch.yaml",
        "real_world/cbs_output_rrt_2.yaml",
    ]);
    let mut config = RobotPreset::Turtlebot3Lab.rollout_config();
    config.holds = vec![Hold {
        robot: AgentName::Int(1),
        waypoint: 12,
        seconds: 4.0,
    }];
    let on_arena = roll(
        &World::on_arena(grid.clone(), arena.clone()),
        &plan,
        config.clone(),
    );
    let in_metres = roll(
        &World::new(grid.clone(), 1.0).unwrap(),
        &arena.plan_to_real(&plan),
        config.clone(),
    );
    let mean_cell = roll(
        &World::new(grid.clone(), arena.cell_size_m()).unwrap(),
        &plan,
        config.clone(),
    );
    eprintln!("on the arena: {:?}", on_arena.collisions);
    eprintln!("at the mean cell size: {:?}", mean_cell.collisions);
    assert_eq!(on_arena.robots, in_metres.robots);
    assert_eq!(on_arena.collisions.len(), in_metres.collisions.len());
    for (a, m) in on_arena.collisions.iter().zip(&in_metres.collisions) {
        assert_eq!((a.kind, &a.who, a.time_s), (m.kind, &m.who, m.time_s));
        let want = arena.to_sim((m.x, m.y));
        assert!(
            (a.x - want.0).abs() < 1e-9 && (a.y - want.1).abs() < 1e-9,
            "{a:?} vs {want:?}"
        );
    }
    assert!(!on_arena.collisions.is_empty());
    // A mean cell size is not the same arena: the run differs.
    assert_ne!(on_arena.collisions, mean_cell.collisions);
    // Solid walls have no shape on a mapped arena: refused, with the reason.
    let walls = RobotPreset::BurgerReal.rollout_config();
    let err = Rollout::new(World::on_arena(grid, arena), &plan, walls)
        .err()
        .expect("refused");
    assert!(err.to_string().contains("marks on the floor"), "{err}");
}
