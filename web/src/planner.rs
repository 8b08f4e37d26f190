//! Planning in the page: a planner stepper driven a slice per animation frame, so the page
//! keeps answering while it works. Run goes as fast as a frame's time budget allows, Play
//! takes a few steps per frame to watch the search, Step takes one.
//!
//! The stepper never reads a clock; this driver does (`performance.now()`), to stop each
//! slice within its budget and to report the elapsed planning time.

use crate::browser::now_ms;
use planlab::grid::Cell;
use planlab::plan::Plan;
use planlab::scenario::Scenario;
use planlab::search::cbs::{BanView, Cbs, CbsEvent, CbsOptions, ConflictView, NodeView};
use planlab::search::distance::{AgentTask, SearchGrid, SearchInstance};
use planlab::search::eecbs::{Eecbs, Suboptimality};
use planlab::search::outcome::{Outcome, Statistics};
use planlab::search::planner::{self as front, Planner as FrontDoor, PlannerOptions};
use planlab::search::space_time_astar::{SpaceTimeAstar, SpaceTimeEvent};
use planlab::stepper::{Step, Stepper};
use std::cell::RefCell;
use std::collections::HashSet;
use std::rc::Rc;
use yew::Reducible;

/// Time a slice may take, in ms: well inside one 60 Hz frame, so drawing and input go on.
pub const FRAME_BUDGET_MS: f64 = 6.0;
/// Steps per frame offered for Play (watching the search).
pub const WATCH_SPEEDS: [u32; 6] = [1, 2, 5, 20, 100, 1000];

/// The planners the page offers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Algorithm {
    /// Space-time A* for a single robot (its open and closed cells are shown).
    AStar,
    /// Conflict-based search, optimal for any number of robots (its tree is shown).
    Cbs(CbsOptions),
    /// EECBS: CBS within a factor w of the optimum (its tree and focal list are shown).
    Eecbs(CbsOptions, Suboptimality),
    /// The lab's way: CBS per fetch stage, the stages concatenated.
    Staged,
    /// Prioritised planning: fast, suboptimal.
    Prioritised,
}

impl Algorithm {
    pub fn name(&self) -> &'static str {
        match self {
            Algorithm::AStar => "A*",
            Algorithm::Cbs(_) => "CBS",
            Algorithm::Eecbs(..) => "EECBS",
            Algorithm::Staged => "CBS per stage",
            Algorithm::Prioritised => "prioritised",
        }
    }

    /// The same planner in the core's front door (`planlab plan --algo NAME`), if it is one:
    /// the page's A* is space-time A* for one robot, not the CLI's per-robot grid A*.
    pub fn front_door(&self) -> Option<front::Algorithm> {
        match self {
            Algorithm::AStar => None,
            Algorithm::Cbs(_) => Some(front::Algorithm::Cbs),
            Algorithm::Eecbs(..) => Some(front::Algorithm::Eecbs),
            Algorithm::Staged => Some(front::Algorithm::CbsStaged),
            Algorithm::Prioritised => Some(front::Algorithm::Prioritised),
        }
    }
}

/// The CBS options the page starts with: the core's defaults (the improvements on, and the
/// same node limit as `planlab plan`, [`planlab::search::cbs::DEFAULT_MAX_NODES`]).
pub fn default_cbs() -> CbsOptions {
    CbsOptions::default()
}

/// Constraint-tree nodes drawn at most: the top of the tree, where the teaching happens. A
/// long search goes on below without redrawing the tree every frame.
pub const DRAWN_NODES: usize = 160;

/// Largest scenario that replans on every edit while a plan is live (the 10 × 10 lab arena
/// with a few robots plans in milliseconds).
const LIVE_CELLS: usize = 400;
const LIVE_ROBOTS: usize = 4;

/// Whether an edit of `scenario` should replan at once.
pub fn replans_live(planner: &Planner, scenario: &Scenario) -> bool {
    planner.live
        && planner.scenario.as_deref() != Some(scenario)
        && scenario.grid.cell_count() <= LIVE_CELLS
        && scenario.agents.len() <= LIVE_ROBOTS
}

/// One constraint-tree node as drawn: the core's view plus the conflict it was split on
/// (once expanded).
#[derive(Clone, Debug, PartialEq)]
pub struct TreeNode {
    pub view: NodeView,
    pub conflict: Option<ConflictView>,
}

