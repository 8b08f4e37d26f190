//! Plan checks that share no code with any planner: they read a scenario and a plan's
//! waypoints and say everything that is wrong, so a planner's bug cannot hide itself.

use serde::Serialize;
use std::fmt;

pub mod continuous;
pub mod grid;

pub use continuous::check_continuous_plan;
pub use grid::check_grid_plan;

/// One thing wrong with a plan: where (a robot, a time) and what.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Violation {
    /// Who or what it is about, usually `robot <name>` as the plan names it.
    pub at: String,
    /// What is wrong, as a sentence for the user.
    pub message: String,
}

impl Violation {
    /// A violation at `at` saying `message`.
    pub fn new(at: impl Into<String>, message: impl Into<String>) -> Self {
        Violation {
            at: at.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.at.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.at, self.message)
        }
    }
}
