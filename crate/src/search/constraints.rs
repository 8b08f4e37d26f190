//! What the high level tells one robot's low-level search: cells it must not be in at given
//! times, moves it must not make, and (as a soft preference) where the other robots are, so
//! that among equally short paths it picks one that gets in their way least.
//!
//! Both tables are `CellTimes`, rebuilt in place for every search and looked up once per
//! move at (arrival cell, arrival time): flat arrays by (time, cell) when cells × horizon is
//! small (the hot loop then does a shift and a mask), sparse by cell above that, so that
//! their memory grows with the constraints and the other robots' path steps, not with
//! cells × time. Never a hash.

use super::distance::{SearchGrid, NONE};

/// A ban on one robot, from conflict resolution. Times are arrival times: an edge ban at `t`
/// forbids moving `from` → `to` between `t - 1` and `t`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Constraint {
    /// The robot may not be on `cell` at time step `t`.
    Vertex {
        /// The banned cell (row-major search-grid index).
        cell: u32,
        /// The banned time step (0 is the start).
        t: u32,
    },
    /// The robot may not move `from` → `to` arriving at time step `t`.
    Edge {
        /// The cell the banned move leaves (row-major search-grid index).
        from: u32,
        /// The cell the banned move enters (row-major search-grid index).
        to: u32,
        /// The time step at which the banned move would arrive.
        t: u32,
    },
    /// Banned from `cell` at `t` and every time after (another robot parks there).
    From {
        /// The banned cell (row-major search-grid index).
        cell: u32,
        /// The first banned time step.
        t: u32,
    },
    /// May not finish (stay on its goal `goal` for good) at or before `t`: target
    /// reasoning's branch for the robot another one meets on its goal after it arrived.
    Unfinished {
        /// The robot's goal cell (row-major search-grid index).
        goal: u32,
        /// It may not finish at this time step or any earlier one, only after it.
        t: u32,
    },
    /// Rectangle reasoning's barrier (Li et al. 2019): a straight line of cells from `from`
    /// to `to`, banned at the times a robot moving along it would be there, `to` at `t`, the
    /// cell before it at `t - 1`, and so on back to `from` (cells whose time would be below
    /// 0 are not banned). CBSH2-RTC's `BARRIER` constraint.
    Barrier {
        /// The barrier's first cell (row-major search-grid index).
        from: u32,
        /// The barrier's last cell, banned at `t`.
        to: u32,
        /// The time step at which `to` is banned; each cell before it is banned one step earlier.
        t: u32,
    },
    /// Banned from `cell` at every time from 0 to `t`: corridor reasoning's range
    /// constraint (CBSH2-RTC's `RANGE` over `[0, t]`), on the far end of a corridor.
    Before {
        /// The banned cell (row-major search-grid index).
        cell: u32,
        /// The last banned time step.
        t: u32,
    },
}

impl Constraint {
    /// The constraint's time step `t` (for an edge or a barrier, the arrival time at its end).
    pub fn time(&self) -> u32 {
        match *self {
            Constraint::Vertex { t, .. }
            | Constraint::Edge { t, .. }
            | Constraint::From { t, .. }
            | Constraint::Unfinished { t, .. }
            | Constraint::Barrier { t, .. }
            | Constraint::Before { t, .. } => t,
        }
    }

    /// The (cell, time) pairs a barrier bans, from `to` at `t` back towards `from` (none for
    /// other constraints). `width` is the grid's, for stepping along rows and columns.
    pub fn barrier_cells(&self, width: u32) -> impl Iterator<Item = (u32, u32)> {
        let (from, to, t) = match *self {
            Constraint::Barrier { from, to, t } => (from, to, t),
            _ => (0, 0, 0),
        };
        let barrier = matches!(self, Constraint::Barrier { .. });
        let (fx, fy) = ((from % width) as i64, (from / width) as i64);
        let (tx, ty) = ((to % width) as i64, (to / width) as i64);
        let (dx, dy) = ((fx - tx).signum(), (fy - ty).signum());
        let length = (fx - tx).abs().max((fy - ty).abs()).min(i64::from(t));
        (0..=length).filter(move |_| barrier).map(move |i| {
            let (x, y) = (tx + i * dx, ty + i * dy);
            ((y * i64::from(width) + x) as u32, t - i as u32)
        })
    }
}

