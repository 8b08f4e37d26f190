//! Plan the scenario: Run (as fast as the page allows), Watch (a few steps per frame, to see
//! the search), Pause, Step, Reset, with a live count of expansions and the elapsed time, and
//! the outcome in plain words.

use crate::planner::{cannot_plan, Mode, Planner, PlannerAction};
use planlab::scenario::Scenario;
use std::rc::Rc;
use yew::prelude::*;

#[derive(Properties, PartialEq)]
pub struct PlannerPanelProps {
    pub planner: Planner,
    pub scenario: Rc<Scenario>,
    pub dispatch: Callback<PlannerAction>,
}

#[function_component]
pub fn PlannerPanel(props: &PlannerPanelProps) -> Html {
    let p = &props.planner;
    let d = &props.dispatch;
    let blocked = cannot_plan(&props.scenario);
    // A search of another scenario (before an edit) starts over.
    let current = p.scenario.as_deref() == Some(&*props.scenario);
    let go = |mode: Mode| {
        let scenario = props.scenario.clone();
        d.reform(move |_: MouseEvent| {
            if current {
                PlannerAction::SetMode(mode)
            } else {
                PlannerAction::Start(scenario.clone(), mode)
            }
        })
    };
    let step = {
        let scenario = props.scenario.clone();
        let d = d.clone();
        Callback::from(move |_: MouseEvent| {
            if !current {
                d.emit(PlannerAction::Start(scenario.clone(), Mode::Paused));
            }
            d.emit(PlannerAction::Step);
        })
    };
    let finished = current && p.result.is_some();
    let disabled = blocked.is_some() || finished;
    let outcome = match (&p.result, current) {
        (Some(Ok(plan)), true) => html! {
            <p class="outcome ok" data-outcome="solved">
                { format!("Solved: lab cost {}, makespan {}.", plan.lab_cost(), plan.makespan()) }
            </p>
        },
        (Some(Err(why)), true) => {
            html! { <p class="outcome bad" data-outcome="failed">{ why }</p> }
        }
        _ => html! {},
    };
    html! {
        <section class="panel planner" aria-label="Planner">
            <div class="panel-head">
                <h2>{ "Planner" }</h2>
                <span class="planner-name">{ "A* (one robot, through its fetch points)" }</span>
            </div>
            <div class="button-row">
                <button data-cmd="plan-run" class="primary" disabled={disabled || (current && p.mode == Mode::Running)}
                        title="Plan as fast as the page allows" onclick={go(Mode::Running)}>{ "Run" }</button>
                <button data-cmd="plan-watch" disabled={disabled || (current && p.mode == Mode::Watching)}
                        title="Watch the search, a few steps per frame" onclick={go(Mode::Watching)}>{ "Watch" }</button>
                <button data-cmd="plan-pause" disabled={!current || p.mode == Mode::Paused}
                        title="Pause the search" onclick={d.reform(|_: MouseEvent| PlannerAction::SetMode(Mode::Paused))}>{ "Pause" }</button>
                <button data-cmd="plan-step" disabled={disabled} title="One step of the search" onclick={step}>{ "Step" }</button>
                <button data-cmd="plan-reset" disabled={p.scenario.is_none()} title="Forget the search"
                        onclick={d.reform(|_: MouseEvent| PlannerAction::Reset)}>{ "Reset" }</button>
            </div>
            <div class="planner-speed">
                <span>{ "watch speed" }</span>
                <button class="small" aria-label="Slower search" onclick={d.reform(|_: MouseEvent| PlannerAction::Slower)}>{ "−" }</button>
                <span class="speed-value">{ format!("{}/frame", p.watch_speed()) }</span>
                <button class="small" aria-label="Faster search" onclick={d.reform(|_: MouseEvent| PlannerAction::Faster)}>{ "+" }</button>
            </div>
            if current {
                <p class="planner-progress" aria-live="off">
                    <span data-stat="expansions">{ p.expansions }</span>{ " expansions · " }
                    <span data-stat="planning-ms">{ format!("{:.0}", p.elapsed_ms) }</span>{ " ms" }
                </p>
            }
            { outcome }
            if let Some(why) = blocked {
                <p class="note" data-outcome="blocked">{ why }</p>
            }
        </section>
    }
}
