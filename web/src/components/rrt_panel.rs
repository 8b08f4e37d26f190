//! The RRT / RRT* panel: grows one robot's tree (one per stage of its task) on the current
//! scenario, one core sample per stepper step. Step draws one sample (or a hundred), Play
//! draws a slice per animation frame within a time budget so the page stays responsive,
//! Reset starts over; every setting change restarts the search from the same seed, so a
//! seed always gives the same tree (the same one `planlab plan --algo rrt-star --seed N`
//! grows for that robot). Also measures RRT*'s time per 10 000 samples in this browser.

mod controls;
mod cost_plot;
pub mod session;
mod tree_edges;
mod tree_view;

use crate::browser::now_ms;
use crate::frame_budget::FRAME_BUDGET_MS;
use controls::Controls;
use gloo_render::{request_animation_frame, AnimationFrame};
use planlab::continuous::bench::{rrt_star_quality, BenchReport};
use planlab::continuous::tree::TreeAlgo;
use planlab::continuous::Params;
use planlab::scenario::{Problem, Scenario};
use session::{RrtSession, Settings};
use std::cell::RefCell;
use std::rc::Rc;
use web_sys::HtmlSelectElement;
use yew::prelude::*;

/// Samples per stage in the in-browser timing, as in the floor.
const MEASURE_SAMPLES: u32 = 10_000;

/// The last in-browser timing, numbered so one can tell a new result from the previous.
struct Measurement {
    run: u32,
    report: Result<BenchReport, String>,
    /// Milliseconds per 10 000 samples of every successful run so far: the machine may be
    /// busy with other work, so the median and the fastest say more than one run.
    history: Vec<f64>,
}

/// Mean over the robots' tasks of one report's milliseconds per 10 000 samples (each task
/// draws the same number of samples per stage).
fn ms_per_10k(report: &BenchReport) -> f64 {
    let n = report.rows.len().max(1) as f64;
    report.rows.iter().map(|r| r.ms_per_10k).sum::<f64>() / n
}

/// Samples per animation frame while playing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Speed {
    Slow,
    Medium,
    Fast,
    Fastest,
}

impl Speed {
    const ALL: [Speed; 4] = [Speed::Slow, Speed::Medium, Speed::Fast, Speed::Fastest];

    fn samples_per_frame(self) -> u64 {
        match self {
            Speed::Slow => 1,
            Speed::Medium => 10,
            Speed::Fast => 100,
            // As many as the frame budget allows.
            Speed::Fastest => u64::MAX,
        }
    }

    fn label(self) -> &'static str {
        match self {
            Speed::Slow => "1 sample / frame",
            Speed::Medium => "10 samples / frame",
            Speed::Fast => "100 samples / frame",
            Speed::Fastest => "as fast as possible",
        }
    }
}

#[derive(Properties, PartialEq)]
pub struct RrtPanelProps {
    pub scenario: Rc<Scenario>,
}

/// The search and what it was built from; rebuilt when the scenario, the settings or the
/// reset counter change.
struct Held {
    scenario: Rc<Scenario>,
    settings: Settings,
    generation: u32,
    session: Result<RrtSession, Vec<Problem>>,
}

type SharedHeld = Rc<RefCell<Option<Held>>>;

/// Keeps `held` in step with the inputs, building a new search when they changed.
fn sync(held: &SharedHeld, scenario: &Rc<Scenario>, settings: Settings, generation: u32) {
    let mut slot = held.borrow_mut();
    let fresh = slot.as_ref().is_some_and(|h| {
        h.settings == settings
            && h.generation == generation
            && (Rc::ptr_eq(&h.scenario, scenario) || *h.scenario == **scenario)
    });
    if !fresh {
        *slot = Some(Held {
            scenario: scenario.clone(),
            settings,
            generation,
            session: RrtSession::new(scenario, settings),
        });
    }
}

/// Runs one slice of the search, on each animation frame until it finishes or is stopped.
struct PlayLoop {
    held: SharedHeld,
    speed: Speed,
    redraw: UseForceUpdateHandle,
    finished: Callback<()>,
    frame: RefCell<Option<AnimationFrame>>,
}

impl PlayLoop {
    fn schedule(self: &Rc<Self>) {
        let this = self.clone();
        let frame = request_animation_frame(move |_| {
            let done = match this.held.borrow_mut().as_mut().map(|h| &mut h.session) {
                Some(Ok(s)) => {
                    s.run_frame(this.speed.samples_per_frame(), FRAME_BUDGET_MS, &mut now_ms);
                    s.is_finished()
                }
                _ => true,
            };
            this.redraw.force_update();
            if done {
                this.finished.emit(());
            } else {
                this.schedule();
            }
        });
        *self.frame.borrow_mut() = Some(frame);
    }
}

