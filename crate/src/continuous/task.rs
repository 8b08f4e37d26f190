//! One robot's whole task with a tree planner: one tree per stage (start → first fetch
//! point → … → goal), grown one after the other. A [`Stepper`]: one step is one sample of the
//! current stage's tree.

use super::geometry::Point;
use super::tree::{derive_seed, StageSearch, TreeAlgo, TreeEvent, TreeParams};
use super::workspace::Workspace;
use crate::stepper::{Step, Stepper};
use serde::Serialize;
use std::sync::Arc;

/// A stage's tree ran out of samples without reaching its goal.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StageFailure {
    /// Which stage failed, from 0 (the way to the first stop).
    pub stage: usize,
    /// Where the stage started, in grid units.
    pub from: Point,
    /// The stop it had to reach, in grid units.
    pub to: Point,
    /// Samples drawn before giving up (the stage's budget).
    pub samples: u32,
    /// Nodes the tree had when it gave up.
    pub nodes: usize,
}

/// One sample, and which stage it was for.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaskEvent {
    /// The stage the sample was for, from 0.
    pub stage: usize,
    /// What the sample did to that stage's tree.
    pub event: TreeEvent,
}

/// The path of each stage, in order; each starts where the previous one ended.
pub type StagePaths = Vec<Vec<Point>>;

/// One robot's task planned by a tree planner, stage after stage; one step is one sample.
#[derive(Clone, Debug)]
pub struct TaskSearch {
    stages: Vec<StageSearch>,
    current: usize,
    outcome: Option<Result<StagePaths, StageFailure>>,
}

impl TaskSearch {
    /// `stops` are the points to visit in order (start first); stage k's tree gets its own
    /// seed derived from `seed` and k.
    pub fn new(
        ws: Arc<Workspace>,
        algo: TreeAlgo,
        params: TreeParams,
        stops: &[Point],
        seed: u64,
    ) -> Self {
        let stages = stops
            .windows(2)
            .enumerate()
            .map(|(k, w)| {
                let stage_seed = derive_seed(seed, &[k as u64]);
                StageSearch::new(ws.clone(), algo, params, w[0], w[1], stage_seed)
            })
            .collect();
        TaskSearch {
            stages,
            current: 0,
            outcome: None,
        }
    }

    /// Every stage's search so far (trees for the views).
    pub fn stages(&self) -> &[StageSearch] {
        &self.stages
    }

    /// The stage being grown now, from 0 (equal to the number of stages once done).
    pub fn current_stage(&self) -> usize {
        self.current
    }

    fn finish_stage(&mut self) -> Option<Result<StagePaths, StageFailure>> {
        let s = &self.stages[self.current];
        if s.best_path().is_none() {
            return Some(Err(StageFailure {
                stage: self.current,
                from: s.start(),
                to: s.goal(),
                samples: s.samples_done(),
                nodes: s.tree().len(),
            }));
        }
        self.current += 1;
        (self.current == self.stages.len())
            .then(|| Ok(self.stages.iter().filter_map(|s| s.best_path()).collect()))
    }
}

impl Stepper for TaskSearch {
    type Event = TaskEvent;
    type Outcome = Result<StagePaths, StageFailure>;

    fn step(&mut self) -> Step<TaskEvent, Self::Outcome> {
        loop {
            if let Some(outcome) = &self.outcome {
                return Step::Finished(outcome.clone());
            }
            if self.current == self.stages.len() {
                // No stages at all cannot happen (a task has a start and a goal); treat it as
                // an empty success rather than indexing out of range.
                self.outcome = Some(Ok(Vec::new()));
                continue;
            }
            if self.stages[self.current].is_done() {
                self.outcome = self.finish_stage();
                continue;
            }
            let stage = self.current;
            let event = self.stages[stage].step();
            return Step::Working(TaskEvent { stage, event });
        }
    }
}
