//! The constraint tree's picture, drawn on a canvas: a tree of a thousand nodes is one
//! element, so growing it costs the page a redraw (a few milliseconds), not thousands of SVG
//! elements to create and lay out.
//!
//! [`Scene`] is what is drawn, in layout units: the nodes not folded away, placed by the
//! tidy layout ([`tidy_layout`]). [`View`] maps layout units to the canvas's CSS pixels (a
//! pan and a scale). [`draw`] paints the scene and returns [`Drawn`]: every box, edge and fold
//! button where it went on the canvas, which is what clicks are tested against ([`hit`]) and
//! what `ctGeometry()` on the canvas reports to the end-to-end tests.

use crate::components::ct_tree::CtNode;
use crate::components::widgets::canvas::{context, fresh_context};
use crate::tree_layout::tidy_layout;
use serde::Serialize;
use std::collections::BTreeSet;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

/// A node box's height, in layout units (its width is made to fit its text).
pub const BOX_HEIGHT: f64 = 1.0;
/// From one row's box centres to the next row's: room for the edges between.
const ROW_PITCH: f64 = 1.7;
/// Where the first row's centres are: half a box and a margin below the top.
const TOP: f64 = 0.7;
/// The least room between two boxes of a row.
const BOX_GAP: f64 = 0.35;
/// The font sizes of a box's two lines (cost, constraint) and of a fold button's sign.
const HEAD_SIZE: f64 = 0.32;
const LABEL_SIZE: f64 = 0.26;
/// A character's width as a share of the font size: a generous average for Inter, so a
/// box is a little wider than its text; the text is also drawn no wider than its box.
const CHAR_WIDTH: f64 = 0.6;
/// Room left and right of the text inside a box.
pub const BOX_PADDING: f64 = 0.2;
/// A fold button's radius, and how far below its node's box its centre is.
const FOLD_RADIUS: f64 = 0.16;
const FOLD_DROP: f64 = BOX_HEIGHT / 2.0 + 0.17;
/// Below this many pixels a box's text could not be read: the boxes are drawn without it.
const LEGIBLE_PX: f64 = 4.5;
const FONT: &str = "Inter, 'Segoe UI', system-ui, sans-serif";

/// The stylesheet's colours (static/style.css): edges, boxes, marks, keyboard focus.
const EDGE: &str = "#9aa3af";
const BOX_FILL: &str = "#ffffff";
const ACCENT: &str = "#1d5f86";
const HEAD_INK: &str = "#1f2630";
const LABEL_INK: &str = "#4b5563";
const SOLUTION_FILL: &str = "#dcfce7";
const SOLUTION_STROKE: &str = "#15803d";
const EXPANDED_STROKE: &str = "#c2410c";
const FOCUS: &str = "#1a73e8";

/// The first line of a node's box: its id and its cost.
fn head_text(n: &CtNode) -> String {
    format!("#{} · {}", n.id, n.cost)
}

/// One drawn node, in layout units.
#[derive(Clone, Debug, PartialEq)]
pub struct Placed {
    /// Index into the tree's node list.
    pub index: usize,
    pub id: u32,
    /// The parent's position in [`Scene::nodes`].
    pub parent: Option<usize>,
    /// The box's centre and width.
    pub x: f64,
    pub y: f64,
    pub width: f64,
    pub depth: usize,
    /// How many descendants the node has in the whole tree (what folding it hides).
    pub below: usize,
    pub folded: bool,
}

/// What is drawn of a tree with some subtrees folded away: the nodes in tree order
/// (parents first), placed by the tidy layout.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub nodes: Vec<Placed>,
    /// The drawing's extent, from (0, 0).
    pub width: f64,
    pub height: f64,
}