#[function_component]
pub fn RrtPanel(props: &RrtPanelProps) -> Html {
    let settings = use_state(Settings::default);
    let generation = use_state(|| 0u32);
    let playing = use_state(|| false);
    let speed = use_state(|| Speed::Fastest);
    let measured = use_state(|| None::<Measurement>);
    let held: SharedHeld = use_mut_ref(|| None);
    let redraw = use_force_update();

    // A robot removed in the editor: fall back to the first one.
    let mut current = *settings;
    if current.agent >= props.scenario.agents.len() {
        current.agent = 0;
    }
    sync(&held, &props.scenario, current, *generation);

    {
        let (held, redraw, playing_setter) = (held.clone(), redraw.clone(), playing.setter());
        use_effect_with((*playing, *speed), move |&(playing, speed)| {
            let looping = playing.then(|| {
                let l = Rc::new(PlayLoop {
                    held,
                    speed,
                    redraw,
                    finished: Callback::from(move |_| playing_setter.set(false)),
                    frame: RefCell::new(None),
                });
                l.schedule();
                l
            });
            // Dropping the pending frame cancels it: pause, speed change, unmount.
            move || {
                if let Some(l) = looping {
                    l.frame.borrow_mut().take();
                }
            }
        });
    }

    let on_settings = {
        let (settings, playing) = (settings.setter(), playing.setter());
        Callback::from(move |s: Settings| {
            playing.set(false);
            settings.set(s);
        })
    };
    let step_by = |n: u64| {
        let (held, redraw) = (held.clone(), redraw.clone());
        Callback::from(move |_: MouseEvent| {
            if let Some(Ok(s)) = held.borrow_mut().as_mut().map(|h| &mut h.session) {
                s.run_frame(n, f64::INFINITY, &mut now_ms);
            }
            redraw.force_update();
        })
    };
    let on_play = {
        let playing = playing.clone();
        Callback::from(move |_: MouseEvent| playing.set(!*playing))
    };
    let on_reset = {
        let (generation, playing) = (generation.clone(), playing.setter());
        Callback::from(move |_: MouseEvent| {
            playing.set(false);
            generation.set(generation.wrapping_add(1));
        })
    };
    let on_speed = {
        let speed = speed.setter();
        Callback::from(move |e: Event| {
            let select: HtmlSelectElement = e.target_unchecked_into();
            if let Some(s) = select
                .value()
                .parse::<usize>()
                .ok()
                .and_then(|i| Speed::ALL.get(i))
            {
                speed.set(*s);
            }
        })
    };
    let on_measure = {
        let (measured, scenario) = (measured.clone(), props.scenario.clone());
        let params = current.params;
        Callback::from(move |_: MouseEvent| {
            let params = Params {
                samples: MEASURE_SAMPLES,
                ..params
            };
            let report =
                rrt_star_quality(&scenario, &params, 1, &mut now_ms).map_err(|e| e.to_string());
            let (run, mut history) = measured
                .as_ref()
                .map_or((1, Vec::new()), |m| (m.run + 1, m.history.clone()));
            if let Ok(r) = &report {
                history.push(ms_per_10k(r));
            }
            measured.set(Some(Measurement {
                run,
                report,
                history,
            }));
        })
    };

    let held_ref = held.borrow();
    let held_now = held_ref.as_ref().expect("synchronised above");
    let (body, side) = match &held_now.session {
        Err(problems) => (
            html! {
                <div class="rrt-problems" role="alert">
                    <strong>{ "Cannot grow a tree: " }</strong>
                    <ul>{ for problems.iter().map(|p| html! { <li>{ p.to_string() }</li> }) }</ul>
                </div>
            },
            Html::default(),
        ),
        Ok(session) => (
            tree_view::tree_view(&props.scenario, session),
            view_session(session),
        ),
    };
    let measure = html! {
        <div class="rrt-measure">
            <button id="rrt-measure" onclick={on_measure}
                    title="Grows RRT* with 10 000 samples per stage for every robot (seed 0) and times it">
                { "Measure RRT* speed" }</button>
            { view_measurement(measured.as_ref()) }
        </div>
    };
    let default_gamma = held_now.session.as_ref().map_or(0.0, |s| s.default_gamma());
    let finished = held_now.session.as_ref().map_or(true, |s| s.is_finished());
    let speeds: Html = Speed::ALL
        .iter()
        .enumerate()
        .map(|(i, s)| html! { <option value={i.to_string()} selected={*s == *speed}>{ s.label() }</option> })
        .collect();

    html! {
        <section class="panel rrt-panel" aria-label="RRT and RRT* tree growth">
            <h2>{ "RRT / RRT* tree" }</h2>
            <Controls scenario={props.scenario.clone()} settings={current} {default_gamma}
                      on_change={on_settings} />
            <div class="rrt-buttons" role="group" aria-label="Stepping">
                <button id="rrt-step" onclick={step_by(1)} disabled={finished}>{ "Step" }</button>
                <button id="rrt-step-100" onclick={step_by(100)} disabled={finished}>{ "Step 100" }</button>
                <button id="rrt-play" onclick={on_play} disabled={finished} aria-pressed={playing.to_string()}>
                    { if *playing { "Pause" } else { "Play" } }</button>
                <button id="rrt-reset" onclick={on_reset}>{ "Reset" }</button>
                <label>{ "Speed " }<select id="rrt-speed" onchange={on_speed}>{ speeds }</select></label>
            </div>
            <div class="rrt-view">
                { body }
                <div class="rrt-side">
                    { side }
                    { measure }
                </div>
            </div>
        </section>
    }
}

