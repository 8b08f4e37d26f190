//! The rollout's settings as the user sets them (a robot preset, then its gains, caps,
//! tolerance, timed mode's pace, cell size) and the form of pickers and sliders that edits them. The
//! settings are a thin layer over the core's [`RolloutConfig`]: [`RolloutSettings::config`]
//! is the only translation.

use crate::components::widgets::slider::{slider, Slider};
use planlab::robot::arena::Arena;
use planlab::robot::controller::{ControllerConfig, FollowerLaw, ReachedShape};
use planlab::robot::preset::RobotPreset;
use planlab::robot::rollout::{Hold, Mode, RolloutConfig};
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

/// What a preset's follower law is called in the page, for the gain sliders shown.
fn law_name(law: &FollowerLaw) -> &'static str {
    match law {
        FollowerLaw::Sim { .. } => "v = K1·cos θ, ω = K2·θ",
        FollowerLaw::Real { .. } => "v = k·d·cos θ, ω = kθ·θ",
        FollowerLaw::Pid { .. } => "PID on distance and heading (ki = 0 is the report's P+D)",
    }
}

/// Everything the user can change about a rollout: a preset (the core's [`RobotPreset`],
/// the same list as `planlab simulate --preset`) and the values the sliders moved away from
/// it. Choosing a preset resets every slider to the preset's values.
#[derive(Clone, Debug, PartialEq)]
pub struct RolloutSettings {
    pub preset: RobotPreset,
    /// The preset's follower law with the gains as the sliders set them.
    pub law: FollowerLaw,
    pub max_linear: f64,
    pub max_angular: f64,
    pub tolerance_m: f64,
    /// Timed mode's seconds per plan step; `None` follows the core's default for the caps.
    pub seconds_per_step: Option<f64>,
    /// Metres per cell; on a real arena the mean of its sides' (for paces and sizes only).
    pub cell_size_m: f64,
    /// The real arena the plan is rolled out on, if chosen in the calibration: then the
    /// markers' homography, not the cell size, maps every point (skewed marker sets too).
    pub arena: Option<Arena>,
}

impl Default for RolloutSettings {
    fn default() -> Self {
        RolloutSettings::of(RobotPreset::PybulletCourse)
    }
}

impl RolloutSettings {
    /// The preset's own values.
    pub fn of(preset: RobotPreset) -> Self {
        let p = preset.parameters();
        RolloutSettings {
            preset,
            law: p.controller.law,
            max_linear: p.controller.max_linear,
            max_angular: p.controller.max_angular,
            tolerance_m: p.controller.tolerance_m,
            seconds_per_step: None,
            cell_size_m: p.cell_size_m,
            arena: None,
        }
    }

    /// These settings on the real arena of `arena`. The arena's obstacles are marks on the
    /// floor (the core refuses solid walls there), so a preset with solid walls gives way
    /// to the lab robots' own, turtlebot3-lab.
    pub fn on_arena(&self, arena: Arena) -> Self {
        let base = if self.preset.parameters().solid_walls {
            RolloutSettings::of(RobotPreset::Turtlebot3Lab)
        } else {
            self.clone()
        };
        RolloutSettings {
            cell_size_m: arena.cell_size_m(),
            arena: Some(arena),
            ..base
        }
    }

    /// True while no slider has moved the settings away from the preset (a real arena, and
    /// the cell size it gives, are where, not how, the robots drive).
    pub fn is_the_preset(&self) -> bool {
        let preset = RolloutSettings::of(self.preset);
        let how = match self.arena {
            Some(_) => RolloutSettings {
                arena: None,
                cell_size_m: preset.cell_size_m,
                ..self.clone()
            },
            None => self.clone(),
        };
        how == preset
    }