impl Scene {
    pub fn new(tree: &[CtNode], folded: &BTreeSet<u32>) -> Scene {
        let parent_of = |i: usize| tree[i].parent.map(|p| p as usize).filter(|&p| p < i);
        let mut hidden = vec![false; tree.len()];
        let mut below = vec![0usize; tree.len()];
        for i in 0..tree.len() {
            if let Some(p) = parent_of(i) {
                hidden[i] = hidden[p] || folded.contains(&tree[p].id);
            }
        }
        // Parents come before their children, so one backward pass adds every subtree up.
        for i in (0..tree.len()).rev() {
            if let Some(p) = parent_of(i) {
                below[p] += below[i] + 1;
            }
        }
        let shown: Vec<usize> = (0..tree.len()).filter(|&i| !hidden[i]).collect();
        let mut position = vec![None; tree.len()];
        for (k, &i) in shown.iter().enumerate() {
            position[i] = Some(k);
        }
        let parents: Vec<Option<usize>> = shown
            .iter()
            .map(|&i| parent_of(i).and_then(|p| position[p]))
            .collect();
        let widths: Vec<f64> = shown.iter().map(|&i| box_width(&tree[i])).collect();
        let layout = tidy_layout(&parents, &widths, BOX_GAP);
        let nodes = shown
            .iter()
            .enumerate()
            .map(|(k, &i)| Placed {
                index: i,
                id: tree[i].id,
                parent: parents[k],
                x: layout.x[k],
                y: layout.depth[k] as f64 * ROW_PITCH + TOP,
                width: widths[k],
                depth: layout.depth[k],
                below: below[i],
                folded: folded.contains(&tree[i].id),
            })
            .collect();
        Scene {
            nodes,
            width: layout.width,
            height: layout.rows as f64 * ROW_PITCH + 0.45,
        }
    }

    /// Where node `id` is in [`Scene::nodes`], if it is drawn.
    pub fn find(&self, id: u32) -> Option<usize> {
        self.nodes.iter().position(|n| n.id == id)
    }

    /// The node a key moves the keyboard cursor to from the node at `k`: its parent (Up),
    /// its first child (Down), its neighbour in the row (Left, Right).
    pub fn step(&self, k: usize, towards: Towards) -> Option<usize> {
        let here = &self.nodes[k];
        let row = || {
            self.nodes
                .iter()
                .enumerate()
                .filter(move |(_, n)| n.depth == here.depth)
        };
        match towards {
            Towards::Parent => here.parent,
            Towards::Child => self.nodes.iter().position(|n| n.parent == Some(k)),
            Towards::Left => row()
                .filter(|(_, n)| n.x < here.x)
                .max_by(|a, b| a.1.x.total_cmp(&b.1.x))
                .map(|(j, _)| j),
            Towards::Right => row()
                .filter(|(_, n)| n.x > here.x)
                .min_by(|a, b| a.1.x.total_cmp(&b.1.x))
                .map(|(j, _)| j),
        }
    }
}

/// Which way a key moves the keyboard cursor over the tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Towards {
    Parent,
    Child,
    Left,
    Right,
}

/// A box wide enough for its two lines of text.
fn box_width(n: &CtNode) -> f64 {
    let chars = |s: &str, size: f64| s.chars().count() as f64 * size * CHAR_WIDTH;
    let text = chars(&head_text(n), HEAD_SIZE).max(chars(&n.constraint, LABEL_SIZE));
    (text + 2.0 * BOX_PADDING).max(1.4)
}

/// How the scene is put on the canvas: the layout point at the canvas's top-left corner,
/// and CSS pixels per layout unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub origin: (f64, f64),
    pub scale: f64,
}

impl View {
    pub fn to_screen(self, (x, y): (f64, f64)) -> (f64, f64) {
        (
            (x - self.origin.0) * self.scale,
            (y - self.origin.1) * self.scale,
        )
    }

    pub fn to_layout(self, (x, y): (f64, f64)) -> (f64, f64) {
        (
            x / self.scale + self.origin.0,
            y / self.scale + self.origin.1,
        )
    }

    /// This view at another scale, with the canvas point `fixed` (CSS px) kept over the
    /// same layout point.
    pub fn zoomed(&self, scale: f64, fixed: (f64, f64)) -> View {
        let at = self.to_layout(fixed);
        View {
            origin: (at.0 - fixed.0 / scale, at.1 - fixed.1 / scale),
            scale,
        }
    }

