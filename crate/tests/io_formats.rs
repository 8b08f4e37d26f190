//! The io module against the lab's real files: round trips, two-stage import, stage
//! splitting, MovingAI edge cases and error messages.

#![cfg(not(target_arch = "wasm32"))]

use planlab::grid::{Cell, Grid};
use planlab::io::{self, Document, LoadError};
use planlab::plan::{AgentPlan, Coords, Plan, Waypoint};
use planlab::scenario::{Agent, AgentName, Scenario};

const LAB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/lab");
const FINAL: &str = "student/turtlebot_simulation_pybullet/final_challenge";

fn lab(path: &str) -> String {
    let full = format!("{LAB}/{path}");
    std::fs::read_to_string(&full).unwrap_or_else(|e| panic!("{full}: {e}"))
}

fn cells(list: &[(i32, i32)]) -> Vec<Cell> {
    list.iter().map(|&(x, y)| Cell::new(x, y)).collect()
}

fn mixed_scenario() -> Scenario {
    let mut grid = Grid::new(6, 4).unwrap();
    for c in cells(&[(2, 0), (2, 1), (4, 3)]) {
        grid.set_blocked(c, true);
    }
    Scenario::new(
        grid,
        vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(5, 3)).with_fetch(cells(&[(3, 0), (0, 3)])),
            Agent::new("agent0", Cell::new(5, 0), Cell::new(0, 0)),
            Agent::new("1", Cell::new(1, 3), Cell::new(3, 3)),
            Agent::new("yes", Cell::new(0, 1), Cell::new(1, 1)),
            Agent::new(-7, Cell::new(3, 2), Cell::new(5, 1)),
        ],
    )
}

fn continuous_plan() -> Plan {
    let w = |t, x, y| Waypoint { t, x, y };
    Plan {
        coords: Coords::Continuous,
        agents: vec![
            AgentPlan {
                name: AgentName::Int(1),
                waypoints: vec![
                    w(0, 9.0, 9.0),
                    w(1, 8.5, 9.000000000000002),
                    w(3, 1e-7, -0.0),
                ],
            },
            AgentPlan {
                name: "agent1".into(),
                waypoints: vec![w(0, 0.1, 0.2), w(2, 123.456789123, 2.5e-5)],
            },
        ],
    }
}

#[test]
fn every_lab_scenario_and_plan_round_trips() {
    let mut checked = 0;
    for path in walk(LAB) {
        let text = std::fs::read_to_string(&path).unwrap();
        match io::detect(&path, &text) {
            Ok(Document::Scenario(s)) => {
                assert_eq!(
                    io::read_scenario(&io::write_scenario(&s)).as_ref(),
                    Ok(&s),
                    "{path}"
                );
                checked += 1;
            }
            Ok(Document::Plan(p)) => {
                assert_eq!(
                    io::read_plan(&io::write_plan(&p, &[])).as_ref(),
                    Ok(&p),
                    "{path}"
                );
                checked += 1;
            }
            _ => {}
        }
    }
    assert!(checked > 40, "only {checked} files round-tripped");
}

fn walk(dir: &str) -> Vec<String> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let p = path.to_string_lossy().into_owned();
        if path.is_dir() {
            out.extend(walk(&p));
        } else if p.ends_with(".yaml") {
            out.push(p);
        }
    }
    out
}

#[test]
fn scenarios_with_int_and_text_names_and_fetch_points_round_trip() {
    let s = mixed_scenario();
    let text = io::write_scenario(&s);
    assert_eq!(io::read_scenario(&text), Ok(s));
    assert!(text.contains("- name: 1\n"), "{text}");
    assert!(text.contains("- name: agent0\n"), "{text}");
    assert!(text.contains("- name: \"1\"\n"), "{text}");
    assert!(text.contains("  fetch: [[3, 0], [0, 3]]\n"), "{text}");
    assert!(
        text.contains("  obstacles:\n  - [2, 0]\n  - [2, 1]\n  - [4, 3]\n"),
        "{text}"
    );
    // Agents without fetch points have no `fetch` key, as in the lab's files.
    assert_eq!(text.matches("fetch").count(), 1);
}

