//! A rollout: every robot drives its part of a plan with the waypoint follower, one control
//! tick for all robots per [`Stepper::step`], while collisions are watched and the challenge
//! score is kept. Three execution modes decide when a robot may head for its next waypoint:
//!
//! - [`Mode::Async`]: as soon as it reached the current one (the lab's script ignores `t`);
//! - [`Mode::Timed`]: not before the schedule's time of the current one (`t` × seconds per
//!   step), so the plan's waits are kept;
//! - [`Mode::Dependency`]: only when every robot the plan put in the next waypoint's cell
//!   earlier has left that cell (an action-dependency graph built from the plan), which keeps
//!   the plan's order of passage whatever the robots' speeds.
//!
//! Holds (from [`crate::robot::fix`] or the user) add a pause at a named waypoint; a pause
//! at waypoint 0 is a start delay.
//!
//! Each tick the followers decide every robot's command from where it is; the bodies are
//! then moved, pushed apart and checked for contacts by the fleet tick the NMPC run shares
//! ([`crate::robot::fleet`]).

use crate::grid::Cell;
use crate::plan::{Coords, Plan, Waypoint};
use crate::robot::budget::{self, RunSize};
use crate::robot::collision::{Collision, Point, World};
use crate::robot::controller::{ControllerConfig, Follower, FollowerLaw};
use crate::robot::fleet::{Bodies, Fleet, FleetConfig};
use crate::robot::model::{Pose, RobotModel, Twist};
use crate::robot::score::Score;
use crate::robot::{out_of_range, AtLeast};
use crate::scenario::{AgentName, Problem};
use crate::stepper::{Step, Stepper};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt;

/// When a robot may set off for its next waypoint (see the module page); serialised with a `mode`
/// tag in snake case.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum Mode {
    /// As soon as it reached the current waypoint, whatever the schedule says (the lab's script).
    Async,
    /// Not before the schedule's time of the current waypoint, its time step × `seconds_per_step`
    /// (s, positive), so the plan's waits are kept.
    Timed {
        /// Seconds of simulated time per plan time step (positive).
        seconds_per_step: f64,
    },
    /// Only when every robot the plan put in the next waypoint's cell earlier has left it, so the
    /// plan's order of passage holds at any speed.
    Dependency,
}

impl Mode {
    /// The mode's name as the CLI, the reports and the page spell it: `async`, `timed` or
    /// `dependency`.
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Async => "async",
            Mode::Timed { .. } => "timed",
            Mode::Dependency => "dependency",
        }
    }
}

/// A pause of `seconds` after `robot` reaches waypoint `waypoint` (index into its
/// waypoints; 0 = before it starts).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hold {
    /// The held robot, by its name in the plan.
    pub robot: AgentName,
    /// Index into the robot's waypoints of where it pauses; 0 holds it before it starts.
    pub waypoint: usize,
    /// How long it pauses there, in seconds of simulated time.
    pub seconds: f64,
}

impl fmt::Display for Hold {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.waypoint == 0 {
            write!(
                f,
                "robot {}: wait {:.1} s before starting",
                self.robot, self.seconds
            )
        } else {
            write!(
                f,
                "robot {}: wait {:.1} s at waypoint {}",
                self.robot, self.seconds, self.waypoint
            )
        }
    }
}

/// Everything a rollout needs besides the world and the plan. The default is the Burger's
/// datasheet model with the simulation follower at the lab's caps, async, on a 50 ms tick.
#[derive(Clone, Debug, PartialEq)]
pub struct RolloutConfig {
    /// When each robot may head for its next waypoint.
    pub mode: Mode,
    /// The robot's body and wheel limits, the same for every robot.
    pub robot: RobotModel,
    /// The waypoint follower's gains and tolerances.
    pub controller: ControllerConfig,
    /// Control tick (s); the robot is integrated exactly over it.
    pub dt: f64,
    /// Simulated time after which the rollout stops (robots not at their goal then count as
    /// unfinished). `None`: a generous bound from the plan's length.
    pub time_limit_s: Option<f64>,
    /// Heading at the start (rad); `None` faces each robot toward its first move.
    pub initial_heading: Option<f64>,
    /// Extra pauses at named waypoints (from the fix search or the user); empty for none.
    pub holds: Vec<Hold>,
    /// Keep per-tick samples for plots (costs memory; searches turn it off).
    pub record_trace: bool,
    /// Coulomb friction between a robot and a wall in the contact step.
    pub wall_friction: f64,
    /// Whether the wheels are force-limited velocity motors (PyBullet's), so a robot pressed
    /// against a wall may be unable to turn ([`crate::robot::contact::pinned`]). False: the turn
    /// command is always carried out.
    pub force_limited_wheels: bool,
    /// Whether blocked cells and the border are bodies the robots hit. False for an arena
    /// whose obstacles are marks on the floor: then only robots touch robots.
    pub solid_walls: bool,
    /// Contacts are reported this much (m) before the disks meet; the bodies still meet at
    /// their true radius. The fix searches with a margin so its holds leave a gap.
    pub detection_margin_m: f64,
}

impl Default for RolloutConfig {
    fn default() -> Self {
        RolloutConfig {
            mode: Mode::Async,
            robot: RobotModel::default(),
            controller: ControllerConfig::default(),
            dt: 0.05,
            time_limit_s: None,
            initial_heading: None,
            holds: Vec::new(),
            record_trace: false,
            wall_friction: 0.5,
            force_limited_wheels: false,
            solid_walls: true,
            detection_margin_m: 0.0,
        }
    }
}

