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
//! What the search remembers per state lives in a `StateTable`: a slot per (cell, capped
//! time, stage) when that is small, else a hash map holding only the states reached, so
//! memory grows with what the search visits, not with cells × horizon; the constraint and
//! conflict tables are sparse on big maps too. The search counts what it stores (nodes,
//! states, tables) as it goes and ends with [`OverBudget`] when that would pass
//! [`SEARCH_MEMORY_LIMIT`], instead of exhausting memory. The hash map is only ever looked
//! up, never iterated, and its hasher has no seed, so no order depends on hashing: same
//! input, same plan.

use super::budget::{self, OverBudget, SEARCH_MEMORY_LIMIT};
use super::constraints::{ConflictTable, Constraint, ConstraintTable};
use super::distance::{AgentTask, SearchGrid, NONE};
use crate::grid::Cell;
use crate::stepper::{Step, Stepper};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};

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

/// A focal-list entry: fewest conflicts, then least f, then latest time, then node id.
type FocalEntry = Reverse<(u32, u32, Reverse<u32>, u32)>;

/// Bytes per generated node at worst: the node and its open-list entry, with room for the
/// vectors' doubling.
const NODE_BYTES: u64 = 2 * (std::mem::size_of::<Node>() + std::mem::size_of::<OpenEntry>()) as u64;
/// Focal searches also keep each node on the by-f list and on the focal or waiting list.
const FOCAL_NODE_BYTES: u64 = NODE_BYTES
    + 2 * (std::mem::size_of::<Reverse<(u32, u32)>>() + std::mem::size_of::<FocalEntry>()) as u64;

/// What the search keeps of one (cell, time, stage) state: the conflicts of the best path
/// to it (the top bit: expanded), and its f (for focal searches).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Slot {
    conflicts_closed: u32,
    f: u32,
}

const CLOSED: u32 = 1 << 31;

impl Slot {
    fn open(conflicts: u32, f: u32) -> Self {
        Slot {
            conflicts_closed: conflicts.min(CLOSED - 1),
            f,
        }
    }

    fn conflicts(self) -> u32 {
        self.conflicts_closed & !CLOSED
    }

    fn closed(self) -> bool {
        self.conflicts_closed & CLOSED != 0
    }

    fn close(&mut self) {
        self.conflicts_closed |= CLOSED;
    }
}

/// Bytes per hashed state at worst: key, slot and control byte at a load of 7/8, with room
/// for the table's doubling.
const STATE_BYTES: u64 = 2 * (std::mem::size_of::<(u64, Slot)>() as u64 + 1) * 8 / 7;

/// A fixed, seedless hash for state keys (a multiply and a fold), so that a run never depends
/// on a random seed; only lookups are made, so order never matters either.
#[derive(Clone, Copy, Debug, Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    fn write_u64(&mut self, k: u64) {
        let h = (self.0 ^ k).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        self.0 = h ^ (h >> 32);
    }
}

/// A dense slot: the search (generation) that last wrote it, and the slot.
type DenseSlot = (u32, Slot);

/// Bytes per dense slot, all allocated up front.
const DENSE_SLOT_BYTES: u64 = std::mem::size_of::<DenseSlot>() as u64;

/// The most a dense state table may take; a search whose dense table would be bigger hashes
/// its states. Dense was about 5 % faster on the 32 × 32 benchmark (a few hundred kB there);
/// hashing keeps memory to what is visited on big maps.
const DENSE_TABLE_LIMIT: u64 = 16 << 20;

/// The per-state memory of a search, keyed by (stage, capped time, cell) as one number:
/// a slot per key when that is small, else only the states reached, hashed. Both answer the
/// same.
#[derive(Debug, Default)]
struct StateTable {
    /// Whether this search hashes its states (else `dense` holds them).
    hashing: bool,
    /// A slot per key, valid where its generation is the current one (clearing is O(1)).
    dense: Vec<DenseSlot>,
    generation: u32,
    hashed: HashMap<u64, Slot, BuildHasherDefault<KeyHasher>>,
    /// Tests: hash whatever the size.
    #[cfg(test)]
    never_dense: bool,
}

impl StateTable {
    /// Empties the table for a search over `keys` keys; says how many bytes it took up front
    /// (a dense table's, 0 if hashing).
    fn reset(&mut self, keys: u64) -> u64 {
        let dense_bytes = keys * DENSE_SLOT_BYTES;
        self.hashing = dense_bytes > DENSE_TABLE_LIMIT;
        #[cfg(test)]
        {
            self.hashing |= self.never_dense;
        }
        if self.hashing {
            self.dense = Vec::new();
            self.hashed.clear();
            return 0;
        }
        self.hashed = HashMap::default();
        if self.dense.len() < keys as usize {
            self.dense.resize(keys as usize, (0, Slot::default()));
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.dense.iter_mut().for_each(|s| s.0 = 0);
            self.generation = 1;
        }
        dense_bytes
    }

