//! RRT or RRT* for each robot on its own, as a stepper: one tree sample per step, robot
//! after robot (each through its fetch points to its goal, stage by stage), then one step
//! that checks no two of the robots, driven at the nominal speed, come within two radii.
//! Nothing coordinates them, so that check is where this planner fails; the CBS planners
//! (`ccbs`) plan them together. [`super::plan`] runs it to the end for `--algo rrt` and
//! `--algo rrt-star`; the playground's comparator steps it under its frame budget.

use super::geometry::{self, Point};
use super::motion;
use super::task::TaskSearch;
use super::tree::{derive_seed, TreeAlgo, TreeParams};
use super::workspace::Workspace;
use super::{agent_stops, join_stages, plan_from_motions, PlanFailure, Stats};
use crate::plan::Plan;
use crate::scenario::Scenario;
use crate::stepper::{Step, Stepper};
use std::sync::Arc;

/// Each robot's own tree search, one after another; see the module page.
pub struct PlanAlone {
    scenario: Scenario,
    ws: Arc<Workspace>,
    algo: TreeAlgo,
    tree_params: TreeParams,
    /// Cells per time step, for the timed motions the final check compares.
    speed: f64,
    radius: f64,
    seed: u64,
    /// `rrt` or `rrt-star`, for the collision message.
    name: &'static str,
    /// The robot being planned, and its search.
    robot: usize,
    search: Option<TaskSearch>,
    stats: Stats,
    /// The timed motions of the robots planned so far.
    motions: Vec<Vec<Point>>,
    outcome: Option<Result<(Plan, Stats), PlanFailure>>,
}

impl PlanAlone {
    /// The search of `scenario` (whose inputs the caller has checked) in workspace `ws`.
    pub fn new(
        scenario: &Scenario,
        ws: Arc<Workspace>,
        algo: TreeAlgo,
        params: &super::Params,
        seed: u64,
        name: &'static str,
    ) -> PlanAlone {
        let mut alone = PlanAlone {
            scenario: scenario.clone(),
            tree_params: params.tree_params(&ws),
            ws,
            algo,
            speed: params.speed,
            radius: params.radius,
            seed,
            name,
            robot: 0,
            search: None,
            stats: Stats::default(),
            motions: Vec::new(),
            outcome: None,
        };
        alone.search = alone.search_of(0);
        alone
    }

    /// Robot `i`'s search, or `None` past the last robot.
    fn search_of(&self, i: usize) -> Option<TaskSearch> {
        (i < self.scenario.agents.len()).then(|| {
            TaskSearch::new(
                self.ws.clone(),
                self.algo,
                self.tree_params,
                &agent_stops(&self.scenario, i),
                derive_seed(self.seed, &[i as u64, 0]),
            )
        })
    }

    /// Counts robot `self.robot`'s trees and keeps its motion, or says why it has no path.
    fn finish_robot(
        &mut self,
        search: &TaskSearch,
        paths: Result<Vec<Vec<Point>>, super::task::StageFailure>,
    ) -> Result<(), PlanFailure> {
        let i = self.robot;
        for (k, s) in search.stages().iter().enumerate() {
            self.stats.samples += s.samples_done() as u64;
            self.stats.nodes += s.tree().len() as u64;
            self.stats.trees.push(super::TreeSnapshot {
                agent: i,
                stage: k,
                edges: s.tree().edges().collect(),
            });
        }
        let paths = paths.map_err(|failure| PlanFailure::NoPath {
            agent: self.scenario.agents[i].name.to_string(),
            failure,
        })?;
        let path = join_stages(&paths);
        self.stats.path_length += geometry::polyline_length(&path);
        self.stats.turning += geometry::total_turning(&path);
        self.motions
            .push(motion::timed_positions(&path, self.speed));
        Ok(())
    }

    /// The plan, unless two robots come within two radii of each other.
    fn check_pairs(&self) -> Result<(Plan, Stats), PlanFailure> {
        let min_dist = 2.0 * self.radius;
        for a in 0..self.motions.len() {
            for b in a + 1..self.motions.len() {
                if let Some((t, distance)) =
                    motion::first_close_approach(&self.motions[a], &self.motions[b], min_dist)
                {
                    return Err(PlanFailure::Collision {
                        a: self.scenario.agents[a].name.to_string(),
                        b: self.scenario.agents[b].name.to_string(),
                        t,
                        distance,
                        algo: self.name,
                    });
                }
            }
        }
        Ok((
            plan_from_motions(&self.scenario, &self.motions),
            self.stats.clone(),
        ))
    }
}

impl Stepper for PlanAlone {
    type Event = ();
    type Outcome = Result<(Plan, Stats), PlanFailure>;

    fn step(&mut self) -> Step<(), Self::Outcome> {
        if let Some(outcome) = &self.outcome {
            return Step::Finished(outcome.clone());
        }
        let Some(mut search) = self.search.take() else {
            let outcome = self.check_pairs();
            self.outcome = Some(outcome.clone());
            return Step::Finished(outcome);
        };
        match search.step() {
            Step::Working(_) => self.search = Some(search),
            Step::Finished(paths) => {
                if let Err(failure) = self.finish_robot(&search, paths) {
                    self.outcome = Some(Err(failure.clone()));
                    return Step::Finished(Err(failure));
                }
                self.robot += 1;
                self.search = self.search_of(self.robot);
            }
        }
        Step::Working(())
    }
}
