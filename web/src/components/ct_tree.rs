//! CBS's constraint tree as a tree: each node with its cost (sum of costs), each edge with the
//! constraint that made the child, the node expanded last ringed, the picked node filled.
//! Clicking a node shows its paths on the grid with its conflict marked, and lists its
//! conflict and constraints here. The tree takes plain [`CtNode`]s, so grid CBS and
//! continuous CBS (CBS-RRT / CBS-RRT*) draw the same tree.

use crate::components::marker::fmt;
use planlab::scenario::Scenario;
use planlab::search::cbs::{BanView, ConflictView};
use planlab::search::watch::{NodeSearch, TreeNode};
use std::rc::Rc;
use yew::prelude::*;

const ACCENT: &str = "#1d5f86";
/// Drawing scale: a node box is 1.2 × 0.8 units, so 40 px per unit keeps the costs readable
/// on a projector; wide trees scroll sideways instead of shrinking.
const PX_PER_UNIT: f64 = 40.0;
/// Horizontal distance between neighbouring nodes: room for a grid CBS edge label.
pub const SPACING: f64 = 3.2;

/// One constraint-tree node as drawn, whatever the search: ids are indices into the node
/// list, and a parent comes before its children.
#[derive(Clone, Debug, PartialEq)]
pub struct CtNode {
    pub id: u32,
    pub parent: Option<u32>,
    /// Written in the node's box.
    pub cost: u64,
    /// Written on the edge from the parent: the constraint that made this node.
    pub constraint: String,
    /// The node's tooltip.
    pub title: String,
    /// Whether the node has been split on a conflict.
    pub split: bool,
}

/// The grid CBS tree's nodes as drawn.
pub fn grid_ct_nodes(scenario: &Scenario, tree: &[TreeNode]) -> Vec<CtNode> {
    tree.iter()
        .map(|n| CtNode {
            id: n.view.id,
            parent: n.view.parent,
            cost: n.view.cost,
            constraint: n
                .view
                .constraint
                .as_ref()
                .map(|(agent, ban)| ban_text(scenario, *agent, ban))
                .unwrap_or_default(),
            title: format!(
                "node {}: cost {}, {} conflicts",
                n.view.id, n.view.cost, n.view.conflicts
            ),
            split: n.conflict.is_some(),
        })
        .collect()
}

#[derive(Properties, PartialEq)]
pub struct CtTreeProps {
    /// The nodes to draw (the top of the tree).
    pub tree: Rc<Vec<CtNode>>,
    /// How many nodes the whole tree has.
    pub total: usize,
    pub expanded: Option<u32>,
    pub picked: Option<u32>,
    pub on_pick: Callback<u32>,
    /// Horizontal distance between neighbouring nodes, wider for longer edge labels.
    #[prop_or(SPACING)]
    pub spacing: f64,
    /// EECBS's focal list, best first: those nodes are outlined and listed.
    #[prop_or_default]
    pub focal: Rc<Vec<u32>>,
}

/// Focal-list entries named below the tree.
const FOCAL_LISTED: usize = 12;

/// "robot 2 may not be at (3, 4) at t = 5", shortened for an edge label.
/// A robot's name by its index, or the index if the scenario has no such robot.
fn robot_name(scenario: &Scenario, agent: usize) -> String {
    scenario
        .agents
        .get(agent)
        .map_or_else(|| agent.to_string(), |a| a.name.to_string())
}

pub fn ban_text(scenario: &Scenario, agent: usize, ban: &BanView) -> String {
    let name = robot_name(scenario, agent);
    match ban {
        BanView::Vertex { cell, t } => format!("R{name} ∉ {cell} @{t}"),
        BanView::Edge { from, to, t } => format!("R{name} ∉ {from}→{to} @{t}"),
        BanView::From { cell, t } => format!("R{name} ∉ {cell} @{t}…"),
        BanView::Unfinished { cell, t } => format!("R{name} stays on {cell} only after {t}"),
    }
}

pub fn conflict_text(scenario: &Scenario, c: &ConflictView) -> String {
    let name = |i: usize| {
        scenario
            .agents
            .get(i)
            .map_or_else(|| i.to_string(), |a| a.name.to_string())
    };
    let (a, b) = (name(c.a), name(c.b));
    match c.at {
        BanView::Vertex { cell, t } | BanView::Unfinished { cell, t } => {
            format!("robots {a} and {b} both at {cell} at t = {t}")
        }
        BanView::Edge { from, to, t } => {
            format!("robots {a} and {b} swap {from} ↔ {to} at t = {t}")
        }
        BanView::From { cell, t } => {
            format!("robots {a} and {b} both at {cell} from t = {t} on")
        }
    }
}

