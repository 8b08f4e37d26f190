//! The constraint tree as the views show it: grid cells instead of cell indices, scenario
//! robot indices, and one event per step.

use super::conflict::{Conflict, ConflictClass, ConflictKind};
use super::tree::ConstraintTree;
use crate::grid::Cell;
use crate::search::constraints::Constraint;
use crate::search::distance::SearchGrid;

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
    /// May not finish on its goal `cell` at or before `t`.
    Unfinished {
        cell: Cell,
        t: u32,
    },
    /// Rectangle reasoning's barrier: the straight line of cells `from` … `to`, each banned
    /// at the time a robot moving along it towards `to` would be there, `to` at `t`.
    Barrier {
        from: Cell,
        to: Cell,
        t: u32,
    },
    /// Kept off `cell` from the start up to `t` (corridor reasoning).
    Before {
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
    /// No solution below this node costs less: `cost + h` for optimal CBS; for EECBS, whose
    /// paths may be longer than shortest, the paths' own lower bounds plus `h`.
    pub lower_bound: u64,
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
    /// Resolved a conflict without splitting: robot `agent` found a path as good with fewer
    /// conflicts, and the node now uses it.
    Bypass {
        node: NodeView,
        conflict: ConflictView,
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
        conflicts: n.conflicts.len(),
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
