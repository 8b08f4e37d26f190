//! The page's planner state and the worker's session in headless Chromium, side by side
//! with no worker between them (every message still goes through the worker's codec): the
//! page shows what the core answers — the same plan, tree and node paths as the front door
//! run natively, a picked node's paths and low-level search, A*'s searched cells — refuses
//! what the core refuses, in the core's words, and takes nothing from an older search.

use gloo_worker::Codec;
use planlab::grid::{Cell, Grid};
use planlab::scenario::{Agent, Scenario};
use planlab::search::cbs::CbsOptions;
use planlab::search::planner::{cannot_plan, planner, Algorithm, PlannerOptions};
use planlab::stepper::Stepper;
use planlab_web::browser::now_ms;
use planlab_web::planner::{Mode, Planner, PlannerAction, DRAWN_NODES};
use planlab_web::planner_worker::Json;
use planlab_web::session::{Pace, PlannerSession, Request, Update, TREE_NODES_PER_UPDATE};
use serde::{de::DeserializeOwned, Serialize};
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

/// Four robots trading places in a 9 × 3 corridor with one passing pocket: classic CBS's
/// tree grows by thousands of nodes a slice.
fn long_corridor() -> Scenario {
    let mut grid = Grid::new(9, 3).unwrap();
    for x in 0..9 {
        grid.set_blocked(Cell::new(x, 0), true);
        if x != 4 {
            grid.set_blocked(Cell::new(x, 2), true);
        }
    }
    let robot =
        |name: i64, from: i32, to: i32| Agent::new(name, Cell::new(from, 1), Cell::new(to, 1));
    Scenario::new(
        grid,
        vec![
            robot(1, 0, 8),
            robot(2, 8, 0),
            robot(3, 1, 7),
            robot(4, 7, 1),
        ],
    )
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

/// What crosses the worker boundary, crossed: encoded and decoded by the worker's codec.
fn crossed<T: Serialize + DeserializeOwned>(message: &T) -> T {
    Json::decode(Json::encode(message))
}

/// The page's planner and the worker's session, wired as the worker wires them.
#[derive(Default)]
struct Bench {
    page: Planner,
    session: PlannerSession,
}

impl Bench {
    /// The page takes `action`; the session answers its requests.
    fn act(&mut self, action: PlannerAction) -> &Planner {
        let (page, requests) = self.page.apply(action);
        self.page = page;
        for request in requests {
            if let Some(update) = self.session.handle(crossed(&request), &mut now_ms) {
                self.deliver(update);
            }
        }
        &self.page
    }

    fn deliver(&mut self, update: Update) {
        let update = Rc::new(crossed(&update));
        self.page = self.page.apply(PlannerAction::Update(update)).0;
    }

    /// One tick of the worker's loop: a slice of work, then what it did.
    fn tick(&mut self) {
        self.session.work(&mut now_ms);
        let update = self.session.update();
        self.deliver(update);
    }
}

/// Runs the page's planner to its end, a tick at a time.
fn run(algorithm: Algorithm, options: PlannerOptions, scenario: &Scenario) -> Bench {
    let mut bench = Bench::default();
    bench.act(PlannerAction::Choose(algorithm, options));
    bench.act(PlannerAction::Start(
        Rc::new(scenario.clone()),
        Mode::Running,
    ));
    for _ in 0..10_000 {
        if bench.page.result.is_some() && !bench.session.is_working() {
            return bench;
        }
        bench.tick();
    }
    panic!("the planner did not finish");
}

#[wasm_bindgen_test]
fn cbs_in_the_page_is_the_front_door_s_cbs() {
    let s = corridor();
    let mut bench = run(Algorithm::Cbs, plain(), &s);
    let page = bench.page.clone();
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
    assert_eq!(page.mode, Mode::Paused, "a finished search pauses");
    let root = page.drawn_tree[0].clone();
    assert!(root.conflict.is_some(), "the root was split on a conflict");

    // Picking a node shows the core's paths for it; its search colours cells.
    let child = page.drawn_tree[1].view.id;
    let picked = bench.act(PlannerAction::Pick(child)).clone();
    assert_eq!(picked.picked, Some(child));
    assert_eq!(
        picked.node_paths.as_deref(),
        core.node_paths(child).as_ref()
    );
    assert_eq!(picked.shown_node(), core.tree_node(child));
    assert_eq!(picked.constraints_at(child), core.constraints_at(child));
    assert!(!picked.constraints_at(child).is_empty());
    // The plan is the one found: picking does not send it again (play-back keeps its copy).
    assert!(Rc::ptr_eq(
        picked.result.as_ref().unwrap().as_ref().unwrap(),
        &plan
    ));
    let searched = bench.act(PlannerAction::ShowSearch(child)).clone();
    let shown = searched
        .node_search
        .clone()
        .expect("a child replanned one robot");
    assert_eq!(shown.node, child);
    assert!(!searched.closed.is_empty());
    assert_eq!(*searched.closed, shown.cells.closed());
    // Picking it again lets go: nothing of the node is drawn over the plan any more.
    let let_go = bench.act(PlannerAction::Pick(child)).clone();
    assert_eq!(let_go.picked, None);
    assert!(let_go.node_paths.is_none() && let_go.node_search.is_none());
    assert!(let_go.closed.is_empty() && let_go.open.is_empty());
}

#[wasm_bindgen_test]
fn stepping_takes_one_node_at_a_time() {
    let s = Rc::new(corridor());
    let mut bench = Bench::default();
    bench.act(PlannerAction::Choose(Algorithm::Cbs, plain()));
    bench.act(PlannerAction::Start(s, Mode::Paused));
    let p = bench.act(PlannerAction::Step);
    assert_eq!((p.tree_len(), p.expansions, p.expanded), (1, 0, Some(0)));
    assert!(p
        .narration
        .as_deref()
        .is_some_and(|told| told.starts_with("Node 0, the root")));
    let p = bench.act(PlannerAction::Step);
    assert_eq!(p.expansions, 1);
    assert!(p.tree_len() >= 2 && p.node_paths.is_some());
    assert_eq!(p.mode, Mode::Paused);
    assert!(
        !bench.session.is_working(),
        "a step leaves the session paused"
    );
}

#[wasm_bindgen_test]
fn watching_takes_the_watch_speed_s_steps_per_tick_and_pause_stops_the_session() {
    let mut bench = Bench::default();
    bench.act(PlannerAction::Choose(
        Algorithm::SpaceTimeAstar,
        PlannerOptions::default(),
    ));
    let (page, requests) = bench.page.apply(PlannerAction::Slower);
    assert!(requests.is_empty(), "nothing is being watched yet");
    bench.page = page;
    bench.act(PlannerAction::Start(Rc::new(room()), Mode::Watching));
    assert_eq!(bench.session.pace(), Pace::Watch(2));
    // A clock that stands still: only the step count ends a tick.
    bench.session.work(&mut || 0.0);
    assert_eq!(bench.session.update().expansions, 2);
    // Faster while watching tells the session the new speed.
    let (_, requests) = bench.page.apply(PlannerAction::Faster);
    assert_eq!(requests, vec![Request::SetPace(Pace::Watch(5))]);

    let paused = bench.act(PlannerAction::SetMode(Mode::Paused)).expansions;
    assert!(!bench.session.is_working());
    bench.session.work(&mut || 0.0);
    assert_eq!(bench.session.update().expansions, paused, "paused: no work");
}

#[wasm_bindgen_test]
fn the_page_takes_nothing_from_an_older_search_and_the_tree_and_plan_come_once() {
    let s = Rc::new(corridor());
    let mut old = Bench::default();
    old.act(PlannerAction::Choose(Algorithm::Cbs, plain()));
    old.act(PlannerAction::Start(s.clone(), Mode::Running));
    // A clock that stands still: the slice runs to the end.
    old.session.work(&mut || 0.0);
    let late = old.session.update();
    assert!(late.finished.is_some());
    // The page has started again (an edit replans live) before the old search's update came.
    let restarted = old.act(PlannerAction::Start(s, Mode::Paused)).clone();
    let (after, requests) = restarted.apply(PlannerAction::Update(Rc::new(late)));
    assert!(requests.is_empty());
    assert!(
        after == restarted,
        "an older search's update changes nothing"
    );
    assert_eq!((after.expansions, after.tree_len()), (0, 0));
    assert!(after.result.is_none());

    let mut bench = run(Algorithm::Cbs, plain(), &corridor());
    let again = bench.session.update();
    assert!(again.tree.is_empty(), "no drawn node changed since");
    assert_eq!(again.finished, None, "the end is sent once");
    assert_eq!(again.solution, bench.page.solution);
}

#[wasm_bindgen_test]
fn an_update_rendered_in_place_of_older_ones_keeps_their_tree_and_end() {
    let mut bench = Bench::default();
    bench.act(PlannerAction::Choose(Algorithm::Cbs, plain()));
    bench.act(PlannerAction::Start(Rc::new(corridor()), Mode::Running));
    // A clock that stands still: the slice runs to the end.
    bench.session.work(&mut || 0.0);
    let last_slice = bench.session.update();
    assert!(!last_slice.tree.is_empty() && last_slice.finished.is_some());
    let newest = bench.session.handle(Request::Pick(0), &mut now_ms).unwrap();
    assert!(newest.tree.is_empty() && newest.finished.is_none());
    let merged = newest.clone().after(last_slice.clone());
    assert_eq!(merged.tree, last_slice.tree);
    assert_eq!(merged.finished, last_slice.finished);
    assert_eq!(merged.picked, Some(0));
    // An older search's update brings nothing to a newer one's.
    let other = Update {
        run: newest.run + 1,
        ..Update::default()
    };
    assert_eq!(other.clone().after(newest), other);
}

#[wasm_bindgen_test]
fn requests_cross_the_worker_boundary_with_every_kind_of_robot_name() {
    let mut s = corridor();
    s.agents[1].name = "agent1".into();
    let start = Request::Start {
        run: 3,
        scenario: s,
        algorithm: Algorithm::Eecbs,
        options: plain(),
        pace: Pace::Watch(20),
    };
    assert_eq!(crossed(&start), start);
}

#[wasm_bindgen_test]
fn a_star_plans_one_robot_and_shows_its_cells_and_refuses_more_in_the_core_s_words() {
    let two = corridor();
    let refused = run(Algorithm::SpaceTimeAstar, PlannerOptions::default(), &two).page;
    let why = cannot_plan(&two, Algorithm::SpaceTimeAstar).unwrap();
    assert_eq!(refused.result, Some(Err(why)));

    let page = run(
        Algorithm::SpaceTimeAstar,
        PlannerOptions::default(),
        &room(),
    )
    .page;
    let plan = page.result.clone().unwrap().unwrap();
    assert_eq!(plan.makespan(), 6, "round the pillar");
    assert!(page.closed.contains(&Cell::new(0, 2)) && !page.open.is_empty());
    // `planlab plan` has no one-robot space-time A*: no statistics to export under its name.
    assert_eq!(page.statistics_of(&plan), None);
}

#[wasm_bindgen_test]
fn a_worker_that_never_answers_is_reported_and_one_that_answers_is_not() {
    let s = Rc::new(corridor());
    // No worker: the start goes nowhere.
    let (silent, _) = Planner::default().apply(PlannerAction::Start(s.clone(), Mode::Running));
    let run = silent
        .awaiting_worker()
        .expect("a started search waits on the worker");
    let (told, requests) = silent.apply(PlannerAction::WorkerSilent(run));
    assert!(requests.is_empty());
    assert!(
        matches!(&told.result, Some(Err(m)) if m.contains("planlab-worker.js")),
        "{:?}",
        told.result
    );
    assert_eq!(told.mode, Mode::Paused);
    assert_eq!(told.awaiting_worker(), None);
    // A worker that answers: nothing waits on it, and a timer set before it answered
    // changes nothing.
    let mut bench = Bench::default();
    bench.act(PlannerAction::Start(s, Mode::Paused));
    assert_eq!(bench.page.awaiting_worker(), None);
    let (after, _) = bench.page.apply(PlannerAction::WorkerSilent(run));
    assert!(after.result.is_none());
}

#[wasm_bindgen_test]
fn a_tree_made_faster_than_it_is_sent_reaches_the_page_in_batches_and_whole() {
    let options = PlannerOptions {
        cbs: CbsOptions::classic(),
        ..PlannerOptions::default()
    };
    let s = long_corridor();
    let mut bench = Bench::default();
    bench.act(PlannerAction::Choose(Algorithm::Cbs, options));
    bench.act(PlannerAction::Start(Rc::new(s.clone()), Mode::Running));
    // Run until the core's tree is past what the page draws, then pause: the tree is still
    // being sent, a batch an update.
    let mut batches = 0;
    let mut tick = |bench: &mut Bench| {
        bench.session.work(&mut now_ms);
        let update = bench.session.update();
        let had = bench.page.drawn_tree.len() as u32;
        let new = update.tree.iter().filter(|n| n.view.id >= had).count() as u32;
        assert!(
            new <= TREE_NODES_PER_UPDATE,
            "{new} new nodes in one update"
        );
        batches += usize::from(new > 0);
        bench.deliver(update);
    };
    for _ in 0..1_000 {
        if bench.page.tree_len() > 2 * DRAWN_NODES {
            break;
        }
        tick(&mut bench);
    }
    assert!(
        bench.page.tree_len() > 2 * DRAWN_NODES,
        "the tree grew past the drawn part"
    );
    bench.act(PlannerAction::SetMode(Mode::Paused));
    while bench.session.is_working() {
        tick(&mut bench);
    }
    assert!(batches >= DRAWN_NODES / TREE_NODES_PER_UPDATE as usize);
    // The page has the core's top of the tree, as a search stepped as often would have.
    let mut core = planner(&s, Algorithm::Cbs, options).unwrap();
    for _ in 0..=bench.page.expansions {
        core.step();
    }
    assert_eq!(core.tree_len(), bench.page.tree_len());
    assert_eq!(*bench.page.drawn_tree, core.tree_top(DRAWN_NODES));
}
