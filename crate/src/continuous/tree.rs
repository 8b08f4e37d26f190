//! What RRT and RRT* share: the tree (nodes, parents, costs from the root, children for
//! propagating cost changes), the sampler, and the stage search that grows one tree from a
//! stage's start towards its goal, one sample per step. The two algorithms differ only in
//! how a sample is added (see `rrt::extend` and `rrt_star::extend`).

use super::geometry::Point;
use super::spatial::BucketGrid;
use super::workspace::Workspace;
use super::{rrt, rrt_star};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::sync::Arc;

/// One tree node: a point in the workspace (grid units, cell centres at whole numbers) and how it
/// hangs in the tree.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Node {
    /// Where the node is, in grid units.
    pub point: Point,
    /// The node's parent (an index into the tree's nodes); `None` only for the root.
    pub parent: Option<u32>,
    /// Length of the tree path from the root.
    pub cost: f64,
}

/// A tree rooted at a stage's start, with a spatial index for nearest and near-radius queries; node
/// ids are indices in insertion order, the root is 0.
#[derive(Clone, Debug)]
pub struct Tree {
    nodes: Vec<Node>,
    children: Vec<Vec<u32>>,
    index: BucketGrid,
}

impl Tree {
    /// A tree holding only `root`, indexed with buckets `bucket` grid units wide over the
    /// workspace's bounds.
    pub fn new(root: Point, ws: &Workspace, bucket: f64) -> Self {
        let mut tree = Tree {
            nodes: Vec::new(),
            children: Vec::new(),
            index: BucketGrid::new(ws.bounds(), bucket),
        };
        tree.push(root, None, 0.0);
        tree
    }

    /// Every node, by id (the root first).
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// Node `id`; panics if there is no such node.
    pub fn node(&self, id: u32) -> &Node {
        &self.nodes[id as usize]
    }

    /// How many nodes the tree has (at least 1: the root).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Never true once built (the root is always there); kept for clippy's `len` convention.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The id of the node closest to `q` (Euclidean, grid units).
    pub fn nearest(&self, q: Point) -> u32 {
        // The root is always there.
        self.index.nearest(q).unwrap_or(0)
    }

    /// Puts into `out` the ids of every node within `radius` (grid units) of `q`, in no particular
    /// order.
    pub fn within(&self, q: Point, radius: f64, out: &mut Vec<u32>) {
        self.index.within(q, radius, out)
    }

    /// Adds a node under `parent` and returns its id.
    pub fn push(&mut self, point: Point, parent: Option<u32>, cost: f64) -> u32 {
        let id = self.index.insert(point);
        self.nodes.push(Node {
            point,
            parent,
            cost,
        });
        self.children.push(Vec::new());
        if let Some(p) = parent {
            self.children[p as usize].push(id);
        }
        id
    }

    /// Moves `node` under `new_parent` with cost `new_cost`, and shifts the cost of every
    /// descendant by the same amount (the lab's RRT* forgot this).
    pub fn reparent(&mut self, node: u32, new_parent: u32, new_cost: f64) {
        let n = node as usize;
        if let Some(old) = self.nodes[n].parent {
            self.children[old as usize].retain(|&c| c != node);
        }
        self.children[new_parent as usize].push(node);
        self.nodes[n].parent = Some(new_parent);
        let delta = new_cost - self.nodes[n].cost;
        self.nodes[n].cost = new_cost;
        let mut stack: Vec<u32> = self.children[n].clone();
        while let Some(d) = stack.pop() {
            self.nodes[d as usize].cost += delta;
            stack.extend_from_slice(&self.children[d as usize]);
        }
    }

    /// The tree path from the root to `id`, root first.
    pub fn path_to(&self, id: u32) -> Vec<Point> {
        let mut path = Vec::new();
        let mut at = Some(id);
        while let Some(i) = at {
            let n = &self.nodes[i as usize];
            path.push(n.point);
            at = n.parent;
        }
        path.reverse();
        path
    }

    /// Every edge as (parent point, child point).
    pub fn edges(&self) -> impl Iterator<Item = (Point, Point)> + '_ {
        self.nodes
            .iter()
            .filter_map(|n| n.parent.map(|p| (self.nodes[p as usize].point, n.point)))
    }
}

/// Which tree planner grows a stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum TreeAlgo {
    /// Stops at the first path found.
    Rrt,
    /// Keeps sampling until its budget, rewiring towards shorter paths.
    RrtStar,
}

/// Settings of the tree planners (resolved: γ already computed).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TreeParams {
    /// Longest edge added in one step.
    pub step: f64,
    /// Probability that a sample is the stage's goal.
    pub goal_bias: f64,
    /// RRT*'s near radius is min(γ (ln n / n)^½, step).
    pub gamma: f64,
    /// Samples per stage.
    pub samples: u32,
}

/// Why a sample added nothing to the tree.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Rejection {
    /// The steered point is in or too close to a wall.
    PointBlocked,
    /// No collision-free edge to it from the tree.
    EdgeBlocked,
    /// The tree already has a node there.
    AlreadyInTree,
}

/// What a sample did to the tree: a new node, or why none.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Extension {
    /// A new node joined the tree.
    Added {
        /// The new node's id.
        id: u32,
        /// Where it is (grid units): the sample, or the point `step` towards it.
        point: Point,
        /// The node it hangs under.
        parent: u32,
    },
    /// Nothing was added.
    Rejected {
        /// The point that was tried (grid units).
        point: Point,
        /// Why it was turned down.
        why: Rejection,
    },
}

/// One rewired edge: `node` now hangs under `new_parent` instead of `old_parent`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rewire {
    /// The node that moved (tree node id).
    pub node: u32,
    /// Its parent before the rewire.
    pub old_parent: u32,
    /// Its parent after: a node through which its path from the root is shorter.
    pub new_parent: u32,
}

