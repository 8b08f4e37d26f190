//! What every planner ends with: a plan with its statistics, or why there is none.

use super::distance::{SearchInstance, TaskError};
use crate::grid::Cell;
use crate::plan::Plan;
use serde::Serialize;

/// Counts that say how hard the search worked and how good the plan is.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct Statistics {
    /// Σ over robots of the time it last arrives at its goal.
    pub sum_of_costs: u64,
    /// The lab's `cost`: Σ of path lengths counting the start state.
    pub lab_cost: u64,
    /// The time the last robot arrives.
    pub makespan: u32,
    /// High-level nodes expanded (CBS nodes; robots planned for prioritised planning).
    pub high_level_expanded: u64,
    /// High-level nodes generated.
    pub high_level_generated: u64,
    /// States expanded by all low-level (single-robot) searches.
    pub low_level_expanded: u64,
    /// For bounded-suboptimal planners (EECBS): the proven lower bound on the optimal sum of
    /// costs, so `sum_of_costs / lower_bound` is at most the suboptimality factor.
    pub lower_bound: Option<u64>,
}

impl Statistics {
    /// `sum_of_costs / lower_bound`, for bounded-suboptimal plans (1 when both are 0).
    pub fn suboptimality_ratio(&self) -> Option<f64> {
        self.lower_bound.map(|lb| match lb {
            0 => 1.0,
            lb => self.sum_of_costs as f64 / lb as f64,
        })
    }
}

/// A plan found, in every form the callers need.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// One cell per time step per robot, in the scenario's order; each ends where the robot
    /// stays.
    pub paths: Vec<Vec<Cell>>,
    /// The same paths as a plan, with each waypoint at its time step.
    pub plan: Plan,
    /// Its costs and how hard the search worked.
    pub statistics: Statistics,
}

impl Solution {
    /// A solution from search paths (cell indices) and the work counters.
    pub fn new(
        instance: &SearchInstance,
        paths: &[Vec<u32>],
        mut statistics: Statistics,
    ) -> Solution {
        let paths: Vec<Vec<Cell>> = paths.iter().map(|p| instance.cells(p)).collect();
        let plan = Plan::from_cell_paths(&instance.names, &paths);
        statistics.sum_of_costs = paths.iter().map(|p| p.len() as u64 - 1).sum();
        statistics.lab_cost = plan.lab_cost();
        statistics.makespan = plan.makespan();
        Solution {
            paths,
            plan,
            statistics,
        }
    }
}

/// How a grid planner's run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// A plan was found.
    Solved(Solution),
    /// No plan exists at all; the message names the robot and what it cannot do.
    Unsolvable(String),
    /// The budget ran out first ("no solution within N nodes"); a plan may exist, and
    /// none costs less than `lower_bound` (sum of costs).
    BudgetExhausted {
        /// Why it stopped, in one line for people.
        message: String,
        /// No plan costs less than this sum of costs (0 when nothing is known).
        lower_bound: u64,
    },
}

impl From<TaskError> for Outcome {
    /// A task the searches cannot take: unsolvable if a robot is cut off, out of budget
    /// (bound unknown, so 0) if the tables would be too big.
    fn from(e: TaskError) -> Outcome {
        match e {
            TaskError::Unreachable(u) => Outcome::Unsolvable(u.to_string()),
            TaskError::OverBudget(b) => Outcome::BudgetExhausted {
                message: b.to_string(),
                lower_bound: 0,
            },
        }
    }
}

impl Outcome {
    /// The outcome in one line, for people.
    pub fn describe(&self) -> String {
        match self {
            Outcome::Solved(s) => format!("solved, sum of costs {}", s.statistics.sum_of_costs),
            Outcome::Unsolvable(m) => format!("unsolvable: {m}"),
            Outcome::BudgetExhausted { message, .. } => message.clone(),
        }
    }

    /// The solution, or `None` if there is none.
    pub fn solution(&self) -> Option<&Solution> {
        match self {
            Outcome::Solved(s) => Some(s),
            _ => None,
        }
    }
}