    fn get(&self, k: u64) -> Option<Slot> {
        if self.hashing {
            self.hashed.get(&k).copied()
        } else {
            let (g, slot) = self.dense[k as usize];
            (g == self.generation).then_some(slot)
        }
    }

    fn set(&mut self, k: u64, slot: Slot) {
        if self.hashing {
            self.hashed.insert(k, slot);
        } else {
            self.dense[k as usize] = (self.generation, slot);
        }
    }

    /// Marks a stored state expanded.
    fn close(&mut self, k: u64) {
        if self.hashing {
            if let Some(s) = self.hashed.get_mut(&k) {
                s.close();
            }
        } else {
            self.dense[k as usize].1.close();
        }
    }

    /// Bytes per newly stored state (0 when dense: counted up front).
    fn state_bytes(&self) -> u64 {
        if self.hashing {
            STATE_BYTES
        } else {
            0
        }
    }

    /// Bytes of the states stored so far beyond those counted up front.
    fn bytes(&self) -> u64 {
        self.hashed.len() as u64 * self.state_bytes()
    }
}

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
/// searches.
#[derive(Debug, Default)]
pub struct SpaceTimeSearch {
    constraints: ConstraintTable,
    avoid: ConflictTable,
    nodes: Vec<Node>,
    open: BinaryHeap<OpenEntry>,
    states: StateTable,
    /// The suboptimality factor w (1: plain A*).
    w: f64,
    /// Focal searches: every open node by f (for the least f), those not yet within w of it,
    /// and the focal list.
    by_f: BinaryHeap<Reverse<(u32, u32)>>,
    waiting: BinaryHeap<Reverse<(u32, u32)>>,
    focal: BinaryHeap<FocalEntry>,
    /// The least f of an open node: a lower bound on the path's cost.
    f_min: u32,
    time_cap: u32,
    /// Bytes this search holds besides its nodes and hashed states: the constraint and
    /// conflict tables and a dense state table.
    fixed_bytes: u64,
    /// Set when this search ran out of memory budget; it then ends with that.
    over_budget: Option<OverBudget>,
    expanded: u64,
}

impl SpaceTimeSearch {
    /// Starts a search for `task` under `constraints`, avoiding `others` where it is free to,
    /// for a path within `w` (≥ 1) of the shortest. Refuses (and the search then ends at once
    /// with the same reason) if its constraint and conflict tables and a dense state table
    /// already pass the memory limit; past that, [`SpaceTimeSearch::expand`] counts the
    /// nodes and states it stores and ends with [`Expansion::OverBudget`] at the limit.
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
        self.constraints
            .rebuild(grid, task.goal(), constraints.iter());
        self.avoid.rebuild(grid, others);
        let keys = grid.cell_count() as u64
            * (u64::from(self.time_cap) + 1)
            * u64::from(task.stage_count());
        self.fixed_bytes = self.states.reset(keys) + self.constraints.bytes() + self.avoid.bytes();
        if let Err(e) = budget::check(
            || "the space-time search".into(),
            self.fixed_bytes,
            grid,
            Some(self.time_cap),
        ) {
            self.over_budget = Some(e.clone());
            return Err(e);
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
        self.states
            .get(k)
            .is_some_and(|s| !s.closed() && s.f == n.f && s.conflicts() == n.conflicts)
    }

