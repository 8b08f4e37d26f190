//! The low level of continuous CBS: a robot's roadmap for each stage (the stage's RRT / RRT*
//! tree, or the grid for grid-A* stages) and a space-time A* over them that obeys keep-out
//! constraints by waiting on roadmap nodes or by detouring along other roadmap edges (into a
//! side branch of the tree, say, while another robot passes).
//!
//! A move along an edge of length L takes ⌈L / speed⌉ whole steps and is never interrupted,
//! so every position is at a whole time step and the motion between them is a straight line
//! that was collision-checked when the edge was made.

use super::cbs_continuous::Constraint;
use super::geometry::Point;
use super::motion::{push_segment, steps_for};
use super::tree::Tree;
use super::workspace::Workspace;
use crate::grid::Cell;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashSet};
use std::sync::Arc;

/// Where a stage's robot may go.
#[derive(Clone, Debug)]
pub enum Roadmap {
    /// A stage's tree as an undirected graph.
    Tree {
        points: Vec<Point>,
        /// Neighbours with the steps the edge takes.
        adj: Vec<Vec<(u32, u32)>>,
        start: u32,
        goal: u32,
        /// Fewest steps from each node to the goal (the heuristic; exact on a tree).
        to_goal: Vec<u32>,
    },
    /// 4-connected free cells; edges between adjacent free cells.
    Grid {
        ws: Arc<Workspace>,
        start: Cell,
        goal: Cell,
        steps_per_cell: u32,
    },
}

impl Roadmap {
    /// The tree of a stage whose goal is node `goal`.
    pub fn from_tree(tree: &Tree, goal: u32, speed: f64) -> Roadmap {
        let points: Vec<Point> = tree.nodes().iter().map(|n| n.point).collect();
        let mut adj = vec![Vec::new(); points.len()];
        for (i, n) in tree.nodes().iter().enumerate() {
            if let Some(p) = n.parent {
                let steps = steps_for(points[i].dist(points[p as usize]), speed) as u32;
                adj[i].push((p, steps));
                adj[p as usize].push((i as u32, steps));
            }
        }
        // Paths in a tree are unique: one walk from the goal gives every distance.
        let mut to_goal = vec![u32::MAX; points.len()];
        to_goal[goal as usize] = 0;
        let mut stack = vec![goal];
        while let Some(u) = stack.pop() {
            for &(v, s) in &adj[u as usize] {
                if to_goal[v as usize] == u32::MAX {
                    to_goal[v as usize] = to_goal[u as usize] + s;
                    stack.push(v);
                }
            }
        }
        Roadmap::Tree {
            points,
            adj,
            start: 0,
            goal,
            to_goal,
        }
    }

    pub fn grid(ws: Arc<Workspace>, start: Cell, goal: Cell, speed: f64) -> Roadmap {
        Roadmap::Grid {
            ws,
            start,
            goal,
            steps_per_cell: steps_for(1.0, speed) as u32,
        }
    }

    fn start(&self) -> u32 {
        match self {
            Roadmap::Tree { start, .. } => *start,
            Roadmap::Grid { ws, start, .. } => cell_id(ws, *start),
        }
    }

    fn goal(&self) -> u32 {
        match self {
            Roadmap::Tree { goal, .. } => *goal,
            Roadmap::Grid { ws, goal, .. } => cell_id(ws, *goal),
        }
    }

    fn point(&self, n: u32) -> Point {
        match self {
            Roadmap::Tree { points, .. } => points[n as usize],
            Roadmap::Grid { ws, .. } => Workspace::cell_centre(ws.grid().cell_at(n as usize)),
        }
    }

    /// A lower bound on the steps from `n` to the goal.
    fn to_goal(&self, n: u32) -> u32 {
        match self {
            Roadmap::Tree { to_goal, .. } => to_goal[n as usize],
            Roadmap::Grid {
                ws,
                goal,
                steps_per_cell,
                ..
            } => ws.grid().cell_at(n as usize).manhattan(*goal) * steps_per_cell,
        }
    }

    fn neighbours(&self, n: u32, out: &mut Vec<(u32, u32)>) {
        out.clear();
        match self {
            Roadmap::Tree { adj, .. } => out.extend_from_slice(&adj[n as usize]),
            Roadmap::Grid {
                ws, steps_per_cell, ..
            } => {
                let g = ws.grid();
                let c = g.cell_at(n as usize);
                // Adjacent free cell centres are always a free move for a robot under half a
                // cell wide.
                out.extend(
                    g.free_neighbours(c)
                        .map(|m| (cell_id(ws, m), *steps_per_cell)),
                );
            }
        }
    }

    /// Whether the stage's goal can be reached at all.
    pub fn reaches_goal(&self) -> bool {
        self.to_goal(self.start()) != u32::MAX
    }
}

