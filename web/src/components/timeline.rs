//! Play-back controls for a plan: reset, step back, play / pause, step forward, a seek
//! slider and the speed, with the keys in the tooltips. Shown only when there is a plan.

use crate::playback::{Playback, PlaybackAction};
use web_sys::HtmlInputElement;
use yew::prelude::*;

#[derive(Properties, PartialEq)]
pub struct TimelineProps {
    pub playback: Playback,
    pub dispatch: Callback<PlaybackAction>,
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
    html! {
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
            <input class="seek" type="range" min="0" max={end.to_string()} step="0.01"
                   value={format!("{:.2}", p.time)} oninput={seek} aria-label="Time step" />
            <span class="time" aria-live="off">{ format!("t = {:.1} / {}", p.time, end) }</span>
            <span class="speed">
                <button class="small" title="Slower (↓)" aria-label="Slower"
                        onclick={d.reform(|_: MouseEvent| PlaybackAction::Slower)}>{ "−" }</button>
                <span class="speed-value">{ format!("{}×", p.speed()) }</span>
                <button class="small" title="Faster (↑)" aria-label="Faster"
                        onclick={d.reform(|_: MouseEvent| PlaybackAction::Faster)}>{ "+" }</button>
            </span>
        </section>
    }
}