impl RolloutConfig {
    /// What is wrong with these settings for a rollout on `world`: every problem, each at the
    /// field it is about (`dt`, `controller.max_linear`, `robot.radius_m`,
    /// `mode.seconds_per_step`, …), in field order. Empty when they are usable.
    pub fn problems(&self, world: &World) -> Vec<Problem> {
        let mut out = Vec::new();
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 1.0) {
            out.push(Problem::new(
                "dt",
                format!("control tick must be in (0, 1] s, got {}", self.dt),
            ));
        }
        out.extend(
            self.controller
                .problems()
                .into_iter()
                .map(|p| Problem::new(format!("controller.{}", p.at), p.message)),
        );
        if self.solid_walls && world.arena().is_some() {
            out.push(Problem::new(
                "solid_walls",
                "the real arena's obstacles are marks on the floor, not walls: roll a plan \
                 mapped through corner markers out with a preset whose walls are drawn only \
                 (turtlebot3-lab)",
            ));
        }
        out.extend(out_of_range(
            [
                ("wall_friction", "wall friction", self.wall_friction),
                (
                    "detection_margin_m",
                    "detection margin",
                    self.detection_margin_m,
                ),
            ],
            AtLeast::Zero,
        ));
        let r = self.robot;
        let grip = r.grip.into_iter().flat_map(|g| {
            [
                (
                    "robot.grip.linear_accel",
                    "grip's top acceleration",
                    g.linear_accel,
                ),
                (
                    "robot.grip.angular_accel",
                    "grip's top turn acceleration",
                    g.angular_accel,
                ),
            ]
        });
        let pace = match self.mode {
            Mode::Timed { seconds_per_step } => Some((
                "mode.seconds_per_step",
                "seconds per step",
                seconds_per_step,
            )),
            Mode::Async | Mode::Dependency => None,
        };
        let limit = self.time_limit_s.map(|t| ("time_limit_s", "time limit", t));
        let figures = [
            ("robot.radius_m", "robot radius", r.radius_m),
            ("robot.max_linear", "robot top speed", r.max_linear),
            ("robot.max_angular", "robot top turn rate", r.max_angular),
            (
                "robot.wheel_separation_m",
                "wheel separation",
                r.wheel_separation_m,
            ),
        ];
        let figures = figures.into_iter().chain(grip).chain(pace).chain(limit);
        out.extend(out_of_range(figures, AtLeast::AboveZero));
        out
    }

    /// What is wrong with `plan` for a rollout with these settings' holds: every problem, at
    /// the robot (`schedule.2`), the waypoint (`schedule.2[7]`) or the hold (`holds[0].waypoint`)
    /// it is about, in the plan's order and then the holds'. Empty when the plan can be driven.
    pub fn plan_problems(&self, plan: &Plan) -> Vec<Problem> {
        let mut out = Vec::new();
        if plan.agents.is_empty() {
            out.push(Problem::new("schedule", "the plan has no robots"));
        }
        for (i, agent) in plan.agents.iter().enumerate() {
            let at = format!("schedule.{}", agent.name);
            if agent.waypoints.is_empty() {
                out.push(Problem::new(
                    &at,
                    format!("robot {} has no waypoints in the plan", agent.name),
                ));
            }
            if plan.agents[..i].iter().any(|a| a.name == agent.name) {
                out.push(Problem::new(
                    &at,
                    format!("robot {} appears twice in the plan", agent.name),
                ));
            }
            // The first bad waypoint of each robot: a broken file says it once per robot.
            if let Some((k, w)) = agent
                .waypoints
                .iter()
                .enumerate()
                .find(|(_, w)| !(w.x.is_finite() && w.y.is_finite()))
            {
                out.push(Problem::new(
                    format!("{at}[{k}]"),
                    format!(
                        "robot {}: waypoint at t = {} is not a finite point",
                        agent.name, w.t
                    ),
                ));
            }
        }
        for (h, hold) in self.holds.iter().enumerate() {
            let at = |field: &str| format!("holds[{h}].{field}");
            match plan.agents.iter().find(|a| a.name == hold.robot) {
                None => out.push(Problem::new(
                    at("robot"),
                    format!("hold for robot {}: no such robot in the plan", hold.robot),
                )),
                Some(agent) if hold.waypoint >= agent.waypoints.len() => out.push(Problem::new(
                    at("waypoint"),
                    format!(
                        "hold for robot {}: waypoint {} does not exist (it has {})",
                        hold.robot,
                        hold.waypoint,
                        agent.waypoints.len()
                    ),
                )),
                Some(_) => {}
            }
            if !(hold.seconds.is_finite() && hold.seconds >= 0.0) {
                out.push(Problem::new(
                    at("seconds"),
                    format!(
                        "hold for robot {}: {} s is not a duration",
                        hold.robot, hold.seconds
                    ),
                ));
            }
        }
        out
    }

    /// The default seconds per plan step for timed mode: the time one cell takes under the
    /// follower's law, plus a quarter for turning. A law that slows into the waypoint
    /// (v = k·d, capped) drives at the cap until d = cap / k, then closes in exponentially
    /// down to the tolerance; a constant-speed law drives the whole cell at the cap.
    pub fn default_seconds_per_step(&self, cell_size_m: f64) -> f64 {
        let c = &self.controller;
        let cap = c.max_linear.min(self.robot.max_linear);
        let k = match c.law {
            FollowerLaw::Sim { .. } => None,
            FollowerLaw::Real { k_linear, .. } => Some(k_linear),
            FollowerLaw::Pid { linear, .. } => Some(linear.kp),
        };
        let drive = match k.filter(|k| *k > 0.0) {
            Some(k) => {
                let slowing_from = (cap / k).min(cell_size_m);
                let capped = (cell_size_m - slowing_from) / cap;
                let closing = (slowing_from / c.tolerance_m.min(slowing_from)).ln() / k;
                capped + closing
            }
            None => cell_size_m / cap,
        };
        1.25 * drive
    }
}

/// One robot at one tick, for plots.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sample {
    /// When the tick began.
    pub time_s: f64,
    /// Where the tick left the robot.
    pub pose: Pose,
    /// What the wheels did during the tick.
    pub twist: Twist,
    /// What the controller saw at the start of the tick (rad, m).
    pub heading_error: f64,
    /// Distance (m) from the robot to that waypoint at the start of the tick.
    pub distance_m: f64,
    /// The waypoint it was heading for (or holding at).
    pub target: usize,
}

/// A robot as the views see it now.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotStatus {
    /// The robot's name in the plan.
    pub name: AgentName,
    /// Where it is now (m, rad), in the world's frame.
    pub pose: Pose,
    /// The twist the wheels applied over the last tick.
    pub twist: Twist,
    /// Index of the waypoint it is heading for (or holding at).
    pub target: usize,
    /// Held by the mode or a hold, not by the controller.
    pub waiting: bool,
    /// Simulated time (s) at which it came to rest on its goal; `None` while it is still on its
    /// way.
    pub finish_time_s: Option<f64>,
}

