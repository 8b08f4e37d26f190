//! The arena as every view draws it in SVG (y up, grid units): the floor and walls, the
//! cell numbers along two sides, and positions as SVG points. The grid, rollout and NMPC
//! views share them.

use crate::components::grid_view::{FLOOR, FLOOR_ALT, WALL};
use crate::components::marker::{fmt, SVG_FONT};
use planlab::grid::Grid;
use yew::prelude::*;

/// Above this many cells the floor is one rectangle and only walls are drawn one by one
/// (as in the grid view), so big MovingAI maps stay fast to redraw every frame.
const MAX_DRAWN_CELLS: usize = 64 * 64;

/// Floor and walls, y up: cell (x, y) spans grid units [x − ½, x + ½] × [y − ½, y + ½].
pub fn floor(grid: &Grid) -> Html {
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let wall = |x: i32, y: i32| {
        html! {
            <rect x={x.to_string()} y={fmt(h - 1.0 - y as f64)} width="1" height="1" fill={WALL} />
        }
    };
    if grid.cell_count() > MAX_DRAWN_CELLS {
        return html! {
            <g class="cells">
                <rect x="0" y="0" width={fmt(w)} height={fmt(h)} fill={FLOOR} />
                { for grid.obstacles().map(|c| wall(c.x, c.y)) }
            </g>
        };
    }
    html! {
        <g class="cells">
            { for (0..grid.cell_count()).map(|i| {
                let c = grid.cell_at(i);
                if grid.is_blocked(c) {
                    return wall(c.x, c.y);
                }
                let fill = if (c.x + c.y) % 2 == 0 { FLOOR } else { FLOOR_ALT };
                html! { <rect x={c.x.to_string()} y={fmt(h - 1.0 - c.y as f64)} width="1" height="1" fill={fill} /> }
            }) }
        </g>
    }
}

/// Room around the cells for the coordinate labels, in cells.
pub const MARGIN: f64 = 0.9;
const AXIS: &str = "#6b6f78";

/// The SVG viewBox of a `w` × `h` arena with room for the [`axes`] on the left and below.
pub fn view_box(w: f64, h: f64) -> String {
    format!(
        "{} {} {} {}",
        fmt(-MARGIN),
        fmt(-0.1),
        fmt(w + MARGIN + 0.1),
        fmt(h + MARGIN + 0.1)
    )
}

/// Column numbers below the grid and row numbers to its left, thinned out on big grids.
pub fn axes(w: u32, h: u32) -> Html {
    let every = |n: u32| match n {
        0..=20 => 1,
        21..=60 => 5,
        61..=200 => 10,
        _ => 50,
    };
    let (ex, ey) = (every(w), every(h));
    let font = if w.max(h) <= 20 {
        0.38
    } else {
        0.38 * w.max(h) as f64 / 20.0
    };
    html! {
        <g class="axes" font-size={fmt(font.min(2.0))} fill={AXIS}
           font-family={SVG_FONT} pointer-events="none">
            { for (0..w).filter(|x| x % ex == 0).map(|x| html! {
                <text x={fmt(x as f64 + 0.5)} y={fmt(h as f64 + 0.55)} text-anchor="middle">{ x }</text>
            }) }
            { for (0..h).filter(|y| y % ey == 0).map(|y| html! {
                <text x={fmt(-0.3)} y={fmt((h - 1 - y) as f64 + 0.5)} dy="0.35em" text-anchor="end">{ y }</text>
            }) }
        </g>
    }
}

/// The SVG point of a position in grid units (cell centres at integers), in a grid of
/// height `h`, as "x,y".
pub fn svg_point(h: f64, x: f64, y: f64) -> String {
    format!("{},{}", fmt(x + 0.5), fmt(h - 0.5 - y))
}
