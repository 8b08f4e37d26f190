//! What runs by itself once the app is up: the grid planners' worker, live replanning of
//! small scenarios while a plan is live, a found plan handed to play-back, and play-back's
//! own frames, whose loop lives only while it plays.

use crate::frame_loop::FrameLoop;
use crate::planner::{replans_live, Mode, Planner, PlannerAction, WORKER_SILENCE_MS};
use crate::planner_worker::connect;
use crate::playback::{Playback, PlaybackAction};
use crate::session::Update;
use gloo_render::request_animation_frame;
use gloo_timers::callback::Timeout;
use planlab::scenario::Scenario;
use std::cell::RefCell;
use std::rc::Rc;
use yew::prelude::*;

/// Drives `planner` and `playback` for the scenario being edited.
#[hook]
pub fn use_driving(
    planner: &UseReducerHandle<Planner>,
    scenario: &Rc<Scenario>,
    playback: &UseReducerHandle<Playback>,
) {
    // The grid planners run in a worker, spawned once for the page's life. Its updates are
    // rendered at most once per animation frame, the newest (with what the ones it replaces
    // brought): renders that take longer than the worker's updates then never queue up
    // behind each other and hold the frames back.
    {
        let plan = planner.dispatcher();
        use_effect_with((), move |_| {
            let (updates, pending, frame) = (
                plan.clone(),
                Rc::new(RefCell::new(None)),
                Rc::new(RefCell::new(None)),
            );
            let link = connect(move |update: Update| {
                let older = pending.borrow_mut().take();
                // The first update since the last frame asks for a frame; the handle it
                // replaces has fired already.
                if older.is_none() {
                    let (updates, pending) = (updates.clone(), pending.clone());
                    *frame.borrow_mut() = Some(request_animation_frame(move |_| {
                        if let Some(update) = pending.borrow_mut().take() {
                            updates.dispatch(PlannerAction::Update(Rc::new(update)));
                        }
                    }));
                }
                *pending.borrow_mut() = Some(match older {
                    Some(older) => update.after(older),
                    None => update,
                });
            });
            plan.dispatch(PlannerAction::Connect(link));
        });
    }
    // A worker that never answers (its script did not load, say) would leave Run doing
    // nothing: a started search that hears nothing for WORKER_SILENCE_MS says so.
    {
        let plan = planner.dispatcher();
        use_effect_with(planner.awaiting_worker(), move |&awaiting| {
            let silence = awaiting.map(|run| {
                Timeout::new(WORKER_SILENCE_MS, move || {
                    plan.dispatch(PlannerAction::WorkerSilent(run))
                })
            });
            move || drop(silence)
        });
    }
    // While a plan is live, each edit of a small scenario replans at once, so dragging a
    // wall shows the new plan as you drag.
    {
        let plan = planner.dispatcher();
        let replan = replans_live(planner, scenario).then(|| scenario.clone());
        use_effect_with(replan, move |replan| {
            if let Some(scenario) = replan {
                plan.dispatch(PlannerAction::Start(scenario.clone(), Mode::Running));
            }
        });
    }
    // A plan found is played back on the scenario it was planned for.
    {
        let play = playback.dispatcher();
        let found = planner
            .result
            .clone()
            .and_then(Result::ok)
            .zip(planner.scenario.clone());
        use_effect_with(found, move |found| {
            if let Some((plan, scenario)) = found {
                play.dispatch(PlaybackAction::Show {
                    plan: plan.clone(),
                    source: "planned in the browser".into(),
                    scenario: scenario.clone(),
                });
            }
        });
    }
    // While playing, one frame loop advances the time; it stops when play-back pauses.
    {
        let play = playback.dispatcher();
        use_effect_with(playback.playing, move |&playing| {
            let frames = playing
                .then(|| FrameLoop::start(move |now| play.dispatch(PlaybackAction::Frame(now))));
            move || drop(frames)
        });
    }
}
