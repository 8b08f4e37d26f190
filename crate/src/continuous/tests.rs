//! Tests of the tree planners against independent geometric predicates.

use super::test_support::{brute_segment_clear, lab_grid};
use super::tree::{StageSearch, TreeAlgo, TreeParams};
use super::workspace::Workspace;
use super::*;
use crate::grid::Cell;
use crate::scenario::Agent;

fn params(samples: u32, ws: &Workspace) -> TreeParams {
    Params {
        samples,
        ..Params::default()
    }
    .tree_params(ws)
}

fn lab_search(algo: TreeAlgo, samples: u32, seed: u64) -> StageSearch {
    let ws = Arc::new(Workspace::new(&lab_grid(), 0.2));
    let p = params(samples, &ws);
    StageSearch::new(
        ws,
        algo,
        p,
        Point::new(9.0, 9.0),
        Point::new(6.0, 0.0),
        seed,
    )
}

#[test]
fn no_tree_edge_touches_an_inflated_obstacle() {
    let grid = lab_grid();
    for algo in [TreeAlgo::Rrt, TreeAlgo::RrtStar] {
        for seed in 0..3 {
            let mut s = lab_search(algo, 3000, seed);
            while !s.is_done() {
                s.step();
            }
            assert!(s.tree().len() > 50, "{algo:?} grew a tree");
            for (a, b) in s.tree().edges() {
                assert!(
                    brute_segment_clear(&grid, 0.2, a, b),
                    "{algo:?} seed {seed}: edge {a:?} -> {b:?} touches a wall"
                );
            }
        }
    }
}

#[test]
fn rrt_star_best_cost_never_increases_and_costs_match_paths() {
    let mut s = lab_search(TreeAlgo::RrtStar, 4000, 11);
    let mut best = f64::INFINITY;
    let mut improvements = 0;
    while !s.is_done() {
        let e = s.step();
        if let Some(c) = s.best_cost() {
            assert!(c <= best + 1e-12, "best cost rose from {best} to {c}");
            if e.improved_best.is_some() {
                improvements += 1;
            }
            best = c;
        }
    }
    assert!(
        improvements >= 2,
        "RRT* kept improving after its first path"
    );
    // Every node's stored cost is the length of its tree path (descendants were updated).
    for (id, n) in s.tree().nodes().iter().enumerate() {
        let len = geometry::polyline_length(&s.tree().path_to(id as u32));
        assert!(
            (n.cost - len).abs() < 1e-9,
            "node {id}: cost {} vs {len}",
            n.cost
        );
    }
}

#[test]
fn the_same_seed_grows_the_same_tree() {
    let grow = |seed| {
        let mut s = lab_search(TreeAlgo::RrtStar, 1500, seed);
        while !s.is_done() {
            s.step();
        }
        s.tree().nodes().to_vec()
    };
    assert_eq!(grow(5), grow(5));
    assert_ne!(grow(5), grow(6));
}

#[test]
fn plans_pass_through_every_stop_at_whole_time_steps() {
    let scenario = Scenario::new(
        lab_grid(),
        vec![Agent::new(1, Cell::new(9, 9), Cell::new(6, 0)).with_fetch(vec![Cell::new(9, 6)])],
    );
    for algo in [ContinuousAlgo::Rrt, ContinuousAlgo::RrtStar] {
        let p = Params {
            samples: 2000,
            ..Params::default()
        };
        let (plan, stats) = plan(&scenario, &algo, &p, 3).unwrap();
        let wps = &plan.agents[0].waypoints;
        let at = |w: &Waypoint| Point::new(w.x, w.y);
        assert_eq!(at(&wps[0]), Point::new(9.0, 9.0));
        assert!(wps.iter().any(|w| at(w) == Point::new(9.0, 6.0)));
        assert_eq!(at(wps.last().unwrap()), Point::new(6.0, 0.0));
        for (k, w) in wps.windows(2).enumerate() {
            assert_eq!(w[0].t as usize, k);
            assert_eq!(w[1].t, w[0].t + 1);
            assert!(at(&w[0]).dist(at(&w[1])) <= p.speed + 1e-9);
            assert!(brute_segment_clear(
                &scenario.grid,
                0.2,
                at(&w[0]),
                at(&w[1])
            ));
        }
        assert!(stats.path_length > 9.0);
        assert_plan_is_safe(&scenario, &plan, p.radius);
    }
}