/// The direction index (into [`SearchGrid::neighbours`]) of the move `from` → `to`.
pub fn direction(grid: &SearchGrid, from: u32, to: u32) -> Option<usize> {
    grid.neighbours[from as usize].iter().position(|&n| n == to)
}

/// The opposite of direction `d` (right ↔ left, up ↔ down).
pub fn opposite(d: usize) -> usize {
    (d + 2) % 4
}

/// Values by (cell, time) below a horizon, for one search, stored as `V` (u8 or u16). Small
/// tables (cells × horizon up to [`DENSE_CELL_TIMES`]) are a flat array by (time, cell), the
/// fastest lookup and rebuild; bigger ones are sparse: per cell, its entries sorted by time (compressed rows, built by a counting
/// sort), so memory grows with the entries, not with cells × time. Both answer the same.
#[derive(Debug, Default)]
pub(crate) struct CellTimes<V> {
    cells: usize,
    pub(crate) dense: bool,
    /// Dense: the value per `t * cells + cell`, zero everywhere but at `touched` (so a
    /// search clears what the last one wrote, not the whole table).
    flat: Vec<V>,
    /// Dense: the slots of `flat` written since the last `begin`.
    touched: Vec<u32>,
    /// Sparse: `starts[cell]..starts[cell + 1]` index `entries`.
    starts: Vec<u32>,
    /// Sparse: (time, value), by cell then time, one per (cell, time).
    entries: Vec<(u32, u32)>,
    /// Sparse, while recording: (cell, time, value), before sorting.
    pending: Vec<(u32, u32, u32)>,
    /// How the values recorded at one (cell, time) combine.
    combine: Combine,
    /// Tests: dense (`Some(true)`) or sparse whatever the size and fill.
    #[cfg(test)]
    pub(crate) force_dense: Option<bool>,
}

/// The most (cell, time) slots a [`CellTimes`] table holds densely (1 or 2 bytes each). A
/// sparse table for a robot's few constraints was tried too and was slower on the 32 × 32
/// benchmark: clearing a small flat array is cheaper than the per-cell rebuild.
const DENSE_CELL_TIMES: u64 = 4 << 20;

/// A value type of a [`CellTimes`] table.
pub(crate) trait CellValue: Copy + Default {
    /// The value as a `u32`, the width values are combined in.
    fn widen(self) -> u32;
    /// `v`, which fits.
    fn narrow(v: u32) -> Self;
}

impl CellValue for u8 {
    fn widen(self) -> u32 {
        u32::from(self)
    }

    fn narrow(v: u32) -> Self {
        debug_assert!(v <= u32::from(u8::MAX));
        v as u8
    }
}

impl CellValue for u16 {
    fn widen(self) -> u32 {
        u32::from(self)
    }

    fn narrow(v: u32) -> Self {
        debug_assert!(v <= u32::from(u16::MAX));
        v as u16
    }
}

/// How values recorded at one (cell, time) combine (commutative and associative, so the
/// order they come in does not matter).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum Combine {
    /// Bit flags.
    #[default]
    Or,
    /// [`ConflictTable`] entries: occupant counts (bits 8 up) add, saturating at 255, as the
    /// table's bytes always did; move bits or.
    Occupants,
}

impl Combine {
    fn apply(self, a: u32, b: u32) -> u32 {
        match self {
            Combine::Or => a | b,
            Combine::Occupants => ((a >> 8) + (b >> 8)).min(255) << 8 | (a | b) & 0xff,
        }
    }
}

impl<V: CellValue> CellTimes<V> {
    /// Empties the table for `cells` cells and times below `horizon`; values recorded at one
    /// (cell, time) combine by `combine`.
    fn begin(&mut self, cells: usize, horizon: u32, combine: Combine) {
        self.cells = cells;
        self.combine = combine;
        self.dense = cells as u64 * u64::from(horizon) <= DENSE_CELL_TIMES;
        #[cfg(test)]
        if let Some(dense) = self.force_dense {
            self.dense = dense;
        }
        self.pending.clear();
        if self.dense {
            // Slot t * cells + cell does not depend on the horizon: clearing what was written
            // leaves a zero table of any horizon up to its length.
            for &i in &self.touched {
                self.flat[i as usize] = V::default();
            }
            self.touched.clear();
            let len = cells * horizon as usize;
            if self.flat.len() < len {
                self.flat.resize(len, V::default());
            }
            self.starts = Vec::new();
            self.entries = Vec::new();
            self.pending = Vec::new();
        } else {
            self.flat = Vec::new();
            self.touched = Vec::new();
        }
    }

