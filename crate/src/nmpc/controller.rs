//! The NMPC run as a stepper: one step is one control tick for all robots. Each robot solves
//! its horizon from its measured pose, given the other robots' latest predicted trajectories
//! (from the previous tick, shifted by one tick: every robot decides at the same time, so
//! the order of robots does not matter), applies the first command, and the true motion,
//! collisions and clock come from the fleet tick the rollout uses too
//! ([`crate::robot::fleet`]), the score from the rollout's score.
//!
//! A robot has visited a fetch point when its centre comes within `fetch_tolerance_m` of it,
//! in order; it has finished when it has visited them all and has stopped within
//! `goal_tolerance_m` of its goal.

use super::cost::{HorizonCost, WallField, Weights};
use super::dynamics::State;
use super::reference::{plan_reference, sample_straight, ReferenceMode, TimedPath};
use super::solver::{Limits, Solver};
use crate::plan::Plan;
use crate::robot::budget::{self, RunSize};
use crate::robot::collision::{Collision, World};
use crate::robot::fleet::Tick;
use crate::robot::fleet::{Bodies, Fleet, FleetConfig};
use crate::robot::model::{Pose, RobotModel, Twist};
use crate::robot::rollout::RobotOutcome;
use crate::robot::score::Score;
use crate::scenario::{AgentName, Problem, Scenario};
use crate::stepper::{Step, Stepper};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Everything a run can be tuned by. Distances in metres, times in seconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NmpcSettings {
    /// What each robot tracks: the plan's timed path, or a point running straight at its next stop.
    pub reference: ReferenceMode,
    /// Steps in the horizon (N).
    pub horizon: usize,
    /// Control tick and horizon step.
    pub dt: f64,
    /// Solver iterations per robot per tick, at most.
    pub max_iterations: usize,
    /// The horizon cost's weights (tracking, heading, effort, smoothness, walls, robots).
    pub weights: Weights,
    /// Plan mode: seconds per plan time step. `None`: the plan's longest move in one step
    /// takes 1.25 × the time it needs at full speed, leaving time to turn and to catch up
    /// (for a grid plan: 1.25 × a cell at full speed, as the rollout's timed mode).
    pub seconds_per_step: Option<f64>,
    /// Plan mode: the plan's clock, which all robots share, waits while any robot is further
    /// than this behind its reference, so a robot held up (by another robot, a turn) is not
    /// dragged across a corner and the others keep the plan's timing relative to it.
    pub max_lag_m: f64,
    /// Kept between a robot's edge and a wall, beyond its radius, by the cost.
    pub wall_margin_m: f64,
    /// Kept between two robots' edges by the cost.
    pub robot_margin_m: f64,
    /// A fetch point counts as visited once the robot's centre is this close to it (m).
    pub fetch_tolerance_m: f64,
    /// A robot can finish only within this distance (m) of its goal, and once slower than
    /// `stopped_speed`.
    pub goal_tolerance_m: f64,
    /// A robot within the goal tolerance has stopped when slower than this (m/s).
    pub stopped_speed: f64,
    /// Simulated time after which the run ends; `None`: twice the longest reference plus a
    /// minute.
    pub time_limit_s: Option<f64>,
}

impl Default for NmpcSettings {
    fn default() -> Self {
        NmpcSettings {
            reference: ReferenceMode::Plan,
            horizon: 20,
            dt: 0.1,
            max_iterations: 5,
            weights: Weights::default(),
            seconds_per_step: None,
            max_lag_m: 0.3,
            wall_margin_m: 0.05,
            robot_margin_m: 0.1,
            fetch_tolerance_m: 0.05,
            goal_tolerance_m: 0.05,
            stopped_speed: 0.01,
            time_limit_s: None,
        }
    }
}

/// Largest horizon accepted: a solve is linear in N, but the views draw every step.
pub const MAX_HORIZON: usize = 500;

