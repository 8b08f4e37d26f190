//! CBS's constraint tree, drawn on a canvas ([`canvas`]) as a tidy tree (children under
//! their parent, no overlapping boxes, no crossing edges): each box with the node's id, its
//! cost (sum of costs) and the constraint that made it, the node expanded last ringed (and
//! followed by the view), the picked node filled, the solution green, EECBS's focal list
//! dashed. Click a node, or move the keyboard cursor to it (arrow keys) and press Enter, to
//! show its paths on the grid with its conflict marked and list its conflict and
//! constraints ([`NodeDetails`]). Big trees zoom (−, +, Fit, Ctrl+wheel), pan (drag, wheel)
//! and fold: the disc under a split node hides its subtree and shows it again. The tree
//! takes plain [`CtNode`]s, so grid CBS and continuous CBS (CBS-RRT / CBS-RRT*) draw the same
//! tree.

mod canvas;
mod details;
mod input;
#[cfg(test)]
mod tests;

pub use details::{ban_text, conflict_text, NodeDetails};

use crate::components::widgets::canvas::{use_measured, Measured};
use canvas::{draw, Drawn, Hit, Marks, Scene, Towards, View, BOX_HEIGHT};
use input::{use_geometry_report, use_pointer, use_wheel};
use planlab::scenario::Scenario;
use planlab::search::watch::TreeNode;
use std::collections::BTreeSet;
use std::rc::Rc;
use web_sys::HtmlCanvasElement;
use yew::prelude::*;

/// One constraint-tree node as drawn, whatever the search: ids are indices into the node
/// list, and a parent comes before its children.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CtNode {
    pub id: u32,
    pub parent: Option<u32>,
    /// Written in the node's box.
    pub cost: u64,
    /// Written in the node's box under its cost: the constraint that made this node.
    pub constraint: String,
    /// The node in a few words ("node 4: cost 12, 2 conflicts"), announced when the
    /// keyboard cursor reaches it.
    pub title: String,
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
                "node {}: cost {}, {} conflict{}",
                n.view.id,
                n.view.cost,
                n.view.conflicts,
                if n.view.conflicts == 1 { "" } else { "s" }
            ),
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

/// Drawing scale: 40 px per unit keeps a box's text readable on a projector; a wide tree
/// pans (and follows the node being expanded) rather than shrinking.
const PX_PER_UNIT: f64 = 40.0;

/// Focal-list entries named below the tree.
const FOCAL_LISTED: usize = 12;

/// Zoom steps of the − and + buttons, and the range zooming (and Fit) keeps to: small
/// enough that Fit shows a thousand-node tree whole (as boxes without text).
const ZOOM_STEP: f64 = 1.25;
const ZOOM_RANGE: (f64, f64) = (0.01, 3.0);

/// Room (layout units) kept around the node the view follows.
const FOLLOW_MARGIN: f64 = 2.0;

/// Pointer travel (px) after which a press is a pan, not a click.
const PAN_SLOP_PX: f64 = 4.0;

/// The tree as drawn on the canvas, and the keys it answers while focused.
const KEYS_HELP: &str = "Arrow keys move between nodes (up: parent, down: first child, \
                         left and right: the row), Enter or Space shows the node, minus folds \
                         its subtree and plus unfolds it, Home goes to the root.";