    /// Records `value` (which fits `V`) at (cell, t), t below the horizon.
    fn record(&mut self, cell: u32, t: u32, value: u32) {
        if self.dense {
            let i = t as usize * self.cells + cell as usize;
            let slot = &mut self.flat[i];
            if slot.widen() == 0 {
                self.touched.push(i as u32);
            }
            *slot = V::narrow(self.combine.apply(slot.widen(), value));
        } else {
            self.pending.push((cell, t, value));
        }
    }

    /// Makes what was recorded ready for lookups.
    fn finish(&mut self) {
        if self.dense {
            return;
        }
        let (cells, combine) = (self.cells, self.combine);
        self.starts.clear();
        self.starts.resize(cells + 1, 0);
        for &(cell, _, _) in &self.pending {
            self.starts[cell as usize + 1] += 1;
        }
        for c in 0..cells {
            self.starts[c + 1] += self.starts[c];
        }
        self.entries.clear();
        self.entries.resize(self.pending.len(), (0, 0));
        // Scatter, using starts[cell] as the cell's fill position, then shift back.
        for &(cell, t, value) in &self.pending {
            let at = &mut self.starts[cell as usize];
            self.entries[*at as usize] = (t, value);
            *at += 1;
        }
        for c in (1..=cells).rev() {
            self.starts[c] = self.starts[c - 1];
        }
        self.starts[0] = 0;
        // Sort each cell's run by time and combine equal times, compacting in place.
        let mut out = 0;
        for c in 0..cells {
            let (from, to) = (self.starts[c] as usize, self.starts[c + 1] as usize);
            self.starts[c] = out as u32;
            self.entries[from..to].sort_unstable_by_key(|&(t, _)| t);
            for i in from..to {
                let (t, v) = self.entries[i];
                if out > self.starts[c] as usize && self.entries[out - 1].0 == t {
                    let prev = &mut self.entries[out - 1].1;
                    *prev = combine.apply(*prev, v);
                } else {
                    self.entries[out] = (t, v);
                    out += 1;
                }
            }
        }
        self.starts[cells] = out as u32;
        self.entries.truncate(out);
        self.pending.clear();
    }

    /// The value at (cell, t), t below the horizon; 0 if none. (Inlined: the dense lookup is
    /// the hot loop's; the sparse one is a call.)
    #[inline]
    fn get(&self, cell: u32, t: u32) -> u32 {
        if self.dense {
            return self.flat[t as usize * self.cells + cell as usize].widen();
        }
        self.get_sparse(cell, t)
    }

    #[inline(never)]
    fn get_sparse(&self, cell: u32, t: u32) -> u32 {
        let c = cell as usize;
        let run = &self.entries[self.starts[c] as usize..self.starts[c + 1] as usize];
        if run.is_empty() {
            return 0;
        }
        run.binary_search_by_key(&t, |&(s, _)| s)
            .map_or(0, |i| run[i].1)
    }

    /// Calls `f` on the values at `cell` at times from `after` + 1 to `below` - 1.
    fn each_between(&self, cell: u32, after: u32, below: u32, mut f: impl FnMut(u32)) {
        if self.dense {
            for t in after.saturating_add(1)..below {
                f(self.get(cell, t));
            }
        } else {
            let c = cell as usize;
            let run = &self.entries[self.starts[c] as usize..self.starts[c + 1] as usize];
            run.iter()
                .filter(|&&(t, _)| t > after && t < below)
                .for_each(|&(_, v)| f(v));
        }
    }

    /// Bytes held (by capacity).
    fn bytes(&self) -> u64 {
        (self.flat.capacity() * std::mem::size_of::<V>()
            + self.touched.capacity() * 4
            + self.starts.capacity() * 4
            + self.entries.capacity() * 8
            + self.pending.capacity() * 12) as u64
    }
}

/// The vertex-ban bit of a [`ConstraintTable`] entry; bit `d` (0–3) bans arriving at the
/// cell by a move in direction `d`.
const VERTEX_BAN: u32 = 1 << 4;