impl NmpcSettings {
    /// Every setting that is out of range, each at the field it is about (`horizon`,
    /// `weights.track`, `max_lag_m`, …), in field order. Empty when the settings are usable.
    pub fn problems(&self) -> Vec<Problem> {
        let mut p = Vec::new();
        if !(1..=MAX_HORIZON).contains(&self.horizon) {
            p.push(Problem::new(
                "horizon",
                format!(
                    "horizon {} must be between 1 and {MAX_HORIZON} steps",
                    self.horizon
                ),
            ));
        }
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 1.0) {
            p.push(Problem::new(
                "dt",
                format!("dt {} s must be above 0 and at most 1 s", self.dt),
            ));
        }
        if !(1..=1000).contains(&self.max_iterations) {
            p.push(Problem::new(
                "max_iterations",
                format!(
                    "iteration cap {} must be between 1 and 1000",
                    self.max_iterations
                ),
            ));
        }
        for name in self.weights.invalid() {
            p.push(Problem::new(
                format!("weights.{name}"),
                format!("weight {name} must be a number at least 0"),
            ));
        }
        if self.weights.effort_v + self.weights.smooth_v <= 0.0
            || self.weights.effort_w + self.weights.smooth_w <= 0.0
        {
            p.push(Problem::new(
                "weights",
                "effort or smoothness weights must be above 0 for v and for ω",
            ));
        }
        let positive = [
            ("max_lag_m", "max lag", self.max_lag_m),
            (
                "fetch_tolerance_m",
                "fetch tolerance",
                self.fetch_tolerance_m,
            ),
            ("goal_tolerance_m", "goal tolerance", self.goal_tolerance_m),
            ("stopped_speed", "stopped speed", self.stopped_speed),
        ];
        for (at, name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                p.push(Problem::new(at, format!("{name} {value} must be above 0")));
            }
        }
        for (at, name, value) in [
            ("wall_margin_m", "wall margin", self.wall_margin_m),
            ("robot_margin_m", "robot margin", self.robot_margin_m),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                p.push(Problem::new(
                    at,
                    format!("{name} {value} must be at least 0"),
                ));
            }
        }
        if let Some(s) = self.seconds_per_step {
            if !(s.is_finite() && s > 0.0) {
                p.push(Problem::new(
                    "seconds_per_step",
                    format!("seconds per step {s} must be above 0"),
                ));
            }
        }
        if let Some(t) = self.time_limit_s {
            if !(t.is_finite() && t > 0.0) {
                p.push(Problem::new(
                    "time_limit_s",
                    format!("time limit {t} s must be above 0"),
                ));
            }
        }
        p
    }
}

/// Why a run cannot be set up: every problem found, each at the setting (`horizon`), the
/// robot model (`robot.radius_m`), the scenario (`agents[1].goal`) or the robot's path in the
/// plan (`schedule.2`) it is about. Never empty. Displayed one problem a line.
#[derive(Clone, Debug, PartialEq)]
pub struct NmpcError(pub Vec<Problem>);

impl std::fmt::Display for NmpcError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (k, p) in self.0.iter().enumerate() {
            if k > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{p}")?;
        }
        Ok(())
    }
}

impl std::error::Error for NmpcError {}

/// The result of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NmpcReport {
    /// What the robots tracked in this run.
    pub reference: ReferenceMode,
    /// One outcome per robot, in the scenario's order.
    pub robots: Vec<RobotOutcome>,
    /// Every contact in the run, robot–robot and robot–wall, in the order they began.
    pub collisions: Vec<Collision>,
    /// The challenge's score: finish time plus collision penalties.
    pub score: Score,
    /// Simulated time (s) when the run ended.
    pub end_time_s: f64,
    /// Ended at the time limit with a robot unfinished.
    pub timed_out: bool,
}

/// One robot under NMPC.
pub struct NmpcRobot {
    name: AgentName,
    pose: Pose,
    /// The command applied over the last tick.
    twist: Twist,
    solver: Solver,
    /// Fetch points then the goal, metres.
    stops: Vec<Vector2<f64>>,
    /// Index into `stops` of the next one to reach.
    next_stop: usize,
    /// Plan mode: the timed path and each fetch point's due time on it.
    path: Option<TimedPath>,
    fetch_due_s: Vec<f64>,
    /// Where the robot should be at each step of the current horizon (N + 1 points).
    reference: Vec<Vector2<f64>>,
    /// Where it expects to be at each step of the horizon from the current tick on.
    predicted: Vec<Vector2<f64>>,
    last_iterations: usize,
    last_cost: f64,
    finish_time_s: Option<f64>,
}

