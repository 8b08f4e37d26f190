//! The real arena: the four corner markers (camera side and simulation side, both editable,
//! or pasted as a small YAML or the `x:`/`y:` lines of the markers' pose messages), the
//! perspective transform they give, and the real-arena waypoint files for download — whole
//! and per stage, exactly as `planlab export-real` writes them.

use super::plan_source::LoadedPlan;
use crate::browser;
use crate::components::marker::fmt;
use crate::components::widgets::arena::floor;
use planlab::robot::arena::{parse_markers, Arena, CORNER_IDS, LAB_SIM_CORNERS};
use planlab::robot::collision::Point;
use planlab::robot::export::{real_arena_files, stages_of, CornerPreset, StageNames};
use planlab::robot::rollout::Hold;
use planlab::scenario::Scenario;
use std::rc::Rc;
use web_sys::{HtmlInputElement, HtmlTextAreaElement};
use yew::prelude::*;

/// Marker positions (m) until the user gives the arena's own: about a 1.1 m × 0.8 m arena.
const EXAMPLE_REAL: [Point; 4] = [(-0.52, 0.41), (0.55, 0.43), (0.57, -0.38), (-0.50, -0.40)];
const CORNER_NAMES: [&str; 4] = ["top left", "top right", "bottom right", "bottom left"];
/// File name of the whole plan; stages are named by the chosen [`StageNames`], as the CLI
/// names them.
const WHOLE_FILE: &str = "cbs_output_real.yaml";

/// The arena with the four corner markers where the simulation side puts them, so a corner
/// preset's effect is seen: the course's (0, 0)…(10, 10) sit on cell centres, the student's
/// (−1, −1)…(10, 10) one cell outside the map.
fn markers_on_the_arena(scenario: &Scenario, sim: &[Point; 4]) -> Html {
    let grid = &scenario.grid;
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    // Grid units to the floor's SVG frame (cell centres at integers, y up).
    let to_svg = |p: Point| (p.0 + 0.5, h - 0.5 - p.1);
    let pts: Vec<Point> = sim.iter().map(|&p| to_svg(p)).collect();
    let (mut lo_x, mut lo_y, mut hi_x, mut hi_y) = (0.0f64, 0.0f64, w, h);
    for p in &pts {
        lo_x = lo_x.min(p.0);
        lo_y = lo_y.min(p.1);
        hi_x = hi_x.max(p.0);
        hi_y = hi_y.max(p.1);
    }
    let pad = 0.8;
    let view = format!(
        "{} {} {} {}",
        fmt(lo_x - pad),
        fmt(lo_y - pad),
        fmt(hi_x - lo_x + 2.0 * pad),
        fmt(hi_y - lo_y + 2.0 * pad)
    );
    let outline: Vec<String> = pts
        .iter()
        .map(|p| format!("{},{}", fmt(p.0), fmt(p.1)))
        .collect();
    html! {
        <svg class="marker-arena" viewBox={view} width="220" role="img"
             aria-label="Corner markers on the arena">
            { floor(grid) }
            <polygon points={outline.join(" ")} fill="none" stroke="#1565c0" stroke-width="0.06" stroke-dasharray="0.2 0.12" />
            { for pts.iter().zip(CORNER_IDS).map(|(p, id)| html! {
                <g class="corner-marker" data-corner={id.to_string()}>
                    <rect x={fmt(p.0 - 0.3)} y={fmt(p.1 - 0.3)} width="0.6" height="0.6" fill="#1565c0" />
                    <text x={fmt(p.0)} y={fmt(p.1 - 0.45)} font-size="0.55" text-anchor="middle">{ id.to_string() }</text>
                </g>
            }) }
        </svg>
    }
}

/// The corner preset whose simulation corners these are, or "custom".
fn corner_choice(sim: &[Point; 4]) -> &'static str {
    CornerPreset::ALL
        .into_iter()
        .find(|c| c.sim_corners() == *sim)
        .map_or("custom", CornerPreset::name)
}

#[derive(Clone, Copy, PartialEq)]
struct Corners {
    real: [Point; 4],
    sim: [Point; 4],
}

#[derive(Properties, PartialEq)]
pub struct CalibrationProps {
    pub scenario: Rc<Scenario>,
    pub loaded: Option<Rc<LoadedPlan>>,
    pub holds: Vec<Hold>,
    /// Run the rollouts on this arena, every point through its markers' homography.
    pub on_arena: Callback<Arena>,
}

