//! The panel's settings as labelled sliders (value shown beside each) and selects. Each
//! control reports a new [`Settings`]; the panel restarts the search from it.

use super::session::Settings;
use planlab::continuous::tree::TreeAlgo;
use planlab::scenario::Scenario;
use web_sys::{HtmlInputElement, HtmlSelectElement};
use yew::prelude::*;

/// Largest seed the slider offers (the "new seed" button draws from the same range).
pub const MAX_SEED: u64 = 9999;

#[derive(Properties, PartialEq)]
pub struct ControlsProps {
    pub scenario: std::rc::Rc<Scenario>,
    pub settings: Settings,
    /// γ* of the map, shown while γ is left to the map.
    pub default_gamma: f64,
    pub on_change: Callback<Settings>,
}

struct Slider {
    id: &'static str,
    label: &'static str,
    min: f64,
    max: f64,
    step: f64,
    value: f64,
    shown: String,
}

fn slider(s: Slider, on_input: Callback<f64>) -> Html {
    let oninput = Callback::from(move |e: InputEvent| {
        let input: HtmlInputElement = e.target_unchecked_into();
        if let Ok(v) = input.value().parse::<f64>() {
            on_input.emit(v);
        }
    });
    html! {
        <div class="rrt-slider">
            <label for={s.id}>{ s.label }</label>
            <input type="range" id={s.id} min={s.min.to_string()} max={s.max.to_string()}
                   step={s.step.to_string()} value={s.value.to_string()} {oninput} />
            <output for={s.id} class="value">{ s.shown }</output>
        </div>
    }
}

#[function_component]
pub fn Controls(props: &ControlsProps) -> Html {
    let settings = props.settings;
    let p = settings.params;
    let change = |f: fn(&mut Settings, f64)| {
        let on_change = props.on_change.clone();
        Callback::from(move |v: f64| {
            let mut s = settings;
            f(&mut s, v);
            on_change.emit(s);
        })
    };
    let on_algo = {
        let on_change = props.on_change.clone();
        Callback::from(move |e: Event| {
            let select: HtmlSelectElement = e.target_unchecked_into();
            let algo = if select.value() == "rrt" {
                TreeAlgo::Rrt
            } else {
                TreeAlgo::RrtStar
            };
            on_change.emit(Settings { algo, ..settings });
        })
    };
    let on_agent = {
        let on_change = props.on_change.clone();
        Callback::from(move |e: Event| {
            let select: HtmlSelectElement = e.target_unchecked_into();
            if let Ok(agent) = select.value().parse::<usize>() {
                on_change.emit(Settings { agent, ..settings });
            }
        })
    };
    let on_new_seed = {
        let on_change = props.on_change.clone();
        Callback::from(move |_: MouseEvent| {
            // Any other seed than the current one, so the press always shows a new tree.
            let draw = (js_sys::Math::random() * MAX_SEED as f64) as u64;
            let seed = if draw >= settings.seed {
                draw + 1
            } else {
                draw
            }
            .min(MAX_SEED);
            on_change.emit(Settings { seed, ..settings });
        })
    };
    let on_map_gamma = {
        let on_change = props.on_change.clone();
        Callback::from(move |_: MouseEvent| {
            let mut s = settings;
            s.params.gamma = None;
            on_change.emit(s);
        })
    };
    let gamma = p.gamma.unwrap_or(props.default_gamma);
    let robots: Html = props
        .scenario
        .agents
        .iter()
        .enumerate()
        .map(|(i, a)| {
            html! { <option value={i.to_string()} selected={i == settings.agent}>
                { format!("robot {} ({} stage{})", a.name, a.fetch.len() + 1, if a.fetch.is_empty() { "" } else { "s" }) }
            </option> }
        })
        .collect();
    html! {
        <div class="rrt-controls">
            <div class="rrt-selects">
                <label>{ "Planner " }
                    <select id="rrt-algo" onchange={on_algo}>
                        <option value="rrt" selected={settings.algo == TreeAlgo::Rrt}>{ "RRT" }</option>
                        <option value="rrt-star" selected={settings.algo == TreeAlgo::RrtStar}>{ "RRT*" }</option>
                    </select>
                </label>
                <label>{ "Robot " }
                    <select id="rrt-agent" onchange={on_agent}>{ robots }</select>
                </label>
            </div>
            { slider(Slider { id: "rrt-step-size", label: "Step size", min: 0.1, max: 3.0, step: 0.05,
                value: p.step, shown: format!("{:.2} cell", p.step) },
                change(|s, v| s.params.step = v)) }
            { slider(Slider { id: "rrt-goal-bias", label: "Goal bias", min: 0.01, max: 0.5, step: 0.01,
                value: p.goal_bias, shown: format!("{:.0} %", p.goal_bias * 100.0) },
                change(|s, v| s.params.goal_bias = v)) }
            <div class="rrt-slider-row">
                { slider(Slider { id: "rrt-gamma", label: "γ (RRT* near radius)", min: 0.5, max: 30.0, step: 0.1,
                    value: gamma, shown: if p.gamma.is_some() { format!("{gamma:.1}") } else { format!("{gamma:.1} (γ*)") } },
                    change(|s, v| s.params.gamma = Some(v))) }
                <button class="small" id="rrt-gamma-star" disabled={p.gamma.is_none()} onclick={on_map_gamma}
                        title="Use γ* = 2 (1.5 · free area / π)^½, the smallest γ for which RRT* converges">{ "γ*" }</button>
            </div>
            { slider(Slider { id: "rrt-samples", label: "Iterations per stage", min: 100.0, max: 20000.0, step: 100.0,
                value: p.samples as f64, shown: p.samples.to_string() },
                change(|s, v| s.params.samples = v as u32)) }
            { slider(Slider { id: "rrt-radius", label: "Robot radius", min: 0.05, max: 0.45, step: 0.01,
                value: p.radius, shown: format!("{:.2} cell", p.radius) },
                change(|s, v| s.params.radius = v)) }
            <div class="rrt-slider-row">
                { slider(Slider { id: "rrt-seed", label: "Seed", min: 0.0, max: MAX_SEED as f64, step: 1.0,
                    value: settings.seed as f64, shown: settings.seed.to_string() },
                    change(|s, v| s.seed = v as u64)) }
                <button class="small" id="rrt-new-seed" onclick={on_new_seed}>{ "New seed" }</button>
            </div>
        </div>
    }
}
