//! Conflict-based search (Sharon et al. 2015), optimal in sum of costs, over vertex and edge
//! (swap) conflicts, with finished robots parked on their goals. The improvements, each
//! switchable: conflict prioritisation by MDDs (cardinal, then semi-cardinal), bypassing
//! (Boyarski et al. 2015) and the CG / WDG admissible heuristics (see [`super::heuristic`]).
//!
//! One step expands one constraint-tree node. The whole tree is kept, so a view can show any
//! node's paths and how it came about.

use super::budget::{self, OverBudget};
use super::constraints::Constraint;
use super::distance::SearchInstance;
use super::heuristic::{min_weighted_cover, Heuristic};
use super::mdd::{Mdd, MddBuilder};
use super::outcome::{Outcome, Solution, Statistics};
use super::space_time_astar::{SpaceTimeAstar, SpaceTimeSearch};
use crate::grid::Cell;
use crate::stepper::{Step, Stepper};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::rc::Rc;

/// The CBS node limit both the command line (`--max-nodes`) and the playground start with:
/// enough for every benchmark instance the reference solver solved.
pub const DEFAULT_MAX_NODES: u64 = 1_000_000;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct CbsOptions {
    /// Choose cardinal conflicts first, then semi-cardinal (needs MDDs).
    pub prioritize_conflicts: bool,
    /// Adopt a child's path instead of splitting when it costs the same and conflicts less.
    pub bypass: bool,
    pub heuristic: Heuristic,
    /// Stop after expanding this many nodes.
    pub max_nodes: u64,
}

impl Default for CbsOptions {
    fn default() -> Self {
        CbsOptions {
            prioritize_conflicts: true,
            bypass: true,
            heuristic: Heuristic::Wdg,
            max_nodes: DEFAULT_MAX_NODES,
        }
    }
}

/// Nodes a two-robot search for one WDG edge weight may expand before settling for its
/// lower bound.
const PAIR_SEARCH_NODES: u64 = 16;

/// The WDG weight of a pair that has no joint plan: larger than any real extra cost, small
/// enough that sums over a thousand robots cannot overflow.
const INFEASIBLE_PAIR: u64 = 1 << 20;

/// A conflict between robots `a < b` (indices into the scenario). For an edge conflict,
/// `from → to` is robot a's move; robot b moves `to → from`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ConflictKind {
    Vertex { cell: u32, t: u32 },
    Edge { from: u32, to: u32, t: u32 },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Conflict {
    pub a: usize,
    pub b: usize,
    pub kind: ConflictKind,
}

impl Conflict {
    pub fn time(&self) -> u32 {
        match self.kind {
            ConflictKind::Vertex { t, .. } | ConflictKind::Edge { t, .. } => t,
        }
    }

    fn order_key(&self) -> (u32, usize, usize, ConflictKind) {
        (self.time(), self.a, self.b, self.kind)
    }

    /// The two ways out: ban robot a, or ban robot b.
    fn resolutions(&self) -> [(usize, Constraint); 2] {
        match self.kind {
            ConflictKind::Vertex { cell, t } => [
                (self.a, Constraint::Vertex { cell, t }),
                (self.b, Constraint::Vertex { cell, t }),
            ],
            ConflictKind::Edge { from, to, t } => [
                (self.a, Constraint::Edge { from, to, t }),
                (
                    self.b,
                    Constraint::Edge {
                        from: to,
                        to: from,
                        t,
                    },
                ),
            ],
        }
    }
}

/// How a conflict's resolution would change costs (from the two robots' MDDs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum ConflictClass {
    /// Both children cost more.
    Cardinal,
    /// One child costs more.
    SemiCardinal,
    /// Neither child needs to cost more.
    NonCardinal,
}

/// Where the robot is at `t` (parked on its last cell after its path ends).
fn at(path: &[u32], t: usize) -> u32 {
    path[t.min(path.len() - 1)]
}

