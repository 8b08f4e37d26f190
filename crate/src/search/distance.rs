//! Breadth-first distance maps over the free cells of a grid, and the per-robot task model
//! built on them: a robot's stops (fetch points in order, then its goal) with one distance
//! map per stop, so the exact remaining distance from any (cell, stage) is two table reads.

use super::budget::{self, OverBudget};
use crate::grid::{Cell, Grid};
use crate::scenario::{Agent, AgentName, Scenario};
use std::collections::VecDeque;
use std::fmt;

/// Marks "no such cell" in neighbour tables and "unreachable" in distance maps.
pub const NONE: u32 = u32::MAX;

/// The grid as the searches see it: free cells by row-major index, each with its free
/// 4-neighbours (right, up, left, down; [`NONE`] where blocked or outside).
#[derive(Clone, Debug)]
pub struct SearchGrid {
    /// Columns of the grid, in cells.
    pub width: u32,
    /// Rows of the grid, in cells.
    pub height: u32,
    /// Per cell index, its neighbours' indices in the order right, up, left, down ([`NONE`] where
    /// that side is blocked or off the grid; all [`NONE`] for a blocked cell).
    pub neighbours: Vec<[u32; 4]>,
    /// Per cell index, whether the cell is free.
    pub free: Vec<bool>,
}

impl SearchGrid {
    /// The tables of `grid`: every cell gets an index, blocked ones too (they have no neighbours).
    pub fn new(grid: &Grid) -> SearchGrid {
        let n = grid.cell_count();
        let mut neighbours = vec![[NONE; 4]; n];
        let mut free = vec![false; n];
        for (i, slot) in neighbours.iter_mut().enumerate() {
            let c = grid.cell_at(i);
            free[i] = grid.is_free(c);
            if !free[i] {
                continue;
            }
            for (k, nb) in c.neighbours4().into_iter().enumerate() {
                if grid.is_free(nb) {
                    slot[k] = grid.index(nb).expect("free cells are in bounds") as u32;
                }
            }
        }
        SearchGrid {
            width: grid.width(),
            height: grid.height(),
            neighbours,
            free,
        }
    }

    /// Every cell of the grid, free or blocked: `width × height`.
    pub fn cell_count(&self) -> usize {
        self.free.len()
    }

    /// The cell at row-major `index` (no bounds check).
    pub fn cell(&self, index: u32) -> Cell {
        let w = self.width;
        Cell::new((index % w) as i32, (index / w) as i32)
    }

    /// The row-major index of `c`, which must be on the grid.
    pub fn index(&self, c: Cell) -> u32 {
        c.y as u32 * self.width + c.x as u32
    }

    /// Free neighbours of `cell`, in the fixed order right, up, left, down.
    pub fn free_neighbours(&self, cell: u32) -> impl Iterator<Item = u32> + '_ {
        self.neighbours[cell as usize]
            .into_iter()
            .filter(|&n| n != NONE)
    }

    /// Steps from every cell to `target` (breadth first from the target; moves are symmetric).
    pub fn distances_to(&self, target: u32) -> Vec<u32> {
        let mut dist = vec![NONE; self.cell_count()];
        let mut queue = VecDeque::new();
        dist[target as usize] = 0;
        queue.push_back(target);
        while let Some(c) = queue.pop_front() {
            let d = dist[c as usize] + 1;
            for n in self.free_neighbours(c) {
                if dist[n as usize] == NONE {
                    dist[n as usize] = d;
                    queue.push_back(n);
                }
            }
        }
        dist
    }
}

/// One robot's task for the searches: start, then `stops` in order (fetch points, then the
/// goal). Stage `k` means the first `k` stops are done; the robot is finished when it is on
/// the goal in the last stage (`stops.len() - 1`) and stays there.
#[derive(Clone, Debug)]
pub struct AgentTask {
    /// The robot's start cell (row-major index).
    pub start: u32,
    /// Its stops as cell indices: the fetch points in order, then the goal (never empty).
    pub stops: Vec<u32>,
    /// `dist[k][cell]`: steps from `cell` to stop `k`.
    dist: Vec<Vec<u32>>,
    /// `rest[k]`: steps from stop `k` through the later stops to the goal.
    rest: Vec<u32>,
}

