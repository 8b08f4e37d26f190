//! NMPC in the playground: every robot driven by model-predictive control, drawn live a few
//! control ticks per animation frame — its predicted horizon ahead of it, the reference it
//! tracks, its trail — with sliders for N, dt and the cost weights, the reference mode
//! (the plan, or the seed's straight line), the solve time per robot per step as a live
//! sparkline, and a measurement of that solve time at N = 20 and N = 50 in this browser.

mod job;
mod nmpc_view;
mod sparkline;

use crate::browser::now_ms;
use crate::components::widgets::slider::{slider, Slider};
use crate::frame_budget::FRAME_BUDGET_MS;
use crate::frame_loop::FrameLoop;
use job::{NmpcFrame, NmpcJob, SolveStats, SPARK_TICKS};
use nmpc_view::NmpcView;
use planlab::nmpc::controller::NmpcSettings;
use planlab::nmpc::reference::ReferenceMode;
use planlab::plan::Plan;
use planlab::robot::preset::RobotPreset;
use planlab::scenario::Scenario;
use sparkline::{Sparkline, BROWSER_FLOOR_MS};
use std::cell::{Cell, RefCell};
use std::rc::Rc;
use yew::prelude::*;

/// Horizons of issue 7's benchmark.
const BENCH_HORIZONS: [usize; 2] = [20, 50];
const TICKS_PER_FRAME: [usize; 5] = [1, 2, 5, 20, 1000];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PlanChoice {
    /// Plan with CBS in the browser first.
    Cbs,
    /// The plan opened in the rollout panel.
    Loaded,
}

#[derive(Clone, Debug, PartialEq)]
enum Bench {
    Idle,
    Running(String),
    Done(Vec<BenchRow>),
    Failed(String),
}

#[derive(Clone, Debug, PartialEq)]
struct BenchRow {
    horizon: usize,
    stats: SolveStats,
    all_finished: bool,
}

#[derive(Properties, PartialEq)]
pub struct NmpcPanelProps {
    pub scenario: Rc<Scenario>,
    /// The plan opened in the rollout panel, if any.
    pub plan: Option<Rc<Plan>>,
}

