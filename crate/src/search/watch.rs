//! What a view watching a grid search is shown, kept by the core so no view needs a copy of
//! planner state: the cells a space-time A* has searched, a constraint-tree node with the
//! conflict it was split on, and a node's low-level search re-run to show its cells.

use super::cbs::{ConflictView, NodeView};
use super::space_time_astar::{SpaceTimeAstar, SpaceTimeEvent};
use crate::grid::Cell;
use crate::stepper::{Step, Stepper};
use std::collections::HashSet;

/// Cells a space-time A* has expanded (at any time step), and cells on its open list that it
/// has not expanded at any time: what the grid colours closed and open.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SearchedCells {
    closed: HashSet<Cell>,
    open: HashSet<Cell>,
}

impl SearchedCells {
    /// Adds one expansion: its cell is closed, the cells it opened are open unless closed.
    pub fn record(&mut self, event: &SpaceTimeEvent) {
        self.closed.insert(event.cell);
        self.open.remove(&event.cell);
        let closed = &self.closed;
        self.open.extend(
            event
                .opened
                .iter()
                .map(|&(c, _, _)| c)
                .filter(|c| !closed.contains(c)),
        );
    }

    /// The closed cells, sorted (so a view draws them in a stable order).
    pub fn closed(&self) -> Vec<Cell> {
        sorted(&self.closed)
    }

    /// The open cells that are not closed, sorted.
    pub fn open(&self) -> Vec<Cell> {
        sorted(&self.open)
    }
}

fn sorted(cells: &HashSet<Cell>) -> Vec<Cell> {
    let mut v: Vec<Cell> = cells.iter().copied().collect();
    v.sort();
    v
}

/// One constraint-tree node as drawn: the core's view of it plus the conflict it was split
/// on (or bypassed), once it has been expanded.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct TreeNode {
    /// The node as the views show it.
    pub view: NodeView,
    /// The conflict it was split on or bypassed; `None` before it is expanded.
    pub conflict: Option<ConflictView>,
}

/// A constraint-tree node's low-level search, run again to its end to show its cells.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct NodeSearch {
    /// The node whose making is shown.
    pub node: u32,
    /// The robot (scenario index) that node replanned.
    pub agent: usize,
    /// States the search expanded.
    pub expanded: u64,
    /// The cells it expanded and opened.
    pub cells: SearchedCells,
}

impl NodeSearch {
    /// Runs `search` (the one that made `node`, for robot `agent`) to its end. It is one of
    /// the searches a single CBS step already ran, so it is quick.
    pub(crate) fn run(node: u32, agent: usize, mut search: SpaceTimeAstar) -> NodeSearch {
        let mut cells = SearchedCells::default();
        let mut expanded = 0;
        while let Step::Working(event) = search.step() {
            expanded += 1;
            cells.record(&event);
        }
        NodeSearch {
            node,
            agent,
            expanded,
            cells,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_closed_cell_leaves_the_open_set_and_is_not_reopened() {
        let (a, b, c) = (Cell::new(0, 0), Cell::new(1, 0), Cell::new(2, 0));
        let mut cells = SearchedCells::default();
        cells.record(&SpaceTimeEvent {
            cell: a,
            t: 0,
            stage: 0,
            opened: vec![(b, 1, 0), (a, 1, 0)],
        });
        assert_eq!((cells.closed(), cells.open()), (vec![a], vec![b]));
        cells.record(&SpaceTimeEvent {
            cell: b,
            t: 1,
            stage: 0,
            opened: vec![(c, 2, 0), (a, 2, 0)],
        });
        assert_eq!((cells.closed(), cells.open()), (vec![a, b], vec![c]));
    }
}
