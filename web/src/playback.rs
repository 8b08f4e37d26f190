//! Playing a plan back: the time shown, whether it runs, how fast. Pure state like the editor;
//! the timeline component and the animation-frame loop dispatch to it.
//!
//! Time is in plan steps (a plan's `t`); between waypoints a robot moves in a straight line at
//! constant speed, and after its last waypoint it stays there, as the plan means.

use planlab::plan::{AgentPlan, Plan};
use planlab::scenario::Scenario;
use std::rc::Rc;
use yew::Reducible;

/// Speeds offered, in plan steps per second.
pub const SPEEDS: [f64; 7] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0];
const DEFAULT_SPEED: usize = 2;

#[derive(Clone, Debug, PartialEq)]
pub struct Playback {
    pub plan: Option<Rc<Plan>>,
    /// The scenario the plan is for; the plan is shown only while it is on screen.
    pub scenario: Option<Rc<Scenario>>,
    /// Where the plan came from ("cbs_output.yaml"), shown with the timeline.
    pub source: String,
    pub time: f64,
    pub playing: bool,
    speed: usize,
    /// The animation frame time of the last tick, to turn frames into elapsed time.
    last_frame_ms: Option<f64>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum PlaybackAction {
    Show {
        plan: Rc<Plan>,
        source: String,
        scenario: Rc<Scenario>,
    },
    TogglePlay,
    Pause,
    /// One animation frame at this `requestAnimationFrame` time.
    Frame(f64),
    /// Jump by whole steps (±1), to the next whole step in that direction.
    Step(i32),
    Seek(f64),
    Faster,
    Slower,
    Reset,
}

impl Default for Playback {
    fn default() -> Self {
        Playback {
            plan: None,
            scenario: None,
            source: String::new(),
            time: 0.0,
            playing: false,
            speed: DEFAULT_SPEED,
            last_frame_ms: None,
        }
    }
}

impl Playback {
    pub fn speed(&self) -> f64 {
        SPEEDS[self.speed]
    }

    /// The last time step of the plan (0 without one).
    pub fn end(&self) -> f64 {
        self.plan.as_ref().map_or(0.0, |p| f64::from(p.makespan()))
    }

    pub fn apply(&self, action: PlaybackAction) -> Playback {
        let mut next = self.clone();
        match action {
            PlaybackAction::Show {
                plan,
                source,
                scenario,
            } => {
                next = Playback {
                    plan: Some(plan),
                    scenario: Some(scenario),
                    source,
                    speed: self.speed,
                    ..Playback::default()
                };
            }
            PlaybackAction::TogglePlay if self.plan.is_some() => {
                next.playing = !self.playing;
                next.last_frame_ms = None;
                // Play at the end starts again from the beginning.
                if next.playing && self.time >= self.end() {
                    next.time = 0.0;
                }
            }
            PlaybackAction::TogglePlay => {}
            PlaybackAction::Pause => {
                next.playing = false;
                next.last_frame_ms = None;
            }
            PlaybackAction::Frame(now_ms) if self.playing => {
                if let Some(last) = self.last_frame_ms {
                    // A long gap (tab in the background) is not a jump to the end.
                    let dt = ((now_ms - last) / 1000.0).clamp(0.0, 0.25);
                    next.time = (self.time + dt * self.speed()).min(self.end());
                    if next.time >= self.end() {
                        next.playing = false;
                    }
                }
                next.last_frame_ms = Some(now_ms);
            }
            PlaybackAction::Frame(_) => {}
            PlaybackAction::Step(direction) => {
                next.playing = false;
                let target = if direction > 0 {
                    (self.time + 1e-9).floor() + 1.0
                } else {
                    (self.time - 1e-9).ceil() - 1.0
                };
                next.time = target.clamp(0.0, self.end());
            }
            PlaybackAction::Seek(t) => next.time = t.clamp(0.0, self.end()),
            PlaybackAction::Faster => next.speed = (self.speed + 1).min(SPEEDS.len() - 1),
            PlaybackAction::Slower => next.speed = self.speed.saturating_sub(1),
            PlaybackAction::Reset => {
                next.time = 0.0;
                next.playing = false;
            }
        }
        next
    }
}

impl Reducible for Playback {
    type Action = PlaybackAction;

    fn reduce(self: Rc<Self>, action: PlaybackAction) -> Rc<Self> {
        let next = self.apply(action);
        if next == *self {
            self
        } else {
            Rc::new(next)
        }
    }
}

/// Where a robot is at time `t`: on the straight line between the waypoints around `t`,
/// before its first waypoint at the first, after its last at the last. `None` for a robot
/// without waypoints.
pub fn position(agent: &AgentPlan, t: f64) -> Option<(f64, f64)> {
    let w = &agent.waypoints;
    let first = w.first()?;
    if t <= f64::from(first.t) {
        return Some((first.x, first.y));
    }
    for pair in w.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let (ta, tb) = (f64::from(a.t), f64::from(b.t));
        if t <= tb {
            let f = if tb > ta { (t - ta) / (tb - ta) } else { 1.0 };
            return Some((a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f));
        }
    }
    w.last().map(|l| (l.x, l.y))
}

/// The path driven up to time `t` (waypoints passed, then the current position).
pub fn trail(agent: &AgentPlan, t: f64) -> Vec<(f64, f64)> {
    let mut points: Vec<(f64, f64)> = agent
        .waypoints
        .iter()
        .take_while(|w| f64::from(w.t) <= t)
        .map(|w| (w.x, w.y))
        .collect();
    if let Some(here) = position(agent, t) {
        points.push(here);
    }
    points
}

/// The plan's figures for the stats panel: Σ over robots of the time of its last move (sum of
/// costs), the lab's `cost` (waypoints counted with the start) and the makespan.
pub fn figures(plan: &Plan) -> (u64, u64, u32) {
    let sum_of_costs = plan
        .agents
        .iter()
        .map(|a| arrival(a).map_or(0, u64::from))
        .sum();
    (sum_of_costs, plan.lab_cost(), plan.makespan())
}

/// The time a robot reaches the cell where it then stays (trailing waits do not count).
fn arrival(agent: &AgentPlan) -> Option<u32> {
    let last = agent.waypoints.last()?;
    let settled = agent
        .waypoints
        .iter()
        .rev()
        .take_while(|w| w.x == last.x && w.y == last.y)
        .last()?;
    Some(settled.t)
}
