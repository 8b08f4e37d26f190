//! The NMPC run drawn now: the plan beneath, each robot's fetch points and goal (what it
//! drives to, in straight mode the only thing that shows where it is going), its trail, the
//! reference it tracks over the horizon (dashed, dark) and its predicted horizon ahead of it
//! (its colour, one dot per step), its footprint with heading, and collisions.

use super::job::NmpcFrame;
use crate::components::marker::{fmt, Marker, Role};
use crate::components::widgets::arena::{axes, floor, svg_point, view_box};
use crate::palette::robot_style;
use planlab::scenario::Scenario;
use std::rc::Rc;
use yew::prelude::*;

const REFERENCE: &str = "#1f2630";
const FLASH: &str = "#c62828";

#[derive(Properties, PartialEq)]
pub struct NmpcViewProps {
    pub scenario: Rc<Scenario>,
    pub frame: Rc<NmpcFrame>,
}

#[function_component]
pub fn NmpcView(props: &NmpcViewProps) -> Html {
    let grid = &props.scenario.grid;
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let line = |pts: &[(f64, f64)]| {
        pts.iter()
            .map(|&(x, y)| svg_point(h, x, y))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let at = |x: f64, y: f64| (x + 0.5, h - 0.5 - y);
    let f = &props.frame;
    let r = f.radius_cells;
    html! {
        <svg class="nmpc-arena motion-arena" viewBox={view_box(w, h)}
             xmlns="http://www.w3.org/2000/svg" role="img" aria-label={format!("NMPC at {:.1} s", f.time_s)}
             data-time={format!("{:.2}", f.time_s)}>
            { floor(grid) }
            { axes(grid.width(), grid.height()) }
            if let Some(plan) = &f.plan {
                { for plan.agents.iter().enumerate().map(|(i, a)| {
                    let pts: Vec<(f64, f64)> = a.waypoints.iter().map(|w| (w.x, w.y)).collect();
                    html! { <polyline class="planned-path" points={line(&pts)} fill="none" stroke={robot_style(i).colour}
                                      stroke-width="0.05" stroke-dasharray="0.12 0.1" opacity="0.4" /> }
                }) }
            }
            { for props.scenario.agents.iter().enumerate().map(|(i, agent)| {
                let style = robot_style(i);
                let (gx, gy) = at(agent.goal.x as f64, agent.goal.y as f64);
                html! {
                    <g class="nmpc-targets" data-robot={agent.name.to_string()} opacity="0.8">
                        { for agent.fetch.iter().enumerate().map(|(k, c)| {
                            let (fx, fy) = at(c.x as f64, c.y as f64);
                            html! { <Marker style={style} role={Role::Fetch} cx={fx} cy={fy} label={(k + 1).to_string()} /> }
                        }) }
                        <Marker style={style} role={Role::Goal} cx={gx} cy={gy} label={agent.name.to_string()} />
                    </g>
                }
            }) }
            { for f.robots.iter().enumerate().map(|(i, robot)| {
                let style = robot_style(props.scenario.agents.iter().position(|a| a.name.to_string() == robot.name).unwrap_or(i));
                let (cx, cy) = at(robot.pose.x, robot.pose.y);
                let tick = r.max(0.18) * 1.6;
                let (hx, hy) = (cx + tick * robot.pose.heading.cos(), cy - tick * robot.pose.heading.sin());
                html! {
                    <g class="nmpc-robot" data-robot={robot.name.clone()} data-finished={robot.finish_time_s.is_some().to_string()}>
                        <polyline class="trail" points={line(&robot.trail)} fill="none" stroke={style.colour}
                                  stroke-width="0.06" opacity="0.8" stroke-linejoin="round" />
                        <polyline class="reference" points={line(&robot.reference)} fill="none" stroke={REFERENCE}
                                  stroke-width="0.05" stroke-dasharray="0.08 0.06" />
                        // The horizon is short at the lab's speeds (N = 20 × 0.1 s at 0.22 m/s is
                        // under half a cell): a white halo under it and a dot per step keep it
                        // visible over the trail and the reference.
                        <polyline class="predicted-halo" points={line(&robot.predicted)} fill="none" stroke="#ffffff"
                                  stroke-width="0.2" stroke-linejoin="round" stroke-linecap="round" opacity="0.9" />
                        <polyline class="predicted" points={line(&robot.predicted)} fill="none" stroke={style.colour}
                                  stroke-width="0.1" stroke-linejoin="round" stroke-linecap="round" />
                        { for robot.predicted.iter().map(|&(x, y)| {
                            let (px, py) = at(x, y);
                            html! { <circle class="horizon-step" cx={fmt(px)} cy={fmt(py)} r="0.06" fill={style.colour}
                                            stroke="#ffffff" stroke-width="0.02" /> }
                        }) }
                        <circle class="footprint" cx={fmt(cx)} cy={fmt(cy)} r={fmt(r.max(0.08))} fill={style.colour}
                                fill-opacity="0.35" stroke={style.colour} stroke-width="0.04" />
                        <line x1={fmt(cx)} y1={fmt(cy)} x2={fmt(hx)} y2={fmt(hy)} stroke={style.colour}
                              stroke-width="0.06" stroke-linecap="round" />
                        <text x={fmt(cx)} y={fmt(cy - 0.22)} font-size="0.36" text-anchor="middle" fill="#1f2630"
                              font-weight="700">{ robot.name.clone() }</text>
                    </g>
                }
            }) }
            // A group of their own: a new mark must not shift the robots before it onto other
            // elements (yew matches a list from its end).
            <g class="collision-marks">
            { for f.collisions.iter().map(|c| {
                let (x, y) = at(c.x, c.y);
                html! { <path class="collision" d={format!("M{} {}l0.3 0.3m0 -0.3l-0.3 0.3", fmt(x - 0.15), fmt(y - 0.15))}
                              stroke={FLASH} stroke-width="0.08" stroke-linecap="round" /> }
            }) }
            </g>
        </svg>
    }
}
