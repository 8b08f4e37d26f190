//! CBS's constraint tree as a tidy tree ([`tidy_layout`]: children under their parent, no
//! overlapping boxes, no crossing edges): each box with the node's id, its cost (sum of
//! costs) and the constraint that made it, the node expanded last ringed (and followed by the
//! scroll box), the picked node filled, the solution green. Nodes are buttons: Tab to one,
//! Enter or Space to pick it.
//! Clicking a node shows its paths on the grid with its conflict marked, and lists its
//! conflict and constraints here. Big trees zoom (−, +, Fit: the whole drawn tree in the box),
//! pan (drag the box, or scroll it) and fold: the small button under a split node hides its subtree ("+k" nodes) and shows it
//! again. The tree takes plain [`CtNode`]s, so grid CBS and continuous CBS (CBS-RRT /
//! CBS-RRT*) draw the same tree.

use crate::components::marker::fmt;
use crate::tree_layout::{tidy_layout, TreeLayout};
use planlab::scenario::Scenario;
use planlab::search::cbs::{BanView, ConflictView};
use planlab::search::watch::{NodeSearch, TreeNode};
use std::collections::BTreeSet;
use std::rc::Rc;
use yew::prelude::*;

/// Drawing scale: 40 px per unit keeps a box's text readable on a projector; wide trees
/// scroll (the box follows the node being expanded) instead of shrinking.
const PX_PER_UNIT: f64 = 40.0;

/// One constraint-tree node as drawn, whatever the search: ids are indices into the node
/// list, and a parent comes before its children.
#[derive(Clone, Debug, PartialEq)]
pub struct CtNode {
    pub id: u32,
    pub parent: Option<u32>,
    /// Written in the node's box.
    pub cost: u64,
    /// Written in the node's box under its cost: the constraint that made this node.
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
    /// The node whose paths are the solution, marked green.
    #[prop_or_default]
    pub solution: Option<u32>,
    /// EECBS's focal list, best first: those nodes are outlined and listed.
    #[prop_or_default]
    pub focal: Rc<Vec<u32>>,
}

/// Node boxes drawn per animation frame while a tree is being drawn: creating a box's SVG
/// elements costs the page about a tenth of a millisecond, so a batch stays well inside a
/// frame.
const REVEAL_PER_FRAME: usize = 32;

/// Focal-list entries named below the tree.
const FOCAL_LISTED: usize = 12;

/// Zoom steps of the − and + buttons, and the range zooming (and Fit) keeps to.
const ZOOM_STEP: f64 = 1.25;
const ZOOM_RANGE: (f64, f64) = (0.05, 3.0);

/// What is drawn of a tree with some subtrees folded away.
struct Drawing {
    /// The drawn nodes, as indices into the tree (a node is drawn unless an ancestor is
    /// folded); the layout and everything below go by position in this list.
    shown: Vec<usize>,
    /// Where each tree node is in `shown` (`None` when it is folded away).
    position: Vec<Option<usize>>,
    /// Each drawn node's parent, by position.
    parents: Vec<Option<usize>>,
    widths: Vec<f64>,
    layout: TreeLayout,
    /// How many descendants each tree node has (what folding it hides).
    descendants: Vec<usize>,
}

impl Drawing {
    fn new(tree: &[CtNode], folded: &BTreeSet<u32>) -> Drawing {
        let (shown, descendants) = visible_nodes(tree, folded);
        let mut position = vec![None; tree.len()];
        for (k, &i) in shown.iter().enumerate() {
            position[i] = Some(k);
        }
        let parents: Vec<Option<usize>> = shown
            .iter()
            .map(|&i| {
                tree[i]
                    .parent
                    .and_then(|p| position.get(p as usize).copied().flatten())
            })
            .collect();
        let widths: Vec<f64> = shown.iter().map(|&i| box_width(&tree[i])).collect();
        let layout = tidy_layout(&parents, &widths, BOX_GAP);
        Drawing {
            shown,
            position,
            parents,
            widths,
            layout,
            descendants,
        }
    }
}