#[test]
fn plans_round_trip_with_int_and_float_coordinates() {
    let s = mixed_scenario();
    let paths: Vec<Vec<Cell>> = s
        .agents
        .iter()
        .map(|a| vec![a.start, a.start, a.goal])
        .collect();
    let grid_plan = Plan::from_cell_paths(s.agents.iter().map(|a| &a.name), &paths);
    let text = io::write_plan(&grid_plan, &[]);
    assert!(
        text.starts_with("cost: 15\nschedule:\n  1:\n  - t: 0\n    x: 0\n    y: 0\n"),
        "{text}"
    );
    assert_eq!(io::read_plan(&text), Ok(grid_plan));

    let cont = continuous_plan();
    let text = io::write_plan(&cont, &[]);
    assert!(text.contains("    x: 9.0\n    y: 9.0\n"), "{text}");
    assert!(text.contains("    x: 1.0e-7\n    y: -0.0\n"), "{text}");
    assert_eq!(io::read_plan(&text), Ok(cont));
}

#[test]
fn extra_keys_come_after_the_schedule_and_are_ignored_when_read() {
    let plan = continuous_plan();
    let stats: serde_yaml::Value = serde_yaml::from_str("expanded: 12\nseconds: 0.5").unwrap();
    let text = io::write_plan(&plan, &[("statistics", stats), ("cost", 99.into())]);
    let schedule_at = text.find("schedule:").unwrap();
    let stats_at = text
        .find("statistics:\n  expanded: 12\n  seconds: 0.5\n")
        .unwrap();
    assert!(schedule_at < stats_at, "{text}");
    assert_eq!(text.matches("cost:").count(), 1, "{text}");
    assert!(text.starts_with("cost: 5\n"));
    assert_eq!(io::read_plan(&text), Ok(plan));
}

#[test]
fn the_student_two_stage_pair_imports_as_one_scenario_with_fetch_points() {
    let s = io::read_two_stage(
        &lab(&format!("{FINAL}/env_2.yaml")),
        &lab(&format!("{FINAL}/env_2_stage.yaml")),
    )
    .unwrap();
    assert_eq!(
        s.agents,
        vec![
            Agent::new(1, Cell::new(9, 9), Cell::new(3, 0)).with_fetch(cells(&[(9, 6)])),
            Agent::new(2, Cell::new(0, 9), Cell::new(6, 0)).with_fetch(cells(&[(0, 6)])),
        ]
    );
    assert_eq!(s.grid, io::read_map(&lab("student/cbs/env.yaml")).unwrap());
    assert_eq!(s.validate(), vec![]);
}

/// The course's own room scene and its stage 2 do not line up: robot 1's second stage
/// starts one cell above where its first ends. That is exactly what must be refused.
#[test]
fn the_course_room_scene_pair_is_refused_where_it_does_not_line_up() {
    let dir = "course/turtlebot_simulation_pybullet/scene/room_scene_4_bots";
    let err = io::read_two_stage(
        &lab(&format!("{dir}/room_scene_4_bots.yaml")),
        &lab(&format!("{dir}/room_scene_4_bots_stage_2.yaml")),
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "robot 1: stage 2 starts at (0, 6), but stage 1 ends at (0, 5); \
         stage 2 must start where stage 1 ends"
    );
}

#[test]
fn mismatched_stage_pairs_are_refused_naming_robot_and_cell() {
    let stage1 = lab(&format!("{FINAL}/env_2.yaml"));
    let err = io::read_two_stage(&stage1, &lab(&format!("{FINAL}/actors2.yaml"))).unwrap_err();
    assert_eq!(
        err.to_string(),
        "robot 1: stage 2 starts at (6, 8), but stage 1 ends at (9, 6); \
         stage 2 must start where stage 1 ends"
    );
    let room = lab("course/turtlebot_simulation_pybullet/scene/room_scene_2/room_scene_2.yaml");
    let err = io::read_two_stage(&stage1, &room).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the stages have different maps: stage 1 is 10 × 10, stage 2 is 16 × 6"
    );
    let moved =
        lab(&format!("{FINAL}/env_2_stage.yaml")).replacen("- 9\n    - 8", "- 9\n    - 7", 1);
    let err = io::read_two_stage(&stage1, &moved).unwrap_err();
    assert_eq!(
        err.to_string(),
        "the stages have different maps: (9, 7) is free in stage 1 but an obstacle in stage 2"
    );
    let one_robot = "agents:\n- {name: 1, start: [9, 6], goal: [3, 0]}\n";
    let err = io::read_two_stage(&stage1, one_robot).unwrap_err();
    assert_eq!(err.to_string(), "robot 2 is in stage 1 but not in stage 2");
    let renamed = "agents:\n- {name: 1, start: [9, 6], goal: [3, 0]}\n\
                   - {name: '2', start: [0, 6], goal: [6, 0]}\n";
    let err = io::read_two_stage(&stage1, renamed).unwrap_err();
    assert_eq!(err.to_string(), "robot 2 is in stage 2 but not in stage 1");
    let err = io::read_two_stage(&lab(&format!("{FINAL}/actors1.yaml")), &stage1).unwrap_err();
    assert_eq!(
        err.to_string(),
        "stage 1: map: missing; the first stage must hold the map"
    );
    let err = io::read_two_stage(&stage1, "agents: [1").unwrap_err();
    assert_eq!(
        err.to_string(),
        "stage 2: line 2, column 1: did not find expected ',' or ']', \
         while parsing a flow sequence at line 1 column 9"
    );
}