/// Every conflict between robot `a`'s and robot `b`'s paths (`a < b`).
fn pair_conflicts(a: usize, pa: &[u32], b: usize, pb: &[u32], out: &mut Vec<Conflict>) {
    let end = pa.len().max(pb.len());
    for t in 0..end {
        let (ca, cb) = (at(pa, t), at(pb, t));
        if ca == cb {
            out.push(Conflict {
                a,
                b,
                kind: ConflictKind::Vertex {
                    cell: ca,
                    t: t as u32,
                },
            });
        } else if t > 0 {
            let (pa0, pb0) = (at(pa, t - 1), at(pb, t - 1));
            if pa0 == cb && pb0 == ca {
                out.push(Conflict {
                    a,
                    b,
                    kind: ConflictKind::Edge {
                        from: pa0,
                        to: ca,
                        t: t as u32,
                    },
                });
            }
        }
    }
}

#[derive(Debug)]
struct AgentPath {
    cells: Vec<u32>,
    /// The node whose constraint set this path was planned under (for the MDD cache).
    origin: u32,
}

impl AgentPath {
    fn cost(&self) -> u64 {
        self.cells.len() as u64 - 1
    }

    /// Memory a path of `cells` takes, with its shared-pointer box.
    fn bytes(cells: &[u32]) -> u64 {
        (std::mem::size_of::<AgentPath>() + 16 + std::mem::size_of_val(cells)) as u64
    }
}

#[derive(Debug)]
struct CtNode {
    parent: Option<u32>,
    constraint: Option<(usize, Constraint)>,
    paths: Vec<Rc<AgentPath>>,
    cost: u64,
    h: u64,
    /// Sorted by time, then robots.
    conflicts: Vec<Conflict>,
}

/// What the core did in one step.
enum CoreStep {
    Split {
        node: u32,
        conflict: Conflict,
        class: Option<ConflictClass>,
        children: Vec<Child>,
    },
    Bypass {
        node: u32,
        conflict: Conflict,
        agent: usize,
    },
    Solved(u32),
    /// No node left: every resolution was infeasible.
    Exhausted,
    OutOfNodes,
    /// A low-level search would not fit in memory; the node is back on the open list.
    OverBudget(OverBudget),
}

/// Why the root could not be planned.
enum RootFailure {
    /// This (local) robot has no path at all.
    NoPath(usize),
    /// Planning this (local) robot would not fit in memory.
    OverBudget(usize, OverBudget),
}

struct Child {
    agent: usize,
    constraint: Constraint,
    /// The new node, or `None` when the robot has no path under the new constraint.
    node: Option<u32>,
}

/// The search proper, over a subset of the instance's robots (all of them for the user's
/// search; two for a WDG edge weight) with extra constraints given up front.
struct CbsCore {
    instance: Rc<SearchInstance>,
    /// Instance robot index for each local robot.
    agents: Vec<usize>,
    base: Vec<Vec<Constraint>>,
    options: CbsOptions,
    nodes: Vec<CtNode>,
    /// Least f, then fewest conflicts, then oldest.
    open: BinaryHeap<Reverse<(u64, usize, u32)>>,
    low: SpaceTimeSearch,
    mdd_builder: MddBuilder,
    mdds: HashMap<(usize, u32), Rc<Mdd>>,
    pair_weights: HashMap<(usize, usize, u32, u32), u64>,
    /// Memory held by the constraint tree's nodes and paths, kept under the limit.
    tree_bytes: u64,
    statistics: Statistics,
}

impl CbsCore {
    fn new(
        instance: Rc<SearchInstance>,
        agents: Vec<usize>,
        base: Vec<Vec<Constraint>>,
        options: CbsOptions,
    ) -> Self {
        CbsCore {
            instance,
            agents,
            base,
            options,
            nodes: Vec::new(),
            open: BinaryHeap::new(),
            low: SpaceTimeSearch::default(),
            mdd_builder: MddBuilder::default(),
            mdds: HashMap::new(),
            pair_weights: HashMap::new(),
            tree_bytes: 0,
            statistics: Statistics::default(),
        }
    }

