//! Every benchmark instance the reference optimal CBS solved must get exactly its
//! reference sum of costs, with a plan that passes the independent checker.
//! Run with `cargo test --release --test reference_costs` (ignored in debug builds).

use planlab::check::check_grid_plan;
use planlab::io;
use planlab::search::cbs::{Cbs, CbsOptions};
use planlab::search::distance::SearchInstance;
use planlab::search::outcome::Outcome;
use planlab::stepper::run_with_time_limit;
use std::rc::Rc;
use std::time::{Duration, Instant};

const BENCHMARK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/benchmark");

#[test]
#[cfg_attr(debug_assertions, ignore = "slow in debug: run with --release")]
fn every_reference_instance_gets_its_optimal_cost() {
    let csv = std::fs::read_to_string(format!("{BENCHMARK}/reference_costs.csv")).unwrap();
    let clock = Instant::now();
    let mut failures = Vec::new();
    let mut checked = 0;
    for line in csv.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let (file, reference): (&str, u64) = (fields[0], fields[2].parse().unwrap());
        let text = std::fs::read_to_string(format!("{BENCHMARK}/{file}")).unwrap();
        let scenario = io::read_scenario(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
        let instance = Rc::new(SearchInstance::new(&scenario).unwrap());
        let mut cbs = Cbs::new(instance, CbsOptions::default());
        // A generous guard so one regression cannot hang the suite.
        match run_with_time_limit(&mut cbs, Duration::from_secs(60)) {
            Some(Outcome::Solved(sol)) => {
                let violations = check_grid_plan(&scenario, &sol.plan);
                if !violations.is_empty() {
                    failures.push(format!("{file}: invalid plan: {}", violations[0]));
                }
                if sol.statistics.sum_of_costs != reference {
                    failures.push(format!(
                        "{file}: cost {} != reference {reference}",
                        sol.statistics.sum_of_costs
                    ));
                }
            }
            other => failures.push(format!(
                "{file}: not solved: {:?}",
                other.map(|o| o.describe())
            )),
        }
        checked += 1;
    }
    eprintln!(
        "{checked} reference instances in {:.1} s",
        clock.elapsed().as_secs_f64()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(checked, 95);
}