impl NmpcRobot {
    /// The robot's name in the scenario.
    pub fn name(&self) -> &AgentName {
        &self.name
    }
    /// Where it is now (m, rad).
    pub fn pose(&self) -> Pose {
        self.pose
    }
    /// The command (m/s, rad/s) it applied over the last tick.
    pub fn twist(&self) -> Twist {
        self.twist
    }
    /// The reference over the horizon of the last solve (metres).
    pub fn reference(&self) -> &[Vector2<f64>] {
        &self.reference
    }
    /// The predicted positions over the horizon, from now (metres).
    pub fn predicted(&self) -> &[Vector2<f64>] {
        &self.predicted
    }
    /// Iterations the solver took in the last solve, at most the settings' `max_iterations`.
    pub fn last_iterations(&self) -> usize {
        self.last_iterations
    }
    /// The horizon cost the last solve ended with.
    pub fn last_cost(&self) -> f64 {
        self.last_cost
    }
    /// The solver's cost before and after each accepted iteration of the last solve.
    pub fn last_cost_history(&self) -> &[f64] {
        self.solver.cost_history()
    }
    /// How many fetch points it has visited.
    pub fn fetch_visited(&self) -> usize {
        // `next_stop` stops at the goal's index, which equals the number of fetch points.
        self.next_stop
    }
    /// How many fetch points it has.
    pub fn fetch_total(&self) -> usize {
        self.stops.len() - 1
    }
    /// Simulated time (s) at which it finished (visited every fetch point and stopped at its goal);
    /// `None` while it has not.
    pub fn finish_time_s(&self) -> Option<f64> {
        self.finish_time_s
    }
    fn position(&self) -> Vector2<f64> {
        Vector2::new(self.pose.x, self.pose.y)
    }
    /// Plan mode: the due time of the next fetch point not yet visited; its reference waits
    /// there, and so does the plan's clock.
    fn hold_s(&self) -> f64 {
        self.fetch_due_s
            .get(self.next_stop)
            .copied()
            .unwrap_or(f64::INFINITY)
    }
}

/// The NMPC run as a stepper, one control tick for every robot per step (see the module page);
/// build it with [`NmpcController::new`].
pub struct NmpcController {
    settings: NmpcSettings,
    model: RobotModel,
    robots: Vec<NmpcRobot>,
    /// The bodies, the contacts and the clock, moved by the shared fleet tick; each robot's
    /// `pose` and `twist` are copied from it after every tick.
    fleet: Fleet,
    /// Scratch: the other robots' predictions for the robot being solved.
    others: Vec<Vector2<f64>>,
    /// Scratch: the predictions every robot solves against this tick.
    previous_predictions: Vec<Vec<Vector2<f64>>>,
    /// Plan mode: how far along the plan (s) every robot's reference is.
    plan_clock_s: f64,
    time_limit_s: f64,
    outcome: Option<NmpcReport>,
}

