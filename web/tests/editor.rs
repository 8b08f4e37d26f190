//! The editor's reducer, run in headless Chromium (wasm-bindgen-test): each edit a user can
//! make, its undo step, and the example scenarios the toolbar offers.

use planlab::grid::{Cell, Grid};
use planlab::scenario::{Agent, AgentName, Scenario};
use planlab_web::browser::TextFile;
use planlab_web::editor::{marker_at, problem_marker, Action, Editor, Marker, Tool};
use planlab_web::examples::EXAMPLES;
use planlab_web::scenario_files;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn two_robots() -> Editor {
    let grid = Grid::new(5, 4).unwrap();
    Editor::new(
        Scenario::new(
            grid,
            vec![
                Agent::new(1, Cell::new(0, 0), Cell::new(4, 3)),
                Agent::new(2, Cell::new(4, 0), Cell::new(0, 3)),
            ],
        ),
        "test",
    )
}

fn apply_all(mut editor: Editor, actions: impl IntoIterator<Item = Action>) -> Editor {
    for a in actions {
        if let Some(next) = editor.apply(a) {
            editor = next;
        }
    }
    editor
}

fn stroke(tool: Tool, cells: &[(i32, i32)]) -> Vec<Action> {
    let mut actions = vec![Action::SetTool(tool)];
    let mut cells = cells.iter().map(|&(x, y)| Cell::new(x, y));
    actions.push(Action::Press(cells.next().unwrap()));
    actions.extend(cells.map(Action::Hover));
    actions.push(Action::Release);
    actions
}

#[wasm_bindgen_test]
fn a_drag_paints_walls_and_is_one_undo_step() {
    let e = apply_all(two_robots(), stroke(Tool::Wall, &[(1, 1), (2, 1), (3, 1)]));
    let walls: Vec<Cell> = e.scenario.grid.obstacles().collect();
    assert_eq!(
        walls,
        vec![Cell::new(1, 1), Cell::new(2, 1), Cell::new(3, 1)]
    );
    let undone = e.apply(Action::Undo).unwrap();
    assert_eq!(undone.scenario.grid.obstacle_count(), 0);
    assert!(!undone.can_undo());
    let redone = undone.apply(Action::Redo).unwrap();
    assert_eq!(redone.scenario, e.scenario);
    let erased = apply_all(redone, stroke(Tool::Erase, &[(2, 1)]));
    assert_eq!(erased.scenario.grid.obstacle_count(), 2);
}

#[wasm_bindgen_test]
fn pressing_outside_the_grid_or_repeating_a_cell_changes_nothing() {
    let e = two_robots();
    assert_eq!(e.apply(Action::Press(Cell::new(9, 9))), None);
    let painted = apply_all(e, stroke(Tool::Wall, &[(1, 1)]));
    // Painting the same wall again is no edit, so no new undo step and no redraw.
    let pressed = painted.apply(Action::Press(Cell::new(1, 1))).unwrap();
    let released = pressed.apply(Action::Release).unwrap();
    assert_eq!(
        released
            .apply(Action::Undo)
            .unwrap()
            .scenario
            .grid
            .obstacle_count(),
        0
    );
}

#[wasm_bindgen_test]
fn markers_are_placed_for_the_selected_robot_and_dragged_by_anyone() {
    let e = apply_all(
        two_robots(),
        [Action::SelectRobot(1)]
            .into_iter()
            .chain(stroke(Tool::Goal, &[(2, 2)]))
            .chain(stroke(Tool::Fetch, &[(1, 2)]))
            .chain(stroke(Tool::Fetch, &[(3, 2)])),
    );
    let robot = &e.scenario.agents[1];
    assert_eq!(robot.goal, Cell::new(2, 2));
    assert_eq!(robot.fetch, vec![Cell::new(1, 2), Cell::new(3, 2)]);
    // The Start tool drags robot 1's start (and selects robot 1) without touching its goal.
    let e = apply_all(e, stroke(Tool::Start, &[(0, 0), (0, 1), (1, 1)]));
    assert_eq!(e.selected, 0);
    assert_eq!(e.scenario.agents[0].start, Cell::new(1, 1));
    assert_eq!(e.scenario.agents[0].goal, Cell::new(4, 3));
    assert_eq!(
        marker_at(&e.scenario, Cell::new(3, 2), Tool::Fetch),
        Some((1, Marker::Fetch(1)))
    );
    assert_eq!(marker_at(&e.scenario, Cell::new(3, 2), Tool::Goal), None);
    // A fetch point added where a goal sits is added, not a grab of the goal.
    let e = apply_all(e, stroke(Tool::Fetch, &[(4, 3)]));
    assert_eq!(e.scenario.agents[0].fetch, vec![Cell::new(4, 3)]);
    assert_eq!(e.scenario.agents[0].goal, Cell::new(4, 3));
    let e = e.apply(Action::RemoveFetch { agent: 1, index: 0 }).unwrap();
    assert_eq!(e.scenario.agents[1].fetch, vec![Cell::new(3, 2)]);
}

