//! The RRT panel's state: the core's [`TaskSearch`] for one robot (one tree per stage,
//! chained), stepped one sample at a time, plus the little the views need on top of it:
//! recently rewired edges (highlighted for a few frames), the best cost of each stage as it
//! improves (the cost-versus-iterations plot) and the time spent in the core per sample.
//! A thin layer: the tree, the paths and the costs are the core's own.

use crate::frame_budget::{run_slice, Flow};
use planlab::continuous::geometry::Point;
use planlab::continuous::task::{StageFailure, StagePaths, TaskSearch};
use planlab::continuous::tree::{derive_seed, Extension, TreeAlgo};
use planlab::continuous::workspace::Workspace;
use planlab::continuous::{agent_stops, default_gamma, visibility, Params};
use planlab::scenario::{Problem, Scenario};
use planlab::stepper::{Step, Stepper};
use std::collections::VecDeque;
use std::sync::Arc;

/// How many frames (or Step presses) a rewired edge stays highlighted.
pub const REWIRE_HIGHLIGHT_FRAMES: u64 = 12;
/// Most rewired edges kept highlighted at once, so a fast play does not draw thousands.
const MAX_HIGHLIGHTED_REWIRES: usize = 300;

/// Everything the user can set in the panel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    pub algo: TreeAlgo,
    /// Which robot's task is grown (index into the scenario's agents).
    pub agent: usize,
    /// Robot radius, step size, goal bias, γ (None: γ* from the map) and samples per stage.
    pub params: Params,
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            algo: TreeAlgo::RrtStar,
            agent: 0,
            params: Params::default(),
            seed: 1,
        }
    }
}

/// An edge that RRT* just moved: `node` hung under `old_parent`, now under `new_parent`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RewiredEdge {
    pub node: Point,
    pub old_parent: Point,
    pub new_parent: Point,
    /// The frame it happened in.
    pub frame: u64,
}

/// One improvement of a stage's best path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostPoint {
    pub stage: usize,
    /// Samples of that stage drawn when the cost was reached.
    pub samples: u32,
    pub cost: f64,
}

/// The last sample and what became of it, for the marker on the tree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LastSample {
    pub sample: Point,
    pub added: bool,
}

pub struct RrtSession {
    pub settings: Settings,
    ws: Arc<Workspace>,
    search: TaskSearch,
    /// Exact shortest length of each stage (visibility graph), the plot's floor line.
    optimal: Vec<Option<f64>>,
    costs: Vec<CostPoint>,
    rewires: VecDeque<RewiredEdge>,
    last: Option<LastSample>,
    outcome: Option<Result<StagePaths, StageFailure>>,
    frame: u64,
    samples: u64,
    core_ms: f64,
}