    /// Takes the next node to expand off the open list and closes its slot.
    fn pop_next(&mut self, grid: &SearchGrid) -> Option<u32> {
        if !self.focal_search() {
            loop {
                let (Reverse((f, _)), _, id) = self.open.pop()?;
                let node = self.nodes[id as usize];
                let k = self.key(grid, node.cell, node.t, node.stage);
                if self.states.get(k).is_some_and(|s| !s.closed()) {
                    self.states.close(k);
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
                self.states.close(k);
                return Some(id);
            }
        }
    }

    /// The least f among the open states when the last path was found: no path under these
    /// constraints is shorter.
    pub fn lower_bound(&self) -> u32 {
        self.f_min
    }

    fn key(&self, grid: &SearchGrid, cell: u32, t: u32, stage: u32) -> u64 {
        let slots_t = u64::from(self.time_cap) + 1;
        (u64::from(stage) * slots_t + u64::from(t.min(self.time_cap))) * grid.cell_count() as u64
            + u64::from(cell)
    }

    /// Bytes this search holds at worst: its tables, nodes and hashed states.
    fn bytes(&self) -> u64 {
        self.fixed_bytes + self.nodes.len() as u64 * self.node_bytes() + self.states.bytes()
    }

    /// Bytes per generated node at worst.
    fn node_bytes(&self) -> u64 {
        if self.focal_search() {
            FOCAL_NODE_BYTES
        } else {
            NODE_BYTES
        }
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
        let seen = self.states.get(k);
        if self.focal_search() {
            // Reopen or replace only what this node beats.
            if seen.is_some_and(|s| (s.f, s.conflicts()) <= (f, conflicts)) {
                return false;
            }
        } else if seen.is_some_and(|s| s.closed() || s.conflicts() <= conflicts) {
            return false;
        }
        let state_bytes = if seen.is_none() {
            self.states.state_bytes()
        } else {
            0
        };
        let need = self.bytes() + self.node_bytes() + state_bytes;
        if need > SEARCH_MEMORY_LIMIT {
            self.over_budget = Some(OverBudget {
                what: format!("the space-time search ({} states)", self.nodes.len() + 1),
                bytes: need,
                width: grid.width,
                height: grid.height,
                steps: Some(self.time_cap),
            });
            return false;
        }
        self.states.set(k, Slot::open(conflicts, f));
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
                if self.constraints.move_banned(to, d, t) {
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

    /// Random instances: a 10 × 10 map with walls, a robot with up to two fetch points, a mix
    /// of every kind of constraint, other robots' random walks, plain and focal. The dense
    /// tables and the sparse ones (hashed states, constraint and conflict tables by cell)
    /// must give the same search: the same path (so the same cost), bound and expansions.
    #[test]
    fn dense_and_sparse_tables_give_the_same_search_on_random_instances() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(14);
        let mut checked = 0;
        for _ in 0..300 {
            let mut g = Grid::new(10, 10).unwrap();
            for _ in 0..15 {
                g.set_blocked(
                    Cell::new(rng.random_range(0..10), rng.random_range(0..10)),
                    true,
                );
            }
            let free = |rng: &mut rand_chacha::ChaCha8Rng| loop {
                let c = Cell::new(rng.random_range(0..10), rng.random_range(0..10));
                if !g.is_blocked(c) {
                    return c;
                }
            };
            let (start, goal) = (free(&mut rng), free(&mut rng));
            let fetches = rng.random_range(0..3);
            let fetch: Vec<Cell> = (0..fetches).map(|_| free(&mut rng)).collect();
            let sg = SearchGrid::new(&g);
            let agent = Agent::new(1, start, goal).with_fetch(fetch);
            let Ok(task) = AgentTask::new(&sg, &agent) else {
                continue;
            };
            let cells = sg.cell_count() as u32;
            let mut constraints = Vec::new();
            for _ in 0..rng.random_range(0..12) {
                let cell = rng.random_range(0..cells);
                let t = rng.random_range(0..25);
                let to = sg.neighbours[cell as usize][rng.random_range(0..4)];
                constraints.push(match rng.random_range(0..6) {
                    0 => Constraint::Vertex { cell, t },
                    1 if to != NONE => Constraint::Edge { from: cell, to, t },
                    2 => Constraint::From { cell, t: t + 10 },
                    3 => Constraint::Unfinished {
                        goal: task.goal(),
                        t,
                    },
                    4 if to != NONE => Constraint::Barrier { from: cell, to, t },
                    _ => Constraint::Before { cell, t: t / 4 },
                });
            }
            let others: Vec<Vec<u32>> = (0..rng.random_range(0..5))
                .map(|_| {
                    let mut at = rng.random_range(0..cells);
                    (0..rng.random_range(1..30))
                        .map(|_| {
                            let next = sg.neighbours[at as usize][rng.random_range(0..4)];
                            if next != NONE && rng.random_bool(0.8) {
                                at = next;
                            }
                            at
                        })
                        .collect()
                })
                .collect();
            let w = if rng.random_bool(0.5) { 1.0 } else { 1.5 };
            let run = |sparse: bool| {
                let mut s = SpaceTimeSearch::default();
                s.constraints.bans.force_dense = Some(!sparse);
                s.avoid.steps.force_dense = Some(!sparse);
                s.states.never_dense = sparse;
                let found = s
                    .plan_bounded(
                        &sg,
                        &task,
                        &constraints,
                        others.iter().map(|p| p.as_slice()),
                        w,
                    )
                    .unwrap();
                assert_eq!(s.states.hashing, sparse);
                assert_eq!(s.avoid.steps.dense, !sparse);
                assert_eq!(s.constraints.bans.dense, !sparse);
                (found, s.expanded())
            };
            let (dense, sparse) = (run(false), run(true));
            assert_eq!(dense, sparse, "{constraints:?}");
            checked += usize::from(dense.0.is_some());
        }
        assert!(checked > 100, "only {checked} instances had a path");
    }
}