/// Why a robot's task cannot be done at all, whatever the other robots do.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unreachable {
    /// The robot's name in the scenario.
    pub agent: AgentName,
    /// "fetch point 1 (9, 6)" or "goal (3, 0)".
    pub stop: String,
    /// Where the robot stands when it heads for that stop: its start, or the stop before.
    pub from: Cell,
}

impl fmt::Display for Unreachable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "robot {} cannot reach its {} from {}: walls cut it off",
            self.agent, self.stop, self.from
        )
    }
}

/// Why the searches cannot take a robot's task: it is cut off, or its tables are too big.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TaskError {
    /// Walls cut the robot off from one of its stops.
    Unreachable(Unreachable),
    /// The robot's distance maps would exceed the memory limit.
    OverBudget(OverBudget),
}

impl fmt::Display for TaskError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TaskError::Unreachable(u) => u.fmt(f),
            TaskError::OverBudget(b) => b.fmt(f),
        }
    }
}

/// Bytes of the distance maps for `stops` stops in all (one map of every cell per stop).
fn distance_map_bytes(grid: &SearchGrid, stops: usize) -> u64 {
    stops as u64 * grid.cell_count() as u64 * std::mem::size_of::<u32>() as u64
}

impl AgentTask {
    /// The task of `agent` on `grid`: its stops and a distance map to each; fails if a stop cannot
    /// be reached or the maps are too big.
    pub fn new(grid: &SearchGrid, agent: &Agent) -> Result<AgentTask, TaskError> {
        budget::check(
            || format!("the distance maps of robot {}", agent.name),
            distance_map_bytes(grid, agent.fetch.len() + 1),
            grid,
            None,
        )
        .map_err(TaskError::OverBudget)?;
        let start = grid.index(agent.start);
        let stops: Vec<u32> = agent
            .fetch
            .iter()
            .chain(std::iter::once(&agent.goal))
            .map(|&c| grid.index(c))
            .collect();
        let dist: Vec<Vec<u32>> = stops.iter().map(|&s| grid.distances_to(s)).collect();
        let mut rest = vec![0; stops.len()];
        let mut from = start;
        for k in 0..stops.len() {
            if dist[k][from as usize] == NONE {
                let stop = if k + 1 == stops.len() {
                    format!("goal {}", agent.goal)
                } else {
                    format!("fetch point {} {}", k + 1, agent.fetch[k])
                };
                return Err(TaskError::Unreachable(Unreachable {
                    agent: agent.name.clone(),
                    stop,
                    from: grid.cell(from),
                }));
            }
            from = stops[k];
        }
        for k in (0..stops.len().saturating_sub(1)).rev() {
            rest[k] = rest[k + 1] + dist[k + 1][stops[k] as usize];
        }
        Ok(AgentTask {
            start,
            stops,
            dist,
            rest,
        })
    }

    /// The last stage, the one whose stop is the goal: `stops.len() - 1`.
    pub fn final_stage(&self) -> u32 {
        self.stops.len() as u32 - 1
    }

    /// The goal's cell index.
    pub fn goal(&self) -> u32 {
        *self.stops.last().expect("a task always has a goal")
    }

    /// The stage after arriving at `cell` in `stage`: stops reached are ticked off at once
    /// (doing a stop as soon as one stands on it never makes a plan longer).
    pub fn advance(&self, cell: u32, mut stage: u32) -> u32 {
        while stage < self.final_stage() && self.stops[stage as usize] == cell {
            stage += 1;
        }
        stage
    }

    /// The stage the robot is in at time 0: past any stops it starts on.
    pub fn start_stage(&self) -> u32 {
        self.advance(self.start, 0)
    }