#[test]
fn bad_settings_are_named() {
    let scenario = Scenario::new(
        lab_grid(),
        vec![Agent::new(1, Cell::new(9, 9), Cell::new(6, 0))],
    );
    let p = Params {
        radius: 0.7,
        samples: 0,
        ..Params::default()
    };
    let Err(PlanFailure::Invalid(problems)) = plan(&scenario, &ContinuousAlgo::Rrt, &p, 0) else {
        panic!("bad settings were accepted");
    };
    let at: Vec<&str> = problems.iter().map(|p| p.at.as_str()).collect();
    assert_eq!(at, ["radius", "samples"]);
}

#[test]
fn an_unreachable_goal_is_a_clear_failure() {
    let mut g = lab_grid();
    // Wall the goal (6, 0) in.
    for c in [Cell::new(5, 0), Cell::new(7, 0), Cell::new(6, 1)] {
        g.set_blocked(c, true);
    }
    let scenario = Scenario::new(g, vec![Agent::new(1, Cell::new(9, 9), Cell::new(6, 0))]);
    let p = Params {
        samples: 500,
        ..Params::default()
    };
    let err = plan(&scenario, &ContinuousAlgo::RrtStar, &p, 0).unwrap_err();
    assert!(matches!(err, PlanFailure::NoPath { .. }), "{err}");
    assert!(
        err.to_string().contains("no path found for stage 0"),
        "{err}"
    );
}

#[test]
fn rrt_star_is_never_shorter_than_the_exact_shortest_path() {
    let ws = Arc::new(Workspace::new(&lab_grid(), 0.2));
    let (from, to) = (Point::new(9.0, 9.0), Point::new(6.0, 0.0));
    let (optimal, _) = visibility::shortest_path(&ws, from, to).unwrap();
    for seed in 0..3 {
        let mut s = StageSearch::new(
            ws.clone(),
            TreeAlgo::RrtStar,
            params(3000, &ws),
            from,
            to,
            seed,
        );
        while !s.is_done() {
            s.step();
        }
        let len = s.best_cost().unwrap();
        assert!(
            len >= optimal - 1e-9,
            "seed {seed}: {len} < optimum {optimal}"
        );
        assert!(
            len < optimal * 1.25,
            "seed {seed}: {len} far above optimum {optimal}"
        );
    }
}

/// The student's fetch task: env_2.yaml's robots, with env_2.yaml's goals as fetch points
/// and env_2_stage.yaml's goals as goals.
fn lab_fetch_scenario() -> Scenario {
    Scenario::new(
        lab_grid(),
        vec![
            Agent::new(1, Cell::new(9, 9), Cell::new(3, 0)).with_fetch(vec![Cell::new(9, 6)]),
            Agent::new(2, Cell::new(0, 9), Cell::new(6, 0)).with_fetch(vec![Cell::new(0, 6)]),
        ],
    )
}

fn motions_of(plan: &Plan) -> Vec<Vec<Point>> {
    plan.agents
        .iter()
        .map(|a| a.waypoints.iter().map(|w| Point::new(w.x, w.y)).collect())
        .collect()
}

/// Independent checks of a multi-robot plan: separation over continuous time, walls, stops;
/// by the project's checker and by this file's own brute force.
fn assert_plan_is_safe(scenario: &Scenario, plan: &Plan, r: f64) {
    let violations = crate::check::check_continuous_plan(scenario, plan, r);
    assert!(violations.is_empty(), "{violations:?}");
    let motions = motions_of(plan);
    let sep = test_support::min_separation(&motions);
    assert!(sep >= 2.0 * r - 1e-9, "robots come within {sep}");
    for (agent, m) in scenario.agents.iter().zip(&motions) {
        for w in m.windows(2) {
            assert!(
                brute_segment_clear(&scenario.grid, r, w[0], w[1]),
                "robot {} hits a wall",
                agent.name
            );
        }
        let mut at = 0;
        for stop in agent.stops() {
            let p = Workspace::cell_centre(stop);
            at += m[at..]
                .iter()
                .position(|&q| q == p)
                .expect("passes every stop in order");
        }
        assert_eq!(*m.last().unwrap(), Workspace::cell_centre(agent.goal));
    }
}

#[test]
fn cbs_plans_on_the_lab_fetch_task_keep_robots_apart() {
    let scenario = lab_fetch_scenario();
    for algo in [
        ContinuousAlgo::CbsRrt,
        ContinuousAlgo::CbsRrtStar,
        ContinuousAlgo::Hybrid(StageChoice::AStarThenRrtStar),
    ] {
        let p = Params {
            samples: 1500,
            ..Params::default()
        };
        let (plan, stats) =
            plan(&scenario, &algo, &p, 1).unwrap_or_else(|e| panic!("{algo:?}: {e}"));
        assert_plan_is_safe(&scenario, &plan, p.radius);
        assert!(stats.cbs_nodes >= 1);
    }
}

