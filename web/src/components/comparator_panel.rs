//! The planner comparator: runs the chosen continuous planners on the current scenario with
//! one seed through the core's `continuous::compare` and shows path length, planning time
//! (performance.now() around each planner), tree nodes and smoothness (total turning angle)
//! in a table, and the core's side-by-side plots (obstacles, starts, fetch points, goals,
//! paths, trees), which can be downloaded as SVG. The core's `Comparison` stepper runs under
//! the frame budget ([`run_frame`]): a CBS planner is stepped a roadmap piece, a low-level
//! search or a node at a time, so no frame waits for one that runs to its node limit, and the
//! table fills in (with progress) as planners finish. The hybrid planner takes the planner of
//! each stage of each robot from the panel (grid A*, RRT or RRT*).

use crate::browser::{self, now_ms};
use crate::frame_budget::{run_frame, Flow};
use crate::frame_loop::FrameLoop;
use planlab::continuous::compare::{svg, Comparison, Entry};
use planlab::continuous::hybrid::{StageChoice, StagePlanner};
use planlab::continuous::{ContinuousAlgo, Params};
use planlab::scenario::Scenario;
use planlab::stepper::{Step, Stepper};
use std::rc::Rc;
use web_sys::HtmlInputElement;
use yew::prelude::*;

/// Every planner the core exposes, by its command-line name.
const PLANNERS: [(&str, &str); 5] = [
    ("rrt", "RRT (each robot alone)"),
    ("rrt-star", "RRT* (each robot alone)"),
    ("cbs-rrt", "CBS over RRT"),
    ("cbs-rrt-star", "CBS over RRT*"),
    ("hybrid", "hybrid (a planner per stage)"),
];

/// The planners a hybrid stage may use, by the names `StagePlanner::parse` reads.
const STAGE_PLANNERS: [(&str, &str, StagePlanner); 3] = [
    ("astar", "grid A*", StagePlanner::GridAStar),
    ("rrt", "RRT", StagePlanner::Rrt),
    ("rrt-star", "RRT*", StagePlanner::RrtStar),
];

/// The seed's choice (A* to each fetch point, RRT* to the goal) for every robot's stages.
fn default_stage_planners(scenario: &Scenario) -> Vec<Vec<StagePlanner>> {
    StageChoice::AStarThenRrtStar
        .resolve(scenario)
        .unwrap_or_default()
}

/// The user's per-stage choice while it still fits the scenario (same robots, same number of
/// stages each), else the default.
fn stage_planners(
    chosen: &Option<Vec<Vec<StagePlanner>>>,
    scenario: &Scenario,
) -> Vec<Vec<StagePlanner>> {
    let default = default_stage_planners(scenario);
    match chosen {
        Some(c)
            if c.len() == default.len()
                && c.iter().zip(&default).all(|(a, b)| a.len() == b.len()) =>
        {
            c.clone()
        }
        _ => default,
    }
}

#[derive(Properties, PartialEq)]
pub struct ComparatorPanelProps {
    pub scenario: Rc<Scenario>,
}

/// A run in progress or done, as shown: the scenario it was for, the entries so far and the
/// planners still to finish.
#[derive(Clone)]
struct Run {
    scenario: Rc<Scenario>,
    pending: Vec<ContinuousAlgo>,
    entries: Vec<Entry>,
}

/// The core's comparison, stepped by the frame loop; the page's clock times each planner.
type Stepped = Comparison<fn() -> f64>;

impl Run {
    fn of(scenario: Rc<Scenario>, comparison: &Stepped) -> Run {
        Run {
            scenario,
            pending: comparison.pending().cloned().collect(),
            entries: comparison.entries().to_vec(),
        }
    }
}

