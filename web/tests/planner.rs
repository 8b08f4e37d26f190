//! The page's planner state in headless Chromium: it plans through the core's front door
//! and shows what the core answers — the same plan, tree and node paths as the front door
//! run natively, a picked node's paths and low-level search, A*'s searched cells — and it
//! refuses what the core refuses, in the core's words.

use planlab::grid::{Cell, Grid};
use planlab::scenario::{Agent, Scenario};
use planlab::search::cbs::CbsOptions;
use planlab::search::planner::{cannot_plan, planner, Algorithm, PlannerOptions};
use planlab::stepper::Stepper;
use planlab_web::planner::{Mode, Planner, PlannerAction, DRAWN_NODES};
use std::rc::Rc;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

/// Two robots swapping the ends of a corridor with one passing pocket: they must split.
fn corridor() -> Scenario {
    let mut grid = Grid::new(5, 2).unwrap();
    for x in [0, 1, 3, 4] {
        grid.set_blocked(Cell::new(x, 1), true);
    }
    Scenario::new(
        grid,
        vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(4, 0)),
            Agent::new(2, Cell::new(4, 0), Cell::new(0, 0)),
        ],
    )
}

/// A 5 × 5 room with a pillar in the middle and one robot crossing it.
fn room() -> Scenario {
    let mut grid = Grid::new(5, 5).unwrap();
    grid.set_blocked(Cell::new(2, 2), true);
    Scenario::new(grid, vec![Agent::new(1, Cell::new(0, 2), Cell::new(4, 2))])
}

/// Plain CBS, so the tree has more than a root.
fn plain() -> PlannerOptions {
    PlannerOptions {
        cbs: CbsOptions {
            prioritize_conflicts: false,
            bypass: false,
            ..CbsOptions::default()
        },
        ..PlannerOptions::default()
    }
}

/// Runs the page's planner to its end, a frame at a time.
fn run(algorithm: Algorithm, options: PlannerOptions, scenario: &Scenario) -> Planner {
    let mut p = Planner::default()
        .apply(PlannerAction::Choose(algorithm, options))
        .apply(PlannerAction::Start(
            Rc::new(scenario.clone()),
            Mode::Running,
        ));
    for _ in 0..10_000 {
        if p.result.is_some() {
            return p;
        }
        p = p.apply(PlannerAction::Frame);
    }
    panic!("the planner did not finish");
}

#[wasm_bindgen_test]
fn cbs_in_the_page_is_the_front_door_s_cbs() {
    let s = corridor();
    let page = run(Algorithm::Cbs, plain(), &s);
    let mut core = planner(&s, Algorithm::Cbs, plain()).unwrap();
    let solution = core.run_to_end().solution().cloned().unwrap();
    let plan = page.result.clone().unwrap().unwrap();
    assert_eq!(*plan, solution.plan);
    assert_eq!(page.statistics.as_ref(), Some(&solution.statistics));
    assert_eq!(page.expansions, solution.statistics.high_level_expanded);
    assert!(page.tree_len() > 1, "plain CBS splits here");
    assert_eq!(page.tree_len(), core.tree_len());
    assert_eq!(*page.drawn_tree, core.tree_top(DRAWN_NODES));
    assert!(page.solution.is_some(), "the solution node is known");
    assert_eq!(page.solution, core.solution_node());
    let root = page.drawn_tree[0].clone();
    assert!(root.conflict.is_some(), "the root was split on a conflict");

    // Picking a node shows the core's paths for it; its search colours cells.
    let child = page.drawn_tree[1].view.id;
    let picked = page.apply(PlannerAction::Pick(child));
    assert_eq!(
        picked.node_paths.as_deref(),
        core.node_paths(child).as_ref()
    );
    assert_eq!(picked.shown_node(), core.tree_node(child));
    assert_eq!(picked.constraints_at(child), core.constraints_at(child));
    let searched = picked.apply(PlannerAction::ShowSearch(child));
    let shown = searched
        .node_search
        .clone()
        .expect("a child replanned one robot");
    assert_eq!(shown.node, child);
    assert!(!searched.closed.is_empty());
    assert_eq!(*searched.closed, shown.cells.closed());
    // Picking it again lets go: nothing of the node is drawn over the plan any more.
    let let_go = searched.apply(PlannerAction::Pick(child));
    assert_eq!(let_go.picked, None);
    assert!(let_go.node_paths.is_none() && let_go.node_search.is_none());
    assert!(let_go.closed.is_empty() && let_go.open.is_empty());
}

#[wasm_bindgen_test]
fn stepping_takes_one_node_at_a_time() {
    let s = Rc::new(corridor());
    let mut p = Planner::default()
        .apply(PlannerAction::Choose(Algorithm::Cbs, plain()))
        .apply(PlannerAction::Start(s, Mode::Paused))
        .apply(PlannerAction::Step);
    assert_eq!((p.tree_len(), p.expansions, p.expanded), (1, 0, Some(0)));
    p = p.apply(PlannerAction::Step);
    assert_eq!(p.expansions, 1);
    assert!(p.tree_len() >= 2 && p.node_paths.is_some());
    assert_eq!(p.mode, Mode::Paused);
}

#[wasm_bindgen_test]
fn a_star_plans_one_robot_and_shows_its_cells_and_refuses_more_in_the_core_s_words() {
    let two = corridor();
    let refused = run(Algorithm::SpaceTimeAstar, PlannerOptions::default(), &two);
    let why = cannot_plan(&two, Algorithm::SpaceTimeAstar).unwrap();
    assert_eq!(refused.result, Some(Err(why)));

    let page = run(
        Algorithm::SpaceTimeAstar,
        PlannerOptions::default(),
        &room(),
    );
    let plan = page.result.clone().unwrap().unwrap();
    assert_eq!(plan.makespan(), 6, "round the pillar");
    assert!(page.closed.contains(&Cell::new(0, 2)) && !page.open.is_empty());
    // `planlab plan` has no one-robot space-time A*: no statistics to export under its name.
    assert_eq!(page.statistics_of(&plan), None);
}
