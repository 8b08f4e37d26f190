//! The CCBS measurement: continuous CBS (cbs-rrt-star, cbs-rrt, hybrid) against
//! grid CBS on the generated lab-style scenarios and any others given, with the wall-clock
//! time of each plan and whether it passes the independent continuous checker. The clock is
//! passed in, since library code never reads one itself.

use super::{plan_within, ContinuousAlgo, Params};
use crate::check::check_continuous_plan;
use crate::scenario::Scenario;
use crate::search::cbs::{Cbs, CbsOptions};
use crate::search::distance::SearchInstance;
use crate::search::outcome::Outcome;
use crate::stepper::Stepper;
use serde::Serialize;
use std::rc::Rc;

/// The continuous CBS planners measured, by their command-line names.
pub const ALGOS: [&str; 3] = ["cbs-rrt-star", "cbs-rrt", "hybrid"];

/// One planner on one scenario.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlgoRun {
    /// The planner's name, one of [`ALGOS`].
    pub algo: &'static str,
    /// The failure message, if it found no plan.
    pub failure: Option<String>,
    /// Wall-clock planning time in milliseconds, by the clock passed in.
    pub ms: f64,
    /// Constraint-tree nodes the high level generated.
    pub ct_nodes: u32,
    /// Tree samples drawn for the roadmaps, summed over robots and stages.
    pub samples: u64,
    /// Sum over robots of the arrival step.
    pub sum_of_costs: u64,
    /// The first violation the independent checker found at the planning radius.
    pub violation: Option<String>,
}

/// Every planner on one scenario.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenarioRow {
    /// The scenario's name, as the caller gave it.
    pub name: String,
    /// How many robots it has.
    pub robots: usize,
    /// Whether grid CBS solves it within its default node budget.
    pub grid_cbs_solves: bool,
    /// One run per planner, in the order of [`ALGOS`].
    pub runs: Vec<AlgoRun>,
}

/// High-level nodes grid CBS may expand before "grid CBS does not solve it".
pub const GRID_CBS_NODES: u64 = 20_000;

/// Whether grid CBS (default options, [`GRID_CBS_NODES`] nodes) solves `scenario`.
pub fn grid_cbs_solves(scenario: &Scenario) -> bool {
    let Ok(instance) = SearchInstance::new(scenario) else {
        return false;
    };
    let options = CbsOptions {
        max_nodes: GRID_CBS_NODES,
        ..CbsOptions::default()
    };
    let mut cbs = Cbs::new(Rc::new(instance), options);
    matches!(cbs.run_to_end(), Outcome::Solved(_))
}

/// Plans `scenario` with every planner of [`ALGOS`] (seed `seed`), timing each with
/// `now_ms` and stopping one that is still searching after `limit_ms` (it counts as not
/// solved), and checks each plan at `params.radius`.
pub fn measure(
    name: &str,
    scenario: &Scenario,
    params: &Params,
    seed: u64,
    limit_ms: f64,
    now_ms: &mut dyn FnMut() -> f64,
) -> ScenarioRow {
    let runs = ALGOS
        .iter()
        .map(|&algo| {
            let chosen = ContinuousAlgo::parse(algo).unwrap_or(ContinuousAlgo::CbsRrtStar);
            let t0 = now_ms();
            let mut keep_going = || now_ms() - t0 < limit_ms;
            let result = plan_within(scenario, &chosen, params, seed, &mut keep_going);
            let ms = now_ms() - t0;
            match result {
                Ok((p, stats)) => AlgoRun {
                    algo,
                    failure: None,
                    ms,
                    ct_nodes: stats.cbs_nodes,
                    samples: stats.samples,
                    sum_of_costs: p.agents.iter().map(|a| a.waypoints.len() as u64 - 1).sum(),
                    violation: check_continuous_plan(scenario, &p, params.radius)
                        .first()
                        .map(|v| v.to_string()),
                },
                Err(e) => AlgoRun {
                    algo,
                    failure: Some(e.to_string()),
                    ms,
                    ct_nodes: 0,
                    samples: 0,
                    sum_of_costs: 0,
                    violation: None,
                },
            }
        })
        .collect();
    ScenarioRow {
        name: name.to_string(),
        robots: scenario.agents.len(),
        grid_cbs_solves: grid_cbs_solves(scenario),
        runs,
    }
}
