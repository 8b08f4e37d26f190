//! "Robots in motion": the loaded plan driven the way the lab's robots drive it. Rollouts in
//! every mode (stepped a slice per animation frame), their animation with a time slider, the
//! per-robot plots, the score per mode, the fix (holds found by search, applied with one
//! button) and the real arena's calibration and export. State here is a thin view over the
//! core's types: plan → rollouts → views; nothing flows back except settings and holds.

pub mod arena_view;
mod calibration;
mod plan_source;
mod plots;
mod runs;
mod score_table;
pub mod settings;

use crate::browser::{now_ms, read_files};
use crate::components::nmpc_panel::NmpcPanel;
use crate::frame_budget::{run_frame, Flow, FRAME_BUDGET_MS};
use crate::frame_loop::FrameLoop;
use arena_view::ArenaView;
use calibration::Calibration;
use plan_source::LoadedPlan;
use planlab::plan::Plan;
use planlab::robot::collision::CollisionKind;
use planlab::robot::fix::{FixOptions, FixSearch};
use planlab::robot::rollout::Hold;
use planlab::scenario::Scenario;
use planlab::stepper::{Step, Stepper};
use plots::RobotPlots;
use runs::{RolloutBatch, RunSet};
use score_table::ScoreTable;
use settings::{ModeChoice, RolloutSettings, SettingsForm};
use std::cell::RefCell;
use std::rc::Rc;
use web_sys::HtmlInputElement;
use yew::platform::spawn_local;
use yew::prelude::*;

const SPEEDS: [f64; 5] = [1.0, 5.0, 10.0, 20.0, 50.0];

/// The time slider and play state.
#[derive(Clone, Debug, PartialEq)]
struct Playback {
    time: f64,
    end: f64,
    playing: bool,
    /// Simulated seconds per wall-clock second.
    speed: f64,
}

impl Default for Playback {
    fn default() -> Self {
        Playback {
            time: 0.0,
            end: 0.0,
            playing: false,
            speed: 10.0,
        }
    }
}

enum PlaybackAction {
    /// A frame passed, this many wall-clock ms after the previous one.
    Frame(f64),
    Seek(f64),
    Toggle,
    Speed(f64),
    /// A rollout of this length is shown now.
    End(f64),
}

impl Reducible for Playback {
    type Action = PlaybackAction;
    fn reduce(self: Rc<Self>, action: PlaybackAction) -> Rc<Self> {
        let mut next = (*self).clone();
        match action {
            PlaybackAction::Frame(ms) => {
                next.time = (next.time + ms / 1000.0 * next.speed).min(next.end);
                next.playing = next.time < next.end;
            }
            PlaybackAction::Seek(t) => next.time = t.clamp(0.0, next.end),
            PlaybackAction::Toggle => {
                if !next.playing && next.time >= next.end {
                    next.time = 0.0;
                }
                next.playing = !next.playing && next.end > 0.0;
            }
            PlaybackAction::Speed(s) => next.speed = s,
            PlaybackAction::End(end) => {
                next.end = end;
                next.time = next.time.min(end);
            }
        }
        Rc::new(next)
    }
}

/// The fix search and its result.
#[derive(Clone, Debug, PartialEq)]
enum FixState {
    Idle,
    /// Stepped a slice per frame ([`FixSearch`]); the rollouts it has run so far.
    Searching {
        rollouts: usize,
    },
    Found {
        holds: Vec<Hold>,
        /// Robot–robot collisions left in the verifying rollout (0 when it worked).
        robot_collisions_left: usize,
        rollouts: usize,
        ms: f64,
    },
    Failed(String),
}

#[derive(Properties, PartialEq)]
pub struct MotionPanelProps {
    pub scenario: Rc<Scenario>,
    /// The plan the playground shows (planned in the page or imported there), offered as
    /// the plan to roll out.
    #[prop_or_default]
    pub playground_plan: Option<Rc<Plan>>,
}