/// Constraints of one robot, sparse by (cell, time).
#[derive(Debug, Default)]
pub struct ConstraintTable {
    /// One more than the latest constrained time; nothing is banned from then on.
    horizon: u32,
    /// Per cell and time: [`VERTEX_BAN`] if the robot may not be there, bit `d` if it may
    /// not arrive there by a move in direction `d`.
    pub(crate) bans: CellTimes<u8>,
    /// The latest time the robot's goal is banned, if ever: it may only finish after that.
    goal_banned_until: Option<u32>,
    /// Per cell, the time from which it is banned for good ([`NONE`] if never).
    banned_from: Vec<u32>,
}

impl ConstraintTable {
    /// Rebuilds the table in place for a search of one robot whose goal is cell `goal`, from every
    /// constraint on it (memory is reused across searches).
    pub fn rebuild<'a>(
        &mut self,
        grid: &SearchGrid,
        goal: u32,
        constraints: impl Iterator<Item = &'a Constraint> + Clone,
    ) {
        let cells = grid.cell_count();
        self.horizon = constraints.clone().map(|c| c.time() + 1).max().unwrap_or(0);
        self.bans.begin(cells, self.horizon, Combine::Or);
        self.goal_banned_until = None;
        self.banned_from.clear();
        self.banned_from.resize(cells, NONE);
        for c in constraints {
            match *c {
                Constraint::Vertex { cell, t } => self.ban_vertex(goal, cell, t),
                Constraint::Edge { from, to, t } => {
                    if let Some(d) = direction(grid, from, to) {
                        self.bans.record(to, t, 1 << d);
                    }
                }
                Constraint::Unfinished { t, .. } => {
                    self.goal_banned_until = Some(self.goal_banned_until.map_or(t, |g| g.max(t)));
                }
                Constraint::From { cell, t } => {
                    let slot = &mut self.banned_from[cell as usize];
                    *slot = (*slot).min(t);
                    if cell == goal {
                        self.goal_banned_until = Some(u32::MAX);
                    }
                }
                Constraint::Barrier { .. } => {
                    for (cell, t) in c.barrier_cells(grid.width) {
                        self.ban_vertex(goal, cell, t);
                    }
                }
                Constraint::Before { cell, t } => {
                    for t in 0..=t {
                        self.ban_vertex(goal, cell, t);
                    }
                }
            }
        }
        self.bans.finish();
    }

    fn ban_vertex(&mut self, goal: u32, cell: u32, t: u32) {
        self.bans.record(cell, t, VERTEX_BAN);
        if cell == goal {
            self.goal_banned_until = Some(self.goal_banned_until.map_or(t, |g| g.max(t)));
        }
    }

    /// One more than the latest constrained time step; from then on only the bans for good (`From`)
    /// apply.
    pub fn horizon(&self) -> u32 {
        self.horizon
    }

    /// Bytes the table holds.
    pub fn bytes(&self) -> u64 {
        self.bans.bytes() + (self.banned_from.capacity() * 4) as u64
    }

    /// Is the robot banned from `cell` at time step `t`?
    pub fn vertex_banned(&self, cell: u32, t: u32) -> bool {
        t >= self.banned_from[cell as usize]
            || (t < self.horizon && self.bans.get(cell, t) & VERTEX_BAN != 0)
    }

    /// Is arriving at `to` at `t` banned, by a move in direction `d` (or by waiting if `d` is
    /// `None`)? One lookup for the vertex and the edge bans.
    #[inline]
    pub fn move_banned(&self, to: u32, d: Option<usize>, t: u32) -> bool {
        if t >= self.banned_from[to as usize] {
            return true;
        }
        if t >= self.horizon {
            return false;
        }
        let bans = self.bans.get(to, t);
        bans & VERTEX_BAN != 0 || d.is_some_and(|d| bans >> d & 1 == 1)
    }

    /// May the robot arrive at its goal at `t` and stay there for good?
    pub fn may_finish_at(&self, t: u32) -> bool {
        self.goal_banned_until
            .is_none_or(|g| g != u32::MAX && t > g)
    }
}

/// A [`ConflictTable`] entry: how many other robots are in the cell (bits 8 up, at most 255)
/// and bit `d` if one of them leaves it in direction `d`, arriving at that time.
const OCCUPANT: u32 = 1 << 8;