    /// This view moved as little as needed to show the point (`x`, `y`) of the layout with
    /// `margin` units of room around it on a canvas of `size` CSS px: a scene that fits
    /// across is centred, one that fits down sits at the top, so it never sits in a corner.
    /// The band under the zoom buttons ([`TOP_ROOM_PX`]) is left out of view.
    pub fn showing(
        &self,
        scene: &Scene,
        (x, y): (f64, f64),
        margin: f64,
        size: (f64, f64),
    ) -> View {
        let axis = |at: f64, origin: f64, extent: f64, span: f64, centre_if_fits: bool| {
            let visible = span / self.scale;
            if extent <= visible {
                return if centre_if_fits {
                    (extent - visible) / 2.0
                } else {
                    0.0
                };
            }
            let room = margin.min(visible / 2.0);
            if at - room < origin || at + room > origin + visible {
                at - visible / 2.0
            } else {
                origin
            }
        };
        let top = top_room(size) / self.scale;
        View {
            origin: (
                axis(x, self.origin.0, scene.width, size.0, true),
                axis(
                    y,
                    self.origin.1 + top,
                    scene.height,
                    size.1 - top_room(size),
                    false,
                ) - top,
            ),
            scale: self.scale,
        }
    }

    /// The view that shows the whole scene below the zoom buttons' band, as large as fits
    /// (within `scales`), centred.
    pub fn fitting(scene: &Scene, size: (f64, f64), scales: (f64, f64)) -> View {
        let top = top_room(size);
        let scale = (size.0 / scene.width)
            .min((size.1 - top) / scene.height)
            .clamp(scales.0, scales.1);
        View {
            origin: (
                (scene.width - size.0 / scale) / 2.0,
                (scene.height - (size.1 - top) / scale) / 2.0 - top / scale,
            ),
            scale,
        }
    }
}

/// The band at the canvas's top that the zoom buttons cover (CSS px): no node is placed
/// under it when the view follows one or fits the tree. At most a third of a small canvas.
pub const TOP_ROOM_PX: f64 = 40.0;

/// [`TOP_ROOM_PX`] on a canvas of `size`.
pub fn top_room(size: (f64, f64)) -> f64 {
    TOP_ROOM_PX.min(size.1 / 3.0)
}

/// What a box shows besides the node itself.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Marks {
    pub expanded: Option<u32>,
    /// The node whose paths are on the grid (picked, else the one expanded last).
    pub shown: Option<u32>,
    pub solution: Option<u32>,
    pub focal: Vec<u32>,
    /// The keyboard cursor, when the tree has keyboard focus: ringed in the focus colour.
    pub ring: Option<u32>,
}

/// One box as drawn, in CSS px from the canvas's top-left corner.
#[derive(Clone, Debug, Serialize)]
pub struct DrawnBox {
    pub id: u32,
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
    pub head: String,
    pub constraint: String,
    /// The node's description, as the tooltip and the keyboard cursor's announcement give it.
    pub title: String,
    pub expanded: bool,
    pub shown: bool,
    pub solution: bool,
    pub focal: bool,
    pub ring: bool,
    /// Whether its text was written (it is not when the boxes are too small to read).
    pub text: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct DrawnEdge {
    pub from: u32,
    pub to: u32,
    pub x1: f64,
    pub y1: f64,
    pub x2: f64,
    pub y2: f64,
}

/// A fold button: the disc under a node with a subtree.
#[derive(Clone, Debug, Serialize)]
pub struct DrawnFold {
    pub node: u32,
    pub hidden: usize,
    pub folded: bool,
    pub x: f64,
    pub y: f64,
    pub r: f64,
}

/// Everything drawn, where it went: every node of the scene, in view or not.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Drawn {
    /// The canvas's size, CSS px.
    pub width: f64,
    pub height: f64,
    /// CSS px per layout unit.
    pub scale: f64,
    /// The two lines' font sizes, CSS px (the constraint line's text is measured with it).
    pub head_px: f64,
    pub label_px: f64,
    pub boxes: Vec<DrawnBox>,
    pub edges: Vec<DrawnEdge>,
    pub folds: Vec<DrawnFold>,
}

/// What a click on the canvas lands on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hit {
    Node(u32),
    Fold(u32),
}

