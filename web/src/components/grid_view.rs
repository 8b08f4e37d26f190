//! The arena as SVG, y up: floor cells, walls, each robot's route (start → fetch points in
//! order → goal) and its markers, rings on cells that have a validation problem, and the
//! keyboard cursor. Presses and drags are turned into cells and handed up; this component
//! changes nothing itself.
//!
//! Colours are SVG attributes rather than CSS classes so that the exported SVG (for slides)
//! looks the same outside the page.

use crate::components::marker::{fmt, Marker, Role, SVG_FONT};
use crate::components::widgets::arena::{axes, view_box, MARGIN};
use crate::palette::robot_style;
use crate::playback::{position, trail};
use planlab::grid::Cell;
use planlab::plan::Plan;
use planlab::scenario::Scenario;
use planlab::search::cbs::{BanView, ConflictView};
use std::cell::Cell as Slot;
use std::rc::Rc;
use web_sys::{KeyboardEvent, PointerEvent, SvgGraphicsElement};
use yew::prelude::*;

/// Above this many cells the floor is one rectangle with a line pattern instead of one
/// rectangle per cell, which keeps a 512 × 512 grid fast to draw.
const MAX_DRAWN_CELLS: usize = 64 * 64;

pub const FLOOR: &str = "#f7f5f0";
pub const FLOOR_ALT: &str = "#efece4";
pub const WALL: &str = "#3d4451";
const GRID_LINE: &str = "#d9d4c7";
const PROBLEM: &str = "#c62828";
/// Search colours: expanded cells a calm blue, cells on the open list a light amber.
pub const CLOSED: &str = "#9ecae1";
pub const OPEN: &str = "#fdd49e";

#[derive(Properties, PartialEq)]
pub struct GridViewProps {
    pub scenario: Rc<Scenario>,
    /// Cells with a validation problem, ringed in red.
    pub problem_cells: Rc<Vec<Cell>>,
    /// The robot being edited; its route is drawn stronger.
    pub selected: usize,
    pub on_press: Callback<Cell>,
    pub on_hover: Callback<Cell>,
    pub on_release: Callback<()>,
    #[prop_or_default]
    pub node_ref: NodeRef,
    /// A plan to show at `time`: each robot drawn where it is then, with its planned path
    /// and the trail it has driven.
    #[prop_or_default]
    pub plan: Option<Rc<Plan>>,
    #[prop_or_default]
    pub time: f64,
    /// A search to show: cells it has expanded (closed) and cells waiting on its open list.
    #[prop_or_default]
    pub searched: Option<SearchedCells>,
    /// A CBS node to show: every robot's path at that node and the conflict it has.
    #[prop_or_default]
    pub node_paths: Option<Rc<Vec<Vec<Cell>>>>,
    #[prop_or_default]
    pub conflict: Option<ConflictView>,
}

/// What a single-robot search has looked at so far, for colouring the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchedCells {
    pub closed: Rc<Vec<Cell>>,
    pub open: Rc<Vec<Cell>>,
}

