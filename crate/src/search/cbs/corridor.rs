//! Corridor reasoning (Li, Gange, Harabor, Stuckey, Ma, Koenig, ICAPS 2020; as CBSH2-RTC's
//! `CorridorReasoning.cpp` builds it, the version that also finds corridors beginning at a
//! robot's start or ending at the other robot's goal).
//!
//! Two robots that meet head-on in a corridor (a chain of cells with two free neighbours
//! each) cannot pass: one must wait until the other is through, or go round. Plain CBS
//! finds that out one time step at a time, each split a vertex or swap one step later. A
//! corridor conflict is split once: robot 1 may not reach its end of the corridor before
//! `min(t1' - 1, t2 + k)`, or robot 2 its end before `min(t2' - 1, t1 + k)`, where `t1` is
//! the earliest robot 1 can reach its end, `t1'` the earliest going round the corridor, and
//! `k` the corridor's length. Every pair of conflict-free paths keeps one of the two.
//!
//! Robots with fetch points are left to the plain split: a fetch point inside a corridor
//! makes a robot turn back in it, which the argument does not cover.

use super::conflict::{Conflict, ConflictKind};
use super::core::CbsCore;
use crate::fast_hash::FastMap;
use crate::search::constraints::Constraint;
use crate::search::distance::{SearchGrid, NONE};
use crate::search::mdd::Mdd;
use std::rc::Rc;

fn degree(grid: &SearchGrid, cell: u32) -> usize {
    grid.free_neighbours(cell).count()
}

/// Where the robot is at `t` (parked on its last cell after its path ends).
fn at(path: &[u32], t: usize) -> u32 {
    path[t.min(path.len() - 1)]
}

/// Walking back from `t` along `path` while inside the corridor: the time the robot entered
/// it (at its start or the other robot's goal at the latest).
fn entering_time(grid: &SearchGrid, path: &[u32], other: &[u32], t: usize) -> usize {
    let mut t = t.min(path.len() - 1);
    let other_goal = other[other.len() - 1];
    while path[t] != path[0] && path[t] != other_goal && degree(grid, path[t]) == 2 {
        t -= 1;
    }
    t
}

/// The corridor's length along `path` from `start` (a time) until it reaches cell `end`
/// (counting steps back as negative), and its first move forwards.
fn corridor_length(path: &[u32], start: usize, end: u32) -> (u32, (u32, u32)) {
    let (mut curr, mut prev) = (path[start], None);
    let (mut length, mut forward, mut edge) = (0i64, true, None);
    let mut t = start;
    while curr != end {
        t += 1;
        let next = path[t];
        if next == curr {
            continue;
        }
        if Some(next) == prev {
            forward = !forward;
        }
        if forward {
            edge.get_or_insert((curr, next));
            length += 1;
        } else {
            length -= 1;
        }
        prev = Some(curr);
        curr = next;
    }
    let edge = edge.expect("a robot that reaches another cell moves forwards once");
    (length.max(0) as u32, edge)
}

/// A robot's bans, kept sparse: the arrival-time searches run on maps of any size, and a
/// robot has few constraints.
struct Bans {
    vertex: FastMap<(u32, u32), ()>,
    edge: FastMap<(u32, u32, u32), ()>,
    /// Cell → the time from which it is banned for good.
    from: FastMap<u32, u32>,
}

impl Bans {
    fn new(width: u32, constraints: &[Constraint]) -> Bans {
        let mut bans = Bans {
            vertex: FastMap::default(),
            edge: FastMap::default(),
            from: FastMap::default(),
        };
        for c in constraints {
            match *c {
                Constraint::Vertex { cell, t } => {
                    bans.vertex.insert((cell, t), ());
                }
                Constraint::Edge { from, to, t } => {
                    bans.edge.insert((from, to, t), ());
                }
                Constraint::From { cell, t } => {
                    let slot = bans.from.entry(cell).or_insert(t);
                    *slot = (*slot).min(t);
                }
                Constraint::Barrier { .. } => {
                    bans.vertex.extend(c.barrier_cells(width).map(|v| (v, ())))
                }
                Constraint::Before { cell, t } => {
                    bans.vertex.extend((0..=t).map(|t| ((cell, t), ())))
                }
                // Only where the robot may finish: no bearing on when it can arrive.
                Constraint::Unfinished { .. } => {}
            }
        }
        bans
    }

    fn allows(&self, from: u32, to: u32, t: u32) -> bool {
        !self.vertex.contains_key(&(to, t))
            && !self.edge.contains_key(&(from, to, t))
            && self.from.get(&to).is_none_or(|&f| t < f)
    }
}