impl NmpcController {
    /// A run of `scenario`'s robots in `world` (its grid and cell size). Plan mode needs a
    /// plan with a path for every robot that starts at its start, passes its fetch points in
    /// order and ends at its goal; straight mode ignores the plan.
    pub fn new(
        scenario: &Scenario,
        world: World,
        plan: Option<&Plan>,
        model: RobotModel,
        settings: NmpcSettings,
    ) -> Result<NmpcController, NmpcError> {
        let mut problems = settings.problems();
        problems.extend(scenario.validate());
        if world.grid() != &scenario.grid {
            problems.push(Problem::new(
                "grid",
                "the world's grid is not the scenario's grid",
            ));
        }
        let clearance = model.radius_m + settings.wall_margin_m;
        if !(model.radius_m.is_finite() && model.radius_m > 0.0) {
            problems.push(Problem::new(
                "robot.radius_m",
                format!("robot radius {} m must be above 0", model.radius_m),
            ));
        }
        if !(model.max_linear > 0.0 && model.max_angular > 0.0) {
            problems.push(Problem::new(
                "robot",
                "the robot's speed limits must be above 0",
            ));
        }
        // The plan is checked whatever the settings say, so that every problem is named at
        // once; robots (and their horizons) are built only when there is none.
        let cell = world.cell_size_m();
        if clearance >= cell / 2.0 {
            problems.push(Problem::new(
                "wall_margin_m",
                format!(
                    "robot radius plus wall margin ({clearance} m) must be under half a cell \
                     ({} m), or no robot fits between walls",
                    cell / 2.0
                ),
            ));
        }
        let seconds_per_step = settings.seconds_per_step.unwrap_or_else(|| {
            1.25 * plan.map_or(1.0, longest_move_per_step) * cell / model.max_linear
        });
        if settings.reference == ReferenceMode::Plan && plan.is_none() {
            problems.push(Problem::new(
                "reference",
                "the plan reference needs a plan; give one or use straight mode",
            ));
            return Err(NmpcError(problems));
        }
        let n = settings.horizon;
        let limits = Limits {
            max_linear: model.max_linear,
            max_angular: model.max_angular,
        };
        let mut robots = Vec::with_capacity(scenario.agents.len());
        for agent in &scenario.agents {
            let to_m = |c: crate::grid::Cell| Vector2::new(c.x as f64, c.y as f64) * cell;
            let start = to_m(agent.start);
            let stops: Vec<Vector2<f64>> = agent
                .fetch
                .iter()
                .chain(std::iter::once(&agent.goal))
                .map(|&c| to_m(c))
                .collect();
            let (path, fetch_due_s, first_move) = match settings.reference {
                ReferenceMode::Straight => (None, Vec::new(), stops[0]),
                ReferenceMode::Plan => {
                    // Checked before the loop: plan mode has a plan.
                    let Some(plan) = plan else {
                        unreachable!("plan mode without a plan is refused above")
                    };
                    let Some(agent_plan) = plan.agent(&agent.name) else {
                        problems.push(Problem::new(
                            format!("schedule.{}", agent.name),
                            format!("robot {}: has no path in the plan", agent.name),
                        ));
                        continue;
                    };
                    match plan_reference(agent, agent_plan, plan.coords, seconds_per_step, cell) {
                        Ok((path, due)) => {
                            let first = path.first_move().unwrap_or(start);
                            (Some(path), due, first)
                        }
                        Err(message) => {
                            problems.push(Problem::new(
                                format!("schedule.{}", agent.name),
                                format!("robot {}: {message}", agent.name),
                            ));
                            continue;
                        }
                    }
                }
            };
            if !problems.is_empty() {
                continue;
            }
            let heading = if (first_move - start).norm() > 1e-9 {
                (first_move.y - start.y).atan2(first_move.x - start.x)
            } else {
                0.0
            };
            robots.push(NmpcRobot {
                name: agent.name.clone(),
                pose: Pose {
                    x: start.x,
                    y: start.y,
                    heading,
                },
                twist: Twist::default(),
                solver: Solver::new(n, settings.dt, limits, settings.max_iterations),
                stops,
                next_stop: 0,
                path,
                fetch_due_s,
                reference: vec![start; n + 1],
                predicted: vec![start; n + 1],
                last_iterations: 0,
                last_cost: 0.0,
                finish_time_s: None,
            });
        }
        if !problems.is_empty() {
            return Err(NmpcError(problems));
        }
        let time_limit_s = settings
            .time_limit_s
            .unwrap_or_else(|| default_time_limit(&robots, model.max_linear));
        let count = robots.len();
        let horizon = (n + 1) as f64;
        let size = RunSize {
            time_limit_s,
            dt: settings.dt,
            // Each solver iteration of each robot looks along its horizon at every other robot.
            work_per_tick: budget::robots_and_pairs(count)
                + count as f64 * settings.max_iterations as f64 * horizon * count as f64,
            // The pair table, and each robot's reference, prediction and the others' horizons.
            bytes: (count * count) as f64
                + 4.0 * count as f64 * horizon * std::mem::size_of::<Vector2<f64>>() as f64,
        };
        budget::check_run("the NMPC run", &scenario.grid, &size)
            .map_err(|e| NmpcError(vec![Problem::new("", e)]))?;
        let fleet = Fleet::new(
            world,
            robots.iter().map(|r| r.name.clone()).collect(),
            robots.iter().map(|r| r.pose).collect(),
            FleetConfig {
                // The solver's commands are applied as it planned them: its unicycle has no
                // grip to limit how fast a command is reached.
                model: RobotModel {
                    grip: None,
                    ..model
                },
                dt: settings.dt,
                bodies: Bodies::Ghosts,
                walls: true,
                detection_margin_m: 0.0,
                // A tick that ends within a nanosecond of the limit ends the run.
                time_limit_s: time_limit_s - 1e-9,
            },
        );
        Ok(NmpcController {
            settings,
            model,
            others: Vec::with_capacity(count.saturating_sub(1) * (n + 1)),
            previous_predictions: vec![vec![Vector2::zeros(); n + 1]; count],
            robots,
            fleet,
            plan_clock_s: 0.0,
            time_limit_s,
            outcome: None,
        })
    }

