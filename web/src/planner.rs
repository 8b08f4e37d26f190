//! Planning in the page: the core's front door (`planlab::search::planner`) driven a slice
//! per animation frame by the one frame-budget driver, so the page keeps answering while it
//! works. Run goes as fast as a frame's budget allows, Watch takes a few steps per frame to
//! follow the search, Step takes one. What the views draw of the search (the tree, a node's
//! paths, the searched cells) is asked of the core after each slice; nothing is copied.
//!
//! The planner never reads a clock; the driver does (`performance.now()`), to stop each
//! slice within its budget and to report the elapsed planning time.

use crate::browser::now_ms;
use crate::frame_budget::{run_frame, run_slice, Flow, Slice};
use planlab::check::check_grid_plan;
use planlab::grid::Cell;
use planlab::plan::Plan;
use planlab::scenario::Scenario;
use planlab::search::cbs::{BanView, CbsEvent};
use planlab::search::outcome::{Outcome, Statistics};
use planlab::search::planner::{self as front, Algorithm, PlanEvent, PlannerOptions};
use planlab::search::watch::{NodeSearch, TreeNode};
use planlab::stepper::{Step, Stepper};
use std::cell::RefCell;
use std::rc::Rc;
use yew::{AttrValue, Reducible};

/// Steps per frame offered for Play (watching the search).
pub const WATCH_SPEEDS: [u32; 6] = [1, 2, 5, 20, 100, 1000];

/// The planners the page offers, in its menu's order, with the value of their option.
pub const CHOICES: [(Algorithm, &str); 5] = [
    (Algorithm::Cbs, "cbs"),
    (Algorithm::Eecbs, "eecbs"),
    (Algorithm::CbsStaged, "staged"),
    (Algorithm::Prioritised, "prioritised"),
    (Algorithm::SpaceTimeAstar, "astar"),
];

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

/// What the planner does with the frames it gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Paused,
    /// A few steps per frame, to watch.
    Watching,
    /// As many steps per frame as the budget allows.
    Running,
}

