//! Conflict-based search (Sharon et al. 2015), optimal in sum of costs, over vertex and edge
//! (swap) conflicts, with finished robots parked on their goals. The improvements, each
//! switchable: conflict prioritisation by MDDs (cardinal, then semi-cardinal), bypassing
//! (Boyarski et al. 2015) and the CG / WDG admissible heuristics (see
//! [`crate::search::heuristic`]). The same core, with another `Frontier` (in `core.rs`) and a focal
//! low level, is bounded-suboptimal EECBS ([`crate::search::eecbs`]).
//!
//! One step expands one constraint-tree node. The whole tree is kept, so a view can show any
//! node's paths and how it came about; a node stores only the paths it replanned
//! (`tree.rs`), the rest are its ancestors'.
//!
//! The environment contract, as libMultiRobotPlanning's `cbs.hpp` lists what CBS needs of
//! its environment, and where planlab provides each:
//!
//! | cbs.hpp environment             | planlab                                              |
//! |---------------------------------|------------------------------------------------------|
//! | `setLowLevelContext(agent, constraints)` | the constraints of a node, `ConstraintTree::constraints_of` (`tree.rs`) |
//! | `admissibleHeuristic(state)`    | exact remaining distance through the fetch points, [`crate::search::distance::AgentTask::remaining`] |
//! | `isSolution(state)`             | final stage, on the goal, no later ban on the goal ([`crate::search::constraints::ConstraintTable::may_finish_at`]) |
//! | `getNeighbors(state)`           | wait or the four free neighbours, minus banned moves ([`crate::search::space_time_astar`]) |
//! | `getFirstConflict(solution)`    | every conflict, sorted (`conflict.rs`); the one split on is chosen by class |
//! | `createConstraintsFromConflict` | [`Conflict`]'s two resolutions, one constraint per robot |
//! | `onExpandHighLevelNode` / `onExpandLowLevelNode` | the statistics' expansion counters and the stepper's events |

mod choose;
mod conflict;
pub(crate) mod core;
mod corridor;
mod memo;
mod narration;
mod rectangle;
pub(crate) mod tree;
mod view;

pub use conflict::{Conflict, ConflictClass, ConflictKind};
pub use view::{BanView, CbsEvent, ChildView, ConflictView, NodeView};

use self::core::{CbsCore, Chosen, CoreStep, Frontier, RootFailure};
use self::tree::ConstraintTree;
use super::distance::SearchInstance;
use super::heuristic::Heuristic;
use super::outcome::{Outcome, Solution, Statistics};
use super::space_time_astar::SpaceTimeAstar;
use crate::grid::Cell;
use crate::stepper::{Step, Stepper};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::rc::Rc;

/// The CBS node limit both the command line (`--max-nodes`) and the playground start with:
/// enough for every benchmark instance the reference solver solved.
pub const DEFAULT_MAX_NODES: u64 = 1_000_000;

/// The improvements CBS (and EECBS) may use, each switchable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct CbsOptions {
    /// Choose cardinal conflicts first, then semi-cardinal (needs MDDs).
    pub prioritize_conflicts: bool,
    /// Adopt a child's path instead of splitting when it is as good and conflicts less.
    pub bypass: bool,
    /// Which admissible high-level heuristic raises the nodes' lower bounds (none, CG or WDG).
    pub heuristic: Heuristic,
    /// Target reasoning: a robot met on its goal after it arrived is split on as "it
    /// finishes later" / "the other keeps off that goal from then on".
    pub target_reasoning: bool,
    /// Rectangle reasoning (RM, with MDDs): two robots crossing an open area Manhattan-
    /// optimally are split once with a barrier each, instead of once per cell they could meet.
    pub rectangle_reasoning: bool,
    /// Corridor reasoning: two robots meeting head-on in a corridor are split once on who
    /// gets through first, instead of once per time step.
    pub corridor_reasoning: bool,
    /// Pseudo-corridor reasoning (with MDDs; part of CBSH2-RTC's default corridor strategy):
    /// two robots meeting head-on anywhere, each on the only cells its shortest paths allow,
    /// are split once as if in a corridor of length 1.
    pub pseudo_corridor_reasoning: bool,
    /// Shared target reasoning (as CBSH2-RTC's target split, whose length constraint on the
    /// parked robot binds every other robot): a target split's "keep off the goal from then
    /// on" child bans every robot that crosses the goal by then, not only the conflict's.
    /// Off when absent from saved settings (they predate it).
    #[serde(default)]
    pub shared_target_reasoning: bool,
    /// Stop after expanding this many nodes.
    pub max_nodes: u64,
}

