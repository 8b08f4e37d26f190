//! A labelled range slider with its value and unit beside it, as the rollout and NMPC
//! settings use it.

use web_sys::HtmlInputElement;
use yew::prelude::*;

/// One slider: label, range, the value shown beside it.
#[derive(Clone, Copy)]
pub struct Slider {
    pub id: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    pub min: f64,
    pub max: f64,
    pub step: f64,
}

/// The slider `s` showing `value`; `set` gets each new value as it is dragged.
pub fn slider(s: Slider, value: f64, set: impl Fn(f64) + 'static) -> Html {
    let oninput = Callback::from(move |e: InputEvent| {
        if let Some(v) = e
            .target_dyn_into::<HtmlInputElement>()
            .and_then(|i| i.value().parse::<f64>().ok())
        {
            set(v);
        }
    });
    let decimals = if s.step >= 1.0 {
        0
    } else if s.step >= 0.1 {
        1
    } else if s.step >= 0.01 {
        2
    } else {
        3
    };
    html! {
        <label class="slider" for={format!("setting-{}", s.id)}>
            <span class="slider-label">{ s.label }</span>
            <input id={format!("setting-{}", s.id)} type="range" min={s.min.to_string()} max={s.max.to_string()}
                   step={s.step.to_string()} value={value.to_string()} {oninput}
                   data-setting={s.id} />
            <output class="slider-value">{ format!("{value:.decimals$} {}", s.unit) }</output>
        </label>
    }
}
