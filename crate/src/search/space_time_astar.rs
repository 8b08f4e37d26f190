//! Space-time A* for one robot: states are (cell, time, stage), moves are the four
//! neighbours or a wait, each costing one step. The stage counts the fetch points done, and
//! the heuristic is the exact remaining distance through the remaining fetch points, so one
//! search plans start → fetch points → goal optimally under the high level's constraints.
//!
//! A robot may only finish at time t if no later constraint bans its goal, since finished
//! robots stay on their goal (this is what keeps CBS complete). Among shortest paths the
//! search prefers the one with the fewest conflicts with the other robots' paths.
//!
//! Past the last time anything is constrained or recorded, an earlier arrival at a (cell,
//! stage) dominates a later one, so times are capped there for duplicate detection: the
//! state space is finite and a robot that cannot finish is reported, not searched forever.
//!
//! With a suboptimality factor w > 1 it is the focal search EECBS's low level uses (Li, Ruml
//! and Koenig 2021): among the open states whose f is within w of the least f, expand the one
//! with the fewest conflicts, and report the least f as a lower bound on the robot's shortest
//! path, so the path found costs at most w times that bound. A state reached again with a
//! lower f (past the time cap) or as low an f with fewer conflicts is reopened, which keeps
//! the bound sound.
//!
//! The tables are sized (cells × capped times × stages) against [`SEARCH_MEMORY_LIMIT`]
//! before they are allocated, and the node list is bounded by what is left, so a huge map
//! with long paths ends the search with [`OverBudget`] instead of exhausting memory.

use super::budget::{self, OverBudget, SEARCH_MEMORY_LIMIT};
use super::constraints::{ConflictTable, Constraint, ConstraintTable};
use super::distance::{AgentTask, SearchGrid, NONE};
use crate::grid::Cell;
use crate::stepper::{Step, Stepper};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

#[derive(Clone, Copy, Debug)]
struct Node {
    cell: u32,
    t: u32,
    /// t + the exact remaining distance.
    f: u32,
    stage: u32,
    conflicts: u32,
    parent: u32,
}

/// An open-list entry: least f, then fewest conflicts (`Reverse`), then latest time
/// (deepest first), then node id.
type OpenEntry = (Reverse<(u32, u32)>, u32, u32);

/// Bytes per (cell, time, stage) slot: the closed and seen stamps and the seen conflicts;
/// focal searches add the seen f.
const SLOT_BYTES: u64 = 3 * std::mem::size_of::<u32>() as u64;
const FOCAL_SLOT_BYTES: u64 = SLOT_BYTES + std::mem::size_of::<u32>() as u64;

/// A focal-list entry: fewest conflicts, then least f, then latest time, then node id.
type FocalEntry = Reverse<(u32, u32, Reverse<u32>, u32)>;

/// Bytes per generated node at worst: the node and its open-list entry, with room for the
/// vectors' doubling.
const NODE_BYTES: u64 = 2 * (std::mem::size_of::<Node>() + std::mem::size_of::<OpenEntry>()) as u64;

/// A state put on the open list by an expansion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Opened {
    /// The state's cell (row-major search-grid index).
    pub cell: u32,
    /// The time step at which the robot is there.
    pub t: u32,
    /// How many of the robot's stops are done in this state.
    pub stage: u32,
}

/// What one expansion did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Expansion {
    /// Expanded the state `(cell, t, stage)`.
    Expanded {
        /// The state's cell (row-major search-grid index).
        cell: u32,
        /// Its time step.
        t: u32,
        /// How many of the robot's stops are done in it.
        stage: u32,
    },
    /// Found the path (one cell per time step, ending where the robot stays).
    Found(Vec<u32>),
    /// The open list ran dry: no path satisfies the constraints.
    Exhausted,
    /// The search would need more memory than the limit; it stopped without an answer.
    OverBudget(OverBudget),
}