#[function_component]
pub fn ComparatorPanel(props: &ComparatorPanelProps) -> Html {
    let chosen = use_state(|| vec![true, true, false, true, true]);
    let samples = use_state(|| 2000u32);
    let seed = use_state(|| 1u64);
    let run = use_state(|| None::<Run>);
    let comparison = use_mut_ref(|| None::<Stepped>);
    let error = use_state(|| None::<String>);
    let stage_choice = use_state(|| None::<Vec<Vec<StagePlanner>>>);
    let stages = stage_planners(&stage_choice, &props.scenario);

    // While planners are pending, each frame steps the comparison for the frame's budget
    // (handing the frame back early when a planner finishes, so its row shows at once). The
    // table is set again only then (its plots are drawn anew), not every frame.
    let running = run.as_ref().is_some_and(|r| !r.pending.is_empty());
    {
        let (run, comparison) = (run.clone(), comparison.clone());
        use_effect_with(running, move |&running| {
            let scenario = run.as_ref().map(|r| r.scenario.clone());
            let frames = running.then_some(scenario).flatten().map(|scenario| {
                let mut finished = 0;
                FrameLoop::start(move |_| {
                    let mut stepped = comparison.borrow_mut();
                    let Some(c) = stepped.as_mut() else { return };
                    run_frame(u64::MAX, || match c.step() {
                        Step::Working(None) => Flow::More,
                        Step::Working(Some(_)) | Step::Finished(_) => Flow::Stop,
                    });
                    if c.entries().len() != finished || c.pending().next().is_none() {
                        finished = c.entries().len();
                        run.set(Some(Run::of(scenario.clone(), c)));
                    }
                })
            });
            move || drop(frames)
        });
    }

    let on_toggle = |i: usize| {
        let chosen = chosen.clone();
        Callback::from(move |_: Event| {
            let mut c = (*chosen).clone();
            c[i] = !c[i];
            chosen.set(c);
        })
    };
    let number_input = |state: UseStateHandle<u64>, max: u64| {
        Callback::from(move |e: InputEvent| {
            let input: HtmlInputElement = e.target_unchecked_into();
            if let Ok(v) = input.value().parse::<u64>() {
                state.set(v.min(max));
            }
        })
    };
    let on_samples = {
        let samples = samples.clone();
        Callback::from(move |e: InputEvent| {
            let input: HtmlInputElement = e.target_unchecked_into();
            if let Ok(v) = input.value().parse::<u32>() {
                samples.set(v);
            }
        })
    };
    let on_run = {
        let (run, chosen, scenario, comparison, stages) = (
            run.clone(),
            chosen.clone(),
            props.scenario.clone(),
            comparison.clone(),
            stages.clone(),
        );
        let (samples, seed) = (*samples, *seed);
        Callback::from(move |_: MouseEvent| {
            let algos: Vec<ContinuousAlgo> = PLANNERS
                .iter()
                .zip(chosen.iter())
                .filter(|(_, &on)| on)
                .filter_map(|((name, _), _)| match ContinuousAlgo::parse(name)? {
                    ContinuousAlgo::Hybrid(_) => Some(ContinuousAlgo::Hybrid(
                        StageChoice::PerStage(stages.clone()),
                    )),
                    algo => Some(algo),
                })
                .collect();
            let params = Params {
                samples,
                ..Params::default()
            };
            let stepped: Stepped =
                Comparison::new((*scenario).clone(), &algos, params, seed, now_ms);
            run.set(Some(Run::of(scenario.clone(), &stepped)));
            *comparison.borrow_mut() = Some(stepped);
        })
    };
    // Stop keeps the planners finished so far and drops the rest.
    let on_stop = {
        let (run, comparison) = (run.clone(), comparison.clone());
        Callback::from(move |_: MouseEvent| {
            comparison.borrow_mut().take();
            if let Some(shown) = run.as_ref() {
                run.set(Some(Run {
                    pending: Vec::new(),
                    ..shown.clone()
                }));
            }
        })
    };
    let on_download = {
        let (run, error) = (run.clone(), error.setter());
        Callback::from(move |_: MouseEvent| {
            if let Some(r) = run.as_ref() {
                let text = svg(&r.scenario, &r.entries);
                if let Err(m) = browser::download("planlab-compare.svg", "image/svg+xml", &text) {
                    error.set(Some(m));
                }
            }
        })
    };

    let checkboxes: Html = PLANNERS
        .iter()
        .enumerate()
        .map(|(i, (name, label))| {
            let id = format!("compare-{name}");
            html! {
                <label class="compare-choice" for={id.clone()}>
                    <input type="checkbox" id={id} checked={chosen[i]} onchange={on_toggle(i)} />
                    { format!(" {label}") }
                </label>
            }
        })
        .collect();
    let on_stage = |agent: usize, stage: usize| {
        let (stage_choice, stages) = (stage_choice.setter(), stages.clone());
        Callback::from(move |e: Event| {
            let select: web_sys::HtmlSelectElement = e.target_unchecked_into();
            if let Some(p) = StagePlanner::parse(&select.value()) {
                let mut s = stages.clone();
                s[agent][stage] = p;
                stage_choice.set(Some(s));
            }
        })
    };
    let stage_rows: Html = props
        .scenario
        .agents
        .iter()
        .zip(&stages)
        .enumerate()
        .map(|(i, (agent, planners))| {
            let selects: Html = planners
                .iter()
                .enumerate()
                .map(|(k, &p)| {
                    let options: Html = STAGE_PLANNERS
                        .iter()
                        .map(|&(value, label, sp)| html! { <option {value} selected={sp == p}>{ label }</option> })
                        .collect();
                    let to = if k + 1 == planners.len() { "goal".to_owned() } else { format!("fetch point {}", k + 1) };
                    html! {
                        <label class="stage-choice">{ format!("to {to} ") }
                            <select id={format!("hybrid-{i}-{k}")} onchange={on_stage(i, k)}>{ options }</select>
                        </label>
                    }
                })
                .collect();
            html! { <div class="stage-row"><span class="stage-robot">{ format!("robot {}", agent.name) }</span>{ selects }</div> }
        })
        .collect();
    let stale = run
        .as_ref()
        .is_some_and(|r| !running && *r.scenario != *props.scenario);
    html! {
        <section class="panel comparator-panel" aria-label="Planner comparator">
            <h2>{ "Compare planners" }</h2>
            <div class="compare-choices" role="group" aria-label="Planners to run">{ checkboxes }</div>
            <details class="hybrid-stages">
                <summary>{ "Hybrid: the planner of each stage" }</summary>
                { stage_rows }
                <p class="note">{ "All stages are then coordinated by continuous-time CBS." }</p>
            </details>
            <div class="compare-settings">
                <label>{ "Samples per stage " }
                    <input type="number" id="compare-samples" min="1" max="1000000" step="100"
                           value={samples.to_string()} oninput={on_samples} /></label>
                <label>{ "Seed " }
                    <input type="number" id="compare-seed" min="0" max="9999"
                           value={seed.to_string()} oninput={number_input(seed.clone(), 9999)} /></label>
                <button id="compare-run" onclick={on_run} disabled={running || !chosen.iter().any(|&c| c)}>
                    { if running { "Running…" } else { "Run" } }</button>
                if running {
                    <button id="compare-stop" onclick={on_stop}>{ "Stop" }</button>
                }
                <button id="compare-download" onclick={on_download}
                        disabled={running || run.as_ref().is_none_or(|r| r.entries.is_empty())}>
                    { "Download SVG" }</button>
            </div>
            if let Some(m) = &*error { <p class="rrt-problems" role="alert">{ m }</p> }
            if stale { <p class="note">{ "The scenario changed since this run; press Run again." }</p> }
            if let Some(r) = run.as_ref() {
                { view_run(r) }
            }
        </section>
    }
}