impl Default for CbsOptions {
    /// [`CbsOptions::all_improvements`] but for pseudo-corridor and shared target reasoning:
    /// the library's and the playground's default, which the examples' plans come from. With
    /// pseudo-corridors, two_rooms_one_door gets another optimal plan, a train one cell
    /// apart that the pybullet-student follower does not keep clear (presets_contact_free),
    /// so the plans stay as they were until the follower's clearance is looked at; shared
    /// target reasoning is off for the same reason (it too changes which optimal plan is
    /// found).
    fn default() -> Self {
        CbsOptions {
            pseudo_corridor_reasoning: false,
            shared_target_reasoning: false,
            ..CbsOptions::all_improvements()
        }
    }
}

impl CbsOptions {
    /// Every improvement on (CBSH2-RTC's default strategy): what the command line runs
    /// unless a `--no-…` switch turns one off, the playground's "All improvements" and its
    /// in-page benchmark.
    pub fn all_improvements() -> Self {
        CbsOptions {
            prioritize_conflicts: true,
            bypass: true,
            heuristic: Heuristic::Wdg,
            target_reasoning: true,
            rectangle_reasoning: true,
            corridor_reasoning: true,
            pseudo_corridor_reasoning: true,
            shared_target_reasoning: true,
            max_nodes: DEFAULT_MAX_NODES,
        }
    }

    /// CBS as Sharon et al. published it (2015): the first conflict found is split on, no
    /// bypass, no heuristic, no target, rectangle, corridor, pseudo-corridor or shared target
    /// reasoning. Its constraint tree is the one lectures draw; the node limit stays the
    /// default.
    pub fn classic() -> Self {
        CbsOptions {
            prioritize_conflicts: false,
            bypass: false,
            heuristic: Heuristic::None,
            target_reasoning: false,
            rectangle_reasoning: false,
            corridor_reasoning: false,
            pseudo_corridor_reasoning: false,
            shared_target_reasoning: false,
            max_nodes: DEFAULT_MAX_NODES,
        }
    }
}

/// Optimal CBS's open list: least lower bound f, then fewest conflicts, then oldest. A node
/// whose h is not computed yet gets it when first taken, and is put back (as CBSH2-RTC does).
#[derive(Default)]
pub(crate) struct BestFirst {
    open: BinaryHeap<Reverse<(u64, usize, u32)>>,
}

impl Frontier for BestFirst {
    fn push(&mut self, tree: &ConstraintTree, id: u32) {
        let n = tree.node(id);
        self.open
            .push(Reverse((n.lower_bound(), n.conflict_count(), id)));
    }

    fn pop(&mut self, tree: &ConstraintTree) -> Option<Chosen> {
        let Reverse((_, _, id)) = self.open.pop()?;
        Some(Chosen {
            id,
            needs_h: !tree.node(id).h_computed,
            may_bypass: true,
        })
    }

    fn lower_bound(&self, _tree: &ConstraintTree) -> u64 {
        self.open.peek().map_or(0, |Reverse((f, _, _))| *f)
    }
}

/// CBS as a stepper over a whole instance (EECBS is this with its own frontier).
pub struct Cbs {
    core: CbsCore,
    outcome: Option<Outcome>,
    /// The node whose paths are the solution, once solved.
    solution_node: Option<u32>,
    /// What to suggest when the node budget runs out.
    budget_hint: &'static str,
    /// Whether the plan's statistics carry the proven lower bound (bounded-suboptimal).
    reports_bound: bool,
}

impl Cbs {
    /// A CBS search over `instance`, with nothing expanded yet; the first step plans the root.
    pub fn new(instance: Rc<SearchInstance>, options: CbsOptions) -> Cbs {
        Cbs::with_frontier(
            instance,
            options,
            1.0,
            Box::new(BestFirst::default()),
            "try the bounded-suboptimal mode (eecbs) or prioritised planning",
            false,
        )
    }

