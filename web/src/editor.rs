//! The playground's editing state: the scenario being edited, the tool in hand, the selected
//! robot and the undo history. Pure Rust with no browser types, so every edit is a plain
//! function of (state, action) that the components dispatch and the tests call directly.
//!
//! The scenario itself is the core's [`Scenario`]; this module only decides how a click or a
//! drag changes it. Validation stays in the core ([`Scenario::validate`]).

use planlab::grid::{Cell, Grid, MAX_SIDE};
use planlab::scenario::{Agent, AgentName, Scenario, MAX_AGENTS};
use std::rc::Rc;
use yew::Reducible;

/// How many edits undo remembers. A 10 × 10 scenario is a few hundred bytes, so this is cheap.
const UNDO_DEPTH: usize = 200;

/// What a press on the grid does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tool {
    Wall,
    Erase,
    Start,
    Fetch,
    Goal,
}

impl Tool {
    pub const ALL: [Tool; 5] = [
        Tool::Wall,
        Tool::Erase,
        Tool::Start,
        Tool::Fetch,
        Tool::Goal,
    ];

    pub fn label(self) -> &'static str {
        match self {
            Tool::Wall => "Wall",
            Tool::Erase => "Erase",
            Tool::Start => "Start",
            Tool::Fetch => "Fetch",
            Tool::Goal => "Goal",
        }
    }

    /// The key that picks the tool (shown in its tooltip and in the "?" overlay).
    pub fn key(self) -> char {
        match self {
            Tool::Wall => 'w',
            Tool::Erase => 'e',
            Tool::Start => 's',
            Tool::Fetch => 'f',
            Tool::Goal => 'g',
        }
    }

    pub fn hint(self) -> &'static str {
        match self {
            Tool::Wall => "paint walls: click or drag",
            Tool::Erase => "erase walls: click or drag",
            Tool::Start => {
                "click: move the selected robot's start there; drag any start to move it"
            }
            Tool::Fetch => {
                "click: add a fetch point for the selected robot; drag any fetch point to move it"
            }
            Tool::Goal => "click: move the selected robot's goal there; drag any goal to move it",
        }
    }

    pub fn from_key(key: char) -> Option<Tool> {
        Tool::ALL.into_iter().find(|t| t.key() == key)
    }
}

/// One of a robot's markers on the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    Start,
    Fetch(usize),
    Goal,
}

/// What the pointer is doing between press and release.
#[derive(Clone, Debug, PartialEq)]
enum Gesture {
    /// Painting (true) or erasing (false) walls cell by cell.
    Paint(bool),
    /// Moving one marker of one robot.
    Drag { agent: usize, marker: Marker },
}

#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Replace the scenario (import, example, restore). Undoable, clears the error.
    Load {
        scenario: Scenario,
        source: String,
    },
    /// An import failed: show why, keep the scenario.
    ImportFailed(String),
    DismissError,
    SetTool(Tool),
    SelectRobot(usize),
    /// Pointer pressed on a cell: starts a stroke or a drag.
    Press(Cell),
    /// Pointer moved onto a cell while pressed.
    Hover(Cell),
    /// Pointer released: the whole stroke becomes one undo step.
    Release,
    AddRobot,
    RemoveRobot(usize),
    RemoveSelectedRobot,
    RemoveFetch {
        agent: usize,
        index: usize,
    },
    Resize {
        width: u32,
        height: u32,
    },
    ClearWalls,
    Undo,
    Redo,
}

/// One undo step: a scenario and what the header called it then, so undoing an import
/// brings back the old name as well as the old map.
#[derive(Clone, Debug, PartialEq)]
struct Snapshot {
    scenario: Rc<Scenario>,
    source: String,
}

/// The header's name for a scenario changed by hand since it was loaded.
fn edited(source: &str) -> String {
    if source.ends_with(EDITED) {
        source.to_owned()
    } else {
        format!("{source}{EDITED}")
    }
}

const EDITED: &str = " (edited)";