    /// Plans the root: each robot alone (avoiding those planned before it where free to),
    /// or the paths given.
    fn root(&mut self, given: Option<Vec<Rc<AgentPath>>>) -> Result<(), RootFailure> {
        let paths = match given {
            Some(p) => p,
            None => {
                let mut paths: Vec<Rc<AgentPath>> = Vec::with_capacity(self.agents.len());
                for i in 0..self.agents.len() {
                    let inst = Rc::clone(&self.instance);
                    let others = paths.iter().map(|p| p.cells.as_slice());
                    let cells = self
                        .low
                        .plan(
                            &inst.grid,
                            &inst.tasks[self.agents[i]],
                            &self.base[i],
                            others,
                        )
                        .map_err(|e| RootFailure::OverBudget(i, e))?
                        .ok_or(RootFailure::NoPath(i))?;
                    self.statistics.low_level_expanded += self.low.expanded();
                    paths.push(Rc::new(AgentPath { cells, origin: 0 }));
                }
                paths
            }
        };
        let mut conflicts = Vec::new();
        for a in 0..paths.len() {
            for b in a + 1..paths.len() {
                pair_conflicts(a, &paths[a].cells, b, &paths[b].cells, &mut conflicts);
            }
        }
        conflicts.sort_by_key(Conflict::order_key);
        let cost = paths.iter().map(|p| p.cost()).sum();
        self.tree_bytes += paths
            .iter()
            .map(|p| AgentPath::bytes(&p.cells))
            .sum::<u64>();
        self.add_node(CtNode {
            parent: None,
            constraint: None,
            paths,
            cost,
            h: 0,
            conflicts,
        });
        self.nodes[0].h = self.heuristic(0);
        self.statistics.high_level_generated = 1;
        self.push(0);
        Ok(())
    }

    /// Stores a new node, counting its memory (its paths are counted by the caller).
    fn add_node(&mut self, node: CtNode) {
        self.tree_bytes += (std::mem::size_of::<CtNode>()
            + node.paths.len() * std::mem::size_of::<Rc<AgentPath>>()
            + node.conflicts.len() * std::mem::size_of::<Conflict>())
            as u64;
        self.nodes.push(node);
    }

    fn push(&mut self, id: u32) {
        let n = &self.nodes[id as usize];
        self.open
            .push(Reverse((n.cost + n.h, n.conflicts.len(), id)));
    }

    /// Robot `agent`'s constraints at node `id`: those given up front and those on the way
    /// from the root.
    fn constraints_of(&self, id: u32, agent: usize) -> Vec<Constraint> {
        let mut out = self.base[agent].clone();
        let mut cur = Some(id);
        while let Some(i) = cur {
            let n = &self.nodes[i as usize];
            if let Some((a, c)) = n.constraint {
                if a == agent {
                    out.push(c);
                }
            }
            cur = n.parent;
        }
        out
    }

    fn mdd(&mut self, id: u32, agent: usize) -> Rc<Mdd> {
        let path = Rc::clone(&self.nodes[id as usize].paths[agent]);
        if let Some(m) = self.mdds.get(&(agent, path.origin)) {
            return Rc::clone(m);
        }
        let constraints = self.constraints_of(id, agent);
        let inst = Rc::clone(&self.instance);
        let mdd = Rc::new(self.mdd_builder.build(
            &inst.grid,
            &inst.tasks[self.agents[agent]],
            &constraints,
            path.cost() as u32,
        ));
        self.mdds.insert((agent, path.origin), Rc::clone(&mdd));
        mdd
    }

    fn classify(&mut self, id: u32, c: &Conflict) -> ConflictClass {
        let (ma, mb) = (self.mdd(id, c.a), self.mdd(id, c.b));
        let (ca, cb) = match c.kind {
            ConflictKind::Vertex { cell, t } => (
                ma.single_cell(t) == Some(cell),
                mb.single_cell(t) == Some(cell),
            ),
            ConflictKind::Edge { from, to, t } => (
                ma.single_cell(t - 1) == Some(from) && ma.single_cell(t) == Some(to),
                mb.single_cell(t - 1) == Some(to) && mb.single_cell(t) == Some(from),
            ),
        };
        match (ca, cb) {
            (true, true) => ConflictClass::Cardinal,
            (false, false) => ConflictClass::NonCardinal,
            _ => ConflictClass::SemiCardinal,
        }
    }