/// Where the other robots are, sparse by (cell, time), for tie-breaking only.
#[derive(Debug, Default)]
pub struct ConflictTable {
    /// Paths are recorded up to (not including) this time; later, robots are parked.
    horizon: u32,
    /// Per cell and time: occupants (before they are parked) and moves out, see
    /// [`OCCUPANT`].
    pub(crate) steps: CellTimes<u16>,
    /// The time another robot parks on a cell for good (its goal), or [`NONE`].
    parked_from: Vec<u32>,
}

impl ConflictTable {
    /// Records `paths` (cell per time step; the last cell is where the robot stays).
    pub fn rebuild<'a>(
        &mut self,
        grid: &SearchGrid,
        paths: impl Iterator<Item = &'a [u32]> + Clone,
    ) {
        let cells = grid.cell_count();
        self.horizon = paths.clone().map(|p| p.len() as u32).max().unwrap_or(0);
        self.steps.begin(cells, self.horizon, Combine::Occupants);
        self.parked_from.clear();
        self.parked_from.resize(cells, NONE);
        for path in paths {
            let last = path.len() - 1;
            for (t, &c) in path.iter().enumerate().take(last) {
                self.steps.record(c, t as u32, OCCUPANT);
            }
            for t in 1..path.len() {
                if let Some(d) = direction(grid, path[t - 1], path[t]) {
                    self.steps.record(path[t - 1], t as u32, 1 << d);
                }
            }
            self.parked_from[path[last] as usize] = last as u32;
        }
        self.steps.finish();
    }

    /// Latest time with any recorded movement; from then on only parked robots remain.
    pub fn horizon(&self) -> u32 {
        self.horizon
    }

    /// Whether no paths are recorded (no other robot moves).
    pub fn is_empty(&self) -> bool {
        self.horizon == 0
    }

    /// Bytes the table holds.
    pub fn bytes(&self) -> u64 {
        self.steps.bytes() + (self.parked_from.capacity() * 4) as u64
    }

    /// Conflicts made by arriving at `to` at time `t` (by a move in direction `d`, or by
    /// waiting if `d` is `None`).
    #[inline]
    pub fn conflicts(&self, to: u32, d: Option<usize>, t: u32) -> u32 {
        let mut n = u32::from(self.parked_from[to as usize] <= t);
        if t < self.horizon {
            let here = self.steps.get(to, t);
            n += here >> 8;
            if let Some(d) = d {
                // Someone moving to -> from at the same time swaps with us.
                n += here >> opposite(d) & 1;
            }
        }
        n
    }

    /// Conflicts from staying on `goal` for good from `t` on: robots passing later.
    pub fn conflicts_after(&self, goal: u32, t: u32) -> u32 {
        let mut n = 0;
        self.steps
            .each_between(goal, t, self.horizon, |v| n += v >> 8);
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_and_sparse_cell_times_agree() {
        let records = [
            (2, 5, 1 << 8),
            (0, 3, 4),
            (2, 1, 2),
            (2, 5, 1 << 8 | 8),
            (0, 3, 1 << 8 | 1),
            (1, 7, 3),
        ];
        let mut dense = CellTimes::<u16>::default();
        dense.begin(3, 8, Combine::Occupants);
        assert!(dense.dense);
        let mut sparse = CellTimes::<u16> {
            force_dense: Some(false),
            ..Default::default()
        };
        sparse.begin(3, 8, Combine::Occupants);
        assert!(!sparse.dense);
        for &(cell, t, v) in &records {
            dense.record(cell, t, v);
            sparse.record(cell, t, v);
        }
        dense.finish();
        sparse.finish();
        assert_eq!(sparse.entries.len(), 4);
        for cell in 0..3 {
            for t in 0..8 {
                assert_eq!(dense.get(cell, t), sparse.get(cell, t), "({cell}, {t})");
            }
            for after in 0..8 {
                let (mut a, mut b) = (vec![], vec![]);
                dense.each_between(cell, after, 8, |v| a.push(v));
                sparse.each_between(cell, after, 8, |v| b.push(v));
                a.retain(|&v| v != 0);
                assert_eq!(a, b);
            }
        }
        assert_eq!(sparse.get(2, 5), 2 << 8 | 8);
        assert_eq!(sparse.get(0, 3), 1 << 8 | 5);
        assert_eq!(sparse.get(1, 0), 0);
    }
}