/// The student's plan for the final challenge, cut at the fetch points it was planned for
/// (actors1.yaml's goals), gives their `cbs_output_fetch_1.yaml` byte for byte.
#[test]
fn splitting_the_student_plan_reproduces_their_first_stage_file() {
    let grid = io::read_map(&lab("student/cbs/env.yaml")).unwrap();
    let scenario = io::combine(
        grid,
        vec![
            Agent::new(1, Cell::new(9, 9), Cell::new(6, 0)).with_fetch(cells(&[(8, 6)])),
            Agent::new(2, Cell::new(0, 9), Cell::new(3, 0)).with_fetch(cells(&[(2, 6)])),
        ],
    );
    let plan = io::read_plan(&lab(&format!("{FINAL}/cbs_output.yaml"))).unwrap();
    let stages = io::split_stages(&scenario, &plan).unwrap();
    assert_eq!(stages.len(), 2);
    assert_eq!(
        io::write_plan(&stages[0], &[]),
        lab(&format!("{FINAL}/cbs_output_fetch_1.yaml"))
    );
    for (agent, (first, second)) in plan
        .agents
        .iter()
        .zip(stages[0].agents.iter().zip(&stages[1].agents))
    {
        // Stage 2 starts at t = 0 on the fetch point and holds the rest of the plan.
        let fetch_t = first.waypoints.last().unwrap().t;
        assert_eq!(second.waypoints[0].t, 0);
        assert_eq!(
            (second.waypoints[0].x, second.waypoints[0].y),
            (
                first.waypoints.last().unwrap().x,
                first.waypoints.last().unwrap().y
            )
        );
        let rejoined: Vec<Waypoint> = first
            .waypoints
            .iter()
            .copied()
            .chain(second.waypoints[1..].iter().map(|w| Waypoint {
                t: w.t + fetch_t,
                ..*w
            }))
            .collect();
        assert_eq!(rejoined, agent.waypoints);
    }
}

#[test]
fn splitting_refuses_plans_that_miss_a_fetch_point_and_pads_short_robots() {
    let grid = Grid::new(4, 1).unwrap();
    let names = [AgentName::Int(1), AgentName::Int(2)];
    let plan = Plan::from_cell_paths(
        &names,
        &[cells(&[(0, 0), (1, 0), (2, 0)]), cells(&[(3, 0)])],
    );
    let scenario = Scenario::new(
        grid.clone(),
        vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(2, 0)).with_fetch(cells(&[(1, 0)])),
            Agent::new(2, Cell::new(3, 0), Cell::new(3, 0)),
        ],
    );
    let stages = io::split_stages(&scenario, &plan).unwrap();
    assert_eq!(
        stages[1].agents[1].waypoints,
        vec![Waypoint::at_cell(0, Cell::new(3, 0))]
    );
    assert_eq!(stages[1].agents[0].waypoints.len(), 2);

    let missed = Scenario::new(
        grid,
        vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(2, 0)).with_fetch(cells(&[(1, 0), (0, 0)])),
            Agent::new(2, Cell::new(3, 0), Cell::new(3, 0)),
        ],
    );
    let err = io::split_stages(&missed, &plan).unwrap_err();
    assert_eq!(
        err.to_string(),
        "robot 1: never reaches its fetch point 2 (0, 0) (after t = 1)"
    );
}

