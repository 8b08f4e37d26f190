//! Planning in the page: the page's side of the grid planners, which run in a Web Worker
//! (`crate::planner_worker`, a [`crate::session::PlannerSession`] over the core's front
//! door). This reducer keeps what the views draw: a click becomes a [`Request`] to the
//! worker, and the worker's [`Update`]s replace the counts, the tree, the shown node and, at
//! the end, the plan. Nothing of the search runs on the page's thread, so a CBS node that
//! takes long to replan never holds up a frame.

use crate::session::{Finished, Pace, Request, ShownNode, Update};
use planlab::grid::Cell;
use planlab::plan::Plan;
use planlab::scenario::Scenario;
use planlab::search::cbs::BanView;
use planlab::search::outcome::Statistics;
use planlab::search::planner::{Algorithm, PlannerOptions};
use planlab::search::watch::{NodeSearch, TreeNode};
use std::cmp::Ordering;
use std::fmt;
use std::rc::Rc;
use yew::{AttrValue, Reducible};

pub use crate::session::DRAWN_NODES;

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

/// What a search says when the worker has not answered in [`WORKER_SILENCE_MS`].
const WORKER_SILENT: &str = "The planners' worker has not answered: planlab-worker.js, served \
     beside the page, may have failed to load (the browser's console says why). The grid \
     planners run in it, so nothing can be planned here until the page is reloaded with it.";

/// How long a started search waits for the worker's first word before saying so, in ms:
/// far more than the worker takes to start on a loaded machine (under a second).
pub const WORKER_SILENCE_MS: u32 = 10_000;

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

/// What the planner does with its time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Paused,
    /// A few steps per frame, to watch.
    Watching,
    /// As fast as it goes.
    Running,
}

/// Where the page's requests go: the worker's bridge in the app, a session in the tests.
/// Clones share it.
#[derive(Clone)]
pub struct Link(Rc<dyn Fn(Request)>);

impl Link {
    pub fn new(send: impl Fn(Request) + 'static) -> Link {
        Link(Rc::new(send))
    }

    pub fn send(&self, request: Request) {
        (self.0)(request);
    }
}

impl PartialEq for Link {
    fn eq(&self, other: &Self) -> bool {
        Rc::ptr_eq(&self.0, &other.0)
    }
}

impl fmt::Debug for Link {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Link")
    }
}

/// The planner's state for the views, as the worker last told it, and what the next start
/// will ask for. `version` tells a changed state apart.
#[derive(Clone)]
pub struct Planner {
    link: Option<Link>,
    /// The search the updates are taken from; older searches' updates are dropped.
    run: u64,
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
    /// The first [`DRAWN_NODES`] nodes of the core's tree, as far as the worker has sent
    /// them: it sends new nodes in batches and changed ones again, so the tree view is not
    /// redrawn for work deeper down.
    pub drawn_tree: Rc<Vec<TreeNode>>,
    tree_len: usize,
    /// The CBS node expanded last; the node picked.
    pub expanded: Option<u32>,
    /// The last CBS step in plain words (the core's `CbsEvent::narrate`).
    pub narration: Option<AttrValue>,
    pub picked: Option<u32>,
    shown: Option<Rc<ShownNode>>,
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
    /// Whether the worker has said anything yet (an update of any search). Until it has, a
    /// started search waits on it: see [`Planner::awaiting_worker`].
    worker_heard: bool,
    version: u64,
}

