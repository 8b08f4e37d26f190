//! Grid A* for each robot on its own (4-connected, unit cost, no time): the state is
//! (cell, fetch points done), and the heuristic is the exact remaining distance through the
//! remaining fetch points, so one search plans start → fetch points → goal. Robots are
//! planned one after another and ignore each other: this is the lab's starting point, and
//! the plan it makes may well have collisions (`planlab check` shows them).

use super::distance::{SearchInstance, NONE};
use super::outcome::{Outcome, Solution, Statistics};
use crate::grid::Cell;
use crate::stepper::{Step, Stepper};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::rc::Rc;

/// One expansion, for the views.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AstarEvent {
    /// The robot being planned, as an index in the scenario's robot list (0-based).
    pub agent: usize,
    /// The cell expanded (moved to the closed set) and the fetch points done there.
    pub cell: Cell,
    /// Fetch points done in the expanded state.
    pub stage: u32,
    /// Cells newly put on (or improved in) the open list, with their stage.
    pub opened: Vec<(Cell, u32)>,
    /// Sizes of the open and closed sets after the expansion.
    pub open_len: usize,
    /// Size of the closed set after the expansion.
    pub closed_len: usize,
}

/// Independent grid A* as a stepper: the robots one after another, one expansion per step, ignoring
/// each other.
pub struct Astar {
    instance: Rc<SearchInstance>,
    agent: usize,
    g: Vec<u32>,
    parent: Vec<u32>,
    closed: Vec<bool>,
    closed_len: usize,
    /// Least f, then least h (deepest first), then state.
    open: BinaryHeap<Reverse<(u32, u32, u32)>>,
    paths: Vec<Vec<u32>>,
    statistics: Statistics,
    outcome: Option<Outcome>,
}

impl Astar {
    /// A run over `instance`, starting with its first robot.
    pub fn new(instance: Rc<SearchInstance>) -> Astar {
        let mut a = Astar {
            instance,
            agent: 0,
            g: Vec::new(),
            parent: Vec::new(),
            closed: Vec::new(),
            closed_len: 0,
            open: BinaryHeap::new(),
            paths: Vec::new(),
            statistics: Statistics::default(),
            outcome: None,
        };
        a.begin_agent();
        a
    }

    fn begin_agent(&mut self) {
        let task = &self.instance.tasks[self.agent];
        let size = self.instance.grid.cell_count() * task.stage_count() as usize;
        self.g = vec![NONE; size];
        self.parent = vec![NONE; size];
        self.closed = vec![false; size];
        self.closed_len = 0;
        self.open.clear();
        let s = self.state(task.start, task.start_stage());
        self.g[s as usize] = 0;
        self.open
            .push(Reverse((task.lower_bound(), task.lower_bound(), s)));
    }

    fn state(&self, cell: u32, stage: u32) -> u32 {
        stage * self.instance.grid.cell_count() as u32 + cell
    }

    fn path_to(&self, mut s: u32) -> Vec<u32> {
        let cells = self.instance.grid.cell_count() as u32;
        let mut path = Vec::new();
        while s != NONE {
            path.push(s % cells);
            s = self.parent[s as usize];
        }
        path.reverse();
        path
    }
}

impl Stepper for Astar {
    type Event = AstarEvent;
    type Outcome = Outcome;

    fn step(&mut self) -> Step<AstarEvent, Outcome> {
        if let Some(o) = &self.outcome {
            return Step::Finished(o.clone());
        }
        let inst = Rc::clone(&self.instance);
        let task = &inst.tasks[self.agent];
        let cells = inst.grid.cell_count() as u32;
        loop {
            // Tasks were checked reachable when the instance was made, so a goal is found.
            let Reverse((_, _, s)) = self.open.pop().expect("a reachable goal is always found");
            if self.closed[s as usize] {
                continue;
            }
            self.closed[s as usize] = true;
            self.closed_len += 1;
            self.statistics.low_level_expanded += 1;
            let (cell, stage) = (s % cells, s / cells);
            if stage == task.final_stage() && cell == task.goal() {
                self.paths.push(self.path_to(s));
                self.agent += 1;
                if self.agent == inst.tasks.len() {
                    let solution = Solution::new(&inst, &self.paths, self.statistics.clone());
                    self.outcome = Some(Outcome::Solved(solution));
                    return self.step();
                }
                self.begin_agent();
                return Step::Working(AstarEvent {
                    agent: self.agent - 1,
                    cell: inst.grid.cell(cell),
                    stage,
                    opened: vec![],
                    open_len: 0,
                    closed_len: 0,
                });
            }
            let mut opened = Vec::new();
            for n in inst.grid.free_neighbours(cell) {
                let ns = task.advance(n, stage);
                let next = self.state(n, ns);
                let g = self.g[s as usize] + 1;
                if self.closed[next as usize] || g >= self.g[next as usize] {
                    continue;
                }
                self.g[next as usize] = g;
                self.parent[next as usize] = s;
                let h = task.remaining(n, ns);
                self.open.push(Reverse((g + h, h, next)));
                opened.push((inst.grid.cell(n), ns));
            }
            return Step::Working(AstarEvent {
                agent: self.agent,
                cell: inst.grid.cell(cell),
                stage,
                opened,
                open_len: self.open.len(),
                closed_len: self.closed_len,
            });
        }
    }
}
