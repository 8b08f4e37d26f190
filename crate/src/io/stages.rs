//! The per-stage schedule files the robot scripts load (`cbs_output_fetch_1.yaml`,
//! `cbs_output_fetch_2.yaml`): the robot script drives one file to its end, then the next.
//! As in the student's files, stage k of a robot runs from where stage k-1 ended to the first
//! time it is at its k-th stop (fetch points in order, then the goal), the next stage starts
//! with that same waypoint, and each stage's times restart at 0.

use crate::grid::Cell;
use crate::plan::{AgentPlan, Plan, Waypoint};
use crate::scenario::{Agent, AgentName, Scenario};
use std::fmt;

/// Why a plan could not be cut into stages.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StageError {
    /// The robot whose path could not be cut.
    pub agent: AgentName,
    /// What went wrong, as a sentence for the user.
    pub message: String,
}

impl fmt::Display for StageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "robot {}: {}", self.agent, self.message)
    }
}

impl std::error::Error for StageError {}

/// One plan per stage: as many stages as the most fetch points of any robot, plus one.
/// A robot with fewer fetch points waits where its own last stage left it (a single
/// waypoint) in the stages after that. The last stage holds the rest of each robot's plan.
pub fn split_stages(scenario: &Scenario, plan: &Plan) -> Result<Vec<Plan>, StageError> {
    if let Some(stray) = plan
        .agents
        .iter()
        .find(|p| scenario.agent_index(&p.name).is_none())
    {
        return Err(StageError {
            agent: stray.name.clone(),
            message: "is in the plan but not in the scenario".to_owned(),
        });
    }
    let stage_count = scenario
        .agents
        .iter()
        .map(|a| a.fetch.len() + 1)
        .max()
        .unwrap_or(1);
    let mut stages = vec![
        Plan {
            coords: plan.coords,
            agents: Vec::with_capacity(scenario.agents.len()),
        };
        stage_count
    ];
    for agent in &scenario.agents {
        let agent_plan = plan.agent(&agent.name).ok_or_else(|| StageError {
            agent: agent.name.clone(),
            message: "is in the scenario but has no schedule in the plan".to_owned(),
        })?;
        let pieces = split_agent(agent, &agent_plan.waypoints)?;
        let resting = pieces
            .last()
            .and_then(|p| p.last())
            .map(|w| Waypoint { t: 0, ..*w });
        for (k, stage) in stages.iter_mut().enumerate() {
            let waypoints = match pieces.get(k) {
                Some(piece) => piece.clone(),
                None => resting.into_iter().collect(),
            };
            stage.agents.push(AgentPlan {
                name: agent.name.clone(),
                waypoints,
            });
        }
    }
    Ok(stages)
}

/// The agent's waypoints cut at each fetch point: `fetch.len() + 1` pieces.
fn split_agent(agent: &Agent, waypoints: &[Waypoint]) -> Result<Vec<Vec<Waypoint>>, StageError> {
    if waypoints.is_empty() {
        return Err(StageError {
            agent: agent.name.clone(),
            message: "has no waypoints".to_owned(),
        });
    }
    // A plan for another scenario is refused here, before any stage file is written.
    let ends = [
        (&waypoints[0], agent.start, "starts", "start"),
        (&waypoints[waypoints.len() - 1], agent.goal, "ends", "goal"),
    ];
    for (w, cell, verb, stop) in ends {
        if !in_cell(w, cell) {
            return Err(StageError {
                agent: agent.name.clone(),
                message: format!(
                    "{verb} at ({}, {}) at t = {}, but the scenario puts its {stop} at {cell}",
                    w.x, w.y, w.t
                ),
            });
        }
    }
    let mut pieces = Vec::with_capacity(agent.fetch.len() + 1);
    let mut from = 0;
    for (k, &stop) in agent.fetch.iter().enumerate() {
        let reached = arrival(&waypoints[from..], stop).ok_or_else(|| StageError {
            agent: agent.name.clone(),
            message: format!(
                "never reaches its fetch point {} {stop} (after t = {})",
                k + 1,
                waypoints[from].t
            ),
        })? + from;
        pieces.push(restart_time(&waypoints[from..=reached]));
        from = reached;
    }
    pieces.push(restart_time(&waypoints[from..]));
    Ok(pieces)
}

/// Index of the waypoint where the robot is at `stop`: on the first visit to the stop's cell
/// (the unit square around its centre), the waypoint nearest the centre, earliest on ties.
/// Grid plans hit the centre exactly; continuous plans pass close by.
fn arrival(waypoints: &[Waypoint], stop: Cell) -> Option<usize> {
    let inside = |w: &Waypoint| in_cell(w, stop);
    let first = waypoints.iter().position(inside)?;
    let visit = waypoints[first..].iter().take_while(|w| inside(w)).count();
    let distance = |w: &Waypoint| (w.x - stop.x as f64).hypot(w.y - stop.y as f64);
    let mut best = first;
    for i in first..first + visit {
        if distance(&waypoints[i]) < distance(&waypoints[best]) {
            best = i;
        }
    }
    Some(best)
}

/// The waypoint lies in the cell's unit square.
fn in_cell(w: &Waypoint, c: Cell) -> bool {
    (w.x - c.x as f64).abs() <= 0.5 && (w.y - c.y as f64).abs() <= 0.5
}

fn restart_time(piece: &[Waypoint]) -> Vec<Waypoint> {
    let t0 = piece.first().map_or(0, |w| w.t);
    piece
        .iter()
        .map(|w| Waypoint {
            t: w.t.saturating_sub(t0),
            ..*w
        })
        .collect()
}
