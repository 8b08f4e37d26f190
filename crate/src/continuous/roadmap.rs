//! A robot's roadmap for continuous-time CBS: a graph whose vertices are points and whose
//! edges are straight moves the robot's disk can sweep without touching a wall, each taking
//! a whole number of time steps (⌈length / speed⌉). The task's stages (start → fetch points →
//! goal) each get a block of the graph made by the stage's planner:
//!
//! - RRT / RRT*: the stage's tree, thinned to vertices at least [`SPACING`] apart (the tree's
//!   best path is kept whole, so the first plan is the tree's), plus connections between
//!   nearby vertices, so the block is a graph with ways round another robot, not a tree;
//! - grid: every free cell centre, 4- or 8-connected.
//!
//! Consecutive blocks share the stop between them (the fetch point is one vertex), and an
//! edge belongs to one stage only, so the robot follows stage k's block until it reaches the
//! stage's goal. Per stage, the exact number of steps to the stage's goal from every vertex
//! (Dijkstra) is kept as the low level's heuristic, as the reference CCBS does.

use super::geometry::Point;
use super::motion::steps_for;
use super::spatial::BucketGrid;
use super::tree::Tree;
use super::workspace::Workspace;
use crate::grid::Cell;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashSet};

/// Least distance between the tree vertices a block keeps (cells).
pub const SPACING: f64 = 0.3;
/// Vertices closer than this are joined when the straight move between them is free.
pub const CONNECT_RADIUS: f64 = 1.0;
/// Most connections tried from one vertex, nearest first.
const CONNECT_NEAREST: usize = 10;

/// An edge of the roadmap, stored at both its ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// The vertex at the other end.
    pub to: u32,
    /// Whole time steps the move takes.
    pub steps: u32,
    /// The stage whose block it belongs to.
    pub stage: u16,
}

/// One stage's part of the graph in its own numbering: `start` and `goal` index `points`.
#[derive(Clone, Debug, Default)]
pub struct Block {
    /// The block's vertices, in grid units.
    pub points: Vec<Point>,
    /// Undirected edges as pairs of indices into `points`.
    pub edges: Vec<(u32, u32)>,
    /// The index in `points` of the stage's start.
    pub start: u32,
    /// The index in `points` of the stage's goal (its next stop).
    pub goal: u32,
}

/// How the grid's cells are joined in a grid block.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum GridMoves {
    /// Right, up, left and down only.
    Four,
    /// Diagonal moves too, where the disk fits round the corner.
    Eight,
}

/// One robot's roadmap over every stage of its task.
#[derive(Clone, Debug)]
pub struct Roadmap {
    points: Vec<Point>,
    adj: Vec<Vec<Edge>>,
    /// stops[k] is where stage k starts; the last one is the goal.
    stops: Vec<u32>,
    /// to_goal[k][v]: fewest steps from v to stops[k + 1] inside stage k's block.
    to_goal: Vec<Vec<u32>>,
    /// after[k]: fewest steps through every stage after k, from stops[k + 1] on.
    after: Vec<u32>,
}

impl Roadmap {
    /// Joins one block per stage; block k's goal and block k + 1's start are the same point
    /// and become one vertex. `speed` (cells per step) turns lengths into steps.
    pub fn from_blocks(blocks: &[Block], speed: f64) -> Roadmap {
        let mut points: Vec<Point> = Vec::new();
        let mut adj: Vec<Vec<Edge>> = Vec::new();
        let mut stops = Vec::new();
        for (k, block) in blocks.iter().enumerate() {
            let shared = stops.last().copied();
            let mut ids = Vec::with_capacity(block.points.len());
            for (i, &p) in block.points.iter().enumerate() {
                match shared {
                    Some(s) if i as u32 == block.start => ids.push(s),
                    _ => {
                        ids.push(points.len() as u32);
                        points.push(p);
                        adj.push(Vec::new());
                    }
                }
            }
            if shared.is_none() {
                stops.push(ids[block.start as usize]);
            }
            for &(a, b) in &block.edges {
                let (a, b) = (ids[a as usize], ids[b as usize]);
                if a == b {
                    continue;
                }
                let steps = steps_for(points[a as usize].dist(points[b as usize]), speed) as u32;
                let stage = k as u16;
                adj[a as usize].push(Edge {
                    to: b,
                    steps,
                    stage,
                });
                adj[b as usize].push(Edge {
                    to: a,
                    steps,
                    stage,
                });
            }
            stops.push(ids[block.goal as usize]);
        }
        let mut map = Roadmap {
            points,
            adj,
            stops,
            to_goal: Vec::new(),
            after: Vec::new(),
        };
        map.to_goal = (0..blocks.len())
            .map(|k| map.steps_to(map.stops[k + 1], k as u16))
            .collect();
        map.after = vec![0; blocks.len()];
        for k in (0..blocks.len().saturating_sub(1)).rev() {
            let next = map.to_goal[k + 1][map.stops[k + 1] as usize];
            map.after[k] = next.saturating_add(map.after[k + 1]);
        }
        map
    }