/// How one robot's run ended, as the rollout report (and its JSON) gives it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotOutcome {
    /// The robot's name in the plan.
    pub name: AgentName,
    /// Whether it reached its goal before the rollout ended (the same as
    /// `finish_time_s.is_some()`).
    pub finished: bool,
    /// Simulated time (s) at which it came to rest on its goal; `None` if it never did.
    pub finish_time_s: Option<f64>,
}

impl RobotOutcome {
    /// `finished` is kept beside the time because the JSON reports both keys.
    pub fn new(name: AgentName, finish_time_s: Option<f64>) -> Self {
        RobotOutcome {
            name,
            finished: finish_time_s.is_some(),
            finish_time_s,
        }
    }
}

/// The result of a whole rollout: who finished when, every collision and the challenge score.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RolloutReport {
    /// The execution mode's name (`async`, `timed` or `dependency`).
    pub mode: &'static str,
    /// One outcome per robot, in the plan's order.
    pub robots: Vec<RobotOutcome>,
    /// Every contact in the run, robot–robot and robot–wall, in the order they began.
    pub collisions: Vec<Collision>,
    /// The challenge's score: finish time plus collision penalties.
    pub score: Score,
    /// Simulated time when the rollout ended.
    pub end_time_s: f64,
    /// True if it ended with a robot short of its goal.
    pub timed_out: bool,
    /// Dependency mode only: if every unfinished robot ended up waiting for another
    /// (a cycle the plan's order cannot break), who waited for whom.
    pub deadlock: Vec<(AgentName, AgentName)>,
}

pub use crate::robot::fleet::Tick;

/// Why a rollout cannot be set up: every problem found, each at the setting, robot, waypoint or
/// hold it is about (as [`Scenario::validate`](crate::scenario::Scenario::validate) names its
/// problems). Never empty. Displayed on one line, the problems joined by "; ".
#[derive(Clone, Debug, PartialEq)]
pub struct RolloutError(pub Vec<Problem>);

impl RolloutError {
    /// An error of one problem with no place (a whole-run limit, or plans that do not join).
    fn general(message: impl Into<String>) -> Self {
        RolloutError(vec![Problem::new("", message)])
    }
}

impl fmt::Display for RolloutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, p) in self.0.iter().enumerate() {
            if k > 0 {
                f.write_str("; ")?;
            }
            write!(f, "{p}")?;
        }
        Ok(())
    }
}

impl std::error::Error for RolloutError {}

/// Robot `robot` must have reached its waypoint `reached` (so it has left a cell).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Dependency {
    robot: usize,
    reached: usize,
}

#[derive(Clone, Debug)]
struct RobotRun {
    name: AgentName,
    /// Waypoints in metres.
    path: Vec<Point>,
    /// Per waypoint: the earliest time it may be left (timed mode), else 0.
    not_before_s: Vec<f64>,
    /// Per waypoint: robots that must have left its cell first (dependency mode).
    wait_for: Vec<Vec<Dependency>>,
    /// Per waypoint: extra pause after arriving (holds).
    pause_s: Vec<f64>,
    /// The pose the follower sensed on the previous tick (for a "reached" test that lags).
    last_seen: Option<Pose>,
    follower: Follower,
    target: usize,
    /// Highest waypoint index reached so far.
    reached: usize,
    arrived_at_target_s: Option<f64>,
    at_goal: bool,
    waiting: bool,
    /// The robot it waits for this tick (dependency mode), to see deadlocks.
    blocked_by: Option<usize>,
    finish_time_s: Option<f64>,
    /// The last command the follower sent, and when.
    last_command: (Twist, f64),
}

/// A plan being driven by the robots, one control tick per step; build it with [`Rollout::new`] and
/// step it or [`Stepper::run_to_end`] it for a [`RolloutReport`].
pub struct Rollout {
    config: RolloutConfig,
    robots: Vec<RobotRun>,
    /// The bodies, the contacts and the clock, moved by the shared fleet tick.
    fleet: Fleet,
    /// Scratch: each robot's wheel command this tick.
    asks: Vec<Twist>,
    time_limit_s: f64,
    trace: Vec<Vec<Sample>>,
    outcome: Option<RolloutReport>,
}

