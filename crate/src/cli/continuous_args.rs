//! The continuous planners' settings as command-line options, shared by `compare`,
//! `bench-rrt` (and `plan` for the RRT family).

use super::numbers::{whole, CELLS, CELLS_PER_STEP, GAMMA, PROBABILITY, RADIUS_CELLS};
use planlab::continuous::ccbs::CcbsOptions;
use planlab::continuous::roadmap::GridMoves;
use planlab::continuous::{Params, MAX_SAMPLES};

#[derive(clap::Args, Clone, Debug)]
pub struct ContinuousArgs {
    /// Robot radius in cells (0 < R < 0.5) [default: 0.2, or for `plan --preset` the
    /// preset's planning radius: footprint + tracking margin].
    #[arg(long, value_name = "R", value_parser = RADIUS_CELLS.parser())]
    pub radius: Option<f64>,
    /// Longest tree edge, in cells (0 < S ≤ 1024).
    #[arg(long, default_value_t = Params::default().step, value_parser = CELLS.parser())]
    pub step: f64,
    /// Probability that a sample is the stage's goal (0 < B ≤ 1).
    #[arg(long, value_name = "B", default_value_t = Params::default().goal_bias,
          value_parser = PROBABILITY.parser())]
    pub goal_bias: f64,
    /// RRT*'s γ in the near radius γ (ln n / n)^½ (capped by the step); default: γ* from the
    /// map's free area.
    #[arg(long, value_parser = GAMMA.parser())]
    pub gamma: Option<f64>,
    /// Samples per stage tree (RRT stops earlier, at its first path), 1..=1000000.
    #[arg(long, value_name = "N", default_value_t = Params::default().samples,
          value_parser = whole(1..=MAX_SAMPLES))]
    pub samples: u32,
    /// Nominal speed in cells per time step (one waypoint per step), 0.01 ≤ V ≤ 1.
    #[arg(long, value_name = "V", default_value_t = Params::default().speed,
          value_parser = CELLS_PER_STEP.parser())]
    pub speed: f64,
    /// Most CBS high-level nodes before giving up (cbs-rrt, cbs-rrt-star, hybrid),
    /// 1..=1000000.
    #[arg(long, value_name = "N", default_value_t = Params::default().cbs_node_limit,
          value_parser = whole(1u32..=1_000_000))]
    pub cbs_nodes: u32,
    /// How hybrid's grid stages join cells for continuous CBS: 4 or 8 neighbours.
    #[arg(long, value_name = "N", default_value = "4", value_parser = ["4", "8"])]
    pub grid_moves: String,
    /// Continuous CBS improvements to switch off, comma-separated: `disjoint` (disjoint
    /// splitting), `prioritise` (cardinal conflicts first), `heuristic` (high-level
    /// heuristic), `bypass` (adopt an equally cheap replan with fewer conflicts instead of
    /// splitting), `keep-clear` (split a conflict that is not cardinal by making one robot
    /// keep clear of the other's move); all are on by default.
    #[arg(long, value_name = "LIST", value_delimiter = ',',
          value_parser = ["disjoint", "prioritise", "heuristic", "bypass", "keep-clear"])]
    pub ccbs_without: Vec<String>,
}

impl ContinuousArgs {
    pub fn params(&self) -> Params {
        Params {
            radius: self.radius.unwrap_or(Params::default().radius),
            step: self.step,
            goal_bias: self.goal_bias,
            gamma: self.gamma,
            samples: self.samples,
            speed: self.speed,
            cbs_node_limit: self.cbs_nodes,
            grid_moves: if self.grid_moves == "8" {
                GridMoves::Eight
            } else {
                GridMoves::Four
            },
            ccbs: CcbsOptions {
                disjoint_splitting: !self.without("disjoint"),
                prioritise: !self.without("prioritise"),
                heuristic: !self.without("heuristic"),
                bypass: !self.without("bypass"),
                keep_clear: !self.without("keep-clear"),
            },
        }
    }

    fn without(&self, improvement: &str) -> bool {
        self.ccbs_without.iter().any(|w| w == improvement)
    }

    /// The settings, or every problem with them, as `--option: message` lines.
    pub fn checked_params(&self) -> Result<Params, Vec<String>> {
        let p = self.params();
        let problems = p.check();
        if problems.is_empty() {
            Ok(p)
        } else {
            Err(problems
                .iter()
                .map(|p| format!("--{}: {}", flag_of(&p.at), p.message))
                .collect())
        }
    }
}

/// The command-line flag of a [`Params`] field, for messages.
fn flag_of(field: &str) -> String {
    match field {
        "cbs_node_limit" => "cbs-nodes".to_owned(),
        other => other.replace('_', "-"),
    }
}