impl RrtSession {
    /// A fresh search for `settings.agent` of `scenario`, seeded as `planlab plan` seeds
    /// that robot (so the panel grows the same tree as the command line). Every problem with
    /// the scenario or the settings, named, when there is nothing to grow.
    pub fn new(scenario: &Scenario, settings: Settings) -> Result<RrtSession, Vec<Problem>> {
        let mut problems = scenario.validate();
        problems.extend(settings.params.check());
        if settings.agent >= scenario.agents.len() {
            problems.push(Problem::new(
                "robot",
                format!(
                    "robot number {} does not exist: the scenario has {}",
                    settings.agent + 1,
                    scenario.agents.len()
                ),
            ));
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        let ws = Arc::new(Workspace::new(&scenario.grid, settings.params.radius));
        let stops = agent_stops(scenario, settings.agent);
        let optimal = stops
            .windows(2)
            .map(|w| visibility::shortest_path(&ws, w[0], w[1]).map(|(len, _)| len))
            .collect();
        let search = TaskSearch::new(
            ws.clone(),
            settings.algo,
            settings.params.tree_params(&ws),
            &stops,
            derive_seed(settings.seed, &[settings.agent as u64, 0]),
        );
        Ok(RrtSession {
            settings,
            ws,
            search,
            optimal,
            costs: Vec::new(),
            rewires: VecDeque::new(),
            last: None,
            outcome: None,
            frame: 0,
            samples: 0,
            core_ms: 0.0,
        })
    }

    /// γ* of this map and radius, shown when γ is left to the map.
    pub fn default_gamma(&self) -> f64 {
        default_gamma(&self.ws)
    }

    pub fn workspace(&self) -> &Workspace {
        &self.ws
    }

    pub fn search(&self) -> &TaskSearch {
        &self.search
    }

    pub fn optimal(&self) -> &[Option<f64>] {
        &self.optimal
    }

    pub fn costs(&self) -> &[CostPoint] {
        &self.costs
    }

    pub fn last_sample(&self) -> Option<LastSample> {
        self.last
    }

    pub fn outcome(&self) -> Option<&Result<StagePaths, StageFailure>> {
        self.outcome.as_ref()
    }

    pub fn is_finished(&self) -> bool {
        self.outcome.is_some()
    }

    /// Samples drawn over all stages.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Milliseconds spent sampling per 10 000 samples so far. Early samples cost more (the
    /// spatial index is nearly empty, so nearest queries search far), so this starts above
    /// the steady rate the timing button measures.
    pub fn ms_per_10k(&self) -> Option<f64> {
        (self.samples > 0).then(|| self.core_ms * 10_000.0 / self.samples as f64)
    }

    /// Rewired edges of the last few frames, oldest first; none once the search is over
    /// (no more frames come to fade them).
    pub fn recent_rewires(&self) -> impl Iterator<Item = &RewiredEdge> {
        let frame = self.frame;
        let live = !self.is_finished();
        self.rewires
            .iter()
            .filter(move |r| live && frame - r.frame < REWIRE_HIGHLIGHT_FRAMES)
    }

    /// The best path of every stage found so far, joined (stops in order).
    pub fn best_paths(&self) -> Vec<Vec<Point>> {
        self.search
            .stages()
            .iter()
            .filter_map(|s| s.best_path())
            .collect()
    }

    /// Runs one frame: up to `max_samples` samples, stopping early once `budget_ms` has been
    /// spent (read from `now_ms`, every few samples) or the search is finished. Returns the
    /// samples drawn.
    pub fn run_frame(
        &mut self,
        max_samples: u64,
        budget_ms: f64,
        now_ms: &mut dyn FnMut() -> f64,
    ) -> u64 {
        // A clock read costs about as much as a sample; look at it every 32 samples.
        const SAMPLES_PER_CLOCK_READ: u64 = 32;
        self.frame += 1;
        let mut done = 0;
        if max_samples > 0 && !self.is_finished() {
            let slice = run_slice(u64::MAX, budget_ms, now_ms, || {
                for _ in 0..SAMPLES_PER_CLOCK_READ.min(max_samples - done) {
                    if !self.sample_once() {
                        return Flow::Stop;
                    }
                    done += 1;
                }
                if done < max_samples {
                    Flow::More
                } else {
                    Flow::Stop
                }
            });
            self.core_ms += slice.elapsed_ms;
        }
        self.forget_old_rewires();
        done
    }

    /// One sample; false once the search has finished.
    fn sample_once(&mut self) -> bool {
        match self.search.step() {
            Step::Finished(outcome) => {
                self.outcome = Some(outcome);
                false
            }
            Step::Working(e) => {
                self.samples += 1;
                let stage = &self.search.stages()[e.stage];
                let tree = stage.tree();
                self.last = Some(LastSample {
                    sample: e.event.sample,
                    added: matches!(e.event.extension, Extension::Added { .. }),
                });
                for r in &e.event.rewired {
                    if self.rewires.len() == MAX_HIGHLIGHTED_REWIRES {
                        self.rewires.pop_front();
                    }
                    self.rewires.push_back(RewiredEdge {
                        node: tree.node(r.node).point,
                        old_parent: tree.node(r.old_parent).point,
                        new_parent: tree.node(r.new_parent).point,
                        frame: self.frame,
                    });
                }
                if let Some(cost) = e.event.improved_best {
                    self.costs.push(CostPoint {
                        stage: e.stage,
                        samples: stage.samples_done(),
                        cost,
                    });
                }
                true
            }
        }
    }

    fn forget_old_rewires(&mut self) {
        while self
            .rewires
            .front()
            .is_some_and(|r| self.frame - r.frame >= REWIRE_HIGHLIGHT_FRAMES)
        {
            self.rewires.pop_front();
        }
    }
}
