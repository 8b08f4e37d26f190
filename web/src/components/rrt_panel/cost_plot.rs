//! RRT*'s best cost against iterations: one step line per stage (the cost only drops, at the
//! samples where a shorter path was found), and the stage's exact shortest length (from the
//! core's visibility graph) as a dashed floor, so one sees how close the tree has come.

use super::session::RrtSession;
use crate::palette::robot_style;
use std::fmt::Write;
use yew::prelude::*;

const WIDTH: f64 = 430.0;
const HEIGHT: f64 = 170.0;
const LEFT: f64 = 46.0;
const RIGHT: f64 = 10.0;
const TOP: f64 = 10.0;
const BOTTOM: f64 = 30.0;
const OPTIMUM: &str = "#009E73";

pub fn cost_plot(session: &RrtSession) -> Html {
    let costs = session.costs();
    let optimal = session.optimal();
    let samples_max = session.settings.params.samples.max(1) as f64;
    let Some(first) = costs.iter().map(|c| c.cost).reduce(f64::max) else {
        return html! {
            <p class="cost-plot-empty">{ "The cost plot starts when the first path is found." }</p>
        };
    };
    let floor = optimal
        .iter()
        .flatten()
        .chain(costs.iter().map(|c| &c.cost))
        .copied()
        .fold(f64::INFINITY, f64::min);
    let (lo, hi) = (floor * 0.97, first * 1.03 + 1e-9);
    let px = |s: f64| LEFT + (s / samples_max) * (WIDTH - LEFT - RIGHT);
    let py = |c: f64| TOP + (hi - c) / (hi - lo) * (HEIGHT - TOP - BOTTOM);
    let colour = robot_style(session.settings.agent).colour;
    let stages = session.search().stages();

    let lines: Html = (0..stages.len())
        .map(|k| {
            let mut points = String::new();
            let mut previous: Option<f64> = None;
            for c in costs.iter().filter(|c| c.stage == k) {
                let x = px(c.samples as f64);
                if let Some(p) = previous {
                    let _ = write!(points, "{x:.1},{:.1} ", py(p));
                }
                let _ = write!(points, "{x:.1},{:.1} ", py(c.cost));
                previous = Some(c.cost);
            }
            let Some(last) = previous else {
                return Html::default();
            };
            // Held flat to the stage's current sample count.
            let reached = px(stages[k].samples_done() as f64);
            let _ = write!(points, "{reached:.1},{:.1}", py(last));
            let dash = if k % 2 == 1 { "6 3" } else { "none" };
            html! {
                <polyline class="cost-line" data-stage={k.to_string()} points={points} stroke={colour}
                          stroke-width="2.5" stroke-dasharray={dash} fill="none" />
            }
        })
        .collect();
    let floors: Html = optimal
        .iter()
        .enumerate()
        .filter_map(|(k, o)| o.map(|o| (k, o)))
        .filter(|(k, _)| costs.iter().any(|c| c.stage == *k))
        .map(|(k, o)| {
            let y = format!("{:.1}", py(o));
            html! {
                <line class="optimum" data-stage={k.to_string()} x1={LEFT.to_string()} x2={(WIDTH - RIGHT).to_string()}
                      y1={y.clone()} y2={y} stroke={OPTIMUM} stroke-width="1.5" stroke-dasharray="4 3" />
            }
        })
        .collect();
    let axis = "#6b6f78";
    html! {
        <svg class="cost-plot" viewBox={format!("0 0 {WIDTH} {HEIGHT}")} role="img"
             aria-label="Best path cost against samples, per stage, with the exact shortest length dashed">
            <line x1={LEFT.to_string()} y1={TOP.to_string()} x2={LEFT.to_string()} y2={(HEIGHT - BOTTOM).to_string()} stroke={axis} />
            <line x1={LEFT.to_string()} y1={(HEIGHT - BOTTOM).to_string()} x2={(WIDTH - RIGHT).to_string()} y2={(HEIGHT - BOTTOM).to_string()} stroke={axis} />
            <text x={(LEFT - 4.0).to_string()} y={(TOP + 8.0).to_string()} text-anchor="end" font-size="11">{ format!("{hi:.2}") }</text>
            <text x={(LEFT - 4.0).to_string()} y={(HEIGHT - BOTTOM).to_string()} text-anchor="end" font-size="11">{ format!("{lo:.2}") }</text>
            <text x={LEFT.to_string()} y={(HEIGHT - 12.0).to_string()} font-size="11">{ "0" }</text>
            <text x={(WIDTH - RIGHT).to_string()} y={(HEIGHT - 12.0).to_string()} text-anchor="end" font-size="11">
                { format!("{} samples per stage", session.settings.params.samples) }</text>
            <text x={((LEFT + WIDTH) / 2.0).to_string()} y={(HEIGHT - 2.0).to_string()} text-anchor="middle" font-size="11" fill={axis}>
                { "best cost per stage (stage 2 dashed) · green: exact shortest" }</text>
            { floors }
            { lines }
        </svg>
    }
}