#[test]
fn continuous_plans_split_at_the_waypoint_nearest_the_fetch_point() {
    let w = |t, x, y| Waypoint { t, x, y };
    let plan = Plan {
        coords: Coords::Continuous,
        agents: vec![AgentPlan {
            name: AgentName::Int(1),
            waypoints: vec![
                w(0, 0.0, 0.0),
                w(1, 1.6, 0.1),
                w(2, 2.1, 0.0),
                w(3, 2.45, 0.3),
                w(4, 3.0, 0.0),
            ],
        }],
    };
    let scenario = Scenario::new(
        Grid::new(4, 1).unwrap(),
        vec![Agent::new(1, Cell::new(0, 0), Cell::new(3, 0)).with_fetch(cells(&[(2, 0)]))],
    );
    let stages = io::split_stages(&scenario, &plan).unwrap();
    assert_eq!(stages[0].agents[0].waypoints.last(), Some(&w(2, 2.1, 0.0)));
    assert_eq!(stages[1].agents[0].waypoints[0], w(0, 2.1, 0.0));
    assert_eq!(stages[1].coords, Coords::Continuous);
}

#[test]
fn movingai_maps_tolerate_a_missing_type_line_crlf_and_no_final_newline() {
    let lf = "type octile\nheight 3\nwidth 4\nmap\n@...\n.T..\n...G\n";
    let crlf_no_type = "height 3\r\nwidth 4\r\nmap\r\n@...\r\n.T..\r\n...G";
    let a = io::read_movingai_map(lf).unwrap();
    assert_eq!(io::read_movingai_map(crlf_no_type).as_ref(), Ok(&a));
    // Row 0 is the top: '@' at column 0 of the first row is (0, 2) with y up.
    assert_eq!(a.obstacles().collect::<Vec<_>>(), cells(&[(1, 1), (0, 2)]));
    assert_eq!((a.width(), a.height()), (4, 3));
}

#[test]
fn movingai_map_errors_give_the_line() {
    let err = |t: &str| io::read_movingai_map(t).unwrap_err().to_string();
    assert_eq!(
        err("type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n"),
        "line 6, column 2: 'x' is not a map character (free: . G S, blocked: @ O T W)"
    );
    assert_eq!(
        err("type octile\nheight 2\nwidth 3\nmap\n...\n....\n"),
        "line 6: row 2 has 4 characters; the header gives width 3"
    );
    assert_eq!(
        err("type octile\nheight 3\nwidth 3\nmap\n...\n"),
        "line 6: the map has 1 rows; its header gives height 3"
    );
    assert_eq!(
        err("type octile\nheight 1024\nwidth 1024\nmap\n"),
        "line 4: dimensions 1024 × 1024 are outside 1..=512 per side"
    );
    assert_eq!(
        err("height 2\n"),
        "line 1: the header ends without a `map` line before the rows"
    );
    assert_eq!(
        err("type hex\nheight 2\nwidth 2\nmap\n..\n..\n"),
        "line 1: map type \"hex\" is not supported (only `octile`)"
    );
}

const SCEN: &str = "version 1\r\n\
    0\tt.map\t4\t3\t0\t0\t3\t2\t5.0\r\n\
    0\tt.map\t4\t3\t3\t0\t1\t2\t4.41421356\r\n\
    1\tt.map\t4\t3\t2\t2\t2\t0\t2";

#[test]
fn movingai_scenarios_flip_rows_and_take_the_first_k_tasks() {
    let map = "type octile\nheight 3\nwidth 4\nmap\n@...\n.T..\n...G\n";
    let s = io::read_movingai(map, SCEN, 2).unwrap();
    assert_eq!(
        s.agents,
        vec![
            Agent::new("agent0", Cell::new(0, 2), Cell::new(3, 0)),
            Agent::new("agent1", Cell::new(3, 2), Cell::new(1, 0)),
        ]
    );
    // (0, 2) is the '@' corner: reading succeeds, validation says what is wrong.
    assert_eq!(
        s.validate()[0].to_string(),
        "agents[0].start: start (0, 2) is on an obstacle"
    );
    let tasks = io::read_movingai_scen(SCEN).unwrap();
    assert_eq!(tasks.len(), 3);
    assert_eq!(tasks[1].optimal_length, 4.41421356);
    assert_eq!(
        io::read_movingai(map, SCEN, 4).unwrap_err().to_string(),
        "4 agents asked for, but the scen file has only 3 tasks"
    );
    let other = "type octile\nheight 3\nwidth 5\nmap\n.....\n.....\n.....\n";
    assert_eq!(
        io::read_movingai(other, SCEN, 1).unwrap_err().to_string(),
        "scen line 2: the task is for a 4 × 3 map, but the map is 5 × 3"
    );
    assert_eq!(
        io::read_movingai(map, "version 1\n0\tt.map\t4\t3\tx\t0\t3\t2\t5\n", 1)
            .unwrap_err()
            .to_string(),
        "scen: line 2: start x must be a whole number, found \"x\""
    );
}

