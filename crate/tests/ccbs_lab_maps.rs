//! Continuous CBS solves the lab's maps: every generated 10 × 10 lab-style scenario and every
//! example scenario that grid CBS solves is solved by cbs-rrt-star, cbs-rrt and hybrid with
//! default settings, and each plan passes the independent continuous checker at radius 0.2
//! and at the radius it was planned for. Slow in debug: run with --release.

use planlab::check::check_continuous_plan;
use planlab::continuous::lab_scenarios::lab_scenario;
use planlab::continuous::{plan, ContinuousAlgo, Params};
use planlab::io;
use planlab::scenario::Scenario;
use planlab::search::cbs::{Cbs, CbsOptions};
use planlab::search::distance::SearchInstance;
use planlab::search::outcome::Outcome;
use planlab::stepper::run_with_time_limit;
use std::rc::Rc;
use std::time::{Duration, Instant};

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../static/scenarios");

fn grid_cbs_solves(scenario: &Scenario) -> bool {
    let instance = Rc::new(SearchInstance::new(scenario).unwrap());
    let mut cbs = Cbs::new(instance, CbsOptions::default());
    matches!(
        run_with_time_limit(&mut cbs, Duration::from_secs(20)),
        Some(Outcome::Solved(_))
    )
}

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
#[cfg_attr(debug_assertions, ignore = "slow in debug: run with --release")]
fn continuous_cbs_solves_what_grid_cbs_solves() {
    let mut failures = Vec::new();
    let mut solved = 0;
    for (name, scenario) in scenarios() {
        if !grid_cbs_solves(&scenario) {
            eprintln!("{name}: grid CBS does not solve it; skipped");
            continue;
        }
        for algo in ["cbs-rrt-star", "cbs-rrt", "hybrid"] {
            let params = Params::default();
            let clock = Instant::now();
            let result = plan(&scenario, &ContinuousAlgo::parse(algo).unwrap(), &params, 0);
            let ms = clock.elapsed().as_secs_f64() * 1e3;
            match result {
                Ok((p, stats)) => {
                    eprintln!("{name}: {algo} {ms:.0} ms, {} CT nodes", stats.cbs_nodes);
                    for r in [0.2, params.radius] {
                        let v = check_continuous_plan(&scenario, &p, r);
                        if !v.is_empty() {
                            failures.push(format!("{name}: {algo} at r = {r}: {}", v[0]));
                        }
                    }
                    solved += 1;
                }
                Err(e) => {
                    eprintln!("{name}: {algo} FAILED after {ms:.0} ms: {e}");
                    failures.push(format!("{name}: {algo}: {e}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    assert!(solved >= 150, "only {solved} plans");
}
