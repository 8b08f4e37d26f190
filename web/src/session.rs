//! A grid-planner run as the page's Web Worker holds it (`planner_worker`), without the
//! transport: the page's [`Request`]s go in, [`Update`]s of what its views draw come out.
//! The session owns the core's planner (the front door, `planlab::search::planner`) and
//! works it in slices on the clock it is given; the page only applies the updates
//! (`crate::planner`), so a CBS node that takes 200 ms to replan never holds up a frame.
//!
//! Both ends are plain Rust, so the tests run a page and a session side by side with no
//! worker in between.

use crate::frame_budget::{run_slice, Flow, FRAME_BUDGET_MS};
use planlab::check::check_grid_plan;
use planlab::grid::Cell;
use planlab::plan::Plan;
use planlab::scenario::{AgentName, Scenario};
use planlab::search::cbs::{BanView, CbsEvent};
use planlab::search::outcome::{Outcome, Statistics};
use planlab::search::planner::{self as front, Algorithm, PlanEvent, PlannerOptions};
use planlab::search::watch::{NodeSearch, TreeNode};
use planlab::stepper::{Step, Stepper};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

/// Constraint-tree nodes drawn at most: the top of the tree, where the teaching happens (a
/// thousand boxes are a few milliseconds of canvas). A long search goes on below without
/// the tree being sent (and redrawn) again.
pub const DRAWN_NODES: usize = 1000;

/// New drawn nodes sent in one update at most: 200 nodes are about 45 KB of JSON, a few
/// milliseconds for the page to read, so a tree that appears whole (a slice of Run makes
/// thousands of nodes) reaches the page over several updates rather than in one long frame.
pub const TREE_NODES_PER_UPDATE: u32 = 200;

/// Time one slice of Run spends on steps before the session looks at its messages again,
/// in ms: short enough that Pause and a click on the tree are answered at once, long
/// enough that yielding costs little.
pub const RUN_SLICE_MS: f64 = 12.0;

/// How fast the session works.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Pace {
    #[default]
    Paused,
    /// This many steps per tick (a tick is about an animation frame), to watch the search.
    Watch(u32),
    /// As many steps as it can, in slices of [`RUN_SLICE_MS`].
    Run,
}

/// What the page asks of the session.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Request {
    /// Begin planning `scenario` afresh; the updates of this search carry `run`.
    Start {
        run: u64,
        scenario: Scenario,
        algorithm: Algorithm,
        options: PlannerOptions,
        pace: Pace,
    },
    /// One step, pausing first.
    Step,
    SetPace(Pace),
    /// Show this constraint-tree node's paths and conflict; asked again, let go of it.
    Pick(u32),
    /// Pick this node and re-run the low-level search that made it, to colour its cells.
    ShowSearch(u32),
    /// Forget the search.
    Reset,
}

/// The constraint-tree node whose details are shown, with the constraints that hold at it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShownNode {
    pub node: TreeNode,
    /// Those on the edges from the root down to it, root first.
    pub constraints: Vec<(usize, BanView)>,
}

/// How the search ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Finished {
    Solved {
        plan: Plan,
        statistics: Statistics,
        /// What the independent check (`planlab::check`) finds wrong with the plan.
        violations: Vec<String>,
    },
    /// Why there is no plan, in plain words.
    Failed(String),
}

/// What the page's views show of the search, as of the session's last slice. Everything is
/// sent each time except the drawn tree and the end, which come only when they change.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Update {
    /// The [`Request::Start`] this belongs to: the page drops what an older search says.
    pub run: u64,
    /// CT nodes expanded, or A* expansions, or the staged/prioritised planners' steps.
    pub expansions: u64,
    /// Time spent stepping, by the session's clock.
    pub elapsed_ms: f64,
    /// Constraint-tree nodes so far.
    pub tree_len: usize,
    /// Drawn nodes (the first [`DRAWN_NODES`]) new or changed since the last update, by
    /// id: the page puts each at its id, a new one just after the last it has (at most
    /// [`TREE_NODES_PER_UPDATE`] new ones an update).
    pub tree: Vec<TreeNode>,
    /// The CBS node expanded last.
    pub expanded: Option<u32>,
    /// The last CBS step in plain words (the core's [`CbsEvent::narrate`]).
    pub narration: Option<String>,
    pub picked: Option<u32>,
    /// The node picked, else the one expanded last.
    pub shown: Option<ShownNode>,
    /// The paths of the picked node (or of the node expanded last), one per robot.
    pub node_paths: Option<Vec<Vec<Cell>>>,
    /// Cells expanded and cells open but not expanded: A*'s own, or those of a CBS node's
    /// low-level search (see `node_search`).
    pub closed: Vec<Cell>,
    pub open: Vec<Cell>,
    /// The CBS node whose low-level search `closed` and `open` show.
    pub node_search: Option<NodeSearch>,
    /// EECBS's focal list, best first (empty for CBS).
    pub focal: Vec<u32>,
    /// The CBS node whose paths are the plan, once found.
    pub solution: Option<u32>,
    /// The end of the search, in the one update after it.
    pub finished: Option<Finished>,
}

