//! The `planlab` binary: exit codes, messages naming the file, and files it writes.

#![cfg(all(feature = "cli", not(target_arch = "wasm32")))]

use planlab::grid::Cell;
use planlab::io;
use std::path::PathBuf;
use std::process::{Command, Output};

const LAB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/lab");
const FINAL: &str = "student/turtlebot_simulation_pybullet/final_challenge";

fn planlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planlab"))
        .args(args)
        .output()
        .expect("run planlab")
}

fn lab(path: &str) -> String {
    format!("{LAB}/{path}")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("planlab-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn validate_prints_a_summary_for_a_good_scenario() {
    let o = planlab(&["validate", &lab(&format!("{FINAL}/env_2.yaml"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o)
            .ends_with("env_2.yaml: ok: 10 × 10 grid, 26 obstacles, 2 agents, 0 fetch points\n"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn validate_combines_a_map_file_and_an_agents_file() {
    let dir = "course/turtlebot_simulation_pybullet/final_challenge";
    let o = planlab(&[
        "validate",
        &lab(&format!("{dir}/env.yaml")),
        "--agents",
        &lab(&format!("{dir}/actors.yaml")),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("actors.yaml: ok: 10 × 10 grid"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn validate_lists_every_problem_and_exits_1() {
    let dir = temp_dir("validate");
    let file = dir.join("bad.yaml");
    std::fs::write(
        &file,
        "agents:\n- {name: 1, start: [1, 1], goal: [5, 5]}\n- {name: 2, start: [0, 0], goal: [5, 5]}\n\
         map: {dimensions: [3, 3], obstacles: [[1, 1]]}\n",
    )
    .unwrap();
    let o = planlab(&["validate", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let f = file.display();
    assert_eq!(
        stderr(&o),
        format!(
            "{f}: agents[0].start: start (1, 1) is on an obstacle\n\
             {f}: agents[0].goal: goal (5, 5) is outside the 3 × 3 grid\n\
             {f}: agents[1].goal: goal (5, 5) is outside the 3 × 3 grid\n\
             {f}: agents[1].goal: robot 2 has goal (5, 5), which is also robot 1's goal; \
             robots stay on their goals, so both can never finish\n\
             4 problems\n"
        )
    );
    std::fs::write(&file, "agents:\n - name: 1\n  start: [0, 0]\n").unwrap();
    let o = planlab(&["validate", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).starts_with(&format!("{f}: line 3, column 3: ")),
        "{}",
        stderr(&o)
    );
    std::fs::write(&file, b"map: \xff\n").unwrap();
    let o = planlab(&["validate", file.to_str().unwrap()]);
    assert_eq!(
        stderr(&o),
        format!("{f}: line 1, column 6: not UTF-8 text (a binary file?)\n1 problem\n")
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn convert_stages_writes_a_scenario_with_fetch_points() {
    let dir = temp_dir("stages");
    let out = dir.join("final_challenge.yaml");
    let o = planlab(&[
        "convert",
        "--stages",
        &lab(&format!("{FINAL}/env_2.yaml")),
        &lab(&format!("{FINAL}/env_2_stage.yaml")),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = io::read_scenario(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(s.agents[0].fetch, vec![Cell::new(9, 6)]);

    let refused = dir.join("refused.yaml");
    let o = planlab(&[
        "convert",
        "--stages",
        &lab(&format!("{FINAL}/env_2.yaml")),
        &lab(&format!("{FINAL}/actors2.yaml")),
        "-o",
        refused.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains(
            "actors2.yaml: robot 1: stage 2 starts at (6, 8), but stage 1 ends at (9, 6)"
        ),
        "{}",
        stderr(&o)
    );
    assert!(!refused.exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn convert_movingai_and_split_a_plan_into_stage_files() {
    let dir = temp_dir("movingai");
    let map = dir.join("t.map");
    let scen = dir.join("t.scen");
    std::fs::write(
        &map,
        "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n...\r\n@..",
    )
    .unwrap();
    std::fs::write(&scen, "version 1\n0\tt.map\t3\t2\t0\t0\t2\t1\t3\n").unwrap();
    let out = dir.join("env.yaml");
    let o = planlab(&[
        "convert",
        "--map",
        map.to_str().unwrap(),
        "--scen",
        scen.to_str().unwrap(),
        "--agents",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        "agents:\n- name: agent0\n  start: [0, 1]\n  goal: [2, 0]\nmap:\n  dimensions: [3, 2]\n  obstacles:\n  - [0, 0]\n"
    );
    let o = planlab(&[
        "convert",
        "--map",
        map.to_str().unwrap(),
        "--scen",
        scen.to_str().unwrap(),
        "--agents",
        "2",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).ends_with(
            "t.scen: 2 agents asked for, but the scen file has only 1 tasks\n1 problem\n"
        ),
        "{}",
        stderr(&o)
    );

    // The student's plan, cut at the fetch points it was planned for.
    let scenario = dir.join("scenario.yaml");
    std::fs::write(
        &scenario,
        "agents:\n- {name: 1, start: [9, 9], fetch: [[8, 6]], goal: [6, 0]}\n\
         - {name: 2, start: [0, 9], fetch: [[2, 6]], goal: [3, 0]}\n"
            .to_owned()
            + &std::fs::read_to_string(lab("student/cbs/env.yaml")).unwrap(),
    )
    .unwrap();
    let o = planlab(&[
        "convert",
        "--split",
        &lab(&format!("{FINAL}/cbs_output.yaml")),
        "--scenario",
        scenario.to_str().unwrap(),
        "-o",
        dir.join("cbs_output.yaml").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(dir.join("cbs_output_fetch_1.yaml")).unwrap(),
        std::fs::read_to_string(lab(&format!("{FINAL}/cbs_output_fetch_1.yaml"))).unwrap()
    );
    assert!(dir.join("cbs_output_fetch_2.yaml").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn check_accepts_the_courses_own_cbs_output() {
    let dir = "course/turtlebot_simulation_pybullet/final_challenge";
    let o = planlab(&[
        "check",
        &lab(&format!("{dir}/env.yaml")),
        &lab(&format!("{dir}/cbs_output.yaml")),
        "--agents",
        &lab(&format!("{dir}/actors.yaml")),
        "--radius",
        "0.2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).ends_with("ok: 2 robots, makespan 22, cost 46, clear at radius 0.2\n"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn check_names_every_violation_and_fails() {
    let dir = "course/turtlebot_simulation_pybullet/final_challenge";
    let text = std::fs::read_to_string(lab(&format!("{dir}/cbs_output.yaml"))).unwrap();
    let mut plan = io::read_plan(&text).unwrap();
    // Teleport robot 1 from its start two cells away.
    plan.agents[0].waypoints[1].x -= 1.0;
    let out = temp_dir("check").join("broken.yaml");
    std::fs::write(&out, io::write_plan(&plan, &[])).unwrap();
    let o = planlab(&[
        "check",
        &lab(&format!("{dir}/env.yaml")),
        out.to_str().unwrap(),
        "--agents",
        &lab(&format!("{dir}/actors.yaml")),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("broken.yaml: robot 1, t = 1: jumps from (9, 9) to (7, 9), not a single step"),
        "{err}"
    );
    // Waiting at (7, 9) afterwards is legal, so that is the only violation.
    assert!(err.ends_with("\n1 problem\n"), "{err}");
}

#[test]
fn plan_writes_continuous_plans_that_check_clears() {
    let dir = temp_dir("plan-hybrid");
    let out = dir.join("cbs_output_rrt.yaml");
    let scenario = format!(
        "{}/../static/scenarios/final_challenge.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let o = planlab(&[
        "plan",
        &scenario,
        "--algo",
        "hybrid",
        "--seed",
        "3",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("algorithm: hybrid"), "{text}");
    let plan = io::read_plan(&text).unwrap();
    assert_eq!(plan.coords, planlab::plan::Coords::Continuous);
    let o = planlab(&["check", &scenario, out.to_str().unwrap(), "--radius", "0.2"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn bench_refuses_a_continuous_planner_at_once() {
    let o = planlab(&["bench", &lab("."), "--algo", "rrt-star"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("--algo rrt-star: a continuous planner"),
        "{}",
        stderr(&o)
    );
}
