//! The RRT panel's session and component in headless Chromium: the panel grows exactly the
//! trees the core's `plan` grows (the CLI's `--seed`), costs only fall, rewire highlights
//! fade, a frame stops at its time budget, bad settings are named, and the mounted panel
//! steps when its button is pressed.

use planlab::continuous::tree::TreeAlgo;
use planlab::continuous::{plan, ContinuousAlgo, Params};
use planlab::grid::{Cell, Grid};
use planlab::scenario::{Agent, Scenario};
use planlab_web::components::rrt_panel::session::{RrtSession, Settings, REWIRE_HIGHLIGHT_FRAMES};
use planlab_web::components::rrt_panel::{RrtPanel, RrtPanelProps};
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::HtmlElement;

wasm_bindgen_test_configure!(run_in_browser);

/// A 6 × 6 arena with a wall in the middle; one robot going round it via a fetch point.
fn scenario() -> Scenario {
    let mut grid = Grid::new(6, 6).unwrap();
    for y in 1..5 {
        grid.set_blocked(Cell::new(3, y), true);
    }
    Scenario::new(
        grid,
        vec![Agent::new(1, Cell::new(0, 0), Cell::new(5, 0)).with_fetch(vec![Cell::new(1, 5)])],
    )
}

fn settings(algo: TreeAlgo, samples: u32, seed: u64) -> Settings {
    Settings {
        algo,
        agent: 0,
        params: Params {
            samples,
            ..Params::default()
        },
        seed,
    }
}

fn no_clock() -> impl FnMut() -> f64 {
    || 0.0
}

fn run_to_end(session: &mut RrtSession) {
    while !session.is_finished() {
        session.run_frame(u64::MAX, f64::INFINITY, &mut no_clock());
    }
}

#[wasm_bindgen_test]
fn the_panel_grows_the_trees_that_plan_grows_for_the_same_seed() {
    let scenario = scenario();
    for (algo, name) in [(TreeAlgo::Rrt, "rrt"), (TreeAlgo::RrtStar, "rrt-star")] {
        let s = settings(algo, 700, 11);
        let mut session = RrtSession::new(&scenario, s).unwrap();
        run_to_end(&mut session);
        assert!(
            matches!(session.outcome(), Some(Ok(_))),
            "{name} found a path"
        );
        let (_, stats) = plan(
            &scenario,
            &ContinuousAlgo::parse(name).unwrap(),
            &s.params,
            s.seed,
        )
        .unwrap();
        let stages = session.search().stages();
        assert_eq!(stats.trees.len(), stages.len());
        for (snapshot, stage) in stats.trees.iter().zip(stages) {
            let edges: Vec<_> = stage.tree().edges().collect();
            assert_eq!(snapshot.edges, edges, "{name}, stage {}", snapshot.stage);
        }
        let samples: u64 = stages.iter().map(|s| s.samples_done() as u64).sum();
        assert_eq!(session.samples(), samples);
    }
}

#[wasm_bindgen_test]
fn another_seed_grows_another_tree() {
    let grow = |seed| {
        let mut s = RrtSession::new(&scenario(), settings(TreeAlgo::RrtStar, 300, seed)).unwrap();
        s.run_frame(200, f64::INFINITY, &mut no_clock());
        s.search().stages()[0].tree().edges().collect::<Vec<_>>()
    };
    assert_eq!(grow(3), grow(3));
    assert_ne!(grow(3), grow(4));
}

#[wasm_bindgen_test]
fn rrt_star_costs_only_fall_and_end_at_each_stages_best() {
    let mut session = RrtSession::new(&scenario(), settings(TreeAlgo::RrtStar, 1500, 5)).unwrap();
    run_to_end(&mut session);
    let stages = session.search().stages();
    for (k, stage) in stages.iter().enumerate() {
        let costs: Vec<_> = session.costs().iter().filter(|c| c.stage == k).collect();
        assert!(costs.len() >= 2, "stage {k} improved after its first path");
        for w in costs.windows(2) {
            assert!(w[1].cost < w[0].cost && w[1].samples > w[0].samples);
        }
        assert_eq!(Some(costs.last().unwrap().cost), stage.best_cost());
        let optimum = session.optimal()[k].unwrap();
        assert!(stage.best_cost().unwrap() >= optimum - 1e-9);
    }
}

#[wasm_bindgen_test]
fn rewired_edges_stay_highlighted_for_a_few_frames_only() {
    let mut session = RrtSession::new(&scenario(), settings(TreeAlgo::RrtStar, 3000, 2)).unwrap();
    session.run_frame(1500, f64::INFINITY, &mut no_clock());
    assert!(
        session.recent_rewires().count() > 0,
        "RRT* rewired something"
    );
    for _ in 0..REWIRE_HIGHLIGHT_FRAMES {
        session.run_frame(0, f64::INFINITY, &mut no_clock());
    }
    assert_eq!(session.recent_rewires().count(), 0);
}

#[wasm_bindgen_test]
fn a_frame_stops_at_its_time_budget() {
    let mut session = RrtSession::new(&scenario(), settings(TreeAlgo::RrtStar, 5000, 2)).unwrap();
    // A clock that advances one millisecond per read.
    let mut t = 0.0;
    let mut clock = || {
        t += 1.0;
        t
    };
    let drawn = session.run_frame(u64::MAX, 5.0, &mut clock);
    assert!(drawn > 0 && drawn < 5000, "{drawn} samples in a 5 ms frame");
    assert!(!session.is_finished());
    assert!(session.ms_per_10k().unwrap() > 0.0);
}

#[wasm_bindgen_test]
fn bad_settings_are_named() {
    let mut s = settings(TreeAlgo::Rrt, 100, 1);
    s.params.radius = 0.7;
    s.agent = 3;
    let problems = RrtSession::new(&scenario(), s).err().unwrap();
    let text: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
    assert!(text.iter().any(|t| t.contains("radius")), "{text:?}");
    assert!(
        text.iter().any(|t| t.contains("robot number 4")),
        "{text:?}"
    );
}

#[wasm_bindgen_test]
async fn the_mounted_panel_steps_when_its_button_is_pressed() {
    let document = web_sys::window().unwrap().document().unwrap();
    let root = document.create_element("div").unwrap();
    document.body().unwrap().append_child(&root).unwrap();
    let props = RrtPanelProps {
        scenario: Rc::new(scenario()),
    };
    yew::Renderer::<RrtPanel>::with_root_and_props(root.clone(), props).render();
    yew::scheduler::flush().await;
    let text = |sel: &str| {
        root.query_selector(sel)
            .unwrap()
            .unwrap()
            .text_content()
            .unwrap()
    };
    assert_eq!(text(".rrt-status .samples"), "0 samples");
    let button: HtmlElement = root
        .query_selector("#rrt-step-100")
        .unwrap()
        .unwrap()
        .dyn_into()
        .unwrap();
    button.click();
    yew::scheduler::flush().await;
    assert_eq!(text(".rrt-status .samples"), "100 samples");
    let edges: u32 = root
        .query_selector("canvas.tree-edges")
        .unwrap()
        .unwrap()
        .get_attribute("data-edges")
        .unwrap()
        .split(',')
        .map(|n| n.parse::<u32>().unwrap())
        .sum();
    assert!(edges > 0 && edges <= 100, "{edges} edges");
    root.remove();
}