/// What one sample did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TreeEvent {
    /// The point drawn (the stage's goal with probability `goal_bias`), in grid units.
    pub sample: Point,
    /// The tree node closest to the sample, from which the tree was extended.
    pub nearest: u32,
    /// What came of the extension.
    pub extension: Extension,
    /// Edges RRT* rewired through the new node (always empty for RRT).
    pub rewired: Vec<Rewire>,
    /// The best path's new cost, when this step made it shorter (or found the first one).
    pub improved_best: Option<f64>,
}

/// One stage: a tree from `start` grown towards `goal`.
#[derive(Clone, Debug)]
pub struct StageSearch {
    pub(crate) ws: Arc<Workspace>,
    pub(crate) tree: Tree,
    pub(crate) start: Point,
    pub(crate) goal: Point,
    pub(crate) goal_node: Option<u32>,
    pub(crate) params: TreeParams,
    algo: TreeAlgo,
    rng: ChaCha8Rng,
    samples_done: u32,
    best_cost: f64,
    /// Reused buffer for near-radius queries.
    pub(crate) near: Vec<u32>,
}

impl StageSearch {
    /// A search for `start → goal` with only the root in the tree; `seed` fixes its random stream
    /// (see [`derive_seed`]). A stage that starts on its goal is done at once.
    pub fn new(
        ws: Arc<Workspace>,
        algo: TreeAlgo,
        params: TreeParams,
        start: Point,
        goal: Point,
        seed: u64,
    ) -> Self {
        // Quarter-cell buckets hold a few nodes each at 10 000 samples on the lab's map; on
        // large maps they grow so that there are never more than about 4096 of them.
        let b = ws.bounds();
        let area = (b.max.x - b.min.x) * (b.max.y - b.min.y);
        let tree = Tree::new(start, &ws, (area / 4096.0).sqrt().max(0.25));
        let mut s = StageSearch {
            ws,
            tree,
            start,
            goal,
            goal_node: None,
            params,
            algo,
            rng: ChaCha8Rng::seed_from_u64(seed),
            samples_done: 0,
            best_cost: f64::INFINITY,
            near: Vec::new(),
        };
        if start == goal {
            s.goal_node = Some(0);
            s.best_cost = 0.0;
        }
        s
    }

    /// The tree grown so far.
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// The stage's start, the tree's root (grid units).
    pub fn start(&self) -> Point {
        self.start
    }

    /// The point the stage must reach (grid units).
    pub fn goal(&self) -> Point {
        self.goal
    }

    /// Samples drawn so far; the search stops at the params' `samples`.
    pub fn samples_done(&self) -> u32 {
        self.samples_done
    }

    /// The node at the stage's goal, once reached.
    pub fn goal_node(&self) -> Option<u32> {
        self.goal_node
    }

    /// Length of the best path found so far.
    pub fn best_cost(&self) -> Option<f64> {
        self.goal_node.map(|g| self.tree.node(g).cost)
    }

    /// The best path found so far, start first, goal last.
    pub fn best_path(&self) -> Option<Vec<Point>> {
        self.goal_node.map(|g| self.tree.path_to(g))
    }

    /// Whether the stage has no more work: RRT once it has a path, RRT* (and RRT without a
    /// path) when the sample budget is spent, either at once when it starts on its goal.
    pub fn is_done(&self) -> bool {
        self.samples_done >= self.params.samples
            || (self.algo == TreeAlgo::Rrt && self.goal_node.is_some())
            // A stage that starts on its goal (a fetch point on the start) has nothing to do.
            || self.start == self.goal
    }

    fn sample(&mut self) -> Point {
        if self.rng.random::<f64>() < self.params.goal_bias {
            return self.goal;
        }
        let b = self.ws.bounds();
        let r = self.ws.radius();
        Point::new(
            self.rng.random_range((b.min.x + r)..(b.max.x - r)),
            self.rng.random_range((b.min.y + r)..(b.max.y - r)),
        )
    }

    /// The point at most one step from `from` towards `to`; `to` itself when it is close.
    pub(crate) fn steer(&self, from: Point, to: Point) -> Point {
        let d = from.dist(to);
        if d <= self.params.step {
            to
        } else {
            from + (to - from) * (self.params.step / d)
        }
    }

    /// Records a new node and notes it when it is the goal.
    pub(crate) fn add_node(&mut self, point: Point, parent: u32, cost: f64) -> u32 {
        let id = self.tree.push(point, Some(parent), cost);
        if point == self.goal && self.goal_node.is_none() {
            self.goal_node = Some(id);
        }
        id
    }

    /// Draws one sample and adds it the algorithm's way.
    pub fn step(&mut self) -> TreeEvent {
        let sample = self.sample();
        self.samples_done += 1;
        let (nearest, extension, rewired) = match self.algo {
            TreeAlgo::Rrt => {
                let (n, e) = rrt::extend(self, sample);
                (n, e, Vec::new())
            }
            TreeAlgo::RrtStar => rrt_star::extend(self, sample),
        };
        let improved_best = match self.best_cost() {
            Some(c) if c < self.best_cost => {
                self.best_cost = c;
                Some(c)
            }
            _ => None,
        };
        TreeEvent {
            sample,
            nearest,
            extension,
            rewired,
            improved_best,
        }
    }
}

/// Mixes a base seed with indices into an independent seed (splitmix64), so each stage and
/// each replanning attempt has its own reproducible random stream.
pub fn derive_seed(base: u64, parts: &[u64]) -> u64 {
    let mut z = base;
    for &p in parts {
        z = z.wrapping_add(p.wrapping_add(0x9E37_79B9_7F4A_7C15));
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
    }
    z
}