#[function_component]
pub fn Calibration(props: &CalibrationProps) -> Html {
    let corners = use_state(|| Corners {
        real: EXAMPLE_REAL,
        sim: LAB_SIM_CORNERS,
    });
    let message = use_state(|| None::<String>);
    let stage_names = use_state(|| StageNames::Planlab);
    let paste_ref = use_node_ref();
    let arena = Arena::new(corners.real, corners.sim);

    // One number input per coordinate; an unreadable entry is ignored until it reads.
    let coordinate = |side_real: bool, k: usize, axis: usize| {
        let c = *corners;
        let value = if side_real { c.real[k] } else { c.sim[k] };
        let v = if axis == 0 { value.0 } else { value.1 };
        let corners = corners.clone();
        let onchange = Callback::from(move |e: Event| {
            let Some(v) = e
                .target_dyn_into::<HtmlInputElement>()
                .and_then(|i| i.value().trim().parse::<f64>().ok())
            else {
                return;
            };
            let mut next = *corners;
            let side = if side_real {
                &mut next.real
            } else {
                &mut next.sim
            };
            if axis == 0 {
                side[k].0 = v
            } else {
                side[k].1 = v
            }
            corners.set(next);
        });
        let label = format!(
            "id{} {} {}",
            CORNER_IDS[k],
            if side_real { "camera" } else { "simulation" },
            if axis == 0 { "x" } else { "y" }
        );
        html! {
            <input type="number" step="0.01" value={v.to_string()} aria-label={label}
                   data-corner={CORNER_IDS[k].to_string()} data-side={if side_real { "real" } else { "sim" }}
                   data-axis={if axis == 0 { "x" } else { "y" }} {onchange} />
        }
    };
    let read_paste = {
        let (corners, message, paste_ref) = (corners.clone(), message.clone(), paste_ref.clone());
        Callback::from(move |_: MouseEvent| {
            let Some(area) = paste_ref.cast::<HtmlTextAreaElement>() else {
                return;
            };
            match parse_markers(&area.value()) {
                Ok((real, sim)) => {
                    corners.set(Corners { real, sim });
                    message.set(Some("markers read".into()));
                }
                Err(e) => message.set(Some(format!("pasted markers: {e}"))),
            }
        })
    };
    let downloads = match (&arena, &props.loaded) {
        (Ok(arena), Some(loaded)) => {
            match stages_of(Some(&props.scenario), &loaded.given, &loaded.joined) {
                Ok(stages) => {
                    let files = real_arena_files(arena, &loaded.joined, &stages, &props.holds);
                    let stem = WHOLE_FILE.trim_end_matches(".yaml");
                    let count = files.stages.len();
                    let mut all = vec![(WHOLE_FILE.to_owned(), files.whole)];
                    let mut naming_problem = None;
                    for (k, text) in files.stages.into_iter().enumerate() {
                        match stage_names.file_name(stem, k + 1, count) {
                            Ok(name) => all.push((name, text)),
                            Err(e) => naming_problem = Some(e),
                        }
                    }
                    html! { <>
                        if let Some(problem) = naming_problem {
                            <p class="note bad">{ format!("stage names: {problem}") }</p>
                        }
                        <div class="button-row">
                        { for all.into_iter().map(|(name, text)| {
                            let message = message.clone();
                            let file = name.clone();
                            html! {
                                <button data-download={name.clone()} title="Waypoints in the camera frame (m), cbs_output.yaml schema"
                                        onclick={Callback::from(move |_: MouseEvent| {
                                            if let Err(m) = browser::download(&file, "application/x-yaml", &text) {
                                                message.set(Some(m));
                                            }
                                        })}>{ format!("⇩ {name}") }</button>
                            }
                        }) }
                        </div>
                    </> }
                }
                Err(e) => html! { <p class="note bad">{ format!("stages: {e}") }</p> },
            }
        }
        (Ok(_), None) => {
            html! { <p class="note">{ "Load a plan to export its real-arena waypoints." }</p> }
        }
        (Err(_), _) => html! {},
    };
    html! {
        <section class="motion-calibration" aria-label="Real arena calibration">
            <h3>{ "Real arena" }</h3>
            <table class="corners">
                <thead><tr><th scope="col">{ "marker" }</th><th scope="col" colspan="2">{ "camera (m)" }</th>
                    <th scope="col" colspan="2">{ "simulation (cells)" }</th></tr></thead>
                <tbody>
                { for (0..4).map(|k| html! {
                    <tr>
                        <th scope="row">{ format!("id{} {}", CORNER_IDS[k], CORNER_NAMES[k]) }</th>
                        <td>{ coordinate(true, k, 0) }</td><td>{ coordinate(true, k, 1) }</td>
                        <td>{ coordinate(false, k, 0) }</td><td>{ coordinate(false, k, 1) }</td>
                    </tr>
                }) }
                </tbody>
            </table>
            <p class="corner-presets" data-corners={corner_choice(&corners.sim)}>
                { "Simulation corners: " }
                { for CornerPreset::ALL.into_iter().map(|c| {
                    let corners = corners.clone();
                    let label = match c {
                        CornerPreset::Course => "course (0, 0)…(10, 10), Week_08 script",
                        CornerPreset::Student => "student (−1, −1)…(10, 10), ROS scripts",
                    };
                    html! {
                        <button class={classes!("small", (corner_choice(&corners.sim) == c.name()).then_some("chosen"))}
                                data-cmd={format!("corners-{}", c.name())}
                                onclick={Callback::from(move |_: MouseEvent| corners.set(Corners { sim: c.sim_corners(), ..*corners }))}>
                            { label }
                        </button>
                    }
                }) }
                { format!(" · in use: {}", corner_choice(&corners.sim)) }
            </p>
            { markers_on_the_arena(&props.scenario, &corners.sim) }
            <details class="paste">
                <summary>{ "Paste markers" }</summary>
                <textarea ref={paste_ref} rows="5" aria-label="Marker positions to read"
                          placeholder="id500: [-0.52, 0.41]\nid501: [0.55, 0.43]\n… or the x:/y: lines of the four pose messages" />
                <button class="small" data-cmd="read-markers" onclick={read_paste}>{ "Read markers" }</button>
            </details>
            if let Some(m) = &*message {
                <p class="note calibration-message" role="status">{ m }</p>
            }
            { match &arena {
                Ok(arena) => {
                    let h = arena.sim_to_real_matrix();
                    let cell = arena.cell_size_m();
                    html! { <>
                        <p class="transform" data-cell-size={format!("{cell:.6}")}>
                            { "sim → real: " }
                            <code>{ (0..3).map(|r| format!("[{:.5} {:.5} {:.5}]", h[(r, 0)], h[(r, 1)], h[(r, 2)])).collect::<Vec<_>>().join(" ") }</code>
                            { format!(" · {cell:.4} m per cell ") }
                            <button class="small" data-cmd="use-arena" title="Roll out on the real arena: every point through the markers' homography, with the lab robots (turtlebot3-lab) if the preset's walls are solid"
                                    onclick={{ let arena = arena.clone(); props.on_arena.reform(move |_: MouseEvent| arena.clone()) }}>{ "Roll out on this arena" }</button>
                        </p>
                        <p class="stage-names">
                            <label>{ "Stage files named " }
                                <select data-setting="stage-names" onchange={{
                                    let stage_names = stage_names.clone();
                                    Callback::from(move |e: Event| {
                                        if let Some(n) = e.target_dyn_into::<web_sys::HtmlSelectElement>().and_then(|s| StageNames::from_name(&s.value())) {
                                            stage_names.set(n);
                                        }
                                    })
                                }}>
                                { for StageNames::ALL.into_iter().map(|n| html! {
                                    <option value={n.name()} selected={n == *stage_names} title={n.help()}>{ format!("{}: {}", n.name(), n.help()) }</option>
                                }) }
                                </select>
                            </label>
                        </p>
                        { downloads }
                        <p class="note which-script" data-note="which-script">
                            { "Which file goes where: the lab's ROS scripts (goal_pose_solution_multi.py) read the \
                               simulation stage files — cbs_output_1_fetch.yaml and cbs_output_rrt_2.yaml, from \
                               planlab convert --split --stage-names lab-ros or the files panel — and transform them \
                               to the camera frame themselves, so these real-arena files would be transformed twice; \
                               they are for a follower that takes metres, or to check the transform. The PyBullet \
                               scripts read the simulation cbs_output.yaml (final_challenge.py: \
                               ./final_challenge/cbs_output.yaml)." }
                        </p>
                    </> }
                }
                Err(e) => html! { <p class="note bad" role="alert">{ format!("markers: {e}") }</p> },
            } }
        </section>
    }
}
