//! The growing tree, y up like the grid: every stage's tree (the stage being grown darker)
//! on a canvas ([`TreeEdges`]), and over it in SVG the walls, the robot's stops, the edges
//! RRT* just rewired (new edge solid vermillion, the edge it replaced dashed), the best path
//! so far in bold and the last sample.

use super::session::RrtSession;
use super::tree_edges::{view_box, StageEdges, TreeEdges};
use crate::components::grid_view::WALL;
use crate::components::marker::{Marker, Role};
use crate::palette::robot_style;
use planlab::continuous::geometry::Point;
use planlab::scenario::Scenario;
use std::fmt::Write;
use std::rc::Rc;
use yew::prelude::*;

const REWIRED: &str = "#D55E00";
const SAMPLE: &str = "#1f2630";

/// Point in the arena → SVG user units (one per cell, y down).
fn to_svg(height: f64, p: Point) -> (f64, f64) {
    (p.x, height - 1.0 - p.y)
}

fn segment(d: &mut String, height: f64, a: Point, b: Point) {
    let ((x0, y0), (x1, y1)) = (to_svg(height, a), to_svg(height, b));
    let _ = write!(d, "M{x0:.3} {y0:.3}L{x1:.3} {y1:.3}");
}

pub fn tree_view(scenario: &Scenario, session: &RrtSession) -> Html {
    let grid = &scenario.grid;
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let agent = session.settings.agent;
    let style = robot_style(agent);
    let search = session.search();
    let current = search.current_stage();

    let walls: Html = grid
        .obstacles()
        .map(|c| {
            let (x, y) = to_svg(h, Point::new(c.x as f64, c.y as f64));
            html! { <rect class="rrt-wall" x={format!("{:.2}", x - 0.5)} y={format!("{:.2}", y - 0.5)}
                          width="1.01" height="1.01" fill={WALL} shape-rendering="crispEdges" /> }
        })
        .collect();

    let trees: Vec<StageEdges> = search
        .stages()
        .iter()
        .enumerate()
        .map(|(k, stage)| StageEdges {
            edges: stage.tree().edges().collect(),
            current: k == current,
        })
        .collect();

    let (mut new_edges, mut old_edges, mut rewired) = (String::new(), String::new(), 0usize);
    for r in session.recent_rewires() {
        segment(&mut new_edges, h, r.new_parent, r.node);
        segment(&mut old_edges, h, r.old_parent, r.node);
        rewired += 1;
    }

    let best: Html = session
        .best_paths()
        .iter()
        .enumerate()
        .map(|(k, path)| {
            let points: Vec<String> = path
                .iter()
                .map(|&p| {
                    let (x, y) = to_svg(h, p);
                    format!("{x:.3},{y:.3}")
                })
                .collect();
            html! {
                <polyline class="best-path" data-stage={k.to_string()} points={points.join(" ")}
                          stroke={style.colour} stroke-width="5" stroke-linejoin="round" stroke-linecap="round"
                          vector-effect="non-scaling-stroke" fill="none" />
            }
        })
        .collect();

    let a = &scenario.agents[agent];
    let marker = |role: Role, c: planlab::grid::Cell, label: String| {
        let (x, y) = to_svg(h, Point::new(c.x as f64, c.y as f64));
        html! { <Marker style={style} role={role} cx={x} cy={y} label={label} /> }
    };
    let stops: Html = std::iter::once(marker(Role::Start, a.start, a.name.to_string()))
        .chain(
            a.fetch
                .iter()
                .enumerate()
                .map(|(i, &f)| marker(Role::Fetch, f, (i + 1).to_string())),
        )
        .chain(std::iter::once(marker(
            Role::Goal,
            a.goal,
            a.name.to_string(),
        )))
        .collect();

    let last = session.last_sample().map(|s| {
        let (x, y) = to_svg(h, s.sample);
        let (class, fill) = if s.added {
            ("last-sample added", SAMPLE)
        } else {
            ("last-sample rejected", "none")
        };
        html! { <circle class={class} cx={format!("{x:.3}")} cy={format!("{y:.3}")} r="0.09"
        fill={fill} stroke={SAMPLE} stroke-width="0.03" /> }
    });

    let label = format!(
        "{} tree of robot {}: {} samples, stage {} of {}",
        algo_label(session),
        a.name,
        session.samples(),
        (current + 1).min(search.stages().len()),
        search.stages().len()
    );
    let (left, top, width, tall) = view_box((w, h));
    html! {
        <div class="rrt-arena">
        <TreeEdges stages={Rc::new(trees)} arena={(w, h)} />
        <svg class="rrt-tree" role="img" aria-label={label}
             viewBox={format!("{left:.1} {top:.1} {width:.1} {tall:.1}")}
             preserveAspectRatio="xMidYMid meet">
            // The floor is the canvas's, under the trees; the SVG draws the arena's edge.
            <rect x="-0.5" y="-0.5" width={w.to_string()} height={h.to_string()} fill="none"
                  stroke={WALL} stroke-width="0.06" />
            { walls }
            <path class="rewired-old" d={old_edges} stroke={REWIRED} stroke-width="1.5" stroke-dasharray="3 3"
                  vector-effect="non-scaling-stroke" fill="none" opacity="0.7" />
            <path class="rewired" data-edges={rewired.to_string()} d={new_edges} stroke={REWIRED}
                  stroke-width="2.5" vector-effect="non-scaling-stroke" fill="none" />
            { best }
            // The start, fetch and goal markers over the tree (a grown tree would cover
            // them), a little transparent so the edges beneath still show.
            <g class="stops" opacity="0.85">{ stops }</g>
            { last }
        </svg>
        </div>
    }
}

pub fn algo_label(session: &RrtSession) -> &'static str {
    match session.settings.algo {
        planlab::continuous::tree::TreeAlgo::Rrt => "RRT",
        planlab::continuous::tree::TreeAlgo::RrtStar => "RRT*",
    }
}
