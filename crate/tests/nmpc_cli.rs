//! `planlab nmpc` from the command line: the JSON shape, and messages for bad input.

#![cfg(all(feature = "cli", not(target_arch = "wasm32")))]

use std::process::{Command, Output};

const FINAL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../tests/fixtures/lab/student/turtlebot_simulation_pybullet/final_challenge"
);

fn planlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planlab"))
        .args(args)
        .output()
        .expect("run planlab")
}

/// The final challenge as one scenario with fetch points, written by `planlab convert` into a
/// folder of the calling test's own (tests run in parallel threads of one process).
fn final_challenge_file(test: &str) -> String {
    let dir = std::env::temp_dir().join(format!("planlab-nmpc-cli-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("final_challenge.yaml").display().to_string();
    let o = planlab(&[
        "convert",
        "--stages",
        &format!("{FINAL}/env_2.yaml"),
        &format!("{FINAL}/env_2_stage.yaml"),
        "-o",
        &out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn json_has_the_issue_shape() {
    let env = final_challenge_file("json_has_the_issue_shape");
    let o = planlab(&[
        "nmpc",
        &env,
        "--reference",
        "straight",
        "--horizon",
        "8",
        "--max-time",
        "3",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Three seconds are not enough for anyone, so there is no score.
    assert!(v["score_s"].is_null(), "{v}");
    let robots = v["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 2);
    assert_eq!(robots[0]["name"], 1);
    assert_eq!(robots[0]["finished"], false);
    assert!(robots[0]["finish_time_s"].is_null());
    assert_eq!(v["collisions"], serde_json::json!([]));
    let (mean, max) = (
        v["solve_ms"]["mean"].as_f64().unwrap(),
        v["solve_ms"]["max"].as_f64().unwrap(),
    );
    assert!(mean > 0.0 && max >= mean, "{v}");
}

/// Without a plan file, plan mode plans the scenario with CBS and follows that.
#[test]
fn without_a_plan_file_cbs_plans_first() {
    let env = final_challenge_file("without_a_plan_file_cbs_plans_first");
    let o = planlab(&["nmpc", &env, "--max-time", "8"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.starts_with("NMPC, plan reference, horizon 20"),
        "{text}"
    );
    assert!(
        text.contains("robot 1: did not finish (fetch points 0/1)"),
        "{text}"
    );
    assert!(text.contains("collisions: none"), "{text}");
}

#[test]
fn bad_input_is_named_and_fails() {
    let env = final_challenge_file("bad_input_is_named_and_fails");
    // The students' stage-1 schedule belongs to another task: it ends short of the goals.
    let o = planlab(&["nmpc", &env, &format!("{FINAL}/cbs_output_fetch_1.yaml")]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("robot 1: the plan ends at (8, 6), not at its goal (3, 0)"),
        "{err}"
    );

    let o = planlab(&["nmpc", &env, "--reference", "straight", "--dt", "0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr)
        .contains("invalid value '0' for '--dt <DT>': expected a number in [0.001, 1]"));
}