impl Rollout {
    /// A rollout of `plan` in `world` at time 0, every robot on its start cell; fails with every
    /// problem of `config` ([`RolloutConfig::problems`]) and of the plan and its holds
    /// ([`RolloutConfig::plan_problems`]), or if the run would be too big.
    ///
    /// ```
    /// use planlab::io::read_plan;
    /// use planlab::grid::Grid;
    /// use planlab::robot::collision::World;
    /// use planlab::robot::rollout::{Rollout, RolloutConfig};
    /// use planlab::stepper::Stepper;
    ///
    /// // Two robots on parallel rows of an open 4 × 3 room, each three cells to the right.
    /// let plan = read_plan(
    ///     "schedule:
    ///   1: [{t: 0, x: 0, y: 0}, {t: 1, x: 1, y: 0}, {t: 2, x: 2, y: 0}, {t: 3, x: 3, y: 0}]
    ///   2: [{t: 0, x: 0, y: 2}, {t: 1, x: 1, y: 2}, {t: 2, x: 2, y: 2}, {t: 3, x: 3, y: 2}]",
    /// )
    /// .unwrap();
    /// // The default robot and follower on cells of 1 m.
    /// let world = World::new(Grid::new(4, 3).unwrap(), 1.0).unwrap();
    /// let mut rollout = Rollout::new(world, &plan, RolloutConfig::default()).unwrap();
    /// let report = rollout.run_to_end();
    /// assert!(report.robots.iter().all(|r| r.finished), "{report:?}");
    /// assert!(report.collisions.is_empty());
    /// assert!(report.score.total_s.unwrap() > 0.0);
    /// ```
    pub fn new(world: World, plan: &Plan, config: RolloutConfig) -> Result<Rollout, RolloutError> {
        // Every problem at once (a form with three bad fields says all three).
        let mut problems = config.problems(&world);
        problems.extend(config.plan_problems(plan));
        if !problems.is_empty() {
            return Err(RolloutError(problems));
        }
        let mut pause_s: Vec<Vec<f64>> = plan
            .agents
            .iter()
            .map(|a| vec![0.0; a.waypoints.len()])
            .collect();
        for hold in &config.holds {
            // Checked above: the robot and the waypoint exist.
            if let Some(i) = plan.agents.iter().position(|a| a.name == hold.robot) {
                pause_s[i][hold.waypoint] += hold.seconds;
            }
        }

        // Sized before anything is allocated: the latency line holds a command per tick of
        // delay for every robot.
        let robot_count = plan.agents.len();
        let latency_ticks = (config.controller.disturbance.latency_s / config.dt).round();
        let latency_bytes =
            robot_count as f64 * latency_ticks * std::mem::size_of::<Twist>() as f64;
        budget::memory(
            "the latency lines",
            world.grid(),
            latency_bytes,
            latency_ticks,
        )
        .map_err(RolloutError::general)?;
        let cells: Vec<Vec<Cell>> = plan
            .agents
            .iter()
            .map(|a| a.waypoints.iter().map(cell_of).collect())
            .collect();
        let wait_for = match config.mode {
            Mode::Dependency => dependencies(plan, &cells),
            _ => plan
                .agents
                .iter()
                .map(|a| vec![Vec::new(); a.waypoints.len()])
                .collect(),
        };
        let names: Vec<AgentName> = plan.agents.iter().map(|a| a.name.clone()).collect();
        let mut poses = Vec::with_capacity(robot_count);
        let robots = plan
            .agents
            .iter()
            .zip(wait_for)
            .zip(pause_s)
            .enumerate()
            .map(|(i, ((agent, wait_for), pause_s))| {
                let path: Vec<Point> = agent
                    .waypoints
                    .iter()
                    .map(|w| world.to_metres((w.x, w.y)))
                    .collect();
                let not_before_s = agent
                    .waypoints
                    .iter()
                    .map(|w| match config.mode {
                        Mode::Timed { seconds_per_step } => w.t as f64 * seconds_per_step,
                        _ => 0.0,
                    })
                    .collect();
                let heading = config.initial_heading.unwrap_or_else(|| {
                    path.iter()
                        .find(|p| **p != path[0])
                        .map_or(0.0, |p| (p.1 - path[0].1).atan2(p.0 - path[0].0))
                });
                poses.push(Pose {
                    x: path[0].0,
                    y: path[0].1,
                    heading,
                });
                RobotRun {
                    name: agent.name.clone(),
                    path,
                    last_seen: None,
                    not_before_s,
                    wait_for,
                    pause_s,
                    follower: Follower::new(config.controller, i, config.dt),
                    target: 0,
                    reached: 0,
                    arrived_at_target_s: None,
                    at_goal: false,
                    waiting: false,
                    blocked_by: None,
                    finish_time_s: None,
                    last_command: (Twist::default(), 0.0),
                }
            })
            .collect::<Vec<_>>();
        let time_limit_s = config
            .time_limit_s
            .unwrap_or_else(|| generous_time_limit(&robots, &config, plan.makespan()));
        let size = RunSize {
            time_limit_s,
            dt: config.dt,
            work_per_tick: budget::robots_and_pairs(robot_count),
            // The collision monitor's pair table, the latency lines and, when kept, a sample
            // per robot per tick.
            bytes: (robot_count * robot_count) as f64
                + latency_bytes
                + if config.record_trace {
                    robot_count as f64
                        * (time_limit_s / config.dt)
                        * std::mem::size_of::<Sample>() as f64
                } else {
                    0.0
                },
        };
        budget::check_run(
            &format!("the {} rollout", config.mode.name()),
            world.grid(),
            &size,
        )
        .map_err(RolloutError::general)?;
        let fleet = Fleet::new(
            world,
            names,
            poses,
            FleetConfig {
                model: config.robot,
                dt: config.dt,
                bodies: Bodies::Solid {
                    wall_friction: config.wall_friction,
                    force_limited_wheels: config.force_limited_wheels,
                },
                walls: config.solid_walls,
                detection_margin_m: config.detection_margin_m,
                time_limit_s,
            },
        );
        Ok(Rollout {
            trace: vec![Vec::new(); robots.len()],
            asks: Vec::with_capacity(robots.len()),
            fleet,
            config,
            robots,
            time_limit_s,
            outcome: None,
        })
    }

    /// The arena the robots drive in.
    pub fn world(&self) -> &World {
        self.fleet.world()
    }

    /// The settings the rollout was built with.
    pub fn config(&self) -> &RolloutConfig {
        &self.config
    }

    /// Simulated time (s) since the rollout started.
    pub fn time_s(&self) -> f64 {
        self.fleet.time_s()
    }

    /// Simulated time (s) at which the rollout stops even if robots are still on their way (the
    /// config's limit or one derived from the plan).
    pub fn time_limit_s(&self) -> f64 {
        self.time_limit_s
    }

    /// Every contact so far, in the order they began.
    pub fn collisions(&self) -> &[Collision] {
        self.fleet.collisions()
    }

    /// Per robot, every tick so far (empty unless `record_trace`).
    pub fn trace(&self) -> &[Vec<Sample>] {
        &self.trace
    }

    /// Every robot's state now, in the plan's order.
    pub fn robots(&self) -> Vec<RobotStatus> {
        self.robots
            .iter()
            .zip(self.fleet.poses())
            .zip(self.fleet.twists())
            .map(|((r, &pose), &twist)| RobotStatus {
                name: r.name.clone(),
                pose,
                twist,
                target: r.target,
                waiting: r.waiting,
                finish_time_s: r.finish_time_s,
            })
            .collect()
    }

    fn report(&self) -> RolloutReport {
        let finish: Vec<Option<f64>> = self.robots.iter().map(|r| r.finish_time_s).collect();
        RolloutReport {
            mode: self.config.mode.name(),
            robots: self
                .robots
                .iter()
                .map(|r| RobotOutcome::new(r.name.clone(), r.finish_time_s))
                .collect(),
            score: Score::new(&finish, self.fleet.collisions()),
            collisions: self.fleet.collisions().to_vec(),
            end_time_s: self.fleet.time_s(),
            timed_out: finish.iter().any(Option::is_none),
            deadlock: if self.deadlocked() {
                self.robots
                    .iter()
                    .filter_map(|r| {
                        r.blocked_by
                            .map(|b| (r.name.clone(), self.robots[b].name.clone()))
                    })
                    .collect()
            } else {
                Vec::new()
            },
        }
    }