/// Cells a space-time A* has expanded (at any time step), and cells on its open list that
/// it has not expanded at any time, as the grid colours them.
struct SearchedSets {
    closed: HashSet<Cell>,
    open: HashSet<Cell>,
}

impl SearchedSets {
    fn new(closed: &[Cell], open: &[Cell]) -> Self {
        SearchedSets {
            closed: closed.iter().copied().collect(),
            open: open.iter().copied().collect(),
        }
    }

    fn record(&mut self, event: &SpaceTimeEvent) {
        self.closed.insert(event.cell);
        self.open.remove(&event.cell);
        let closed = &self.closed;
        self.open.extend(
            event
                .opened
                .iter()
                .map(|&(c, _, _)| c)
                .filter(|c| !closed.contains(c)),
        );
    }

    /// The closed and open cells, sorted.
    fn into_lists(self) -> (Rc<Vec<Cell>>, Rc<Vec<Cell>>) {
        let sorted = |set: HashSet<Cell>| {
            let mut v: Vec<Cell> = set.into_iter().collect();
            v.sort();
            Rc::new(v)
        };
        (sorted(self.closed), sorted(self.open))
    }
}

/// A constraint-tree node's low-level search, re-run to show its cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NodeSearchShown {
    pub node: u32,
    pub agent: usize,
    pub expanded: u64,
}

/// The running search.
enum Search {
    AStar(Box<SpaceTimeAstar>),
    Cbs(Box<Cbs>),
    /// Any planner of the core's front door, watched by its progress and outcome only.
    Front(FrontDoor),
}

/// What the planner does with the frames it gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Paused,
    /// A few steps per frame, to watch.
    Watching,
    /// As many steps per frame as the budget allows.
    Running,
}

/// The planner's state for the views. The stepper itself sits behind a `RefCell`: it is not
/// `Clone`, and yew's reducer hands out shared state; `version` tells a changed run apart.
#[derive(Clone)]
pub struct Planner {
    search: Option<Rc<RefCell<Search>>>,
    pub algorithm: Algorithm,
    pub scenario: Option<Rc<Scenario>>,
    pub mode: Mode,
    pub watch_speed: usize,
    pub expansions: u64,
    pub elapsed_ms: f64,
    /// Cells expanded so far (any time step), and cells put on the open list but not yet
    /// expanded, for colouring the grid: A*'s own, or those of a CBS node's low-level search
    /// (see `node_search`).
    pub closed: Rc<Vec<Cell>>,
    pub open: Rc<Vec<Cell>>,
    /// CBS's constraint tree so far, by node id; the node expanded last; the node picked.
    /// Shared between the states of one search and only ever appended to or updated in
    /// place, so a frame does not copy a tree of 100 000 nodes; `version` marks changes.
    tree: Rc<RefCell<Vec<TreeNode>>>,
    /// The first [`DRAWN_NODES`] nodes of `tree`, replaced only when one of them changes, so
    /// the tree view is not redrawn for work deeper down.
    pub drawn_tree: Rc<Vec<TreeNode>>,
    pub expanded: Option<u32>,
    pub picked: Option<u32>,
    /// EECBS's focal list after the last step, best first (empty for CBS).
    pub focal: Rc<Vec<u32>>,
    /// The paths of the picked node (or of the node expanded last), one per robot.
    pub node_paths: Option<Rc<Vec<Vec<Cell>>>>,
    /// The CBS node whose low-level search `closed` and `open` show, with the robot it
    /// replanned and the states that search expanded.
    pub node_search: Option<NodeSearchShown>,
    /// The plan found, or why there is none (in plain words).
    pub result: Option<Result<Rc<Plan>, String>>,
    /// The search's statistics when it found a plan through the core's front door (written
    /// into the downloaded cbs_output.yaml as `planlab plan` writes them).
    pub statistics: Option<Statistics>,
    /// Set once the page has found a plan and until Reset or another planner is chosen:
    /// edits of a small scenario then replan at once.
    pub live: bool,
    version: u64,
}

