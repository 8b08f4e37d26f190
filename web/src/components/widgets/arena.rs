//! The arena as the continuous views draw it in SVG (y up, grid units): the floor and walls,
//! and positions as SVG points. The rollout and NMPC views share them.

use crate::components::grid_view::{FLOOR, FLOOR_ALT, WALL};
use crate::components::marker::fmt;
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

/// The SVG point of a position in grid units (cell centres at integers), in a grid of
/// height `h`, as "x,y".
pub fn svg_point(h: f64, x: f64, y: f64) -> String {
    format!("{},{}", fmt(x + 0.5), fmt(h - 0.5 - y))
}