    /// Every robot's state now, in the scenario's order.
    pub fn robots(&self) -> &[NmpcRobot] {
        &self.robots
    }

    /// The settings the run was built with.
    pub fn settings(&self) -> &NmpcSettings {
        &self.settings
    }

    /// The arena the robots drive in (grid and cell size).
    pub fn world(&self) -> &World {
        self.fleet.world()
    }

    /// Simulated time (s) since the start: ticks × `dt`.
    pub fn time_s(&self) -> f64 {
        self.fleet.time_s()
    }

    /// Plan mode: how far along the plan (s) the references are; behind `time_s` by the
    /// waits for lagging robots and fetch points.
    pub fn plan_clock_s(&self) -> f64 {
        self.plan_clock_s
    }

    /// Simulated time (s) at which the run stops even with robots unfinished.
    pub fn time_limit_s(&self) -> f64 {
        self.time_limit_s
    }

    /// Every contact so far, in the order they began.
    pub fn collisions(&self) -> &[Collision] {
        self.fleet.collisions()
    }

    /// Fills each robot's reference for the horizon starting now.
    fn update_reference(&mut self, i: usize) {
        let dt = self.settings.dt;
        let speed = self.model.max_linear / 1.25;
        let clock = self.plan_clock_s;
        let robot = &mut self.robots[i];
        let here = robot.position();
        match &robot.path {
            Some(path) => path.sample(clock, dt, robot.hold_s(), &mut robot.reference),
            None => {
                let target = robot.stops[robot.next_stop.min(robot.stops.len() - 1)];
                sample_straight(here, target, speed, dt, &mut robot.reference);
            }
        }
    }

    /// Solves robot i's horizon against the others' predictions of the previous tick.
    fn solve(&mut self, i: usize) {
        self.others.clear();
        for (j, prediction) in self.previous_predictions.iter().enumerate() {
            if j != i {
                self.others.extend_from_slice(prediction);
            }
        }
        let robot = &mut self.robots[i];
        let cost = HorizonCost {
            weights: &self.settings.weights,
            walls: WallField {
                grid: self.fleet.world().grid(),
                cell_size: self.fleet.world().cell_size_m(),
            },
            wall_clearance: self.model.radius_m + self.settings.wall_margin_m,
            robot_clearance: 2.0 * self.model.radius_m + self.settings.robot_margin_m,
            reference: &robot.reference,
            others: &self.others,
        };
        let z0 = State::new(
            robot.pose.x,
            robot.pose.y,
            robot.pose.heading,
            robot.twist.linear,
            robot.twist.angular,
        );
        let summary = robot.solver.solve(&z0, &cost);
        robot.last_iterations = summary.iterations;
        robot.last_cost = summary.cost;
        for (p, z) in robot.predicted.iter_mut().zip(robot.solver.states()) {
            *p = Vector2::new(z[0], z[1]);
        }
    }

