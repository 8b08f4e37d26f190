//! The components mounted in a real page (headless Chromium): what the app draws for a
//! scenario, and that validation problems are shown where they are.

use planlab::grid::{Cell, Grid};
use planlab::scenario::{Agent, Scenario};
use planlab_web::app::{App, AppProps};
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{Element, HtmlElement};

wasm_bindgen_test_configure!(run_in_browser);

async fn mount(scenario: Scenario) -> Element {
    let document = web_sys::window().unwrap().document().unwrap();
    let root = document.create_element("div").unwrap();
    document.body().unwrap().append_child(&root).unwrap();
    let props = AppProps {
        scenario,
        source: "test".into(),
        notice: None,
    };
    yew::Renderer::<App>::with_root_and_props(root.clone(), props).render();
    yew::scheduler::flush().await;
    root
}

fn count(root: &Element, selector: &str) -> u32 {
    root.query_selector_all(selector).unwrap().length()
}

fn scenario(width: u64, height: u64) -> Scenario {
    let mut grid = Grid::new(width, height).unwrap();
    grid.set_blocked(Cell::new(1, 1), true);
    Scenario::new(
        grid,
        vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(2, 2)).with_fetch(vec![Cell::new(2, 0)]),
            Agent::new("b", Cell::new(3, 0), Cell::new(0, 2)),
        ],
    )
}

#[wasm_bindgen_test]
async fn the_grid_has_one_cell_per_square_walls_and_every_robot() {
    let root = mount(scenario(6, 3)).await;
    assert_eq!(count(&root, "svg.grid-view rect.cell"), 18);
    assert_eq!(count(&root, "rect.cell.wall"), 1);
    let wall = root.query_selector("rect.cell.wall").unwrap().unwrap();
    assert_eq!(wall.get_attribute("data-x").as_deref(), Some("1"));
    // y is up: row 1 of 3 rows is drawn at SVG y = 3 - 1 - 1 = 1.
    assert_eq!(wall.get_attribute("y").as_deref(), Some("1"));
    assert_eq!(count(&root, "g.robot"), 2);
    assert_eq!(count(&root, "g.robot .marker-fetch"), 1);
    assert_eq!(count(&root, ".robot-row"), 2);
    assert_eq!(count(&root, ".problem-ring"), 0);
    assert!(root.query_selector(".problems.ok").unwrap().is_some());
    root.remove();
}

#[wasm_bindgen_test]
async fn big_grids_draw_walls_without_a_rect_per_cell() {
    let root = mount(scenario(100, 100)).await;
    assert_eq!(count(&root, "rect.cell"), 0);
    assert_eq!(count(&root, "rect.wall"), 1);
    assert_eq!(count(&root, "g.robot"), 2);
    root.remove();
}

#[wasm_bindgen_test]
async fn a_goal_on_a_wall_is_ringed_and_listed_with_the_core_message() {
    let mut s = scenario(4, 3);
    s.agents[0].goal = Cell::new(1, 1);
    let root = mount(s).await;
    assert_eq!(count(&root, ".problem-ring"), 1);
    let text = root
        .query_selector(".problems")
        .unwrap()
        .unwrap()
        .text_content()
        .unwrap();
    assert!(text.contains("goal (1, 1) is on an obstacle"), "{text}");
    root.remove();
}

#[wasm_bindgen_test]
async fn tool_buttons_switch_the_tool() {
    let root = mount(scenario(4, 3)).await;
    let goal: HtmlElement = root
        .query_selector("button[data-tool=goal]")
        .unwrap()
        .unwrap()
        .dyn_into()
        .unwrap();
    goal.click();
    yew::scheduler::flush().await;
    assert_eq!(goal.get_attribute("aria-pressed").as_deref(), Some("true"));
    let hint = root
        .query_selector(".tool-hint")
        .unwrap()
        .unwrap()
        .text_content()
        .unwrap();
    assert!(hint.starts_with("Goal:"), "{hint}");
    root.remove();
}
