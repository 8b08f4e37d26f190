//! Plan the scenario: Run (as fast as the page allows), Watch (a few steps per frame, to see
//! the search), Pause, Step, Reset, with a live count of expansions and the elapsed time, and
//! the outcome in plain words.

use crate::planner::{Mode, Planner, PlannerAction, CHOICES};
use planlab::scenario::Scenario;
use planlab::search::cbs::CbsOptions;
use planlab::search::eecbs::Suboptimality;
use planlab::search::heuristic::Heuristic;
use planlab::search::planner::{cannot_plan, Algorithm, PlannerOptions};
use std::rc::Rc;
use web_sys::{HtmlInputElement, HtmlSelectElement};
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
    let blocked = cannot_plan(&props.scenario, p.algorithm);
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
    let choose = d.reform(|e: Event| {
        let value = e
            .target_dyn_into::<HtmlSelectElement>()
            .map(|s| s.value())
            .unwrap_or_default();
        let algorithm = CHOICES
            .iter()
            .find(|(_, v)| *v == value)
            .map_or(Algorithm::Cbs, |&(a, _)| a);
        PlannerAction::Choose(algorithm, PlannerOptions::default())
    });
    let options = match p.algorithm {
        Algorithm::SpaceTimeAstar => html! {
            <p class="note">{ "Space-time A* through the robot's fetch points, in order, to its goal." }</p>
        },
        Algorithm::CbsStaged => html! {
            <p class="note">{ "As the lab did it: CBS from the starts to the fetch points, then from there to the goals, the stages joined. Robots wait for each other between stages." }</p>
        },
        Algorithm::Prioritised => html! {
            <p class="note">{ "Robots planned one after another, each avoiding those before it: fast on big instances, not optimal." }</p>
        },
        Algorithm::Cbs | Algorithm::Eecbs => cbs_options(d, p.algorithm, p.options),
        // The page does not offer per-robot A* (its A* is the one-robot space-time search).
        Algorithm::Astar => html! {},
    };
    let disabled = blocked.is_some() || finished;
    let outcome = match (&p.result, current) {
        (Some(Ok(plan)), true) if p.violations.is_empty() => {
            // A bounded-suboptimal plan says how far from optimal it can be, as `planlab
            // plan --algo eecbs` does.
            let bound = p.statistics.as_ref().and_then(|s| {
                Some(format!(
                    " Sum of costs {}, at most {:.3} × the optimum (proven lower bound {}).",
                    s.sum_of_costs,
                    s.suboptimality_ratio()?,
                    s.lower_bound?
                ))
            });
            html! {
                <p class="outcome ok" data-outcome="solved">
                    { format!("Solved: lab cost {}, makespan {}.{}", plan.lab_cost(), plan.makespan(), bound.unwrap_or_default()) }
                </p>
            }
        }
        // Planned, but not a plan the robots can drive: said as `planlab plan` says it
        // (which exits 1 for it), never as a green "Solved".
        (Some(Ok(plan)), true) => html! {
            <div class="outcome bad" data-outcome="violations" role="alert">
                <p>{ format!(
                    "Planned (lab cost {}, makespan {}), but the independent check finds {} {}:",
                    plan.lab_cost(), plan.makespan(), p.violations.len(),
                    if p.violations.len() == 1 { "problem" } else { "problems" }) }</p>
                <ul>{ for p.violations.iter().map(|v| html! { <li>{ v }</li> }) }</ul>
                if p.algorithm == Algorithm::CbsStaged {
                    <p class="why">{ "CBS per stage plans each stage on its own, so robots can meet where one stage ends and the next begins; CBS plans all stages together." }</p>
                }
            </div>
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
                <select aria-label="Planner" data-cmd="choose-planner" onchange={choose}>
                    { for CHOICES.iter().map(|&(algorithm, value)| html! {
                        <option {value} selected={p.algorithm == algorithm}>{ menu_label(algorithm) }</option>
                    }) }
                </select>
            </div>
            { options }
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
                    <span data-stat="expansions">{ p.expansions }</span>
                    { counted(p.algorithm, p.expansions) }
                    <span data-stat="planning-ms">{ format!("{:.0}", p.elapsed_ms) }</span>{ " ms" }
                </p>
            }
            // The verdict's line keeps its room while there is none (an edit, a replan), so
            // the page does not shift under the pointer that is editing the grid.
            <div class="outcome-slot">{ outcome }</div>
            if let Some(why) = blocked {
                <p class="note" data-outcome="blocked">{ why }</p>
            }
        </section>
    }
}

