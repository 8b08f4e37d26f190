//! The lab's old way of doing fetch tasks, kept so users can see what it costs: plan stage 1
//! (every robot to its first fetch point) by CBS, then stage 2 (from there to the next stop)
//! by CBS, and so on, and concatenate each robot's stages. Each stage is conflict-free on
//! its own, but a robot starts its next stage as soon as it is done with the last, not when
//! every robot is, so the joined plan can have conflicts at the seams (`planlab check`).

use super::cbs::{Cbs, CbsEvent, CbsOptions};
use super::distance::SearchInstance;
use super::outcome::{Outcome, Solution, Statistics};
use crate::grid::Cell;
use crate::scenario::{Agent, Scenario};
use crate::stepper::{Step, Stepper};
use std::rc::Rc;

/// A CBS event of stage `stage` (0-based).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StagedEvent {
    /// The stage, from 0 (every robot's way to its first stop).
    pub stage: usize,
    /// What CBS did in that stage.
    pub event: CbsEvent,
}

/// Staged CBS as a stepper: one CBS per stage, one constraint-tree node per step.
pub struct StagedCbs {
    scenario: Scenario,
    options: CbsOptions,
    stage_count: usize,
    stage: usize,
    current: Option<Cbs>,
    /// Each robot's joined path so far.
    paths: Vec<Vec<Cell>>,
    statistics: Statistics,
    outcome: Option<Outcome>,
}

impl StagedCbs {
    /// A run of `scenario`, stage by stage, each stage's CBS with `options`.
    pub fn new(scenario: &Scenario, options: CbsOptions) -> StagedCbs {
        let stage_count = scenario
            .agents
            .iter()
            .map(|a| a.fetch.len())
            .max()
            .unwrap_or(0)
            + 1;
        StagedCbs {
            scenario: scenario.clone(),
            options,
            stage_count,
            stage: 0,
            current: None,
            paths: scenario.agents.iter().map(|a| vec![a.start]).collect(),
            statistics: Statistics::default(),
            outcome: None,
        }
    }

    /// Stage `k`'s scenario: each robot from where its previous stage ended to its next stop
    /// (robots with fewer stops wait on their goal).
    fn stage_scenario(&self, k: usize) -> Scenario {
        let agents = self
            .scenario
            .agents
            .iter()
            .zip(&self.paths)
            .map(|(a, p)| {
                let goal = a.fetch.get(k).copied().unwrap_or(a.goal);
                Agent::new(
                    a.name.clone(),
                    *p.last().expect("paths start with the start"),
                    goal,
                )
            })
            .collect();
        Scenario::new(self.scenario.grid.clone(), agents)
    }

    fn finish(&mut self, outcome: Outcome) -> Step<StagedEvent, Outcome> {
        self.outcome = Some(outcome.clone());
        Step::Finished(outcome)
    }
}

impl Stepper for StagedCbs {
    type Event = StagedEvent;
    type Outcome = Outcome;

    fn step(&mut self) -> Step<StagedEvent, Outcome> {
        if let Some(o) = &self.outcome {
            return Step::Finished(o.clone());
        }
        if self.current.is_none() {
            let s = self.stage_scenario(self.stage);
            if let Some(p) = s.validate().first() {
                let k = self.stage + 1;
                return self.finish(Outcome::Unsolvable(format!(
                    "stage {k} cannot be planned on its own: {p}"
                )));
            }
            match SearchInstance::new(&s) {
                Ok(inst) => self.current = Some(Cbs::new(Rc::new(inst), self.options)),
                Err(e) => return self.finish(e.into()),
            }
        }
        let cbs = self.current.as_mut().expect("made above");
        match cbs.step() {
            Step::Working(event) => Step::Working(StagedEvent {
                stage: self.stage,
                event,
            }),
            Step::Finished(Outcome::Solved(sol)) => {
                for (joined, part) in self.paths.iter_mut().zip(&sol.paths) {
                    joined.extend_from_slice(&part[1..]);
                }
                let st = &sol.statistics;
                self.statistics.high_level_expanded += st.high_level_expanded;
                self.statistics.high_level_generated += st.high_level_generated;
                self.statistics.low_level_expanded += st.low_level_expanded;
                self.current = None;
                self.stage += 1;
                if self.stage < self.stage_count {
                    return self.step();
                }
                let grid = crate::search::distance::SearchGrid::new(&self.scenario.grid);
                let paths: Vec<Vec<u32>> = self
                    .paths
                    .iter()
                    .map(|p| p.iter().map(|&c| grid.index(c)).collect())
                    .collect();
                match SearchInstance::new(&self.scenario) {
                    Ok(inst) => {
                        let solution = Solution::new(&inst, &paths, self.statistics.clone());
                        self.finish(Outcome::Solved(solution))
                    }
                    Err(e) => self.finish(e.into()),
                }
            }
            Step::Finished(Outcome::Unsolvable(m)) => {
                let k = self.stage + 1;
                self.finish(Outcome::Unsolvable(format!("stage {k}: {m}")))
            }
            Step::Finished(Outcome::BudgetExhausted {
                message,
                lower_bound,
            }) => {
                let k = self.stage + 1;
                self.finish(Outcome::BudgetExhausted {
                    message: format!("stage {k}: {message}"),
                    lower_bound,
                })
            }
        }
    }
}