    /// Every robot still on its way waits for another: nobody will ever move again.
    fn deadlocked(&self) -> bool {
        self.robots.iter().any(|r| r.finish_time_s.is_none())
            && self
                .robots
                .iter()
                .all(|r| r.finish_time_s.is_some() || r.blocked_by.is_some())
    }

    /// Moves the robot's target on past every waypoint it may leave now; returns whether
    /// it must stay where it is (held, waiting for its time or for another robot, or done).
    fn advance_targets(&mut self, i: usize, seen: Pose) -> bool {
        let now = self.fleet.time_s();
        loop {
            let robot = &self.robots[i];
            let k = robot.target;
            if !robot.follower.reached(seen, robot.path[k]) {
                return false;
            }
            let arrived = *self.robots[i].arrived_at_target_s.get_or_insert(now);
            let robot = &mut self.robots[i];
            robot.reached = robot.reached.max(k);
            if k + 1 == robot.path.len() {
                robot.at_goal = true;
                return true;
            }
            let robot = &self.robots[i];
            let released = now >= arrived + robot.pause_s[k] && now >= robot.not_before_s[k];
            if !released {
                return true;
            }
            if let Some(d) = robot.wait_for[k + 1]
                .iter()
                .find(|d| self.robots[d.robot].reached < d.reached)
            {
                let blocker = d.robot;
                self.robots[i].blocked_by = Some(blocker);
                return true;
            }
            let robot = &mut self.robots[i];
            robot.target = k + 1;
            robot.arrived_at_target_s = None;
            robot.follower.new_waypoint();
        }
    }
}

impl Stepper for Rollout {
    type Event = Tick;
    type Outcome = RolloutReport;

    fn step(&mut self) -> Step<Tick, RolloutReport> {
        if let Some(done) = &self.outcome {
            return Step::Finished(done.clone());
        }
        let dt = self.config.dt;
        let now = self.fleet.time_s();
        // Each robot's follower decides from where the robot is at the start of the tick;
        // then the fleet moves them all at once.
        let mut asks = std::mem::take(&mut self.asks);
        asks.clear();
        let mut decisions = Vec::new();
        for i in 0..self.robots.len() {
            let truth = self.fleet.poses()[i];
            let seen = self.robots[i].follower.sense(truth);
            self.robots[i].blocked_by = None;
            let check = if self.config.controller.reached_on_previous_pose {
                self.robots[i].last_seen.unwrap_or(seen)
            } else {
                seen
            };
            self.robots[i].last_seen = Some(seen);
            let stay = self.advance_targets(i, check);
            let robot = &mut self.robots[i];
            let target = robot.path[robot.target];
            let decision = robot.follower.decide(seen, target, dt);
            let decided = if !stay {
                robot.last_command = (decision.command, now);
                decision.command
            } else if now < robot.last_command.1 + self.config.controller.command_timeout_s {
                // Nothing is sent while it waits: the wheels keep the last command until the
                // firmware's timeout.
                robot.last_command.0
            } else {
                Twist::default()
            };
            robot.waiting = stay && !robot.at_goal;
            if robot.at_goal
                && robot.finish_time_s.is_none()
                && !robot.follower.has_commands_in_flight()
            {
                robot.finish_time_s = Some(now);
            }
            asks.push(robot.follower.actuate(decided));
            if self.config.record_trace {
                decisions.push(decision);
            }
        }
        let tick = self.fleet.tick(&asks);
        self.asks = asks;
        if self.config.record_trace {
            let moved = self.fleet.poses().iter().zip(self.fleet.twists());
            for (i, ((&pose, &twist), decision)) in moved.zip(decisions).enumerate() {
                self.trace[i].push(Sample {
                    time_s: now,
                    pose,
                    twist,
                    heading_error: decision.heading_error,
                    distance_m: decision.distance_m,
                    target: self.robots[i].target,
                });
            }
        }
        let all_done = self.robots.iter().all(|r| r.finish_time_s.is_some());
        if all_done || self.deadlocked() || self.fleet.out_of_time() {
            self.outcome = Some(self.report());
        }
        Step::Working(tick)
    }
}

/// The cell a waypoint lies in (continuous plans: the nearest cell centre).
fn cell_of(w: &Waypoint) -> Cell {
    Cell::new(w.x.round() as i32, w.y.round() as i32)
}

/// The action-dependency graph: for each robot's waypoint that enters a new cell, the
/// robots that the plan put in that cell earlier, and the waypoint each must have reached
/// (the first one after it left the cell) before this robot may head in.
fn dependencies(plan: &Plan, cells: &[Vec<Cell>]) -> Vec<Vec<Vec<Dependency>>> {
    /// A robot's stay in one cell: from the time it arrives to the waypoint after it left.
    struct Visit {
        robot: usize,
        arrive_t: u32,
        left_at: Option<usize>,
    }
    let mut visits: HashMap<Cell, Vec<Visit>> = HashMap::new();
    for (j, agent) in plan.agents.iter().enumerate() {
        let mut m = 0;
        while m < agent.waypoints.len() {
            let mut end = m;
            while end + 1 < agent.waypoints.len() && cells[j][end + 1] == cells[j][m] {
                end += 1;
            }
            let left_at = (end + 1 < agent.waypoints.len()).then_some(end + 1);
            visits.entry(cells[j][m]).or_default().push(Visit {
                robot: j,
                arrive_t: agent.waypoints[m].t,
                left_at,
            });
            m = end + 1;
        }
    }
    plan.agents
        .iter()
        .enumerate()
        .map(|(i, agent)| {
            (0..agent.waypoints.len())
                .map(|k| {
                    if k == 0 || cells[i][k] == cells[i][k - 1] {
                        return Vec::new();
                    }
                    let t = agent.waypoints[k].t;
                    visits
                        .get(&cells[i][k])
                        .into_iter()
                        .flatten()
                        .filter(|v| v.robot != i && v.arrive_t < t)
                        // A robot that stays for good (its goal) is never waited for: a
                        // valid plan never enters a cell after its owner settled there.
                        .filter_map(|v| {
                            v.left_at.map(|reached| Dependency {
                                robot: v.robot,
                                reached,
                            })
                        })
                        .collect()
                })
                .collect()
        })
        .collect()
}