#[test]
fn detect_names_every_kind() {
    let kind = |name: &str, text: &str| io::detect(name, text).map(|d| d.kind());
    assert_eq!(
        kind("a.yaml", &lab(&format!("{FINAL}/env_2.yaml"))),
        Ok("a scenario")
    );
    assert_eq!(
        kind("env.yaml", &lab("student/cbs/env.yaml")),
        Ok("a map-only file")
    );
    assert_eq!(
        kind("x", &lab(&format!("{FINAL}/actors1.yaml"))),
        Ok("an agents-only file")
    );
    assert_eq!(
        kind("x", &lab(&format!("{FINAL}/cbs_output_rrt.yaml"))),
        Ok("a plan (schedule)")
    );
    assert_eq!(
        kind("x.MAP", "height 1\nwidth 1\nmap\n.\n"),
        Ok("a MovingAI map")
    );
    assert_eq!(
        kind("no-extension", "type octile\nheight 1\nwidth 1\nmap\n.\n"),
        Ok("a MovingAI map")
    );
    assert_eq!(kind("x.scen", SCEN), Ok("a MovingAI scenario list"));
    assert_eq!(kind("pasted", SCEN), Ok("a MovingAI scenario list"));
    let scene =
        lab("course/turtlebot_simulation_pybullet/scene/room_scene_2/room_scene_2_env.yaml");
    assert_eq!(
        kind("room_scene_2_env.yaml", &scene),
        Ok("a PyBullet scene (wall pieces, not grid cells)")
    );
    assert!(matches!(
        io::detect("x", &lab(&format!("{FINAL}/cbs_output_rrt.yaml"))),
        Ok(Document::Plan(Plan {
            coords: Coords::Continuous,
            ..
        }))
    ));
    assert!(matches!(
        io::detect("x", &lab(&format!("{FINAL}/cbs_output.yaml"))),
        Ok(Document::Plan(Plan {
            coords: Coords::Grid,
            ..
        }))
    ));
    assert_eq!(
        kind("x", "foo: 1\nbar: 2\n").unwrap_err().to_string(),
        "not a planlab file: expected the keys `agents` and `map` (a scenario) or \
         `schedule` (a plan), found the keys \"foo\", \"bar\""
    );
    assert_eq!(
        kind("x", "- 1\n").unwrap_err().to_string(),
        "expected a mapping with `agents` and `map` (a scenario) or `schedule` (a plan), found [1]"
    );
}