/// The reusable workspace of space-time A*: tables and lists keep their memory between
/// searches, and a generation stamp clears the per-state tables in O(1).
#[derive(Debug, Default)]
pub struct SpaceTimeSearch {
    constraints: ConstraintTable,
    avoid: ConflictTable,
    nodes: Vec<Node>,
    open: BinaryHeap<OpenEntry>,
    closed: Vec<u32>,
    seen: Vec<u32>,
    seen_conflicts: Vec<u32>,
    /// Focal searches: the f of the best node seen per slot.
    seen_f: Vec<u32>,
    /// The suboptimality factor w (1: plain A*).
    w: f64,
    /// Focal searches: every open node by f (for the least f), those not yet within w of it,
    /// and the focal list.
    by_f: BinaryHeap<Reverse<(u32, u32)>>,
    waiting: BinaryHeap<Reverse<(u32, u32)>>,
    focal: BinaryHeap<FocalEntry>,
    /// The least f of an open node: a lower bound on the path's cost.
    f_min: u32,
    generation: u32,
    time_cap: u32,
    /// Most nodes this search may generate within the memory limit.
    node_limit: usize,
    /// Set when this search ran out of memory budget; it then ends with that.
    over_budget: Option<OverBudget>,
    expanded: u64,
}

impl SpaceTimeSearch {
    /// Starts a search for `task` under `constraints`, avoiding `others` where it is free to,
    /// for a path within `w` (≥ 1) of the shortest. Refuses (and the search then ends at once
    /// with the same reason) if its tables would not fit in the memory limit.
    pub fn begin<'a>(
        &mut self,
        grid: &SearchGrid,
        task: &AgentTask,
        constraints: &[Constraint],
        others: impl Iterator<Item = &'a [u32]> + Clone,
        w: f64,
    ) -> Result<(), OverBudget> {
        self.nodes.clear();
        self.open.clear();
        self.by_f.clear();
        self.waiting.clear();
        self.focal.clear();
        self.w = w.max(1.0);
        self.expanded = 0;
        self.over_budget = None;
        let constraint_horizon = constraints.iter().map(|c| c.time() + 1).max();
        let avoid_horizon = others.clone().map(|p| p.len() as u32).max();
        self.time_cap = constraint_horizon
            .unwrap_or(0)
            .max(avoid_horizon.unwrap_or(0));
        let cells = grid.cell_count() as u64;
        let slots = cells * (u64::from(self.time_cap) + 1) * u64::from(task.stage_count());
        let slot_bytes = if self.focal_search() {
            FOCAL_SLOT_BYTES
        } else {
            SLOT_BYTES
        };
        let tables = slots * slot_bytes
            + ConstraintTable::bytes_needed(grid, constraint_horizon.unwrap_or(0))
            + ConflictTable::bytes_needed(grid, avoid_horizon.unwrap_or(0));
        if let Err(e) = budget::check(
            || "the space-time search".into(),
            tables,
            grid,
            Some(self.time_cap),
        ) {
            self.over_budget = Some(e.clone());
            return Err(e);
        }
        self.node_limit = ((SEARCH_MEMORY_LIMIT - tables) / NODE_BYTES) as usize;
        self.constraints
            .rebuild(grid, task.goal(), constraints.iter());
        self.avoid.rebuild(grid, others);
        let slots = slots as usize;
        if self.closed.len() < slots {
            self.closed.resize(slots, 0);
            self.seen.resize(slots, 0);
            self.seen_conflicts.resize(slots, 0);
        }
        if self.focal_search() && self.seen_f.len() < slots {
            self.seen_f.resize(slots, 0);
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.closed.iter_mut().for_each(|g| *g = 0);
            self.seen.iter_mut().for_each(|g| *g = 0);
            self.generation = 1;
        }
        let stage = task.start_stage();
        let h = task.remaining(task.start, stage);
        self.f_min = h;
        if h != NONE && !self.constraints.vertex_banned(task.start, 0) {
            self.push(grid, task.start, 0, stage, 0, NONE, h);
        }
        Ok(())
    }

    fn focal_search(&self) -> bool {
        self.w > 1.0
    }

    /// Is node `id` still the best of its slot, and not expanded?
    fn live(&self, grid: &SearchGrid, id: u32) -> bool {
        let n = self.nodes[id as usize];
        let k = self.key(grid, n.cell, n.t, n.stage);
        self.closed[k] != self.generation
            && self.seen_f[k] == n.f
            && self.seen_conflicts[k] == n.conflicts
    }

    /// Takes the next node to expand off the open list and closes its slot.
    fn pop_next(&mut self, grid: &SearchGrid) -> Option<u32> {
        if !self.focal_search() {
            loop {
                let (Reverse((f, _)), _, id) = self.open.pop()?;
                let node = self.nodes[id as usize];
                let k = self.key(grid, node.cell, node.t, node.stage);
                if self.closed[k] != self.generation {
                    self.closed[k] = self.generation;
                    self.f_min = f;
                    return Some(id);
                }
            }
        }
        // Raise the least f (and with it the focal bound) past expanded or beaten nodes.
        while let Some(&Reverse((_, id))) = self.by_f.peek() {
            if self.live(grid, id) {
                break;
            }
            self.by_f.pop();
        }
        let &Reverse((f_min, _)) = self.by_f.peek()?;
        if f_min > self.f_min {
            self.f_min = f_min;
            let bound = self.w * f64::from(f_min);
            while let Some(&Reverse((f, id))) = self.waiting.peek() {
                if f64::from(f) > bound {
                    break;
                }
                self.waiting.pop();
                if self.live(grid, id) {
                    let n = self.nodes[id as usize];
                    self.focal
                        .push(Reverse((n.conflicts, n.f, Reverse(n.t), id)));
                }
            }
        }
        loop {
            let Reverse((_, _, _, id)) = self.focal.pop()?;
            if self.live(grid, id) {
                let n = self.nodes[id as usize];
                let k = self.key(grid, n.cell, n.t, n.stage);
                self.closed[k] = self.generation;
                return Some(id);
            }
        }
    }

    /// The least f among the open states when the last path was found: no path under these
    /// constraints is shorter.
    pub fn lower_bound(&self) -> u32 {
        self.f_min
    }

    fn key(&self, grid: &SearchGrid, cell: u32, t: u32, stage: u32) -> usize {
        let slots_t = self.time_cap as usize + 1;
        (stage as usize * slots_t + t.min(self.time_cap) as usize) * grid.cell_count()
            + cell as usize
    }

    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        grid: &SearchGrid,
        cell: u32,
        t: u32,
        stage: u32,
        conflicts: u32,
        parent: u32,
        h: u32,
    ) -> bool {
        let k = self.key(grid, cell, t, stage);
        let f = t + h;
        if self.focal_search() {
            // Reopen or replace only what this node beats.
            if self.seen[k] == self.generation
                && (self.seen_f[k], self.seen_conflicts[k]) <= (f, conflicts)
            {
                return false;
            }
        } else if self.closed[k] == self.generation
            || (self.seen[k] == self.generation && self.seen_conflicts[k] <= conflicts)
        {
            return false;
        }
        if self.nodes.len() >= self.node_limit {
            self.over_budget = Some(OverBudget {
                what: format!("the space-time search ({} states)", self.nodes.len()),
                bytes: SEARCH_MEMORY_LIMIT + NODE_BYTES,
                width: grid.width,
                height: grid.height,
                steps: Some(self.time_cap),
            });
            return false;
        }
        self.seen[k] = self.generation;
        self.seen_conflicts[k] = conflicts;
        let id = self.nodes.len() as u32;
        self.nodes.push(Node {
            cell,
            t,
            f,
            stage,
            conflicts,
            parent,
        });
        if self.focal_search() {
            self.seen_f[k] = f;
            if self.closed[k] == self.generation {
                self.closed[k] = 0;
            }
            self.by_f.push(Reverse((f, id)));
            if f64::from(f) <= self.w * f64::from(self.f_min) {
                self.focal.push(Reverse((conflicts, f, Reverse(t), id)));
            } else {
                self.waiting.push(Reverse((f, id)));
            }
        } else {
            self.open.push((Reverse((f, conflicts)), t, id));
        }
        true
    }

    /// Expands one state of the search `begin` started for `task`. `opened` (if given)
    /// receives the states it put on the open list.
    pub fn expand(
        &mut self,
        grid: &SearchGrid,
        task: &AgentTask,
        mut opened: Option<&mut Vec<Opened>>,
    ) -> Expansion {
        if let Some(e) = &self.over_budget {
            return Expansion::OverBudget(e.clone());
        }
        {
            let Some(id) = self.pop_next(grid) else {
                return Expansion::Exhausted;
            };
            let node = self.nodes[id as usize];
            self.expanded += 1;
            if node.stage == task.final_stage()
                && node.cell == task.goal()
                && self.constraints.may_finish_at(node.t)
            {
                return Expansion::Found(self.path_to(id));
            }
            let t = node.t + 1;
            let moves = grid.neighbours[node.cell as usize];
            let candidates = std::iter::once((node.cell, None)).chain(
                moves
                    .iter()
                    .enumerate()
                    .filter(|(_, &n)| n != NONE)
                    .map(|(d, &n)| (n, Some(d))),
            );
            for (to, d) in candidates {
                if self.constraints.vertex_banned(to, t)
                    || d.is_some_and(|d| self.constraints.edge_banned(node.cell, d, t))
                {
                    continue;
                }
                let stage = task.advance(to, node.stage);
                let h = task.remaining(to, stage);
                if h == NONE {
                    continue;
                }
                let mut conflicts = node.conflicts + self.avoid.conflicts(to, d, t);
                if stage == task.final_stage() && to == task.goal() && !self.avoid.is_empty() {
                    conflicts += self.avoid.conflicts_after(to, t);
                }
                if self.push(grid, to, t, stage, conflicts, id, h) {
                    if let Some(list) = opened.as_deref_mut() {
                        list.push(Opened { cell: to, t, stage });
                    }
                }
            }
            Expansion::Expanded {
                cell: node.cell,
                t: node.t,
                stage: node.stage,
            }
        }
    }

    fn path_to(&self, mut id: u32) -> Vec<u32> {
        let mut path = vec![0; self.nodes[id as usize].t as usize + 1];
        while id != NONE {
            let n = self.nodes[id as usize];
            path[n.t as usize] = n.cell;
            id = n.parent;
        }
        path
    }

    /// Runs a whole search: the shortest path (fewest conflicts among those), `None` if
    /// there is none, or why it would not fit in memory.
    pub fn plan<'a>(
        &mut self,
        grid: &SearchGrid,
        task: &AgentTask,
        constraints: &[Constraint],
        others: impl Iterator<Item = &'a [u32]> + Clone,
    ) -> Result<Option<Vec<u32>>, OverBudget> {
        Ok(self
            .plan_bounded(grid, task, constraints, others, 1.0)?
            .map(|(path, _)| path))
    }

    /// Runs a whole focal search: a path costing at most `w` times the returned lower bound
    /// on the shortest one (with few conflicts), `None` if there is none, or why it would not
    /// fit in memory. With `w = 1` this is [`SpaceTimeSearch::plan`] and the bound is the
    /// path's own cost.
    pub fn plan_bounded<'a>(
        &mut self,
        grid: &SearchGrid,
        task: &AgentTask,
        constraints: &[Constraint],
        others: impl Iterator<Item = &'a [u32]> + Clone,
        w: f64,
    ) -> Result<Option<(Vec<u32>, u32)>, OverBudget> {
        self.begin(grid, task, constraints, others, w)?;
        loop {
            match self.expand(grid, task, None) {
                Expansion::Expanded { .. } => {}
                Expansion::Found(path) => return Ok(Some((path, self.f_min))),
                Expansion::Exhausted => return Ok(None),
                Expansion::OverBudget(e) => return Err(e),
            }
        }
    }

    /// States expanded by the current (or last) search.
    pub fn expanded(&self) -> u64 {
        self.expanded
    }
}