    /// The conflict to split on: the earliest cardinal one, else the earliest semi-cardinal,
    /// else the earliest (just the earliest without prioritisation).
    fn choose_conflict(&mut self, id: u32) -> (Conflict, Option<ConflictClass>) {
        let conflicts = self.nodes[id as usize].conflicts.clone();
        if !self.options.prioritize_conflicts {
            return (conflicts[0], None);
        }
        let mut best: Option<(ConflictClass, Conflict)> = None;
        for c in conflicts {
            let class = self.classify(id, &c);
            if class == ConflictClass::Cardinal {
                return (c, Some(class));
            }
            if best.is_none_or(|(b, _)| class < b) {
                best = Some((class, c));
            }
        }
        let (class, c) = best.expect("a node with conflicts was chosen");
        (c, Some(class))
    }

    /// The conflicts of `paths` after robot `agent`'s path changed, from the old list.
    fn updated_conflicts(old: &[Conflict], paths: &[Rc<AgentPath>], agent: usize) -> Vec<Conflict> {
        let mut out: Vec<Conflict> = old
            .iter()
            .filter(|c| c.a != agent && c.b != agent)
            .copied()
            .collect();
        for other in 0..paths.len() {
            if other != agent {
                let (a, b) = (agent.min(other), agent.max(other));
                pair_conflicts(a, &paths[a].cells, b, &paths[b].cells, &mut out);
            }
        }
        out.sort_by_key(Conflict::order_key);
        out
    }

    fn heuristic(&mut self, id: u32) -> u64 {
        let mut pairs: Vec<(usize, usize)> = self.nodes[id as usize]
            .conflicts
            .iter()
            .map(|c| (c.a, c.b))
            .collect();
        pairs.sort_unstable();
        pairs.dedup();
        let mut edges = Vec::new();
        match self.options.heuristic {
            Heuristic::None => return 0,
            Heuristic::Cg | Heuristic::Wdg => {
                let conflicts = self.nodes[id as usize].conflicts.clone();
                for (a, b) in pairs {
                    let cardinal = conflicts
                        .iter()
                        .filter(|c| c.a == a && c.b == b)
                        .any(|c| self.classify(id, c) == ConflictClass::Cardinal);
                    // Only pairs known to cost at least one more are worth a two-robot
                    // search; leaving the others out keeps the bound admissible.
                    if cardinal {
                        let w = match self.options.heuristic {
                            Heuristic::Wdg => self.pair_weight(id, a, b).max(1),
                            _ => 1,
                        };
                        edges.push((a, b, w as u32));
                    }
                }
            }
        }
        min_weighted_cover(self.agents.len(), &edges) as u64
    }

    /// How much more robots a and b must pay together than alone under node `id`'s
    /// constraints: a two-robot CBS, or its lower bound if that runs out of nodes.
    fn pair_weight(&mut self, id: u32, a: usize, b: usize) -> u64 {
        let node = &self.nodes[id as usize];
        let (pa, pb) = (Rc::clone(&node.paths[a]), Rc::clone(&node.paths[b]));
        let key = (a, b, pa.origin, pb.origin);
        if let Some(&w) = self.pair_weights.get(&key) {
            return w;
        }
        let base = vec![self.constraints_of(id, a), self.constraints_of(id, b)];
        let options = CbsOptions {
            prioritize_conflicts: true,
            bypass: true,
            heuristic: Heuristic::Cg,
            max_nodes: PAIR_SEARCH_NODES,
        };
        let mut sub = CbsCore::new(
            Rc::clone(&self.instance),
            vec![self.agents[a], self.agents[b]],
            base,
            options,
        );
        sub.low = std::mem::take(&mut self.low);
        sub.mdd_builder = std::mem::take(&mut self.mdd_builder);
        let given = [&pa, &pb].map(|p| {
            Rc::new(AgentPath {
                cells: p.cells.clone(),
                origin: 0,
            })
        });
        let alone = pa.cost() + pb.cost();
        let together = match sub.root(Some(given.to_vec())) {
            Err(_) => None,
            Ok(()) => loop {
                match sub.expand() {
                    CoreStep::Solved(n) => break Some(sub.nodes[n as usize].cost),
                    CoreStep::OutOfNodes | CoreStep::OverBudget(_) => {
                        break Some(sub.lower_bound())
                    }
                    CoreStep::Exhausted => break None,
                    _ => {}
                }
            },
        };
        self.low = std::mem::take(&mut sub.low);
        self.mdd_builder = std::mem::take(&mut sub.mdd_builder);
        self.statistics.low_level_expanded += sub.statistics.low_level_expanded;
        // No joint plan for the pair means none below this node at all: weigh it so the
        // node is never chosen before a real one.
        let w = together.map_or(INFEASIBLE_PAIR, |t| t.saturating_sub(alone));
        self.pair_weights.insert(key, w);
        w
    }