#[function_component]
pub fn GridView(props: &GridViewProps) -> Html {
    let scenario = &props.scenario;
    let (w, h) = (scenario.grid.width(), scenario.grid.height());
    let cursor = use_state(|| None::<Cell>);
    // The last cell reported during a drag, so a move within one cell is not re-sent.
    let last_cell = use_mut_ref(|| Slot::new(None::<Cell>));

    let to_cell = {
        let node_ref = props.node_ref.clone();
        move |e: &PointerEvent| -> Option<Cell> {
            let svg: SvgGraphicsElement = node_ref.cast()?;
            let m = svg.get_screen_ctm()?.inverse().ok()?;
            let (px, py) = (e.client_x() as f32, e.client_y() as f32);
            let ux = m.a() * px + m.c() * py + m.e();
            let uy = m.b() * px + m.d() * py + m.f();
            let c = Cell::new(ux.floor() as i32, h as i32 - 1 - uy.floor() as i32);
            (c.x >= 0 && c.y >= 0 && c.x < w as i32 && c.y < h as i32).then_some(c)
        }
    };

    let onpointerdown = {
        let (to_cell, on_press, last_cell, node_ref) = (
            to_cell.clone(),
            props.on_press.clone(),
            last_cell.clone(),
            props.node_ref.clone(),
        );
        Callback::from(move |e: PointerEvent| {
            if e.button() != 0 {
                return;
            }
            // The cell first: focusing may scroll the page, and the event's position is
            // where the pointer was before that.
            let cell = to_cell(&e);
            // Keep receiving moves when the pointer leaves the grid mid-drag. (Not on
            // `current_target`: yew delegates events, so that is the page's root.)
            if let Some(svg) = node_ref.cast::<SvgGraphicsElement>() {
                let _ = svg.set_pointer_capture(e.pointer_id());
                // prevent_default below also stops the browser focusing the grid; focus it
                // so that keys (undo, tools) go to the playground, not a field left focused,
                // without scrolling a grid that is partly out of view under the pointer.
                let options = web_sys::FocusOptions::new();
                options.set_prevent_scroll(true);
                let _ = svg.focus_with_options(&options);
            }
            if let Some(c) = cell {
                e.prevent_default();
                last_cell.borrow().set(Some(c));
                on_press.emit(c);
            }
        })
    };
    let onpointermove = {
        let (on_hover, last_cell) = (props.on_hover.clone(), last_cell.clone());
        Callback::from(move |e: PointerEvent| {
            if e.buttons() == 0 {
                return;
            }
            if let Some(c) = to_cell(&e) {
                if last_cell.borrow().replace(Some(c)) != Some(c) {
                    on_hover.emit(c);
                }
            }
        })
    };
    let release = {
        let on_release = props.on_release.clone();
        Callback::from(move |_: PointerEvent| {
            last_cell.borrow().set(None);
            on_release.emit(());
        })
    };
    let onkeydown = {
        let (cursor, on_press, on_release) = (
            cursor.clone(),
            props.on_press.clone(),
            props.on_release.clone(),
        );
        Callback::from(move |e: KeyboardEvent| {
            let here = cursor.unwrap_or(Cell::new(0, h as i32 - 1));
            let moved = match e.key().as_str() {
                "ArrowLeft" => Cell::new(here.x - 1, here.y),
                "ArrowRight" => Cell::new(here.x + 1, here.y),
                "ArrowUp" => Cell::new(here.x, here.y + 1),
                "ArrowDown" => Cell::new(here.x, here.y - 1),
                "Enter" | " " => {
                    e.prevent_default();
                    on_press.emit(here);
                    on_release.emit(());
                    cursor.set(Some(here));
                    return;
                }
                _ => return,
            };
            e.prevent_default();
            let clamped = Cell::new(
                moved.x.clamp(0, w as i32 - 1),
                moved.y.clamp(0, h as i32 - 1),
            );
            cursor.set(Some(clamped));
        })
    };
    let onblur = {
        let cursor = cursor.clone();
        Callback::from(move |_: FocusEvent| cursor.set(None))
    };

    let top = |y: i32| f64::from(h as i32 - 1 - y);
    let view_box = view_box(w as f64, h as f64);

    let robot_layers = robot_layers(props, &top);
    html! {
        <svg ref={props.node_ref.clone()} class="grid-view" viewBox={view_box}
             xmlns="http://www.w3.org/2000/svg" role="application" tabindex="0"
             aria-label={format!("{w} by {h} grid. Arrow keys move the cursor, Enter applies the tool.")}
             data-width={w.to_string()} data-height={h.to_string()}
             style={format!("--ratio: {:.4}", (w as f64 + MARGIN + 0.1) / (h as f64 + MARGIN + 0.1))}
             {onpointerdown} {onpointermove} onpointerup={release.clone()}
             onpointercancel={release} {onkeydown} {onblur}>
            // The svg's children are one list that yew matches from its end, so each layer
            // is one child whatever it holds (a group, or an `if`): a layer that grew or
            // appeared would otherwise shift every layer before it onto other elements, and
            // yew would make them again (the whole floor when a run began or the cursor
            // came onto the grid).
            <Floor scenario={scenario.clone()} />
            { axes(w, h) }
            if let Some(cells) = &props.searched {
                <Searched cells={cells.clone()} height={h} />
            }
            // Every robot's lines first, then every robot's markers, so no route or path is
            // drawn over a marker or its label.
            <g class="route-layer">{ for robot_layers.iter().map(|(lines, _)| lines.clone()) }</g>
            <g class="marker-layer">{ for robot_layers.iter().map(|(_, markers)| markers.clone()) }</g>
            if let Some(paths) = &props.node_paths {
                <g class="node-paths" pointer-events="none">
                    { for paths.iter().enumerate().map(|(i, path)| {
                        let style = robot_style(i);
                        // A small offset per robot, so shared cells show both paths.
                        let off = (i % 5) as f64 * 0.06 - 0.12;
                        let points: Vec<String> = path.iter().map(|c| {
                            format!("{},{}", fmt(c.x as f64 + 0.5 + off), fmt(top(c.y) + 0.5 + off))
                        }).collect();
                        html! {
                            <polyline class="node-path" points={points.join(" ")} fill="none" stroke={style.colour}
                                      stroke-width="0.09" opacity="0.8" stroke-linecap="round" stroke-linejoin="round" />
                        }
                    }) }
                </g>
            }
            if let Some(c) = &props.conflict {
                { conflict_mark(c, &top) }
            }
            <g class="problem-rings">
            { for props.problem_cells.iter().filter(|c| scenario.grid.in_bounds(**c)).map(|c| html! {
                <rect class="problem-ring" x={fmt(c.x as f64 + 0.04)} y={fmt(top(c.y) + 0.04)}
                      width="0.92" height="0.92" rx="0.12" fill="none" stroke={PROBLEM}
                      stroke-width="0.08" stroke-dasharray="0.14 0.08" pointer-events="none" />
            }) }
            </g>
            if let Some(c) = *cursor {
                <rect class="cursor" x={fmt(c.x as f64 + 0.03)} y={fmt(top(c.y) + 0.03)}
                      width="0.94" height="0.94" rx="0.1" fill="none" stroke="#1a73e8"
                      stroke-width="0.07" pointer-events="none" />
            }
        </svg>
    }
}

