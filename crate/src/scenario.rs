//! What a user plans for: a grid and robots, each with a start, fetch points to touch in
//! order, and a goal where it stays.

use crate::grid::{Cell, Grid};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt;

/// Most agents a scenario may hold.
pub const MAX_AGENTS: usize = 1000;

/// An agent's name as its file wrote it. The lab writes `name: 1`, other files `agent0`;
/// whatever we write back keeps the type, since the robot scripts index schedules by it.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(untagged)]
pub enum AgentName {
    /// A numeric name, as the lab writes it (`name: 1`).
    Int(i64),
    /// A text name, as other files write it (`agent0`).
    Str(String),
}

impl fmt::Display for AgentName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AgentName::Int(n) => write!(f, "{n}"),
            AgentName::Str(s) => f.write_str(s),
        }
    }
}

impl From<i64> for AgentName {
    fn from(n: i64) -> Self {
        AgentName::Int(n)
    }
}

impl From<&str> for AgentName {
    fn from(s: &str) -> Self {
        AgentName::Str(s.to_owned())
    }
}

/// One robot's task: start on `start`, touch each fetch point in order, end on `goal` and stay
/// there.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Agent {
    /// The robot's name as its file wrote it; plans and schedules refer to the robot by it.
    pub name: AgentName,
    /// The cell it starts on at time step 0.
    pub start: Cell,
    /// Visited in this order before the goal.
    pub fetch: Vec<Cell>,
    /// The cell it must end on and stay on.
    pub goal: Cell,
}

impl Agent {
    /// A robot going straight from `start` to `goal`, with no fetch points.
    pub fn new(name: impl Into<AgentName>, start: Cell, goal: Cell) -> Self {
        Agent {
            name: name.into(),
            start,
            fetch: Vec::new(),
            goal,
        }
    }

    /// The same robot with `fetch` as its fetch points, replacing any it had.
    pub fn with_fetch(mut self, fetch: Vec<Cell>) -> Self {
        self.fetch = fetch;
        self
    }

    /// Start, fetch points in order, goal: the cells a plan must pass through.
    pub fn stops(&self) -> impl Iterator<Item = Cell> + '_ {
        std::iter::once(self.start)
            .chain(self.fetch.iter().copied())
            .chain(std::iter::once(self.goal))
    }
}

/// A map and the robots to plan for; [`Scenario::validate`] lists what is wrong with one.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Scenario {
    /// The map: its size and blocked cells.
    pub grid: Grid,
    /// The robots, in the file's order; planners and plans keep this order.
    pub agents: Vec<Agent>,
}

/// One thing wrong with a scenario. `at` is a path into the document
/// (`agents[1].goal`), so the same message can point at a YAML node or a marker on the grid.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Problem {
    /// Where the problem is: a path such as `agents[1].goal`, or `grid` for the map as a whole.
    pub at: String,
    /// What is wrong, as a sentence for the user.
    pub message: String,
}

impl Problem {
    /// A problem at `at` saying `message`.
    pub fn new(at: impl Into<String>, message: impl Into<String>) -> Self {
        Problem {
            at: at.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.at.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.at, self.message)
        }
    }
}

impl Scenario {
    /// A scenario of `agents` on `grid`, unchecked (see [`Scenario::validate`]).
    pub fn new(grid: Grid, agents: Vec<Agent>) -> Self {
        Scenario { grid, agents }
    }

    /// The position of the robot called `name` in `agents`, or `None` if there is none.
    pub fn agent_index(&self, name: &AgentName) -> Option<usize> {
        self.agents.iter().position(|a| &a.name == name)
    }

