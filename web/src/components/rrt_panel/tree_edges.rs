//! Every stage's RRT / RRT* tree on a canvas under the arena's SVG, which draws the walls,
//! stops, rewires, best paths and the last sample over it. Ten thousand edges are a few
//! milliseconds of painting; as one SVG path each tree cost the page 20–30 ms a frame to
//! write out and read back (a `d` of about 300 KB, built again every frame).
//!
//! The canvas maps the arena as the SVG's `viewBox` (with `xMidYMid meet`) does, and says
//! what it holds: `data-edges` (each stage's edge count, comma-separated), `data-drawn`
//! (edges stroked by the last paint) and `data-shape` (a hash of every edge's ends, so a
//! test can tell two trees apart).

use crate::components::grid_view::FLOOR;
use crate::components::widgets::canvas::{fresh_context, use_measured, Measured};
use planlab::continuous::geometry::Point;
use std::rc::Rc;
use web_sys::HtmlCanvasElement;
use yew::prelude::*;

/// The current stage's tree, and the trees of the stages before and after it.
const TREE: &str = "#7d8ba0";
const OTHER_STAGE_TREE: &str = "#b9c1cc";

/// One stage's tree: its edges (parent, child) in arena coordinates.
#[derive(Debug, Default)]
pub struct StageEdges {
    pub edges: Vec<(Point, Point)>,
    pub current: bool,
}

/// The part of the arena the SVG's `viewBox` shows: its left, top, width and height in
/// SVG units (one per cell, y down).
pub type ViewBox = (f64, f64, f64, f64);

/// The view box of an arena `width` × `height` cells: the cells and a margin round them.
pub fn view_box((width, height): (f64, f64)) -> ViewBox {
    (-0.7, -0.7, width + 0.4, height + 0.4)
}

#[derive(Properties)]
pub struct TreeEdgesProps {
    /// Every stage's tree, made afresh for each render of the panel.
    pub stages: Rc<Vec<StageEdges>>,
    /// The arena's width and height in cells (y is up in the arena, down on the canvas).
    pub arena: (f64, f64),
}

/// A new list of trees is a new picture: the trees are not compared edge by edge.
impl PartialEq for TreeEdgesProps {
    fn eq(&self, other: &Self) -> bool {
        Rc::ptr_eq(&self.stages, &other.stages) && self.arena == other.arena
    }
}

#[function_component]
pub fn TreeEdges(props: &TreeEdgesProps) -> Html {
    let canvas = use_node_ref();
    let Measured { size, .. } = use_measured(&canvas, None);
    {
        let (canvas, stages, arena) = (canvas.clone(), props.stages.clone(), props.arena);
        use_effect(move || {
            let Some(el) = canvas.cast::<HtmlCanvasElement>() else {
                return;
            };
            if size.0 > 0.0 && size.1 > 0.0 {
                let drawn = paint(&el, size, &stages, arena);
                let _ = el.set_attribute("data-drawn", &drawn.to_string());
            }
        });
    }
    let counts: Vec<String> = props
        .stages
        .iter()
        .map(|s| s.edges.len().to_string())
        .collect();
    html! {
        <canvas ref={canvas} class="tree-edges" aria-hidden="true" data-edges={counts.join(",")}
                data-shape={format!("{:016x}", shape(&props.stages))} />
    }
}

/// Paints the floor and every stage's tree; how many edges were stroked.
fn paint(
    canvas: &HtmlCanvasElement,
    size: (f64, f64),
    stages: &[StageEdges],
    (cells_wide, cells_high): (f64, f64),
) -> usize {
    let (left, top, width, tall) = view_box((cells_wide, cells_high));
    let Some(ctx) = fresh_context(canvas, size) else {
        return 0;
    };
    // `xMidYMid meet`: the whole view box, as large as fits, centred.
    let scale = (size.0 / width).min(size.1 / tall);
    let (dx, dy) = (
        (size.0 - width * scale) / 2.0 - left * scale,
        (size.1 - tall * scale) / 2.0 - top * scale,
    );
    let at = |p: Point| (p.x * scale + dx, (cells_high - 1.0 - p.y) * scale + dy);
    // The floor, as the SVG's floor rectangle would have drawn it: the cells' squares.
    let (x0, y0) = at(Point::new(-0.5, cells_high - 0.5));
    ctx.set_fill_style_str(FLOOR);
    ctx.fill_rect(x0, y0, cells_wide * scale, cells_high * scale);
    ctx.set_line_width(1.0);
    let mut stroked = 0;
    // The other stages first, so the one being grown is drawn over them.
    for current in [false, true] {
        ctx.begin_path();
        for stage in stages.iter().filter(|s| s.current == current) {
            for &(a, b) in &stage.edges {
                let ((ax, ay), (bx, by)) = (at(a), at(b));
                ctx.move_to(ax, ay);
                ctx.line_to(bx, by);
                stroked += 1;
            }
        }
        ctx.set_stroke_style_str(if current { TREE } else { OTHER_STAGE_TREE });
        ctx.stroke();
    }
    stroked
}

/// FNV-1a over every edge's end points, stage by stage.
fn shape(stages: &[StageEdges]) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    for (a, b) in stages.iter().flat_map(|s| &s.edges) {
        for v in [a.x, a.y, b.x, b.y] {
            for byte in v.to_bits().to_le_bytes() {
                hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    hash
}