/// The least radius (CSS px) a fold button answers clicks within, however far the tree is
/// zoomed out.
const FOLD_REACH_PX: f64 = 5.0;

/// The fold button or the box under the canvas point `(x, y)` (CSS px), buttons first.
pub fn hit(drawn: &Drawn, (x, y): (f64, f64)) -> Option<Hit> {
    let fold = drawn
        .folds
        .iter()
        .find(|f| (f.x - x).hypot(f.y - y) <= (f.r * 1.25).max(FOLD_REACH_PX))
        .map(|f| Hit::Fold(f.node));
    fold.or_else(|| {
        drawn
            .boxes
            .iter()
            .find(|b| x >= b.x && x <= b.x + b.w && y >= b.y && y <= b.y + b.h)
            .map(|b| Hit::Node(b.id))
    })
}

fn font(weight: u32, px: f64) -> String {
    format!("{weight} {px:.2}px {FONT}")
}

/// The font of a box's constraint line at `px` CSS pixels (for measuring what was drawn).
pub fn label_font(px: f64) -> String {
    font(400, px)
}

/// Measures, in both of a box's fonts, the characters a box may hold beyond ASCII: the first
/// time a character needs a fallback font, finding one costs Chromium milliseconds, which
/// this moves from the frame that first draws a tree to the one that shows the empty canvas.
pub fn find_fonts(canvas: &HtmlCanvasElement) {
    let Some(ctx) = context(canvas) else {
        return;
    };
    for weight in [400, 700] {
        ctx.set_font(&font(weight, 12.0));
        let _ = ctx.measure_text("∉ → ↛ · … ✓ − (0.5, 1.5) @12");
    }
}

/// Paints `scene` (whose nodes are `tree`'s) on `canvas`, whose CSS box is `size`, as
/// `view` places it, at the screen's pixel density, and says where everything went.
pub fn draw(
    canvas: &HtmlCanvasElement,
    (width, height): (f64, f64),
    tree: &[CtNode],
    scene: &Scene,
    view: &View,
    marks: &Marks,
) -> Drawn {
    let s = view.scale;
    let mut drawn = Drawn {
        width,
        height,
        scale: s,
        head_px: HEAD_SIZE * s,
        label_px: LABEL_SIZE * s,
        ..Drawn::default()
    };
    for n in &scene.nodes {
        let (x, y) = view.to_screen((n.x, n.y));
        let node = &tree[n.index];
        drawn.boxes.push(DrawnBox {
            id: n.id,
            x: x - n.width * s / 2.0,
            y: y - BOX_HEIGHT * s / 2.0,
            w: n.width * s,
            h: BOX_HEIGHT * s,
            head: format!(
                "{}{}",
                head_text(node),
                if marks.solution == Some(n.id) {
                    " ✓"
                } else {
                    ""
                }
            ),
            constraint: node.constraint.clone(),
            title: format!(
                "{}{}",
                node.title,
                if marks.solution == Some(n.id) {
                    " (the solution)"
                } else {
                    ""
                }
            ),
            expanded: marks.expanded == Some(n.id),
            shown: marks.shown == Some(n.id),
            solution: marks.solution == Some(n.id),
            focal: marks.focal.contains(&n.id),
            ring: marks.ring == Some(n.id),
            text: HEAD_SIZE * s >= LEGIBLE_PX,
        });
        if let Some(p) = n.parent {
            let parent = &scene.nodes[p];
            let (x1, y1) = view.to_screen((parent.x, parent.y + BOX_HEIGHT / 2.0));
            drawn.edges.push(DrawnEdge {
                from: parent.id,
                to: n.id,
                x1,
                y1,
                x2: x,
                y2: y - BOX_HEIGHT * s / 2.0,
            });
        }
        if n.below > 0 {
            drawn.folds.push(DrawnFold {
                node: n.id,
                hidden: n.below,
                folded: n.folded,
                x,
                y: y + FOLD_DROP * s,
                r: FOLD_RADIUS * s,
            });
        }
    }
    if let Some(ctx) = fresh_context(canvas, (width, height)) {
        paint(&ctx, &drawn);
    }
    drawn
}