#[derive(Clone, Debug, PartialEq)]
pub struct Editor {
    pub scenario: Rc<Scenario>,
    /// Where the scenario came from ("final challenge", a file name), shown in the header;
    /// marked "(edited)" once changed by hand.
    pub source: String,
    pub tool: Tool,
    pub selected: usize,
    /// The message of the last failed import, shown until dismissed or replaced.
    pub import_error: Option<String>,
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    gesture: Option<Gesture>,
    /// The scenario as it was when the current press began, pushed to `undo` on release if
    /// the stroke changed anything.
    stroke_base: Option<Rc<Scenario>>,
}

impl Editor {
    pub fn new(scenario: Scenario, source: impl Into<String>) -> Self {
        Editor {
            scenario: Rc::new(scenario),
            source: source.into(),
            tool: Tool::Wall,
            selected: 0,
            import_error: None,
            undo: Vec::new(),
            redo: Vec::new(),
            gesture: None,
            stroke_base: None,
        }
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// True between a press and its release.
    pub fn is_pressed(&self) -> bool {
        self.stroke_base.is_some()
    }

    /// The state after `action`; `None` when nothing changed, so the view need not redraw.
    pub fn apply(&self, action: Action) -> Option<Editor> {
        let mut next = self.clone();
        match action {
            Action::Load { scenario, source } => {
                next.commit(scenario, source);
                next.import_error = None;
                next.selected = 0;
            }
            Action::ImportFailed(message) => next.import_error = Some(message),
            Action::DismissError => next.import_error = None,
            Action::SetTool(tool) => next.tool = tool,
            Action::SelectRobot(i) if i < self.scenario.agents.len() => next.selected = i,
            Action::SelectRobot(_) => return None,
            Action::Press(cell) => next.press(cell),
            Action::Hover(cell) => next.hover(cell),
            Action::Release => next.release(),
            Action::AddRobot => {
                let scenario = with_new_robot(&self.scenario)?;
                next.selected = scenario.agents.len() - 1;
                next.edit(scenario);
            }
            Action::RemoveSelectedRobot => return self.apply(Action::RemoveRobot(self.selected)),
            Action::RemoveRobot(i) => {
                if i >= self.scenario.agents.len() {
                    return None;
                }
                let mut scenario = (*self.scenario).clone();
                scenario.agents.remove(i);
                next.selected = self.selected.min(scenario.agents.len().saturating_sub(1));
                next.edit(scenario);
            }
            Action::RemoveFetch { agent, index } => {
                let mut scenario = (*self.scenario).clone();
                let fetch = &mut scenario.agents.get_mut(agent)?.fetch;
                if index >= fetch.len() {
                    return None;
                }
                fetch.remove(index);
                next.edit(scenario);
            }
            Action::Resize { width, height } => next.edit(resized(&self.scenario, width, height)?),
            Action::ClearWalls => {
                let mut scenario = (*self.scenario).clone();
                scenario.grid =
                    Grid::new(scenario.grid.width().into(), scenario.grid.height().into())
                        .expect("the current size is valid");
                next.edit(scenario);
            }
            Action::Undo => {
                let previous = next.undo.pop()?;
                let now = next.restore(previous);
                next.redo.push(now);
            }
            Action::Redo => {
                let later = next.redo.pop()?;
                let now = next.restore(later);
                next.undo.push(now);
            }
        }
        (next != *self).then_some(next)
    }

    /// Makes `scenario`, called `source`, current as one undoable step (a no-op when both
    /// are the same).
    fn commit(&mut self, scenario: Scenario, source: String) {
        if scenario == *self.scenario && source == self.source {
            return;
        }
        let previous = self.snapshot();
        self.scenario = Rc::new(scenario);
        self.source = source;
        self.push_undo(previous);
    }

    /// An edit by hand: the scenario changes and keeps its name, marked edited.
    fn edit(&mut self, scenario: Scenario) {
        if scenario != *self.scenario {
            let source = edited(&self.source);
            self.commit(scenario, source);
        }
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            scenario: self.scenario.clone(),
            source: self.source.clone(),
        }
    }

