//! Continuous-space planning: the workspace made from the grid, RRT and RRT* (one tree per
//! stage of a robot's task), CBS with them as the low level, per-stage planner choice
//! (hybrid), the exact visibility-graph shortest path, and the planner comparator.
//!
//! [`plan`] is the entry point for the command line: it turns a scenario into a continuous
//! [`Plan`] whose waypoints are at whole time steps, one per step, and whose linear
//! interpolation is exactly the motion that was checked.

pub mod alone;
pub mod bench;
pub mod bench_ccbs;
pub mod ccbs;
mod ccbs_conflict;
mod ccbs_roadmaps;
pub mod compare;
pub mod geometry;
pub mod hybrid;
pub mod lab_scenarios;
pub mod motion;
pub mod roadmap;
pub mod rrt;
pub mod rrt_star;
pub mod sipp;
pub mod spatial;
pub mod split;
pub mod task;
pub mod timed;
pub mod tree;
pub mod visibility;
pub mod workspace;

use crate::plan::{AgentPlan, Coords, Plan, Waypoint};
use crate::scenario::{Problem, Scenario};
use alone::PlanAlone;
use ccbs::{CbsFailure, CbsSolution, Ccbs, CcbsOptions, CcbsSetup};
use geometry::Point;
use hybrid::{StageChoice, StagePlanner};
use roadmap::GridMoves;
use serde::Serialize;
use std::fmt;
use std::sync::Arc;
use task::StageFailure;
use tree::{TreeAlgo, TreeParams};
use workspace::Workspace;

use crate::stepper::Stepper;

/// Which continuous planner to run.
#[derive(Clone, Debug, PartialEq)]
pub enum ContinuousAlgo {
    /// RRT per robot, robots planned independently (refused if they would collide).
    Rrt,
    /// RRT* per robot, robots planned independently (refused if they would collide).
    RrtStar,
    /// CBS in continuous time with RRT for every stage.
    CbsRrt,
    /// CBS in continuous time with RRT* for every stage.
    CbsRrtStar,
    /// CBS in continuous time with a chosen planner per stage.
    Hybrid(StageChoice),
}

impl ContinuousAlgo {
    /// The names the command line uses.
    pub fn parse(name: &str) -> Option<ContinuousAlgo> {
        Some(match name {
            "rrt" => ContinuousAlgo::Rrt,
            "rrt-star" => ContinuousAlgo::RrtStar,
            "cbs-rrt" => ContinuousAlgo::CbsRrt,
            "cbs-rrt-star" => ContinuousAlgo::CbsRrtStar,
            "hybrid" => ContinuousAlgo::Hybrid(StageChoice::AStarThenRrtStar),
            _ => return None,
        })
    }

    /// The per-stage planners of the CBS algorithms; `None` for those that plan each robot
    /// on its own.
    pub fn stage_choice(&self) -> Option<StageChoice> {
        match self {
            ContinuousAlgo::Rrt | ContinuousAlgo::RrtStar => None,
            ContinuousAlgo::CbsRrt => Some(StageChoice::All(StagePlanner::Rrt)),
            ContinuousAlgo::CbsRrtStar => Some(StageChoice::All(StagePlanner::RrtStar)),
            ContinuousAlgo::Hybrid(choice) => Some(choice.clone()),
        }
    }

    /// The algorithm's name as the CLI and the page spell it (`rrt`, `rrt-star`, …).
    pub fn name(&self) -> &'static str {
        match self {
            ContinuousAlgo::Rrt => "rrt",
            ContinuousAlgo::RrtStar => "rrt-star",
            ContinuousAlgo::CbsRrt => "cbs-rrt",
            ContinuousAlgo::CbsRrtStar => "cbs-rrt-star",
            ContinuousAlgo::Hybrid(_) => "hybrid",
        }
    }
}

/// Every setting of the continuous planners, with the lab's defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Params {
    /// Robot radius in cells (0 < r < 0.5).
    pub radius: f64,
    /// Longest tree edge.
    pub step: f64,
    /// Probability of sampling the stage's goal.
    pub goal_bias: f64,
    /// RRT*'s γ; `None` takes γ* = 2 (1 + ½)^½ (free area / π)^½ from the map.
    pub gamma: Option<f64>,
    /// Samples per stage tree.
    pub samples: u32,
    /// Nominal speed in cells per time step.
    pub speed: f64,
    /// Most CBS high-level nodes before giving up.
    pub cbs_node_limit: u32,
    /// How a grid stage's cells are joined (hybrid's grid-A* stages).
    pub grid_moves: GridMoves,
    /// Which of CCBS's improvements are on (all by default).
    pub ccbs: CcbsOptions,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            radius: 0.2,
            step: 1.0,
            goal_bias: 0.05,
            gamma: None,
            samples: 10_000,
            speed: 0.5,
            cbs_node_limit: 2000,
            grid_moves: GridMoves::Four,
            ccbs: CcbsOptions::default(),
        }
    }
}

