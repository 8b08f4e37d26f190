//! What the high level tells one robot's low-level search: cells it must not be in at given
//! times, moves it must not make, and (as a soft preference) where the other robots are, so
//! that among equally short paths it picks one that gets in their way least.
//!
//! Both tables are flat arrays indexed by (time, cell), rebuilt in place for every search so
//! that the hot loop does a shift and a mask, never a hash.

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

/// Constraints of one robot as bit tables by (time, cell).
#[derive(Debug, Default)]
pub struct ConstraintTable {
    cells: usize,
    /// One more than the latest constrained time; nothing is banned from then on.
    horizon: u32,
    vertex: Vec<u64>,
    /// Index `(t * cells + from) * 4 + direction`.
    edge: Vec<u64>,
    /// The latest time the robot's goal is banned, if ever: it may only finish after that.
    goal_banned_until: Option<u32>,
    /// Per cell, the time from which it is banned for good ([`NONE`] if never).
    banned_from: Vec<u32>,
}

fn set_bit(bits: &mut [u64], i: usize) {
    bits[i / 64] |= 1 << (i % 64);
}

fn get_bit(bits: &[u64], i: usize) -> bool {
    bits[i / 64] >> (i % 64) & 1 == 1
}

impl ConstraintTable {
    /// Bytes the table takes for constraints up to (not including) time `horizon`.
    pub fn bytes_needed(grid: &SearchGrid, horizon: u32) -> u64 {
        let cells = grid.cell_count() as u64;
        (u64::from(horizon) * cells * 5).div_ceil(8) + cells * 4
    }

    /// Rebuilds the table in place for a search of one robot whose goal is cell `goal`, from every
    /// constraint on it (memory is reused across searches).
    pub fn rebuild<'a>(
        &mut self,
        grid: &SearchGrid,
        goal: u32,
        constraints: impl Iterator<Item = &'a Constraint> + Clone,
    ) {
        self.cells = grid.cell_count();
        self.horizon = constraints.clone().map(|c| c.time() + 1).max().unwrap_or(0);
        let slots = self.horizon as usize * self.cells;
        self.vertex.clear();
        self.vertex.resize(slots.div_ceil(64), 0);
        self.edge.clear();
        self.edge.resize((slots * 4).div_ceil(64), 0);
        self.goal_banned_until = None;
        self.banned_from.clear();
        self.banned_from.resize(self.cells, NONE);
        for c in constraints {
            match *c {
                Constraint::Vertex { cell, t } => self.ban_vertex(goal, cell, t),
                Constraint::Edge { from, to, t } => {
                    if let Some(d) = direction(grid, from, to) {
                        set_bit(
                            &mut self.edge,
                            (t as usize * self.cells + from as usize) * 4 + d,
                        );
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
    }

    fn ban_vertex(&mut self, goal: u32, cell: u32, t: u32) {
        set_bit(&mut self.vertex, t as usize * self.cells + cell as usize);
        if cell == goal {
            self.goal_banned_until = Some(self.goal_banned_until.map_or(t, |g| g.max(t)));
        }
    }

    /// One more than the latest constrained time step; from then on only the bans for good (`From`)
    /// apply.
    pub fn horizon(&self) -> u32 {
        self.horizon
    }

    /// Is the robot banned from `cell` at time step `t`?
    pub fn vertex_banned(&self, cell: u32, t: u32) -> bool {
        t >= self.banned_from[cell as usize]
            || (t < self.horizon && get_bit(&self.vertex, t as usize * self.cells + cell as usize))
    }

    /// Is the move out of `from` in direction `d`, arriving at `t`, banned?
    pub fn edge_banned(&self, from: u32, d: usize, t: u32) -> bool {
        t < self.horizon
            && get_bit(
                &self.edge,
                (t as usize * self.cells + from as usize) * 4 + d,
            )
    }

    /// May the robot arrive at its goal at `t` and stay there for good?
    pub fn may_finish_at(&self, t: u32) -> bool {
        self.goal_banned_until
            .is_none_or(|g| g != u32::MAX && t > g)
    }
}

/// Where the other robots are, by (time, cell), for tie-breaking only.
#[derive(Debug, Default)]
pub struct ConflictTable {
    cells: usize,
    /// Paths are recorded up to (not including) this time; later, robots are parked.
    horizon: u32,
    /// How many other robots are in a cell at a time (before they are parked).
    occupied: Vec<u8>,
    /// Bit `d` at (t, cell): some robot moved out of `cell` in direction `d`, arriving at `t`.
    moves: Vec<u8>,
    /// The time another robot parks on a cell for good (its goal), or [`NONE`].
    parked_from: Vec<u32>,
}

impl ConflictTable {
    /// Bytes the table takes for paths up to `horizon` steps long.
    pub fn bytes_needed(grid: &SearchGrid, horizon: u32) -> u64 {
        let cells = grid.cell_count() as u64;
        u64::from(horizon) * cells * 2 + cells * 4
    }

    /// Records `paths` (cell per time step; the last cell is where the robot stays).
    pub fn rebuild<'a>(
        &mut self,
        grid: &SearchGrid,
        paths: impl Iterator<Item = &'a [u32]> + Clone,
    ) {
        self.cells = grid.cell_count();
        self.horizon = paths.clone().map(|p| p.len() as u32).max().unwrap_or(0);
        let slots = self.horizon as usize * self.cells;
        self.occupied.clear();
        self.occupied.resize(slots, 0);
        self.moves.clear();
        self.moves.resize(slots, 0);
        self.parked_from.clear();
        self.parked_from.resize(self.cells, NONE);
        for path in paths {
            let last = path.len() - 1;
            for (t, &c) in path.iter().enumerate().take(last) {
                let slot = &mut self.occupied[t * self.cells + c as usize];
                *slot = slot.saturating_add(1);
            }
            for t in 1..path.len() {
                if let Some(d) = direction(grid, path[t - 1], path[t]) {
                    self.moves[t * self.cells + path[t - 1] as usize] |= 1 << d;
                }
            }
            self.parked_from[path[last] as usize] = last as u32;
        }
    }

    /// Latest time with any recorded movement; from then on only parked robots remain.
    pub fn horizon(&self) -> u32 {
        self.horizon
    }

    /// Whether no paths are recorded (no other robot moves).
    pub fn is_empty(&self) -> bool {
        self.horizon == 0
    }

    /// Conflicts made by arriving at `to` at time `t` (by a move in direction `d`, or by
    /// waiting if `d` is `None`).
    pub fn conflicts(&self, to: u32, d: Option<usize>, t: u32) -> u32 {
        let mut n = u32::from(self.parked_from[to as usize] <= t);
        if t < self.horizon {
            let i = t as usize * self.cells;
            n += u32::from(self.occupied[i + to as usize]);
            if let Some(d) = d {
                // Someone moving to -> from at the same time swaps with us.
                n += u32::from(self.moves[i + to as usize] >> opposite(d) & 1);
            }
        }
        n
    }

    /// Conflicts from staying on `goal` for good from `t` on: robots passing later.
    pub fn conflicts_after(&self, goal: u32, t: u32) -> u32 {
        (t + 1..self.horizon)
            .map(|s| u32::from(self.occupied[s as usize * self.cells + goal as usize]))
            .sum()
    }
}
