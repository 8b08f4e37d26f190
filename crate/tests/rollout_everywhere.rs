//! A rollout and its fix come out the same in the browser as natively: the plan driven on
//! the day, with the real robot's follower, against a golden summary that both targets check.
//! Times may differ by the last bits of sin/cos/atan2 between the platforms' maths libraries,
//! so they are compared to within one control tick.
//!
//! In the browser:
//! CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
//! CHROMEDRIVER=/usr/bin/chromedriver \
//! cargo test -p planlab --target wasm32-unknown-unknown --no-default-features --test rollout_everywhere

use planlab::io;
use planlab::plan::Plan;
use planlab::robot::collision::World;
use planlab::robot::controller::{ControllerConfig, FollowerLaw};
use planlab::robot::fix::{find_holds, FixOptions};
use planlab::robot::rollout::{join_stages, Rollout, RolloutConfig, RolloutReport};
use planlab::stepper::Stepper;

const ENV: &str = include_str!(
    "../../tests/fixtures/lab/student/turtlebot_simulation_pybullet/final_challenge/env_2.yaml"
);
const STAGE_1: &str =
    include_str!("../../tests/fixtures/lab/student/real_world/cbs_output_1_fetch.yaml");
const STAGE_2: &str =
    include_str!("../../tests/fixtures/lab/student/real_world/cbs_output_rrt_2.yaml");
const GOLDEN: &str = include_str!("golden/rollout_on_the_day.json");

/// One control tick: the most two platforms' runs may drift apart in time.
const TICK: f64 = 0.05;

fn summary() -> serde_json::Value {
    let world = World::new(io::read_map(ENV).unwrap(), 1.0).unwrap();
    let stages: Vec<Plan> = [STAGE_1, STAGE_2]
        .iter()
        .map(|t| io::read_plan(t).unwrap())
        .collect();
    let plan = join_stages(&stages).unwrap();
    let config = RolloutConfig {
        controller: ControllerConfig {
            law: FollowerLaw::real(),
            ..ControllerConfig::default()
        },
        ..RolloutConfig::default()
    };
    let before: RolloutReport = Rollout::new(world.clone(), &plan, config.clone())
        .unwrap()
        .run_to_end();
    let fix = find_holds(&world, &plan, &config, &FixOptions::default()).unwrap();
    serde_json::json!({
        "before": { "robots": before.robots, "collisions": before.collisions },
        "holds": fix.holds,
        "after": { "robots": fix.verified.robots, "collisions": fix.verified.collisions },
    })
}

/// Equal, except numbers under a `time_s`-like key may differ by a tick and hold lengths
/// by the search's resolution.
fn close(want: &serde_json::Value, got: &serde_json::Value, key: &str) -> Result<(), String> {
    use serde_json::Value::*;
    match (want, got) {
        (Number(a), Number(b)) => {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            let tolerance = match key {
                k if k.ends_with("time_s") => TICK + 1e-9,
                "seconds" => 0.1 + 1e-9,
                "x" | "y" => 0.22 * TICK,
                _ => 0.0,
            };
            ((a - b).abs() <= tolerance)
                .then_some(())
                .ok_or(format!("{key}: expected {a}, got {b}"))
        }
        (Array(a), Array(b)) if a.len() == b.len() => {
            a.iter().zip(b).try_for_each(|(x, y)| close(x, y, key))
        }
        (Object(a), Object(b)) if a.len() == b.len() => a
            .iter()
            .try_for_each(|(k, v)| close(v, b.get(k).ok_or(format!("missing {k}"))?, k)),
        _ if want == got => Ok(()),
        _ => Err(format!("{key}: expected {want}, got {got}")),
    }
}

fn check() {
    let want: serde_json::Value = serde_json::from_str(GOLDEN).unwrap();
    let got = summary();
    if let Err(difference) = close(&want, &got, "") {
        panic!("the rollout differs from the golden summary: {difference}\ngot: {got}");
    }
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_rollout_and_fix_match_the_golden_summary() {
    if std::env::var_os("PLANLAB_BLESS").is_some() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/golden/rollout_on_the_day.json"
        );
        std::fs::write(path, serde_json::to_string_pretty(&summary()).unwrap()).unwrap();
    }
    check();
}

#[cfg(target_arch = "wasm32")]
mod browser {
    use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};
    wasm_bindgen_test_configure!(run_in_browser);

    #[wasm_bindgen_test]
    fn the_rollout_and_fix_match_the_golden_summary_in_the_browser() {
        super::check();
    }
}
