//! The constraint tree. A node stores only what it changed: the constraint that made it and
//! the paths it replanned (one, or two after a bypass); every other robot's path is its
//! parent's, found by walking towards the root, which holds every robot's first path. So a
//! tree of N nodes over R robots holds about N + R paths, not N × R.

use super::conflict::Conflict;
use crate::search::constraints::Constraint;
use std::rc::Rc;

/// One robot's path in the tree, shared by every node below the one that planned it.
#[derive(Debug)]
pub(crate) struct AgentPath {
    pub cells: Vec<u32>,
    /// The node whose constraint set this path was planned under (for the MDD cache).
    pub origin: u32,
    /// A proven lower bound on this robot's cost under those constraints: the path's own cost
    /// when planned optimally, the focal search's least f when planned bounded-suboptimally.
    pub lower_bound: u64,
    /// Unique among the paths of one search (a bypass's path has its node's origin but a
    /// serial of its own): the key of what is memoised about a path's cells.
    pub serial: u32,
}

impl AgentPath {
    /// A path known to be a shortest one under its constraints.
    pub fn optimal(cells: Vec<u32>, origin: u32, serial: u32) -> AgentPath {
        let lower_bound = cells.len() as u64 - 1;
        AgentPath {
            cells,
            origin,
            lower_bound,
            serial,
        }
    }

    pub fn cost(&self) -> u64 {
        self.cells.len() as u64 - 1
    }

    /// Memory the path takes, with its shared-pointer box.
    pub fn bytes(&self) -> u64 {
        (std::mem::size_of::<AgentPath>() + 16 + std::mem::size_of_val(self.cells.as_slice()))
            as u64
    }
}

#[derive(Debug)]
pub(crate) struct CtNode {
    pub parent: Option<u32>,
    pub constraint: Option<(usize, Constraint)>,
    /// Other robots bound by the same constraint, each replanned here too (a target split's
    /// "keep off the goal" child, when shared target reasoning bans every robot crossing it).
    pub shared: Vec<usize>,
    /// The paths this node planned (every robot's at the root), by robot.
    pub new_paths: Vec<(usize, Rc<AgentPath>)>,
    /// Sum of costs of the node's paths.
    pub cost: u64,
    /// Σ of the paths' lower bounds: `cost` for optimal CBS.
    pub path_bound: u64,
    /// Admissible estimate of what solving the conflicts adds to `path_bound`.
    pub h: u64,
    /// Whether `h` is computed yet (CBS computes it when the node is first chosen, EECBS
    /// only for nodes it needs a bound from; until then `h` is the parent's bound carried
    /// over).
    pub h_computed: bool,
    /// Sorted by time, then robots; emptied once the node is split (see `released`).
    pub conflicts: Vec<Conflict>,
    /// How many conflicts the node had when it was split, its list then freed: a split
    /// node's conflicts are never looked at again (its children have their own), and on a
    /// crowded map they are most of a node's bytes (CBSH2-RTC's `HLNode::clear`).
    pub released: Option<usize>,
}

impl CtNode {
    /// How many conflicts the node's paths have (also once the list is released).
    pub fn conflict_count(&self) -> usize {
        self.released.unwrap_or(self.conflicts.len())
    }

    /// Least cost of any solution below this node.
    pub fn lower_bound(&self) -> u64 {
        self.path_bound + self.h
    }
}

/// Every node made so far, and the memory they hold.
#[derive(Debug, Default)]
pub(crate) struct ConstraintTree {
    pub nodes: Vec<CtNode>,
    /// Bytes held by nodes, their paths and conflict lists, kept under the memory limit.
    pub bytes: u64,
}

impl ConstraintTree {
    /// Stores a node and counts its memory; its id.
    pub fn add(&mut self, node: CtNode) -> u32 {
        self.bytes +=
            Self::node_bytes(&node) + node.new_paths.iter().map(|(_, p)| p.bytes()).sum::<u64>();
        self.nodes.push(node);
        self.nodes.len() as u32 - 1
    }

    fn node_bytes(node: &CtNode) -> u64 {
        (std::mem::size_of::<CtNode>()
            + node.new_paths.capacity() * std::mem::size_of::<(usize, Rc<AgentPath>)>()
            + node.shared.capacity() * std::mem::size_of::<usize>()
            + node.conflicts.capacity() * std::mem::size_of::<Conflict>()) as u64
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn node(&self, id: u32) -> &CtNode {
        &self.nodes[id as usize]
    }

    /// Robot `agent`'s path at node `id`: the nearest one on the way to the root.
    pub fn path(&self, id: u32, agent: usize) -> &Rc<AgentPath> {
        let mut cur = id;
        loop {
            let n = &self.nodes[cur as usize];
            if let Some((_, p)) = n.new_paths.iter().rev().find(|(a, _)| *a == agent) {
                return p;
            }
            cur = n.parent.expect("the root holds every robot's path");
        }
    }

    /// Every robot's path at node `id` (`robots` of them).
    pub fn paths(&self, id: u32, robots: usize) -> Vec<Rc<AgentPath>> {
        let mut out: Vec<Option<Rc<AgentPath>>> = vec![None; robots];
        let mut missing = robots;
        let mut cur = Some(id);
        while let Some(i) = cur {
            let n = &self.nodes[i as usize];
            for (a, p) in n.new_paths.iter().rev() {
                if out[*a].is_none() {
                    out[*a] = Some(Rc::clone(p));
                    missing -= 1;
                }
            }
            if missing == 0 {
                break;
            }
            cur = n.parent;
        }
        out.into_iter()
            .map(|p| p.expect("the root holds every robot's path"))
            .collect()
    }

    /// Robot `agent`'s constraints at node `id`: `base` (given up front) and those on the
    /// way from the root.
    pub fn constraints_of(&self, id: u32, agent: usize, base: &[Constraint]) -> Vec<Constraint> {
        let mut out = base.to_vec();
        let mut cur = Some(id);
        while let Some(i) = cur {
            let n = &self.nodes[i as usize];
            if let Some((a, c)) = n.constraint {
                if a == agent || n.shared.contains(&agent) {
                    out.push(c);
                }
            }
            cur = n.parent;
        }
        out
    }

    /// Frees the conflict list of node `id`, which has been split, keeping its count.
    pub fn release_conflicts(&mut self, id: u32) {
        let node = &mut self.nodes[id as usize];
        self.bytes -= (node.conflicts.capacity() * std::mem::size_of::<Conflict>()) as u64;
        node.released = Some(node.conflicts.len());
        node.conflicts = Vec::new();
    }

    /// Node `id` adopts `path` for `agent` in place of its current one (a bypass), with the
    /// conflicts that follow; its cost and bound follow the new path.
    pub fn adopt(&mut self, id: u32, agent: usize, path: Rc<AgentPath>, conflicts: Vec<Conflict>) {
        self.bytes += path.bytes();
        let old = Rc::clone(self.path(id, agent));
        let node = &mut self.nodes[id as usize];
        node.cost = node.cost - old.cost() + path.cost();
        node.path_bound = node.path_bound - old.lower_bound + path.lower_bound;
        self.bytes -= (node.conflicts.capacity() * std::mem::size_of::<Conflict>()) as u64;
        self.bytes += (conflicts.capacity() * std::mem::size_of::<Conflict>()) as u64;
        node.new_paths.retain(|(a, _)| *a != agent);
        node.new_paths.push((agent, path));
        node.conflicts = conflicts;
    }
}