/// The planner's state for the views: the core's planner (the front door, asked for the
/// tree, node paths and searched cells) and what this page shows of it. The planner sits
/// behind a `RefCell`: it is not `Clone`, and yew's reducer hands out shared state;
/// `version` tells a changed run apart.
#[derive(Clone)]
pub struct Planner {
    search: Option<Rc<RefCell<front::Planner>>>,
    pub algorithm: Algorithm,
    /// The settings of the next start (CBS's switches, EECBS's w).
    pub options: PlannerOptions,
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
    /// The first [`DRAWN_NODES`] nodes of the core's tree, fetched again only when one of
    /// them changes, so the tree view is not redrawn for work deeper down.
    pub drawn_tree: Rc<Vec<TreeNode>>,
    /// The CBS node expanded last; the node picked.
    pub expanded: Option<u32>,
    /// The last CBS step in plain words (the core's [`CbsEvent::narrate`]).
    pub narration: Option<AttrValue>,
    pub picked: Option<u32>,
    /// The CBS node whose paths are the plan, once found.
    pub solution: Option<u32>,
    /// EECBS's focal list after the last step, best first (empty for CBS).
    pub focal: Rc<Vec<u32>>,
    /// The paths of the picked node (or of the node expanded last), one per robot.
    pub node_paths: Option<Rc<Vec<Vec<Cell>>>>,
    /// The CBS node whose low-level search `closed` and `open` show.
    pub node_search: Option<Rc<NodeSearch>>,
    /// The plan found, or why there is none (in plain words).
    pub result: Option<Result<Rc<Plan>, String>>,
    /// The search's statistics when it found a plan (written into the downloaded
    /// cbs_output.yaml as `planlab plan` writes them, for the planners it has).
    pub statistics: Option<Statistics>,
    /// What the independent check (`planlab::check`, which shares no code with the
    /// planners) finds wrong with the plan found, as `planlab plan` reports it; empty for a
    /// sound plan. Only cbs-staged can leave something: robots meeting at a stage's seam.
    pub violations: Rc<Vec<String>>,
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
    /// Pick the planner and its settings for the next start.
    Choose(Algorithm, PlannerOptions),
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
            algorithm: Algorithm::Cbs,
            options: PlannerOptions::default(),
            scenario: None,
            mode: Mode::Paused,
            watch_speed: 2,
            expansions: 0,
            elapsed_ms: 0.0,
            closed: Rc::default(),
            open: Rc::default(),
            drawn_tree: Rc::default(),
            expanded: None,
            narration: None,
            picked: None,
            solution: None,
            focal: Rc::default(),
            node_paths: None,
            node_search: None,
            result: None,
            statistics: None,
            violations: Rc::default(),
            live: false,
            version: 0,
        }
    }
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
            options: self.options,
            scenario: Some(scenario.clone()),
            mode,
            live: self.live,
            version: self.version,
            ..Planner::default()
        };
        if let Some(why) = front::cannot_plan(&scenario, self.algorithm) {
            next.result = Some(Err(why));
            return next;
        }
        match front::planner(&scenario, self.algorithm, self.options) {
            Ok(planner) => next.search = Some(Rc::new(RefCell::new(planner))),
            Err(problems) => {
                next.result = Some(Err(problems.first().map_or_else(
                    || "the scenario cannot be planned".into(),
                    |p| p.to_string(),
                )))
            }
        }
        next
    }

    /// Takes steps in one slice: `frame` gives it a frame's budget, else it takes one step.
    fn advance(&self, max_steps: u64, frame: bool) -> Planner {
        let mut next = self.clone();
        let Some(search) = &self.search else {
            return next;
        };
        let mut planner = search.borrow_mut();
        let mut top_changed = false;
        // Only the slice's last CBS step is told: a frame may take thousands.
        let mut last_step = None;
        let mut unit = || match planner.step() {
            Step::Working(event) => {
                next.record(&event, &mut top_changed);
                if let PlanEvent::Cbs(step) = event {
                    last_step = Some(step);
                }
                Flow::More
            }
            Step::Finished(outcome) => {
                next.finish(outcome);
                Flow::Stop
            }
        };
        let slice: Slice = if frame {
            run_frame(max_steps, &mut unit)
        } else {
            run_slice(max_steps, f64::INFINITY, &mut now_ms, &mut unit)
        };
        next.elapsed_ms += slice.elapsed_ms;
        if let (Some(step), Some(scenario)) = (last_step, &next.scenario) {
            let names: Vec<_> = scenario.agents.iter().map(|a| a.name.clone()).collect();
            next.narration = Some(step.narrate(&names).into());
        }
        if top_changed {
            next.drawn_tree = Rc::new(planner.tree_top(DRAWN_NODES));
        }
        if let Some(cells) = planner.searched_cells() {
            next.closed = Rc::new(cells.closed());
            next.open = Rc::new(cells.open());
        }
        let shown = next.picked.or(next.expanded);
        next.node_paths = shown.and_then(|id| planner.node_paths(id)).map(Rc::new);
        next.focal = Rc::new(planner.focal_nodes());
        next.solution = planner.solution_node();
        next
    }

    /// Counts one step's work, and notes the constraint-tree node it expanded and whether
    /// it touched a node that is drawn.
    fn record(&mut self, event: &PlanEvent, top_changed: &mut bool) {
        let PlanEvent::Cbs(event) = event else {
            self.expansions += 1;
            return;
        };
        let node = match event {
            CbsEvent::Root(root) => root,
            CbsEvent::Split { node, .. } | CbsEvent::Bypass { node, .. } => {
                self.expansions += 1;
                node
            }
        };
        self.expanded = Some(node.id);
        *top_changed |= event.nodes().any(|id| (id as usize) < DRAWN_NODES);
    }

    fn finish(&mut self, outcome: Outcome) {
        self.result = Some(match outcome {
            Outcome::Solved(solution) => {
                self.live = true;
                self.statistics = Some(solution.statistics);
                if let Some(scenario) = &self.scenario {
                    self.violations = Rc::new(
                        check_grid_plan(scenario, &solution.plan)
                            .iter()
                            .map(ToString::to_string)
                            .collect(),
                    );
                }
                Ok(Rc::new(solution.plan))
            }
            other => Err(other.describe()),
        });
        self.mode = Mode::Paused;
    }

    /// The planner's statistics, under `planlab plan`'s name for it, if `plan` is the one
    /// it found and `planlab plan` has this planner.
    pub fn statistics_of(&self, plan: &Rc<Plan>) -> Option<(&'static str, &Statistics)> {
        let found = self.result.as_ref()?.as_ref().ok()?;
        let cli_has_it = Algorithm::ALL.contains(&self.algorithm);
        (Rc::ptr_eq(found, plan) && cli_has_it)
            .then_some((self.algorithm.name(), self.statistics.as_ref()?))
    }

    /// The node whose paths are shown: the one picked, else the one expanded last.
    pub fn shown_node(&self) -> Option<TreeNode> {
        let id = self.picked.or(self.expanded)?;
        self.search.as_ref()?.borrow().tree_node(id)
    }

    /// How many nodes the constraint tree has so far.
    pub fn tree_len(&self) -> usize {
        self.search.as_ref().map_or(0, |s| s.borrow().tree_len())
    }

    /// The constraints that hold at node `id`: those on the edges from the root down to it.
    pub fn constraints_at(&self, id: u32) -> Vec<(usize, BanView)> {
        self.search
            .as_ref()
            .map_or_else(Vec::new, |s| s.borrow().constraints_at(id))
    }

    /// Picking the picked node again lets go of it, so the finished plan is seen on its own.
    fn pick(&self, id: u32) -> Planner {
        if self.picked != Some(id) {
            return self.select(id);
        }
        Planner {
            picked: None,
            node_paths: None,
            node_search: None,
            closed: Rc::default(),
            open: Rc::default(),
            ..self.clone()
        }
    }

    /// Shows node `id`'s paths over the grid.
    fn select(&self, id: u32) -> Planner {
        let mut next = self.clone();
        if let Some(search) = &self.search {
            let planner = search.borrow();
            if planner.tree_len() > 0 {
                next.picked = Some(id);
                next.node_paths = planner.node_paths(id).map(Rc::new);
                next.node_search = None;
                next.closed = Rc::default();
                next.open = Rc::default();
            }
        }
        next
    }

    /// Picks node `id` and colours the cells of the low-level search that made it.
    fn show_search(&self, id: u32) -> Planner {
        let mut next = self.select(id);
        let found = self
            .search
            .as_ref()
            .and_then(|s| s.borrow().node_search(id));
        if let Some(search) = found {
            next.closed = Rc::new(search.cells.closed());
            next.open = Rc::new(search.cells.open());
            next.node_search = Some(Rc::new(search));
        }
        next
    }

    pub fn apply(&self, action: PlannerAction) -> Planner {
        let next = match action {
            PlannerAction::Start(scenario, mode) => self.start(scenario, mode),
            PlannerAction::Choose(algorithm, options) => Planner {
                algorithm,
                options,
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
            .advance(1, false),
            PlannerAction::Frame => match self.mode {
                Mode::Paused => return self.clone(),
                Mode::Watching => self.advance(self.watch_speed().into(), true),
                Mode::Running => self.advance(u64::MAX, true),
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
                options: self.options,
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
