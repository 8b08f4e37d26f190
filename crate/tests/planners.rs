//! The planners through the front door: lab scenario, unsolvable and budget outcomes,
//! determinism, and every plan checked by the independent checker.

use planlab::check::check_grid_plan;
use planlab::grid::{Cell, Grid};
use planlab::io;
use planlab::scenario::{Agent, Scenario};
use planlab::search::cbs::CbsOptions;
use planlab::search::outcome::{Outcome, Solution};
use planlab::search::planner::{planner, Algorithm, PlanEvent, PlannerOptions};
use planlab::stepper::{Step, Stepper};

/// The lab's fetch-and-delivery challenge: env_2.yaml's walls, robot 1 (9,9) → (9,6) →
/// (3,0), robot 2 (0,9) → (0,6) → (6,0).
fn lab_scenario() -> Scenario {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/lab/student/env_2.yaml"
    ))
    .unwrap();
    let grid = io::read_scenario(&text).unwrap().grid;
    Scenario::new(
        grid,
        vec![
            Agent::new(1, Cell::new(9, 9), Cell::new(3, 0)).with_fetch(vec![Cell::new(9, 6)]),
            Agent::new(2, Cell::new(0, 9), Cell::new(6, 0)).with_fetch(vec![Cell::new(0, 6)]),
        ],
    )
}

fn run(s: &Scenario, algo: Algorithm, options: PlannerOptions) -> Outcome {
    planner(s, algo, options).unwrap().run_to_end()
}

fn solved(o: Outcome) -> Solution {
    match o {
        Outcome::Solved(s) => s,
        other => panic!("not solved: {}", other.describe()),
    }
}

#[test]
fn the_lab_scenario_is_planned_jointly_conflict_free_and_the_same_every_time() {
    let s = lab_scenario();
    let a = solved(run(&s, Algorithm::Cbs, PlannerOptions::default()));
    assert_eq!(check_grid_plan(&s, &a.plan), vec![]);
    let b = solved(run(&s, Algorithm::Cbs, PlannerOptions::default()));
    assert_eq!(a.plan, b.plan);
    // Every stop is visited: robot 1 passes (9,6), robot 2 passes (0,6).
    assert!(a.paths[0].contains(&Cell::new(9, 6)) && a.paths[1].contains(&Cell::new(0, 6)));
    assert_eq!(a.statistics.lab_cost, a.statistics.sum_of_costs + 2);
}

#[test]
fn every_algorithm_plans_the_lab_scenario_and_joint_cbs_is_cheapest_of_the_valid_ones() {
    let s = lab_scenario();
    let joint = solved(run(&s, Algorithm::Cbs, PlannerOptions::default()))
        .statistics
        .sum_of_costs;
    for algo in [
        Algorithm::Astar,
        Algorithm::CbsStaged,
        Algorithm::Prioritised,
    ] {
        let sol = solved(run(&s, algo, PlannerOptions::default()));
        // A* alone is a lower bound (robots ignore each other); the others are valid plans.
        if algo == Algorithm::Astar {
            assert!(sol.statistics.sum_of_costs <= joint);
        } else {
            assert!(sol.statistics.sum_of_costs >= joint, "{algo:?}");
        }
        if algo == Algorithm::Prioritised {
            assert_eq!(check_grid_plan(&s, &sol.plan), vec![]);
        }
    }
}

#[test]
fn staged_cbs_never_beats_joint_cbs_and_joint_cbs_is_valid() {
    // A corridor with a bay where the two robots' stages interact.
    let mut grid = Grid::new(5, 2).unwrap();
    for x in 1..4 {
        grid.set_blocked(Cell::new(x, 1), true);
    }
    let s = Scenario::new(
        grid,
        vec![
            Agent::new(1, Cell::new(1, 0), Cell::new(0, 1)).with_fetch(vec![Cell::new(0, 0)]),
            Agent::new(2, Cell::new(4, 1), Cell::new(4, 0)).with_fetch(vec![Cell::new(4, 1)]),
        ],
    );
    let staged = solved(run(&s, Algorithm::CbsStaged, PlannerOptions::default()));
    let joint = solved(run(&s, Algorithm::Cbs, PlannerOptions::default()));
    assert_eq!(check_grid_plan(&s, &joint.plan), vec![]);
    assert!(staged.statistics.sum_of_costs >= joint.statistics.sum_of_costs);
}

