//! The front door to grid planning, for the CLI, the browser and the tests alike: pick an
//! algorithm and its options (the settings value, [`PlannerOptions`]), build a [`Planner`]
//! for a scenario with [`planner`], step it (it is a [`Stepper`] with one event and one
//! outcome type), inspect it while it runs (for CBS and EECBS: the tree, any node's paths,
//! conflict, constraints and low-level search; for space-time A*: its searched cells), and
//! run it to its end. Nothing outside `search/` needs the search internals.
//!
//! ```
//! use planlab::grid::{Cell, Grid};
//! use planlab::scenario::{Agent, Scenario};
//! use planlab::search::planner::{planner, Algorithm, PlannerOptions};
//! use planlab::stepper::Stepper;
//!
//! // Two robots swapping the ends of a corridor with one passing pocket.
//! let mut grid = Grid::new(5, 2).unwrap();
//! for x in [0, 1, 3, 4] {
//!     grid.set_blocked(Cell::new(x, 1), true);
//! }
//! let scenario = Scenario::new(
//!     grid,
//!     vec![
//!         Agent::new(1, Cell::new(0, 0), Cell::new(4, 0)),
//!         Agent::new(2, Cell::new(4, 0), Cell::new(0, 0)),
//!     ],
//! );
//! let mut cbs = planner(&scenario, Algorithm::Cbs, PlannerOptions::default()).unwrap();
//! cbs.step(); // the root: every robot planned alone, so they meet
//! let root = cbs.tree_node(0).unwrap();
//! assert_eq!(root.view.conflicts, 1);
//! let solution = cbs.run_to_end().solution().cloned().expect("one robot waits in the pocket");
//! assert_eq!(solution.statistics.sum_of_costs, 11);
//! // The tree stays open to inspection: the root's conflict, every node's paths.
//! assert!(cbs.tree_node(0).unwrap().conflict.is_some());
//! assert_eq!(cbs.node_paths(0).unwrap().len(), 2);
//! ```

use super::astar::{Astar, AstarEvent};
use super::cbs::{BanView, Cbs, CbsEvent, CbsOptions, ConflictView};
use super::distance::SearchInstance;
use super::eecbs::{Eecbs, Suboptimality};
use super::outcome::{Outcome, Solution, Statistics};
use super::prioritised::{Prioritised, PrioritisedEvent, PrioritisedOptions};
use super::space_time_astar::{SpaceTimeAstar, SpaceTimeEvent};
use super::staged::{StagedCbs, StagedEvent};
use super::watch::{NodeSearch, SearchedCells, TreeNode};
use crate::grid::Cell;
use crate::plan::Plan;
use crate::scenario::{AgentName, Problem, Scenario};
use crate::stepper::{Step, Stepper};
use std::rc::Rc;

/// The grid planners.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Algorithm {
    /// Each robot alone by grid A*; robots ignore each other.
    Astar,
    /// Optimal CBS, all fetch stages planned jointly.
    Cbs,
    /// Bounded-suboptimal EECBS: within a factor w of the optimum.
    Eecbs,
    /// The lab's two-stage way: CBS per stage, concatenated.
    CbsStaged,
    /// Prioritised planning: fast, suboptimal.
    Prioritised,
    /// Space-time A* for a scenario of one robot, one expansion a step, its open and closed
    /// cells kept for a view: the page's way of watching a single search. Not in
    /// [`Algorithm::ALL`], since it refuses more than one robot.
    SpaceTimeAstar,
}

impl Algorithm {
    /// The planners for any number of robots: what `planlab plan --algo` offers.
    pub const ALL: [Algorithm; 5] = [
        Algorithm::Astar,
        Algorithm::Cbs,
        Algorithm::Eecbs,
        Algorithm::CbsStaged,
        Algorithm::Prioritised,
    ];

