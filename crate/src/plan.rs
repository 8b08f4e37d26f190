//! A plan: timed waypoints per agent, the one thing every planner produces and every later
//! stage (checks, rollouts, views, export) consumes.

use crate::grid::Cell;
use crate::scenario::AgentName;
use serde::{Deserialize, Serialize};

/// Where an agent should be at time step `t`. Grid plans hold cell centres (whole numbers);
/// continuous plans (RRT family) any point. Between consecutive waypoints the agent moves
/// in a straight line at constant speed, so a plan means exactly one motion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Waypoint {
    /// The time step the agent should be here (0 is the start; one step is one cell's move on a
    /// grid).
    pub t: u32,
    /// Column coordinate, in grid cells (cell centres are whole numbers).
    pub x: f64,
    /// Row coordinate, in grid cells (cell centres are whole numbers).
    pub y: f64,
}

impl Waypoint {
    /// A waypoint at the centre of cell `c` at time step `t`.
    pub fn at_cell(t: u32, c: Cell) -> Self {
        Waypoint {
            t,
            x: c.x as f64,
            y: c.y as f64,
        }
    }
}

/// Grid plans are written with integer x and y, continuous plans with floats, as the lab's
/// CBS and RRT outputs are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Coords {
    /// Cell centres: whole-number x and y.
    Grid,
    /// Any points: x and y written as floats.
    Continuous,
}

/// One agent's part of a plan: its timed waypoints, ordered by time, start first.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AgentPlan {
    /// The agent's name, as in the scenario.
    pub name: AgentName,
    /// Its waypoints in increasing time; the agent stays at the last one.
    pub waypoints: Vec<Waypoint>,
}

/// A timed path for every agent: what every planner produces and the checks, rollouts, views and
/// export read.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Whether the waypoints are cell centres or any points, which decides how they are written.
    pub coords: Coords,
    /// One entry per agent, in the scenario's order.
    pub agents: Vec<AgentPlan>,
}

impl Plan {
    /// A grid plan from one cell per time step per agent (index = time), agents in the
    /// scenario's order.
    pub fn from_cell_paths<'a>(
        names: impl IntoIterator<Item = &'a AgentName>,
        paths: &[Vec<Cell>],
    ) -> Plan {
        let agents = names
            .into_iter()
            .zip(paths)
            .map(|(name, path)| AgentPlan {
                name: name.clone(),
                waypoints: path
                    .iter()
                    .enumerate()
                    .map(|(t, &c)| Waypoint::at_cell(t as u32, c))
                    .collect(),
            })
            .collect();
        Plan {
            coords: Coords::Grid,
            agents,
        }
    }

    /// What the lab's `cbs_output.yaml` calls `cost`: the number of waypoints over all
    /// agents, start included.
    pub fn lab_cost(&self) -> u64 {
        self.agents.iter().map(|a| a.waypoints.len() as u64).sum()
    }

    /// The time step of the last waypoint of any agent.
    pub fn makespan(&self) -> u32 {
        self.agents
            .iter()
            .filter_map(|a| a.waypoints.last())
            .map(|w| w.t)
            .max()
            .unwrap_or(0)
    }

    /// The part of the plan for the agent called `name`, or `None` if it has none.
    pub fn agent(&self, name: &AgentName) -> Option<&AgentPlan> {
        self.agents.iter().find(|a| &a.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lab_cost_counts_the_start_state() {
        let names = [AgentName::Int(1), AgentName::Int(2)];
        let plan = Plan::from_cell_paths(
            &names,
            &[
                vec![Cell::new(0, 0), Cell::new(1, 0)],
                vec![Cell::new(2, 2)],
            ],
        );
        assert_eq!(plan.lab_cost(), 3);
        assert_eq!(plan.makespan(), 1);
        assert_eq!(
            plan.agents[0].waypoints[1],
            Waypoint {
                t: 1,
                x: 1.0,
                y: 0.0
            }
        );
    }
}