#[function_component]
pub fn NmpcPanel(props: &NmpcPanelProps) -> Html {
    let settings = use_state(NmpcSettings::default);
    // As `planlab nmpc`: the Burger by default; the preset gives the robot's limits and
    // footprint and the arena's cell size.
    let preset = use_state(|| RobotPreset::BurgerSim);
    let choice = use_state(|| PlanChoice::Cbs);
    let run_id = use_state(|| 0u64);
    let frame = use_state(|| None::<Rc<NmpcFrame>>);
    let paused = use_mut_ref(|| Cell::new(false));
    let paused_shown = use_state(|| false);
    let ticks_per_frame = use_mut_ref(|| Cell::new(2usize));
    let bench_id = use_state(|| 0u64);
    let bench = use_state(|| Bench::Idle);
    // The benchmark's frame loop while it runs.
    let bench_loop: Rc<RefCell<Option<FrameLoop>>> = use_mut_ref(|| None);
    let plan = match *choice {
        PlanChoice::Loaded => props.plan.clone(),
        PlanChoice::Cbs => None,
    };

    {
        let (frame, paused, ticks_per_frame) =
            (frame.clone(), paused.clone(), ticks_per_frame.clone());
        use_effect_with(
            (
                *run_id,
                props.scenario.clone(),
                plan.clone(),
                *settings,
                *preset,
            ),
            move |(run_id, scenario, plan, settings, preset)| {
                let frames = (*run_id > 0).then(|| {
                    let mut job = NmpcJob::new(scenario.clone(), plan.clone(), *settings, *preset);
                    frame.set(Some(Rc::new(job.frame())));
                    let mut over = false;
                    FrameLoop::start(move |_| {
                        if over || paused.borrow().get() {
                            return;
                        }
                        over = job.work(ticks_per_frame.borrow().get(), FRAME_BUDGET_MS, &now_ms);
                        frame.set(Some(Rc::new(job.frame())));
                    })
                });
                move || drop(frames)
            },
        );
    }
    {
        let (bench, scenario, plan, settings, preset) = (
            bench.clone(),
            props.scenario.clone(),
            plan.clone(),
            *settings,
            *preset,
        );
        let bench_loop = bench_loop.clone();
        use_effect_with(*bench_id, move |&id| {
            let frames = (id > 0).then(|| {
                let mut rows: Vec<BenchRow> = Vec::new();
                let mut current: Option<(usize, NmpcJob)> = None;
                let mut over = false;
                FrameLoop::start(move |_| {
                    if over {
                        return;
                    }
                    let (horizon, job) = current.get_or_insert_with(|| {
                        let horizon = BENCH_HORIZONS[rows.len()];
                        let run = NmpcSettings {
                            horizon,
                            ..settings
                        };
                        (
                            horizon,
                            NmpcJob::new(scenario.clone(), plan.clone(), run, preset),
                        )
                    });
                    if !job.work(usize::MAX, FRAME_BUDGET_MS, &now_ms) {
                        let f = job.frame();
                        bench.set(Bench::Running(format!(
                            "N = {horizon}: {} at {:.0} s simulated",
                            f.status, f.time_s
                        )));
                        return;
                    }
                    if let Some(e) = job.failure() {
                        bench.set(Bench::Failed(e.to_owned()));
                        over = true;
                        return;
                    }
                    let f = job.frame();
                    rows.push(BenchRow {
                        horizon: *horizon,
                        stats: job.stats(),
                        all_finished: f
                            .report
                            .is_some_and(|r| r.robots.iter().all(|r| r.finished)),
                    });
                    current = None;
                    if rows.len() == BENCH_HORIZONS.len() {
                        bench.set(Bench::Done(rows.clone()));
                        over = true;
                    }
                })
            });
            *bench_loop.borrow_mut() = frames;
            move || drop(bench_loop.borrow_mut().take())
        });
    }

    let edit = |f: fn(&mut NmpcSettings, f64)| {
        let settings = settings.clone();
        move |v: f64| {
            let mut next = *settings;
            f(&mut next, v);
            settings.set(next);
        }
    };
    let s = *settings;
    let wt = s.weights;
    let run = {
        let (run_id, paused, paused_shown) = (run_id.clone(), paused.clone(), paused_shown.clone());
        Callback::from(move |_: MouseEvent| {
            paused.borrow().set(false);
            paused_shown.set(false);
            run_id.set(*run_id + 1);
        })
    };
    let pause = {
        let (paused, paused_shown) = (paused.clone(), paused_shown.clone());
        Callback::from(move |_: MouseEvent| {
            let p = !paused.borrow().get();
            paused.borrow().set(p);
            paused_shown.set(p);
        })
    };
    let speed = {
        let ticks_per_frame = ticks_per_frame.clone();
        Callback::from(move |e: Event| {
            if let Some(n) = e
                .target_dyn_into::<web_sys::HtmlSelectElement>()
                .and_then(|s| s.value().parse::<usize>().ok())
            {
                ticks_per_frame.borrow().set(n);
            }
        })
    };
    let reference = |mode: ReferenceMode, label: &'static str| {
        let settings = settings.clone();
        html! {
            <label>
                <input type="radio" name="nmpc-reference" value={label} checked={s.reference == mode}
                       onchange={Callback::from(move |_: Event| settings.set(NmpcSettings { reference: mode, ..*settings }))} />
                { label }
            </label>
        }
    };
    let plan_pick = |c: PlanChoice, label: &'static str, value: &'static str, enabled: bool| {
        let choice = choice.clone();
        html! {
            <label>
                <input type="radio" name="nmpc-plan" value={value} checked={*choice == c} disabled={!enabled}
                       onchange={Callback::from(move |_: Event| choice.set(c))} />
                { label }
            </label>
        }
    };
    let start_bench = {
        let (bench_id, bench) = (bench_id.clone(), bench.clone());
        Callback::from(move |_: MouseEvent| {
            bench.set(Bench::Running("starting".into()));
            bench_id.set(*bench_id + 1);
        })
    };
    // Stop drops the loop at once: a frame before the re-render would report progress again.
    let stop_bench = {
        let (bench, bench_loop) = (bench.clone(), bench_loop.clone());
        Callback::from(move |_: MouseEvent| {
            drop(bench_loop.borrow_mut().take());
            bench.set(Bench::Idle);
        })
    };

    html! {
        <section class="panel nmpc-panel" aria-labelledby="nmpc-title">
            <div class="panel-head">
                <h2 id="nmpc-title">{ "NMPC" }</h2>
                <div class="button-row">
                    <button data-cmd="nmpc-run" onclick={run}>{ if *run_id == 0 { "▶ Run NMPC" } else { "↺ Restart" } }</button>
                    <button data-cmd="nmpc-pause" disabled={*run_id == 0} onclick={pause}>{ if *paused_shown { "▶ Resume" } else { "❚❚ Pause" } }</button>
                    <label class="speed">{ "ticks per frame " }
                        <select aria-label="Control ticks per animation frame" onchange={speed}>
                            { for TICKS_PER_FRAME.iter().map(|&n| html! {
                                <option value={n.to_string()} selected={n == ticks_per_frame.borrow().get()}>
                                    { if n >= 1000 { "as fast as possible".to_owned() } else { n.to_string() } }
                                </option>
                            }) }
                        </select>
                    </label>
                </div>
            </div>
            <div class="motion-body">
                <div class="motion-stage">
                    { match &*frame {
                        Some(f) => html! { <>
                            <p class="plan-source nmpc-status" data-status={f.status.clone()}>
                                { format!("{} · t = {:.1} s", f.status, f.time_s) }
                            </p>
                            <NmpcView scenario={props.scenario.clone()} frame={f.clone()} />
                        </> },
                        None => html! { <p class="note">{ "Run NMPC to drive every robot through its fetch points to its goal, planning ahead over N steps." }</p> },
                    } }
                </div>
                <div class="motion-side">
                    <div class="motion-settings">
                        <fieldset class="picker" data-picker="nmpc-preset">
                            <legend>{ "Robots (preset)" }</legend>
                            { for RobotPreset::ALL.into_iter().map(|p| {
                                let preset = preset.clone();
                                html! {
                                    <label title={p.help()}>
                                        <input type="radio" name="nmpc-preset" value={p.name()} checked={p == *preset}
                                               onchange={Callback::from(move |_: Event| preset.set(p))} />
                                        { p.name() }
                                    </label>
                                }
                            }) }
                        </fieldset>
                        { preset_limits(*preset) }
                        <fieldset class="picker" data-picker="nmpc-reference">
                            <legend>{ "Reference" }</legend>
                            { reference(ReferenceMode::Plan, "plan") }
                            { reference(ReferenceMode::Straight, "straight") }
                        </fieldset>
                        <fieldset class="picker" data-picker="nmpc-plan">
                            <legend>{ "Plan" }</legend>
                            { plan_pick(PlanChoice::Cbs, "CBS (planned here)", "cbs", true) }
                            { plan_pick(PlanChoice::Loaded, "opened plan", "loaded", props.plan.is_some()) }
                        </fieldset>
                        <p class="note">{ if s.reference == ReferenceMode::Plan {
                            "tracks the plan's timed path: walls are never between a robot and its reference"
                        } else {
                            "the seed's setup: straight at the next fetch point or goal — watch it stall at a wall"
                        } }</p>
                        <div class="sliders">
                            { slider(Slider { id: "nmpc-horizon", label: "horizon N", unit: "", min: 1.0, max: 100.0, step: 1.0 }, s.horizon as f64, edit(|s, v| s.horizon = v.round() as usize)) }
                            { slider(Slider { id: "nmpc-dt", label: "dt", unit: "s", min: 0.02, max: 0.5, step: 0.01 }, s.dt, edit(|s, v| s.dt = v)) }
                            { slider(Slider { id: "nmpc-track", label: "track", unit: "", min: 0.0, max: 10.0, step: 0.1 }, wt.track, edit(|s, v| s.weights.track = v)) }
                            { slider(Slider { id: "nmpc-track-terminal", label: "track (last)", unit: "", min: 0.0, max: 50.0, step: 0.5 }, wt.track_terminal, edit(|s, v| s.weights.track_terminal = v)) }
                            { slider(Slider { id: "nmpc-effort-v", label: "effort v", unit: "", min: 0.0, max: 0.5, step: 0.005 }, wt.effort_v, edit(|s, v| s.weights.effort_v = v)) }
                            { slider(Slider { id: "nmpc-effort-w", label: "effort ω", unit: "", min: 0.0, max: 0.5, step: 0.005 }, wt.effort_w, edit(|s, v| s.weights.effort_w = v)) }
                            { slider(Slider { id: "nmpc-smooth-v", label: "smooth v", unit: "", min: 0.0, max: 5.0, step: 0.05 }, wt.smooth_v, edit(|s, v| s.weights.smooth_v = v)) }
                            { slider(Slider { id: "nmpc-smooth-w", label: "smooth ω", unit: "", min: 0.0, max: 1.0, step: 0.01 }, wt.smooth_w, edit(|s, v| s.weights.smooth_w = v)) }
                            { slider(Slider { id: "nmpc-wall", label: "wall", unit: "", min: 0.0, max: 2000.0, step: 10.0 }, wt.wall, edit(|s, v| s.weights.wall = v)) }
                            { slider(Slider { id: "nmpc-robot", label: "robot", unit: "", min: 0.0, max: 2000.0, step: 10.0 }, wt.robot, edit(|s, v| s.weights.robot = v)) }
                        </div>
                        { for s.problems().iter().map(|p| html! {
                            <p class="motion-error" role="alert" data-at={p.at.clone()}>{ p.message.clone() }</p>
                        }) }
                    </div>
                    if let Some(f) = &*frame {
                        <section aria-label="NMPC status">
                            <h3>{ "Robots" }</h3>
                            <table class="score-table nmpc-robots">
                                <thead><tr><th scope="col">{ "robot" }</th><th scope="col">{ "fetch" }</th><th scope="col">{ "at goal" }</th></tr></thead>
                                <tbody>
                                { for f.robots.iter().map(|r| html! {
                                    <tr data-robot={r.name.clone()}>
                                        <th scope="row">{ &r.name }</th>
                                        <td>{ format!("{}/{}", r.fetch_visited, r.fetch_total) }</td>
                                        <td data-cell="finish">{ r.finish_time_s.map_or_else(|| "—".into(), |t| format!("{t:.1} s")) }</td>
                                    </tr>
                                }) }
                                </tbody>
                            </table>
                            <p class={classes!("nmpc-collisions", (!f.collisions.is_empty()).then_some("bad"))} data-count={f.collisions.len().to_string()}>
                                { format!("collisions: {}", f.collisions.len()) }
                                if let Some(report) = &f.report {
                                    { format!(" · score: {}", report.score.total_s.map_or_else(|| "none (a robot did not finish)".into(), |t| format!("{t:.1} s"))) }
                                }
                            </p>
                            <Sparkline values={f.recent_ms.clone()} capacity={SPARK_TICKS} />
                            <p class="note solve-stats" data-mean-ms={format!("{:.4}", f.stats.mean_ms)} data-max-ms={format!("{:.4}", f.stats.max_ms)}>
                                { format!("N = {}: mean {:.3} ms, max {:.3} ms per robot per step over {} steps. The browser's clock is coarsened (about 0.1 ms, jittered): one step's value is rough, the mean over many is not; the max includes pauses of the page itself.", s.horizon, f.stats.mean_ms, f.stats.max_ms, f.stats.steps) }
                            </p>
                        </section>
                    }
                    <section class="nmpc-bench" aria-label="Solve time in this browser">
                        <h3>{ "Solve time in this browser" }</h3>
                        <p class="note">{ format!("Full runs at N = 20 and N = 50 with these settings; floor: under {BROWSER_FLOOR_MS} ms per robot per step at N = 20.") }</p>
                        <button data-cmd="nmpc-bench" disabled={matches!(*bench, Bench::Running(_))} onclick={start_bench}>{ "Measure N = 20 and N = 50" }</button>
                        { match &*bench {
                            Bench::Idle => html! {},
                            Bench::Running(m) => html! {
                                <p class="progress" role="status">{ m }{ " " }
                                    <button class="small" data-cmd="nmpc-bench-stop" onclick={stop_bench}>{ "Stop" }</button>
                                </p>
                            },
                            Bench::Failed(e) => html! { <p class="motion-error" role="alert">{ e }</p> },
                            Bench::Done(rows) => html! {
                                <table class="score-table bench-table">
                                    <thead><tr><th scope="col">{ "N" }</th><th scope="col">{ "mean" }</th><th scope="col">{ "max" }</th><th scope="col">{ "steps" }</th><th scope="col">{ "all at goal" }</th></tr></thead>
                                    <tbody>
                                    { for rows.iter().map(|r| html! {
                                        <tr data-horizon={r.horizon.to_string()} data-mean-ms={format!("{:.4}", r.stats.mean_ms)} data-max-ms={format!("{:.4}", r.stats.max_ms)}>
                                            <th scope="row">{ r.horizon }</th>
                                            <td>{ format!("{:.3} ms", r.stats.mean_ms) }</td>
                                            <td>{ format!("{:.3} ms", r.stats.max_ms) }</td>
                                            <td>{ r.stats.steps }</td>
                                            <td>{ if r.all_finished { "yes" } else { "no" } }</td>
                                        </tr>
                                    }) }
                                    </tbody>
                                </table>
                            },
                        } }
                    </section>
                </div>
            </div>
        </section>
    }
}

/// The limits NMPC drives within, as the chosen preset gives them.
fn preset_limits(preset: RobotPreset) -> Html {
    let p = preset.parameters();
    let r = p.robot;
    html! {
        <p class="note" data-note="nmpc-limits" data-max-linear={r.max_linear.to_string()} data-max-angular={r.max_angular.to_string()}>
            { format!(
                "Limits from {preset}: at most {:.2} m/s and {:.2} rad/s, body radius {:.3} m, {:.3} m cells.",
                r.max_linear, r.max_angular, r.radius_m, p.cell_size_m
            ) }
        </p>
    }
}
