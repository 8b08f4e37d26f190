//! Calibration: what the course's own scripts did with named plans
//! (tests/fixtures/lab/reference_runs/README.md), predicted by rollouts with the preset that
//! models each script. Finish times within 3 % (PyBullet) or 5 % (the ROS follower), the
//! same contacts at places within 0.3 cells and times within 1 s, and the jam reported as
//! "did not finish".

use planlab::io;
use planlab::plan::Plan;
use planlab::robot::collision::{Collision, CollisionKind, World};
use planlab::robot::preset::RobotPreset;
use planlab::robot::rollout::{join_stages, Hold, RobotOutcome, Rollout, RolloutReport};
use planlab::scenario::AgentName;
use planlab::stepper::Stepper;

const LAB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/lab");

fn text(rel: &str) -> String {
    let path = format!("{LAB}/{rel}");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {path} ({e})"))
}

/// One reference run: the env whose map the script built, the plan files in the order the
/// script appends them, and the holds the script itself adds.
struct Run {
    env: &'static str,
    plans: &'static [&'static str],
    preset: RobotPreset,
    cell_size_m: f64,
    holds: Vec<Hold>,
}

impl Run {
    fn pybullet(preset: RobotPreset, env: &'static str, plans: &'static [&'static str]) -> Run {
        Run {
            env,
            plans,
            preset,
            cell_size_m: 1.0,
            holds: Vec::new(),
        }
    }

    fn roll(&self) -> RolloutReport {
        self.roll_keeping_the_rollout().0
    }

    /// The report and the rollout at its end (for the robots' last poses).
    fn roll_keeping_the_rollout(&self) -> (RolloutReport, Rollout) {
        let grid = io::read_map(&text(self.env)).expect("map loads");
        let stages: Vec<Plan> = self
            .plans
            .iter()
            .map(|f| io::read_plan(&text(f)).expect("plan loads"))
            .collect();
        let plan = join_stages(&stages).unwrap();
        let mut config = self.preset.rollout_config();
        config.holds = self.holds.clone();
        let world = World::new(grid, self.cell_size_m).unwrap();
        let mut rollout = Rollout::new(world, &plan, config).unwrap();
        let report = rollout.run_to_end();
        let times: Vec<Option<f64>> = report.robots.iter().map(|r| r.finish_time_s).collect();
        eprintln!("{:?}: finish {times:?}", self.plans);
        for c in &report.collisions {
            eprintln!(
                "  {:?} {:?} at {:.2} s ({:.2}, {:.2})",
                c.kind, c.who, c.time_s, c.x, c.y
            );
        }
        (report, rollout)
    }
}

fn assert_finish(robots: &[RobotOutcome], expected: &[f64], tolerance: f64) {
    for (r, want) in robots.iter().zip(expected) {
        let got = r
            .finish_time_s
            .unwrap_or_else(|| panic!("robot {} did not finish: {robots:?}", r.name));
        assert!(
            (got - want).abs() <= tolerance * want,
            "robot {}: {got:.2} s predicted, {want} s observed (±{:.0} %)",
            r.name,
            tolerance * 100.0
        );
    }
}

/// The contact the reference saw: kind, within 1 s and `cells` of the place (grid units).
fn assert_contact_within(
    c: &Collision,
    kind: CollisionKind,
    time_s: f64,
    at: (f64, f64),
    cells: f64,
) {
    assert_eq!(c.kind, kind, "{c:?}");
    assert!(
        (c.time_s - time_s).abs() <= 1.0,
        "{c:?}: expected at {time_s} s"
    );
    let off = (c.x - at.0).hypot(c.y - at.1);
    assert!(
        off <= cells,
        "{c:?}: expected near {at:?}, {off:.2} cells away"
    );
}

const COURSE_ENV: &str = "course/turtlebot_simulation_pybullet/final_challenge/env.yaml";
const STUDENT_ENV: &str = "student/turtlebot_simulation_pybullet/final_challenge/env_2.yaml";

#[test]
fn course_own_plan_in_pybullet() {
    let r = Run::pybullet(
        RobotPreset::PybulletCourse,
        COURSE_ENV,
        &["course/turtlebot_simulation_pybullet/final_challenge/cbs_output.yaml"],
    )
    .roll();
    assert_eq!(r.collisions, vec![]);
    assert_finish(&r.robots, &[31.95, 30.79], 0.03);
}

#[test]
fn planlab_plan_of_the_course_env_in_pybullet() {
    let r = Run::pybullet(
        RobotPreset::PybulletCourse,
        COURSE_ENV,
        &["reference_runs/plans/course/cbs_output.yaml"],
    )
    .roll();
    assert_eq!(r.collisions, vec![]);
    assert_finish(&r.robots, &[32.00, 31.04], 0.03);
}

#[test]
fn joint_cbs_plan_of_the_final_challenge_in_pybullet() {
    let r = Run::pybullet(
        RobotPreset::PybulletCourse,
        "reference_runs/plans/final_challenge.yaml",
        &["reference_runs/plans/cbs_output.yaml"],
    )
    .roll();
    assert_eq!(r.collisions, vec![]);
    assert_finish(&r.robots, &[38.87, 32.38], 0.03);
}

/// The student's script reads `./final_challenge/env.yaml`, `actors.yaml` (the course's: the
/// student's copies were left out of the fixtures as identical) and the joint plan
/// `./final_challenge/cbs_output_rrt.yaml` — not the two stage files the reference's README
/// names, which hold robot 1 only (rolled out, they take robot 1 51.7 s, 13 % slow: a
/// different plan). With the file the script reads both robots are within 3 % (robot 2 was
/// 3.4 % early until the kobuki's slipping wheels were modelled: with a 0.2 m "reached"
/// square its path is mostly turns). No contact (closest approach 0.886 m).
#[test]
fn students_own_rrt_plan_in_pybullet() {
    let r = Run::pybullet(
        RobotPreset::PybulletStudent,
        COURSE_ENV,
        &["student/turtlebot_simulation_pybullet/final_challenge/cbs_output_rrt.yaml"],
    )
    .roll();
    assert_eq!(r.collisions, vec![]);
    assert_finish(&r.robots, &[45.73, 52.43], 0.03);
}

/// Robot 1 touches the wall cube (7, 4) and jams there, as in PyBullet: its wheels are
/// force-limited velocity motors (force = 1) that stall with equal forces against the face,
/// so it can neither turn off it nor drive along it ([`planlab::robot::contact::pinned`]);
/// it never finishes. Robot 2 is not held up.
#[test]
fn planlab_rrt_star_plan_jams_robot_1_on_the_cube() {
    let run = Run::pybullet(
        RobotPreset::PybulletStudent,
        STUDENT_ENV,
        &[
            "reference_runs/plans/cbs_output_rrt-star_fetch_1.yaml",
            "reference_runs/plans/cbs_output_rrt-star_fetch_2.yaml",
        ],
    );
    let (r, rollout) = run.roll_keeping_the_rollout();
    assert_eq!(r.collisions.len(), 1, "{:?}", r.collisions);
    let c = &r.collisions[0];
    assert_eq!(c.who, vec![AgentName::Int(1)]);
    assert!((c.time_s - 25.7).abs() <= 1.0, "{c:?}");
    // The wall point touched lies on the cube (7, 4)'s west face.
    assert!(
        (c.x - 6.5).abs() < 1e-9 && (3.5..=4.5).contains(&c.y),
        "{c:?}"
    );
    assert!(!r.robots[0].finished, "robot 1 must jam: {r:?}");
    assert_eq!(r.robots[0].finish_time_s, None);
    assert_eq!(
        r.score.total_s, None,
        "no score when a robot does not finish"
    );
    // Where it stays: its centre against the face, near the reference's (6.3, 4.0).
    let jammed = rollout.robots()[0].pose;
    let off = (jammed.x - 6.3).hypot(jammed.y - 4.0);
    assert!(
        off <= 0.3,
        "robot 1 jammed at {jammed:?}, {off:.2} cells away"
    );
    assert_finish(&r.robots[1..], &[27.09], 0.03);
}

/// Finish times within 5 %; the two robot–robot contacts the reference saw are predicted
/// within 1 s and 0.3 cells (the README's marker positions are not given; the preset's
/// 1/11 m cells are the lab's usual arena). The first contact is a shove that lasts about
/// 3 s, and its gap reopens by 5 mm once on the way, so it is reported a second time.
#[test]
fn students_real_world_stage_files_on_the_lab_robots() {
    let r = Run {
        env: STUDENT_ENV,
        plans: &[
            "student/real_world/cbs_output_1_fetch.yaml",
            "student/real_world/cbs_output_rrt_2.yaml",
        ],
        preset: RobotPreset::Turtlebot3Lab,
        cell_size_m: RobotPreset::Turtlebot3Lab.parameters().cell_size_m,
        // The script sleeps 4 s once robot id504 (the file's first) reaches waypoint 13.
        holds: vec![Hold {
            robot: AgentName::Int(1),
            waypoint: 12,
            seconds: 4.0,
        }],
    }
    .roll();
    assert!(r.collisions.iter().all(|c| c.kind == CollisionKind::Robot));
    for (time_s, at) in [(4.5, (4.01, 8.49)), (21.1, (6.86, 4.09))] {
        let nearest = r
            .collisions
            .iter()
            .min_by(|a, b| {
                (a.time_s - time_s)
                    .abs()
                    .total_cmp(&(b.time_s - time_s).abs())
            })
            .expect("contacts");
        assert_contact_within(nearest, CollisionKind::Robot, time_s, at, 0.3);
    }
    assert!(r.collisions.len() <= 3, "{:?}", r.collisions);
    assert_finish(&r.robots, &[35.2, 27.9], 0.05);
}