    /// Dijkstra over stage `stage`'s edges from `target`: steps from every vertex.
    fn steps_to(&self, target: u32, stage: u16) -> Vec<u32> {
        let mut dist = vec![u32::MAX; self.points.len()];
        let mut open = BinaryHeap::new();
        dist[target as usize] = 0;
        open.push(Reverse((0u32, target)));
        while let Some(Reverse((d, v))) = open.pop() {
            if d > dist[v as usize] {
                continue;
            }
            for e in self.adj[v as usize].iter().filter(|e| e.stage == stage) {
                let nd = d + e.steps;
                if nd < dist[e.to as usize] {
                    dist[e.to as usize] = nd;
                    open.push(Reverse((nd, e.to)));
                }
            }
        }
        dist
    }

    /// Vertex `v`'s position, in grid units.
    pub fn point(&self, v: u32) -> Point {
        self.points[v as usize]
    }

    /// How many vertices the roadmap has, over all its stages.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the roadmap has no vertices (never, once built: it holds at least the stops).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The edges leaving vertex `v`.
    pub fn edges_from(&self, v: u32) -> &[Edge] {
        &self.adj[v as usize]
    }

    /// Start, fetch points, goal, as vertices.
    pub fn stops(&self) -> &[u32] {
        &self.stops
    }

    /// How many stages the robot's task has: its stops less one.
    pub fn stages(&self) -> usize {
        self.stops.len() - 1
    }

    /// Fewest steps from `v` to the end of stage `stage` and on through every later stage
    /// (`u32::MAX` when unreachable): the low level's admissible, consistent heuristic.
    pub fn steps_to_finish(&self, stage: usize, v: u32) -> u32 {
        self.to_goal[stage][v as usize].saturating_add(self.after[stage])
    }

    /// Every edge once, as points with its stage, for the views.
    pub fn segments(&self) -> impl Iterator<Item = (Point, Point, u16)> + '_ {
        self.adj.iter().enumerate().flat_map(move |(a, es)| {
            es.iter()
                .filter(move |e| e.to as usize > a)
                .map(move |e| (self.points[a], self.points[e.to as usize], e.stage))
        })
    }
}