/// The nodes drawn when the subtrees of `folded` are hidden: indices into `tree` (a node
/// is drawn unless an ancestor is folded), and how many descendants each node has.
fn visible_nodes(tree: &[CtNode], folded: &BTreeSet<u32>) -> (Vec<usize>, Vec<usize>) {
    let mut hidden = vec![false; tree.len()];
    let mut descendants = vec![0; tree.len()];
    for (i, n) in tree.iter().enumerate() {
        if let Some(p) = n.parent.map(|p| p as usize).filter(|&p| p < i) {
            hidden[i] = hidden[p] || folded.contains(&tree[p].id);
        }
    }
    // Parents come before their children, so one backward pass adds every subtree up.
    for i in (0..tree.len()).rev() {
        if let Some(p) = tree[i].parent.map(|p| p as usize).filter(|&p| p < i) {
            descendants[p] += descendants[i] + 1;
        }
    }
    let shown = (0..tree.len()).filter(|&i| !hidden[i]).collect();
    (shown, descendants)
}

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
        BanView::Barrier { from, to, t } => format!("R{name} ∉ barrier {from}…{to} @…{t}"),
        BanView::Before { cell, t } => format!("R{name} ∉ {cell} @0…{t}"),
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

/// A node box's size and where its lines of text go, in drawing units.
const BOX_HEIGHT: f64 = 1.0;
/// From one row's box centres to the next row's: room for the edges between.
const ROW_PITCH: f64 = 1.7;
/// The least room between two boxes of a row.
const BOX_GAP: f64 = 0.35;
/// The font sizes of a box's two lines, as the stylesheet sets them (`.ct-constraint`,
/// `.ct-head`): a box is made wide enough for its text at these sizes.
const LABEL_SIZE: f64 = 0.26;
const HEAD_SIZE: f64 = 0.32;
/// A character's width as a share of the font size (a generous average for Inter).
const CHAR_WIDTH: f64 = 0.6;

/// The first line of a node's box: its id and its cost.
fn head_text(n: &CtNode) -> String {
    format!("#{} · {}", n.id, n.cost)
}

/// A box wide enough for its two lines of text.
fn box_width(n: &CtNode) -> f64 {
    let chars = |s: &str, size: f64| s.chars().count() as f64 * size * CHAR_WIDTH;
    (chars(&head_text(n), HEAD_SIZE).max(chars(&n.constraint, LABEL_SIZE)) + 0.4).max(1.4)
}