fn view_run(run: &Run) -> Html {
    let rows: Html = run
        .entries
        .iter()
        .map(|e| match &e.result {
            Ok((_, s)) => html! {
                <tr data-planner={e.algo.name()}>
                    <th scope="row">{ e.algo.name() }</th>
                    <td class="length">{ format!("{:.3}", s.path_length) }</td>
                    <td class="millis">{ format!("{:.1}", e.millis) }</td>
                    <td>{ s.nodes }</td><td>{ s.samples }</td>
                    <td>{ format!("{:.1}", s.turning.to_degrees()) }</td>
                    <td>{ s.cbs_nodes }</td>
                </tr>
            },
            Err(why) => html! {
                <tr data-planner={e.algo.name()} class="failed">
                    <th scope="row">{ e.algo.name() }</th>
                    <td colspan="6">{ why }</td>
                </tr>
            },
        })
        .collect();
    let pending: Html = run
        .pending
        .iter()
        .enumerate()
        .map(|(i, a)| {
            html! {
                <tr class="pending"><th scope="row">{ a.name() }</th>
                    <td colspan="6">{ if i == 0 { "running…" } else { "waiting…" } }</td></tr>
            }
        })
        .collect();
    let plots = (!run.entries.is_empty())
        .then(|| Html::from_html_unchecked(AttrValue::from(svg(&run.scenario, &run.entries))));
    html! {
        <>
            <table class="compare-table">
                <thead><tr><th>{ "planner" }</th><th>{ "length" }</th><th>{ "time ms" }</th><th>{ "nodes" }</th>
                    <th>{ "samples" }</th><th>{ "turning °" }</th><th>{ "CBS nodes" }</th></tr></thead>
                <tbody>{ rows }{ pending }</tbody>
            </table>
            <div class="compare-plots">{ for plots }</div>
        </>
    }
}