    /// A search over every robot of `instance`, choosing nodes by `frontier`, its low level
    /// within `suboptimality` of the shortest paths.
    pub(crate) fn with_frontier(
        instance: Rc<SearchInstance>,
        options: CbsOptions,
        suboptimality: f64,
        frontier: Box<dyn Frontier>,
        budget_hint: &'static str,
        reports_bound: bool,
    ) -> Cbs {
        let n = instance.tasks.len();
        Cbs {
            core: CbsCore::new(
                instance,
                (0..n).collect(),
                vec![Vec::new(); n],
                options,
                suboptimality,
                frontier,
            ),
            outcome: None,
            solution_node: None,
            budget_hint,
            reports_bound,
        }
    }

    /// How many constraint-tree nodes have been made so far, the root included.
    pub fn node_count(&self) -> usize {
        self.core.tree.len()
    }

    /// Node `id` as the views show it, or `None` if no such node has been made yet.
    pub fn node(&self, id: u32) -> Option<NodeView> {
        (id < self.core.tree.len() as u32).then(|| self.view(id))
    }

    /// Every robot's path at node `id` (each ends where the robot stays).
    pub fn node_paths(&self, id: u32) -> Option<Vec<Vec<Cell>>> {
        if id as usize >= self.core.tree.len() {
            return None;
        }
        let paths = self.core.tree.paths(id, self.core.agents.len());
        Some(
            paths
                .iter()
                .map(|p| self.core.instance.cells(&p.cells))
                .collect(),
        )
    }

    /// The low-level search that made node `id`: the robot its constraint is on (a shared
    /// target split's child replans others under the same constraint too), and a fresh
    /// space-time A* for that robot under the node's constraints, avoiding the parent's other
    /// paths, as the search ran it (so it finds the path the node was made with; a later
    /// bypass at the node may have swapped that path for another). `None` for the root (it
    /// replanned no single robot) and for ids not in the tree.
    pub fn node_search(&self, id: u32) -> Option<(usize, SpaceTimeAstar)> {
        let tree = &self.core.tree;
        let node = tree.nodes.get(id as usize)?;
        let ((agent, _), parent) = node.constraint.zip(node.parent)?;
        let others = tree.paths(parent, self.core.agents.len());
        let instance = &self.core.instance;
        let search = SpaceTimeAstar::avoiding_within(
            instance.grid.clone(),
            &instance.tasks[self.core.agents[agent]],
            &tree.constraints_of(id, agent, &self.core.base[agent]),
            others
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != agent)
                .map(|(_, p)| p.cells.as_slice()),
            self.core.suboptimality,
        );
        Some((agent, search))
    }

    /// The node whose paths are the solution, once one is found.
    pub fn solution_node(&self) -> Option<u32> {
        self.solution_node
    }

    /// The work counters so far.
    pub fn statistics(&self) -> &Statistics {
        &self.core.statistics
    }

    /// No solution costs less than this (so far).
    pub fn lower_bound(&self) -> u64 {
        self.core.frontier.lower_bound(&self.core.tree)
    }

    /// The nodes the frontier would choose among first, best first (EECBS's focal list;
    /// empty for optimal CBS).
    pub fn focal_nodes(&self) -> Vec<u32> {
        self.core.frontier.focal(&self.core.tree)
    }

    fn view(&self, id: u32) -> NodeView {
        view::node_view(&self.core.instance.grid, &self.core.tree, id)
    }

    fn finish(&mut self, outcome: Outcome) -> Step<CbsEvent, Outcome> {
        self.outcome = Some(outcome.clone());
        Step::Finished(outcome)
    }

    fn solved(&mut self, id: u32) -> Step<CbsEvent, Outcome> {
        self.solution_node = Some(id);
        let paths: Vec<Vec<u32>> = self
            .core
            .tree
            .paths(id, self.core.agents.len())
            .iter()
            .map(|p| p.cells.clone())
            .collect();
        let mut statistics = self.core.statistics.clone();
        if self.reports_bound {
            // The bound proven when the solution was chosen (never above its cost).
            let cost = self.core.tree.node(id).cost;
            statistics.lower_bound = Some(self.lower_bound().min(cost));
        }
        let solution = Solution::new(&self.core.instance, &paths, statistics);
        self.finish(Outcome::Solved(solution))
    }
}

impl Stepper for Cbs {
    type Event = CbsEvent;
    type Outcome = Outcome;