/// Per robot, what is drawn under every marker (the order of its stops, or its planned path
/// and trail) and its markers (start or moving body, fetch points, goal).
fn robot_layers(props: &GridViewProps, top: &dyn Fn(i32) -> f64) -> Vec<(Html, Html)> {
    props.scenario.agents.iter().enumerate().map(|(i, robot)| {
        let style = robot_style(i);
        let centre = |c: Cell| (c.x as f64 + 0.5, top(c.y) + 0.5);
        let route: Vec<String> = robot.stops().map(|c| {
            let (x, y) = centre(c);
            format!("{},{}", fmt(x), fmt(y))
        }).collect();
        let strong = i == props.selected;
        let (gx, gy) = centre(robot.goal);
        let (sx, sy) = centre(robot.start);
        let planned = props.plan.as_ref().and_then(|p| p.agent(&robot.name));
        // Plan points (x, y up) to SVG points (cell centres).
        let svg_points = |points: &[(f64, f64)]| -> String {
            points.iter().map(|&(x, y)| format!("{},{}", fmt(x + 0.5), fmt(top(0) - y + 0.5)))
                .collect::<Vec<_>>().join(" ")
        };
        // The order of the robot's stops, as the crow flies: a row of dots, so it is not
        // taken for a path (a planned path is a solid line, and goes round walls).
        let task_route = html! {
            <polyline class="route" points={route.join(" ")} fill="none"
                      stroke={style.colour} stroke-width={if strong { "0.09" } else { "0.07" }}
                      stroke-dasharray="0 0.22" stroke-linecap="round"
                      stroke-linejoin="round" opacity={if strong { "0.75" } else { "0.45" }} />
        };
        let (lines, start_or_body) = match planned.and_then(|a| position(a, props.time).map(|p| (a, p))) {
            Some((agent, (x, y))) => {
                let whole: Vec<(f64, f64)> = agent.waypoints.iter().map(|w| (w.x, w.y)).collect();
                (html! {
                    <>
                        <polyline class="planned-path" points={svg_points(&whole)} fill="none"
                                  stroke={style.colour} stroke-width="0.05" opacity="0.35"
                                  stroke-linecap="round" stroke-linejoin="round" />
                        <polyline class="trail" points={svg_points(&trail(agent, props.time))} fill="none"
                                  stroke={style.colour} stroke-width="0.12" opacity="0.75"
                                  stroke-linecap="round" stroke-linejoin="round" />
                    </>
                }, html! {
                    <g class="robot-body" data-x={format!("{x:.2}")} data-y={format!("{y:.2}")}>
                        <Marker style={style} role={Role::Start} cx={x + 0.5} cy={top(0) - y + 0.5}
                                label={robot.name.to_string()} />
                    </g>
                })
            }
            None => (task_route, html! {
                <Marker style={style} role={Role::Start} cx={sx} cy={sy}
                        label={robot.name.to_string()} />
            }),
        };
        let markers = html! {
            <g class="robot" data-robot={robot.name.to_string()}>
                <Marker style={style} role={Role::Goal} cx={gx} cy={gy}
                        label={robot.name.to_string()} />
                { for robot.fetch.iter().enumerate().map(|(k, &f)| {
                    let (fx, fy) = centre(f);
                    html! { <Marker style={style} role={Role::Fetch} cx={fx} cy={fy}
                                    label={(k + 1).to_string()} /> }
                }) }
                { start_or_body }
            </g>
        };
        (html! { <g class="robot-lines" data-robot={robot.name.to_string()}>{ lines }</g> }, markers)
    }).collect()
}

#[derive(Properties, PartialEq)]
struct SearchedProps {
    cells: SearchedCells,
    /// The grid's height, to turn y up into the drawing's y down.
    height: u32,
}

