//! `planlab plan` writes a cbs_output.yaml that `planlab check` accepts, with the statistics
//! section; failures are reported in words with a failing exit code.

use std::path::PathBuf;
use std::process::{Command, Output};

const BENCH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/benchmark");

fn planlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_planlab"))
        .args(args)
        .output()
        .unwrap()
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("planlab-plan-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn plan_then_check_passes_and_reports_statistics() {
    let env = format!("{BENCH}/8x8_obst12/map_8by8_obst12_agents8_ex2.yaml");
    for algo in ["cbs", "prioritised"] {
        let out = temp(algo).join("cbs_output.yaml");
        let o = planlab(&["plan", &env, "--algo", algo, "-o", out.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(
            text.contains("statistics:")
                && text.contains("sum_of_costs:")
                && text.contains("runtime_s:")
        );
        if algo == "cbs" {
            // The reference optimum of this instance: 55, so the lab cost is 55 + 8.
            assert!(text.starts_with("cost: 63\n"), "{text}");
        }
        let c = planlab(&["check", &env, out.to_str().unwrap()]);
        assert!(c.status.success(), "{}", String::from_utf8_lossy(&c.stderr));
    }
}

#[test]
fn the_reasoning_switches_keep_the_optimum() {
    let env = format!("{BENCH}/8x8_obst12/map_8by8_obst12_agents8_ex2.yaml");
    for switches in [
        &["--no-rectangle-reasoning"][..],
        &["--no-corridor-reasoning"],
        &["--no-rectangle-reasoning", "--no-corridor-reasoning"],
        &["--no-pseudo-corridor-reasoning"],
        &["--no-shared-target-reasoning"],
        &[
            "--no-rectangle-reasoning",
            "--no-corridor-reasoning",
            "--no-pseudo-corridor-reasoning",
            "--no-shared-target-reasoning",
        ],
    ] {
        let mut args = vec!["plan", env.as_str(), "-o", "-"];
        args.extend(switches);
        let o = planlab(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(text.starts_with("cost: 63\n"), "{switches:?}: {text}");
    }
}

#[test]
fn a_tiny_node_budget_is_reported_and_fails() {
    let env = format!("{BENCH}/8x8_obst12/map_8by8_obst12_agents12_ex7.yaml");
    let out = temp("budget").join("x.yaml");
    let o = planlab(&[
        "plan",
        &env,
        "--max-nodes",
        "3",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("no solution within 3 nodes"));
    assert!(!out.exists());
}

#[test]
fn bench_summarises_a_folder_against_the_reference() {
    let o = planlab(&[
        "bench",
        BENCH,
        "--filter",
        "agents4_ex1.yaml",
        "--time-limit",
        "5",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("map_8by8_obst12_agents4_ex1.yaml") && text.contains("solved"));
    assert!(
        text.lines()
            .any(|l| l.starts_with("8x8_obst12") && l.contains(" 1/1 ")),
        "{text}"
    );
}

/// A plan with conflicts is written (to look at) but never a success: the staged planner's
/// seam conflict on the final challenge is named, with why and what to use instead.
#[test]
fn a_staged_plan_with_a_seam_conflict_is_written_and_fails() {
    let env = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../static/scenarios/final_challenge.yaml"
    );
    let out = temp("staged").join("staged.yaml");
    let o = planlab(&[
        "plan",
        env,
        "--algo",
        "cbs-staged",
        "-o",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{stderr}");
    assert!(out.exists());
    assert!(
        stderr.contains("the independent check finds 1 problem")
            && stderr.contains("t = 24: robots 1 and 2 are both at (6, 0)")
            && stderr.contains("--algo cbs plans all stages together"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let runtime = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("runtime_s: "))
        .expect("runtime_s written");
    let decimals = runtime.split('.').nth(1).map_or(0, str::len);
    assert!(decimals <= 6, "runtime_s: {runtime}");
}