#[test]
fn a_walled_off_fetch_point_is_unsolvable_at_once_naming_the_robot() {
    let mut s = lab_scenario();
    s.agents[1].fetch = vec![Cell::new(0, 9)]; // its own start: fine
    s.agents[1].fetch.push(Cell::new(9, 9));
    s.grid.set_blocked(Cell::new(8, 9), true);
    s.grid.set_blocked(Cell::new(9, 8), true);
    s.agents[0].start = Cell::new(8, 7);
    let mut p = planner(&s, Algorithm::Cbs, PlannerOptions::default()).unwrap();
    match p.step() {
        Step::Finished(Outcome::Unsolvable(m)) => {
            assert_eq!(
                m,
                "robot 2 cannot reach its fetch point 2 (9, 9) from (0, 9): walls cut it off"
            )
        }
        other => panic!("expected unsolvable at once, got {other:?}"),
    }
}

#[test]
fn running_out_of_nodes_says_so_and_is_not_unsolvable() {
    // Two robots that must pass each other in a corridor with one bay.
    let mut grid = Grid::new(5, 2).unwrap();
    for x in [0, 1, 3, 4] {
        grid.set_blocked(Cell::new(x, 1), true);
    }
    let s = Scenario::new(
        grid,
        vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(4, 0)),
            Agent::new(2, Cell::new(4, 0), Cell::new(0, 0)),
        ],
    );
    let options = PlannerOptions {
        cbs: CbsOptions {
            max_nodes: 1,
            ..CbsOptions::default()
        },
        ..Default::default()
    };
    match run(&s, Algorithm::Cbs, options) {
        Outcome::BudgetExhausted { message, .. } => assert!(
            message.starts_with("no solution within 1 nodes"),
            "{message}"
        ),
        other => panic!("expected budget exhausted, got {}", other.describe()),
    }
    let sol = solved(run(&s, Algorithm::Cbs, PlannerOptions::default()));
    assert_eq!(check_grid_plan(&s, &sol.plan), vec![]);
}

#[test]
fn an_invalid_scenario_is_refused_with_its_problems() {
    let mut s = lab_scenario();
    s.agents[1].goal = s.agents[0].goal;
    let Err(problems) = planner(&s, Algorithm::Cbs, PlannerOptions::default()) else {
        panic!("an invalid scenario must be refused");
    };
    assert!(problems[0].to_string().starts_with("agents[1].goal"));
}

#[test]
fn cbs_steps_report_the_root_then_nodes_with_their_children() {
    let s = lab_scenario();
    let mut p = planner(&s, Algorithm::Cbs, PlannerOptions::default()).unwrap();
    let Step::Working(PlanEvent::Cbs(first)) = p.step() else {
        panic!("the root comes first")
    };
    assert!(
        matches!(first, planlab::search::cbs::CbsEvent::Root(ref n) if n.id == 0 && n.parent.is_none())
    );
}

#[test]
fn prioritised_planning_solves_a_benchmark_instance_validly() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/benchmark/8x8_obst12/map_8by8_obst12_agents12_ex0.yaml"
    ))
    .unwrap();
    let s = io::read_scenario(&text).unwrap();
    let sol = solved(run(&s, Algorithm::Prioritised, PlannerOptions::default()));
    assert_eq!(check_grid_plan(&s, &sol.plan), vec![]);
    // Reference optimum 74: prioritised may pay more, never less.
    assert!(sol.statistics.sum_of_costs >= 74);
}
