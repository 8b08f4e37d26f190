//! One CBS step in plain words, for a class watching the constraint tree grow: which conflict
//! a node was split on, what each child forbids and what replanning cost. Built from the
//! step's [`CbsEvent`] alone (the views' data), so the page, the CLI and tests tell the same
//! story. Robots are named as the scenario names them; times are time steps (t = 0 is the
//! start).

use super::view::{BanView, CbsEvent, ChildView, ConflictView, NodeView};
use super::ConflictClass;
use crate::scenario::AgentName;

impl CbsEvent {
    /// The step told in sentences, e.g. "Node 4 (cost 79) is expanded: robots 2 and 3 both
    /// want (4, 6) at t = 13. Child #5 forbids robot 2 from (4, 6) at t = 13; robot 2
    /// replans: cost 79 → 80. …". `names` are the robots' names, by scenario index.
    pub fn narrate(&self, names: &[AgentName]) -> String {
        let robot = |i: usize| match names.get(i) {
            Some(name) => format!("robot {name}"),
            None => format!("robot #{i}"),
        };
        match self {
            CbsEvent::Root(root) => {
                let outcome = match root.conflicts {
                    0 => "no conflicts: these paths are the solution".to_owned(),
                    1 => "1 conflict to resolve".to_owned(),
                    n => format!("{n} conflicts to resolve"),
                };
                format!(
                    "Node 0, the root: every robot planned alone, ignoring the others. Cost {} \
                     (the robots' path lengths summed), {outcome}.",
                    root.cost
                )
            }
            CbsEvent::Split {
                node,
                conflict,
                children,
            } => {
                let mut text = format!(
                    "{} is expanded: {}.",
                    node_intro(node),
                    conflict_words(conflict, &robot)
                );
                for (letter, child) in ["A", "B", "C"].iter().zip(children) {
                    text.push(' ');
                    text.push_str(&child_words(letter, child, node.cost, &robot));
                }
                text
            }
            CbsEvent::Bypass {
                node,
                conflict,
                agent,
            } => format!(
                "{} is expanded: {}. Bypass: {} finds another path just as cheap with fewer \
                 conflicts, so the node takes it instead of splitting.",
                node_intro(node),
                conflict_words(conflict, &robot),
                robot(*agent)
            ),
        }
    }
}

fn node_intro(node: &NodeView) -> String {
    if node.lower_bound > node.cost {
        format!(
            "Node {} (cost {}; every solution below it costs at least {})",
            node.id, node.cost, node.lower_bound
        )
    } else {
        format!("Node {} (cost {})", node.id, node.cost)
    }
}

fn conflict_words(conflict: &ConflictView, robot: &dyn Fn(usize) -> String) -> String {
    let (a, b) = (robot(conflict.a), robot(conflict.b));
    let what = match conflict.at {
        BanView::Edge { from, to, t } => {
            format!("{a} moves {from} → {to} while {b} moves {to} → {from}, arriving at t = {t}")
        }
        BanView::Vertex { cell, t }
        | BanView::From { cell, t }
        | BanView::Unfinished { cell, t }
        | BanView::Before { cell, t } => format!("{a} and {b} both want {cell} at t = {t}"),
        BanView::Barrier { to, t, .. } => format!("{a} and {b} both want {to} at t = {t}"),
    };
    let class = match conflict.class {
        Some(ConflictClass::Cardinal) => " (cardinal: whichever robot gives way, the cost rises)",
        Some(ConflictClass::SemiCardinal) => {
            " (semi-cardinal: one of them cannot give way for free)"
        }
        Some(ConflictClass::NonCardinal) => " (non-cardinal: either may give way at no cost)",
        None => "",
    };
    format!("{what}{class}")
}