impl Update {
    /// This update with what `older` brought that this one leaves out (the drawn nodes it
    /// sent, the end), so a page that renders only the newest of several updates misses
    /// nothing.
    pub fn after(self, older: Update) -> Update {
        if older.run != self.run {
            return self;
        }
        Update {
            tree: older.tree.into_iter().chain(self.tree).collect(),
            finished: self.finished.or(older.finished),
            ..self
        }
    }
}

/// One search and what is shown of it.
#[derive(Default)]
pub struct PlannerSession {
    run: u64,
    search: Option<front::Planner>,
    scenario: Option<Scenario>,
    names: Vec<AgentName>,
    pace: Pace,
    done: bool,
    expansions: u64,
    elapsed_ms: f64,
    expanded: Option<u32>,
    narration: Option<String>,
    picked: Option<u32>,
    /// The node whose paths are sent: the one picked or expanded last, none once a picked
    /// node is let go of (so the finished plan is seen on its own).
    paths_of: Option<u32>,
    /// A CBS node's low-level search, shown on request; A*'s cells come from the planner.
    node_search: Option<NodeSearch>,
    /// How many drawn nodes the page has been sent (ids `0..sent`).
    sent: u32,
    /// Nodes the page has that changed since the last update.
    touched: BTreeSet<u32>,
    finished: Option<Finished>,
}

impl PlannerSession {
    /// Whether the session has work to do without being asked: steps to take (Watch or
    /// Run, not done), or drawn nodes the page has not been sent yet.
    pub fn is_working(&self) -> bool {
        self.is_stepping() || self.tree_behind()
    }

    fn is_stepping(&self) -> bool {
        self.search.is_some() && !self.done && self.pace != Pace::Paused
    }

    /// Whether the page still lacks some of the drawn nodes.
    fn tree_behind(&self) -> bool {
        self.search
            .as_ref()
            .is_some_and(|s| (self.sent as usize) < s.tree_len().min(DRAWN_NODES))
    }

    pub fn pace(&self) -> Pace {
        self.pace
    }

    /// Answers a request; `None` when there is nothing to show (the search was forgotten).
    pub fn handle(&mut self, request: Request, clock: &mut dyn FnMut() -> f64) -> Option<Update> {
        match request {
            Request::Start {
                run,
                scenario,
                algorithm,
                options,
                pace,
            } => self.start(run, scenario, algorithm, options, pace, clock),
            Request::Step if !self.done => {
                self.pace = Pace::Paused;
                self.advance(1, f64::INFINITY, clock);
            }
            Request::SetPace(pace) if !self.done => self.pace = pace,
            Request::Step | Request::SetPace(_) => {}
            Request::Pick(id) if self.picked == Some(id) => {
                self.picked = None;
                self.paths_of = None;
                self.node_search = None;
            }
            Request::Pick(id) => self.select(id),
            Request::ShowSearch(id) => {
                self.select(id);
                self.node_search = self.search.as_ref().and_then(|s| s.node_search(id));
            }
            Request::Reset => {
                *self = PlannerSession::default();
                return None;
            }
        }
        Some(self.update())
    }

    /// One tick of work at the session's pace: Watch takes its steps (within a frame's
    /// budget, as the page did), Run steps for [`RUN_SLICE_MS`].
    pub fn work(&mut self, clock: &mut dyn FnMut() -> f64) {
        if !self.is_stepping() {
            return;
        }
        match self.pace {
            Pace::Paused => {}
            Pace::Watch(steps) => self.advance(steps.into(), FRAME_BUDGET_MS, clock),
            Pace::Run => self.advance(u64::MAX, RUN_SLICE_MS, clock),
        }
    }

    /// Sets the search up; what building the planner takes (its distance tables) counts as
    /// planning time, as `planlab bench` counts it.
    fn start(
        &mut self,
        run: u64,
        scenario: Scenario,
        algorithm: Algorithm,
        options: PlannerOptions,
        pace: Pace,
        clock: &mut dyn FnMut() -> f64,
    ) {
        let began = clock();
        *self = PlannerSession {
            run,
            pace,
            names: scenario.agents.iter().map(|a| a.name.clone()).collect(),
            ..PlannerSession::default()
        };
        if let Some(why) = front::cannot_plan(&scenario, algorithm) {
            return self.fail(why);
        }
        match front::planner(&scenario, algorithm, options) {
            Ok(planner) => {
                self.search = Some(planner);
                self.elapsed_ms = clock() - began;
            }
            Err(problems) => self.fail(problems.first().map_or_else(
                || "the scenario cannot be planned".into(),
                |p| p.to_string(),
            )),
        }
        self.scenario = Some(scenario);
    }

