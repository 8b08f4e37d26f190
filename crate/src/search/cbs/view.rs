//! The constraint tree as the views show it: grid cells instead of cell indices, scenario
//! robot indices, and one event per step.

use super::conflict::{Conflict, ConflictClass, ConflictKind};
use super::tree::ConstraintTree;
use crate::grid::Cell;
use crate::search::constraints::Constraint;
use crate::search::distance::SearchGrid;

/// A ban as the views show it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BanView {
    /// The robot may not be on `cell` at time step `t`.
    Vertex {
        /// The banned grid cell.
        cell: Cell,
        /// The banned time step (0 is the start).
        t: u32,
    },
    /// The robot may not move `from → to` arriving at time step `t`.
    Edge {
        /// The cell the banned move leaves.
        from: Cell,
        /// The cell the banned move enters.
        to: Cell,
        /// The time step at which the banned move would arrive at `to`.
        t: u32,
    },
    /// From `t` on, for good.
    From {
        /// The cell the robot is kept off.
        cell: Cell,
        /// The first banned time step; every later one is banned too.
        t: u32,
    },
    /// May not finish on its goal `cell` at or before `t`.
    Unfinished {
        /// The robot's goal cell.
        cell: Cell,
        /// It may not finish at this time step or any earlier one, only after it.
        t: u32,
    },
    /// Rectangle reasoning's barrier: the straight line of cells `from` … `to`, each banned
    /// at the time a robot moving along it towards `to` would be there, `to` at `t`.
    Barrier {
        /// The barrier's first cell, the end the robot comes from.
        from: Cell,
        /// The barrier's last cell, reached at `t`.
        to: Cell,
        /// The time step at which a robot moving along the barrier would reach `to`.
        t: u32,
    },
    /// Kept off `cell` from the start up to `t` (corridor reasoning).
    Before {
        /// The cell the robot is kept off.
        cell: Cell,
        /// The last banned time step; the ban covers every step from 0 up to it.
        t: u32,
    },
}

/// A conflict as the views show it (robots by scenario index).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ConflictView {
    /// The first robot of the conflict, as an index into the scenario's robot list (0-based).
    pub a: usize,
    /// The second robot, as an index into the scenario's robot list (0-based).
    pub b: usize,
    /// For an edge conflict, robot a's move; robot b makes the opposite one.
    pub at: BanView,
    /// How much the conflict matters by the robots' MDDs, or `None` when it was not classified
    /// (conflict prioritisation off).
    pub class: Option<ConflictClass>,
}

/// One child of a split: which robot was constrained, how, and what came of it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ChildView {
    /// The robot that got the new constraint and was replanned.
    pub agent: usize,
    /// The ban added for that robot.
    pub constraint: BanView,
    /// The new node and its cost, or `None` if the robot has no path any more.
    pub node: Option<(u32, u64)>,
}

/// A constraint-tree node as the views show it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct NodeView {
    /// The node's number in the tree: the root is 0, the rest count up in creation order.
    pub id: u32,
    /// The node this one was split from; `None` for the root.
    pub parent: Option<u32>,
    /// Sum of costs of the node's paths.
    pub cost: u64,
    /// The heuristic's lower bound on how much more a solution below this node costs.
    pub h: u64,
    /// No solution below this node costs less: `cost + h` for optimal CBS; for EECBS, whose
    /// paths may be longer than shortest, the paths' own lower bounds plus `h`.
    pub lower_bound: u64,
    /// The constraint (and its robot) that made this node; `None` for the root.
    pub constraint: Option<(usize, BanView)>,
    /// How many conflicts remain between the node's paths (0 means they form a solution).
    pub conflicts: usize,
}

/// One step of CBS (or EECBS) as the views replay it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CbsEvent {
    /// Planned every robot alone: the root node.
    Root(NodeView),
    /// Expanded a node: split on a conflict into (up to) two children.
    Split {
        /// The node that was expanded.
        node: NodeView,
        /// The conflict it was split on.
        conflict: ConflictView,
        /// The children made, one per robot of the conflict (fewer when a robot has no path).
        children: Vec<ChildView>,
    },
    /// Resolved a conflict without splitting: robot `agent` found a path as good with fewer
    /// conflicts, and the node now uses it.
    Bypass {
        /// The node that was expanded and now holds the new path.
        node: NodeView,
        /// The conflict that was resolved.
        conflict: ConflictView,
        /// The robot (scenario index, 0-based) whose path was replaced.
        agent: usize,
    },
}

impl CbsEvent {
    /// The nodes this step made or changed: the root, or the node expanded and the children
    /// it made. A view that keeps part of the tree drawn redraws it only if one of these is
    /// in that part.
    pub fn nodes(&self) -> impl Iterator<Item = u32> + '_ {
        let (node, children): (&NodeView, &[ChildView]) = match self {
            CbsEvent::Root(root) => (root, &[]),
            CbsEvent::Split { node, children, .. } => (node, children),
            CbsEvent::Bypass { node, .. } => (node, &[]),
        };
        std::iter::once(node.id).chain(children.iter().filter_map(|c| c.node.map(|(id, _)| id)))
    }
}

pub(super) fn ban(g: &SearchGrid, c: Constraint) -> BanView {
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
        Constraint::Unfinished { goal, t } => BanView::Unfinished {
            cell: g.cell(goal),
            t,
        },
        Constraint::Barrier { from, to, t } => BanView::Barrier {
            from: g.cell(from),
            to: g.cell(to),
            t,
        },
        Constraint::Before { cell, t } => BanView::Before {
            cell: g.cell(cell),
            t,
        },
    }
}

pub(super) fn node_view(g: &SearchGrid, tree: &ConstraintTree, id: u32) -> NodeView {
    let n = tree.node(id);
    NodeView {
        id,
        parent: n.parent,
        cost: n.cost,
        h: n.h,
        lower_bound: n.lower_bound(),
        constraint: n.constraint.map(|(a, c)| (a, ban(g, c))),
        conflicts: n.conflict_count(),
    }
}

pub(super) fn conflict_view(
    g: &SearchGrid,
    c: Conflict,
    class: Option<ConflictClass>,
) -> ConflictView {
    let at = match c.kind {
        ConflictKind::Vertex { cell, t } | ConflictKind::Target { cell, t, .. } => {
            ban(g, Constraint::Vertex { cell, t })
        }
        ConflictKind::Edge { from, to, t } => ban(g, Constraint::Edge { from, to, t }),
    };
    ConflictView {
        a: c.a,
        b: c.b,
        at,
        class,
    }
}