fn cell_id(ws: &Workspace, c: Cell) -> u32 {
    // Stops are checked to be in the grid before any planning.
    ws.grid().index(c).unwrap_or(0) as u32
}

/// A search state: stage k, roadmap node n, time t; `from` indexes the state it came from.
#[derive(Clone, Copy)]
struct State {
    k: usize,
    n: u32,
    t: usize,
    from: usize,
}

/// The earliest-arriving motion through `maps` (one roadmap per stage, in order) that obeys
/// every constraint in `mine`, one position per time step; `None` when there is none within
/// `max_expansions` expanded states.
pub fn plan_in_time(
    maps: &[Arc<Roadmap>],
    mine: &[Constraint],
    max_expansions: usize,
) -> Option<Vec<Point>> {
    let last = maps.len() - 1;
    // Steps still needed after stage k at the least.
    let mut after = vec![0u32; maps.len()];
    for k in (0..last).rev() {
        let next = &maps[k + 1];
        after[k] = after[k + 1].saturating_add(next.to_goal(next.start()));
    }
    let h = |k: usize, n: u32| maps[k].to_goal(n).saturating_add(after[k]);
    let clear =
        |t: usize, a: Point, b: Point| mine.iter().all(|c| !c.active_at(t) || c.clear_of(a, b));
    let move_ok = |t: usize, a: Point, b: Point, steps: u32| {
        let mut prev = a;
        (0..steps as usize).all(|i| {
            let next = a.lerp(b, (i + 1) as f64 / steps as f64);
            let ok = clear(t + i, prev, next);
            prev = next;
            ok
        })
    };
    let goal_point = maps[last].point(maps[last].goal());
    let parked_ok = |t: usize| {
        mine.iter()
            .all(|c| c.until_t.is_some_and(|u| u < t) || c.clear_of(goal_point, goal_point))
    };
    // Reaching a stage's goal is being at the next stage's start (the same point).
    let normalise = |mut k: usize, mut n: u32| {
        while k < last && n == maps[k].goal() {
            k += 1;
            n = maps[k].start();
        }
        (k, n)
    };
    let settle = mine
        .iter()
        .map(|c| c.until_t.unwrap_or(c.from_t))
        .max()
        .unwrap_or(0);
    let (k0, n0) = normalise(0, maps[0].start());
    let h0 = h(k0, n0);
    if h0 == u32::MAX {
        return None;
    }
    // Past every constraint nothing changes with time; a detour longer than this is not
    // worth waiting for.
    let horizon = settle + 3 * h0 as usize + 64;

    let mut states = vec![State {
        k: k0,
        n: n0,
        t: 0,
        from: usize::MAX,
    }];
    let mut seen: HashSet<(usize, u32, usize)> = HashSet::new();
    seen.insert((k0, n0, 0));
    // (f, −t, index): earliest arrival first, deeper states first among equals.
    let mut open = BinaryHeap::new();
    open.push(Reverse((h0 as usize, Reverse(0usize), 0usize)));
    let mut neighbours = Vec::new();
    let mut expansions = 0;
    while let Some(Reverse((_, _, i))) = open.pop() {
        let s = states[i];
        if s.k == last && s.n == maps[last].goal() && parked_ok(s.t) {
            return Some(unwind(maps, &states, i));
        }
        if s.t >= horizon || expansions >= max_expansions {
            continue;
        }
        expansions += 1;
        let map = &maps[s.k];
        let p = map.point(s.n);
        map.neighbours(s.n, &mut neighbours);
        let waits = std::iter::once((s.n, 1u32));
        for (m, steps) in waits.chain(neighbours.iter().copied()) {
            let q = map.point(m);
            if !move_ok(s.t, p, q, steps) {
                continue;
            }
            let (k, n) = normalise(s.k, m);
            let t = s.t + steps as usize;
            let hn = h(k, n);
            if hn == u32::MAX || !seen.insert((k, n, t)) {
                continue;
            }
            states.push(State { k, n, t, from: i });
            open.push(Reverse((t + hn as usize, Reverse(t), states.len() - 1)));
        }
    }
    None
}

/// The motion that leads to state `end`: positions at every step, moves subdivided evenly.
fn unwind(maps: &[Arc<Roadmap>], states: &[State], end: usize) -> Vec<Point> {
    let mut chain = vec![end];
    let mut at = end;
    while states[at].from != usize::MAX {
        at = states[at].from;
        chain.push(at);
    }
    chain.reverse();
    let point = |s: &State| maps[s.k].point(s.n);
    let mut out = vec![point(&states[chain[0]])];
    for w in chain.windows(2) {
        let (a, b) = (&states[w[0]], &states[w[1]]);
        push_segment(&mut out, point(a), point(b), b.t - a.t);
    }
    out
}