    /// The least f on the open list: no solution is cheaper.
    fn lower_bound(&self) -> u64 {
        self.open.peek().map_or(0, |Reverse((f, _, _))| *f)
    }

    fn expand(&mut self) -> CoreStep {
        let Some(&Reverse((_, _, id))) = self.open.peek() else {
            return CoreStep::Exhausted;
        };
        if self.nodes[id as usize].conflicts.is_empty() {
            return CoreStep::Solved(id);
        }
        if self.statistics.high_level_expanded >= self.options.max_nodes {
            return CoreStep::OutOfNodes;
        }
        let n = self.nodes.len();
        if let Err(too_big) = budget::check(
            || format!("the constraint tree ({n} nodes so far)"),
            self.tree_bytes,
            &self.instance.grid,
            None,
        ) {
            return CoreStep::OverBudget(too_big);
        }
        self.open.pop();
        self.statistics.high_level_expanded += 1;
        let (conflict, class) = self.choose_conflict(id);
        let inst = Rc::clone(&self.instance);
        let mut planned = Vec::with_capacity(2);
        for (agent, constraint) in conflict.resolutions() {
            let mut constraints = self.constraints_of(id, agent);
            constraints.push(constraint);
            let node = &self.nodes[id as usize];
            let others = node
                .paths
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != agent)
                .map(|(_, p)| p.cells.as_slice());
            let path = self.low.plan(
                &inst.grid,
                &inst.tasks[self.agents[agent]],
                &constraints,
                others,
            );
            self.statistics.low_level_expanded += self.low.expanded();
            match path {
                Ok(path) => planned.push((agent, constraint, path)),
                Err(too_big) => {
                    self.push(id);
                    return CoreStep::OverBudget(too_big);
                }
            }
        }
        let node_cost = self.nodes[id as usize].cost;
        if self.options.bypass && class != Some(ConflictClass::Cardinal) {
            for (agent, _, path) in &planned {
                let Some(cells) = path else { continue };
                let node = &self.nodes[id as usize];
                if cells.len() as u64 - 1 != node.paths[*agent].cost() {
                    continue;
                }
                let mut paths = node.paths.clone();
                paths[*agent] = Rc::new(AgentPath {
                    cells: cells.clone(),
                    origin: node.paths[*agent].origin,
                });
                let conflicts = Self::updated_conflicts(&node.conflicts, &paths, *agent);
                if conflicts.len() < node.conflicts.len() {
                    self.tree_bytes += AgentPath::bytes(cells);
                    let node = &mut self.nodes[id as usize];
                    node.paths = paths;
                    node.conflicts = conflicts;
                    self.push(id);
                    return CoreStep::Bypass {
                        node: id,
                        conflict,
                        agent: *agent,
                    };
                }
            }
        }
        let parent_f = node_cost + self.nodes[id as usize].h;
        let mut children = Vec::with_capacity(2);
        for (agent, constraint, path) in planned {
            let Some(cells) = path else {
                children.push(Child {
                    agent,
                    constraint,
                    node: None,
                });
                continue;
            };
            let child_id = self.nodes.len() as u32;
            let parent = &self.nodes[id as usize];
            let mut paths = parent.paths.clone();
            let cost = node_cost - paths[agent].cost() + cells.len() as u64 - 1;
            paths[agent] = Rc::new(AgentPath {
                cells,
                origin: child_id,
            });
            let conflicts = Self::updated_conflicts(&parent.conflicts, &paths, agent);
            self.tree_bytes += AgentPath::bytes(&paths[agent].cells);
            self.add_node(CtNode {
                parent: Some(id),
                constraint: Some((agent, constraint)),
                paths,
                cost,
                h: 0,
                conflicts,
            });
            // Path-max: a child is never cheaper than its parent's bound.
            let h = self.heuristic(child_id).max(parent_f.saturating_sub(cost));
            self.nodes[child_id as usize].h = h;
            self.statistics.high_level_generated += 1;
            self.push(child_id);
            children.push(Child {
                agent,
                constraint,
                node: Some(child_id),
            });
        }
        CoreStep::Split {
            node: id,
            conflict,
            class,
            children,
        }
    }
}