/// A search's closed and open cells; its own component, so the rest of the arena can be
/// redrawn without rebuilding thousands of cells (and they without the rest).
#[function_component]
fn Searched(props: &SearchedProps) -> Html {
    let top = |y: i32| f64::from(props.height as i32 - 1 - y);
    let SearchedCells { closed, open } = &props.cells;
    html! {
        // Closed and open cells in groups of their own, so a closed set that grows does not
        // shift every open cell onto another element.
        <g class="search" pointer-events="none">
            <g class="closed-cells" fill={CLOSED} opacity="0.55">
            { for closed.iter().map(|c| html! {
                <rect class="closed" x={c.x.to_string()} y={fmt(top(c.y))} width="1" height="1" />
            }) }
            </g>
            <g class="open-cells" fill={OPEN} opacity="0.7">
            { for open.iter().map(|c| html! {
                <rect class="open" x={c.x.to_string()} y={fmt(top(c.y))} width="1" height="1" />
            }) }
            </g>
        </g>
    }
}

/// The conflict of the node shown: a red ring on the cell (or a bar on the swapped edge)
/// with its time.
fn conflict_mark(c: &ConflictView, top: &dyn Fn(i32) -> f64) -> Html {
    let (label, shape) = match c.at {
        BanView::Vertex { cell, t }
        | BanView::From { cell, t }
        | BanView::Unfinished { cell, t }
        | BanView::Before { cell, t } => (
            format!("t={t}"),
            html! {
                <circle cx={fmt(cell.x as f64 + 0.5)} cy={fmt(top(cell.y) + 0.5)} r="0.45"
                        fill="none" stroke={PROBLEM} stroke-width="0.1" />
            },
        ),
        BanView::Edge { from, to, t } | BanView::Barrier { from, to, t } => (
            format!("t={t}"),
            html! {
                <line x1={fmt(from.x as f64 + 0.5)} y1={fmt(top(from.y) + 0.5)}
                      x2={fmt(to.x as f64 + 0.5)} y2={fmt(top(to.y) + 0.5)}
                      stroke={PROBLEM} stroke-width="0.16" stroke-linecap="round" opacity="0.8" />
            },
        ),
    };
    let anchor = match c.at {
        BanView::Vertex { cell, .. }
        | BanView::From { cell, .. }
        | BanView::Unfinished { cell, .. }
        | BanView::Before { cell, .. }
        | BanView::Edge { to: cell, .. }
        | BanView::Barrier { to: cell, .. } => cell,
    };
    html! {
        <g class="conflict-mark" pointer-events="none">
            { shape }
            <text x={fmt(anchor.x as f64 + 0.5)} y={fmt(top(anchor.y) - 0.05)} text-anchor="middle"
                  font-size="0.32" font-weight="700" fill={PROBLEM}
                  font-family={SVG_FONT}>{ label }</text>
        </g>
    }
}

#[derive(Properties, PartialEq)]
struct FloorProps {
    scenario: Rc<Scenario>,
}

/// Floor and walls. Small grids get one rect per cell (class `cell`, and `wall` when
/// blocked), with a faint checkerboard like the lab's PyBullet floor. A component of its own,
/// so that a frame that only moves paths or search colours (a planner running, play-back)
/// does not rebuild and compare thousands of cells.
#[function_component]
fn Floor(props: &FloorProps) -> Html {
    let grid = &props.scenario.grid;
    let (w, h) = (grid.width(), grid.height());
    let top = |y: i32| f64::from(h as i32 - 1 - y);
    if grid.cell_count() <= MAX_DRAWN_CELLS {
        return html! {
            <g class="cells">
                { for (0..grid.cell_count()).map(|i| {
                    let c = grid.cell_at(i);
                    let blocked = grid.is_blocked(c);
                    let fill = if blocked { WALL } else if (c.x + c.y) % 2 == 0 { FLOOR } else { FLOOR_ALT };
                    html! {
                        <rect class={classes!("cell", blocked.then_some("wall"))}
                              data-x={c.x.to_string()} data-y={c.y.to_string()}
                              x={c.x.to_string()} y={fmt(top(c.y))} width="1" height="1"
                              fill={fill} stroke={GRID_LINE} stroke-width="0.02" />
                    }
                }) }
            </g>
        };
    }
    html! {
        <g class="cells">
            <rect x="0" y="0" width={w.to_string()} height={h.to_string()} fill={FLOOR} />
            { for grid.obstacles().map(|c| html! {
                <rect class="wall" x={c.x.to_string()} y={fmt(top(c.y))} width="1" height="1" fill={WALL} />
            }) }
        </g>
    }
}
