//! Per-robot plots of one rollout over time: linear and angular velocity, heading error and
//! distance to the current waypoint, in SVG with a cursor at the shown time. Sized and
//! lettered to be read on a projector.

use super::runs::{ModeRun, RunSet};
use super::settings::ModeChoice;
use crate::components::marker::fmt;
use crate::palette::robot_style;
use planlab::robot::rollout::Sample;
use std::rc::Rc;
use yew::prelude::*;

/// At most this many points per line; the trace is thinned evenly.
const MAX_POINTS: usize = 500;
const WIDTH: f64 = 640.0;
const CHART_H: f64 = 78.0;
const GAP: f64 = 22.0;
const LEFT: f64 = 118.0;
const RIGHT: f64 = 12.0;

struct Series {
    label: &'static str,
    unit: &'static str,
    value: fn(&Sample) -> f64,
}

const SERIES: [Series; 4] = [
    Series {
        label: "linear v",
        unit: "m/s",
        value: |s| s.twist.linear,
    },
    Series {
        label: "angular ω",
        unit: "rad/s",
        value: |s| s.twist.angular,
    },
    Series {
        label: "heading err",
        unit: "rad",
        value: |s| s.heading_error,
    },
    Series {
        label: "dist to wp",
        unit: "m",
        value: |s| s.distance_m,
    },
];

/// One chart's line and its value range.
#[derive(PartialEq)]
struct Line {
    points: AttrValue,
    lo: f64,
    hi: f64,
}

fn line(samples: &[Sample], value: fn(&Sample) -> f64, t_end: f64, top: f64) -> Line {
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for s in samples {
        let v = value(s);
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if hi - lo < 1e-9 {
        hi = lo + 1.0;
    }
    let every = samples.len().div_ceil(MAX_POINTS).max(1);
    let x = |t: f64| LEFT + (WIDTH - LEFT - RIGHT) * t / t_end.max(1e-9);
    let y = |v: f64| top + CHART_H * (hi - v) / (hi - lo);
    let points: Vec<String> = samples
        .iter()
        .step_by(every)
        .chain(samples.last())
        .map(|s| format!("{},{}", fmt(x(s.time_s)), fmt(y(value(s)))))
        .collect();
    Line {
        points: points.join(" ").into(),
        lo,
        hi,
    }
}

#[derive(Properties, PartialEq)]
pub struct RobotPlotsProps {
    pub runs: Rc<RunSet>,
    pub mode: ModeChoice,
    pub robot: usize,
    pub time: f64,
}

#[function_component]
pub fn RobotPlots(props: &RobotPlotsProps) -> Html {
    let lines = use_memo(
        (props.runs.clone(), props.mode, props.robot),
        |(runs, mode, robot)| {
            runs.run(*mode)
                .map(|run| chart_lines(run, *robot))
                .unwrap_or_default()
        },
    );
    let Some(run) = props.runs.run(props.mode) else {
        return html! {};
    };
    let t_end = run.report.end_time_s;
    let name = run
        .report
        .robots
        .get(props.robot)
        .map(|r| r.name.to_string())
        .unwrap_or_default();
    let style = robot_style(props.robot);
    let height = SERIES.len() as f64 * (CHART_H + GAP) + 24.0;
    let cursor_x = LEFT + (WIDTH - LEFT - RIGHT) * (props.time / t_end.max(1e-9)).clamp(0.0, 1.0);
    html! {
        <figure class="robot-plots" data-robot={name.clone()}>
            <figcaption>{ format!("Robot {name}") }</figcaption>
            <svg viewBox={format!("0 0 {WIDTH} {}", fmt(height))} xmlns="http://www.w3.org/2000/svg"
                 role="img" aria-label={format!("Robot {name}: velocities, heading error and distance to the waypoint over time")}>
                { for SERIES.iter().zip(lines.iter()).enumerate().map(|(k, (series, l))| {
                    let top = k as f64 * (CHART_H + GAP) + 6.0;
                    let zero = top + CHART_H * l.hi / (l.hi - l.lo);
                    html! {
                        <g class="chart" data-series={series.label}>
                            <rect x={fmt(LEFT)} y={fmt(top)} width={fmt(WIDTH - LEFT - RIGHT)} height={fmt(CHART_H)}
                                  fill="#fbfaf7" stroke="#d9d4c7" stroke-width="1" />
                            <line x1={fmt(LEFT)} x2={fmt(WIDTH - RIGHT)} y1={fmt(zero)} y2={fmt(zero)}
                                  stroke="#b8b2a4" stroke-width="1" stroke-dasharray="4 3" />
                            <text x="4" y={fmt(top + CHART_H / 2.0 - 4.0)} font-size="15" font-weight="600" fill="#1f2630">{ series.label }</text>
                            <text x="4" y={fmt(top + CHART_H / 2.0 + 14.0)} font-size="13" fill="#555b66">{ series.unit }</text>
                            <text x={fmt(LEFT - 4.0)} y={fmt(top + 12.0)} font-size="13" text-anchor="end" fill="#555b66">{ format!("{:.2}", l.hi) }</text>
                            <text x={fmt(LEFT - 4.0)} y={fmt(top + CHART_H)} font-size="13" text-anchor="end" fill="#555b66">{ format!("{:.2}", l.lo) }</text>
                            <polyline points={l.points.clone()} fill="none" stroke={style.colour} stroke-width="2"
                                      stroke-linejoin="round" />
                        </g>
                    }
                }) }
                <text x={fmt(LEFT)} y={fmt(height - 4.0)} font-size="13" fill="#555b66">{ "0 s" }</text>
                <text x={fmt(WIDTH - RIGHT)} y={fmt(height - 4.0)} font-size="13" text-anchor="end" fill="#555b66">{ format!("{t_end:.0} s") }</text>
                <line class="cursor" x1={fmt(cursor_x)} x2={fmt(cursor_x)} y1="0" y2={fmt(height - 20.0)}
                      stroke="#1f2630" stroke-width="1.5" />
            </svg>
        </figure>
    }
}

fn chart_lines(run: &ModeRun, robot: usize) -> Vec<Line> {
    let t_end = run.report.end_time_s;
    let samples = run.trace.get(robot).map(Vec::as_slice).unwrap_or_default();
    SERIES
        .iter()
        .enumerate()
        .map(|(k, s)| line(samples, s.value, t_end, k as f64 * (CHART_H + GAP) + 6.0))
        .collect()
}