/// What `algorithm` counts in its progress line, as many as `n`.
fn counted(algorithm: Algorithm, n: u64) -> &'static str {
    let (one, many) = match algorithm {
        Algorithm::Cbs | Algorithm::Eecbs => (" CT node expanded · ", " CT nodes expanded · "),
        Algorithm::SpaceTimeAstar => (" expansion · ", " expansions · "),
        Algorithm::Astar | Algorithm::CbsStaged | Algorithm::Prioritised => {
            (" step · ", " steps · ")
        }
    };
    if n == 1 {
        one
    } else {
        many
    }
}

/// The planner menu's words for `algorithm`.
fn menu_label(algorithm: Algorithm) -> &'static str {
    match algorithm {
        Algorithm::Cbs => "CBS (optimal, many robots)",
        Algorithm::Eecbs => "EECBS (within w of optimal)",
        Algorithm::CbsStaged => "CBS per stage (the lab's way)",
        Algorithm::Prioritised => "Prioritised (fast, suboptimal)",
        Algorithm::SpaceTimeAstar => "A* (one robot)",
        Algorithm::Astar => "A* (each robot alone)",
    }
}

/// CBS's switches (and EECBS's factor w), as the page's controls.
fn cbs_options(d: &Callback<PlannerAction>, algorithm: Algorithm, options: PlannerOptions) -> Html {
    let o = options.cbs;
    let w = (algorithm == Algorithm::Eecbs).then_some(options.suboptimality);
    let choose = move |cbs, suboptimality| {
        PlannerAction::Choose(
            algorithm,
            PlannerOptions {
                cbs,
                suboptimality,
                ..options
            },
        )
    };
    let set = |f: fn(&mut CbsOptions, &HtmlInputElement)| {
        d.reform(move |e: Event| {
            let mut o = o;
            if let Some(input) = e.target_dyn_into::<HtmlInputElement>() {
                f(&mut o, &input);
            }
            choose(o, options.suboptimality)
        })
    };
    let factor = d.reform(move |e: Event| {
        let typed = e
            .target_dyn_into::<HtmlInputElement>()
            .and_then(|i| i.value().trim().parse::<f64>().ok())
            .and_then(|v| Suboptimality::new(v).ok());
        choose(o, typed.unwrap_or(options.suboptimality))
    });
    let heuristic = d.reform(move |e: Event| {
        let mut o = o;
        o.heuristic = match e
            .target_dyn_into::<HtmlSelectElement>()
            .map(|s| s.value())
            .as_deref()
        {
            Some("none") => Heuristic::None,
            Some("cg") => Heuristic::Cg,
            _ => Heuristic::Wdg,
        };
        choose(o, options.suboptimality)
    });
    // A checkbox for one switch: its input's name, what hovering it says, its label and the
    // field it turns on and off.
    let switch = |name: &'static str,
                  title: &'static str,
                  label: &'static str,
                  field: fn(&mut CbsOptions) -> &mut bool| {
        let onchange = d.reform(move |e: Event| {
            let mut o = o;
            if let Some(input) = e.target_dyn_into::<HtmlInputElement>() {
                *field(&mut o) = input.checked();
            }
            choose(o, options.suboptimality)
        });
        let checked = *field(&mut { o });
        html! {
            <label {title}><input type="checkbox" {checked} {name} {onchange} />{ " " }{ label }</label>
        }
    };
    // The two ends of CBS's history, one click each; the node limit is kept.
    let preset = |cbs: CbsOptions| {
        d.reform(move |_: MouseEvent| {
            choose(
                CbsOptions {
                    max_nodes: o.max_nodes,
                    ..cbs
                },
                options.suboptimality,
            )
        })
    };
    let is = |cbs: CbsOptions| {
        CbsOptions {
            max_nodes: o.max_nodes,
            ..cbs
        } == o
    };
    html! {
        <div class="cbs-options">
            <p class="cbs-presets">
                <button class={classes!("small", is(CbsOptions::classic()).then_some("chosen"))} data-cmd="cbs-classic"
                        title="CBS as Sharon et al. published it (2015): first conflict, no bypass, no heuristic, no reasoning — the tree lectures draw"
                        onclick={preset(CbsOptions::classic())}>{ "Classic CBS" }</button>
                <button class={classes!("small", is(CbsOptions::all_improvements()).then_some("chosen"))} data-cmd="cbs-improved"
                        title="Every improvement on: cardinal conflicts first, bypass, WDG heuristic, target (shared), rectangle, corridor and pseudo-corridor reasoning (CBSH2-RTC), as the command line runs it"
                        onclick={preset(CbsOptions::all_improvements())}>{ "All improvements" }</button>
            </p>
            { switch("prioritize", "split first on a conflict whose every resolution raises the cost (cardinal), then semi-cardinal ones", "cardinal conflicts first", |o| &mut o.prioritize_conflicts) }
            { switch("bypass", "instead of splitting, take a child's path that costs the same and has fewer conflicts", "bypass", |o| &mut o.bypass) }
            <label>{ "heuristic " }
                <select onchange={heuristic} aria-label="CBS heuristic">
                    <option value="wdg" selected={o.heuristic == Heuristic::Wdg}>{ "WDG" }</option>
                    <option value="cg" selected={o.heuristic == Heuristic::Cg}>{ "CG" }</option>
                    <option value="none" selected={o.heuristic == Heuristic::None}>{ "none" }</option>
                </select>
            </label>
            <label>{ "node limit " }
                <input type="number" min="1" value={o.max_nodes.to_string()} name="max-nodes" aria-label="CBS node limit"
                    onchange={set(|o, i| if let Ok(n) = i.value().trim().parse::<u64>() { o.max_nodes = n.max(1) })} />
            </label>
            <span class="cbs-reasoning" role="group" aria-label="Reasoning">
                <span>{ "reasoning:" }</span>
                { switch("target-reasoning", "a robot met on its goal after it arrived: split as 'it finishes later' / 'the other keeps off that goal'", "target", |o| &mut o.target_reasoning) }
                { switch("shared-target-reasoning", "a target split's 'keep off the goal' child bans every robot crossing that goal later, not only the conflict's (off by default in the playground: see the README)", "shared target", |o| &mut o.shared_target_reasoning) }
                { switch("rectangle-reasoning", "two robots crossing an open area on shortest paths: split once with a barrier each", "rectangle", |o| &mut o.rectangle_reasoning) }
                { switch("corridor-reasoning", "two robots meeting head-on in a corridor: split once on who gets through first", "corridor", |o| &mut o.corridor_reasoning) }
                { switch("pseudo-corridor-reasoning", "two robots meeting head-on where each has only one shortest way are split once, as in a corridor of length 1 (off by default in the playground: see the README)", "pseudo-corridor", |o| &mut o.pseudo_corridor_reasoning) }
            </span>
            if let Some(w) = w {
                <label>{ format!("w = {:.2} ", w.get()) }
                    <input type="range" min="1" max="3" step="0.05" value={w.to_string()} name="suboptimality"
                        aria-label="EECBS suboptimality factor w" onchange={factor} />
                </label>
            }
        </div>
    }
}
