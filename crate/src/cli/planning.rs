//! What `plan` and `bench` share: the algorithm and improvement options, and running a
//! planner under a time limit.

use planlab::scenario::Scenario;
use planlab::search::cbs::CbsOptions;
use planlab::search::heuristic::Heuristic;
use planlab::search::outcome::Outcome;
use planlab::search::planner::{planner, Algorithm, PlannerOptions};
use planlab::search::prioritised::PrioritisedOptions;
use planlab::stepper::run_with_time_limit;
use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum AlgoArg {
    /// Each robot alone by grid A* (robots ignore each other).
    Astar,
    /// Optimal CBS, planning all fetch stages jointly.
    Cbs,
    /// The lab's old way: CBS per stage, concatenated.
    CbsStaged,
    /// Prioritised planning: fast, suboptimal.
    Prioritised,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum HeuristicArg {
    None,
    Cg,
    Wdg,
}

/// Options every planning command takes.
#[derive(clap::Args, Clone, Debug)]
pub struct PlanningArgs {
    #[arg(long, value_enum, default_value = "cbs")]
    pub algo: AlgoArg,
    /// Stop CBS after expanding this many nodes.
    #[arg(long, default_value_t = 1_000_000, value_name = "N")]
    pub max_nodes: u64,
    /// Give up after this many seconds.
    #[arg(long, default_value_t = 30.0, value_name = "S")]
    pub time_limit: f64,
    /// CBS: split on the first conflict instead of cardinal ones first.
    #[arg(long)]
    pub no_prioritize: bool,
    /// CBS: never bypass a conflict.
    #[arg(long)]
    pub no_bypass: bool,
    /// CBS high-level heuristic.
    #[arg(long, value_enum, default_value = "wdg")]
    pub heuristic: HeuristicArg,
    /// Prioritised planning: robot orders to try after the first fails.
    #[arg(long, default_value_t = 200, value_name = "N")]
    pub restarts: u32,
    /// Prioritised planning: seed for the later orders.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl PlanningArgs {
    pub fn algorithm(&self) -> Algorithm {
        match self.algo {
            AlgoArg::Astar => Algorithm::Astar,
            AlgoArg::Cbs => Algorithm::Cbs,
            AlgoArg::CbsStaged => Algorithm::CbsStaged,
            AlgoArg::Prioritised => Algorithm::Prioritised,
        }
    }

    pub fn options(&self) -> PlannerOptions {
        PlannerOptions {
            cbs: CbsOptions {
                prioritize_conflicts: !self.no_prioritize,
                bypass: !self.no_bypass,
                heuristic: match self.heuristic {
                    HeuristicArg::None => Heuristic::None,
                    HeuristicArg::Cg => Heuristic::Cg,
                    HeuristicArg::Wdg => Heuristic::Wdg,
                },
                max_nodes: self.max_nodes,
            },
            prioritised: PrioritisedOptions {
                max_restarts: self.restarts,
                seed: self.seed,
            },
        }
    }

    /// Plans `scenario`; the outcome and the wall time it took. `Err` lists the scenario's
    /// problems.
    pub fn run(&self, scenario: &Scenario) -> Result<(Outcome, Duration), Vec<String>> {
        let limit = Duration::from_secs_f64(self.time_limit.max(0.0));
        let clock = Instant::now();
        let mut stepper = planner(scenario, self.algorithm(), self.options())
            .map_err(|ps| ps.iter().map(|p| p.to_string()).collect::<Vec<_>>())?;
        let outcome = run_with_time_limit(stepper.as_mut(), limit).unwrap_or_else(|| {
            Outcome::BudgetExhausted {
                message: format!("no solution within the time limit of {} s", self.time_limit),
                lower_bound: 0,
            }
        });
        Ok((outcome, clock.elapsed()))
    }
}