    /// After the move: fetch points, finishing, the warm start.
    fn after_move(&mut self, i: usize) {
        let s = self.settings;
        let time_s = self.fleet.time_s();
        let robot = &mut self.robots[i];
        let here = robot.position();
        if robot.next_stop < robot.fetch_total()
            && (here - robot.stops[robot.next_stop]).norm() <= s.fetch_tolerance_m
        {
            robot.next_stop += 1;
        }
        let goal = robot.stops[robot.fetch_total()];
        let at_goal =
            robot.next_stop == robot.fetch_total() && (here - goal).norm() <= s.goal_tolerance_m;
        let stopped = robot.twist.linear.abs() <= s.stopped_speed;
        match robot.finish_time_s {
            None if at_goal && stopped => robot.finish_time_s = Some(time_s),
            // Pushed off its goal (by another robot): it has not stopped there after all.
            Some(_) if (here - goal).norm() > 2.0 * s.goal_tolerance_m => {
                robot.finish_time_s = None
            }
            _ => {}
        }
        robot.solver.shift();
        robot.predicted.rotate_left(1);
        let n = robot.predicted.len();
        robot.predicted[n - 1] = robot.predicted[n - 2];
    }

    /// Plan mode: one tick further along the plan, unless a robot lags behind its reference
    /// or waits for a fetch point. One clock for all keeps the plan's timing between robots,
    /// which is what makes a joint plan free of conflicts.
    fn advance_plan_clock(&mut self) {
        let clock = self.plan_clock_s;
        let lagging = self.robots.iter().any(|r| {
            r.path
                .as_ref()
                .is_some_and(|p| (r.position() - p.at(clock)).norm() > self.settings.max_lag_m)
        });
        if !lagging {
            let hold = self
                .robots
                .iter()
                .map(NmpcRobot::hold_s)
                .fold(f64::INFINITY, f64::min);
            self.plan_clock_s = (clock + self.settings.dt).min(hold.max(clock));
        }
    }

    fn report(&self) -> NmpcReport {
        let finish: Vec<Option<f64>> = self.robots.iter().map(|r| r.finish_time_s).collect();
        NmpcReport {
            reference: self.settings.reference,
            robots: self
                .robots
                .iter()
                .map(|r| RobotOutcome::new(r.name.clone(), r.finish_time_s))
                .collect(),
            collisions: self.fleet.collisions().to_vec(),
            score: Score::new(&finish, self.fleet.collisions()),
            end_time_s: self.fleet.time_s(),
            timed_out: finish.iter().any(Option::is_none),
        }
    }
}

impl Stepper for NmpcController {
    type Event = Tick;
    type Outcome = NmpcReport;

    fn step(&mut self) -> Step<Tick, NmpcReport> {
        if let Some(outcome) = &self.outcome {
            return Step::Finished(outcome.clone());
        }
        for (previous, robot) in self.previous_predictions.iter_mut().zip(&self.robots) {
            previous.copy_from_slice(&robot.predicted);
        }
        for i in 0..self.robots.len() {
            self.update_reference(i);
            self.solve(i);
        }
        let asks: Vec<Twist> = self
            .robots
            .iter()
            .map(|robot| {
                let command = robot.solver.controls()[0];
                Twist {
                    linear: command[0],
                    angular: command[1],
                }
            })
            .collect();
        let tick = self.fleet.tick(&asks);
        let moved = self.fleet.poses().iter().zip(self.fleet.twists());
        for (robot, (&pose, &twist)) in self.robots.iter_mut().zip(moved) {
            robot.pose = pose;
            robot.twist = twist;
        }
        for i in 0..self.robots.len() {
            self.after_move(i);
        }
        self.advance_plan_clock();
        let all_done = self.robots.iter().all(|r| r.finish_time_s.is_some());
        if all_done || self.fleet.out_of_time() {
            self.outcome = Some(self.report());
        }
        Step::Working(tick)
    }
}