#[function_component]
pub fn CtTree(props: &CtTreeProps) -> Html {
    let nodes = &props.tree[..];
    let scroller = use_node_ref();
    let zoom = use_state(|| 1.0f64);
    let folded = use_state(BTreeSet::<u32>::new);
    let drawing = {
        let (tree, folded) = (props.tree.clone(), (*folded).clone());
        use_memo((tree, folded), |(tree, folded)| Drawing::new(tree, folded))
    };
    // The boxes are drawn REVEAL_PER_FRAME at a time, one batch per animation frame, so a
    // tree that arrives whole (the worker's first 160 nodes) is never drawn in one frame; a
    // small tree is drawn at once.
    let revealed = use_state(|| REVEAL_PER_FRAME);
    // A new search (the tree shrinks back to its root) starts with nothing folded, and is
    // drawn batch by batch again.
    {
        let (folded, revealed, previous) =
            (folded.clone(), revealed.clone(), use_mut_ref(|| 0usize));
        use_effect_with(props.total, move |&total| {
            if total < *previous.borrow() {
                folded.set(BTreeSet::new());
                revealed.set(REVEAL_PER_FRAME);
            }
            *previous.borrow_mut() = total;
        });
    }
    let drawn = drawing.shown.len().min(*revealed);
    {
        let (revealed, next_frame) = (revealed.clone(), use_mut_ref(|| None));
        use_effect_with((drawn, drawing.shown.len()), move |&(drawn, total)| {
            *next_frame.borrow_mut() = (drawn < total).then(|| {
                gloo_render::request_animation_frame(move |_| {
                    revealed.set(drawn + REVEAL_PER_FRAME)
                })
            });
        });
    }
    let layout = &drawing.layout;
    let centre = |k: usize| node_centre(layout, k);
    // Follow the node being expanded: scroll it into the middle of the box when it is not
    // in view (a picked node is left where the user put it).
    {
        let (scroller, layout_now) = (scroller.clone(), layout.clone());
        // A node past the drawn part of the tree (or none yet): show the root rather than
        // an empty corner of the drawing.
        let at = (!layout_now.x.is_empty()).then(|| {
            props
                .expanded
                .and_then(|id| drawing.position.get(id as usize).copied().flatten())
                .unwrap_or(0)
        });
        use_effect_with((at, layout_now.width, layout_now.rows, *zoom), move |_| {
            if let (Some(k), Some(el)) = (at, scroller.cast::<web_sys::Element>()) {
                follow(&el, node_centre(&layout_now, k), layout_now.width);
            }
        });
    }
    if nodes.is_empty() {
        return html! {};
    }
    let height = layout.rows as f64 * ROW_PITCH + 0.45;
    let view_box = format!("0 0 {} {}", fmt(layout.width), fmt(height));
    let shown = props.picked.or(props.expanded);
    let px = PX_PER_UNIT * *zoom;
    let zoom_by = |factor: f64| {
        let zoom = zoom.clone();
        Callback::from(move |_: MouseEvent| {
            zoom.set((*zoom * factor).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1))
        })
    };
    // Fit scales by what the drawing measures on screen, so a zoom the page adds (presentation
    // mode) is allowed for.
    let fit = {
        let (zoom, scroller) = (zoom.clone(), scroller.clone());
        Callback::from(move |_: MouseEvent| {
            let Some(el) = scroller.cast::<web_sys::Element>() else {
                return;
            };
            let Some(drawn) = el
                .first_element_child()
                .map(|svg| svg.get_bounding_client_rect())
            else {
                return;
            };
            let across = el.client_width() as f64 / drawn.width();
            let down = el.client_height() as f64 / drawn.height();
            let scale = across.min(down);
            if scale.is_finite() && scale > 0.0 {
                zoom.set((*zoom * scale).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1));
            }
        })
    };
    let pan = use_pan(&scroller);
    let fold = {
        let folded = folded.clone();
        Callback::from(move |id: u32| {
            let mut next = (*folded).clone();
            if !next.remove(&id) {
                next.insert(id);
            }
            folded.set(next);
        })
    };
    html! {
        <div class="ct-tree-wrap">
        <div class="ct-zoom" role="group" aria-label="Zoom the tree">
            <button class="small" data-cmd="ct-zoom-out" aria-label="Zoom out" onclick={zoom_by(1.0 / ZOOM_STEP)}>{ "−" }</button>
            <span class="zoom-value" data-zoom={format!("{:.3}", *zoom)}>{ format!("{:.0} %", *zoom * 100.0) }</span>
            <button class="small" data-cmd="ct-zoom-in" aria-label="Zoom in" onclick={zoom_by(ZOOM_STEP)}>{ "+" }</button>
            <button class="small" data-cmd="ct-fit" title="the whole drawn tree in the box" onclick={fit}>{ "Fit" }</button>
            if !folded.is_empty() {
                <button class="small" data-cmd="ct-unfold" onclick={{
                    let folded = folded.clone();
                    Callback::from(move |_: MouseEvent| folded.set(BTreeSet::new()))
                }}>{ "Unfold all" }</button>
            }
        </div>
        <div class="ct-tree" ref={scroller} onpointerdown={pan.down} onpointermove={pan.moved}
             onpointerup={pan.up.clone()} onpointercancel={pan.up}>
            <svg viewBox={view_box} role="group" aria-label="Constraint tree"
                 width={fmt(layout.width * px)} height={fmt(height * px)}>
                // Edges, boxes and fold buttons each in a group of their own: a group's
                // children are one keyed list, so a tree that grows adds elements and moves
                // none (in one list, the growing edges shifted every box to a new place,
                // and yew made each box again).
                <g class="ct-edges">
                { for drawing.parents[..drawn].iter().enumerate().filter_map(|(k, parent)| {
                    let parent = (*parent)?;
                    let ((x1, y1), (x2, y2)) = (centre(parent), centre(k));
                    Some(html! {
                        <line key={nodes[drawing.shown[k]].id} class="ct-edge" data-from={nodes[drawing.shown[parent]].id.to_string()}
                              data-to={nodes[drawing.shown[k]].id.to_string()}
                              x1={fmt(x1)} y1={fmt(y1 + BOX_HEIGHT / 2.0)} x2={fmt(x2)} y2={fmt(y2 - BOX_HEIGHT / 2.0)} />
                    })
                }) }
                </g>
                <g class="ct-nodes">
                { for drawing.shown[..drawn].iter().enumerate().map(|(k, &i)| {
                    let n = &nodes[i];
                    let (x, y) = centre(k);
                    html! {
                        <NodeBox key={n.id} node={n.clone()} {x} {y} width={drawing.widths[k]}
                                 standing={Standing {
                                     shown: shown == Some(n.id),
                                     expanded: props.expanded == Some(n.id),
                                     solution: props.solution == Some(n.id),
                                     focal: props.focal.contains(&n.id),
                                 }}
                                 on_pick={props.on_pick.clone()} />
                    }
                }) }
                </g>
                <g class="ct-folds">
                { for drawing.shown[..drawn].iter().enumerate().filter(|&(_, &i)| drawing.descendants[i] > 0).map(|(k, &i)| {
                    fold_button(nodes[i].id, drawing.descendants[i], folded.contains(&nodes[i].id), centre(k), &fold)
                }) }
                </g>
            </svg>
        </div>
            <p class="note ct-legend">
                { "Box: #node · cost (the robots' path lengths summed); under it, the constraint that made it: \
                   “R2 ∉ (4, 6) @13” = robot 2 may not be at (4, 6) at time 13 (→: a move). \
                   Lower bound: no plan below a node costs less. " }
                <span class="ct-legend-solution">{ "Green: the solution." }</span>
            </p>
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

/// The pointer handlers that pan a scroll box by dragging it.
struct Pan {
    down: Callback<PointerEvent>,
    moved: Callback<PointerEvent>,
    up: Callback<PointerEvent>,
}

/// Where a drag began: the pointer, its position and the box's scroll offsets then, and
/// whether it has moved far enough to be a pan (rather than a click on a node).
struct Drag {
    pointer: i32,
    from: (i32, i32),
    scrolled: (i32, i32),
    panning: bool,
}

/// Pointer travel (px) after which a press is a pan, not a click.
const PAN_SLOP_PX: i32 = 4;

/// Dragging the box pans it. Once a press moves, the box captures the pointer, so the
/// release is not a click on the node where the drag began.
#[hook]
fn use_pan(scroller: &NodeRef) -> Pan {
    let drag = use_mut_ref(|| None::<Drag>);
    let down = {
        let (drag, scroller) = (drag.clone(), scroller.clone());
        Callback::from(move |e: PointerEvent| {
            let Some(el) = scroller.cast::<web_sys::Element>() else {
                return;
            };
            if e.button() == 0 {
                *drag.borrow_mut() = Some(Drag {
                    pointer: e.pointer_id(),
                    from: (e.client_x(), e.client_y()),
                    scrolled: (el.scroll_left(), el.scroll_top()),
                    panning: false,
                });
            }
        })
    };
    let moved = {
        let (drag, scroller) = (drag.clone(), scroller.clone());
        Callback::from(move |e: PointerEvent| {
            let mut drag = drag.borrow_mut();
            let (Some(d), Some(el)) = (drag.as_mut(), scroller.cast::<web_sys::Element>()) else {
                return;
            };
            let (dx, dy) = (e.client_x() - d.from.0, e.client_y() - d.from.1);
            if !d.panning && dx.abs().max(dy.abs()) > PAN_SLOP_PX {
                d.panning = true;
                let _ = el.set_pointer_capture(d.pointer);
                let _ = el.class_list().add_1("panning");
            }
            if d.panning {
                el.set_scroll_left(d.scrolled.0 - dx);
                el.set_scroll_top(d.scrolled.1 - dy);
            }
        })
    };
    let up = {
        let scroller = scroller.clone();
        Callback::from(move |_: PointerEvent| {
            if drag.borrow_mut().take().is_some_and(|d| d.panning) {
                if let Some(el) = scroller.cast::<web_sys::Element>() {
                    let _ = el.class_list().remove_1("panning");
                }
            }
        })
    };
    Pan { down, moved, up }
}

/// Where the box of the drawn node at position `k` is centred, in layout units.
fn node_centre(layout: &TreeLayout, k: usize) -> (f64, f64) {
    (layout.x[k], layout.depth[k] as f64 * ROW_PITCH + 0.7)
}

/// Scrolls `el` so that the point (`x`, `y`) of its tree (in layout units; the tree is
/// `tree_width` units wide) is in the middle, unless it is already well inside the visible
/// part.
fn follow(el: &web_sys::Element, (x, y): (f64, f64), tree_width: f64) {
    // Pixels per layout unit as drawn: PX_PER_UNIT, or more where the page zooms the tree
    // (presentation mode).
    let px = el
        .first_element_child()
        .map(|svg| svg.get_bounding_client_rect().width() / tree_width)
        .filter(|px| px.is_finite() && *px > 0.0)
        .unwrap_or(PX_PER_UNIT);
    let margin = 2.0 * px;
    let axis = |at: f64, scrolled: i32, size: i32| {
        let (scrolled, size) = (scrolled as f64, size as f64);
        let inside = at - margin >= scrolled && at + margin <= scrolled + size;
        (!inside).then(|| (at - size / 2.0).max(0.0) as i32)
    };
    if let Some(left) = axis(x * px, el.scroll_left(), el.client_width()) {
        el.set_scroll_left(left);
    }
    if let Some(top) = axis(y * px, el.scroll_top(), el.client_height()) {
        el.set_scroll_top(top);
    }
}

/// The small round button under a split node that hides its `hidden` descendants, or shows
/// them again when `folded`.
fn fold_button(
    id: u32,
    hidden: usize,
    folded: bool,
    (x, y): (f64, f64),
    fold: &Callback<u32>,
) -> Html {
    let cy = y + BOX_HEIGHT / 2.0 + 0.17;
    let onclick = fold.reform(move |e: MouseEvent| {
        e.stop_propagation();
        id
    });
    let onkeydown = {
        let fold = fold.clone();
        Callback::from(move |e: KeyboardEvent| {
            if e.key() == "Enter" || e.key() == " " {
                e.prevent_default();
                e.stop_propagation();
                fold.emit(id);
            }
        })
    };
    let label = if folded {
        format!("show the {hidden} nodes below node {id}")
    } else {
        format!("hide the {hidden} nodes below node {id}")
    };
    html! {
        <g key={id} class={classes!("ct-fold", folded.then_some("folded"))} data-node={id.to_string()}
           data-hidden={hidden.to_string()} role="button" tabindex="0" aria-label={label.clone()}
           {onclick} {onkeydown} transform={format!("translate({} {})", fmt(x), fmt(cy))}>
            <title>{ label }</title>
            <circle r="0.16" />
            <text dy="0.33em">{ if folded { "+" } else { "−" } }</text>
            if folded {
                <text class="ct-hidden-count" x="0.22" dy="0.33em">{ format!("{hidden}") }</text>
            }
        </g>
    }
}

/// How a node box stands: what its face shows besides the node itself.
#[derive(Clone, Copy, PartialEq)]
struct Standing {
    shown: bool,
    expanded: bool,
    solution: bool,
    focal: bool,
}

#[derive(Properties)]
struct NodeBoxProps {
    node: CtNode,
    /// The box's centre and width, in layout units.
    x: f64,
    y: f64,
    width: f64,
    standing: Standing,
    on_pick: Callback<u32>,
}

/// `on_pick` is left out: the page hands a new callback down on every render, and every one
/// of them picks the node. Comparing it would redraw all the boxes whenever one changes.
impl PartialEq for NodeBoxProps {
    fn eq(&self, other: &Self) -> bool {
        (&self.node, self.x, self.y, self.width, self.standing)
            == (&other.node, other.x, other.y, other.width, other.standing)
    }
}

/// One node's box: id and cost, the constraint that made it, and how it stands (expanded
/// last, shown, the solution, on the focal list; the colours are the stylesheet's, by
/// class). Clicked, or Enter / Space when focused, it is picked. A component placed by one
/// `transform`, its face another: when the tidy layout moves boxes as the tree grows, a moved
/// box changes one attribute and its face is not redrawn.
#[function_component]
fn NodeBox(props: &NodeBoxProps) -> Html {
    let n = &props.node;
    let id = n.id;
    let Standing {
        shown,
        expanded,
        solution,
        focal,
    } = props.standing;
    let onclick = props.on_pick.reform(move |_: MouseEvent| id);
    let onkeydown = {
        let on_pick = props.on_pick.clone();
        Callback::from(move |e: KeyboardEvent| {
            if e.key() == "Enter" || e.key() == " " {
                e.prevent_default();
                e.stop_propagation();
                on_pick.emit(id);
            }
        })
    };
    let label = format!(
        "{}{}",
        n.title,
        if solution { " (the solution)" } else { "" }
    );
    html! {
        <g class={classes!("ct-node", expanded.then_some("expanded"), shown.then_some("shown"),
                           n.split.then_some("split"), focal.then_some("focal"), solution.then_some("solution"))}
           data-node={id.to_string()} data-cost={n.cost.to_string()} {onclick} {onkeydown}
           tabindex="0" role="button" aria-label={label}
           transform={format!("translate({} {})", fmt(props.x), fmt(props.y))}>
            <NodeFace node={n.clone()} width={props.width} {solution} />
        </g>
    }
}

#[derive(Properties, PartialEq)]
struct NodeFaceProps {
    node: CtNode,
    width: f64,
    solution: bool,
}

/// A node box's face, centred on (0, 0): the box, the id and cost, the constraint.
#[function_component]
fn NodeFace(props: &NodeFaceProps) -> Html {
    let (n, width) = (&props.node, props.width);
    html! {
        <>
            <title>{ n.title.clone() }</title>
            <rect x={fmt(-width / 2.0)} y={fmt(-BOX_HEIGHT / 2.0)} width={fmt(width)} height={fmt(BOX_HEIGHT)} rx="0.15" />
            <text class="ct-head" y="-0.08">{ head_text(n) }{ if props.solution { " ✓" } else { "" } }</text>
            if n.parent.is_some() {
                <text class="ct-constraint" y="0.3">{ n.constraint.clone() }</text>
            }
        </>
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