/// The earliest time before `bound` at which a robot at `start` at time 0 can be in
/// `target` under `bans`, never using the move `blocked` (either way); `u32::MAX` if none.
/// States that cannot reach `target` before `bound` even on an empty map (`distance`, the
/// steps from every cell to `target`) are not expanded.
fn travel_time(
    grid: &SearchGrid,
    distance: &[u32],
    bans: &Bans,
    (start, target): (u32, u32),
    blocked: Option<(u32, u32)>,
    bound: u32,
) -> u32 {
    if start == target {
        return 0;
    }
    let mut level = vec![start];
    for t in 1..bound {
        let mut next = Vec::with_capacity(level.len() * 2);
        for &c in &level {
            let moves = std::iter::once(c).chain(grid.free_neighbours(c));
            for n in moves {
                let cut = blocked.is_some_and(|(x, y)| (c, n) == (x, y) || (c, n) == (y, x));
                let late = distance[n as usize] == NONE || t + distance[n as usize] >= bound;
                if cut || late || !bans.allows(c, n, t) {
                    continue;
                }
                if n == target {
                    return t;
                }
                next.push(n);
            }
        }
        next.sort_unstable();
        next.dedup();
        if next.is_empty() {
            break;
        }
        level = next;
    }
    u32::MAX
}

impl CbsCore {
    /// The earliest time before `bound` robot `r` can reach `target` under node `id`'s
    /// constraints, not using `blocked`.
    fn robot_travel_time(
        &self,
        id: u32,
        r: usize,
        target: u32,
        blocked: Option<(u32, u32)>,
        bound: u32,
    ) -> u32 {
        let grid = &self.instance.grid;
        let constraints = self.tree.constraints_of(id, r, &self.base[r]);
        let bans = Bans::new(grid.width, &constraints);
        let start = self.instance.tasks[self.agents[r]].start;
        let distance = self.distances_to(target);
        travel_time(grid, &distance, &bans, (start, target), blocked, bound)
    }

    /// The corridor split behind conflict `c` at node `id`, if it is a corridor conflict:
    /// one range constraint per robot, each on the far end of the corridor for that robot,
    /// each blocking the robot's current path.
    pub(super) fn corridor_split(&self, id: u32, c: &Conflict) -> Option<[(usize, Constraint); 2]> {
        let instance = Rc::clone(&self.instance);
        let grid = &instance.grid;
        let (cell, timestep) = match c.kind {
            ConflictKind::Vertex { cell, t } => (cell, t as usize),
            ConflictKind::Edge { from, t, .. } if degree(grid, from) == 2 => (from, t as usize - 1),
            ConflictKind::Edge { to, t, .. } => (to, t as usize),
            ConflictKind::Target { .. } => return None,
        };
        let single_stage = |r: usize| instance.tasks[self.agents[r]].stage_count() == 1;
        if degree(grid, cell) != 2 || !single_stage(c.a) || !single_stage(c.b) {
            return None;
        }
        let (pa, pb) = (self.tree.path(id, c.a), self.tree.path(id, c.b));
        // Robot 0 is the one that entered the corridor first.
        let mut robots = [(c.a, &pa.cells), (c.b, &pb.cells)];
        let mut entered = [
            entering_time(grid, &pa.cells, &pb.cells, timestep),
            entering_time(grid, &pb.cells, &pa.cells, timestep),
        ];
        if entered[0] > entered[1] {
            robots.swap(0, 1);
            entered.swap(0, 1);
        }
        let ends = [0, 1].map(|i| at(robots[i].1, entered[i]));
        if ends[0] == ends[1] {
            return None;
        }
        // Each robot goes on through the corridor to the other's end.
        let mut arrives = [0u32; 2];
        for i in 0..2 {
            let path = robots[i].1;
            arrives[i] = (entered[i]..path.len()).find(|&t| path[t] == ends[1 - i])? as u32;
        }
        let (k, edge) = corridor_length(robots[0].1, entered[0], ends[1]);
        let (r0, r1) = (robots[0].0, robots[1].0);
        // The paths reach the far ends by `arrives`, so the earliest times are found by then.
        let t3 = self.robot_travel_time(id, r0, ends[1], None, arrives[0] + 1);
        let t4 = self.robot_travel_time(id, r1, ends[0], None, arrives[1] + 1);
        if t3 == u32::MAX || t4 == u32::MAX {
            return None;
        }
        let t3_round = self.robot_travel_time(id, r0, ends[1], Some(edge), t3 + 2 * k + 1);
        let t4_round = self.robot_travel_time(id, r1, ends[0], Some(edge), t3 + k + 1);
        if t3.abs_diff(t4) > k || t3_round <= t3 || t4_round <= t4 {
            return None;
        }
        let t1 = (t3_round - 1).min(t4 + k);
        let t2 = (t4_round - 1).min(t3 + k);
        let split = [
            (
                r0,
                Constraint::Before {
                    cell: ends[1],
                    t: t1,
                },
            ),
            (
                r1,
                Constraint::Before {
                    cell: ends[0],
                    t: t2,
                },
            ),
        ];
        let blocks =
            |path: &[u32], cell: u32, t: u32| (0..=t as usize).any(|s| at(path, s) == cell);
        if !blocks(robots[0].1, ends[1], t1) || !blocks(robots[1].1, ends[0], t2) {
            return None;
        }
        // The conflict's robot a first, as every split lists its children.
        Some(if r0 == c.a {
            split
        } else {
            [split[1], split[0]]
        })
    }
}

