//! Issue 12's acceptance test: every generated 10 × 10 lab-style scenario (seeds 0..60) and
//! every example scenario that grid CBS solves must be solved by cbs-rrt-star, cbs-rrt and
//! hybrid with default settings, each plan passing the independent continuous checker at
//! radius 0.2 and at the radius it was planned for (0.3 here besides the default).
//!
//! Not met yet (lab 22 and 39 still hit the node limit; a few others take more than the
//! issue's second; `planlab bench-ccbs` lists them), so it is ignored: `cargo test
//! --release -p planlab --test ccbs_lab_maps -- --ignored`. Slow in debug, and minutes in
//! release while those scenarios run to the node limit.

use planlab::check::check_continuous_plan;
use planlab::continuous::bench_ccbs::{grid_cbs_solves, ALGOS};
use planlab::continuous::lab_scenarios::lab_scenario;
use planlab::continuous::{plan, ContinuousAlgo, Params};
use planlab::io;
use planlab::scenario::Scenario;

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../static/scenarios");

fn scenarios() -> Vec<(String, Scenario)> {
    let mut out: Vec<(String, Scenario)> = (0..60)
        .map(|seed| (format!("lab seed {seed}"), lab_scenario(seed)))
        .collect();
    let mut files: Vec<_> = std::fs::read_dir(EXAMPLES)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        out.push((f.display().to_string(), io::read_scenario(&text).unwrap()));
    }
    out
}

#[test]
#[ignore = "issue 12 not met yet: lab 22 and 39 hit the node limit (bench-ccbs)"]
fn continuous_cbs_solves_what_grid_cbs_solves() {
    let mut failures = Vec::new();
    for (name, scenario) in scenarios() {
        if !grid_cbs_solves(&scenario) {
            continue;
        }
        for algo in ALGOS {
            for radius in [0.2, 0.3] {
                let params = Params {
                    radius,
                    ..Params::default()
                };
                let algo_kind = ContinuousAlgo::parse(algo).unwrap();
                match plan(&scenario, &algo_kind, &params, 0) {
                    Ok((p, _)) => {
                        for r in [0.2, radius] {
                            if let Some(v) = check_continuous_plan(&scenario, &p, r).first() {
                                failures.push(format!(
                                    "{name}: {algo} planned at {radius}, checked at {r}: {v}"
                                ));
                            }
                        }
                    }
                    Err(e) if radius == 0.2 => failures.push(format!("{name}: {algo}: {e}")),
                    // A wider robot may not fit where grid CBS's robots do.
                    Err(_) => {}
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
