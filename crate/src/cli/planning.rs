//! What `plan` and `bench` share: the algorithm and improvement options, and running a
//! planner under a time limit.

use super::numbers::{whole, WALL_SECONDS};
use planlab::planner_choice::{Family, PlannerChoice};
use planlab::scenario::Scenario;
use planlab::search::cbs::{CbsOptions, DEFAULT_MAX_NODES};
use planlab::search::eecbs::Suboptimality;
use planlab::search::heuristic::Heuristic;
use planlab::search::outcome::Outcome;
use planlab::search::planner::{planner, Algorithm, PlannerOptions};
use planlab::search::prioritised::PrioritisedOptions;
use planlab::stepper::run_with_time_limit;
use std::time::{Duration, Instant};

/// `--suboptimality W`: a number ≥ 1.
fn parse_suboptimality(text: &str) -> Result<Suboptimality, String> {
    let w: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("expected a number of at least 1, found {text:?}"))?;
    Suboptimality::new(w)
}

/// Options every planning command takes.
#[derive(clap::Args, Clone, Debug)]
pub struct PlanningArgs {
    #[arg(long, value_enum, default_value = "cbs")]
    pub algo: PlannerChoice,
    /// Stop CBS after expanding this many nodes (1..=1000000000).
    #[arg(long, default_value_t = DEFAULT_MAX_NODES, value_name = "N",
          value_parser = whole(1u64..=1_000_000_000))]
    pub max_nodes: u64,
    /// Give up after this many seconds of wall-clock time, every planner (0 < S ≤ 86400).
    #[arg(long, default_value_t = 30.0, value_name = "S", value_parser = WALL_SECONDS.parser())]
    pub time_limit: f64,
    /// CBS: split on the first conflict instead of cardinal ones first.
    #[arg(long)]
    pub no_prioritize: bool,
    /// CBS: never bypass a conflict.
    #[arg(long)]
    pub no_bypass: bool,
    /// CBS: split target conflicts as plain vertex conflicts.
    #[arg(long)]
    pub no_target_reasoning: bool,
    /// CBS: split rectangle conflicts cell by cell instead of with barriers.
    #[arg(long)]
    pub no_rectangle_reasoning: bool,
    /// CBS: split corridor conflicts step by step instead of with range constraints.
    #[arg(long)]
    pub no_corridor_reasoning: bool,
    /// CBS: split head-on cardinal conflicts in the open step by step instead of as a
    /// corridor of length 1 (pseudo-corridor reasoning).
    #[arg(long)]
    pub no_pseudo_corridor_reasoning: bool,
    /// CBS: a target split's "keep off the goal" child bans only the conflict's other robot,
    /// not every robot crossing that goal (shared target reasoning).
    #[arg(long)]
    pub no_shared_target_reasoning: bool,
    /// EECBS: the plan costs at most W times the optimum (W ≥ 1).
    #[arg(long, default_value = "1.2", value_name = "W", value_parser = parse_suboptimality)]
    pub suboptimality: Suboptimality,
    /// CBS high-level heuristic.
    #[arg(long, value_enum, default_value = "wdg")]
    pub heuristic: Heuristic,
    /// Prioritised planning: robot orders to try after the first fails.
    #[arg(long, default_value_t = 200, value_name = "N", value_parser = whole(0u32..=1_000_000))]
    pub restarts: u32,
    /// Seed for every random choice: prioritised planning's later orders, RRT samples.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl PlanningArgs {
    /// The chosen planner's family: a grid or a continuous planner.
    pub fn choice(&self) -> Family {
        self.algo.family()
    }

    /// The grid planner chosen, or why a continuous one cannot be used here.
    pub fn grid_algorithm(&self) -> Result<Algorithm, Vec<String>> {
        match self.choice() {
            Family::Grid(a) => Ok(a),
            Family::Continuous(c) => Err(vec![format!(
                "--algo {}: a continuous planner; `planlab plan` runs it, and \
                 `planlab bench-rrt` measures it",
                c.name()
            )]),
        }
    }

    pub fn options(&self) -> PlannerOptions {
        PlannerOptions {
            cbs: CbsOptions {
                prioritize_conflicts: !self.no_prioritize,
                bypass: !self.no_bypass,
                target_reasoning: !self.no_target_reasoning,
                rectangle_reasoning: !self.no_rectangle_reasoning,
                corridor_reasoning: !self.no_corridor_reasoning,
                pseudo_corridor_reasoning: !self.no_pseudo_corridor_reasoning,
                shared_target_reasoning: !self.no_shared_target_reasoning,
                heuristic: self.heuristic,
                max_nodes: self.max_nodes,
            },
            suboptimality: self.suboptimality,
            prioritised: PrioritisedOptions {
                max_restarts: self.restarts,
                seed: self.seed,
            },
        }
    }

    /// The time limit as a duration (the parser has kept it finite and in range).
    pub fn limit(&self) -> Duration {
        Duration::from_secs_f64(self.time_limit)
    }

    /// Plans `scenario` with the chosen grid planner; the outcome and the wall time it took.
    /// `Err` lists the scenario's problems.
    pub fn run(&self, scenario: &Scenario) -> Result<(Outcome, Duration), Vec<String>> {
        let algorithm = self.grid_algorithm()?;
        let limit = self.limit();
        let clock = Instant::now();
        let mut stepper = planner(scenario, algorithm, self.options())
            .map_err(|ps| ps.iter().map(|p| p.to_string()).collect::<Vec<_>>())?;
        let outcome =
            run_with_time_limit(&mut stepper, limit).unwrap_or_else(|| Outcome::BudgetExhausted {
                message: format!("no solution within the time limit of {} s", self.time_limit),
                lower_bound: 0,
            });
        Ok((outcome, clock.elapsed()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Command {
        #[command(flatten)]
        planning: PlanningArgs,
    }

    fn cbs_options(args: &[&str]) -> CbsOptions {
        let command = Command::try_parse_from(std::iter::once("plan").chain(args.iter().copied()))
            .expect("the arguments parse");
        command.planning.options().cbs
    }

    /// The playground's "All improvements" and in-page benchmark promise the command line's
    /// CBS; a new switch must reach both.
    #[test]
    fn the_command_line_runs_every_improvement_unless_switched_off() {
        assert_eq!(cbs_options(&[]), CbsOptions::all_improvements());
        assert_eq!(
            cbs_options(&[
                "--no-shared-target-reasoning",
                "--no-pseudo-corridor-reasoning"
            ]),
            CbsOptions::default()
        );
    }
}