    /// Exact steps still needed from `cell` in `stage` to finish (ignoring other robots);
    /// [`NONE`] if `cell` is cut off from the next stop.
    pub fn remaining(&self, cell: u32, stage: u32) -> u32 {
        let d = self.dist[stage as usize][cell as usize];
        if d == NONE {
            NONE
        } else {
            d + self.rest[stage as usize]
        }
    }

    /// The shortest possible cost of the whole task alone.
    pub fn lower_bound(&self) -> u32 {
        self.remaining(self.start, self.start_stage())
    }

    /// How many stages the task has: one per fetch point plus one for the goal.
    pub fn stage_count(&self) -> u32 {
        self.stops.len() as u32
    }
}

/// A scenario ready for the searches: the grid tables and every robot's task.
#[derive(Clone, Debug)]
pub struct SearchInstance {
    /// The grid tables every search shares.
    pub grid: SearchGrid,
    /// One task per robot, in the scenario's order.
    pub tasks: Vec<AgentTask>,
    /// The robots' names, in the scenario's order, to turn results back into plans.
    pub names: Vec<AgentName>,
}

impl SearchInstance {
    /// Builds the tables; the first robot that cannot reach one of its stops is reported,
    /// and so are distance maps too big for the memory limit (checked before building any).
    /// The scenario must already be valid ([`Scenario::validate`] empty).
    pub fn new(scenario: &Scenario) -> Result<SearchInstance, TaskError> {
        let grid = SearchGrid::new(&scenario.grid);
        let stops = scenario.agents.iter().map(|a| a.fetch.len() + 1).sum();
        budget::check(
            || format!("the distance maps of {} robots", scenario.agents.len()),
            distance_map_bytes(&grid, stops),
            &grid,
            None,
        )
        .map_err(TaskError::OverBudget)?;
        let tasks = scenario
            .agents
            .iter()
            .map(|a| AgentTask::new(&grid, a))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SearchInstance {
            grid,
            tasks,
            names: scenario.agents.iter().map(|a| a.name.clone()).collect(),
        })
    }

    /// Σ of every robot's cost alone: no plan costs less.
    pub fn lower_bound(&self) -> u64 {
        self.tasks.iter().map(|t| u64::from(t.lower_bound())).sum()
    }

    /// The cells of `path`, a list of cell indices.
    pub fn cells(&self, path: &[u32]) -> Vec<Cell> {
        path.iter().map(|&c| self.grid.cell(c)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(fetch: Vec<Cell>) -> Scenario {
        let mut g = Grid::new(4, 3).unwrap();
        g.set_blocked(Cell::new(1, 0), true);
        g.set_blocked(Cell::new(1, 1), true);
        Scenario::new(
            g,
            vec![Agent::new(1, Cell::new(0, 0), Cell::new(3, 0)).with_fetch(fetch)],
        )
    }

    #[test]
    fn remaining_distance_goes_through_every_fetch_point() {
        let inst = SearchInstance::new(&scenario(vec![Cell::new(0, 1), Cell::new(3, 2)])).unwrap();
        let t = &inst.tasks[0];
        // (0,0) -> (0,1): 1, -> (3,2): 4, -> (3,0): 2.
        assert_eq!(t.lower_bound(), 7);
        assert_eq!(t.start_stage(), 0);
        assert_eq!(t.advance(inst.grid.index(Cell::new(0, 1)), 0), 1);
        assert_eq!(t.remaining(inst.grid.index(Cell::new(0, 1)), 1), 6);
    }

    #[test]
    fn a_walled_off_stop_names_the_robot_and_the_stop() {
        let mut s = scenario(vec![]);
        s.grid.set_blocked(Cell::new(0, 1), true);
        let err = SearchInstance::new(&s).unwrap_err();
        assert_eq!(
            err.to_string(),
            "robot 1 cannot reach its goal (3, 0) from (0, 0): walls cut it off"
        );
    }
}
