//! The words for a constraint-tree node: its constraint and conflict in short, and the
//! details of the node shown (its cost, lower bound, conflict, constraints, and the
//! low-level search that made it).

use planlab::scenario::Scenario;
use planlab::search::cbs::{BanView, ConflictView};
use planlab::search::watch::{NodeSearch, TreeNode};
use std::rc::Rc;
use yew::prelude::*;

/// A robot's name by its index, or the index if the scenario has no such robot.
fn robot_name(scenario: &Scenario, agent: usize) -> String {
    scenario
        .agents
        .get(agent)
        .map_or_else(|| agent.to_string(), |a| a.name.to_string())
}

/// "R2 ∉ (3, 4) @5": robot 2 may not be at (3, 4) at t = 5, shortened for a box.
pub fn ban_text(scenario: &Scenario, agent: usize, ban: &BanView) -> String {
    let name = robot_name(scenario, agent);
    match ban {
        BanView::Vertex { cell, t } => format!("R{name} ∉ {cell} @{t}"),
        BanView::Edge { from, to, t } => format!("R{name} ∉ {from}→{to} @{t}"),
        BanView::From { cell, t } => format!("R{name} ∉ {cell} @{t}…"),
        BanView::Unfinished { cell, t } => format!("R{name} stays on {cell} only after {t}"),
        BanView::Barrier { from, to, t } => format!("R{name} ∉ barrier {from}…{to} @…{t}"),
        BanView::Before { cell, t } => format!("R{name} ∉ {cell} @0…{t}"),
    }
}

/// A node's conflict in words: "robots 1 and 2 both at (3, 4) at t = 5".
pub fn conflict_text(scenario: &Scenario, c: &ConflictView) -> String {
    let name = |i: usize| {
        scenario
            .agents
            .get(i)
            .map_or_else(|| i.to_string(), |a| a.name.to_string())
    };
    let (a, b) = (name(c.a), name(c.b));
    match c.at {
        BanView::Vertex { cell, t }
        | BanView::Unfinished { cell, t }
        | BanView::Before { cell, t } => {
            format!("robots {a} and {b} both at {cell} at t = {t}")
        }
        BanView::Edge { from, to, t } => {
            format!("robots {a} and {b} swap {from} ↔ {to} at t = {t}")
        }
        BanView::From { cell, t } => {
            format!("robots {a} and {b} both at {cell} from t = {t} on")
        }
        BanView::Barrier { from, to, t } => {
            format!("robots {a} and {b} cross {from}…{to} by t = {t}")
        }
    }
}

/// What the picked (or last expanded) node is: its cost, its conflict, its constraints.
#[derive(Properties, PartialEq)]
pub struct NodeDetailsProps {
    pub node: TreeNode,
    /// The constraints that hold at the node, from the root down.
    pub constraints: Vec<(usize, BanView)>,
    pub scenario: Rc<Scenario>,
    /// The low-level search shown on the grid, if any (for this node or another).
    pub search: Option<Rc<NodeSearch>>,
    /// Asks to re-run and draw the low-level search that made node `id`.
    pub on_show_search: Callback<u32>,
}

#[function_component]
pub fn NodeDetails(props: &NodeDetailsProps) -> Html {
    let node = &props.node;
    html! {
        <div class="node-details" data-node={node.view.id.to_string()}>
            <p><strong>{ format!("Node {}", node.view.id) }</strong>
               { format!(" · cost {} · lower bound {} · {} conflict{}", node.view.cost, node.view.lower_bound,
                         node.view.conflicts, if node.view.conflicts == 1 { "" } else { "s" }) }</p>
            if let Some(c) = &node.conflict {
                <p class="node-conflict">{ format!("split on: {}", conflict_text(&props.scenario, c)) }</p>
            }
            if props.constraints.is_empty() {
                <p class="note">{ "no constraints (the root: every robot planned alone)" }</p>
            } else {
                <ul class="constraints">
                    { for props.constraints.iter().map(|(agent, ban)| html! { <li>{ ban_text(&props.scenario, *agent, ban) }</li> }) }
                </ul>
            }
            if let Some((agent, _)) = node.view.constraint {
                <p class="node-search">
                    <button class="show-search" title="re-run the space-time A* that replanned this node's robot under its constraints, and colour its open and closed cells on the grid"
                            onclick={{
                                let (on_show, id) = (props.on_show_search.clone(), node.view.id);
                                Callback::from(move |_: MouseEvent| on_show.emit(id))
                            }}>{ "Show its search" }</button>
                    if let Some(shown) = props.search.as_ref().filter(|s| s.node == node.view.id) {
                        <span class="note">{ format!(" robot {}'s search: {} states expanded",
                            robot_name(&props.scenario, agent), shown.expanded) }</span>
                    }
                </p>
            }
        </div>
    }
}