/// Whether a rectangle (CSS px) is on a canvas of `drawn`'s size.
fn in_view(drawn: &Drawn, x: f64, y: f64, w: f64, h: f64) -> bool {
    x + w >= 0.0 && y + h >= 0.0 && x <= drawn.width && y <= drawn.height
}

fn paint(ctx: &CanvasRenderingContext2d, drawn: &Drawn) {
    let s = drawn.scale;
    let line = |units: f64| (units * s).max(1.0);
    ctx.begin_path();
    for e in &drawn.edges {
        ctx.move_to(e.x1, e.y1);
        ctx.line_to(e.x2, e.y2);
    }
    ctx.set_stroke_style_str(EDGE);
    ctx.set_line_width(line(0.04));
    ctx.stroke();
    ctx.set_text_align("center");
    ctx.set_text_baseline("alphabetic");
    for b in drawn
        .boxes
        .iter()
        .filter(|b| in_view(drawn, b.x, b.y, b.w, b.h))
    {
        // The stylesheet's order: the solution's colours, then expanded's ring, then the
        // shown node's fill, then keyboard focus on top.
        let (mut fill, mut stroke, mut width) = (BOX_FILL, ACCENT, 0.04);
        if b.solution {
            (fill, stroke, width) = (SOLUTION_FILL, SOLUTION_STROKE, 0.1);
        }
        if b.expanded {
            (stroke, width) = (EXPANDED_STROKE, 0.1);
        }
        if b.shown {
            fill = ACCENT;
        }
        if b.ring {
            (stroke, width) = (FOCUS, 0.16);
        }
        ctx.begin_path();
        let _ = ctx.round_rect_with_f64(b.x, b.y, b.w, b.h, 0.15 * s);
        ctx.set_fill_style_str(fill);
        ctx.fill();
        let dash = if b.focal {
            js_sys::Array::of2(&(0.12 * s).into(), &(0.06 * s).into())
        } else {
            js_sys::Array::new()
        };
        let _ = ctx.set_line_dash(&dash);
        ctx.set_stroke_style_str(stroke);
        ctx.set_line_width(line(width));
        ctx.stroke();
        if !b.text {
            continue;
        }
        let room = b.w - 2.0 * BOX_PADDING * s;
        let centre = b.x + b.w / 2.0;
        let middle = b.y + b.h / 2.0;
        ctx.set_font(&font(700, drawn.head_px));
        ctx.set_fill_style_str(if b.shown { BOX_FILL } else { HEAD_INK });
        let _ = ctx.fill_text_with_max_width(&b.head, centre, middle - 0.08 * s, room);
        if !b.constraint.is_empty() {
            ctx.set_font(&label_font(drawn.label_px));
            ctx.set_fill_style_str(if b.shown { BOX_FILL } else { LABEL_INK });
            let _ = ctx.fill_text_with_max_width(&b.constraint, centre, middle + 0.3 * s, room);
        }
    }
    let _ = ctx.set_line_dash(&js_sys::Array::new());
    ctx.set_text_baseline("middle");
    for f in drawn
        .folds
        .iter()
        .filter(|f| in_view(drawn, f.x - f.r, f.y - f.r, 2.0 * f.r, 2.0 * f.r))
    {
        ctx.begin_path();
        let _ = ctx.arc(f.x, f.y, f.r, 0.0, std::f64::consts::TAU);
        ctx.set_fill_style_str(BOX_FILL);
        ctx.fill();
        ctx.set_stroke_style_str(ACCENT);
        ctx.set_line_width(line(0.03));
        ctx.stroke();
        if LABEL_SIZE * s < LEGIBLE_PX {
            continue;
        }
        ctx.set_font(&font(700, LABEL_SIZE * s));
        ctx.set_fill_style_str(ACCENT);
        ctx.set_text_align("center");
        let _ = ctx.fill_text(if f.folded { "+" } else { "−" }, f.x, f.y);
        if f.folded {
            ctx.set_text_align("left");
            let _ = ctx.fill_text(&f.hidden.to_string(), f.x + 0.22 * s, f.y);
        }
    }
}