    /// The name used on the command line and in the page.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Astar => "astar",
            Algorithm::Cbs => "cbs",
            Algorithm::Eecbs => "eecbs",
            Algorithm::CbsStaged => "cbs-staged",
            Algorithm::Prioritised => "prioritised",
            Algorithm::SpaceTimeAstar => "space-time-astar",
        }
    }

    /// Whether the planner's steps grow a constraint tree (CBS and EECBS do).
    pub fn grows_tree(self) -> bool {
        matches!(self, Algorithm::Cbs | Algorithm::Eecbs)
    }

    /// The planner of [`Algorithm::ALL`] with this name.
    pub fn from_name(name: &str) -> Option<Algorithm> {
        Algorithm::ALL.into_iter().find(|a| a.name() == name)
    }

    /// Why this algorithm cannot plan `scenario` (assumed free of problems), if it cannot.
    fn refuses(self, scenario: &Scenario) -> Option<Problem> {
        let robots = scenario.agents.len();
        (self == Algorithm::SpaceTimeAstar && robots != 1).then(|| {
            Problem::new(
                "agents",
                format!("A* plans one robot; this scenario has {robots}: choose CBS"),
            )
        })
    }
}

/// The settings of every grid planner; each algorithm reads its own.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlannerOptions {
    /// For `cbs`, `eecbs` and `cbs-staged`.
    pub cbs: CbsOptions,
    /// For `eecbs`: the plan costs at most this factor times the optimum.
    pub suboptimality: Suboptimality,
    /// For `prioritised`: restarts and their seed.
    pub prioritised: PrioritisedOptions,
}

/// What one step of a [`Planner`] did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlanEvent {
    /// Independent A*: one expansion.
    Astar(AstarEvent),
    /// CBS or EECBS: the root, a split or a bypass.
    Cbs(CbsEvent),
    /// Staged CBS: a CBS event of one stage.
    Staged(StagedEvent),
    /// Prioritised planning: a robot planned or a restart.
    Prioritised(PrioritisedEvent),
    /// Space-time A*: one expansion.
    SpaceTime(SpaceTimeEvent),
}

/// Every reason `algorithm` cannot plan `scenario`: the scenario's problems first (all of
/// them); if it has none, the algorithm's own refusal (space-time A* with several robots).
pub fn problems(scenario: &Scenario, algorithm: Algorithm) -> Vec<Problem> {
    let mut problems = scenario.validate();
    if problems.is_empty() {
        problems.extend(algorithm.refuses(scenario));
    }
    problems
}

/// Why `algorithm` cannot plan `scenario`, in one line for a person (the page shows it under
/// its disabled Run button), or `None` if it can.
pub fn cannot_plan(scenario: &Scenario, algorithm: Algorithm) -> Option<String> {
    if let Some(p) = scenario.validate().first() {
        return Some(format!("fix the problems first: {}", p.message));
    }
    algorithm.refuses(scenario).map(|p| p.message)
}

/// A grid planner being run: a [`Stepper`] that also answers what a view asks of it.
pub struct Planner {
    search: Search,
}

/// The running search, by kind of inspection it offers.
enum Search {
    /// It knew its outcome before doing any work (a robot cut off from a stop, tables too
    /// big for the memory limit).
    Decided(Outcome),
    Astar(Astar),
    /// CBS or EECBS, with the conflict each expanded node was split on.
    Tree {
        cbs: Box<Cbs>,
        split_on: Vec<Option<ConflictView>>,
    },
    Staged(Box<StagedCbs>),
    Prioritised(Box<Prioritised>),
    SpaceTime {
        astar: Box<SpaceTimeAstar>,
        robot: AgentName,
        cells: SearchedCells,
        expanded: u64,
        outcome: Option<Outcome>,
    },
}

