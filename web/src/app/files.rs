//! Files into the playground: opened, dropped or pasted files (a scenario, a plan for it, or
//! both), and the example scenarios. Everything is read by the core; a file it cannot read
//! leaves the scenario as it was and shows the core's message.

use crate::browser::{self, TextFile};
use crate::editor::Action;
use crate::examples::EXAMPLES;
use crate::playback::{Playback, PlaybackAction};
use crate::scenario_files::{self, Imported};
use planlab::scenario::Scenario;
use std::rc::Rc;
use web_sys::DragEvent;
use yew::platform::spawn_local;
use yew::prelude::*;

/// Loads files read from the user: a scenario replaces the one edited (`current`), a plan
/// plays back on it if it fits.
pub fn on_files(
    dispatch: &Callback<Action>,
    play: UseReducerDispatcher<Playback>,
    current: &Rc<Scenario>,
) -> Callback<Vec<TextFile>> {
    let (dispatch, current) = (dispatch.clone(), current.clone());
    Callback::from(
        move |files: Vec<TextFile>| match scenario_files::import_any(&files) {
            Ok((Imported::Scenario(scenario), source)) => {
                dispatch.emit(Action::Load { scenario, source })
            }
            Ok((Imported::Plan(plan), source)) => {
                match planlab::io::check_plan_fits(&plan, &current) {
                    Ok(()) => play.dispatch(PlaybackAction::Show {
                        plan: Rc::new(plan),
                        source,
                        scenario: current.clone(),
                    }),
                    Err(m) => dispatch.emit(Action::ImportFailed(format!("{source}: {m}"))),
                }
            }
            Ok((Imported::ScenarioAndPlan(scenario, plan), source)) => {
                let for_scenario = Rc::new(scenario.clone());
                dispatch.emit(Action::Load {
                    scenario,
                    source: source.clone(),
                });
                play.dispatch(PlaybackAction::Show {
                    plan: Rc::new(plan),
                    source,
                    scenario: for_scenario,
                });
            }
            Err(message) => dispatch.emit(Action::ImportFailed(message)),
        },
    )
}

/// Loads example `i` of [`EXAMPLES`].
pub fn on_example(dispatch: &Callback<Action>) -> Callback<usize> {
    dispatch.reform(|i: usize| {
        let ex = &EXAMPLES[i];
        match scenario_files::import(&[TextFile {
            name: ex.file.into(),
            text: ex.yaml.into(),
        }]) {
            Ok((scenario, _)) => Action::Load {
                scenario,
                source: ex.title.into(),
            },
            Err(message) => Action::ImportFailed(format!("example {}: {message}", ex.title)),
        }
    })
}

/// Reads the files dropped on the page and hands them to `on_files` (or the read error to
/// `on_error`).
pub fn on_drop(
    on_files: &Callback<Vec<TextFile>>,
    on_error: &Callback<String>,
) -> Callback<DragEvent> {
    let (on_files, on_error) = (on_files.clone(), on_error.clone());
    Callback::from(move |e: DragEvent| {
        e.prevent_default();
        let Some(files) = e.data_transfer().and_then(|d| d.files()) else {
            return;
        };
        let (on_files, on_error) = (on_files.clone(), on_error.clone());
        spawn_local(async move {
            match browser::read_files(files).await {
                Ok(read) if !read.is_empty() => on_files.emit(read),
                Ok(_) => {}
                Err(m) => on_error.emit(m),
            }
        });
    })
}
