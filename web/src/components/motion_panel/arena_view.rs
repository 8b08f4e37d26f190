//! The rollout drawn at one moment: the arena (y up, as in the grid view), each robot's planned
//! path beneath, its trail so far, its footprint at true scale with a heading tick, the
//! waypoint it heads for, and the collisions — a flash while fresh, a cross after.

use super::runs::RunSet;
use super::settings::ModeChoice;
use crate::components::marker::fmt;
use crate::components::widgets::arena::{axes, floor, svg_point, view_box};
use crate::palette::robot_style;
use planlab::plan::Plan;
use planlab::robot::collision::CollisionKind;
use planlab::scenario::Scenario;
use std::rc::Rc;
use yew::prelude::*;

/// A collision flashes this long (simulated seconds) after it began.
pub const FLASH_S: f64 = 2.0;
/// Trails keep one point per this many ticks.
const TRAIL_EVERY: usize = 4;
const FLASH: &str = "#c62828";

#[derive(Properties, PartialEq)]
pub struct ArenaViewProps {
    pub scenario: Rc<Scenario>,
    pub plan: Rc<Plan>,
    pub runs: Option<Rc<RunSet>>,
    pub mode: ModeChoice,
    /// Simulated time shown (s).
    pub time: f64,
}

#[function_component]
pub fn ArenaView(props: &ArenaViewProps) -> Html {
    let grid = &props.scenario.grid;
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    // Grid units (cell centres at integers) to SVG units (y down, cell (0, 0) bottom left).
    let at = move |x: f64, y: f64| (x + 0.5, h - 0.5 - y);
    let point = |x: f64, y: f64| svg_point(h, x, y);
    let run = props
        .runs
        .as_ref()
        .and_then(|r| r.run(props.mode).map(|m| (r, m)));
    let t = props.time;
    html! {
        <svg class="motion-arena" viewBox={view_box(w, h)}
             xmlns="http://www.w3.org/2000/svg" role="img"
             aria-label={format!("Rollout at {t:.1} s")} data-time={format!("{t:.2}")}>
            { floor(grid) }
            { axes(grid.width(), grid.height()) }
            { for props.plan.agents.iter().enumerate().map(|(i, a)| {
                let style = robot_style(props.scenario.agent_index(&a.name).unwrap_or(i));
                let points: Vec<String> = a.waypoints.iter().map(|wp| point(wp.x, wp.y)).collect();
                html! {
                    <polyline class="planned-path" data-robot={a.name.to_string()} points={points.join(" ")}
                              fill="none" stroke={style.colour} stroke-width="0.05" stroke-dasharray="0.12 0.1"
                              stroke-linejoin="round" opacity="0.45" />
                }
            }) }
            if let Some((set, run)) = run {
                { for run.report.robots.iter().enumerate().map(|(i, robot)| {
                    let style = robot_style(props.scenario.agent_index(&robot.name).unwrap_or(i));
                    // The trace is in metres; the world maps it back to cells (through the
                    // markers' homography on a real arena).
                    let cells = |p: &planlab::robot::model::Pose| set.world.to_grid_units((p.x, p.y));
                    let samples = &run.trace[i];
                    let upto = ((t / run.dt).floor().max(0.0) as usize).min(samples.len());
                    let trail: Vec<String> = samples[..upto].iter().step_by(TRAIL_EVERY)
                        .map(|s| { let (x, y) = cells(&s.pose); point(x, y) }).collect();
                    let Some(now) = run.sample_at(i, t) else { return html! {} };
                    let (gx, gy) = cells(&now.pose);
                    let (cx, cy) = at(gx, gy);
                    let r = set.radius_m / set.world.cell_size_m();
                    // Long enough to see even when the robot is small next to a cell.
                    let tick = r.max(0.18) * 1.6;
                    // The heading in cells: a point just ahead mapped like the centre (a
                    // real arena may turn or mirror the camera's frame).
                    let step = 0.01 * set.world.cell_size_m();
                    let ahead = set.world.to_grid_units((now.pose.x + step * now.pose.heading.cos(), now.pose.y + step * now.pose.heading.sin()));
                    let heading = (ahead.1 - gy).atan2(ahead.0 - gx);
                    let (hx, hy) = (cx + tick * heading.cos(), cy - tick * heading.sin());
                    let target = props.plan.agents.get(i).and_then(|a| a.waypoints.get(now.target));
                    html! {
                        <g class="rollout-robot" data-robot={robot.name.to_string()}
                           data-x={format!("{gx:.3}")} data-y={format!("{gy:.3}")}>
                            <polyline class="trail" points={trail.join(" ")} fill="none" stroke={style.colour}
                                      stroke-width="0.07" stroke-linejoin="round" stroke-linecap="round" opacity="0.85" />
                            if let Some(wp) = target {
                                <circle class="target" cx={fmt(at(wp.x, wp.y).0)} cy={fmt(at(wp.x, wp.y).1)} r="0.16"
                                        fill="none" stroke={style.colour} stroke-width="0.04" />
                            }
                            <circle class="footprint" cx={fmt(cx)} cy={fmt(cy)} r={fmt(r.max(0.08))}
                                    fill={style.colour} fill-opacity="0.35" stroke={style.colour} stroke-width="0.04" />
                            <line class="heading" x1={fmt(cx)} y1={fmt(cy)} x2={fmt(hx)} y2={fmt(hy)}
                                  stroke={style.colour} stroke-width="0.06" stroke-linecap="round" />
                            <text x={fmt(cx)} y={fmt(cy - r.max(0.08) - 0.08)} font-size="0.36" text-anchor="middle"
                                  fill="#1f2630" font-weight="700">{ robot.name.to_string() }</text>
                        </g>
                    }
                }) }
                // A group of their own: a new mark must not shift the robots before it onto
                // other elements (yew matches a list from its end).
                <g class="collision-marks">
                { for run.report.collisions.iter().filter(|c| c.time_s <= t).map(|c| {
                    let (x, y) = at(c.x, c.y);
                    let fresh = t - c.time_s <= FLASH_S;
                    let kind = match c.kind { CollisionKind::Wall => "wall", CollisionKind::Robot => "robot" };
                    html! {
                        <g class={classes!("collision", fresh.then_some("flash"))} data-kind={kind}>
                            if fresh {
                                <circle cx={fmt(x)} cy={fmt(y)} r="0.45" fill={FLASH} fill-opacity="0.25"
                                        stroke={FLASH} stroke-width="0.08" />
                            }
                            <path d={format!("M{} {}l0.3 0.3m0 -0.3l-0.3 0.3", fmt(x - 0.15), fmt(y - 0.15))}
                                  stroke={FLASH} stroke-width="0.08" stroke-linecap="round" />
                        </g>
                    }
                }) }
                </g>
            }
        </svg>
    }
}