#[function_component]
pub fn MotionPanel(props: &MotionPanelProps) -> Html {
    let loaded = use_state(|| None::<Rc<LoadedPlan>>);
    let load_error = use_state(|| None::<String>);
    let settings = use_state(RolloutSettings::default);
    let mode = use_state(|| ModeChoice::Async);
    let holds = use_state(Vec::<Hold>::new);
    let runs = use_state(|| None::<Rc<RunSet>>);
    let progress = use_state(|| None::<String>);
    let run_error = use_state(|| None::<String>);
    let fix = use_state(|| FixState::Idle);
    let playback = use_reducer(Playback::default);
    let batches = use_mut_ref(|| 0u64);
    // The rollouts' frame loop while they run: Stop drops it.
    let rolling: Rc<RefCell<Option<FrameLoop>>> = use_mut_ref(|| None);
    // Bumped by "Roll out again" after a Stop.
    let restarts = use_state(|| 0u32);

    // Every change of scenario, plan, settings or holds re-runs the rollouts, a slice per
    // frame; a newer run drops the older one's loop.
    {
        let (runs, progress, run_error, batches, rolling) = (
            runs.clone(),
            progress.clone(),
            run_error.clone(),
            batches.clone(),
            rolling.clone(),
        );
        use_effect_with(
            (
                props.scenario.clone(),
                (*loaded).clone(),
                (*settings).clone(),
                (*holds).clone(),
                *restarts,
            ),
            move |(scenario, loaded, settings, holds, _)| {
                let mut frames = None;
                if let Some(loaded) = loaded {
                    let id = {
                        let mut n = batches.borrow_mut();
                        *n += 1;
                        *n
                    };
                    match RolloutBatch::new(id, scenario, &loaded.joined, settings, holds) {
                        Ok(mut batch) => {
                            run_error.set(None);
                            progress.set(Some(batch.progress()));
                            let mut finished = false;
                            frames = Some(FrameLoop::start(move |_| {
                                if finished {
                                    return;
                                }
                                match batch.work_for(FRAME_BUDGET_MS, &now_ms) {
                                    Some(set) => {
                                        finished = true;
                                        progress.set(None);
                                        runs.set(Some(set));
                                    }
                                    None => progress.set(Some(batch.progress())),
                                }
                            }));
                        }
                        Err(e) => {
                            progress.set(None);
                            runs.set(None);
                            run_error.set(Some(e));
                        }
                    }
                }
                *rolling.borrow_mut() = frames;
                move || drop(rolling.borrow_mut().take())
            },
        );
    }
    let stop_rollouts = {
        let (rolling, progress, runs, run_error) = (
            rolling.clone(),
            progress.clone(),
            runs.clone(),
            run_error.clone(),
        );
        Callback::from(move |_: MouseEvent| {
            drop(rolling.borrow_mut().take());
            progress.set(None);
            // What is on screen would be the previous settings' rollouts.
            runs.set(None);
            run_error.set(Some(
                "Rollouts stopped before they finished: press Roll out again, or change a setting."
                    .into(),
            ));
        })
    };
    let roll_out_again = {
        let restarts = restarts.clone();
        Callback::from(move |_: MouseEvent| restarts.set(*restarts + 1))
    };
    // The fix search's frame loop while it runs. Stopping drops it at once: a frame that
    // came before the re-render would otherwise report "searching" again and restart it.
    let fixing: Rc<RefCell<Option<FrameLoop>>> = use_mut_ref(|| None);
    let stop_fix = {
        let (fix, fixing) = (fix.clone(), fixing.clone());
        Callback::from(move |()| {
            drop(fixing.borrow_mut().take());
            fix.set(FixState::Idle);
        })
    };
    // A fix found (or being searched) for other settings or another plan no longer applies.
    {
        let stop_fix = stop_fix.clone();
        use_effect_with(
            (
                props.scenario.clone(),
                (*loaded).clone(),
                (*settings).clone(),
            ),
            move |_| stop_fix.emit(()),
        );
    }
    // The slider spans the shown mode's rollout.
    let shown_end = runs
        .as_ref()
        .and_then(|r| r.run(*mode))
        .map_or(0.0, |r| r.report.end_time_s);
    {
        let dispatch = playback.dispatcher();
        use_effect_with(shown_end.to_bits(), move |_| {
            dispatch.dispatch(PlaybackAction::End(shown_end))
        });
    }
    {
        let dispatch = playback.dispatcher();
        use_effect_with(playback.playing, move |&playing| {
            let frames = playing.then(|| {
                let mut last: Option<f64> = None;
                FrameLoop::start(move |now| {
                    if let Some(before) = last {
                        dispatch.dispatch(PlaybackAction::Frame(now - before));
                    }
                    last = Some(now);
                })
            });
            move || drop(frames)
        });
    }
    // The fix search runs a slice of rollouts per frame (one rollout per step) until it
    // finishes or Stop sets the state back to idle, which drops the loop.
    {
        let (fix_state, scenario, loaded, settings, holds, fixing) = (
            fix.clone(),
            props.scenario.clone(),
            loaded.clone(),
            settings.clone(),
            holds.clone(),
            fixing.clone(),
        );
        let searching = matches!(*fix, FixState::Searching { .. });
        use_effect_with(searching, move |&searching| {
            let search = searching
                .then(|| loaded.as_ref().map(|loaded| loaded.joined.clone()))
                .flatten()
                .map(|plan| {
                    runs::world(&scenario, &settings).map(|world| {
                        let config = settings.config(ModeChoice::Async, &holds);
                        FixSearch::new(world, (*plan).clone(), config, FixOptions::default())
                    })
                });
            let frames = search.map(|search| {
                let mut spent_ms = 0.0;
                let mut search = search;
                FrameLoop::start(move |_| {
                    let search = match &mut search {
                        Ok(search) => search,
                        Err(e) => return fix_state.set(FixState::Failed(e.clone())),
                    };
                    let mut rollouts = 0;
                    let mut outcome = None;
                    let slice = run_frame(u64::MAX, || match search.step() {
                        Step::Working(n) => {
                            rollouts = n;
                            Flow::More
                        }
                        Step::Finished(found) => {
                            outcome = Some(found);
                            Flow::Stop
                        }
                    });
                    spent_ms += slice.elapsed_ms;
                    fix_state.set(match outcome {
                        None => FixState::Searching { rollouts },
                        Some(Ok(found)) => FixState::Found {
                            robot_collisions_left: found
                                .verified
                                .collisions
                                .iter()
                                .filter(|c| c.kind == CollisionKind::Robot)
                                .count(),
                            holds: found.holds,
                            rollouts: found.rollouts,
                            ms: spent_ms,
                        },
                        Some(Err(e)) => FixState::Failed(e.to_string()),
                    });
                })
            });
            *fixing.borrow_mut() = frames;
            move || drop(fixing.borrow_mut().take())
        });
    }

    let on_plan_files = {
        let (loaded, load_error, holds, playback) = (
            loaded.clone(),
            load_error.clone(),
            holds.clone(),
            playback.dispatcher(),
        );
        Callback::from(move |e: Event| {
            let Some(input) = e.target_dyn_into::<HtmlInputElement>() else {
                return;
            };
            let Some(files) = input.files() else { return };
            let (loaded, load_error, holds, playback) = (
                loaded.clone(),
                load_error.clone(),
                holds.clone(),
                playback.clone(),
            );
            spawn_local(async move {
                match read_files(files).await.and_then(|f| plan_source::load(&f)) {
                    Ok(plan) => {
                        holds.set(plan.holds.clone());
                        loaded.set(Some(Rc::new(plan)));
                        load_error.set(None);
                        playback.dispatch(PlaybackAction::Seek(0.0));
                    }
                    Err(message) => load_error.set(Some(message)),
                }
                input.set_value("");
            });
        })
    };

    let use_playground_plan = {
        let (loaded, load_error, holds, playback) = (
            loaded.clone(),
            load_error.clone(),
            holds.clone(),
            playback.dispatcher(),
        );
        let plan = props.playground_plan.clone();
        Callback::from(move |_: MouseEvent| {
            let Some(plan) = &plan else { return };
            holds.set(Vec::new());
            loaded.set(Some(Rc::new(LoadedPlan {
                source: "the playground's plan".into(),
                given: vec![(**plan).clone()],
                joined: plan.clone(),
                holds: Vec::new(),
            })));
            load_error.set(None);
            playback.dispatch(PlaybackAction::Seek(0.0));
        })
    };
    let seek = playback.dispatcher();
    let on_seek = Callback::from(move |t: f64| seek.dispatch(PlaybackAction::Seek(t)));
    let time_input = {
        let on_seek = on_seek.clone();
        Callback::from(move |e: InputEvent| {
            if let Some(t) = e
                .target_dyn_into::<HtmlInputElement>()
                .and_then(|i| i.value().parse::<f64>().ok())
            {
                on_seek.emit(t);
            }
        })
    };
    let speed_change = {
        let dispatch = playback.dispatcher();
        Callback::from(move |e: Event| {
            if let Some(s) = e
                .target_dyn_into::<web_sys::HtmlSelectElement>()
                .and_then(|i| i.value().parse::<f64>().ok())
            {
                dispatch.dispatch(PlaybackAction::Speed(s));
            }
        })
    };
    let on_settings = {
        let settings = settings.clone();
        Callback::from(move |s: RolloutSettings| settings.set(s))
    };
    let on_mode = {
        let mode = mode.clone();
        Callback::from(move |m: ModeChoice| mode.set(m))
    };
    let on_arena = {
        let settings = settings.clone();
        Callback::from(move |arena| settings.set(settings.on_arena(arena)))
    };

    let toggle = {
        let dispatch = playback.dispatcher();
        Callback::from(move |_: MouseEvent| dispatch.dispatch(PlaybackAction::Toggle))
    };
    let pb = &*playback;
    html! { <>
        <section class="panel motion-panel" aria-labelledby="motion-title">
            <div class="panel-head">
                <h2 id="motion-title">{ "Robots in motion" }</h2>
                if props.playground_plan.is_some() {
                    <button data-cmd="use-playground-plan" title="Roll out the plan shown on the grid above"
                            onclick={use_playground_plan}>{ "Use the playground's plan" }</button>
                }
                <label class="file-pick button-like" title="Open the plan: one cbs_output.yaml, or the stage files together">
                    { "Open plan…" }
                    <input id="plan-input" type="file" multiple=true class="visually-hidden"
                           accept=".yaml,.yml" onchange={on_plan_files} />
                </label>
            </div>
            if let Some(e) = &*load_error {
                <p class="motion-error" role="alert">{ format!("Could not load the plan: {e}") }</p>
            }
            { match &*loaded {
                None => html! {
                    <p class="note">{ "Open a plan (cbs_output.yaml, or both stage files at once) to see how the robots would drive it, score it per mode, find the fix and export it for the real arena." }</p>
                },
                Some(plan) => html! {
                    <div class="motion-body">
                        <div class="motion-stage">
                            <p class="plan-source">{ format!("plan: {}", plan.source) }
                                if let Some(p) = &*progress {
                                    <span class="progress" role="status">{ format!(" · {p}") }</span>
                                    <button class="small" data-cmd="stop-rollouts" onclick={stop_rollouts}>{ "Stop" }</button>
                                }
                                if let Some(set) = &*runs {
                                    <span class="compute-time" data-ms={format!("{:.1}", set.runs.iter().map(|r| r.compute_ms).sum::<f64>())}
                                          data-async-ms={set.run(ModeChoice::Async).map(|r| format!("{:.1}", r.compute_ms))}>
                                        { format!(" · computed in {}", set.runs.iter().map(|r| format!("{} {:.0} ms", r.mode.name(), r.compute_ms)).collect::<Vec<_>>().join(", ")) }
                                    </span>
                                }
                            </p>
                            if let Err(e) = planlab::io::check_plan_fits(&plan.joined, &props.scenario) {
                                <p class="motion-error plan-mismatch" role="alert">{ format!("{e}: the rollout drives the plan's robots on this map anyway") }</p>
                            }
                            if let Some(e) = &*run_error {
                                <p class="motion-error" role="alert">{ e }
                                    if runs.is_none() && progress.is_none() {
                                        { " " }<button class="small" data-cmd="roll-out-again" onclick={roll_out_again}>{ "Roll out again" }</button>
                                    }
                                </p>
                            }
                            <ArenaView scenario={props.scenario.clone()} plan={plan.joined.clone()}
                                       runs={(*runs).clone()} mode={*mode} time={pb.time} />
                            <div class="playback">
                                <button class="play" data-cmd="play" aria-label={if pb.playing { "Pause" } else { "Play" }}
                                        onclick={toggle}>
                                    { if pb.playing { "❚❚ Pause" } else { "▶ Play" } }
                                </button>
                                <input type="range" class="time-slider" aria-label="Time (s)" min="0"
                                       max={format!("{:.2}", pb.end)} step="0.05" value={format!("{:.2}", pb.time)}
                                       oninput={time_input} />
                                <output class="time-readout">{ format!("{:.1} / {:.1} s", pb.time, pb.end) }</output>
                                <label class="speed">{ "speed " }
                                    <select aria-label="Playback speed" onchange={speed_change}>
                                        { for SPEEDS.iter().map(|&s| html! {
                                            <option value={s.to_string()} selected={s == pb.speed}>{ format!("{s}×") }</option>
                                        }) }
                                    </select>
                                </label>
                            </div>
                        </div>
                        <div class="motion-side">
                            <SettingsForm settings={(*settings).clone()} mode={*mode} on_change={on_settings} on_mode={on_mode} />
                            if let Some(set) = &*runs {
                                <ScoreTable runs={set.clone()} mode={*mode} on_seek={on_seek.clone()} />
                            }
                            { fix_box(&fix, &holds, &stop_fix) }
                            <Calibration scenario={props.scenario.clone()} loaded={(*loaded).clone()}
                                         holds={(*holds).clone()} on_arena={on_arena} />
                        </div>
                        if let Some(set) = &*runs {
                            <div class="motion-plots">
                                { for (0..set.runs.first().map_or(0, |r| r.trace.len())).map(|i| html! {
                                    <RobotPlots runs={set.clone()} mode={*mode} robot={i} time={pb.time} />
                                }) }
                            </div>
                        }
                    </div>
                },
            } }
        </section>
        <NmpcPanel scenario={props.scenario.clone()} plan={loaded.as_ref().map(|l| l.joined.clone())} />
    </> }
}