fn child_words(
    letter: &str,
    child: &ChildView,
    parent_cost: u64,
    robot: &dyn Fn(usize) -> String,
) -> String {
    let who = robot(child.agent);
    let rule = match child.constraint {
        BanView::Vertex { cell, t } => format!("forbids {who} from {cell} at t = {t}"),
        BanView::Edge { from, to, t } => {
            format!("forbids {who} the move {from} → {to} arriving at t = {t}")
        }
        BanView::From { cell, t } => format!("keeps {who} off {cell} from t = {t} on"),
        BanView::Unfinished { cell, t } => {
            format!("says {who} may not finish on its goal {cell} until after t = {t}")
        }
        BanView::Barrier { from, to, t } => format!(
            "puts a barrier {from}–{to} in {who}'s way (each cell banned when a shortest \
             path would reach it, {to} at t = {t})"
        ),
        BanView::Before { cell, t } => format!("keeps {who} off {cell} up to t = {t}"),
    };
    match child.node {
        Some((id, cost)) => {
            format!("Child {letter} (#{id}) {rule}; {who} replans: cost {parent_cost} → {cost}.")
        }
        None => format!(
            "Child {letter} {rule}; {who} has no path left under its constraints, so that \
             child is pruned."
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Cell;

    fn names() -> Vec<AgentName> {
        vec![AgentName::Int(1), AgentName::Int(2), AgentName::Int(3)]
    }

    fn node(id: u32, cost: u64, lower_bound: u64, conflicts: usize) -> NodeView {
        NodeView {
            id,
            parent: None,
            cost,
            h: lower_bound - cost,
            lower_bound,
            constraint: None,
            conflicts,
        }
    }

    #[test]
    fn a_split_names_the_conflict_each_child_and_its_cost() {
        let event = CbsEvent::Split {
            node: node(4, 79, 79, 2),
            conflict: ConflictView {
                a: 1,
                b: 2,
                at: BanView::Vertex {
                    cell: Cell::new(4, 6),
                    t: 13,
                },
                class: Some(ConflictClass::Cardinal),
            },
            children: vec![
                ChildView {
                    agent: 1,
                    constraint: BanView::Vertex {
                        cell: Cell::new(4, 6),
                        t: 13,
                    },
                    node: Some((5, 80)),
                },
                ChildView {
                    agent: 2,
                    constraint: BanView::Vertex {
                        cell: Cell::new(4, 6),
                        t: 13,
                    },
                    node: None,
                },
            ],
        };
        assert_eq!(
            event.narrate(&names()),
            "Node 4 (cost 79) is expanded: robot 2 and robot 3 both want (4, 6) at t = 13 \
             (cardinal: whichever robot gives way, the cost rises). Child A (#5) forbids \
             robot 2 from (4, 6) at t = 13; robot 2 replans: cost 79 → 80. Child B forbids \
             robot 3 from (4, 6) at t = 13; robot 3 has no path left under its constraints, \
             so that child is pruned."
        );
    }

    #[test]
    fn the_root_and_a_bypass_say_what_happened() {
        let root = CbsEvent::Root(node(0, 30, 30, 1));
        assert_eq!(
            root.narrate(&names()),
            "Node 0, the root: every robot planned alone, ignoring the others. Cost 30 (the \
             robots' path lengths summed), 1 conflict to resolve."
        );
        let swap = CbsEvent::Bypass {
            node: node(2, 31, 33, 3),
            conflict: ConflictView {
                a: 0,
                b: 2,
                at: BanView::Edge {
                    from: Cell::new(1, 1),
                    to: Cell::new(2, 1),
                    t: 4,
                },
                class: None,
            },
            agent: 0,
        };
        assert_eq!(
            swap.narrate(&names()),
            "Node 2 (cost 31; every solution below it costs at least 33) is expanded: robot 1 \
             moves (1, 1) → (2, 1) while robot 3 moves (2, 1) → (1, 1), arriving at t = 4. \
             Bypass: robot 1 finds another path just as cheap with fewer conflicts, so the \
             node takes it instead of splitting."
        );
    }
}