    fn step(&mut self) -> Step<CbsEvent, Outcome> {
        if let Some(o) = &self.outcome {
            return Step::Finished(o.clone());
        }
        if self.core.tree.len() == 0 {
            return match self.core.root(None) {
                Ok(()) => Step::Working(CbsEvent::Root(self.view(0))),
                Err(RootFailure::NoPath(agent)) => {
                    let name = &self.core.instance.names[agent];
                    self.finish(Outcome::Unsolvable(format!(
                        "robot {name} has no path to its goal"
                    )))
                }
                Err(RootFailure::OverBudget(agent, too_big)) => {
                    let name = &self.core.instance.names[agent];
                    let lower_bound = self.core.instance.lower_bound();
                    self.finish(Outcome::BudgetExhausted {
                        message: format!("planning robot {name} for the root: {too_big}"),
                        lower_bound,
                    })
                }
            };
        }
        let step = self.core.expand();
        let g = &self.core.instance.grid;
        match step {
            CoreStep::Split {
                node,
                conflict,
                class,
                children,
            } => {
                let children = children
                    .into_iter()
                    .map(|c| ChildView {
                        agent: c.agent,
                        constraint: view::ban(g, c.constraint),
                        node: c.node.map(|id| (id, self.core.tree.node(id).cost)),
                    })
                    .collect();
                Step::Working(CbsEvent::Split {
                    node: self.view(node),
                    conflict: view::conflict_view(g, conflict, class),
                    children,
                })
            }
            CoreStep::Bypass {
                node,
                conflict,
                agent,
            } => Step::Working(CbsEvent::Bypass {
                node: self.view(node),
                conflict: view::conflict_view(g, conflict, None),
                agent,
            }),
            CoreStep::Solved(id) => self.solved(id),
            CoreStep::Exhausted => self.finish(Outcome::Unsolvable(
                "no conflict-free plan exists: every way of resolving the conflicts was ruled out"
                    .into(),
            )),
            CoreStep::OutOfNodes => {
                let n = self.core.options.max_nodes;
                let bound = self.lower_bound();
                let hint = self.budget_hint;
                self.finish(Outcome::BudgetExhausted {
                    message: format!(
                        "no solution within {n} nodes (any solution costs at least {bound}) \
                         — {hint}"
                    ),
                    lower_bound: bound,
                })
            }
            CoreStep::OverBudget(too_big) => {
                let lower_bound = self.lower_bound();
                self.finish(Outcome::BudgetExhausted {
                    message: format!("{too_big} (any solution costs at least {lower_bound})"),
                    lower_bound,
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::read_scenario;
    use crate::stepper::Stepper;

    /// 16 robots on 8 × 8: 386 nodes, thousands of conflicts classified.
    fn crowded() -> Rc<SearchInstance> {
        let yaml = include_str!(
            "../../../../tests/fixtures/benchmark/8x8_obst12/map_8by8_obst12_agents16_ex9.yaml"
        );
        Rc::new(SearchInstance::new(&read_scenario(yaml).unwrap()).unwrap())
    }

    /// Split and MDD memos that may hold almost nothing are started afresh whenever they
    /// fill, and the search is the same: the memos only save time.
    #[test]
    fn memos_started_afresh_when_full_change_nothing_but_their_size() {
        let options = CbsOptions::all_improvements();
        let mut roomy = Cbs::new(crowded(), options);
        let mut cramped = Cbs::new(crowded(), options);
        cramped.core.splits.set_limit(0);
        cramped.core.mdds.set_limit(0);
        let (a, b) = (roomy.run_to_end(), cramped.run_to_end());
        let (Outcome::Solved(a), Outcome::Solved(b)) = (&a, &b) else {
            panic!("{a:?} / {b:?}");
        };
        assert_eq!(a.plan, b.plan);
        assert_eq!(
            a.statistics.high_level_expanded,
            b.statistics.high_level_expanded
        );
        assert!(
            roomy.core.splits.len() > 1000,
            "{}",
            roomy.core.splits.len()
        );
        assert!(
            cramped.core.splits.len() < 8,
            "{}",
            cramped.core.splits.len()
        );
        assert!(roomy.core.mdds.len() > 100, "{}", roomy.core.mdds.len());
        assert!(cramped.core.mdds.len() < 8, "{}", cramped.core.mdds.len());
    }
}