/// Long enough for any reasonable run: three times the slowest robot's drive at the speed
/// cap with a quarter turn per waypoint, plus the schedule in timed mode, holds, a minute.
fn generous_time_limit(robots: &[RobotRun], config: &RolloutConfig, makespan: u32) -> f64 {
    let c = &config.controller;
    let drive = robots
        .iter()
        .map(|r| {
            let length: f64 = r
                .path
                .windows(2)
                .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
                .sum();
            let turns = r.path.len() as f64 * std::f64::consts::FRAC_PI_2 / c.max_angular;
            length / c.max_linear + turns + r.pause_s.iter().sum::<f64>()
        })
        .fold(0.0, f64::max);
    let schedule = match config.mode {
        Mode::Timed { seconds_per_step } => makespan as f64 * seconds_per_step,
        _ => 0.0,
    };
    3.0 * drive + schedule + 60.0
}

/// Joins plans made in stages (start → fetch point, fetch point → goal) into one, as the
/// lab's robot script appends them. Each later stage's times are shifted by the stages
/// before it, so that in timed mode every robot begins stage k + 1 when the slowest has
/// finished stage k, as the separately planned schedules assume. A stage's first waypoint
/// is dropped when it repeats the previous stage's last one, so times strictly increase
/// and the joined plan can be written as a schedule file.
pub fn join_stages(stages: &[Plan]) -> Result<Plan, RolloutError> {
    let Some(first) = stages.first() else {
        return Err(RolloutError::general("no plan given"));
    };
    let mut joined = first.clone();
    let mut offset = first.makespan();
    for (s, stage) in stages.iter().enumerate().skip(1) {
        if stage.coords == Coords::Continuous {
            joined.coords = Coords::Continuous;
        }
        for agent in &joined.agents {
            if stage.agent(&agent.name).is_none() {
                return Err(RolloutError::general(format!(
                    "plan {} has no robot {} (plan 1 has)",
                    s + 1,
                    agent.name
                )));
            }
        }
        for agent in &stage.agents {
            let Some(target) = joined.agents.iter_mut().find(|a| a.name == agent.name) else {
                return Err(RolloutError::general(format!(
                    "plan {} has robot {}, which plan 1 does not",
                    s + 1,
                    agent.name
                )));
            };
            let mut rest = agent.waypoints.as_slice();
            if let (Some(last), Some(first)) = (target.waypoints.last(), rest.first()) {
                // A stage starts where the last one ended: the same point twice says nothing.
                if (last.x, last.y) == (first.x, first.y) {
                    rest = &rest[1..];
                }
            }
            for w in rest {
                // Times stay strictly increasing even where a stage starts elsewhere.
                let after = target.waypoints.last().map_or(0, |l| l.t + 1);
                target.waypoints.push(Waypoint {
                    t: (w.t + offset).max(after),
                    ..*w
                });
            }
        }
        offset += stage.makespan();
    }
    Ok(joined)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::robot::collision::CollisionKind;
    use crate::robot::controller::FollowerLaw;

    fn corridor(len: u32) -> World {
        World::new(Grid::new(len as u64, 1).unwrap(), 1.0).unwrap()
    }

    fn plan(paths: &[(i64, &[(i32, i32)])]) -> Plan {
        let names: Vec<AgentName> = paths.iter().map(|(n, _)| AgentName::Int(*n)).collect();
        let cells: Vec<Vec<Cell>> = paths
            .iter()
            .map(|(_, p)| p.iter().map(|&(x, y)| Cell::new(x, y)).collect())
            .collect();
        Plan::from_cell_paths(&names, &cells)
    }

    fn run(world: World, plan: &Plan, config: RolloutConfig) -> RolloutReport {
        Rollout::new(world, plan, config).unwrap().run_to_end()
    }

    #[test]
    fn a_straight_corridor_takes_the_time_the_speed_cap_allows() {
        let p = plan(&[(1, &[(0, 0), (1, 0), (2, 0), (3, 0), (4, 0)])]);
        let report = run(corridor(5), &p, RolloutConfig::default());
        let t = report.robots[0].finish_time_s.unwrap();
        // 4 m at 0.2 m/s is 20 s; it may stop up to the 5 cm tolerance early.
        assert!(
            ((4.0 - 0.05) / 0.2 - 0.05..=20.0 + 1e-9).contains(&t),
            "took {t} s"
        );
        assert!(report.collisions.is_empty());
        assert_eq!(report.score.total_s, Some(t));
        assert_eq!(report.mode, "async");
    }

    #[test]
    fn the_default_pace_is_the_time_a_cell_takes_under_the_law() {
        let sim = RolloutConfig::default();
        assert!((sim.default_seconds_per_step(1.0) - 1.25 * 1.0 / 0.2).abs() < 1e-12);
        // v = 0.5·d capped at 0.2: 0.6 m at the cap (3 s), then 0.4 m → 0.05 m at rate 0.5.
        let mut real = RolloutConfig::default();
        real.controller.law = FollowerLaw::real();
        let want = 1.25 * (3.0 + (0.4f64 / 0.05).ln() / 0.5);
        assert!((real.default_seconds_per_step(1.0) - want).abs() < 1e-12);
    }

    #[test]
    fn the_real_variant_stops_within_tolerance_of_every_waypoint() {
        let mut g = Grid::new(4, 4).unwrap();
        g.set_blocked(Cell::new(1, 1), true);
        let world = World::new(g, 1.0).unwrap();
        let p = plan(&[(1, &[(0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2)])]);
        let config = RolloutConfig {
            controller: ControllerConfig {
                law: FollowerLaw::real(),
                ..ControllerConfig::default()
            },
            record_trace: true,
            ..RolloutConfig::default()
        };
        let mut rollout = Rollout::new(world, &p, config).unwrap();
        let report = rollout.run_to_end();
        assert!(report.robots[0].finished, "{report:?}");
        assert!(report.collisions.is_empty(), "{:?}", report.collisions);
        // Each waypoint is the target until the robot is within 5 cm of it: look at the
        // pose on the tick where the target moved on.
        let samples = &rollout.trace()[0];
        let mut closest = vec![f64::INFINITY; p.agents[0].waypoints.len()];
        for s in samples {
            let w = p.agents[0].waypoints[s.target];
            let d = (s.pose.x - w.x).hypot(s.pose.y - w.y);
            closest[s.target] = closest[s.target].min(d);
        }
        for (k, d) in closest.iter().enumerate().skip(1) {
            assert!(
                *d <= 0.05 + 0.2 * 0.05,
                "waypoint {k}: came only within {d} m"
            );
        }
        // It slows into waypoints: no tick in the last 2 cm before a waypoint above 0.05 m/s.
        assert!(samples
            .iter()
            .filter(|s| s.distance_m < 0.1)
            .all(|s| s.twist.linear <= 0.5 * 0.1 + 1e-9));
        let last = samples.last().unwrap().pose;
        assert!((last.x - 0.0).hypot(last.y - 2.0) <= 0.05 + 1e-9);
    }

    /// Two robots meeting at a junction: the plan lets robot 1 cross first while robot 2
    /// waits two steps; ignoring the waits, both arrive at the junction together.
    fn crossing() -> (World, Plan) {
        // A plus-shaped junction at (2, 2) in a 5 × 5 grid with the corners blocked.
        let mut g = Grid::new(5, 5).unwrap();
        for c in [
            (0, 0),
            (1, 0),
            (0, 1),
            (1, 1),
            (3, 0),
            (4, 0),
            (3, 1),
            (4, 1),
            (0, 3),
            (1, 3),
            (0, 4),
            (1, 4),
            (3, 3),
            (4, 3),
            (3, 4),
            (4, 4),
        ] {
            g.set_blocked(Cell::new(c.0, c.1), true);
        }
        let p = plan(&[
            (1, &[(0, 2), (1, 2), (2, 2), (3, 2), (4, 2)]),
            (2, &[(2, 4), (2, 4), (2, 4), (2, 3), (2, 2), (2, 1), (2, 0)]),
        ]);
        (World::new(g, 1.0).unwrap(), p)
    }

    #[test]
    fn async_ignores_waits_and_collides_timed_and_dependency_do_not() {
        let (world, p) = crossing();
        let asynchronous = run(world.clone(), &p, RolloutConfig::default());
        let robot_hits = |r: &RolloutReport| {
            r.collisions
                .iter()
                .filter(|c| c.kind == CollisionKind::Robot)
                .count()
        };
        assert!(robot_hits(&asynchronous) >= 1, "{asynchronous:?}");
        assert_eq!(
            asynchronous.score.robot_collisions,
            robot_hits(&asynchronous)
        );
        let timed = run(
            world.clone(),
            &p,
            RolloutConfig {
                mode: Mode::Timed {
                    seconds_per_step: 6.0,
                },
                ..RolloutConfig::default()
            },
        );
        assert_eq!(timed.collisions, vec![], "{timed:?}");
        // Robot 2 may not leave its last waypoint before the goal before t = 5 steps = 30 s.
        assert!(timed.robots[1].finish_time_s.unwrap() >= 30.0 + 4.0);
        let dependency = run(
            world,
            &p,
            RolloutConfig {
                mode: Mode::Dependency,
                ..RolloutConfig::default()
            },
        );
        assert_eq!(dependency.collisions, vec![], "{dependency:?}");
        assert!(dependency.robots.iter().all(|r| r.finished));
        // Dependency mode waits only as long as needed, so it beats the timed schedule.
        assert!(dependency.score.total_s < timed.score.total_s);
    }

    #[test]
    fn the_dependency_graph_orders_entries_to_a_shared_cell() {
        let (_, p) = crossing();
        let cells: Vec<Vec<Cell>> = p
            .agents
            .iter()
            .map(|a| a.waypoints.iter().map(cell_of).collect())
            .collect();
        let deps = dependencies(&p, &cells);
        // Robot 2 enters (2, 2) at its waypoint 4 (t = 4) after robot 1 was there at t = 2:
        // it must wait until robot 1 reached its waypoint 3.
        assert_eq!(
            deps[1][4],
            vec![Dependency {
                robot: 0,
                reached: 3
            }]
        );
        // Robot 1 enters (2, 2) first and waits for nobody.
        assert!(deps[0].iter().all(Vec::is_empty));
        // Waiting in place is not entering.
        assert!(deps[1][1].is_empty());
    }

    #[test]
    fn a_start_delay_is_a_hold_at_waypoint_zero() {
        let p = plan(&[(1, &[(0, 0), (1, 0)])]);
        let plain = run(corridor(2), &p, RolloutConfig::default());
        let held = run(
            corridor(2),
            &p,
            RolloutConfig {
                holds: vec![Hold {
                    robot: AgentName::Int(1),
                    waypoint: 0,
                    seconds: 2.5,
                }],
                ..RolloutConfig::default()
            },
        );
        let (a, b) = (plain.score.total_s.unwrap(), held.score.total_s.unwrap());
        assert!((b - a - 2.5).abs() < 0.051, "{a} then {b}");
        assert_eq!(
            Hold {
                robot: AgentName::Int(2),
                waypoint: 13,
                seconds: 3.42
            }
            .to_string(),
            "robot 2: wait 3.4 s at waypoint 13"
        );
    }

    #[test]
    fn during_a_hold_the_wheels_keep_the_last_command_until_the_timeout() {
        let p = plan(&[(1, &[(0, 0), (1, 0), (2, 0)])]);
        let x_after_arrival = |timeout: f64| {
            let mut config = RolloutConfig {
                holds: vec![Hold {
                    robot: AgentName::Int(1),
                    waypoint: 1,
                    seconds: 2.0,
                }],
                record_trace: true,
                ..RolloutConfig::default()
            };
            config.controller.command_timeout_s = timeout;
            let mut r = Rollout::new(corridor(3), &p, config).unwrap();
            r.run_to_end();
            let trace = &r.trace()[0];
            let k = trace
                .iter()
                .position(|s| (s.pose.x - 1.0).abs() <= 0.05)
                .expect("reaches waypoint 1");
            // 0.3 s, 0.6 s and 1.0 s into the hold (ticks of 0.05 s).
            [0, 6, 12, 20].map(|d| trace[k + d].pose.x)
        };
        let stops = x_after_arrival(0.0);
        assert!((stops[3] - stops[1]).abs() < 1e-12, "{stops:?}");
        let keeps = x_after_arrival(0.5);
        // Still driving at the sim law's 0.2 m/s for 0.5 s, then stopped.
        assert!(keeps[1] - keeps[0] > 0.05, "{keeps:?}");
        assert!(
            keeps[2] > keeps[1] && (keeps[3] - keeps[2]).abs() < 1e-12,
            "{keeps:?}"
        );
    }

    #[test]
    fn bad_setups_are_refused_with_a_reason() {
        let p = plan(&[(1, &[(0, 0), (1, 0)])]);
        let err = |config: RolloutConfig| {
            Rollout::new(corridor(2), &p, config)
                .err()
                .unwrap()
                .to_string()
        };
        assert_eq!(
            err(RolloutConfig {
                holds: vec![Hold {
                    robot: AgentName::Int(9),
                    waypoint: 0,
                    seconds: 1.0
                }],
                ..RolloutConfig::default()
            }),
            "holds[0].robot: hold for robot 9: no such robot in the plan"
        );
        assert_eq!(
            err(RolloutConfig {
                holds: vec![Hold {
                    robot: AgentName::Int(1),
                    waypoint: 2,
                    seconds: 1.0
                }],
                ..RolloutConfig::default()
            }),
            "holds[0].waypoint: hold for robot 1: waypoint 2 does not exist (it has 2)"
        );
        assert_eq!(
            err(RolloutConfig {
                dt: 0.0,
                ..RolloutConfig::default()
            }),
            "dt: control tick must be in (0, 1] s, got 0"
        );
        // Every bad setting is named, not only the first.
        assert_eq!(
            err(RolloutConfig {
                dt: 0.0,
                wall_friction: -1.0,
                time_limit_s: Some(f64::NAN),
                ..RolloutConfig::default()
            }),
            "dt: control tick must be in (0, 1] s, got 0; wall_friction: wall friction must be \
             zero or more, got -1; time_limit_s: time limit must be a positive number, got NaN"
        );
    }

    #[test]
    fn a_robot_that_cannot_reach_its_goal_is_unfinished_at_the_limit() {
        // Timed mode: the plan waits at the start until step 1 = 100 s, past the limit.
        let p = plan(&[(1, &[(0, 0), (0, 0), (1, 0)])]);
        let report = run(
            corridor(2),
            &p,
            RolloutConfig {
                mode: Mode::Timed {
                    seconds_per_step: 100.0,
                },
                time_limit_s: Some(10.0),
                ..RolloutConfig::default()
            },
        );
        assert!(report.timed_out);
        assert!(!report.robots[0].finished);
        assert_eq!(report.score.total_s, None);
    }

    #[test]
    fn stages_join_with_shifted_times() {
        let s1 = plan(&[(1, &[(0, 0), (1, 0)]), (2, &[(3, 0), (3, 0), (2, 0)])]);
        let s2 = plan(&[(2, &[(2, 0), (3, 0)]), (1, &[(1, 0), (0, 0)])]);
        let joined = join_stages(&[s1, s2.clone()]).unwrap();
        let ts: Vec<u32> = joined.agents[0].waypoints.iter().map(|w| w.t).collect();
        assert_eq!(ts, vec![0, 1, 3]);
        assert_eq!(joined.agents[0].waypoints[2].x, 0.0);
        assert_eq!(joined.agents[1].waypoints.len(), 4);
        // A stage that starts elsewhere keeps its first waypoint, with a later time.
        let s1 = plan(&[(1, &[(0, 0), (1, 0), (2, 0)]), (2, &[(3, 0), (2, 0)])]);
        let away = plan(&[(1, &[(5, 0), (6, 0)]), (2, &[(2, 0), (1, 0)])]);
        let joined = join_stages(&[s1, away]).unwrap();
        let ts: Vec<(u32, f64)> = joined.agents[0]
            .waypoints
            .iter()
            .map(|w| (w.t, w.x))
            .collect();
        assert_eq!(ts, vec![(0, 0.0), (1, 1.0), (2, 2.0), (3, 5.0), (4, 6.0)]);
        let lonely = plan(&[(1, &[(0, 0)])]);
        assert_eq!(
            join_stages(&[lonely, s2]).unwrap_err().to_string(),
            "plan 2 has robot 2, which plan 1 does not"
        );
    }

    #[test]
    fn noisy_runs_repeat_with_the_seed_and_differ_without_it() {
        use crate::robot::controller::Disturbance;
        let (world, p) = crossing();
        let noisy = |seed| {
            let mut config = RolloutConfig::default();
            config.controller.disturbance = Disturbance {
                position_sigma_m: 0.02,
                heading_sigma_rad: 0.05,
                latency_s: 0.1,
                seed,
            };
            run(world.clone(), &p, config)
        };
        let (a, b, c) = (noisy(1), noisy(1), noisy(2));
        assert_eq!(a, b);
        assert_ne!(a.robots, c.robots);
        let ideal = run(world.clone(), &p, RolloutConfig::default());
        assert_ne!(a.robots, ideal.robots);
        assert!(a.robots.iter().all(|r| r.finished));
    }

    #[test]
    fn a_rotation_deadlocks_dependency_mode_and_is_reported() {
        // Four robots rotating round a 2 × 2 block in one step: no vertex or swap conflict,
        // but each must wait until the one ahead has left its cell.
        let world = World::new(Grid::new(2, 2).unwrap(), 1.0).unwrap();
        let p = plan(&[
            (1, &[(0, 0), (1, 0)]),
            (2, &[(1, 0), (1, 1)]),
            (3, &[(1, 1), (0, 1)]),
            (4, &[(0, 1), (0, 0)]),
        ]);
        let stuck = run(
            world.clone(),
            &p,
            RolloutConfig {
                mode: Mode::Dependency,
                ..RolloutConfig::default()
            },
        );
        assert!(stuck.timed_out);
        assert!(stuck.end_time_s < 1.0, "stopped at once, not at the limit");
        let name = |n| AgentName::Int(n);
        assert_eq!(
            stuck.deadlock,
            vec![
                (name(1), name(2)),
                (name(2), name(3)),
                (name(3), name(4)),
                (name(4), name(1))
            ]
        );
        // Asynchronously they simply drive round together.
        let free = run(world, &p, RolloutConfig::default());
        assert!(free.robots.iter().all(|r| r.finished));
        assert!(free.deadlock.is_empty());
        assert_eq!(free.collisions, vec![]);
    }
}