#[function_component]
pub fn CtTree(props: &CtTreeProps) -> Html {
    let canvas = use_node_ref();
    let Measured { size, page_scale } = use_measured(&canvas, Some("--ct-scale"));
    {
        let canvas = canvas.clone();
        use_effect_with((), move |_| {
            if let Some(el) = canvas.cast::<HtmlCanvasElement>() {
                canvas::find_fonts(&el);
            }
        });
    }
    let zoom = use_state(|| 1.0f64);
    let folded = use_state(BTreeSet::<u32>::new);
    // The layout point at the canvas's top-left (`None` until the view is first placed): a
    // ref, so panning and following the search change it without a render of their own.
    let origin = use_mut_ref(|| None::<(f64, f64)>);
    let redraw = use_force_update();
    // What the view last followed: the node expanded, the keyboard cursor, the canvas size.
    let followed = use_mut_ref(|| None::<(Option<u32>, Option<u32>, (f64, f64))>);
    // The keyboard cursor, and whether the canvas has focus (the cursor is ringed then).
    let cursor = use_state(|| None::<u32>);
    let focused = use_state(|| false);
    let drawn = use_mut_ref(Drawn::default);
    let scene = {
        let (tree, folded) = (props.tree.clone(), (*folded).clone());
        use_memo((tree, folded), |(tree, folded)| Scene::new(tree, folded))
    };
    // A new search (the tree shrinks back to its root) starts unfolded, placed afresh.
    {
        let (folded, origin, followed, cursor) = (
            folded.clone(),
            origin.clone(),
            followed.clone(),
            cursor.clone(),
        );
        let previous = use_mut_ref(|| 0usize);
        use_effect_with(props.total, move |&total| {
            if total < *previous.borrow() {
                origin.replace(None);
                followed.replace(None);
                folded.set(BTreeSet::new());
                cursor.set(None);
            }
            *previous.borrow_mut() = total;
        });
    }
    let scale = PX_PER_UNIT * *zoom * page_scale;
    let mut view = View {
        origin: origin.borrow().unwrap_or((
            (scene.width - size.0 / scale) / 2.0,
            -canvas::top_room(size) / scale,
        )),
        scale,
    };
    // Follow the node being expanded (the root before any), or the keyboard cursor when it
    // moved: the view moves to it when it is out of view. Done here rather than in an
    // effect, so following costs no second render and no second painting.
    let now = (props.expanded, *cursor, size);
    if size.0 > 0.0 && *followed.borrow() != Some(now) {
        let before = followed.replace(Some(now));
        let cursor_moved = cursor.is_some() && before.is_some_and(|(_, c, _)| c != *cursor);
        let id = if cursor_moved {
            *cursor
        } else {
            props.expanded
        };
        let at = id
            .and_then(|id| scene.find(id))
            .or((!scene.nodes.is_empty()).then_some(0));
        if let Some(k) = at {
            let node = &scene.nodes[k];
            // The search's node is kept well inside; a node the user moved to or clicked
            // need only be wholly in view, so a click near the edge does not move the tree.
            let margin = if cursor_moved {
                node.width.max(BOX_HEIGHT) / 2.0 + 0.2
            } else {
                FOLLOW_MARGIN
            };
            view = view.showing(&scene, (node.x, node.y), margin, size);
        }
        origin.replace(Some(view.origin));
    }
    // Paint after every render (not while the canvas is hidden), and keep what was drawn
    // for clicks and `ctGeometry()`.
    {
        let (canvas, drawn, scene, tree) = (
            canvas.clone(),
            drawn.clone(),
            scene.clone(),
            props.tree.clone(),
        );
        let keyboard = *focused
            && canvas
                .cast::<web_sys::Element>()
                .is_some_and(|el| el.matches(":focus-visible").unwrap_or(false));
        let marks = Marks {
            expanded: props.expanded,
            shown: props.picked.or(props.expanded),
            solution: props.solution,
            focal: props.focal.to_vec(),
            ring: (*cursor).filter(|_| keyboard),
        };
        use_effect(move || match canvas.cast::<HtmlCanvasElement>() {
            Some(el) if size.0 > 0.0 && size.1 > 0.0 => {
                *drawn.borrow_mut() = draw(&el, size, &tree, &scene, &view, &marks);
            }
            _ => {}
        });
    }
    use_geometry_report(&canvas, &drawn);
    // Panning moves the origin and paints again.
    let pan_to = {
        let (origin, redraw) = (origin.clone(), redraw.clone());
        Callback::from(move |to: (f64, f64)| {
            origin.replace(Some(to));
            redraw.force_update();
        })
    };
    use_wheel(&canvas, view, &zoom, &pan_to);
    let pointer = use_pointer(&canvas, view, &drawn, pan_to.clone(), {
        let (on_pick, cursor, folded) = (props.on_pick.clone(), cursor.clone(), folded.clone());
        Callback::from(move |hit: Hit| match hit {
            Hit::Node(id) => {
                cursor.set(Some(id));
                on_pick.emit(id);
            }
            Hit::Fold(id) => folded.set(toggled(&folded, id)),
        })
    });
    let onkeydown = {
        let (scene, cursor, folded, on_pick) = (
            scene.clone(),
            cursor.clone(),
            folded.clone(),
            props.on_pick.clone(),
        );
        let at = cursor
            .or(props.picked)
            .or(props.expanded)
            .and_then(|id| scene.find(id))
            .unwrap_or(0);
        Callback::from(move |e: KeyboardEvent| {
            let Some(here) = scene.nodes.get(at) else {
                return;
            };
            let go = |towards| scene.step(at, towards).map(|k| scene.nodes[k].id);
            let (moved, acted) = match e.key().as_str() {
                "ArrowUp" => (go(Towards::Parent), true),
                "ArrowDown" => (go(Towards::Child), true),
                "ArrowLeft" => (go(Towards::Left), true),
                "ArrowRight" => (go(Towards::Right), true),
                "Home" => (scene.nodes.first().map(|n| n.id), true),
                "Enter" | " " => {
                    on_pick.emit(here.id);
                    (Some(here.id), true)
                }
                "-" if here.below > 0 && !here.folded => {
                    folded.set(toggled(&folded, here.id));
                    (Some(here.id), true)
                }
                "+" | "=" if here.folded => {
                    folded.set(toggled(&folded, here.id));
                    (Some(here.id), true)
                }
                _ => (None, false),
            };
            if acted {
                // The tree's keys are its own: not the page's playback or editing keys.
                e.prevent_default();
                e.stop_propagation();
                cursor.set(moved.or(Some(here.id)));
            }
        })
    };
    let (onfocus, onblur) = {
        let (focused, cursor) = (focused.clone(), cursor.clone());
        let start = props.picked.or(props.expanded).or(Some(0));
        let blurred = focused.clone();
        (
            Callback::from(move |_: FocusEvent| {
                focused.set(true);
                if cursor.is_none() {
                    cursor.set(start);
                }
            }),
            Callback::from(move |_: FocusEvent| blurred.set(false)),
        )
    };
    // Zooming keeps the middle of the canvas where it is.
    let zoom_with = |next: fn(f64) -> f64| {
        let (zoom, origin, ratio) = (zoom.clone(), origin.clone(), view.scale / *zoom);
        Callback::from(move |_: MouseEvent| {
            let next = next(*zoom).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
            let middle = (size.0 / 2.0, size.1 / 2.0);
            origin.replace(Some(view.zoomed(next * ratio, middle).origin));
            zoom.set(next);
        })
    };
    let fit = {
        let (zoom, origin, scene, ratio) = (
            zoom.clone(),
            origin.clone(),
            scene.clone(),
            view.scale / *zoom,
        );
        Callback::from(move |_: MouseEvent| {
            let range = (ZOOM_RANGE.0 * ratio, ZOOM_RANGE.1 * ratio);
            let fitted = View::fitting(&scene, size, range);
            origin.replace(Some(fitted.origin));
            zoom.set(fitted.scale / ratio);
        })
    };
    let announced = cursor
        .and_then(|id| scene.find(id))
        .map(|k| {
            let n = &props.tree[scene.nodes[k].index];
            let solution = if props.solution == Some(n.id) {
                " (the solution)"
            } else {
                ""
            };
            format!("{}{solution}. {}", n.title, n.constraint)
        })
        .unwrap_or_default();
    // As high as the tree at this zoom, with the zoom buttons' band above it.
    let natural = format!(
        "--ct-natural: {:.0}px",
        scene.height * scale + canvas::TOP_ROOM_PX + 2.0
    );
    html! {
        <div class="ct-tree-wrap">
        if !scene.nodes.is_empty() {
            <div class="ct-zoom" role="group" aria-label="Zoom the tree">
                <button class="small" data-cmd="ct-zoom-out" aria-label="Zoom out" onclick={zoom_with(|z| z / ZOOM_STEP)}>{ "−" }</button>
                <button class="small zoom-value" data-cmd="ct-zoom-reset" data-zoom={format!("{:.3}", *zoom)}
                        title="back to 100 %" onclick={zoom_with(|_| 1.0)}>{ format!("{:.0} %", *zoom * 100.0) }</button>
                <button class="small" data-cmd="ct-zoom-in" aria-label="Zoom in" onclick={zoom_with(|z| z * ZOOM_STEP)}>{ "+" }</button>
                <button class="small" data-cmd="ct-fit" title="the whole tree in the box" onclick={fit}>{ "Fit" }</button>
                if !folded.is_empty() {
                    <button class="small" data-cmd="ct-unfold" onclick={{
                        let folded = folded.clone();
                        Callback::from(move |_: MouseEvent| folded.set(BTreeSet::new()))
                    }}>{ "Unfold all" }</button>
                }
            </div>
        }
        <div class="ct-tree" style={natural}>
            <canvas ref={canvas} tabindex="0" role="application" aria-roledescription="constraint tree"
                    aria-label={format!("Constraint tree, {} nodes drawn. {KEYS_HELP}", scene.nodes.len())}
                    data-drawn={scene.nodes.len().to_string()} data-cursor={cursor.map(|id| id.to_string())}
                    onpointerdown={pointer.down} onpointermove={pointer.moved}
                    onpointerup={pointer.up} onpointercancel={pointer.cancel}
                    {onkeydown} {onfocus} {onblur} />
            <p class="visually-hidden" aria-live="polite">{ announced }</p>
            if scene.nodes.is_empty() {
                <p class="ct-empty">{ "No tree yet: Step expands the root, Run grows the whole tree." }</p>
            }
        </div>
            <p class="note ct-legend">
                { "Box: #node · cost (the robots' path lengths summed); under it, the constraint that made it: \
                   “R2 ∉ (4, 6) @13” = robot 2 may not be at (4, 6) at time 13 (→: a move). \
                   Lower bound: no plan below a node costs less. " }
                <span class="ct-legend-solution">{ "Green: the solution." }</span>
                { " Drag to pan, Ctrl+wheel to zoom." }
            </p>
            if !props.focal.is_empty() {
                <p class="note focal-list" data-focal={props.focal.len().to_string()}>
                    { format!("focal list ({} nodes, dashed; best first): {}{}", props.focal.len(),
                        props.focal.iter().take(FOCAL_LISTED).map(|id| format!("#{id}")).collect::<Vec<_>>().join(" "),
                        if props.focal.len() > FOCAL_LISTED { " …" } else { "" }) }
                </p>
            }
            if props.total > props.tree.len() {
                <p class="note">{ format!("the first {} nodes are drawn; {} more are not", props.tree.len(), props.total - props.tree.len()) }</p>
            }
        </div>
    }
}

/// `folded` with node `id` folded if it was not, unfolded if it was.
fn toggled(folded: &BTreeSet<u32>, id: u32) -> BTreeSet<u32> {
    let mut next = folded.clone();
    if !next.remove(&id) {
        next.insert(id);
    }
    next
}