/// Most samples one stage may take: keeps a typo from freezing the browser for minutes.
pub const MAX_SAMPLES: u32 = 1_000_000;

/// The slowest nominal speed, cells per time step: slower, a path across the map would need
/// millions of waypoints (one per time step).
pub const MIN_SPEED: f64 = 0.01;

impl Params {
    /// Every out-of-range setting, named.
    pub fn check(&self) -> Vec<Problem> {
        let mut problems = Vec::new();
        let mut need = |ok: bool, at: &str, msg: String| {
            if !ok {
                problems.push(Problem::new(at, msg));
            }
        };
        let r = self.radius;
        need(
            r > 0.0 && r < 0.5,
            "radius",
            format!("robot radius {r} must be above 0 and below 0.5 cell"),
        );
        let s = self.step;
        need(
            s.is_finite() && s > 0.0,
            "step",
            format!("step size {s} must be a positive number"),
        );
        let b = self.goal_bias;
        need(
            b > 0.0 && b <= 1.0,
            "goal_bias",
            format!("goal bias {b} must be above 0 and at most 1"),
        );
        if let Some(g) = self.gamma {
            need(
                g.is_finite() && g > 0.0,
                "gamma",
                format!("γ {g} must be a positive number"),
            );
        }
        let n = self.samples;
        need(
            (1..=MAX_SAMPLES).contains(&n),
            "samples",
            format!("{n} samples is outside 1..={MAX_SAMPLES}"),
        );
        let v = self.speed;
        need(
            (MIN_SPEED..=1.0).contains(&v),
            "speed",
            format!("speed {v} must be from {MIN_SPEED} to 1 cell per time step"),
        );
        need(
            self.cbs_node_limit >= 1,
            "cbs_node_limit",
            "the CBS node limit must be at least 1".into(),
        );
        problems
    }

    /// The tree planners' settings for this workspace (γ resolved).
    pub fn tree_params(&self, ws: &Workspace) -> TreeParams {
        TreeParams {
            step: self.step,
            goal_bias: self.goal_bias,
            gamma: self.gamma.unwrap_or_else(|| default_gamma(ws)),
            samples: self.samples,
        }
    }
}

/// γ* for a 2-D space: 2 (1 + 1/d)^(1/d) (μ(free) / ζ_d)^(1/d) with d = 2, ζ_2 = π, the
/// smallest γ for which RRT* is asymptotically optimal (Karaman & Frazzoli 2011).
pub fn default_gamma(ws: &Workspace) -> f64 {
    2.0 * 1.5f64.sqrt() * (ws.free_area() / std::f64::consts::PI).sqrt()
}

/// The edges of one stage's tree, for plots.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TreeSnapshot {
    /// The robot, as an index in the scenario's robot list (0-based).
    pub agent: usize,
    /// The stage of its task: 0 for the way to its first stop, and so on.
    pub stage: usize,
    /// The tree's edges as (parent, child) points, in grid units.
    pub edges: Vec<(Point, Point)>,
}

/// What a planning run cost and produced, besides the plan.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Samples drawn over all trees.
    pub samples: u64,
    /// Nodes over all trees.
    pub nodes: u64,
    /// Sum over robots of path length (waits add nothing).
    pub path_length: f64,
    /// Sum over robots of total turning angle, radians.
    pub turning: f64,
    /// CBS high-level nodes generated (0 without CBS).
    pub cbs_nodes: u32,
    /// The final tree of every stage of every robot.
    pub trees: Vec<TreeSnapshot>,
}

/// Why there is no plan.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanFailure {
    /// The scenario or the settings are unusable.
    Invalid(Vec<Problem>),
    /// A stage's tree found no path within its samples.
    NoPath {
        /// The robot's name as the scenario writes it (`1`, `agent0`).
        agent: String,
        /// Why its stage found no path.
        failure: StageFailure,
    },
    /// CBS gave up: its node budget ran out, or no branch could be resolved.
    Cbs {
        /// What made CBS give up.
        failure: CbsFailure,
        /// Robot names in scenario order, for the message.
        names: Vec<String>,
    },
    /// The driver's `keep_going` said stop (the command line's `--time-limit`).
    Stopped,
    /// Independently planned robots would collide.
    Collision {
        /// The first robot's name.
        a: String,
        /// The second robot's name.
        b: String,
        /// The time step at which they first come too close (during the move to `t + 1`).
        t: usize,
        /// How close their centres come, in grid units (less than two radii).
        distance: f64,
        /// The name of the algorithm that planned them one by one.
        algo: &'static str,
    },
}

