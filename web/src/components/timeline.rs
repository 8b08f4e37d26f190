//! Play-back controls for a plan: reset, step back, play / pause, step forward, a seek
//! slider and the speed, with the keys in the tooltips. Shown only when there is a plan.
//! Robot-robot conflicts of the plan (the staged variant's seams), found by the core's
//! independent checker, are marked on the time axis and listed; clicking one seeks there
//! (and the grid marks it while playback is at that time).

use crate::playback::{Playback, PlaybackAction};
use planlab::check::grid::{ConflictPlace, GridConflict};
use planlab::scenario::Scenario;
use std::rc::Rc;
use web_sys::HtmlInputElement;
use yew::prelude::*;

#[derive(Properties, PartialEq)]
pub struct TimelineProps {
    pub playback: Playback,
    pub dispatch: Callback<PlaybackAction>,
    /// The plan's robot-robot conflicts, by time.
    pub conflicts: Rc<Vec<GridConflict>>,
}

#[function_component]
pub fn Timeline(props: &TimelineProps) -> Html {
    let p = &props.playback;
    let d = &props.dispatch;
    let end = p.end();
    let seek = d.reform(|e: InputEvent| {
        let value = e
            .target_dyn_into::<HtmlInputElement>()
            .and_then(|i| i.value().parse::<f64>().ok())
            .unwrap_or(0.0);
        PlaybackAction::Seek(value)
    });
    let conflicts = &props.conflicts;
    let jump = |c: &GridConflict| {
        let time = c.time as f64;
        d.reform(move |_: MouseEvent| PlaybackAction::Seek(time))
    };
    let marks = conflicts.iter().map(|c| {
        let left = if end > 0.0 {
            100.0 * c.time as f64 / end
        } else {
            0.0
        };
        let text = p
            .scenario
            .as_deref()
            .map(|s| describe(s, c))
            .unwrap_or_default();
        html! {
            <button class="conflict-tick" data-time={c.time.to_string()} title={text.clone()}
                    aria-label={text} style={format!("left: {left:.2}%")} onclick={jump(c)} />
        }
    });
    let list = conflicts.iter().map(|c| {
        let text = p.scenario.as_deref().map(|s| describe(s, c)).unwrap_or_default();
        html! {
            <li><button class="link" data-time={c.time.to_string()} onclick={jump(c)}>{ text }</button></li>
        }
    });
    html! {
        <>
        <section class="timeline" aria-label="Play back">
            <button data-cmd="reset" title="Back to the start (r)" aria-label="Back to the start"
                    onclick={d.reform(|_: MouseEvent| PlaybackAction::Reset)}>{ "|◀" }</button>
            <button data-cmd="step-back" title="One step back (←)" aria-label="One step back"
                    onclick={d.reform(|_: MouseEvent| PlaybackAction::Step(-1))}>{ "◀" }</button>
            <button data-cmd="play" class="play" title="Play / pause (space)"
                    aria-label={if p.playing { "Pause" } else { "Play" }}
                    onclick={d.reform(|_: MouseEvent| PlaybackAction::TogglePlay)}>
                { if p.playing { "⏸ Pause" } else { "▶ Play" } }
            </button>
            <button data-cmd="step-forward" title="One step forward (→)" aria-label="One step forward"
                    onclick={d.reform(|_: MouseEvent| PlaybackAction::Step(1))}>{ "▶|" }</button>
            <span class="seek-track">
                <input class="seek" type="range" min="0" max={end.to_string()} step="0.01"
                       value={format!("{:.2}", p.time)} oninput={seek} aria-label="Time step" />
                <span class="conflict-ticks">{ for marks }</span>
            </span>
            <span class="time" aria-live="off">{ format!("t = {:.1} / {}", p.time, end) }</span>
            <span class="speed">
                <button class="small" title="Slower (↓)" aria-label="Slower"
                        onclick={d.reform(|_: MouseEvent| PlaybackAction::Slower)}>{ "−" }</button>
                <span class="speed-value">{ format!("{}×", p.speed()) }</span>
                <button class="small" title="Faster (↑)" aria-label="Faster"
                        onclick={d.reform(|_: MouseEvent| PlaybackAction::Faster)}>{ "+" }</button>
            </span>
        </section>
        if !conflicts.is_empty() {
            <section class="plan-conflicts" aria-label="Conflicts in the plan">
                <h3>{ match conflicts.len() {
                    1 => "1 conflict in this plan".to_owned(),
                    n => format!("{n} conflicts in this plan"),
                } }</h3>
                <ul>{ for list }</ul>
            </section>
        }
        </>
    }
}

/// A conflict in plain words, with the robots' names: "t = 7: robots 1 and 2 both at (3, 4)".
fn describe(scenario: &Scenario, c: &GridConflict) -> String {
    let name = |i: usize| {
        scenario
            .agents
            .get(i)
            .map(|a| a.name.to_string())
            .unwrap_or_default()
    };
    let (a, b) = (name(c.robots.0), name(c.robots.1));
    match c.place {
        ConflictPlace::Vertex(cell) => format!("t = {}: robots {a} and {b} both at {cell}", c.time),
        ConflictPlace::Swap(x, y) => format!(
            "t = {} → {}: robots {a} and {b} swap cells {x} and {y}",
            c.time - 1,
            c.time
        ),
    }
}