/// Beside the tree: status, the per-stage table and the cost plot.
fn view_session(session: &RrtSession) -> Html {
    let search = session.search();
    let rows: Html = search
        .stages()
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let best = s.best_cost().map_or("—".to_owned(), |c| format!("{c:.3}"));
            let optimum =
                session.optimal()[k].map_or("unreachable".to_owned(), |o| format!("{o:.3}"));
            html! {
                <tr data-stage={k.to_string()}>
                    <td>{ k + 1 }</td><td>{ s.samples_done() }</td><td>{ s.tree().len() }</td>
                    <td class="best-cost">{ best }</td><td>{ optimum }</td>
                </tr>
            }
        })
        .collect();
    let status = match session.outcome() {
        None => format!(
            "growing stage {} of {}",
            search.current_stage() + 1,
            search.stages().len()
        ),
        Some(Ok(_)) => "finished: every stage has a path".to_owned(),
        Some(Err(f)) => format!(
            "stage {} found no path from ({:.1}, {:.1}) to ({:.1}, {:.1}) in {} samples; \
             try more iterations or a larger step",
            f.stage + 1,
            f.from.x,
            f.from.y,
            f.to.x,
            f.to.y,
            f.samples
        ),
    };
    let speed = session.ms_per_10k().map_or(String::new(), |ms| {
        format!(" · {ms:.1} ms of planning per 10 000 samples so far")
    });
    html! {
        <>
            <p class="rrt-status" aria-live="polite">
                <span class="samples">{ format!("{} samples", session.samples()) }</span>
                { format!(" · {status}{speed}") }
            </p>
            <table class="rrt-stages">
                <thead><tr><th>{ "stage" }</th><th>{ "samples" }</th><th>{ "nodes" }</th>
                    <th>{ "best cost" }</th><th>{ "exact shortest" }</th></tr></thead>
                <tbody>{ rows }</tbody>
            </table>
            if session.settings.algo == TreeAlgo::RrtStar {
                { cost_plot::cost_plot(session) }
            }
            <p class="note">{ "Bold: best path so far. Vermillion: edges just rewired (dashed: the edge replaced). Pale: trees of finished stages." }</p>
        </>
    }
}

fn view_measurement(measured: Option<&Measurement>) -> Html {
    let Some(Measurement {
        run,
        report,
        history,
    }) = measured
    else {
        return html! { <span class="note">{ "Not measured yet." }</span> };
    };
    match report {
        Err(why) => {
            html! { <span class="rrt-measured error" data-run={run.to_string()}>{ why }</span> }
        }
        Ok(report) => {
            let ms = ms_per_10k(report);
            let mut sorted = history.clone();
            sorted.sort_by(f64::total_cmp);
            let over_runs = (sorted.len() > 1).then(|| {
                format!(
                    " (median of {} runs {:.1} ms, fastest {:.1} ms)",
                    sorted.len(),
                    sorted[sorted.len() / 2],
                    sorted[0]
                )
            });
            let detail: Vec<String> = report
                .rows
                .iter()
                .map(|r| {
                    format!(
                        "robot {}: {:.3} vs exact {:.3} (+{:.1} %)",
                        r.agent,
                        r.mean,
                        r.optimal,
                        r.excess * 100.0
                    )
                })
                .collect();
            html! {
                <span class="rrt-measured" data-run={run.to_string()} data-ms-per-ten-k={format!("{ms:.2}")}>
                    <strong>{ format!("{ms:.1} ms per 10 000 RRT* samples in this browser") }</strong>
                    { over_runs }
                    { format!(" · {}", detail.join(" · ")) }
                </span>
            }
        }
    }
}