#[wasm_bindgen_test]
fn robots_are_added_with_names_like_the_others_and_removed() {
    let e = two_robots().apply(Action::AddRobot).unwrap();
    let added = &e.scenario.agents[2];
    assert_eq!(added.name, AgentName::Int(3));
    assert_eq!(e.selected, 2);
    assert!(
        e.scenario.validate().is_empty(),
        "{:?}",
        e.scenario.validate()
    );
    let e = e.apply(Action::RemoveSelectedRobot).unwrap();
    assert_eq!(e.scenario.agents.len(), 2);
    assert_eq!(e.selected, 1);

    let mut named = (*two_robots().scenario).clone();
    named.agents[0].name = AgentName::from("agent0");
    let e = Editor::new(named, "t").apply(Action::AddRobot).unwrap();
    assert_eq!(e.scenario.agents[2].name, AgentName::from("agent1"));
}

#[wasm_bindgen_test]
fn resizing_keeps_walls_inside_and_reports_robots_outside() {
    let e = apply_all(two_robots(), stroke(Tool::Wall, &[(1, 1), (4, 1)]));
    let e = e
        .apply(Action::Resize {
            width: 3,
            height: 4,
        })
        .unwrap();
    assert_eq!(e.scenario.grid.width(), 3);
    assert_eq!(
        e.scenario.grid.obstacles().collect::<Vec<_>>(),
        vec![Cell::new(1, 1)]
    );
    let problems = e.scenario.validate();
    assert!(
        problems.iter().any(|p| p.at == "agents[0].goal"),
        "{problems:?}"
    );
    assert_eq!(
        e.apply(Action::Resize {
            width: 0,
            height: 4
        }),
        None
    );
    let e = e.apply(Action::ClearWalls).unwrap();
    assert_eq!(e.scenario.grid.obstacle_count(), 0);
}

#[wasm_bindgen_test]
fn a_failed_import_keeps_the_scenario_and_a_load_is_undoable() {
    let e = two_robots();
    let failed = e.apply(Action::ImportFailed("bad".into())).unwrap();
    assert_eq!(failed.scenario, e.scenario);
    assert_eq!(failed.import_error.as_deref(), Some("bad"));
    let other = Scenario::new(Grid::new(3, 3).unwrap(), vec![]);
    let loaded = failed
        .apply(Action::Load {
            scenario: other.clone(),
            source: "x".into(),
        })
        .unwrap();
    assert_eq!(*loaded.scenario, other);
    assert_eq!(loaded.import_error, None);
    assert_eq!(loaded.apply(Action::Undo).unwrap().scenario, e.scenario);
}

#[wasm_bindgen_test]
fn problems_point_at_markers() {
    assert_eq!(problem_marker("agents[3].goal"), Some((3, Marker::Goal)));
    assert_eq!(
        problem_marker("agents[0].fetch[2]"),
        Some((0, Marker::Fetch(2)))
    );
    assert_eq!(problem_marker("agents[1].name"), None);
    assert_eq!(problem_marker("agents"), None);
}

#[wasm_bindgen_test]
fn every_example_reads_is_valid_and_survives_the_env_yaml_round_trip() {
    for ex in &EXAMPLES {
        let file = TextFile {
            name: ex.file.into(),
            text: ex.yaml.into(),
        };
        let (scenario, _) =
            scenario_files::import(&[file]).unwrap_or_else(|e| panic!("{}: {e}", ex.file));
        assert_eq!(scenario.validate(), vec![], "{}", ex.file);
        let again = TextFile {
            name: "again.yaml".into(),
            text: scenario_files::to_env_yaml(&scenario),
        };
        assert_eq!(
            scenario_files::import(&[again]).unwrap().0,
            scenario,
            "{}",
            ex.file
        );
    }
    let (fc, _) = scenario_files::import(&[TextFile {
        name: "f.yaml".into(),
        text: EXAMPLES[0].yaml.into(),
    }])
    .unwrap();
    assert_eq!(fc.agents.len(), 2);
    assert_eq!(fc.agents[0].fetch, vec![Cell::new(9, 6)]);
}

#[wasm_bindgen_test]
fn half_scenarios_alone_are_refused_with_what_to_add() {
    let map_only = TextFile {
        name: "env.yaml".into(),
        text: "map:\n  dimensions: [3, 3]\n  obstacles: []\n".into(),
    };
    let err = scenario_files::import(&[map_only]).unwrap_err();
    assert!(
        err.contains("env.yaml") && err.contains("agents file"),
        "{err}"
    );
}

#[wasm_bindgen_test]
fn the_header_name_is_marked_edited_and_undo_brings_the_old_name_back() {
    let e = two_robots();
    // A stroke, a cleared map, a new robot: each an edit of "test".
    let painted = apply_all(e.clone(), stroke(Tool::Wall, &[(1, 1), (2, 1)]));
    assert_eq!(painted.source, "test (edited)");
    let cleared = painted.apply(Action::ClearWalls).unwrap();
    assert_eq!(cleared.source, "test (edited)", "marked once");
    assert_eq!(painted.apply(Action::Undo).unwrap().source, "test");
    // An import, undone and redone, takes its name with it.
    let loaded = cleared
        .apply(Action::Load {
            scenario: Scenario::new(Grid::new(3, 3).unwrap(), vec![]),
            source: "env.yaml".into(),
        })
        .unwrap();
    assert_eq!(loaded.source, "env.yaml");
    let undone = loaded.apply(Action::Undo).unwrap();
    assert_eq!(undone.source, "test (edited)");
    assert_eq!(undone.scenario, cleared.scenario);
    assert_eq!(undone.apply(Action::Redo).unwrap().source, "env.yaml");
    // A stroke that changes nothing is no edit.
    let same = apply_all(e.clone(), stroke(Tool::Erase, &[(1, 1)]));
    assert_eq!(same.source, "test");
}
