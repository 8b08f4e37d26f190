//! The motion and NMPC panels mounted in a real page (headless Chromium): the rollout panel
//! asks for a plan until one is opened, and NMPC, started by its button, drives both robots
//! of a small scenario with a predicted horizon of N + 1 points drawn ahead of each.

use planlab::grid::{Cell, Grid};
use planlab::scenario::{Agent, Scenario};
use planlab_web::components::motion_panel::{MotionPanel, MotionPanelProps};
use std::rc::Rc;
use std::time::Duration;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{Element, HtmlElement};

wasm_bindgen_test_configure!(run_in_browser);

fn corridor() -> Scenario {
    let mut grid = Grid::new(6, 3).unwrap();
    grid.set_blocked(Cell::new(2, 1), true);
    Scenario::new(
        grid,
        vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(5, 0)),
            Agent::new(2, Cell::new(5, 2), Cell::new(0, 2)),
        ],
    )
}

async fn mount(scenario: Scenario) -> Element {
    let document = web_sys::window().unwrap().document().unwrap();
    let root = document.create_element("div").unwrap();
    document.body().unwrap().append_child(&root).unwrap();
    let props = MotionPanelProps {
        scenario: Rc::new(scenario),
        playground_plan: None,
    };
    yew::Renderer::<MotionPanel>::with_root_and_props(root.clone(), props).render();
    yew::scheduler::flush().await;
    root
}

fn count(root: &Element, selector: &str) -> u32 {
    root.query_selector_all(selector).unwrap().length()
}

fn click(root: &Element, selector: &str) {
    root.query_selector(selector)
        .unwrap()
        .unwrap_or_else(|| panic!("no {selector}"))
        .dyn_into::<HtmlElement>()
        .unwrap()
        .click();
}

#[wasm_bindgen_test]
async fn without_a_plan_the_rollout_panel_asks_for_one() {
    let root = mount(corridor()).await;
    assert!(root.query_selector("#plan-input").unwrap().is_some());
    assert_eq!(count(&root, ".motion-arena:not(.nmpc-arena)"), 0);
    assert_eq!(count(&root, ".score-table"), 0);
    root.remove();
}

#[wasm_bindgen_test]
async fn nmpc_drives_both_robots_with_a_horizon_drawn_ahead() {
    let root = mount(corridor()).await;
    assert_eq!(count(&root, ".nmpc-robot"), 0);
    click(&root, "[data-cmd=nmpc-run]");
    // CBS plans the corridor, then the controller ticks a few times per frame.
    for _ in 0..100 {
        yew::platform::time::sleep(Duration::from_millis(30)).await;
        if count(&root, ".nmpc-robot") == 2 {
            break;
        }
    }
    assert_eq!(count(&root, ".nmpc-robot"), 2);
    yew::platform::time::sleep(Duration::from_millis(300)).await;
    // N = 20 by default: 21 predicted points per robot.
    assert_eq!(
        count(&root, ".nmpc-robot[data-robot=\"1\"] .horizon-step"),
        21
    );
    let status = root.query_selector(".nmpc-status").unwrap().unwrap();
    let t: f64 = status
        .text_content()
        .unwrap()
        .rsplit("t = ")
        .next()
        .and_then(|s| s.trim_end_matches(" s").parse().ok())
        .unwrap();
    assert!(t > 0.0, "simulated time must advance, got {t}");
    root.remove();
}
