//! The rollout's settings as the user sets them (controller law and gains, caps, tolerance,
//! timed mode's pace, cell size) and the form of pickers and sliders that edits them. The
//! settings are a thin layer over the core's [`RolloutConfig`]: [`RolloutSettings::config`]
//! is the only translation.

use planlab::robot::controller::{ControllerConfig, FollowerLaw, PidGains};
use planlab::robot::rollout::{Hold, Mode, RolloutConfig};
use web_sys::HtmlInputElement;
use yew::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeChoice {
    Async,
    Timed,
    Dependency,
}

impl ModeChoice {
    pub const ALL: [ModeChoice; 3] = [ModeChoice::Async, ModeChoice::Timed, ModeChoice::Dependency];

    pub fn name(self) -> &'static str {
        match self {
            ModeChoice::Async => "async",
            ModeChoice::Timed => "timed",
            ModeChoice::Dependency => "dependency",
        }
    }

    pub fn explain(self) -> &'static str {
        match self {
            ModeChoice::Async => "each robot follows its waypoints ignoring t (the lab's script)",
            ModeChoice::Timed => {
                "a robot does not leave waypoint k before the schedule's time for k"
            }
            ModeChoice::Dependency => {
                "a robot enters a cell only after every robot scheduled there earlier has left it"
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControllerChoice {
    Sim,
    Real,
    Pid,
}

impl ControllerChoice {
    pub const ALL: [ControllerChoice; 3] = [
        ControllerChoice::Sim,
        ControllerChoice::Real,
        ControllerChoice::Pid,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ControllerChoice::Sim => "sim",
            ControllerChoice::Real => "real",
            ControllerChoice::Pid => "pid",
        }
    }

    pub fn explain(self) -> &'static str {
        match self {
            ControllerChoice::Sim => "simulation script: v = K1·cos θ, ω = K2·θ",
            ControllerChoice::Real => "robot script: v = k·d·cos θ, ω = kθ·θ",
            ControllerChoice::Pid => "PID on distance and heading (ki = 0 is the report's P+D)",
        }
    }
}

/// Everything the user can change about a rollout. Gains of every law are kept, so going
/// back to a controller finds its sliders where they were.
#[derive(Clone, Debug, PartialEq)]
pub struct RolloutSettings {
    pub controller: ControllerChoice,
    pub k1: f64,
    pub k2: f64,
    pub k_linear: f64,
    pub k_angular: f64,
    pub pid_linear: PidGains,
    pub pid_angular: PidGains,
    pub max_linear: f64,
    pub max_angular: f64,
    pub tolerance_m: f64,
    /// Timed mode's seconds per plan step; `None` follows the core's default for the caps.
    pub seconds_per_step: Option<f64>,
    pub cell_size_m: f64,
}

impl Default for RolloutSettings {
    fn default() -> Self {
        let c = ControllerConfig::default();
        let (
            FollowerLaw::Sim { k1, k2 },
            FollowerLaw::Real {
                k_linear,
                k_angular,
            },
            FollowerLaw::Pid { linear, angular },
        ) = (FollowerLaw::sim(), FollowerLaw::real(), FollowerLaw::pid())
        else {
            unreachable!("the core's named laws are of their own kind")
        };
        RolloutSettings {
            controller: ControllerChoice::Sim,
            k1,
            k2,
            k_linear,
            k_angular,
            pid_linear: linear,
            pid_angular: angular,
            max_linear: c.max_linear,
            max_angular: c.max_angular,
            tolerance_m: c.tolerance_m,
            seconds_per_step: None,
            cell_size_m: 1.0,
        }
    }
}

impl RolloutSettings {
    /// The core's configuration for one mode, with the holds applied and the trace kept for
    /// the plots.
    pub fn config(&self, mode: ModeChoice, holds: &[Hold]) -> RolloutConfig {
        let law = match self.controller {
            ControllerChoice::Sim => FollowerLaw::Sim {
                k1: self.k1,
                k2: self.k2,
            },
            ControllerChoice::Real => FollowerLaw::Real {
                k_linear: self.k_linear,
                k_angular: self.k_angular,
            },
            ControllerChoice::Pid => FollowerLaw::Pid {
                linear: self.pid_linear,
                angular: self.pid_angular,
            },
        };
        let mut config = RolloutConfig {
            controller: ControllerConfig {
                law,
                max_linear: self.max_linear,
                max_angular: self.max_angular,
                tolerance_m: self.tolerance_m,
                ..ControllerConfig::default()
            },
            holds: holds.to_vec(),
            record_trace: true,
            ..RolloutConfig::default()
        };
        config.mode = match mode {
            ModeChoice::Async => Mode::Async,
            ModeChoice::Dependency => Mode::Dependency,
            ModeChoice::Timed => Mode::Timed {
                seconds_per_step: self.seconds_per_step(&config),
            },
        };
        config
    }

    pub fn seconds_per_step(&self, config: &RolloutConfig) -> f64 {
        self.seconds_per_step
            .unwrap_or_else(|| config.default_seconds_per_step(self.cell_size_m))
    }
}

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

#[derive(Properties, PartialEq)]
pub struct SettingsFormProps {
    pub settings: RolloutSettings,
    pub mode: ModeChoice,
    pub on_change: Callback<RolloutSettings>,
    pub on_mode: Callback<ModeChoice>,
}