impl fmt::Display for PlanFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanFailure::Invalid(problems) => {
                let text: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
                write!(f, "cannot plan: {}", text.join("; "))
            }
            PlanFailure::NoPath { agent, failure } => write!(
                f,
                "robot {agent}: no path found for stage {} from ({:.2}, {:.2}) to ({:.2}, {:.2}) \
                 after {} samples ({} tree nodes); try more samples or a larger step",
                failure.stage,
                failure.from.x,
                failure.from.y,
                failure.to.x,
                failure.to.y,
                failure.samples,
                failure.nodes
            ),
            PlanFailure::Cbs { failure, names } => match failure {
                CbsFailure::NoPath { agent, failure } => {
                    let agent = names[*agent].clone();
                    let failure = failure.clone();
                    PlanFailure::NoPath { agent, failure }.fmt(f)
                }
                CbsFailure::NodeLimit { nodes, conflict } => {
                    write!(
                        f,
                        "CBS gave up after {nodes} high-level nodes (the node limit)"
                    )?;
                    if let Some(c) = conflict {
                        write!(
                            f,
                            "; robots {} and {} still come within {:.3} at t = {:.2}",
                            names[c.a], names[c.b], c.distance, c.t
                        )?;
                    }
                    write!(f, "; raise the node limit or give the robots more room")
                }
                CbsFailure::Exhausted { nodes } => write!(
                    f,
                    "CBS found no way to separate the robots: every branch failed after \
                     {nodes} high-level nodes (a robot could neither wait nor detour)"
                ),
            },
            PlanFailure::Stopped => f.write_str("no plan within the time limit"),
            PlanFailure::Collision {
                a,
                b,
                t,
                distance,
                algo,
            } => write!(
                f,
                "{algo} plans each robot on its own, and robots {a} and {b} come within \
                 {distance:.3} of each other between t = {t} and t = {}; use cbs-{algo} or \
                 hybrid to plan them together",
                t + 1
            ),
        }
    }
}

impl std::error::Error for PlanFailure {}

/// Plans every robot of `scenario` with `algo`. Same inputs and seed, same plan, on every
/// platform.
///
/// ```
/// use planlab::check::check_continuous_plan;
/// use planlab::continuous::{plan, ContinuousAlgo, Params};
/// use planlab::grid::{Cell, Grid};
/// use planlab::scenario::{Agent, Scenario};
///
/// // Two robots crossing an open 4 × 4 room diagonally, planned together by CBS over RRT
/// // roadmaps with a small sample budget.
/// let robots = vec![
///     Agent::new(1, Cell::new(0, 0), Cell::new(3, 3)),
///     Agent::new(2, Cell::new(3, 0), Cell::new(0, 3)),
/// ];
/// let scenario = Scenario::new(Grid::new(4, 4).unwrap(), robots);
/// let params = Params { samples: 300, ..Params::default() };
/// let (plan, stats) = plan(&scenario, &ContinuousAlgo::CbsRrt, &params, 7).unwrap();
/// // Disks of the planning radius never touch a wall or each other.
/// assert!(check_continuous_plan(&scenario, &plan, params.radius).is_empty());
/// assert!(stats.path_length >= 2.0 * 18f64.sqrt() - 1e-9); // no shorter than straight lines
/// ```
pub fn plan(
    scenario: &Scenario,
    algo: &ContinuousAlgo,
    params: &Params,
    seed: u64,
) -> Result<(Plan, Stats), PlanFailure> {
    plan_within(scenario, algo, params, seed, &mut || true)
}

/// [`plan`], asking `keep_going` between steps (every few tree samples, every constraint-tree
/// node) and ending with [`PlanFailure::Stopped`] when it says no. The planners never read a
/// clock; this is how a driver's time limit reaches them.
pub fn plan_within(
    scenario: &Scenario,
    algo: &ContinuousAlgo,
    params: &Params,
    seed: u64,
    keep_going: &mut dyn FnMut() -> bool,
) -> Result<(Plan, Stats), PlanFailure> {
    let Some(choice) = algo.stage_choice() else {
        let mut alone = alone_search(scenario, algo, params, seed)?;
        // Samples are cheap: ask every few dozen.
        return drive(&mut alone, 64, keep_going).ok_or(PlanFailure::Stopped)?;
    };
    let mut cbs = cbs_search(scenario, &choice, params, seed)?;
    // A constraint-tree node replans a robot: ask before each one.
    let outcome = drive(&mut cbs, 1, keep_going).ok_or(PlanFailure::Stopped)?;
    cbs_result(scenario, &cbs, outcome)
}