    fn fail(&mut self, why: String) {
        self.finished = Some(Finished::Failed(why));
        self.done = true;
        self.pace = Pace::Paused;
    }

    /// Takes up to `max_steps` steps, stopping once `budget_ms` has passed on `clock`.
    fn advance(&mut self, max_steps: u64, budget_ms: f64, clock: &mut dyn FnMut() -> f64) {
        let Some(search) = self.search.as_mut() else {
            return;
        };
        let (expansions, expanded, touched) =
            (&mut self.expansions, &mut self.expanded, &mut self.touched);
        // Only the slice's last CBS step is told: a slice may take thousands.
        let mut last_step = None;
        let mut outcome = None;
        let slice = run_slice(max_steps, budget_ms, clock, || match search.step() {
            Step::Working(event) => {
                record(&event, expansions, expanded, touched);
                if let PlanEvent::Cbs(step) = event {
                    last_step = Some(step);
                }
                Flow::More
            }
            Step::Finished(found) => {
                outcome = Some(found);
                Flow::Stop
            }
        });
        self.elapsed_ms += slice.elapsed_ms;
        if let Some(step) = last_step {
            self.narration = Some(step.narrate(&self.names));
        }
        self.paths_of = self.picked.or(self.expanded);
        if let Some(outcome) = outcome {
            self.finish(outcome);
        }
    }

    fn finish(&mut self, outcome: Outcome) {
        self.finished = Some(match outcome {
            Outcome::Solved(solution) => Finished::Solved {
                violations: self.scenario.as_ref().map_or_else(Vec::new, |s| {
                    check_grid_plan(s, &solution.plan)
                        .iter()
                        .map(ToString::to_string)
                        .collect()
                }),
                plan: solution.plan,
                statistics: solution.statistics,
            },
            other => Finished::Failed(other.describe()),
        });
        self.done = true;
        self.pace = Pace::Paused;
    }

    /// Shows node `id`'s paths over the grid, and no low-level search.
    fn select(&mut self, id: u32) {
        if self.search.as_ref().is_some_and(|s| s.tree_len() > 0) {
            self.picked = Some(id);
            self.paths_of = Some(id);
            self.node_search = None;
        }
    }

    /// What the views show now. Of the drawn tree, only what the page lacks or what changed
    /// is sent, and the end is sent once.
    pub fn update(&mut self) -> Update {
        let mut update = Update {
            run: self.run,
            expansions: self.expansions,
            elapsed_ms: self.elapsed_ms,
            expanded: self.expanded,
            narration: self.narration.clone(),
            picked: self.picked,
            node_search: self.node_search.clone(),
            finished: self.finished.take(),
            ..Update::default()
        };
        if let Some(search) = &self.search {
            update.tree_len = search.tree_len();
            let touched = std::mem::take(&mut self.touched);
            let drawn = search.tree_len().min(DRAWN_NODES) as u32;
            let sending = drawn.min(self.sent + TREE_NODES_PER_UPDATE);
            update.tree = touched
                .into_iter()
                .filter(|&id| id < self.sent)
                .chain(self.sent..sending)
                .filter_map(|id| search.tree_node(id))
                .collect();
            self.sent = sending;
            update.shown = self.picked.or(self.expanded).and_then(|id| {
                Some(ShownNode {
                    node: search.tree_node(id)?,
                    constraints: search.constraints_at(id),
                })
            });
            update.node_paths = self.paths_of.and_then(|id| search.node_paths(id));
            let cells = search
                .searched_cells()
                .or(self.node_search.as_ref().map(|s| &s.cells));
            if let Some(cells) = cells {
                update.closed = cells.closed();
                update.open = cells.open();
            }
            update.focal = search.focal_nodes();
            update.solution = search.solution_node();
        }
        update
    }
}

/// Counts one step's work, and notes the constraint-tree node it expanded and the drawn
/// nodes it touched.
fn record(
    event: &PlanEvent,
    expansions: &mut u64,
    expanded: &mut Option<u32>,
    touched: &mut BTreeSet<u32>,
) {
    let PlanEvent::Cbs(event) = event else {
        *expansions += 1;
        return;
    };
    let node = match event {
        CbsEvent::Root(root) => root,
        CbsEvent::Split { node, .. } | CbsEvent::Bypass { node, .. } => {
            *expansions += 1;
            node
        }
    };
    *expanded = Some(node.id);
    touched.extend(event.nodes().filter(|&id| (id as usize) < DRAWN_NODES));
}