impl PartialEq for Planner {
    fn eq(&self, other: &Self) -> bool {
        self.version == other.version
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum PlannerAction {
    /// Begin planning this scenario in the given mode.
    Start(Rc<Scenario>, Mode),
    /// Pick the planner (and CBS's options) for the next start.
    Choose(Algorithm),
    /// Show this constraint-tree node's paths and conflict.
    Pick(u32),
    /// Re-run the low-level search that made this constraint-tree node and colour its cells.
    ShowSearch(u32),
    SetMode(Mode),
    /// One step (pauses first).
    Step,
    /// One animation frame.
    Frame,
    Faster,
    Slower,
    /// Forget the search.
    Reset,
}

impl Default for Planner {
    fn default() -> Self {
        Planner {
            search: None,
            algorithm: Algorithm::Cbs(default_cbs()),
            scenario: None,
            mode: Mode::Paused,
            watch_speed: 2,
            expansions: 0,
            elapsed_ms: 0.0,
            closed: Rc::default(),
            open: Rc::default(),
            tree: Rc::default(),
            drawn_tree: Rc::default(),
            expanded: None,
            picked: None,
            focal: Rc::default(),
            node_paths: None,
            node_search: None,
            result: None,
            statistics: None,
            live: false,
            version: 0,
        }
    }
}

/// Why `algorithm` cannot plan the scenario, or `None` if it can.
pub fn cannot_plan(scenario: &Scenario, algorithm: Algorithm) -> Option<String> {
    if let Some(p) = scenario.validate().first() {
        return Some(format!("fix the problems first: {}", p.message));
    }
    (algorithm == Algorithm::AStar && scenario.agents.len() != 1).then(|| {
        format!(
            "A* plans one robot; this scenario has {}: choose CBS",
            scenario.agents.len()
        )
    })
}

impl Planner {
    pub fn is_active(&self) -> bool {
        self.mode != Mode::Paused && self.result.is_none()
    }

    pub fn watch_speed(&self) -> u32 {
        WATCH_SPEEDS[self.watch_speed]
    }

    fn bumped(mut self) -> Planner {
        self.version += 1;
        self
    }

    fn start(&self, scenario: Rc<Scenario>, mode: Mode) -> Planner {
        let mut next = Planner {
            watch_speed: self.watch_speed,
            algorithm: self.algorithm,
            scenario: Some(scenario.clone()),
            mode,
            live: self.live,
            version: self.version,
            ..Planner::default()
        };
        if let Some(why) = cannot_plan(&scenario, self.algorithm) {
            next.result = Some(Err(why));
            return next;
        }
        let search = match self.algorithm {
            Algorithm::AStar => {
                let grid = SearchGrid::new(&scenario.grid);
                AgentTask::new(&grid, &scenario.agents[0])
                    .map(|task| Search::AStar(Box::new(SpaceTimeAstar::new(grid, &task, &[]))))
            }
            Algorithm::Cbs(options) => SearchInstance::new(&scenario)
                .map(|instance| Search::Cbs(Box::new(Cbs::new(Rc::new(instance), options)))),
            Algorithm::Eecbs(options, w) => SearchInstance::new(&scenario).map(|instance| {
                Search::Cbs(Box::new(Eecbs::new(Rc::new(instance), options, w).into()))
            }),
            Algorithm::Staged | Algorithm::Prioritised => {
                let which = if self.algorithm == Algorithm::Staged {
                    front::Algorithm::CbsStaged
                } else {
                    front::Algorithm::Prioritised
                };
                let options = PlannerOptions {
                    cbs: default_cbs(),
                    ..PlannerOptions::default()
                };
                match front::planner(&scenario, which, options) {
                    Ok(planner) => Ok(Search::Front(planner)),
                    Err(problems) => {
                        next.result = Some(Err(problems.first().map_or_else(
                            || "the scenario cannot be planned".into(),
                            |p| p.to_string(),
                        )));
                        return next;
                    }
                }
            }
        };
        match search {
            Ok(search) => next.search = Some(Rc::new(RefCell::new(search))),
            // "unsolvable: …" for a robot cut off, the memory budget's own words otherwise.
            Err(task_error) => next.result = Some(Err(Outcome::from(task_error).describe())),
        }
        next
    }

    /// Takes steps until `max_steps` are done, the budget is spent or the search ends.
    fn advance(&self, max_steps: u32, budget_ms: f64) -> Planner {
        let mut next = self.clone();
        let (Some(search), Some(scenario)) = (&self.search, &self.scenario) else {
            return next;
        };
        let started = now_ms();
        let mut search = search.borrow_mut();
        match &mut *search {
            Search::AStar(astar) => {
                next.advance_astar(astar, scenario, max_steps, budget_ms, started)
            }
            Search::Cbs(cbs) => next.advance_cbs(cbs, max_steps, budget_ms, started),
            Search::Front(planner) => next.advance_front(planner, max_steps, budget_ms, started),
        }
        next.elapsed_ms += now_ms() - started;
        next
    }

    fn advance_astar(
        &mut self,
        astar: &mut SpaceTimeAstar,
        scenario: &Scenario,
        max_steps: u32,
        budget_ms: f64,
        started: f64,
    ) {
        let mut searched = SearchedSets::new(&self.closed, &self.open);
        for _ in 0..max_steps {
            match astar.step() {
                Step::Working(event) => {
                    self.expansions += 1;
                    searched.record(&event);
                }
                Step::Finished(outcome) => {
                    self.live |= outcome.is_some();
                    self.result = Some(match outcome {
                        Some(path) => Ok(Rc::new(Plan::from_cell_paths(
                            scenario.agents.iter().map(|a| &a.name),
                            &[path],
                        ))),
                        None => Err(match astar.over_budget() {
                            Some(over) => over.to_string(),
                            None => format!(
                                "unsolvable: robot {} has no path through its fetch points to \
                                 its goal",
                                scenario.agents[0].name
                            ),
                        }),
                    });
                    self.mode = Mode::Paused;
                    break;
                }
            }
            if now_ms() - started > budget_ms {
                break;
            }
        }
        (self.closed, self.open) = searched.into_lists();
    }

    fn advance_cbs(&mut self, cbs: &mut Cbs, max_steps: u32, budget_ms: f64, started: f64) {
        let shared = self.tree.clone();
        let mut tree = shared.borrow_mut();
        let mut top_changed = false;
        let mut record = |view: NodeView, conflict: Option<ConflictView>| {
            let id = view.id as usize;
            top_changed |= id < DRAWN_NODES;
            if tree.len() <= id {
                tree.resize(
                    id + 1,
                    TreeNode {
                        view: view.clone(),
                        conflict: None,
                    },
                );
            }
            tree[id].view = view;
            if conflict.is_some() {
                tree[id].conflict = conflict;
            }
        };
        for _ in 0..max_steps {
            match cbs.step() {
                Step::Working(CbsEvent::Root(root)) => {
                    self.expanded = Some(root.id);
                    record(root, None);
                }
                Step::Working(CbsEvent::Split {
                    node,
                    conflict,
                    children,
                }) => {
                    self.expansions += 1;
                    self.expanded = Some(node.id);
                    record(node, Some(conflict));
                    for child in children.iter().filter_map(|c| c.node) {
                        if let Some(view) = cbs.node(child.0) {
                            record(view, None);
                        }
                    }
                }
                Step::Working(CbsEvent::Bypass { node, conflict, .. }) => {
                    self.expansions += 1;
                    self.expanded = Some(node.id);
                    record(node, Some(conflict));
                }
                Step::Finished(outcome) => {
                    self.finish(outcome);
                    break;
                }
            }
            if now_ms() - started > budget_ms {
                break;
            }
        }
        if top_changed {
            self.drawn_tree = Rc::new(tree[..tree.len().min(DRAWN_NODES)].to_vec());
        }
        drop(tree);
        let shown = self.picked.or(self.expanded);
        self.node_paths = shown.and_then(|id| cbs.node_paths(id)).map(Rc::new);
        self.focal = Rc::new(cbs.focal_nodes());
    }

    fn advance_front(
        &mut self,
        planner: &mut FrontDoor,
        max_steps: u32,
        budget_ms: f64,
        started: f64,
    ) {
        for _ in 0..max_steps {
            match planner.step() {
                Step::Working(_) => self.expansions += 1,
                Step::Finished(outcome) => {
                    self.finish(outcome);
                    break;
                }
            }
            if now_ms() - started > budget_ms {
                break;
            }
        }
    }

    fn finish(&mut self, outcome: Outcome) {
        self.result = Some(match outcome {
            Outcome::Solved(solution) => {
                self.live = true;
                self.statistics = Some(solution.statistics);
                Ok(Rc::new(solution.plan))
            }
            other => Err(other.describe()),
        });
        self.mode = Mode::Paused;
    }

    /// The node whose paths are shown: the one picked, else the one expanded last.
    pub fn shown_node(&self) -> Option<TreeNode> {
        self.tree
            .borrow()
            .get(self.picked.or(self.expanded)? as usize)
            .cloned()
    }

    /// How many nodes the constraint tree has so far.
    pub fn tree_len(&self) -> usize {
        self.tree.borrow().len()
    }

    /// The constraints that hold at node `id`: those on the edges from the root down to it.
    pub fn constraints_at(&self, id: u32) -> Vec<(usize, BanView)> {
        let tree = self.tree.borrow();
        let mut constraints = Vec::new();
        let mut at = tree.get(id as usize);
        while let Some(node) = at {
            constraints.extend(node.view.constraint);
            at = node.view.parent.and_then(|p| tree.get(p as usize));
        }
        constraints.reverse();
        constraints
    }

    fn pick(&self, id: u32) -> Planner {
        let mut next = self.clone();
        if let Some(search) = &self.search {
            if let Search::Cbs(cbs) = &*search.borrow() {
                next.picked = Some(id);
                next.node_paths = cbs.node_paths(id).map(Rc::new);
                next.node_search = None;
                next.closed = Rc::default();
                next.open = Rc::default();
            }
        }
        next
    }

    /// Picks node `id` and colours the cells of the low-level search that made it, run to
    /// its end at once: it is one of the searches a single CBS step already ran.
    fn show_search(&self, id: u32) -> Planner {
        let mut next = self.pick(id);
        if let Some(search) = &self.search {
            if let Search::Cbs(cbs) = &*search.borrow() {
                if let Some((agent, mut astar)) = cbs.node_search(id) {
                    let mut searched = SearchedSets::new(&[], &[]);
                    let mut expanded = 0;
                    while let Step::Working(event) = astar.step() {
                        expanded += 1;
                        searched.record(&event);
                    }
                    (next.closed, next.open) = searched.into_lists();
                    next.node_search = Some(NodeSearchShown {
                        node: id,
                        agent,
                        expanded,
                    });
                }
            }
        }
        next
    }

    pub fn apply(&self, action: PlannerAction) -> Planner {
        let next = match action {
            PlannerAction::Start(scenario, mode) => self.start(scenario, mode),
            PlannerAction::Choose(algorithm) => Planner {
                algorithm,
                watch_speed: self.watch_speed,
                version: self.version,
                ..Planner::default()
            },
            PlannerAction::Pick(id) => self.pick(id),
            PlannerAction::ShowSearch(id) => self.show_search(id),
            PlannerAction::SetMode(mode) => Planner {
                mode,
                ..self.clone()
            },
            PlannerAction::Step => Planner {
                mode: Mode::Paused,
                ..self.clone()
            }
            .advance(1, f64::INFINITY),
            PlannerAction::Frame => match self.mode {
                Mode::Paused => return self.clone(),
                Mode::Watching => self.advance(self.watch_speed(), FRAME_BUDGET_MS),
                Mode::Running => self.advance(u32::MAX, FRAME_BUDGET_MS),
            },
            PlannerAction::Faster => Planner {
                watch_speed: (self.watch_speed + 1).min(WATCH_SPEEDS.len() - 1),
                ..self.clone()
            },
            PlannerAction::Slower => Planner {
                watch_speed: self.watch_speed.saturating_sub(1),
                ..self.clone()
            },
            PlannerAction::Reset => Planner {
                watch_speed: self.watch_speed,
                algorithm: self.algorithm,
                version: self.version,
                ..Planner::default()
            },
        };
        next.bumped()
    }
}

impl Reducible for Planner {
    type Action = PlannerAction;

    fn reduce(self: Rc<Self>, action: PlannerAction) -> Rc<Self> {
        if action == PlannerAction::Frame && !self.is_active() {
            return self;
        }
        Rc::new(self.apply(action))
    }
}