/// One expansion of [`SpaceTimeAstar`], for the views.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpaceTimeEvent {
    /// The expanded state's cell.
    pub cell: Cell,
    /// The time step of the expanded state.
    pub t: u32,
    /// Fetch points done when in this state.
    pub stage: u32,
    /// States newly put on the open list, as (cell, time, stage).
    pub opened: Vec<(Cell, u32, u32)>,
}

/// Space-time A* for one robot as a stepper (one expansion per step), for watching it.
pub struct SpaceTimeAstar {
    grid: SearchGrid,
    task: AgentTask,
    search: SpaceTimeSearch,
    outcome: Option<Option<Vec<Cell>>>,
}

impl SpaceTimeAstar {
    /// A search for `task` under `constraints`, with no other robots to avoid.
    pub fn new(grid: SearchGrid, task: &AgentTask, constraints: &[Constraint]) -> Self {
        Self::avoiding(grid, task, constraints, std::iter::empty())
    }

    /// As [`SpaceTimeAstar::new`], preferring among shortest paths those with the fewest
    /// conflicts with `others` (grid cell indices per time step), as CBS's low level does.
    pub fn avoiding<'a>(
        grid: SearchGrid,
        task: &AgentTask,
        constraints: &[Constraint],
        others: impl Iterator<Item = &'a [u32]> + Clone,
    ) -> Self {
        Self::avoiding_within(grid, task, constraints, others, 1.0)
    }

    /// As [`SpaceTimeAstar::avoiding`], as a focal search within `w` of the shortest path
    /// (EECBS's low level).
    pub fn avoiding_within<'a>(
        grid: SearchGrid,
        task: &AgentTask,
        constraints: &[Constraint],
        others: impl Iterator<Item = &'a [u32]> + Clone,
        w: f64,
    ) -> Self {
        let mut search = SpaceTimeSearch::default();
        // Too big a search is kept as its first expansion's answer; see `over_budget`.
        let _ = search.begin(&grid, task, constraints, others, w);
        SpaceTimeAstar {
            grid,
            task: task.clone(),
            search,
            outcome: None,
        }
    }
}