    /// Every problem that makes the scenario unplannable, one message each, in document
    /// order. Empty means it can be handed to a planner.
    pub fn validate(&self) -> Vec<Problem> {
        let mut problems = Vec::new();
        if self.agents.is_empty() {
            problems.push(Problem::new("agents", "there are no robots"));
        }
        if self.agents.len() > MAX_AGENTS {
            problems.push(Problem::new(
                "agents",
                format!(
                    "{} agents is more than the {MAX_AGENTS} allowed",
                    self.agents.len()
                ),
            ));
        }
        let mut names: HashMap<&AgentName, usize> = HashMap::new();
        let mut starts: HashMap<Cell, usize> = HashMap::new();
        let mut goals: HashMap<Cell, usize> = HashMap::new();
        for (i, agent) in self.agents.iter().enumerate() {
            let at = |field: &str| format!("agents[{i}].{field}");
            if let Some(&first) = names.get(&agent.name) {
                problems.push(Problem::new(
                    at("name"),
                    format!("name {} is already used by agents[{first}]", agent.name),
                ));
            } else {
                names.insert(&agent.name, i);
            }
            self.check_cell(&mut problems, &at("start"), "start", agent.start);
            for (k, &f) in agent.fetch.iter().enumerate() {
                self.check_cell(&mut problems, &at(&format!("fetch[{k}]")), "fetch point", f);
            }
            self.check_cell(&mut problems, &at("goal"), "goal", agent.goal);
            if let Some(&first) = starts.get(&agent.start) {
                problems.push(Problem::new(
                    at("start"),
                    format!(
                        "robot {} starts at {}, where robot {} also starts",
                        agent.name, agent.start, self.agents[first].name
                    ),
                ));
            } else {
                starts.insert(agent.start, i);
            }
            if let Some(&first) = goals.get(&agent.goal) {
                problems.push(Problem::new(
                    at("goal"),
                    format!(
                        "robot {} has goal {}, which is also robot {}'s goal; \
                         robots stay on their goals, so both can never finish",
                        agent.name, agent.goal, self.agents[first].name
                    ),
                ));
            } else {
                goals.insert(agent.goal, i);
            }
        }
        problems
    }

    fn check_cell(&self, problems: &mut Vec<Problem>, at: &str, what: &str, c: Cell) {
        let (w, h) = (self.grid.width(), self.grid.height());
        if !self.grid.in_bounds(c) {
            problems.push(Problem::new(
                at,
                format!("{what} {c} is outside the {w} × {h} grid"),
            ));
        } else if self.grid.is_blocked(c) {
            problems.push(Problem::new(at, format!("{what} {c} is on an obstacle")));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        let mut g = Grid::new(4, 4).unwrap();
        g.set_blocked(Cell::new(1, 1), true);
        g
    }

    #[test]
    fn a_good_scenario_has_no_problems() {
        let s = Scenario::new(
            grid(),
            vec![
                Agent::new(1, Cell::new(0, 0), Cell::new(3, 3)).with_fetch(vec![Cell::new(2, 0)]),
                Agent::new(2, Cell::new(3, 0), Cell::new(0, 3)),
            ],
        );
        assert_eq!(s.validate(), vec![]);
    }

    #[test]
    fn each_problem_is_named_where_it_is() {
        let s = Scenario::new(
            grid(),
            vec![
                Agent::new(1, Cell::new(0, 0), Cell::new(3, 3)).with_fetch(vec![Cell::new(1, 1)]),
                Agent::new(1, Cell::new(0, 0), Cell::new(3, 3)),
                Agent::new("c", Cell::new(4, 0), Cell::new(1, 1)),
            ],
        );
        let text: Vec<String> = s.validate().iter().map(|p| p.to_string()).collect();
        assert_eq!(
            text,
            vec![
                "agents[0].fetch[0]: fetch point (1, 1) is on an obstacle",
                "agents[1].name: name 1 is already used by agents[0]",
                "agents[1].start: robot 1 starts at (0, 0), where robot 1 also starts",
                "agents[1].goal: robot 1 has goal (3, 3), which is also robot 1's goal; \
                 robots stay on their goals, so both can never finish",
                "agents[2].start: start (4, 0) is outside the 4 × 4 grid",
                "agents[2].goal: goal (1, 1) is on an obstacle",
            ]
        );
    }

    #[test]
    fn no_agents_is_a_problem() {
        let s = Scenario::new(grid(), vec![]);
        assert_eq!(s.validate()[0].to_string(), "agents: there are no robots");
    }
}