/// A planner for `algorithm` on `scenario` with `options`. A scenario with problems (or one
/// the algorithm cannot take) is refused, every problem listed; a robot that cannot reach a
/// stop, or distance maps too big for memory, make a planner whose first step says so.
///
/// ```
/// use planlab::grid::{Cell, Grid};
/// use planlab::scenario::{Agent, Scenario};
/// use planlab::search::planner::{planner, Algorithm, PlannerOptions};
/// use planlab::stepper::Stepper;
///
/// // One robot with a fetch point on the far side of a 4 × 2 room.
/// let robot = Agent::new(1, Cell::new(0, 0), Cell::new(0, 1)).with_fetch(vec![Cell::new(3, 0)]);
/// let scenario = Scenario::new(Grid::new(4, 2).unwrap(), vec![robot]);
/// // Any planner by its command-line name.
/// let algorithm = Algorithm::from_name("prioritised").unwrap();
/// let mut p = planner(&scenario, algorithm, PlannerOptions::default()).unwrap();
/// let outcome = p.run_to_end();
/// assert_eq!(outcome.solution().unwrap().statistics.sum_of_costs, 7); // there and back
///
/// // A goal off the map is refused before anything is planned, every problem listed.
/// let lost = Agent::new(1, Cell::new(0, 0), Cell::new(9, 0));
/// let scenario = Scenario::new(Grid::new(4, 2).unwrap(), vec![lost]);
/// let refused = planner(&scenario, Algorithm::Cbs, PlannerOptions::default()).err();
/// let problems = refused.expect("the goal is off the map");
/// assert_eq!(problems[0].at, "agents[0].goal");
/// ```
pub fn planner(
    scenario: &Scenario,
    algorithm: Algorithm,
    options: PlannerOptions,
) -> Result<Planner, Vec<Problem>> {
    let problems = problems(scenario, algorithm);
    if !problems.is_empty() {
        return Err(problems);
    }
    let instance = match SearchInstance::new(scenario) {
        Ok(i) => Rc::new(i),
        Err(e) => {
            return Ok(Planner {
                search: Search::Decided(Outcome::from(e)),
            })
        }
    };
    let tree = |cbs: Cbs| Search::Tree {
        cbs: Box::new(cbs),
        split_on: Vec::new(),
    };
    let search = match algorithm {
        Algorithm::Astar => Search::Astar(Astar::new(instance)),
        Algorithm::Cbs => tree(Cbs::new(instance, options.cbs)),
        Algorithm::Eecbs => tree(Eecbs::new(instance, options.cbs, options.suboptimality).into()),
        Algorithm::CbsStaged => Search::Staged(Box::new(StagedCbs::new(scenario, options.cbs))),
        Algorithm::Prioritised => {
            Search::Prioritised(Box::new(Prioritised::new(instance, options.prioritised)))
        }
        Algorithm::SpaceTimeAstar => Search::SpaceTime {
            astar: Box::new(SpaceTimeAstar::new(
                instance.grid.clone(),
                &instance.tasks[0],
                &[],
            )),
            robot: instance.names[0].clone(),
            cells: SearchedCells::default(),
            expanded: 0,
            outcome: None,
        },
    };
    Ok(Planner { search })
}

impl Stepper for Planner {
    type Event = PlanEvent;
    type Outcome = Outcome;

    fn step(&mut self) -> Step<PlanEvent, Outcome> {
        fn wrap<E>(step: Step<E, Outcome>, event: fn(E) -> PlanEvent) -> Step<PlanEvent, Outcome> {
            match step {
                Step::Working(e) => Step::Working(event(e)),
                Step::Finished(o) => Step::Finished(o),
            }
        }
        match &mut self.search {
            Search::Decided(outcome) => Step::Finished(outcome.clone()),
            Search::Astar(s) => wrap(s.step(), PlanEvent::Astar),
            Search::Staged(s) => wrap(s.step(), PlanEvent::Staged),
            Search::Prioritised(s) => wrap(s.step(), PlanEvent::Prioritised),
            Search::Tree { cbs, split_on } => {
                let step = cbs.step();
                if let Step::Working(CbsEvent::Split { node, conflict, .. })
                | Step::Working(CbsEvent::Bypass { node, conflict, .. }) = &step
                {
                    let id = node.id as usize;
                    if split_on.len() <= id {
                        split_on.resize(id + 1, None);
                    }
                    split_on[id] = Some(*conflict);
                }
                wrap(step, PlanEvent::Cbs)
            }
            Search::SpaceTime {
                astar,
                robot,
                cells,
                expanded,
                outcome,
            } => {
                if let Some(done) = outcome {
                    return Step::Finished(done.clone());
                }
                match astar.step() {
                    Step::Working(event) => {
                        cells.record(&event);
                        *expanded += 1;
                        Step::Working(PlanEvent::SpaceTime(event))
                    }
                    Step::Finished(path) => {
                        let done = single_outcome(astar, robot, *expanded, path);
                        *outcome = Some(done.clone());
                        Step::Finished(done)
                    }
                }
            }
        }
    }
}