impl PartialEq for Planner {
    fn eq(&self, other: &Self) -> bool {
        self.version == other.version
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum PlannerAction {
    /// Send requests through this link from now on (the app's worker).
    Connect(Link),
    /// Begin planning this scenario in the given mode.
    Start(Rc<Scenario>, Mode),
    /// Pick the planner and its settings for the next start.
    Choose(Algorithm, PlannerOptions),
    /// Show this constraint-tree node's paths and conflict (again: let go of it).
    Pick(u32),
    /// Re-run the low-level search that made this constraint-tree node and colour its cells.
    ShowSearch(u32),
    SetMode(Mode),
    /// One step (pauses first).
    Step,
    Faster,
    Slower,
    /// Forget the search.
    Reset,
    /// What the worker says of the search.
    Update(Rc<Update>),
    /// Search `run` was started and the worker has never answered: say so.
    WorkerSilent(u64),
}

impl Default for Planner {
    fn default() -> Self {
        Planner {
            link: None,
            run: 0,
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
            tree_len: 0,
            expanded: None,
            narration: None,
            picked: None,
            shown: None,
            solution: None,
            focal: Rc::default(),
            node_paths: None,
            node_search: None,
            result: None,
            statistics: None,
            violations: Rc::default(),
            live: false,
            worker_heard: false,
            version: 0,
        }
    }
}

impl Planner {
    pub fn watch_speed(&self) -> u32 {
        WATCH_SPEEDS[self.watch_speed]
    }

    /// The worker's pace for `mode`.
    fn pace(&self, mode: Mode) -> Pace {
        match mode {
            Mode::Paused => Pace::Paused,
            Mode::Watching => Pace::Watch(self.watch_speed()),
            Mode::Running => Pace::Run,
        }
    }

    /// No search, the choices kept (and the link), under a new run so that what the old
    /// search still sends is dropped.
    fn cleared(&self) -> Planner {
        Planner {
            link: self.link.clone(),
            run: self.run + 1,
            algorithm: self.algorithm,
            options: self.options,
            watch_speed: self.watch_speed,
            worker_heard: self.worker_heard,
            version: self.version,
            ..Planner::default()
        }
    }

    /// The search waiting on a worker that has never answered, if one is: the page's only
    /// sign that the worker's script did not load (gloo-worker keeps the `Worker` and its
    /// error events to itself).
    pub fn awaiting_worker(&self) -> Option<u64> {
        (self.scenario.is_some() && self.result.is_none() && !self.worker_heard).then_some(self.run)
    }

    /// The request `start` sends, and the state until the worker answers.
    fn start(&self, scenario: Rc<Scenario>, mode: Mode) -> (Planner, Vec<Request>) {
        let next = Planner {
            scenario: Some(scenario.clone()),
            mode,
            live: self.live,
            ..self.cleared()
        };
        let start = Request::Start {
            run: next.run,
            scenario: (*scenario).clone(),
            algorithm: self.algorithm,
            options: self.options,
            pace: self.pace(mode),
        };
        (next, vec![start])
    }

    /// Takes what the worker says of the current search.
    fn take(&self, update: &Update) -> Planner {
        let mut next = Planner {
            expansions: update.expansions,
            elapsed_ms: update.elapsed_ms,
            tree_len: update.tree_len,
            expanded: update.expanded,
            narration: update.narration.clone().map(AttrValue::from),
            picked: update.picked,
            shown: update.shown.clone().map(Rc::new),
            node_paths: update.node_paths.clone().map(Rc::new),
            closed: Rc::new(update.closed.clone()),
            open: Rc::new(update.open.clone()),
            node_search: update.node_search.clone().map(Rc::new),
            focal: Rc::new(update.focal.clone()),
            solution: update.solution,
            ..self.clone()
        };
        if !update.tree.is_empty() {
            let tree = Rc::make_mut(&mut next.drawn_tree);
            for node in &update.tree {
                let id = node.view.id as usize;
                match id.cmp(&tree.len()) {
                    Ordering::Less => tree[id] = node.clone(),
                    Ordering::Equal => tree.push(node.clone()),
                    // The worker sends new nodes in order, after those the page has.
                    Ordering::Greater => {}
                }
            }
        }
        match &update.finished {
            Some(Finished::Solved {
                plan,
                statistics,
                violations,
            }) => {
                next.live = true;
                next.statistics = Some(statistics.clone());
                next.violations = Rc::new(violations.clone());
                next.result = Some(Ok(Rc::new(plan.clone())));
                next.mode = Mode::Paused;
            }
            Some(Finished::Failed(why)) => {
                next.result = Some(Err(why.clone()));
                next.mode = Mode::Paused;
            }
            None => {}
        }
        next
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
        self.shown.as_ref().map(|s| s.node.clone())
    }

    /// How many nodes the constraint tree has so far.
    pub fn tree_len(&self) -> usize {
        self.tree_len
    }

    /// The constraints that hold at node `id` (the shown node: the only one the worker
    /// sends them for): those on the edges from the root down to it.
    pub fn constraints_at(&self, id: u32) -> Vec<(usize, BanView)> {
        self.shown
            .as_ref()
            .filter(|s| s.node.view.id == id)
            .map_or_else(Vec::new, |s| s.constraints.clone())
    }

    /// The next state, and what to ask of the worker for it.
    pub fn apply(&self, action: PlannerAction) -> (Planner, Vec<Request>) {
        let (next, requests) = match action {
            PlannerAction::Connect(link) => (
                Planner {
                    link: Some(link),
                    ..self.clone()
                },
                vec![],
            ),
            PlannerAction::Start(scenario, mode) => self.start(scenario, mode),
            PlannerAction::Choose(algorithm, options) => (
                Planner {
                    algorithm,
                    options,
                    ..self.cleared()
                },
                vec![Request::Reset],
            ),
            PlannerAction::Pick(id) => (self.clone(), vec![Request::Pick(id)]),
            PlannerAction::ShowSearch(id) => (self.clone(), vec![Request::ShowSearch(id)]),
            PlannerAction::SetMode(mode) => (
                Planner {
                    mode,
                    ..self.clone()
                },
                vec![Request::SetPace(self.pace(mode))],
            ),
            PlannerAction::Step => (
                Planner {
                    mode: Mode::Paused,
                    ..self.clone()
                },
                vec![Request::Step],
            ),
            PlannerAction::Faster | PlannerAction::Slower => {
                let next = Planner {
                    watch_speed: match action {
                        PlannerAction::Faster => (self.watch_speed + 1).min(WATCH_SPEEDS.len() - 1),
                        _ => self.watch_speed.saturating_sub(1),
                    },
                    ..self.clone()
                };
                // A search being watched goes on at the new speed.
                let retune = (next.mode == Mode::Watching && next.result.is_none())
                    .then(|| Request::SetPace(next.pace(Mode::Watching)));
                (next, retune.into_iter().collect())
            }
            PlannerAction::Reset => (self.cleared(), vec![Request::Reset]),
            PlannerAction::Update(update) if update.run == self.run => (
                Planner {
                    worker_heard: true,
                    ..self.take(&update)
                },
                vec![],
            ),
            // An older search's last words.
            PlannerAction::Update(_) => {
                return (
                    Planner {
                        worker_heard: true,
                        ..self.clone()
                    },
                    vec![],
                )
            }
            PlannerAction::WorkerSilent(run) if self.awaiting_worker() == Some(run) => (
                Planner {
                    mode: Mode::Paused,
                    result: Some(Err(WORKER_SILENT.into())),
                    ..self.clone()
                },
                vec![],
            ),
            PlannerAction::WorkerSilent(_) => return (self.clone(), vec![]),
        };
        (
            Planner {
                version: next.version + 1,
                ..next
            },
            requests,
        )
    }
}

impl Reducible for Planner {
    type Action = PlannerAction;

    fn reduce(self: Rc<Self>, action: PlannerAction) -> Rc<Self> {
        if let PlannerAction::Update(update) = &action {
            if update.run != self.run {
                return self;
            }
        }
        let (next, requests) = self.apply(action);
        if let Some(link) = &next.link {
            for request in requests {
                link.send(request);
            }
        }
        Rc::new(next)
    }
}