#[test]
fn shape_errors_name_the_node() {
    let err = |t: &str| io::read_scenario(t).unwrap_err().to_string();
    let map = "map:\n  dimensions: [3, 3]\n  obstacles: []\n";
    assert_eq!(
        err(&format!(
            "agents:\n- {{name: 1, start: [0, 0], goal: [1, 1]}}\n- {{name: 2, start: a, goal: [2, 2]}}\n{map}"
        )),
        "agents[1].start: expected [x, y] integers, found \"a\""
    );
    assert_eq!(
        err(&format!("agents:\n- {{name: 1, start: [0, 0]}}\n{map}")),
        "agents[0].goal: missing"
    );
    assert_eq!(
        err(&format!(
            "agents:\n- {{name: 1, start: [0, 0], goal: [1, 1], fetchs: [[1, 0]]}}\n{map}"
        )),
        "agents[0]: unknown key \"fetchs\" (expected `name`, `start`, `fetch`, `goal`)"
    );
    assert_eq!(
        err(&format!(
            "agents:\n- {{name: 1, start: [0, 0], goal: [1, 1], fetch: [[1, 0], [9]]}}\n{map}"
        )),
        "agents[0].fetch[1]: expected [x, y] integers, found [9]"
    );
    assert_eq!(
        err("agents: []\nmap:\n  dimensions: [0, 5]\n"),
        "map.dimensions: dimensions 0 × 5 are outside 1..=512 per side"
    );
    assert_eq!(
        err("agents: []\nmap:\n  dimensions: [100000000000, 5]\n"),
        "map.dimensions: dimensions 100000000000 × 5 are outside 1..=512 per side"
    );
    assert_eq!(
        err("agents: []\nmap:\n  dimensions: [2, 2]\n  obstacles:\n  - !!python/tuple [2, 0]\n"),
        "map.obstacles[0]: obstacle (2, 0) is outside the 2 × 2 grid"
    );
    assert_eq!(
        err("agents: []\nmap:\n  dimensions: [2, -2]\n"),
        "map.dimensions: expected [width, height] whole numbers, found [2, -2]"
    );
    assert_eq!(
        err("agents:\n- {name: 1, start: [0, 0], goal: [1, 1]}\nmap:\n"),
        "map: empty; this is an agents-only file (like actors.yaml): load it together with a map file"
    );
    assert_eq!(
        err(&lab("student/cbs/env.yaml")),
        "agents: missing; this is a map-only file (like env.yaml): load it together with an agents file"
    );
    assert_eq!(
        err("cost: 3\n"),
        "expected a mapping with `agents` and `map`, found the keys \"cost\""
    );
    let many: String = (0..1001)
        .map(|i| format!("- {{name: {i}, start: [0, 0], goal: [0, 0]}}\n"))
        .collect();
    assert_eq!(
        err(&format!("agents:\n{many}{map}")),
        "agents: 1001 agents is more than the 1000 allowed"
    );
    let syntax = err("agents:\n  - name: 1\n   start: [0, 0]\n");
    assert!(syntax.starts_with("line 3, column 4: "), "{syntax}");
}

#[test]
fn plan_errors_name_the_waypoint() {
    let err = |t: &str| io::read_plan(t).unwrap_err().to_string();
    assert_eq!(
        err("cost: 2\nschedule:\n  1:\n  - {t: 0, x: 0, y: 0}\n  - {t: 1, x: a, y: 0}\n"),
        "schedule.1[1].x: expected a number, found \"a\""
    );
    assert_eq!(
        err("schedule:\n  agent0:\n  - {t: 3, x: 0, y: 0}\n  - {t: 3, x: 1, y: 0}\n"),
        "schedule.agent0[1].t: t = 3 does not come after the previous t = 3"
    );
    assert_eq!(
        err("schedule:\n  1:\n  - {t: -1, x: 0, y: 0}\n"),
        "schedule.1[0].t: expected a time step (a whole number up to 4294967295), found -1"
    );
    assert_eq!(
        err("schedule:\n  1:\n  - {t: 0, x: .nan, y: 0}\n"),
        "schedule.1[0].x: expected a finite number, found .nan"
    );
    assert_eq!(err("schedule: {}\n"), "schedule: there are no robots");
    assert_eq!(err("schedule:\n  1: []\n"), "schedule.1: no waypoints");
    assert_eq!(err("cost: 3\n"), "schedule: missing");
}

#[test]
fn bytes_that_are_not_text_are_refused_with_their_position() {
    assert_eq!(
        io::decode(b"agents:\n  - \xff"),
        Err(LoadError::syntax(
            2,
            Some(5),
            "not UTF-8 text (a binary file?)"
        ))
    );
    assert_eq!(io::decode(b"map: ok"), Ok("map: ok"));
}

#[test]
fn load_errors_are_std_errors() {
    fn takes(_: &dyn std::error::Error) {}
    takes(&LoadError::mismatch("x"));
}

#[test]
fn grid_statistics_writes_the_cli_keys_in_order() {
    let st = planlab::search::outcome::Statistics {
        sum_of_costs: 7,
        lab_cost: 9,
        makespan: 4,
        high_level_expanded: 3,
        high_level_generated: 5,
        low_level_expanded: 40,
        lower_bound: None,
    };
    let text = io::write_plan(
        &continuous_plan(),
        &[io::grid_statistics("cbs-staged", &st, 0.25)],
    );
    assert!(
        text.ends_with(
            "statistics:\n  algorithm: cbs-staged\n  sum_of_costs: 7\n  lab_cost: 9\n  makespan: 4\n  \
             high_level_expanded: 3\n  high_level_generated: 5\n  low_level_expanded: 40\n  runtime_s: 0.25\n"
        ),
        "{text}"
    );
}