/// Space-time A*'s answer as every planner's outcome.
fn single_outcome(
    astar: &SpaceTimeAstar,
    robot: &AgentName,
    expanded: u64,
    path: Option<Vec<Cell>>,
) -> Outcome {
    match (path, astar.over_budget()) {
        (Some(path), _) => {
            let plan = Plan::from_cell_paths([robot], std::slice::from_ref(&path));
            let statistics = Statistics {
                sum_of_costs: path.len() as u64 - 1,
                lab_cost: plan.lab_cost(),
                makespan: plan.makespan(),
                low_level_expanded: expanded,
                ..Statistics::default()
            };
            Outcome::Solved(Solution {
                paths: vec![path],
                plan,
                statistics,
            })
        }
        (None, Some(over)) => Outcome::BudgetExhausted {
            message: over.to_string(),
            lower_bound: 0,
        },
        (None, None) => Outcome::Unsolvable(format!(
            "robot {robot} has no path through its fetch points to its goal"
        )),
    }
}

/// Inspection, for the views. Each answers `None` (or nothing) for planners without that
/// part: only CBS and EECBS have a constraint tree, only space-time A* searched cells.
impl Planner {
    /// How many constraint-tree nodes there are so far.
    pub fn tree_len(&self) -> usize {
        self.cbs().map_or(0, Cbs::node_count)
    }

    /// Node `id` of the constraint tree and the conflict it was split on (once expanded).
    pub fn tree_node(&self, id: u32) -> Option<TreeNode> {
        let Search::Tree { cbs, split_on } = &self.search else {
            return None;
        };
        Some(TreeNode {
            view: cbs.node(id)?,
            conflict: split_on.get(id as usize).copied().flatten(),
        })
    }

    /// The first `n` nodes of the constraint tree (fewer if it is smaller), by id.
    pub fn tree_top(&self, n: usize) -> Vec<TreeNode> {
        let n = n.min(self.tree_len()) as u32;
        (0..n).filter_map(|id| self.tree_node(id)).collect()
    }

    /// The constraint-tree node whose paths are the solution, once CBS or EECBS found one.
    pub fn solution_node(&self) -> Option<u32> {
        self.cbs()?.solution_node()
    }

    /// Every robot's path at node `id` (each ends where the robot stays).
    pub fn node_paths(&self, id: u32) -> Option<Vec<Vec<Cell>>> {
        self.cbs()?.node_paths(id)
    }

    /// The constraints that hold at node `id` (robot, ban): those on the edges from the root
    /// down to it, root first.
    pub fn constraints_at(&self, id: u32) -> Vec<(usize, BanView)> {
        let mut constraints = Vec::new();
        let mut at = self.cbs().and_then(|cbs| cbs.node(id));
        while let Some(node) = at {
            constraints.extend(node.constraint);
            at = node.parent.and_then(|p| self.cbs()?.node(p));
        }
        constraints.reverse();
        constraints
    }

    /// The low-level search that made node `id`, run again to show its cells; `None` for
    /// the root (it replanned no single robot) and ids not in the tree.
    pub fn node_search(&self, id: u32) -> Option<NodeSearch> {
        let (agent, search) = self.cbs()?.node_search(id)?;
        Some(NodeSearch::run(id, agent, search))
    }

    /// EECBS's focal list, best first (empty for CBS and the other planners).
    pub fn focal_nodes(&self) -> Vec<u32> {
        self.cbs().map_or_else(Vec::new, Cbs::focal_nodes)
    }

    /// The cells space-time A* has searched so far.
    pub fn searched_cells(&self) -> Option<&SearchedCells> {
        match &self.search {
            Search::SpaceTime { cells, .. } => Some(cells),
            _ => None,
        }
    }