    /// Makes `snapshot` current and returns what was current (for the other stack).
    fn restore(&mut self, snapshot: Snapshot) -> Snapshot {
        let now = self.snapshot();
        self.scenario = snapshot.scenario;
        self.source = snapshot.source;
        self.clamp_selection();
        now
    }

    fn push_undo(&mut self, previous: Snapshot) {
        self.undo.push(previous);
        if self.undo.len() > UNDO_DEPTH {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    fn clamp_selection(&mut self) {
        self.selected = self
            .selected
            .min(self.scenario.agents.len().saturating_sub(1));
    }

    fn press(&mut self, cell: Cell) {
        if !self.scenario.grid.in_bounds(cell) {
            return;
        }
        self.stroke_base = Some(self.scenario.clone());
        self.gesture = match self.tool {
            Tool::Wall => Some(Gesture::Paint(true)),
            Tool::Erase => Some(Gesture::Paint(false)),
            Tool::Start | Tool::Fetch | Tool::Goal => {
                match marker_at(&self.scenario, cell, self.tool) {
                    Some((agent, marker)) => {
                        self.selected = agent;
                        Some(Gesture::Drag { agent, marker })
                    }
                    None => self.place_new_marker(cell),
                }
            }
        };
        self.hover(cell);
    }

    /// Puts the tool's marker for the selected robot on an empty cell and starts dragging it.
    fn place_new_marker(&mut self, cell: Cell) -> Option<Gesture> {
        let agent = self.selected;
        let scenario = Rc::make_mut(&mut self.scenario);
        let robot = scenario.agents.get_mut(agent)?;
        let marker = match self.tool {
            Tool::Start => Marker::Start,
            Tool::Goal => Marker::Goal,
            Tool::Fetch => {
                robot.fetch.push(cell);
                Marker::Fetch(robot.fetch.len() - 1)
            }
            Tool::Wall | Tool::Erase => return None,
        };
        Some(Gesture::Drag { agent, marker })
    }

    fn hover(&mut self, cell: Cell) {
        if !self.scenario.grid.in_bounds(cell) {
            return;
        }
        match self.gesture {
            Some(Gesture::Paint(blocked)) if self.scenario.grid.is_blocked(cell) != blocked => {
                Rc::make_mut(&mut self.scenario)
                    .grid
                    .set_blocked(cell, blocked);
            }
            Some(Gesture::Drag { agent, marker }) => {
                let Some(robot) = self.scenario.agents.get(agent) else {
                    return;
                };
                if marker_cell(robot, marker) == Some(cell) {
                    return;
                }
                let robot = &mut Rc::make_mut(&mut self.scenario).agents[agent];
                match marker {
                    Marker::Start => robot.start = cell,
                    Marker::Goal => robot.goal = cell,
                    Marker::Fetch(k) => robot.fetch[k] = cell,
                }
            }
            Some(Gesture::Paint(_)) | None => {}
        }
    }

    fn release(&mut self) {
        self.gesture = None;
        if let Some(base) = self.stroke_base.take() {
            if *base != *self.scenario {
                self.push_undo(Snapshot {
                    scenario: base,
                    source: self.source.clone(),
                });
                self.source = edited(&self.source);
            }
        }
    }
}

impl Reducible for Editor {
    type Action = Action;

    fn reduce(self: Rc<Self>, action: Action) -> Rc<Self> {
        match self.apply(action) {
            Some(next) => Rc::new(next),
            // The same Rc tells yew nothing changed, so nothing is redrawn.
            None => self,
        }
    }
}

fn marker_cell(robot: &Agent, marker: Marker) -> Option<Cell> {
    match marker {
        Marker::Start => Some(robot.start),
        Marker::Goal => Some(robot.goal),
        Marker::Fetch(k) => robot.fetch.get(k).copied(),
    }
}

/// The marker of the tool's kind at `cell` (a start for the Start tool, and so on), the one
/// drawn on top if several robots share the cell: later robots are drawn over earlier ones.
/// Only the tool's kind, so that adding a fetch point on a cell where a goal sits adds it
/// instead of grabbing the goal.
pub fn marker_at(scenario: &Scenario, cell: Cell, tool: Tool) -> Option<(usize, Marker)> {
    scenario
        .agents
        .iter()
        .enumerate()
        .rev()
        .find_map(|(i, robot)| match tool {
            Tool::Start => (robot.start == cell).then_some((i, Marker::Start)),
            Tool::Goal => (robot.goal == cell).then_some((i, Marker::Goal)),
            Tool::Fetch => robot
                .fetch
                .iter()
                .rposition(|&f| f == cell)
                .map(|k| (i, Marker::Fetch(k))),
            Tool::Wall | Tool::Erase => None,
        })
}

/// The scenario with one more robot, named in the style of the others, starting and ending
/// on free cells nobody else uses (start from the bottom left, goal from the top right).
/// `None` when the scenario is full or no two such cells exist.
fn with_new_robot(scenario: &Scenario) -> Option<Scenario> {
    if scenario.agents.len() >= MAX_AGENTS {
        return None;
    }
    let grid = &scenario.grid;
    let taken = |c: Cell| {
        scenario
            .agents
            .iter()
            .any(|a| a.start == c || a.goal == c || a.fetch.contains(&c))
    };
    let usable: Vec<Cell> = (0..grid.cell_count())
        .map(|i| grid.cell_at(i))
        .filter(|&c| grid.is_free(c) && !taken(c))
        .collect();
    let start = *usable.first()?;
    let goal = *usable.iter().rev().find(|&&c| c != start)?;
    let mut next = scenario.clone();
    next.agents
        .push(Agent::new(next_name(scenario), start, goal));
    Some(next)
}

/// Integers when every robot has an integer name (as the lab writes them), else `agentN`.
fn next_name(scenario: &Scenario) -> AgentName {
    let ints: Option<Vec<i64>> = scenario
        .agents
        .iter()
        .map(|a| match a.name {
            AgentName::Int(n) => Some(n),
            AgentName::Str(_) => None,
        })
        .collect();
    match ints {
        Some(ints) => AgentName::Int(ints.into_iter().max().map_or(1, |m| m + 1)),
        None => (0..)
            .map(|k| AgentName::Str(format!("agent{k}")))
            .find(|name| scenario.agent_index(name).is_none())
            .expect("some agentN is free"),
    }
}

/// The scenario on a grid of another size: walls inside the new size are kept, robots keep
/// their cells (any now outside the grid are reported by validation, where they can be seen
/// and fixed). `None` for a size outside 1..=MAX_SIDE.
fn resized(scenario: &Scenario, width: u32, height: u32) -> Option<Scenario> {
    if !(1..=MAX_SIDE).contains(&width) || !(1..=MAX_SIDE).contains(&height) {
        return None;
    }
    let mut grid = Grid::new(width.into(), height.into()).ok()?;
    for wall in scenario.grid.obstacles() {
        grid.set_blocked(wall, true);
    }
    Some(Scenario::new(grid, scenario.agents.clone()))
}

/// The robot marker a validation problem is about, read from its path (`agents[1].goal`,
/// `agents[0].fetch[2]`), so the view can ring the cell where the problem is.
pub fn problem_marker(at: &str) -> Option<(usize, Marker)> {
    let rest = at.strip_prefix("agents[")?;
    let (index, field) = rest.split_once("].")?;
    let agent = index.parse().ok()?;
    let marker = match field {
        "start" => Marker::Start,
        "goal" => Marker::Goal,
        _ => Marker::Fetch(
            field
                .strip_prefix("fetch[")?
                .strip_suffix(']')?
                .parse()
                .ok()?,
        ),
    };
    Some((agent, marker))
}

/// The cell of a robot's marker, if the robot and marker exist.
pub fn marker_position(scenario: &Scenario, agent: usize, marker: Marker) -> Option<Cell> {
    marker_cell(scenario.agents.get(agent)?, marker)
}