/// A ban as the views show it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BanView {
    Vertex {
        cell: Cell,
        t: u32,
    },
    Edge {
        from: Cell,
        to: Cell,
        t: u32,
    },
    /// From `t` on, for good.
    From {
        cell: Cell,
        t: u32,
    },
}

/// A conflict as the views show it (robots by scenario index).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConflictView {
    pub a: usize,
    pub b: usize,
    /// For an edge conflict, robot a's move; robot b makes the opposite one.
    pub at: BanView,
    pub class: Option<ConflictClass>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ChildView {
    /// The robot that got the new constraint and was replanned.
    pub agent: usize,
    pub constraint: BanView,
    /// The new node and its cost, or `None` if the robot has no path any more.
    pub node: Option<(u32, u64)>,
}

/// A constraint-tree node as the views show it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NodeView {
    pub id: u32,
    pub parent: Option<u32>,
    /// Sum of costs of the node's paths.
    pub cost: u64,
    /// The heuristic's lower bound on how much more a solution below this node costs.
    pub h: u64,
    /// The constraint (and its robot) that made this node; `None` for the root.
    pub constraint: Option<(usize, BanView)>,
    pub conflicts: usize,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CbsEvent {
    /// Planned every robot alone: the root node.
    Root(NodeView),
    /// Expanded a node: split on a conflict into (up to) two children.
    Split {
        node: NodeView,
        conflict: ConflictView,
        children: Vec<ChildView>,
    },
    /// Resolved a conflict without splitting: robot `agent` found an equally cheap path with
    /// fewer conflicts, and the node now uses it.
    Bypass {
        node: NodeView,
        conflict: ConflictView,
        agent: usize,
    },
}

/// CBS as a stepper over a whole instance.
pub struct Cbs {
    core: CbsCore,
    outcome: Option<Outcome>,
}

impl Cbs {
    pub fn new(instance: Rc<SearchInstance>, options: CbsOptions) -> Cbs {
        let n = instance.tasks.len();
        Cbs {
            core: CbsCore::new(instance, (0..n).collect(), vec![Vec::new(); n], options),
            outcome: None,
        }
    }

    pub fn node_count(&self) -> usize {
        self.core.nodes.len()
    }

    pub fn node(&self, id: u32) -> Option<NodeView> {
        (id < self.core.nodes.len() as u32).then(|| self.view(id))
    }

    /// Every robot's path at node `id` (each ends where the robot stays).
    pub fn node_paths(&self, id: u32) -> Option<Vec<Vec<Cell>>> {
        let node = self.core.nodes.get(id as usize)?;
        Some(
            node.paths
                .iter()
                .map(|p| self.core.instance.cells(&p.cells))
                .collect(),
        )
    }

