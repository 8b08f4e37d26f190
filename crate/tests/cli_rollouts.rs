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
        "--controller",
        "real",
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
            ["collisions", "holds", "mode", "robots", "score_s"]
        );
        assert_eq!(v["mode"], "async");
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
        "--controller",
        "real",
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