    /// The core's configuration for one mode, with the holds applied and the trace kept for
    /// the plots.
    pub fn config(&self, mode: ModeChoice, holds: &[Hold]) -> RolloutConfig {
        let mut config = self.preset.rollout_config();
        config.controller = ControllerConfig {
            law: self.law,
            max_linear: self.max_linear,
            max_angular: self.max_angular,
            tolerance_m: self.tolerance_m,
            ..config.controller
        };
        config.holds = holds.to_vec();
        config.record_trace = true;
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
    // Each gain slider edits one gain of the preset's law.
    let gain = |id: &'static str,
                label: &'static str,
                unit: &'static str,
                max: f64,
                step: f64,
                get: fn(&FollowerLaw) -> f64,
                set: fn(&mut FollowerLaw, f64)| {
        let (settings, on_change) = (s.clone(), props.on_change.clone());
        slider(
            Slider {
                id,
                label,
                unit,
                min: 0.0,
                max,
                step,
            },
            get(&s.law),
            move |v| {
                let mut next = settings.clone();
                set(&mut next.law, v);
                on_change.emit(next);
            },
        )
    };
    let gains = match s.law {
        FollowerLaw::Sim { .. } => html! { <>
            { gain("k1", "K1", "m/s", 1.0, 0.01, |l| match l { FollowerLaw::Sim { k1, .. } => *k1, _ => 0.0 }, |l, v| if let FollowerLaw::Sim { k1, .. } = l { *k1 = v }) }
            { gain("k2", "K2", "1/s", 6.0, 0.01, |l| match l { FollowerLaw::Sim { k2, .. } => *k2, _ => 0.0 }, |l, v| if let FollowerLaw::Sim { k2, .. } = l { *k2 = v }) }
        </> },
        FollowerLaw::Real { .. } => html! { <>
            { gain("k-linear", "k (linear)", "1/s", 2.0, 0.05, |l| match l { FollowerLaw::Real { k_linear, .. } => *k_linear, _ => 0.0 }, |l, v| if let FollowerLaw::Real { k_linear, .. } = l { *k_linear = v }) }
            { gain("k-angular", "kθ (angular)", "1/s", 6.0, 0.1, |l| match l { FollowerLaw::Real { k_angular, .. } => *k_angular, _ => 0.0 }, |l, v| if let FollowerLaw::Real { k_angular, .. } = l { *k_angular = v }) }
        </> },
        FollowerLaw::Pid { .. } => html! { <>
            { gain("pid-linear-kp", "linear kp", "", 2.0, 0.05, |l| match l { FollowerLaw::Pid { linear, .. } => linear.kp, _ => 0.0 }, |l, v| if let FollowerLaw::Pid { linear, .. } = l { linear.kp = v }) }
            { gain("pid-linear-ki", "linear ki", "", 1.0, 0.01, |l| match l { FollowerLaw::Pid { linear, .. } => linear.ki, _ => 0.0 }, |l, v| if let FollowerLaw::Pid { linear, .. } = l { linear.ki = v }) }
            { gain("pid-linear-kd", "linear kd", "", 1.0, 0.01, |l| match l { FollowerLaw::Pid { linear, .. } => linear.kd, _ => 0.0 }, |l, v| if let FollowerLaw::Pid { linear, .. } = l { linear.kd = v }) }
            { gain("pid-angular-kp", "angular kp", "", 6.0, 0.1, |l| match l { FollowerLaw::Pid { angular, .. } => angular.kp, _ => 0.0 }, |l, v| if let FollowerLaw::Pid { angular, .. } = l { angular.kp = v }) }
            { gain("pid-angular-ki", "angular ki", "", 1.0, 0.01, |l| match l { FollowerLaw::Pid { angular, .. } => angular.ki, _ => 0.0 }, |l, v| if let FollowerLaw::Pid { angular, .. } = l { angular.ki = v }) }
            { gain("pid-angular-kd", "angular kd", "", 1.0, 0.01, |l| match l { FollowerLaw::Pid { angular, .. } => angular.kd, _ => 0.0 }, |l, v| if let FollowerLaw::Pid { angular, .. } = l { angular.kd = v }) }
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
            <fieldset class="picker" data-picker="preset">
                <legend>{ "Robots (preset)" }</legend>
                { for RobotPreset::ALL.into_iter().map(|p| {
                    let on_change = props.on_change.clone();
                    html! {
                        <label title={p.help()}>
                            <input type="radio" name="motion-preset" value={p.name()} checked={p == s.preset}
                                   onchange={Callback::from(move |_: Event| on_change.emit(RolloutSettings::of(p)))} />
                            { p.name() }
                        </label>
                    }
                }) }
            </fieldset>
            // The preset's line already gives its law with its gains; only moved sliders
            // need the law named again, as the sliders' gains now fill it.
            <p class="note" data-note="preset">
                <span class="preset-line">{ format!("Predicted with {}: {}.", s.preset, s.preset.help()) }</span>
                if !s.is_the_preset() {
                    <span class="preset-line">{ format!("Sliders moved: {} with the gains set below.", law_name(&s.law)) }</span>
                }
                if let Some(arena) = &s.arena {
                    <span class="preset-line" data-note="arena">{ format!(
                        "On the real arena: every point goes through the markers' homography (cells {:.3}–{:.3} m); moving the cell-size slider goes back to square cells.",
                        arena.cell_size_range_m().0, arena.cell_size_range_m().1) }</span>
                }
                <span class="preset-line" data-note="mode">{ format!("Mode {}: {}.", props.mode.name(), props.mode.explain()) }</span>
            </p>
            <PresetComparison shown={s.preset} />
            <div class="sliders">
                { gains }
                { slider(Slider { id: "max-linear", label: "linear cap", unit: "m/s", min: 0.02, max: 1.0, step: 0.01 }, s.max_linear, edit(|s, v| s.max_linear = v)) }
                { slider(Slider { id: "max-angular", label: "angular cap", unit: "rad/s", min: 0.1, max: 5.0, step: 0.01 }, s.max_angular, edit(|s, v| s.max_angular = v)) }
                { slider(Slider { id: "tolerance", label: "waypoint tolerance", unit: "m", min: 0.01, max: 0.5, step: 0.01 }, s.tolerance_m, edit(|s, v| s.tolerance_m = v)) }
                { slider(Slider { id: "cell-size", label: "cell size", unit: "m", min: 0.05, max: 1.0, step: 0.005 }, s.cell_size_m, edit(|s, v| { s.cell_size_m = v; s.arena = None; })) }
                { slider(Slider { id: "step-seconds", label: "timed: s per step", unit: "s", min: 0.5, max: 20.0, step: 0.05 }, pace, edit(|s, v| s.seconds_per_step = Some(v))) }
            </div>
        </div>
    }
}

#[derive(Properties, PartialEq)]
pub struct PresetComparisonProps {
    pub shown: RobotPreset,
}

/// Why predictions differ between presets: each preset's speed, turning, "reached" test,
/// footprint, tick, walls and how fast its twist follows a command, side by side, the one
/// in use highlighted.
#[function_component]
pub fn PresetComparison(props: &PresetComparisonProps) -> Html {
    html! {
        <details class="preset-comparison">
            <summary>{ "Why the presets predict differently" }</summary>
            <table>
                <thead><tr>
                    <th>{ "preset" }</th><th>{ "top speed" }</th><th>{ "turn cap" }</th>
                    <th>{ "reached" }</th><th>{ "radius" }</th><th>{ "tick" }</th>
                    <th>{ "cell" }</th><th>{ "walls" }</th><th>{ "grip" }</th>
                </tr></thead>
                <tbody>
                { for RobotPreset::ALL.into_iter().map(|p| {
                    let q = p.parameters();
                    let c = q.controller;
                    let reached = match (c.reached_shape, c.reached_on_previous_pose) {
                        (ReachedShape::Square, lag) => format!("{:.2} m square{}", 2.0 * c.tolerance_m, if lag { ", previous pose" } else { "" }),
                        (ReachedShape::Disk, _) => format!("within {:.2} m", c.tolerance_m),
                    };
                    html! {
                        <tr class={classes!((p == props.shown).then_some("shown"))} data-preset={p.name()}>
                            <td>{ p.name() }</td>
                            <td>{ format!("{:.2} m/s", c.max_linear.min(q.robot.max_linear)) }</td>
                            <td>{ format!("{:.2} rad/s", c.max_angular.min(q.robot.max_angular)) }</td>
                            <td>{ reached }</td>
                            <td>{ format!("{:.3} m", q.robot.radius_m) }</td>
                            <td>{ format!("{:.0} Hz", 1.0 / q.dt) }</td>
                            <td>{ format!("{:.3} m", q.cell_size_m) }</td>
                            <td>{ if q.solid_walls { "solid" } else { "drawn only" } }</td>
                            <td>{ match q.robot.grip {
                                Some(g) => format!("{:.0} m/s², {:.0} rad/s²", g.linear_accel, g.angular_accel),
                                None => "at once".to_string(),
                            } }</td>
                        </tr>
                    }
                }) }
                </tbody>
            </table>
            <p class="note">
                { "The course's PyBullet robots drive 3.5× faster than the real ones and count a \
                   waypoint reached 0.4 m early, so they cut corners; the lab's ROS follower \
                   slows into every waypoint and, on the real arena's 9 cm cells, its robots are \
                   wider than a cell, so plans that are clear in PyBullet touch there. \
                   PyBullet's kobukis slip: their twist takes up to 0.3 s to follow a sharp \
                   turn, which is what a path of many small waypoints costs. \
                   Contacts are simulated: a robot that hits a cube slides along it or jams." }
            </p>
        </details>
    }
}