/// The longest distance (grid units) any robot of the plan moves in one time step; 1 for a
/// plan in which nobody moves.
fn longest_move_per_step(plan: &Plan) -> f64 {
    let longest = plan
        .agents
        .iter()
        .flat_map(|a| a.waypoints.windows(2))
        .filter(|w| w[1].t > w[0].t)
        .map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y) / (w[1].t - w[0].t) as f64)
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    if longest > 0.0 {
        longest
    } else {
        1.0
    }
}

/// Twice the time the longest reference needs at the reference speed, plus a minute.
fn default_time_limit(robots: &[NmpcRobot], max_linear: f64) -> f64 {
    let longest = robots
        .iter()
        .map(|r| match &r.path {
            Some(path) => path.duration(),
            None => {
                let mut from = r.position();
                let mut length = 0.0;
                for stop in &r.stops {
                    length += (stop - from).norm();
                    from = *stop;
                }
                1.25 * length / max_linear
            }
        })
        .fold(0.0, f64::max);
    2.0 * longest + 60.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, Grid};
    use crate::scenario::Agent;

    fn open_room() -> Scenario {
        Scenario::new(
            Grid::new(5, 5).unwrap(),
            vec![
                Agent::new(1, Cell::new(0, 2), Cell::new(4, 2)).with_fetch(vec![Cell::new(1, 2)]),
                Agent::new(2, Cell::new(2, 0), Cell::new(2, 4)),
            ],
        )
    }

    /// Both plans go through the centre cell at the same time step: the plan itself
    /// collides, so only the cost's robot term can keep them apart.
    fn crossing_plan() -> Plan {
        let names = [AgentName::Int(1), AgentName::Int(2)];
        let row: Vec<Cell> = (0..5).map(|x| Cell::new(x, 2)).collect();
        let column: Vec<Cell> = (0..5).map(|y| Cell::new(2, y)).collect();
        Plan::from_cell_paths(&names, &[row, column])
    }

    fn controller(plan: &Plan, settings: NmpcSettings) -> Result<NmpcController, NmpcError> {
        let scenario = open_room();
        let world = World::new(scenario.grid.clone(), 1.0).unwrap();
        NmpcController::new(
            &scenario,
            world,
            Some(plan),
            RobotModel::default(),
            settings,
        )
    }

    #[test]
    fn robots_whose_plans_cross_keep_apart_and_both_finish() {
        let mut c = controller(&crossing_plan(), NmpcSettings::default()).unwrap();
        let mut closest = f64::INFINITY;
        let report = loop {
            match c.step() {
                Step::Finished(report) => break report,
                Step::Working(_) => {
                    let [a, b] = [c.robots[0].position(), c.robots[1].position()];
                    closest = closest.min((a - b).norm());
                }
            }
        };
        assert!(report.collisions.is_empty(), "{:?}", report.collisions);
        assert!(report.robots.iter().all(|r| r.finished), "{report:?}");
        assert!(closest > 2.0 * RobotModel::default().radius_m, "{closest}");
        assert_eq!(c.robots[0].fetch_visited(), 1);
        // Finished means stopped at the goal, within tolerance.
        for (robot, goal) in c.robots.iter().zip([(4.0, 2.0), (2.0, 4.0)]) {
            let p = robot.pose();
            assert!((p.x - goal.0).hypot(p.y - goal.1) <= 0.05, "{p:?}");
        }
        let score = report.score.total_s.unwrap();
        assert_eq!(
            Some(score),
            report
                .robots
                .iter()
                .filter_map(|r| r.finish_time_s)
                .reduce(f64::max)
        );
    }

    /// With nothing in the way, the seed's straight-line setup works: its stall is the
    /// walls' doing.
    #[test]
    fn straight_mode_reaches_the_goal_in_the_open() {
        let mut scenario = open_room();
        scenario.agents.truncate(1);
        let world = World::new(scenario.grid.clone(), 1.0).unwrap();
        let settings = NmpcSettings {
            reference: ReferenceMode::Straight,
            ..NmpcSettings::default()
        };
        let mut c =
            NmpcController::new(&scenario, world, None, RobotModel::default(), settings).unwrap();
        let report = c.run_to_end();
        assert!(report.robots[0].finished, "{report:?}");
        assert_eq!(c.robots()[0].fetch_visited(), 1);
        // 4 m at the straight reference's 0.176 m/s is about 23 s.
        let t = report.robots[0].finish_time_s.unwrap();
        assert!((22.0..30.0).contains(&t), "{t}");
    }

    /// A robot that stops facing up and must then leave to the left has, at v = 0, no
    /// position gradient for ω; the heading term is what turns it.
    #[test]
    fn a_robot_stopped_across_its_next_move_turns_and_goes() {
        let scenario = Scenario::new(
            Grid::new(3, 3).unwrap(),
            vec![Agent::new(1, Cell::new(1, 0), Cell::new(0, 1))],
        );
        let path = [(1, 0), (1, 1), (1, 1), (1, 1), (0, 1)].map(|(x, y)| Cell::new(x, y));
        let plan = Plan::from_cell_paths(&[AgentName::Int(1)], &[path.to_vec()]);
        let run = |heading: f64| {
            let settings = NmpcSettings {
                weights: Weights {
                    heading,
                    ..Weights::default()
                },
                time_limit_s: Some(30.0),
                ..NmpcSettings::default()
            };
            let world = World::new(scenario.grid.clone(), 1.0).unwrap();
            NmpcController::new(
                &scenario,
                world,
                Some(&plan),
                RobotModel::default(),
                settings,
            )
            .unwrap()
            .run_to_end()
        };
        assert!(run(Weights::default().heading).robots[0].finished);
        assert!(
            !run(0.0).robots[0].finished,
            "the stall this guards against is gone"
        );
    }

    #[test]
    fn the_solver_cost_never_rises_within_a_tick() {
        let mut c = controller(&crossing_plan(), NmpcSettings::default()).unwrap();
        for _ in 0..150 {
            c.step();
            for robot in c.robots() {
                let h = robot.last_cost_history();
                assert!(!h.is_empty());
                assert!(h.windows(2).all(|w| w[1] <= w[0]), "{h:?}");
                assert!(robot.last_iterations() <= c.settings().max_iterations);
            }
        }
    }

    #[test]
    fn bad_plans_and_settings_are_named() {
        let mut plan = crossing_plan();
        plan.agents[1].waypoints.pop();
        plan.agents[0].waypoints.retain(|w| w.x != 1.0);
        let err = controller(&plan, NmpcSettings::default()).err().unwrap();
        assert_eq!(
            err.to_string(),
            "schedule.1: robot 1: the plan does not pass through fetch point (1, 2) (fetch[0]) \
             in order\n\
             schedule.2: robot 2: the plan ends at (2, 3), not at its goal (2, 4)"
        );
        let settings = NmpcSettings {
            horizon: 0,
            dt: f64::NAN,
            ..NmpcSettings::default()
        };
        let err = controller(&crossing_plan(), settings).err().unwrap();
        assert_eq!(err.0.len(), 2, "{err}");
        assert_eq!(err.0[0].at, "horizon");
        assert!(err.0[0].message.starts_with("horizon 0"));
        assert_eq!(err.0[1].at, "dt");
        assert!(err.0[1].message.starts_with("dt NaN"));
        let straight_without_plan = NmpcSettings {
            reference: ReferenceMode::Straight,
            ..NmpcSettings::default()
        };
        let scenario = open_room();
        let world = World::new(scenario.grid.clone(), 1.0).unwrap();
        assert!(NmpcController::new(
            &scenario,
            world.clone(),
            None,
            RobotModel::default(),
            straight_without_plan
        )
        .is_ok());
        let err = NmpcController::new(
            &scenario,
            world,
            None,
            RobotModel::default(),
            NmpcSettings::default(),
        )
        .err()
        .unwrap();
        assert_eq!(err.0[0].at, "reference");
        assert!(err.0[0].message.contains("needs a plan"), "{err}");
    }
}