/// A stage block from a tree whose stage goal is node `goal`: the best path kept whole, the
/// other nodes thinned to [`SPACING`], tree edges between kept nodes, and free connections
/// between kept nodes within [`CONNECT_RADIUS`] (nearest first, at most a few per vertex).
pub fn tree_block(tree: &Tree, goal: u32, ws: &Workspace) -> Block {
    let nodes = tree.nodes();
    let mut keep = vec![u32::MAX; nodes.len()];
    let mut points = Vec::new();
    let mut index = BucketGrid::new(ws.bounds(), CONNECT_RADIUS);
    let mut near = Vec::new();
    let mut best_path = vec![goal];
    while let Some(p) = nodes[*best_path.last().unwrap_or(&0) as usize].parent {
        best_path.push(p);
    }
    best_path.reverse();
    let add = |id: u32, keep: &mut [u32], points: &mut Vec<Point>, index: &mut BucketGrid| {
        keep[id as usize] = points.len() as u32;
        points.push(nodes[id as usize].point);
        index.insert(nodes[id as usize].point);
    };
    for &id in &best_path {
        add(id, &mut keep, &mut points, &mut index);
    }
    for (id, n) in nodes.iter().enumerate() {
        if keep[id] != u32::MAX {
            continue;
        }
        index.within(n.point, SPACING, &mut near);
        if near.is_empty() {
            add(id as u32, &mut keep, &mut points, &mut index);
        }
    }
    let mut edges: HashSet<(u32, u32)> = HashSet::new();
    let mut ordered = Vec::new();
    let mut join = |a: u32, b: u32, ordered: &mut Vec<(u32, u32)>| {
        let key = (a.min(b), a.max(b));
        if a != b && edges.insert(key) {
            ordered.push(key);
        }
    };
    for (id, n) in nodes.iter().enumerate() {
        if let Some(p) = n.parent {
            let (a, b) = (keep[id], keep[p as usize]);
            if a != u32::MAX && b != u32::MAX {
                join(a, b, &mut ordered);
            }
        }
    }
    for (a, &p) in points.iter().enumerate() {
        index.within(p, CONNECT_RADIUS, &mut near);
        near.sort_by(|&x, &y| {
            let (dx, dy) = (points[x as usize].dist2(p), points[y as usize].dist2(p));
            dx.total_cmp(&dy).then(x.cmp(&y))
        });
        for &b in near
            .iter()
            .filter(|&&b| b as usize != a)
            .take(CONNECT_NEAREST)
        {
            if ws.segment_free(p, points[b as usize]) {
                join(a as u32, b, &mut ordered);
            }
        }
    }
    Block {
        points,
        edges: ordered,
        start: 0,
        goal: (best_path.len() - 1) as u32,
    }
}

/// A stage block of every free cell centre, joined to its 4 or 8 neighbours where the disk
/// can make the move; `None` if `from` or `to` is off the grid.
pub fn grid_block(ws: &Workspace, from: Cell, to: Cell, moves: GridMoves) -> Option<Block> {
    let g = ws.grid();
    let points: Vec<Point> = (0..g.cell_count())
        .map(|i| Workspace::cell_centre(g.cell_at(i)))
        .collect();
    let mut edges = Vec::new();
    let steps: &[(i32, i32)] = match moves {
        GridMoves::Four => &[(1, 0), (0, 1)],
        GridMoves::Eight => &[(1, 0), (0, 1), (1, 1), (1, -1)],
    };
    for i in 0..g.cell_count() {
        let c = g.cell_at(i);
        if !g.is_free(c) {
            continue;
        }
        for &(dx, dy) in steps {
            let n = Cell::new(c.x + dx, c.y + dy);
            let Some(j) = g.index(n).filter(|_| g.is_free(n)) else {
                continue;
            };
            if ws.segment_free(points[i], points[j]) {
                edges.push((i as u32, j as u32));
            }
        }
    }
    Some(Block {
        points,
        edges,
        start: g.index(from)? as u32,
        goal: g.index(to)? as u32,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;

    #[test]
    fn blocks_share_their_stops_and_the_heuristic_is_exact() {
        let mut g = Grid::new(4, 3).unwrap();
        g.set_blocked(Cell::new(1, 1), true);
        let ws = Workspace::new(&g, 0.2);
        let a = grid_block(&ws, Cell::new(0, 0), Cell::new(2, 2), GridMoves::Four).unwrap();
        let b = grid_block(&ws, Cell::new(2, 2), Cell::new(3, 0), GridMoves::Eight).unwrap();
        let map = Roadmap::from_blocks(&[a, b], 0.5);
        assert_eq!(map.stages(), 2);
        let stops = map.stops();
        assert_eq!(map.point(stops[1]), Point::new(2.0, 2.0));
        // (0,0) → (2,2) is 4 cells round the wall, 2 steps each; (2,2) → (3,0) is one
        // diagonal (⌈1.414 / 0.5⌉ = 3 steps) and one straight cell (2 steps).
        assert_eq!(map.steps_to_finish(1, stops[1]), 5);
        assert_eq!(map.steps_to_finish(0, stops[0]), 8 + 5);
        // The blocked cell's centre is a vertex with no edges.
        let blocked = g.index(Cell::new(1, 1)).unwrap() as u32;
        assert!(map.edges_from(blocked).is_empty());
    }
}