    fn cbs(&self) -> Option<&Cbs> {
        match &self.search {
            Search::Tree { cbs, .. } => Some(cbs),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::scenario::Agent;

    fn corridor_swap() -> Scenario {
        let mut grid = Grid::new(5, 2).unwrap();
        for x in [0, 1, 3, 4] {
            grid.set_blocked(Cell::new(x, 1), true);
        }
        Scenario::new(
            grid,
            vec![
                Agent::new(1, Cell::new(0, 0), Cell::new(4, 0)),
                Agent::new(2, Cell::new(4, 0), Cell::new(0, 0)),
            ],
        )
    }

    #[test]
    fn space_time_astar_refuses_several_robots_and_a_bad_scenario_comes_first() {
        let s = corridor_swap();
        let why = cannot_plan(&s, Algorithm::SpaceTimeAstar).unwrap();
        assert_eq!(why, "A* plans one robot; this scenario has 2: choose CBS");
        assert!(planner(&s, Algorithm::SpaceTimeAstar, PlannerOptions::default()).is_err());
        assert_eq!(cannot_plan(&s, Algorithm::Cbs), None);

        let mut bad = s.clone();
        bad.agents[1].goal = bad.agents[0].goal;
        let why = cannot_plan(&bad, Algorithm::SpaceTimeAstar).unwrap();
        assert!(why.starts_with("fix the problems first: "), "{why}");
        let listed = problems(&bad, Algorithm::SpaceTimeAstar);
        assert_eq!(
            listed,
            bad.validate(),
            "the scenario's problems, all of them, only"
        );
    }

    #[test]
    fn space_time_astar_keeps_its_searched_cells_and_ends_with_a_plan() {
        let mut s = corridor_swap();
        s.agents.truncate(1);
        let mut p = planner(&s, Algorithm::SpaceTimeAstar, PlannerOptions::default()).unwrap();
        let Step::Working(PlanEvent::SpaceTime(first)) = p.step() else {
            panic!("space-time A* expands first");
        };
        assert_eq!(p.searched_cells().unwrap().closed(), vec![first.cell]);
        let solution = p.run_to_end().solution().cloned().unwrap();
        assert_eq!(solution.statistics.sum_of_costs, 4);
        assert_eq!(solution.plan.makespan(), 4);
        let cells = p.searched_cells().unwrap();
        assert!(cells.closed().contains(&Cell::new(3, 0)));
        assert!(cells.open().iter().all(|c| !cells.closed().contains(c)));
    }

    #[test]
    fn a_robot_walled_in_is_unsolvable_in_the_first_step() {
        let mut s = corridor_swap();
        s.agents.truncate(1);
        s.grid.set_blocked(Cell::new(1, 0), true);
        let mut p = planner(&s, Algorithm::SpaceTimeAstar, PlannerOptions::default()).unwrap();
        let Step::Finished(Outcome::Unsolvable(why)) = p.step() else {
            panic!("decided before any work");
        };
        assert!(why.contains("robot 1"), "{why}");
    }

    #[test]
    fn the_tree_answers_for_every_node_and_agrees_with_its_events() {
        let s = corridor_swap();
        let options = PlannerOptions {
            cbs: CbsOptions {
                bypass: false,
                ..CbsOptions::default()
            },
            ..PlannerOptions::default()
        };
        let mut p = planner(&s, Algorithm::Cbs, options).unwrap();
        let mut splits = 0;
        while let Step::Working(event) = p.step() {
            let PlanEvent::Cbs(CbsEvent::Split {
                node,
                conflict,
                children,
            }) = event
            else {
                continue;
            };
            splits += 1;
            assert_eq!(p.tree_node(node.id).unwrap().conflict, Some(conflict));
            for (child, _) in children.iter().filter_map(|c| c.node) {
                let at = p.constraints_at(child);
                assert_eq!(
                    at.last().copied(),
                    p.tree_node(child).unwrap().view.constraint
                );
                let search = p.node_search(child).expect("a child replanned one robot");
                assert_eq!(search.node, child);
                assert!(search.expanded > 0 && !search.cells.closed().is_empty());
            }
        }
        assert!(splits > 0, "the corridor swap needs a split");
        let solved = p.solution_node().expect("solved at a node");
        let solution = p.run_to_end().solution().cloned().unwrap();
        assert_eq!(p.tree_node(solved).unwrap().view.conflicts, 0);
        assert_eq!(p.node_paths(solved).unwrap(), solution.paths);
        assert!(
            p.node_search(0).is_none(),
            "the root replanned no single robot"
        );
        assert_eq!(p.tree_top(2).len(), 2.min(p.tree_len()));
        assert_eq!(p.tree_node(p.tree_len() as u32), None);
        assert!(p.focal_nodes().is_empty(), "optimal CBS has no focal list");
        assert!(p.searched_cells().is_none());
    }

    #[test]
    fn planners_without_a_tree_answer_none() {
        let s = corridor_swap();
        let mut p = planner(&s, Algorithm::Prioritised, PlannerOptions::default()).unwrap();
        p.run_to_end();
        assert_eq!(
            (p.tree_len(), p.tree_node(0), p.node_paths(0)),
            (0, None, None)
        );
        assert!(p.constraints_at(0).is_empty());
    }
}
