//! The `simulate` and `export-real` commands end to end: the JSON shape scripts rely on,
//! holds written by `--fix` and read back, and the real-arena files.

use planlab::io;
use planlab::robot::arena::{parse_markers, Arena};
use std::path::PathBuf;
use std::process::Command;

const LAB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/lab/student");

fn lab(rel: &str) -> String {
    format!("{LAB}/{rel}")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("planlab-rollouts-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn planlab(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_planlab"))
        .args(args)
        .output()
        .expect("the planlab binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn keys(v: &serde_json::Value) -> Vec<&str> {
    let mut k: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    k.sort();
    k
}

#[test]
fn simulate_json_fix_and_the_holds_read_back() {
    let dir = scratch("fix");
    let fixed = dir.join("fixed.yaml");
    let env = lab("turtlebot_simulation_pybullet/final_challenge/env_2.yaml");
    let (s1, s2) = (
        lab("real_world/cbs_output_1_fetch.yaml"),
        lab("real_world/cbs_output_rrt_2.yaml"),
    );
    let (ok, out, err) = planlab(&[
        "simulate",
        &env,
        &s1,
        &s2,
        "--preset",
        "burger-real",
        "--json",
        "--fix",
        "-o",
        fixed.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).expect("each line is one JSON object"))
        .collect();
    assert_eq!(
        lines.len(),
        2,
        "the rollout, then the rollout with the fix: {out}"
    );
    for v in &lines {
        assert_eq!(
            keys(v),
            ["collisions", "holds", "mode", "preset", "robots", "score_s"]
        );
        assert_eq!(v["mode"], "async");
        assert_eq!(v["preset"], "burger-real");
        for r in v["robots"].as_array().unwrap() {
            assert_eq!(keys(r), ["finish_time_s", "finished", "name"]);
        }
        for c in v["collisions"].as_array().unwrap() {
            assert_eq!(keys(c), ["kind", "time_s", "who", "x", "y"]);
        }
    }
    let before = &lines[0];
    assert_eq!(before["collisions"][0]["kind"], "robot");
    assert_eq!(before["collisions"][0]["who"], serde_json::json!([1, 2]));
    assert!(lines[1]["collisions"].as_array().unwrap().is_empty());
    assert!(!lines[1]["holds"].as_array().unwrap().is_empty());

    // The written file is a schedule the lab scripts read (cost + schedule) with the holds
    // as an extra key; simulating it again applies them: no collision.
    let written = std::fs::read_to_string(&fixed).unwrap();
    assert!(written.starts_with("cost: "));
    io::read_plan(&written).expect("the written plan loads");
    let (ok, out, err) = planlab(&[
        "simulate",
        &env,
        fixed.to_str().unwrap(),
        "--preset",
        "burger-real",
        "--json",
    ]);
    assert!(ok, "{err}");
    let again: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert!(
        again["collisions"].as_array().unwrap().is_empty(),
        "{again}"
    );
    assert_eq!(again["holds"], lines[1]["holds"]);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn simulate_reports_bad_input_clearly() {
    let env = lab("turtlebot_simulation_pybullet/final_challenge/env_2.yaml");
    let (ok, _, err) = planlab(&["simulate", &env, "/nonexistent/plan.yaml"]);
    assert!(!ok);
    assert!(
        err.starts_with("/nonexistent/plan.yaml: cannot read: ") && err.ends_with("\n1 problem\n"),
        "{err}"
    );
    let plan = lab("turtlebot_simulation_pybullet/final_challenge/cbs_output.yaml");
    let (ok, _, err) = planlab(&["simulate", &env, &plan, "--max-linear=-1"]);
    assert!(!ok);
    assert!(
        err.contains(
            "invalid value '-1' for '--max-linear <MAX_LINEAR>': expected a number in (0, 10]"
        ),
        "{err}"
    );
    let (ok, _, err) = planlab(&["simulate", &env, &plan, "--pid-linear", "1,2"]);
    assert!(!ok);
    assert!(err.contains("expected KP,KI,KD"), "{err}");
    // A gain of another law than the preset's is refused, naming the preset.
    let (ok, _, err) = planlab(&[
        "simulate",
        &env,
        &plan,
        "--preset",
        "turtlebot3-lab",
        "--k1",
        "0.3",
    ]);
    assert!(!ok);
    assert!(
        err.contains(
            "--k1/--k2 set the sim law's gains, but preset turtlebot3-lab uses another law"
        ),
        "{err}"
    );
    let (ok, _, err) = planlab(&["simulate", &env, &plan, "--preset", "pybullet"]);
    assert!(!ok);
    assert!(
        err.contains("pybullet-course"),
        "the choices are listed: {err}"
    );
}

#[test]
fn simulate_with_each_preset_names_it_and_the_course_preset_is_the_default() {
    let env = lab("turtlebot_simulation_pybullet/final_challenge/env_2.yaml");
    let plan = lab("turtlebot_simulation_pybullet/final_challenge/cbs_output.yaml");
    let (ok, out, err) = planlab(&["simulate", &env, &plan]);
    assert!(ok, "{err}");
    assert!(
        out.starts_with("preset pybullet-course: the course's PyBullet scripts"),
        "{out}"
    );
    let (ok, help, _) = planlab(&["simulate", "--help"]);
    assert!(ok);
    for p in planlab::robot::preset::RobotPreset::ALL {
        assert!(help.contains(p.name()), "--help lists {p}: {help}");
    }
    // On the real arena of a (skewed) marker file, with the lab's robots; a preset with
    // solid walls is refused there, and so is a cell size besides the markers.
    let dir = scratch("simulate-markers");
    let markers = dir.join("markers.yaml");
    std::fs::write(
        &markers,
        "id500: [-0.41, 0.47]\nid501: [0.40, 0.49]\nid502: [0.44, -0.52]\nid503: [-0.39, -0.48]\n",
    )
    .unwrap();
    let m = markers.to_str().unwrap();
    let lab_robots = ["--preset", "turtlebot3-lab", "--json"];
    let (ok, out, err) =
        planlab(&[&["simulate", &env, &plan, "--markers", m], &lab_robots[..]].concat());
    assert!(ok, "{err}");
    assert!(out.contains("\"preset\":\"turtlebot3-lab\""), "{out}");
    let (ok, _, err) = planlab(&["simulate", &env, &plan, "--markers", m]);
    assert!(!ok);
    assert!(err.contains("marks on the floor"), "{err}");
    let (ok, _, err) = planlab(&[
        "simulate",
        &env,
        &plan,
        "--markers",
        m,
        "--cell-size",
        "0.1",
    ]);
    assert!(!ok);
    assert!(err.contains("--cell-size"), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn export_real_writes_the_whole_plan_and_each_stage_in_metres() {
    let dir = scratch("export");
    let markers = dir.join("markers.txt");
    // Pasted pose-message lines, TL, TR, BR, BL.
    std::fs::write(
        &markers,
        "position:\n  x: -0.52\n  y: 0.41\n  z: 1.1\norientation:\n  x: 0.0\n  y: 0.0\n  z: 0.0\n  w: 1.0\n\
         position:\n  x: 0.55\n  y: 0.43\n  z: 1.1\n\
         position:\n  x: 0.57\n  y: -0.38\n  z: 1.1\n\
         position:\n  x: -0.50\n  y: -0.40\n  z: 1.1\n",
    )
    .unwrap();
    let out = dir.join("cbs_output_real.yaml");
    let env = lab("turtlebot_simulation_pybullet/final_challenge/env_2.yaml");
    let (s1, s2) = (
        lab("turtlebot_simulation_pybullet/final_challenge/cbs_output_fetch_1.yaml"),
        lab("turtlebot_simulation_pybullet/final_challenge/cbs_output_fetch_2.yaml"),
    );
    let (ok, stdout, err) = planlab(&[
        "export-real",
        &env,
        &s1,
        &s2,
        "--markers",
        markers.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("m per cell"), "{stdout}");
    let (real, sim) = parse_markers(&std::fs::read_to_string(&markers).unwrap()).unwrap();
    let arena = Arena::new(real, sim).unwrap();
    let stage1 = io::read_plan(&std::fs::read_to_string(&s1).unwrap()).unwrap();
    let exported =
        io::read_plan(&std::fs::read_to_string(dir.join("cbs_output_real_fetch_1.yaml")).unwrap())
            .unwrap();
    assert_eq!(exported.coords, planlab::plan::Coords::Continuous);
    for (a, b) in stage1.agents.iter().zip(&exported.agents) {
        assert_eq!(a.name, b.name);
        for (w, r) in a.waypoints.iter().zip(&b.waypoints) {
            let want = arena.to_real((w.x, w.y));
            assert!((r.x - want.0).abs() < 1e-9 && (r.y - want.1).abs() < 1e-9);
            assert_eq!(w.t, r.t);
        }
    }
    assert!(dir.join("cbs_output_real_fetch_2.yaml").exists());
    let whole = io::read_plan(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert!(whole.agents[0].waypoints.len() > stage1.agents[0].waypoints.len());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_continuous_plan_without_a_preset_is_rolled_out_with_the_default_one() {
    let dir = scratch("default-preset-plan");
    let out = dir.join("rrt.yaml");
    let env = lab("turtlebot_simulation_pybullet/final_challenge/env_2.yaml");
    let (ok, _, err) = planlab(&[
        "plan",
        &env,
        "--algo",
        "cbs-rrt",
        "--samples",
        "2000",
        "-o",
        out.to_str().unwrap(),
    ]);
    // Contacts at the default radius are a warning, not a failure: the plan is written.
    assert!(ok, "{err}");
    assert!(out.exists());
    assert!(err.contains("rolled out with pybullet-course: "), "{err}");
    if err.contains("contact at") {
        assert!(err.contains("plan with --preset pybullet-course"), "{err}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn plan_with_a_preset_plans_its_clearance_and_rolls_the_plan_out() {
    let dir = scratch("preset-plan");
    let out = dir.join("rrt.yaml");
    let env = lab("turtlebot_simulation_pybullet/final_challenge/env_2.yaml");
    let args = |preset: &'static str| {
        [
            "plan",
            &env,
            "--algo",
            "rrt-star",
            "--samples",
            "4000",
            "--preset",
            preset,
            "-o",
            out.to_str().unwrap(),
        ]
        .map(str::to_owned)
    };
    let run = |a: &[String]| planlab(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let (ok, _, err) = run(&args("pybullet-student"));
    assert!(ok, "{err}");
    assert!(
        err.contains("rolled out with pybullet-student: no contact"),
        "{err}"
    );
    let written = std::fs::read_to_string(&out).unwrap();
    let radius = planlab::robot::preset::RobotPreset::PybulletStudent.planning_radius_cells();
    assert!(written.contains(&format!("radius: {radius}")), "{written}");
    // On the lab's arena a robot is wider than a cell: said, with the figures.
    let (ok, _, err) = run(&args("turtlebot3-lab"));
    assert!(!ok);
    assert!(
        err.contains("--preset turtlebot3-lab: its planning radius is 0.135 m = 1.49 cells"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn export_real_and_split_write_the_lab_ros_names_course_corners_and_sorted_robots() {
    let dir = scratch("lab-ros");
    let markers = dir.join("markers.yaml");
    // A skewed marker set: the homography maps every point, no cell size is assumed.
    std::fs::write(
        &markers,
        "id500: [-0.41, 0.47]\nid501: [0.40, 0.49]\nid502: [0.44, -0.52]\nid503: [-0.39, -0.48]\n",
    )
    .unwrap();
    let out = dir.join("real.yaml");
    let env = lab("turtlebot_simulation_pybullet/final_challenge/env_2.yaml");
    let (s1, s2) = (
        lab("turtlebot_simulation_pybullet/final_challenge/cbs_output_fetch_1.yaml"),
        lab("turtlebot_simulation_pybullet/final_challenge/cbs_output_fetch_2.yaml"),
    );
    let (ok, stdout, err) = planlab(&[
        "export-real",
        &env,
        &s1,
        &s2,
        "--markers",
        markers.to_str().unwrap(),
        "--corners",
        "course",
        "--stage-names",
        "lab-ros",
        "--sort-by-name",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("BL (0.0, 0.0)"), "{stdout}");
    let course = planlab::robot::export::CornerPreset::Course.sim_corners();
    let (real, _) = parse_markers(&std::fs::read_to_string(&markers).unwrap()).unwrap();
    let arena = Arena::new(real, course).unwrap();
    let stage1 = io::read_plan(&std::fs::read_to_string(&s1).unwrap()).unwrap();
    let first =
        io::read_plan(&std::fs::read_to_string(dir.join("cbs_output_1_fetch.yaml")).unwrap())
            .unwrap();
    let w = stage1.agents[0].waypoints[0];
    let want = arena.to_real((w.x, w.y));
    let got = first.agents[0].waypoints[0];
    assert!((got.x - want.0).abs() < 1e-9 && (got.y - want.1).abs() < 1e-9);
    assert!(dir.join("cbs_output_rrt_2.yaml").exists());
    assert!(!dir.join("real_fetch_1.yaml").exists());
    // convert --split names its stage files the same way.
    let joined = dir.join("joined.yaml");
    let joined = joined.to_str().unwrap();
    let scenario = dir.join("challenge.yaml");
    let (ok, _, err) = planlab(&[
        "convert",
        "--stages",
        &lab("turtlebot_simulation_pybullet/final_challenge/env_2.yaml"),
        &lab("turtlebot_simulation_pybullet/final_challenge/env_2_stage.yaml"),
        "-o",
        scenario.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let (ok, _, err) = planlab(&["plan", scenario.to_str().unwrap(), "-o", joined]);
    assert!(ok, "{err}");
    let split_dir = dir.join("split");
    std::fs::create_dir_all(&split_dir).unwrap();
    let (ok, _, err) = planlab(&[
        "convert",
        "--split",
        joined,
        "--scenario",
        scenario.to_str().unwrap(),
        "--stage-names",
        "lab-ros",
        "-o",
        split_dir.join("cbs_output.yaml").to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(split_dir.join("cbs_output_1_fetch.yaml").exists());
    assert!(split_dir.join("cbs_output_rrt_2.yaml").exists());
    let _ = std::fs::remove_dir_all(dir);
}