/// The holds in force, the fix search's button and its advice with the button to apply it.
fn fix_box(
    fix: &UseStateHandle<FixState>,
    holds: &UseStateHandle<Vec<Hold>>,
    stop: &Callback<()>,
) -> Html {
    let search = {
        let fix = fix.clone();
        Callback::from(move |_: MouseEvent| fix.set(FixState::Searching { rollouts: 0 }))
    };
    let stop = stop.reform(|_: MouseEvent| ());
    let clear = {
        let holds = holds.clone();
        Callback::from(move |_: MouseEvent| holds.set(Vec::new()))
    };
    html! {
        <section class="motion-fix" aria-label="The fix">
            <h3>{ "The fix" }</h3>
            <p class="note">{ "Holds (a start delay or a pause at a waypoint) that make the async rollout free of robot–robot collisions." }</p>
            if !holds.is_empty() {
                <ul class="holds-applied">
                    { for holds.iter().map(|h| html! { <li>{ h.to_string() }</li> }) }
                </ul>
                <button class="small" data-cmd="clear-holds" onclick={clear}>{ "Clear holds" }</button>
            }
            { match &**fix {
                FixState::Idle => html! {
                    <button data-cmd="find-fix" onclick={search}>{ "Find the fix" }</button>
                },
                FixState::Searching { rollouts } => html! {
                    <p class="progress" role="status">{ format!("Searching for holds… {rollouts} rollouts so far ") }
                        <button class="small" data-cmd="stop-fix" onclick={stop}>{ "Stop" }</button>
                    </p>
                },
                FixState::Failed(e) => html! { <p class="motion-error" role="alert">{ format!("No fix: {e}") }</p> },
                FixState::Found { holds: found, robot_collisions_left, rollouts, ms } => {
                    let new: Vec<&Hold> = found.iter().filter(|h| !holds.contains(h)).collect();
                    let apply = {
                        let (holds, fix, found) = (holds.clone(), fix.clone(), found.clone());
                        Callback::from(move |_: MouseEvent| {
                            holds.set(found.clone());
                            fix.set(FixState::Idle);
                        })
                    };
                    html! {
                        <div class="fix-result" data-fix-ms={format!("{ms:.1}")}>
                            if new.is_empty() {
                                <p class="no-collision">{ "No hold needed: the async rollout has no robot–robot collision." }</p>
                            } else {
                                <ul class="fix-advice">
                                    { for new.iter().map(|h| html! { <li>{ h.to_string() }</li> }) }
                                </ul>
                                <p class="note">{ format!("verified by a fresh rollout: {robot_collisions_left} robot–robot collision(s) left · {rollouts} rollouts in {ms:.0} ms") }</p>
                                <button data-cmd="apply-fix" onclick={apply}>{ "Apply the fix" }</button>
                            }
                        </div>
                    }
                }
            } }
        </section>
    }
}
