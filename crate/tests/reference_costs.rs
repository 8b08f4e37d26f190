//! Every benchmark instance the reference optimal CBS solved must get exactly its
//! reference sum of costs, with a plan that passes the independent checker, with the
//! library's default options, with the command line's (every reasoning switch on) and with
//! each reasoning switch alone; EECBS with w = 1.2 must stay within 1.2 × that optimum, with
//! a proven bound at most the optimum.
//! Run with `cargo test --release --test reference_costs` (ignored in debug builds).

use planlab::check::check_grid_plan;
use planlab::io;
use planlab::scenario::Scenario;
use planlab::search::cbs::{Cbs, CbsOptions};
use planlab::search::distance::SearchInstance;
use planlab::search::eecbs::{Eecbs, Suboptimality};
use planlab::search::outcome::Outcome;
use planlab::stepper::run_with_time_limit;
use std::rc::Rc;
use std::time::{Duration, Instant};

const BENCHMARK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/benchmark");

/// One instance of reference_costs.csv, loaded: its file, its optimal sum of costs, the
/// scenario and the search instance built from it.
struct ReferenceInstance {
    file: String,
    reference: u64,
    scenario: Scenario,
    instance: Rc<SearchInstance>,
}

/// Every instance the reference solver solved, in the CSV's order.
fn reference_instances() -> impl Iterator<Item = ReferenceInstance> {
    let csv = std::fs::read_to_string(format!("{BENCHMARK}/reference_costs.csv")).unwrap();
    let lines: Vec<String> = csv.lines().skip(1).map(str::to_owned).collect();
    lines.into_iter().map(|line| {
        let fields: Vec<&str> = line.split(',').collect();
        let (file, reference) = (fields[0].to_owned(), fields[2].parse().unwrap());
        let text = std::fs::read_to_string(format!("{BENCHMARK}/{file}")).unwrap();
        let scenario = io::read_scenario(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
        let instance = Rc::new(SearchInstance::new(&scenario).unwrap());
        ReferenceInstance {
            file,
            reference,
            scenario,
            instance,
        }
    })
}

/// The library's defaults, the command line's (every reasoning switch on), and each
/// reasoning switch alone: on the defaults' search (conflict prioritisation, bypass, the WDG)
/// with every other reasoning off (shared target reasoning with target reasoning, which it
/// extends).
fn option_sets() -> Vec<CbsOptions> {
    let bare = CbsOptions {
        target_reasoning: false,
        shared_target_reasoning: false,
        rectangle_reasoning: false,
        corridor_reasoning: false,
        pseudo_corridor_reasoning: false,
        ..CbsOptions::default()
    };
    vec![
        CbsOptions::default(),
        CbsOptions::all_improvements(),
        CbsOptions {
            target_reasoning: true,
            ..bare
        },
        CbsOptions {
            target_reasoning: true,
            shared_target_reasoning: true,
            ..bare
        },
        CbsOptions {
            rectangle_reasoning: true,
            ..bare
        },
        CbsOptions {
            corridor_reasoning: true,
            ..bare
        },
        CbsOptions {
            pseudo_corridor_reasoning: true,
            ..bare
        },
    ]
}

#[test]
#[cfg_attr(debug_assertions, ignore = "slow in debug: run with --release")]
fn every_reference_instance_gets_its_optimal_cost() {
    let clock = Instant::now();
    let mut failures = Vec::new();
    let mut checked = 0;
    for ReferenceInstance {
        file,
        reference,
        scenario,
        instance,
    } in reference_instances()
    {
        for options in option_sets() {
            let mut cbs = Cbs::new(Rc::clone(&instance), options);
            // A generous guard so one regression cannot hang the suite.
            match run_with_time_limit(&mut cbs, Duration::from_secs(60)) {
                Some(Outcome::Solved(sol)) => {
                    let violations = check_grid_plan(&scenario, &sol.plan);
                    if !violations.is_empty() {
                        failures.push(format!("{file}: invalid plan: {}", violations[0]));
                    }
                    if sol.statistics.sum_of_costs != reference {
                        failures.push(format!(
                            "{file} ({options:?}): cost {} != reference {reference}",
                            sol.statistics.sum_of_costs
                        ));
                    }
                }
                other => failures.push(format!(
                    "{file} ({options:?}): not solved: {:?}",
                    other.map(|o| o.describe())
                )),
            }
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

#[test]
#[cfg_attr(debug_assertions, ignore = "slow in debug: run with --release")]
fn eecbs_stays_within_its_factor_on_every_reference_instance() {
    let w = Suboptimality::new(1.2).unwrap();
    let mut failures = Vec::new();
    let mut checked = 0;
    for ReferenceInstance {
        file,
        reference,
        scenario,
        instance,
    } in reference_instances()
    {
        let mut eecbs = Eecbs::new(instance, CbsOptions::default(), w);
        match run_with_time_limit(&mut eecbs, Duration::from_secs(60)) {
            Some(Outcome::Solved(sol)) => {
                let st = &sol.statistics;
                let violations = check_grid_plan(&scenario, &sol.plan);
                let bound = st.lower_bound.unwrap_or(0);
                let ratio = st.suboptimality_ratio().unwrap_or(f64::INFINITY);
                if !violations.is_empty() {
                    failures.push(format!("{file}: invalid plan: {}", violations[0]));
                }
                if st.sum_of_costs < reference || st.sum_of_costs as f64 > 1.2 * reference as f64 {
                    failures.push(format!(
                        "{file}: cost {} outside [{reference}, 1.2 × {reference}]",
                        st.sum_of_costs
                    ));
                }
                if bound > reference || ratio > 1.2 + 1e-9 {
                    failures.push(format!(
                        "{file}: bound {bound} (ratio {ratio:.3}) against optimum {reference}"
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
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(checked, 95);
}
