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
use planlab::search::distance::{AgentTask, SearchGrid};
use planlab::search::space_time_astar::SpaceTimeAstar;
use planlab::stepper::{Step, Stepper};
use std::cell::RefCell;
use std::collections::HashSet;
use std::rc::Rc;
use yew::Reducible;

/// Time a slice may take, in ms: well inside one 60 Hz frame, so drawing and input go on.
pub const FRAME_BUDGET_MS: f64 = 8.0;
/// Steps per frame offered for Play (watching the search).
pub const WATCH_SPEEDS: [u32; 6] = [1, 2, 5, 20, 100, 1000];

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
    stepper: Option<Rc<RefCell<SpaceTimeAstar>>>,
    pub scenario: Option<Rc<Scenario>>,
    pub mode: Mode,
    pub watch_speed: usize,
    pub expansions: u64,
    pub elapsed_ms: f64,
    /// Cells expanded so far (any time step), and cells put on the open list but not yet
    /// expanded, for colouring the grid.
    pub closed: Rc<Vec<Cell>>,
    pub open: Rc<Vec<Cell>>,
    /// The plan found, or why there is none (in plain words).
    pub result: Option<Result<Rc<Plan>, String>>,
    version: u64,
}

impl PartialEq for Planner {
    fn eq(&self, other: &Self) -> bool {
        self.version == other.version
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum PlannerAction {
    /// Begin planning this scenario (A* for one robot) in the given mode.
    Start(Rc<Scenario>, Mode),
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
            stepper: None,
            scenario: None,
            mode: Mode::Paused,
            watch_speed: 2,
            expansions: 0,
            elapsed_ms: 0.0,
            closed: Rc::default(),
            open: Rc::default(),
            result: None,
            version: 0,
        }
    }
}

/// Why the scenario cannot be planned by the planners the page has, or `None` if it can.
pub fn cannot_plan(scenario: &Scenario) -> Option<String> {
    if let Some(p) = scenario.validate().first() {
        return Some(format!("fix the problems first: {}", p.message));
    }
    (scenario.agents.len() != 1).then(|| {
        format!(
            "A* plans one robot; this scenario has {} (multi-robot planning is not in the playground yet)",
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
            scenario: Some(scenario.clone()),
            mode,
            version: self.version,
            ..Planner::default()
        };
        if let Some(why) = cannot_plan(&scenario) {
            next.result = Some(Err(why));
            return next;
        }
        let grid = SearchGrid::new(&scenario.grid);
        match AgentTask::new(&grid, &scenario.agents[0]) {
            Ok(task) => {
                next.stepper = Some(Rc::new(RefCell::new(SpaceTimeAstar::new(grid, &task, &[]))))
            }
            Err(unreachable) => next.result = Some(Err(format!("unsolvable: {unreachable}"))),
        }
        next
    }

    /// Takes steps until `max_steps` are done, the budget is spent or the search ends.
    fn advance(&self, max_steps: u32, budget_ms: f64) -> Planner {
        let mut next = self.clone();
        let (Some(stepper), Some(scenario)) = (&self.stepper, &self.scenario) else {
            return next;
        };
        let started = now_ms();
        let mut closed: HashSet<Cell> = self.closed.iter().copied().collect();
        let mut open: HashSet<Cell> = self.open.iter().copied().collect();
        let mut stepper = stepper.borrow_mut();
        for _ in 0..max_steps {
            match stepper.step() {
                Step::Working(event) => {
                    next.expansions += 1;
                    closed.insert(event.cell);
                    open.remove(&event.cell);
                    open.extend(
                        event
                            .opened
                            .iter()
                            .map(|&(c, _, _)| c)
                            .filter(|c| !closed.contains(c)),
                    );
                }
                Step::Finished(outcome) => {
                    next.result = Some(match outcome {
                        Some(path) => Ok(Rc::new(Plan::from_cell_paths(
                            scenario.agents.iter().map(|a| &a.name),
                            &[path],
                        ))),
                        None => Err(format!(
                            "unsolvable: robot {} has no path through its fetch points to its goal",
                            scenario.agents[0].name
                        )),
                    });
                    next.mode = Mode::Paused;
                    break;
                }
            }
            if now_ms() - started > budget_ms {
                break;
            }
        }
        next.elapsed_ms += now_ms() - started;
        let sorted = |set: HashSet<Cell>| {
            let mut v: Vec<Cell> = set.into_iter().collect();
            v.sort();
            Rc::new(v)
        };
        next.closed = sorted(closed);
        next.open = sorted(open);
        next
    }

    pub fn apply(&self, action: PlannerAction) -> Planner {
        let next = match action {
            PlannerAction::Start(scenario, mode) => self.start(scenario, mode),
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