impl SpaceTimeAstar {
    /// Why the search stopped without an answer, if it ran out of memory budget.
    pub fn over_budget(&self) -> Option<&OverBudget> {
        self.search.over_budget.as_ref()
    }
}

impl Stepper for SpaceTimeAstar {
    type Event = SpaceTimeEvent;
    /// The path, or `None` if the constraints leave none or the search would not fit in
    /// memory ([`SpaceTimeAstar::over_budget`] says which).
    type Outcome = Option<Vec<Cell>>;

    fn step(&mut self) -> Step<SpaceTimeEvent, Option<Vec<Cell>>> {
        if let Some(done) = &self.outcome {
            return Step::Finished(done.clone());
        }
        let mut opened = Vec::new();
        match self
            .search
            .expand(&self.grid, &self.task, Some(&mut opened))
        {
            Expansion::Expanded { cell, t, stage } => Step::Working(SpaceTimeEvent {
                cell: self.grid.cell(cell),
                t,
                stage,
                opened: opened
                    .iter()
                    .map(|o| (self.grid.cell(o.cell), o.t, o.stage))
                    .collect(),
            }),
            Expansion::Found(path) => {
                let cells = path.iter().map(|&c| self.grid.cell(c)).collect();
                self.outcome = Some(Some(cells));
                self.step()
            }
            Expansion::Exhausted | Expansion::OverBudget(_) => {
                self.outcome = Some(None);
                self.step()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::scenario::Agent;

    fn corridor() -> (SearchGrid, AgentTask) {
        // 5 × 1 corridor, robot from (0,0) to (4,0).
        let g = Grid::new(5, 1).unwrap();
        let sg = SearchGrid::new(&g);
        let task = AgentTask::new(&sg, &Agent::new(1, Cell::new(0, 0), Cell::new(4, 0))).unwrap();
        (sg, task)
    }

    #[test]
    fn a_vertex_ban_makes_the_robot_wait() {
        let (g, task) = corridor();
        let mut s = SpaceTimeSearch::default();
        let path = s
            .plan(
                &g,
                &task,
                &[Constraint::Vertex { cell: 2, t: 2 }],
                std::iter::empty(),
            )
            .unwrap()
            .unwrap();
        assert_eq!(path.len(), 6);
        assert_ne!(path[2], 2);
        assert_eq!(*path.last().unwrap(), 4);
    }

    #[test]
    fn a_robot_does_not_finish_while_its_goal_is_banned_later() {
        let (g, task) = corridor();
        let mut s = SpaceTimeSearch::default();
        let path = s
            .plan(
                &g,
                &task,
                &[Constraint::Vertex { cell: 4, t: 7 }],
                std::iter::empty(),
            )
            .unwrap()
            .unwrap();
        // It must be off the goal at t = 7 and finish at 8.
        assert_eq!(path.len(), 9);
        assert_ne!(path[7], 4);
    }

    #[test]
    fn a_banned_only_way_is_reported_as_no_path() {
        // A 1 × 1 grid: the robot can only stay, and is banned from its own cell at t = 3.
        let sg = SearchGrid::new(&Grid::new(1, 1).unwrap());
        let task = AgentTask::new(&sg, &Agent::new(1, Cell::new(0, 0), Cell::new(0, 0))).unwrap();
        let mut s = SpaceTimeSearch::default();
        assert_eq!(
            s.plan(
                &sg,
                &task,
                &[Constraint::Vertex { cell: 0, t: 3 }],
                std::iter::empty()
            ),
            Ok(None)
        );
    }

    #[test]
    fn the_stepper_reports_each_expansion_and_the_path() {
        let (g, task) = corridor();
        let mut st = SpaceTimeAstar::new(g, &task, &[]);
        let Step::Working(first) = st.step() else {
            panic!("first step must expand")
        };
        assert_eq!(first.cell, Cell::new(0, 0));
        assert_eq!(first.t, 0);
        assert!(first.opened.contains(&(Cell::new(1, 0), 1, 0)));
        let path = st.run_to_end().unwrap();
        assert_eq!(path, (0..5).map(|x| Cell::new(x, 0)).collect::<Vec<_>>());
    }
}