    /// The low-level search that made node `id`: the robot it replanned, and a fresh
    /// space-time A* for that robot under the node's constraints, avoiding the parent's other
    /// paths, as CBS ran it (so it finds the path the node was made with; a later bypass at
    /// the node may have swapped that path for an equally cheap one). `None` for the root
    /// (it replanned no single robot) and for ids not in the tree.
    pub fn node_search(&self, id: u32) -> Option<(usize, SpaceTimeAstar)> {
        let node = self.core.nodes.get(id as usize)?;
        let ((agent, _), parent) = node.constraint.zip(node.parent)?;
        let others = &self.core.nodes[parent as usize].paths;
        let instance = &self.core.instance;
        let search = SpaceTimeAstar::avoiding(
            instance.grid.clone(),
            &instance.tasks[self.core.agents[agent]],
            &self.core.constraints_of(id, agent),
            others
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != agent)
                .map(|(_, p)| p.cells.as_slice()),
        );
        Some((agent, search))
    }

    /// The work counters so far.
    pub fn statistics(&self) -> &Statistics {
        &self.core.statistics
    }

    fn ban(&self, c: Constraint) -> BanView {
        let g = &self.core.instance.grid;
        match c {
            Constraint::Vertex { cell, t } => BanView::Vertex {
                cell: g.cell(cell),
                t,
            },
            Constraint::Edge { from, to, t } => BanView::Edge {
                from: g.cell(from),
                to: g.cell(to),
                t,
            },
            Constraint::From { cell, t } => BanView::From {
                cell: g.cell(cell),
                t,
            },
        }
    }

    fn view(&self, id: u32) -> NodeView {
        let n = &self.core.nodes[id as usize];
        NodeView {
            id,
            parent: n.parent,
            cost: n.cost,
            h: n.h,
            constraint: n.constraint.map(|(a, c)| (a, self.ban(c))),
            conflicts: n.conflicts.len(),
        }
    }

    fn conflict_view(&self, c: Conflict, class: Option<ConflictClass>) -> ConflictView {
        let at = match c.kind {
            ConflictKind::Vertex { cell, t } => self.ban(Constraint::Vertex { cell, t }),
            ConflictKind::Edge { from, to, t } => self.ban(Constraint::Edge { from, to, t }),
        };
        ConflictView {
            a: c.a,
            b: c.b,
            at,
            class,
        }
    }

    fn finish(&mut self, outcome: Outcome) -> Step<CbsEvent, Outcome> {
        self.outcome = Some(outcome.clone());
        Step::Finished(outcome)
    }
}

impl Stepper for Cbs {
    type Event = CbsEvent;
    type Outcome = Outcome;

    fn step(&mut self) -> Step<CbsEvent, Outcome> {
        if let Some(o) = &self.outcome {
            return Step::Finished(o.clone());
        }
        if self.core.nodes.is_empty() {
            return match self.core.root(None) {
                Ok(()) => Step::Working(CbsEvent::Root(self.view(0))),
                Err(RootFailure::NoPath(agent)) => {
                    let name = &self.core.instance.names[agent];
                    self.finish(Outcome::Unsolvable(format!(
                        "robot {name} has no path to its goal"
                    )))
                }
                Err(RootFailure::OverBudget(agent, too_big)) => {
                    let name = &self.core.instance.names[agent];
                    let lower_bound = self.core.instance.lower_bound();
                    self.finish(Outcome::BudgetExhausted {
                        message: format!("planning robot {name} for the root: {too_big}"),
                        lower_bound,
                    })
                }
            };
        }
        match self.core.expand() {
            CoreStep::Split {
                node,
                conflict,
                class,
                children,
            } => {
                let children = children
                    .into_iter()
                    .map(|c| ChildView {
                        agent: c.agent,
                        constraint: self.ban(c.constraint),
                        node: c.node.map(|id| (id, self.core.nodes[id as usize].cost)),
                    })
                    .collect();
                Step::Working(CbsEvent::Split {
                    node: self.view(node),
                    conflict: self.conflict_view(conflict, class),
                    children,
                })
            }
            CoreStep::Bypass {
                node,
                conflict,
                agent,
            } => Step::Working(CbsEvent::Bypass {
                node: self.view(node),
                conflict: self.conflict_view(conflict, None),
                agent,
            }),
            CoreStep::Solved(id) => {
                let paths: Vec<Vec<u32>> = self.core.nodes[id as usize]
                    .paths
                    .iter()
                    .map(|p| p.cells.clone())
                    .collect();
                let solution =
                    Solution::new(&self.core.instance, &paths, self.core.statistics.clone());
                self.finish(Outcome::Solved(solution))
            }
            CoreStep::Exhausted => self.finish(Outcome::Unsolvable(
                "no conflict-free plan exists: every way of resolving the conflicts was ruled out"
                    .into(),
            )),
            CoreStep::OutOfNodes => {
                let n = self.core.options.max_nodes;
                let bound = self.core.lower_bound();
                self.finish(Outcome::BudgetExhausted {
                    message: format!(
                        "no solution within {n} nodes (any solution costs at least {bound}) \
                         — try the suboptimal mode (prioritised)"
                    ),
                    lower_bound: bound,
                })
            }
            CoreStep::OverBudget(too_big) => {
                let lower_bound = self.core.lower_bound();
                self.finish(Outcome::BudgetExhausted {
                    message: format!("{too_big} (any solution costs at least {lower_bound})"),
                    lower_bound,
                })
            }
        }
    }
}
