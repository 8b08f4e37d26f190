//! The solve time per robot per control step over the most recent ticks, with the browser
//! floor of issue 7 (3 ms at N = 20) drawn as a line when it is in range.

use crate::components::marker::fmt;
use yew::prelude::*;

const W: f64 = 320.0;
const H: f64 = 64.0;
/// Issue 7's floor for the browser at N = 20.
pub const BROWSER_FLOOR_MS: f64 = 3.0;

#[derive(Properties, PartialEq)]
pub struct SparklineProps {
    pub values: Vec<f64>,
    /// How many values the line spans when full.
    pub capacity: usize,
}

#[function_component]
pub fn Sparkline(props: &SparklineProps) -> Html {
    let top = props.values.iter().copied().fold(0.05, f64::max) * 1.1;
    let x = |k: usize| W * k as f64 / props.capacity.max(2).saturating_sub(1) as f64;
    let y = |v: f64| H - H * v / top;
    let points: Vec<String> = props
        .values
        .iter()
        .enumerate()
        .map(|(k, &v)| format!("{},{}", fmt(x(k)), fmt(y(v))))
        .collect();
    let last = props.values.last().copied().unwrap_or(0.0);
    html! {
        <figure class="spark">
            <svg class="sparkline" viewBox={format!("0 0 {W} {H}")} preserveAspectRatio="none"
                 xmlns="http://www.w3.org/2000/svg" role="img"
                 aria-label={format!("solve time per step, last {last:.3} ms, highest shown {:.3} ms", top / 1.1)}>
                if top > BROWSER_FLOOR_MS {
                    <line x1="0" x2={fmt(W)} y1={fmt(y(BROWSER_FLOOR_MS))} y2={fmt(y(BROWSER_FLOOR_MS))}
                          stroke="#c62828" stroke-width="1" stroke-dasharray="4 3" vector-effect="non-scaling-stroke" />
                }
                <polyline points={points.join(" ")} fill="none" stroke="#1d5f86" stroke-width="1.5"
                          vector-effect="non-scaling-stroke" />
            </svg>
            <figcaption>{ format!("solve time per robot per step: now {last:.3} ms · scale 0–{:.3} ms", top) }</figcaption>
        </figure>
    }
}
