//! The playground's example scenarios in static/scenarios/ are made by our own writer from
//! their sources (lab files, or code for the corridor), load, and validate. PLANLAB_BLESS=1
//! rewrites them.

#![cfg(not(target_arch = "wasm32"))]

use planlab::grid::{Cell, Grid};
use planlab::io;
use planlab::scenario::{Agent, Scenario};

const LAB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/lab");
const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../static/scenarios");

fn lab(path: &str) -> String {
    std::fs::read_to_string(format!("{LAB}/{path}")).unwrap()
}

/// The course's final challenge as the student planned it: env_2.yaml (start → fetch point)
/// and env_2_stage.yaml (fetch point → goal), two robots with one fetch point each.
fn final_challenge() -> Scenario {
    let dir = "student/turtlebot_simulation_pybullet/final_challenge";
    io::read_two_stage(
        &lab(&format!("{dir}/env_2.yaml")),
        &lab(&format!("{dir}/env_2_stage.yaml")),
    )
    .unwrap()
}

/// Two robots swap the ends of a one-cell-wide corridor; the only way past each other is a
/// one-cell pocket in the middle of the upper wall.
fn corridor_swap() -> Scenario {
    let (width, height) = (9, 3);
    let mut grid = Grid::new(width, height).unwrap();
    for x in 0..width as i32 {
        grid.set_blocked(Cell::new(x, 0), true);
        grid.set_blocked(Cell::new(x, 2), x != 4);
    }
    Scenario::new(
        grid,
        vec![
            Agent::new(1, Cell::new(0, 1), Cell::new(8, 1)),
            Agent::new(2, Cell::new(8, 1), Cell::new(0, 1)),
        ],
    )
}

/// Two rooms joined by one door, two robots in each that must cross to the far corner of the
/// other room: the example whose constraint tree is worth showing in class, with every CBS
/// option on (8 expansions) and with classic CBS (255 expansions). Its CBS plan stays
/// contact-free under every preset (variants where robots follow each other through the door
/// one step apart touch under pybullet-student, whose 0.2 m "reached" square makes it weave).
fn two_rooms_one_door() -> Scenario {
    let (width, height) = (9, 5);
    let mut grid = Grid::new(width, height).unwrap();
    for y in 0..height as i32 {
        grid.set_blocked(Cell::new(4, y), y != 2);
    }
    let robot = |name, from: (i32, i32), to: (i32, i32)| {
        Agent::new(name, Cell::new(from.0, from.1), Cell::new(to.0, to.1))
    };
    Scenario::new(
        grid,
        vec![
            robot(1, (1, 0), (7, 4)),
            robot(2, (1, 4), (7, 0)),
            robot(3, (7, 1), (1, 3)),
            robot(4, (7, 3), (1, 1)),
        ],
    )
}

/// The course's room_scene_4_bots: four robots fetch in the rooms and return to where they
/// started (its stage 2 file). In the course's stage 1 file robot 1's goal (0, 5) is on a
/// wall, while its stage 2 starts at (0, 6); the fetch point is taken to be (0, 6).
fn room_four_robots() -> Scenario {
    let dir = "course/turtlebot_simulation_pybullet/scene/room_scene_4_bots";
    let mut stage1 = io::read_scenario(&lab(&format!("{dir}/room_scene_4_bots.yaml"))).unwrap();
    assert!(
        stage1.grid.is_blocked(Cell::new(0, 5)),
        "the course file changed"
    );
    stage1.agents[0].goal = Cell::new(0, 6);
    io::read_two_stage(
        &io::write_scenario(&stage1),
        &lab(&format!("{dir}/room_scene_4_bots_stage_2.yaml")),
    )
    .unwrap()
}

#[test]
fn example_scenarios_are_written_by_our_writer_and_validate() {
    let bless = std::env::var("PLANLAB_BLESS").is_ok_and(|v| v == "1");
    for (file, scenario) in [
        ("final_challenge.yaml", final_challenge()),
        ("corridor_swap.yaml", corridor_swap()),
        ("room_four_robots.yaml", room_four_robots()),
        ("two_rooms_one_door.yaml", two_rooms_one_door()),
    ] {
        assert_eq!(scenario.validate(), vec![], "{file}");
        let path = format!("{EXAMPLES}/{file}");
        let text = io::write_scenario(&scenario);
        if bless {
            std::fs::write(&path, &text).unwrap();
        }
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            on_disk == text,
            "{path} is out of date; rerun with PLANLAB_BLESS=1"
        );
        assert_eq!(io::read_scenario(&on_disk), Ok(scenario), "{file}");
    }
}

#[test]
fn the_final_challenge_has_two_robots_with_one_fetch_point_each() {
    let s = final_challenge();
    assert_eq!(s.agents.len(), 2);
    assert!(s.agents.iter().all(|a| a.fetch.len() == 1));
    assert_eq!((s.grid.width(), s.grid.height()), (10, 10));
}
