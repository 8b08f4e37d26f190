//! NMPC on the course's own maps: every robot reaches its goal through its fetch points
//! without a collision when it tracks a plan, and the seed's straight-line setup stalls at
//! a wall on the final-challenge map.

use planlab::io::read_two_stage;
use planlab::nmpc::controller::{NmpcController, NmpcSettings};
use planlab::nmpc::reference::ReferenceMode;
use planlab::plan::Plan;
use planlab::robot::collision::World;
use planlab::robot::model::RobotModel;
use planlab::scenario::Scenario;
use planlab::stepper::{Step, Stepper};

const LAB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/fixtures/lab");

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
