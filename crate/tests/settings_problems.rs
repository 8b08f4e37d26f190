//! Settings validate to the same `Problem` lists as scenarios: a rollout or an NMPC run that
//! cannot be set up names every problem at once, each at the setting, robot or waypoint it is
//! about, not only the first.

use planlab::grid::{Cell, Grid};
use planlab::nmpc::controller::{NmpcController, NmpcSettings};
use planlab::plan::Plan;
use planlab::robot::collision::World;
use planlab::robot::model::RobotModel;
use planlab::robot::rollout::{Hold, Rollout, RolloutConfig};
use planlab::scenario::{Agent, AgentName, Problem, Scenario};

fn places(problems: &[Problem]) -> Vec<&str> {
    problems.iter().map(|p| p.at.as_str()).collect()
}

/// Two robots on a 4 × 1 corridor, each one cell along.
fn plan() -> Plan {
    Plan::from_cell_paths(
        &[AgentName::Int(1), AgentName::Int(2)],
        &[
            vec![Cell::new(0, 0), Cell::new(1, 0)],
            vec![Cell::new(3, 0), Cell::new(2, 0)],
        ],
    )
}

#[test]
fn a_rollout_with_two_bad_settings_and_a_plan_problem_reports_all_three() {
    let world = World::new(Grid::new(4, 1).unwrap(), 1.0).unwrap();
    let mut plan = plan();
    plan.agents[1].waypoints[1].y = f64::NAN;
    let mut config = RolloutConfig {
        dt: -0.05,
        ..RolloutConfig::default()
    };
    config.controller.max_linear = 0.0;
    let err = Rollout::new(world, &plan, config).err().unwrap();
    assert_eq!(
        places(&err.0),
        ["dt", "controller.max_linear", "schedule.2[1]"],
        "{err}"
    );
    assert_eq!(
        err.to_string(),
        "dt: control tick must be in (0, 1] s, got -0.05; \
         controller.max_linear: linear cap must be a positive number, got 0; \
         schedule.2[1]: robot 2: waypoint at t = 1 is not a finite point"
    );
}

#[test]
fn a_hold_is_named_by_its_place_in_the_list() {
    let world = World::new(Grid::new(4, 1).unwrap(), 1.0).unwrap();
    let hold = |robot: i64, waypoint: usize, seconds: f64| Hold {
        robot: AgentName::Int(robot),
        waypoint,
        seconds,
    };
    let config = RolloutConfig {
        holds: vec![hold(1, 1, 1.0), hold(7, 0, 1.0), hold(2, 5, -1.0)],
        ..RolloutConfig::default()
    };
    let err = Rollout::new(world, &plan(), config).err().unwrap();
    assert_eq!(
        places(&err.0),
        ["holds[1].robot", "holds[2].waypoint", "holds[2].seconds"],
        "{err}"
    );
}

#[test]
fn an_nmpc_run_with_two_bad_settings_and_a_plan_problem_reports_all_three() {
    let scenario = Scenario::new(
        Grid::new(4, 1).unwrap(),
        vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(1, 0)),
            Agent::new(2, Cell::new(3, 0), Cell::new(2, 0)),
        ],
    );
    let world = World::new(scenario.grid.clone(), 1.0).unwrap();
    let settings = NmpcSettings {
        horizon: 0,
        max_lag_m: -1.0,
        ..NmpcSettings::default()
    };
    let mut plan = plan();
    plan.agents[1].waypoints.pop();
    let err = NmpcController::new(
        &scenario,
        world,
        Some(&plan),
        RobotModel::default(),
        settings,
    )
    .err()
    .unwrap();
    assert_eq!(
        places(&err.0),
        ["horizon", "max_lag_m", "schedule.2"],
        "{err}"
    );
    assert_eq!(
        err.to_string(),
        "horizon: horizon 0 must be between 1 and 500 steps\n\
         max_lag_m: max lag -1 must be above 0\n\
         schedule.2: robot 2: the plan ends at (3, 0), not at its goal (2, 0)"
    );
}