/// The search of a planner that plans each robot on its own (`rrt`, `rrt-star`: any
/// `algo` without a stage choice), for drivers that step it (the playground's comparator).
pub fn alone_search(
    scenario: &Scenario,
    algo: &ContinuousAlgo,
    params: &Params,
    seed: u64,
) -> Result<PlanAlone, PlanFailure> {
    check_inputs(scenario, params)?;
    let ws = Arc::new(Workspace::new(&scenario.grid, params.radius));
    let tree_algo = if *algo == ContinuousAlgo::Rrt {
        TreeAlgo::Rrt
    } else {
        TreeAlgo::RrtStar
    };
    Ok(PlanAlone::new(
        scenario,
        ws,
        tree_algo,
        params,
        seed,
        algo.name(),
    ))
}

/// The plan and figures of a finished continuous CBS search `cbs` of `scenario` (its
/// `outcome`), or why there is none: what [`plan`] returns for the CBS planners, for drivers
/// that step the search themselves (the playground's comparator).
pub fn cbs_result(
    scenario: &Scenario,
    cbs: &Ccbs,
    outcome: Result<CbsSolution, CbsFailure>,
) -> Result<(Plan, Stats), PlanFailure> {
    let solution = outcome.map_err(|failure| PlanFailure::Cbs {
        failure,
        names: agent_names(scenario),
    })?;
    let mut stats = Stats {
        samples: cbs.totals().samples,
        nodes: cbs.totals().nodes,
        cbs_nodes: cbs.nodes().len() as u32,
        trees: cbs.trees(),
        ..Stats::default()
    };
    let motions = solution.motions();
    for m in &motions {
        stats.path_length += geometry::polyline_length(m);
        stats.turning += geometry::total_turning(m);
    }
    Ok((plan_from_motions(scenario, &motions), stats))
}

/// Every problem of the scenario and the settings, or none.
fn check_inputs(scenario: &Scenario, params: &Params) -> Result<(), PlanFailure> {
    let mut problems = scenario.validate();
    problems.extend(params.check());
    if problems.is_empty() {
        Ok(())
    } else {
        Err(PlanFailure::Invalid(problems))
    }
}

/// Robot names in scenario order, for messages.
pub fn agent_names(scenario: &Scenario) -> Vec<String> {
    scenario.agents.iter().map(|a| a.name.to_string()).collect()
}

/// The continuous-time CBS (CCBS) search of `scenario` with the per-stage planners
/// `choice`, ready to step: [`plan`] runs it to the end, the playground one constraint-tree
/// node at a time (or one low-level search at a time, [`Ccbs::advance`]).
pub fn cbs_search(
    scenario: &Scenario,
    choice: &StageChoice,
    params: &Params,
    seed: u64,
) -> Result<Ccbs, PlanFailure> {
    check_inputs(scenario, params)?;
    let ws = Arc::new(Workspace::new(&scenario.grid, params.radius));
    let planners = choice
        .resolve(scenario)
        .map_err(|m| PlanFailure::Invalid(vec![Problem::new("stages", m)]))?;
    let stops = (0..scenario.agents.len())
        .map(|i| agent_stops(scenario, i))
        .collect();
    Ok(Ccbs::new(CcbsSetup {
        tree_params: params.tree_params(&ws),
        ws,
        stops,
        planners,
        grid_moves: params.grid_moves,
        speed: params.speed,
        seed,
        node_limit: params.cbs_node_limit,
        options: params.ccbs,
    }))
}

/// The stops of agent `i` as points: start, fetch points, goal.
pub fn agent_stops(scenario: &Scenario, i: usize) -> Vec<Point> {
    scenario.agents[i]
        .stops()
        .map(Workspace::cell_centre)
        .collect()
}

/// Steps `stepper` to its end, asking `keep_going` every `steps` steps; `None` if it said no.
fn drive<S: Stepper>(
    stepper: &mut S,
    steps: u64,
    keep_going: &mut dyn FnMut() -> bool,
) -> Option<S::Outcome> {
    loop {
        if let Some(outcome) = stepper.run_steps(steps) {
            return Some(outcome);
        }
        if !keep_going() {
            return None;
        }
    }
}

/// One polyline through all stages (each stage starts where the previous one ended).
pub fn join_stages(stages: &[Vec<Point>]) -> Vec<Point> {
    let mut path: Vec<Point> = Vec::new();
    for s in stages {
        let skip = usize::from(!path.is_empty());
        path.extend(s.iter().skip(skip));
    }
    path
}

/// A continuous plan with one waypoint per time step per robot.
pub fn plan_from_motions(scenario: &Scenario, motions: &[Vec<Point>]) -> Plan {
    let agents = scenario
        .agents
        .iter()
        .zip(motions)
        .map(|(a, m)| AgentPlan {
            name: a.name.clone(),
            waypoints: m
                .iter()
                .enumerate()
                .map(|(t, p)| Waypoint {
                    t: t as u32,
                    x: p.x,
                    y: p.y,
                })
                .collect(),
        })
        .collect();
    Plan {
        coords: Coords::Continuous,
        agents,
    }
}

#[cfg(test)]
pub(crate) mod test_support;
#[cfg(test)]
mod tests;