impl CbsCore {
    /// The pseudo-corridor split behind cardinal conflict `c` at node `id` (CBSH2-RTC's
    /// `findPseudoCorridorConflict`): the two robots meet head-on in the open, each on the
    /// only cells its shortest paths allow around the conflict, so a plain split moves the
    /// meeting one step and meets it again. Robot 1 goes `from1 → end1` through the meeting
    /// (end1 its cell after it), robot 2 `end1 → end2` (end2 = the conflict's cell for a
    /// vertex conflict, robot 1's cell before a swap). As a corridor of length 1: robot 1
    /// is kept off end1 up to `min(t1' - 1, t2 + 1)`, robot 2 off end2 up to
    /// `min(t2' - 1, t1 + 1)`, t the earliest arrivals, t' the earliest not using the edge
    /// between end1 and end2. Sound for any paths: a robot that is at its end by then got
    /// there over that edge first (t' is later), at most one step apart from the other's
    /// crossing (t ≤ its arrival), so they meet on the edge or at one of its ends.
    pub(super) fn pseudo_corridor_split(
        &self,
        id: u32,
        c: &Conflict,
        mdds: (&Mdd, &Mdd),
    ) -> Option<[(usize, Constraint); 2]> {
        let (pa, pb) = (
            &self.tree.path(id, c.a).cells,
            &self.tree.path(id, c.b).cells,
        );
        let single =
            |mdd: &Mdd, path: &[u32], t: usize| mdd.single_cell(t as u32) == Some(at(path, t));
        let (end_a, end_b, lower_a, lower_b) = match c.kind {
            ConflictKind::Vertex { cell, t } => {
                let t = t as usize;
                if t == 0 || pa.len() <= t + 1 || pb.len() <= t + 1 {
                    return None;
                }
                if pa[t - 1] != pb[t + 1] || pb[t - 1] != pa[t + 1] || pa[t + 1] == cell {
                    return None;
                }
                (pa[t + 1], cell, t as u32 + 1, t as u32)
            }
            ConflictKind::Edge { from, to, t } => (to, from, t, t),
            ConflictKind::Target { .. } => return None,
        };
        let t = match c.kind {
            ConflictKind::Vertex { t, .. } | ConflictKind::Edge { t, .. } => t as usize,
            ConflictKind::Target { .. } => return None,
        };
        let steps = if matches!(c.kind, ConflictKind::Vertex { .. }) {
            t - 1..=t + 1
        } else {
            t - 1..=t
        };
        for s in steps {
            if !single(mdds.0, pa, s) || !single(mdds.1, pb, s) {
                return None;
            }
        }
        let edge = Some((end_a, end_b));
        // The paths are at their ends by `lower`: the earliest arrivals are found by then.
        let t_a = self.robot_travel_time(id, c.a, end_a, None, lower_a + 1);
        if t_a == u32::MAX || t_a + 1 < lower_b {
            return None;
        }
        let t_b = self.robot_travel_time(id, c.b, end_b, None, lower_b + 1);
        if t_b == u32::MAX || t_b + 1 < lower_a {
            return None;
        }
        let round_a = self.robot_travel_time(id, c.a, end_a, edge, t_b + 2);
        let round_b = self.robot_travel_time(id, c.b, end_b, edge, t_a + 2);
        let until_a = round_a.checked_sub(1)?.min(t_b + 1);
        let until_b = round_b.checked_sub(1)?.min(t_a + 1);
        // Each range must take the robot's current path away.
        if until_a < lower_a || until_b < lower_b {
            return None;
        }
        Some([
            (
                c.a,
                Constraint::Before {
                    cell: end_a,
                    t: until_a,
                },
            ),
            (
                c.b,
                Constraint::Before {
                    cell: end_b,
                    t: until_b,
                },
            ),
        ])
    }
}