#[function_component]
pub fn SettingsForm(props: &SettingsFormProps) -> Html {
    let s = &props.settings;
    // Each slider edits one field of a copy of the settings.
    let edit = |f: fn(&mut RolloutSettings, f64)| {
        let (settings, on_change) = (s.clone(), props.on_change.clone());
        move |v: f64| {
            let mut next = settings.clone();
            f(&mut next, v);
            on_change.emit(next);
        }
    };
    let gains = match s.controller {
        ControllerChoice::Sim => html! { <>
            { slider(Slider { id: "k1", label: "K1", unit: "m/s", min: 0.0, max: 0.5, step: 0.01 }, s.k1, edit(|s, v| s.k1 = v)) }
            { slider(Slider { id: "k2", label: "K2", unit: "1/s", min: 0.0, max: 6.0, step: 0.1 }, s.k2, edit(|s, v| s.k2 = v)) }
        </> },
        ControllerChoice::Real => html! { <>
            { slider(Slider { id: "k-linear", label: "k (linear)", unit: "1/s", min: 0.0, max: 2.0, step: 0.05 }, s.k_linear, edit(|s, v| s.k_linear = v)) }
            { slider(Slider { id: "k-angular", label: "kθ (angular)", unit: "1/s", min: 0.0, max: 6.0, step: 0.1 }, s.k_angular, edit(|s, v| s.k_angular = v)) }
        </> },
        ControllerChoice::Pid => html! { <>
            { slider(Slider { id: "pid-linear-kp", label: "linear kp", unit: "", min: 0.0, max: 2.0, step: 0.05 }, s.pid_linear.kp, edit(|s, v| s.pid_linear.kp = v)) }
            { slider(Slider { id: "pid-linear-ki", label: "linear ki", unit: "", min: 0.0, max: 1.0, step: 0.01 }, s.pid_linear.ki, edit(|s, v| s.pid_linear.ki = v)) }
            { slider(Slider { id: "pid-linear-kd", label: "linear kd", unit: "", min: 0.0, max: 1.0, step: 0.01 }, s.pid_linear.kd, edit(|s, v| s.pid_linear.kd = v)) }
            { slider(Slider { id: "pid-angular-kp", label: "angular kp", unit: "", min: 0.0, max: 6.0, step: 0.1 }, s.pid_angular.kp, edit(|s, v| s.pid_angular.kp = v)) }
            { slider(Slider { id: "pid-angular-ki", label: "angular ki", unit: "", min: 0.0, max: 1.0, step: 0.01 }, s.pid_angular.ki, edit(|s, v| s.pid_angular.ki = v)) }
            { slider(Slider { id: "pid-angular-kd", label: "angular kd", unit: "", min: 0.0, max: 1.0, step: 0.01 }, s.pid_angular.kd, edit(|s, v| s.pid_angular.kd = v)) }
        </> },
    };
    let pace = s.seconds_per_step(&s.config(ModeChoice::Timed, &[]));
    html! {
        <div class="motion-settings">
            <fieldset class="picker" data-picker="mode">
                <legend>{ "Mode" }</legend>
                { for ModeChoice::ALL.into_iter().map(|m| html! {
                    <label title={m.explain()}>
                        <input type="radio" name="motion-mode" value={m.name()} checked={m == props.mode}
                               onchange={props.on_mode.reform(move |_: Event| m)} />
                        { m.name() }
                    </label>
                }) }
            </fieldset>
            <fieldset class="picker" data-picker="controller">
                <legend>{ "Controller" }</legend>
                { for ControllerChoice::ALL.into_iter().map(|c| {
                    let (settings, on_change) = (s.clone(), props.on_change.clone());
                    html! {
                        <label title={c.explain()}>
                            <input type="radio" name="motion-controller" value={c.name()} checked={c == s.controller}
                                   onchange={Callback::from(move |_: Event| on_change.emit(RolloutSettings { controller: c, ..settings.clone() }))} />
                            { c.name() }
                        </label>
                    }
                }) }
            </fieldset>
            <p class="note">{ props.mode.explain() }{ "; " }{ s.controller.explain() }</p>
            <div class="sliders">
                { gains }
                { slider(Slider { id: "max-linear", label: "linear cap", unit: "m/s", min: 0.02, max: 0.22, step: 0.01 }, s.max_linear, edit(|s, v| s.max_linear = v)) }
                { slider(Slider { id: "max-angular", label: "angular cap", unit: "rad/s", min: 0.1, max: 2.84, step: 0.01 }, s.max_angular, edit(|s, v| s.max_angular = v)) }
                { slider(Slider { id: "tolerance", label: "waypoint tolerance", unit: "m", min: 0.01, max: 0.2, step: 0.01 }, s.tolerance_m, edit(|s, v| s.tolerance_m = v)) }
                { slider(Slider { id: "cell-size", label: "cell size", unit: "m", min: 0.05, max: 1.0, step: 0.005 }, s.cell_size_m, edit(|s, v| s.cell_size_m = v)) }
                { slider(Slider { id: "step-seconds", label: "timed: s per step", unit: "s", min: 0.5, max: 20.0, step: 0.05 }, pace, edit(|s, v| s.seconds_per_step = Some(v))) }
            </div>
        </div>
    }
}