#[function_component]
pub fn CtTree(props: &CtTreeProps) -> Html {
    let nodes = &props.tree[..];
    if nodes.is_empty() {
        return html! {};
    }
    // Depth from the parent chain; nodes of one depth side by side in id order.
    let mut depth = vec![0usize; nodes.len()];
    let mut column = vec![0usize; nodes.len()];
    let mut per_depth: Vec<usize> = Vec::new();
    for (i, n) in nodes.iter().enumerate() {
        depth[i] = n
            .parent
            .map_or(0, |p| depth.get(p as usize).copied().unwrap_or(0) + 1);
        if per_depth.len() <= depth[i] {
            per_depth.resize(depth[i] + 1, 0);
        }
        column[i] = per_depth[depth[i]];
        per_depth[depth[i]] += 1;
    }
    let widest = per_depth.iter().copied().max().unwrap_or(1) as f64;
    // Centre each row under the widest one.
    let pos = |i: usize| {
        let row = per_depth[depth[i]] as f64;
        let x = (widest - row) / 2.0 + column[i] as f64 + 0.5;
        (x * props.spacing, depth[i] as f64 * 1.9 + 0.7)
    };
    let height = per_depth.len() as f64 * 1.9 + 0.2;
    let view_box = format!("0 0 {} {}", fmt(widest * props.spacing), fmt(height));
    let shown = props.picked.or(props.expanded);
    html! {
        <div class="ct-tree">
            <svg viewBox={view_box} role="img" aria-label="Constraint tree"
                 width={fmt(widest * props.spacing * PX_PER_UNIT)} height={fmt(height * PX_PER_UNIT)}>
                { for nodes.iter().enumerate().filter_map(|(i, n)| {
                    let parent = n.parent? as usize;
                    if parent >= nodes.len() { return None; }
                    let ((x1, y1), (x2, y2)) = (pos(parent), pos(i));
                    Some(html! {
                        <g class="ct-edge">
                            <line x1={fmt(x1)} y1={fmt(y1 + 0.4)} x2={fmt(x2)} y2={fmt(y2 - 0.8)}
                                  stroke="#9aa3af" stroke-width="0.05" />
                            // Just above the child, so sibling labels sit side by side.
                            <text x={fmt(x2)} y={fmt(y2 - 0.5)} font-size="0.28"
                                  text-anchor="middle" fill="#4b5563" class="ct-constraint"
                                  font-family="Inter, 'Segoe UI', system-ui, sans-serif">{ n.constraint.clone() }</text>
                        </g>
                    })
                }) }
                { for nodes.iter().enumerate().map(|(i, n)| {
                    let (x, y) = pos(i);
                    let id = n.id;
                    let is_shown = shown == Some(id);
                    let is_expanded = props.expanded == Some(id);
                    let in_focal = props.focal.contains(&id);
                    let onclick = props.on_pick.reform(move |_: MouseEvent| id);
                    html! {
                        <g class={classes!("ct-node", is_expanded.then_some("expanded"), is_shown.then_some("shown"), n.split.then_some("split"), in_focal.then_some("focal"))}
                           data-node={id.to_string()} data-cost={n.cost.to_string()} {onclick}
                           style="cursor: pointer">
                            <title>{ n.title.clone() }</title>
                            <rect x={fmt(x - 0.6)} y={fmt(y - 0.4)} width="1.2" height="0.8" rx="0.2"
                                  fill={if is_shown { ACCENT } else { "#ffffff" }}
                                  stroke={if is_expanded { "#c2410c" } else { ACCENT }}
                                  stroke-width={if is_expanded { "0.12" } else { "0.05" }}
                                  stroke-dasharray={in_focal.then_some("0.12 0.06")} />
                            <text x={fmt(x)} y={fmt(y)} dy="0.12" font-size="0.36" font-weight="700"
                                  text-anchor="middle" fill={if is_shown { "#ffffff" } else { "#1f2630" }}
                                  font-family="Inter, 'Segoe UI', system-ui, sans-serif">{ n.cost }</text>
                        </g>
                    }
                }) }
            </svg>
            if !props.focal.is_empty() {
                <p class="note focal-list" data-focal={props.focal.len().to_string()}>
                    { format!("focal list ({} nodes, dashed; best first): {}{}", props.focal.len(),
                        props.focal.iter().take(FOCAL_LISTED).map(|id| format!("#{id}")).collect::<Vec<_>>().join(" "),
                        if props.focal.len() > FOCAL_LISTED { " …" } else { "" }) }
                </p>
            }
            if props.total > nodes.len() {
                <p class="note">{ format!("the first {} nodes are drawn; {} more are not", nodes.len(), props.total - nodes.len()) }</p>
            }
        </div>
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