#[test]
fn crossing_robots_are_separated_by_waiting() {
    let scenario = Scenario::new(
        crate::grid::Grid::new(5, 5).unwrap(),
        vec![
            Agent::new(1, Cell::new(0, 2), Cell::new(4, 2)),
            Agent::new(2, Cell::new(2, 0), Cell::new(2, 4)),
        ],
    );
    let p = Params {
        samples: 800,
        ..Params::default()
    };
    // Alone, both would be at the centre at the same time.
    let err = plan(&scenario, &ContinuousAlgo::RrtStar, &p, 0).unwrap_err();
    assert!(matches!(err, PlanFailure::Collision { .. }), "{err}");
    for algo in [
        ContinuousAlgo::CbsRrtStar,
        ContinuousAlgo::Hybrid(StageChoice::All(StagePlanner::GridAStar)),
    ] {
        let (plan, stats) = plan(&scenario, &algo, &p, 0).unwrap();
        assert_plan_is_safe(&scenario, &plan, p.radius);
        // The root is the independent plan, which collides.
        assert!(stats.cbs_nodes > 1, "{algo:?} had a conflict to resolve");
    }
}

#[test]
fn an_impossible_swap_is_a_clear_cbs_failure() {
    // A one-cell-wide corridor: the robots can never pass each other.
    let scenario = Scenario::new(
        crate::grid::Grid::new(5, 1).unwrap(),
        vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(4, 0)),
            Agent::new(2, Cell::new(4, 0), Cell::new(0, 0)),
        ],
    );
    let p = Params {
        samples: 300,
        cbs_node_limit: 20,
        ..Params::default()
    };
    let algo = ContinuousAlgo::Hybrid(StageChoice::All(StagePlanner::GridAStar));
    let err = plan(&scenario, &algo, &p, 0).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("CBS gave up after 20 high-level nodes")
            || text.contains("every branch failed"),
        "{text}"
    );
}

#[test]
fn a_robot_detours_round_one_parked_in_its_way() {
    // Robot 2 never moves; robot 1's straight line runs through it.
    let scenario = Scenario::new(
        crate::grid::Grid::new(5, 3).unwrap(),
        vec![
            Agent::new(1, Cell::new(0, 1), Cell::new(4, 1)),
            Agent::new(2, Cell::new(2, 1), Cell::new(2, 1)),
        ],
    );
    let p = Params {
        samples: 1500,
        ..Params::default()
    };
    for algo in [
        ContinuousAlgo::CbsRrtStar,
        ContinuousAlgo::Hybrid(StageChoice::All(StagePlanner::GridAStar)),
    ] {
        let (plan, stats) =
            plan(&scenario, &algo, &p, 4).unwrap_or_else(|e| panic!("{algo:?}: {e}"));
        assert_plan_is_safe(&scenario, &plan, p.radius);
        assert!(stats.path_length > 4.0, "{algo:?} went round");
    }
}

#[test]
fn stepping_the_cbs_search_gives_the_plan_and_a_tree_of_conflicts() {
    // The playground steps `cbs_search` one node at a time; it must end where `plan` does,
    // and each expanded node must carry the conflict it was split on.
    let scenario = Scenario::new(
        crate::grid::Grid::new(5, 5).unwrap(),
        vec![
            Agent::new(1, Cell::new(0, 2), Cell::new(4, 2)),
            Agent::new(2, Cell::new(2, 0), Cell::new(2, 4)),
        ],
    );
    let p = Params {
        samples: 800,
        ..Params::default()
    };
    let algo = ContinuousAlgo::CbsRrtStar;
    let choice = algo.stage_choice().unwrap();
    let mut cbs = cbs_search(&scenario, &choice, &p, 3).unwrap();
    let solution = loop {
        match cbs.step() {
            crate::stepper::Step::Working(ccbs::CbsEvent::Expanded { node, conflict, .. }) => {
                assert_eq!(cbs.nodes()[node as usize].conflict(), Some(conflict))
            }
            crate::stepper::Step::Working(_) => {}
            crate::stepper::Step::Finished(outcome) => break outcome.unwrap(),
        }
    };
    assert!(cbs.nodes().len() > 1);
    assert!(cbs.nodes()[solution.node as usize].conflict().is_none());
    let (planned, _) = plan(&scenario, &algo, &p, 3).unwrap();
    assert_eq!(plan_from_motions(&scenario, &solution.motions()), planned);
    assert!(ContinuousAlgo::RrtStar.stage_choice().is_none());
    let bad = Params { radius: 0.7, ..p };
    assert!(matches!(
        cbs_search(&scenario, &choice, &bad, 3),
        Err(PlanFailure::Invalid(_))
    ));
}
