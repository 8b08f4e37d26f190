//! The lab's scenario files: `agents` (name, start, goal, and our optional `fetch`) and
//! `map` (dimensions, obstacles). Some files hold only one half: the course's
//! `final_challenge/env.yaml` only the map, `actors.yaml` only the agents.
//!
//! Obstacles may be written as `!!python/tuple`, block lists or flow lists; serde_yaml reads
//! all three as a two-item list. Shape problems the file itself can be blamed for (wrong
//! types, a grid that is too big, an obstacle outside it) are refused here; problems of the
//! scenario as a plan (a start on an obstacle, two shared goals) are left to
//! [`Scenario::validate`], so that `planlab validate` can list all of them at once.

use super::{emit, node, LoadError};
use crate::grid::{Cell, Grid};
use crate::scenario::{Agent, AgentName, Scenario, MAX_AGENTS};
use serde_yaml::Value;
use std::collections::HashSet;
use std::fmt::Write as _;

const SCENARIO_SHAPE: &str = "a mapping with `agents` and `map`";

/// A scenario file with both `agents` and `map` (env.yaml, input.yaml).
pub fn read_scenario(text: &str) -> Result<Scenario, LoadError> {
    scenario_from(&node::parse(text)?)
}

/// The map of a map-only file; a full scenario file is accepted too (its agents are not
/// read).
pub fn read_map(text: &str) -> Result<Grid, LoadError> {
    map_from(&node::parse(text)?)
}

/// The agents of an agents-only file (actors.yaml, or `map:` left empty); from a full
/// scenario file, its agents (the map is not read).
pub fn read_agents(text: &str) -> Result<Vec<Agent>, LoadError> {
    agents_from(&node::parse(text)?)
}

/// A map from one file and agents from another, as one scenario.
pub fn combine(map: Grid, agents: Vec<Agent>) -> Scenario {
    Scenario::new(map, agents)
}

pub(crate) fn scenario_from(root: &Value) -> Result<Scenario, LoadError> {
    let top = node::mapping(root, "", SCENARIO_SHAPE)?;
    let map_key = node::get(top, "map");
    match (map_key.filter(|m| !m.is_null()), node::get(top, "agents")) {
        (Some(map), Some(agents)) => Ok(Scenario::new(grid(map, "map")?, agent_list(agents)?)),
        (None, Some(_)) => Err(LoadError::shape(
            "map",
            format!(
                "{}; this is an agents-only file (like actors.yaml): \
                 load it together with a map file",
                if map_key.is_some() {
                    "empty"
                } else {
                    "missing"
                }
            ),
        )),
        (Some(_), None) => Err(LoadError::shape(
            "agents",
            "missing; this is a map-only file (like env.yaml): \
             load it together with an agents file",
        )),
        (None, None) => Err(LoadError::shape(
            "",
            format!("expected {SCENARIO_SHAPE}, found {}", node::key_list(top)),
        )),
    }
}

pub(crate) fn map_from(root: &Value) -> Result<Grid, LoadError> {
    let top = node::mapping(root, "", "a mapping with `map`")?;
    match node::get(top, "map") {
        Some(m) if !m.is_null() => grid(m, "map"),
        found => Err(LoadError::shape(
            "map",
            format!(
                "{}; this file has no map",
                if found.is_some() { "empty" } else { "missing" }
            ),
        )),
    }
}

pub(crate) fn agents_from(root: &Value) -> Result<Vec<Agent>, LoadError> {
    let top = node::mapping(root, "", "a mapping with `agents`")?;
    let agents = node::required(top, "agents", "")?;
    agent_list(agents)
}

/// A `map` whose `obstacles` is a mapping of wall-piece kinds: the course's PyBullet scene
/// files (`scene/*/*_env.yaml`), which place 3-D wall pieces rather than blocking cells.
pub(crate) fn is_wall_layout(map: &Value) -> bool {
    matches!(map.get("obstacles"), Some(Value::Mapping(_)))
}

/// The agents of a PyBullet scene file, after checking that its `map.obstacles` has the
/// scene's shape: piece kinds (text) mapped to lists of `[x, y]` numbers (or left empty).
pub(crate) fn scene_agents_from(root: &Value) -> Result<Vec<Agent>, LoadError> {
    let top = node::mapping(root, "", SCENARIO_SHAPE)?;
    let map = node::required(top, "map", "")?;
    let m = node::mapping(map, "map", "a mapping with `dimensions` and `obstacles`")?;
    node::only_keys(m, "map", &["dimensions", "obstacles"])?;
    let pieces = node::mapping(
        node::required(m, "obstacles", "map")?,
        "map.obstacles",
        "wall pieces by kind",
    )?;
    for (kind, list) in pieces {
        let Some(name) = kind.as_str() else {
            return Err(LoadError::shape(
                "map.obstacles",
                format!(
                    "expected a wall-piece kind such as `horizontal`, found {}",
                    node::describe(kind)
                ),
            ));
        };
        let at = node::join("map.obstacles", name);
        let items = match list {
            Value::Null => &[][..],
            other => node::sequence(other, &at, "a list of [x, y] positions")?,
        };
        for (i, item) in items.iter().enumerate() {
            let numbers = match item {
                Value::Sequence(xy) if xy.len() == 2 => {
                    xy.iter().all(|v| v.as_f64().is_some_and(f64::is_finite))
                }
                _ => false,
            };
            if !numbers {
                return Err(LoadError::shape(
                    format!("{at}[{i}]"),
                    format!(
                        "expected an [x, y] position (two numbers), found {}",
                        node::describe(item)
                    ),
                ));
            }
        }
    }
    agents_from(root)
}

fn grid(map: &Value, at: &str) -> Result<Grid, LoadError> {
    let m = node::mapping(map, at, "a mapping with `dimensions` and `obstacles`")?;
    node::only_keys(m, at, &["dimensions", "obstacles"])?;
    let dims_at = node::join(at, "dimensions");
    let dims = node::required(m, "dimensions", at)?;
    let (width, height) = match dims {
        Value::Sequence(items) if items.len() == 2 => {
            match (node::unsigned(&items[0]), node::unsigned(&items[1])) {
                (Some(w), Some(h)) => (w, h),
                _ => return Err(bad_dimensions(&dims_at, dims)),
            }
        }
        _ => return Err(bad_dimensions(&dims_at, dims)),
    };
    let mut grid =
        Grid::new(width, height).map_err(|e| LoadError::shape(&dims_at, e.to_string()))?;
    let obstacles_at = node::join(at, "obstacles");
    let obstacles = match node::get(m, "obstacles") {
        None | Some(Value::Null) => &[][..],
        Some(Value::Mapping(_)) => {
            return Err(LoadError::shape(
                obstacles_at,
                "these are PyBullet wall pieces by kind (`horizontal`, `vertical`, corners) \
                 at fractional positions, not grid cells; the grid of this scene is in the \
                 file beside it without `_env`",
            ))
        }
        Some(list) => node::sequence(list, &obstacles_at, "a list of [x, y] cells")?,
    };
    for (i, o) in obstacles.iter().enumerate() {
        let at = format!("{obstacles_at}[{i}]");
        let c = node::cell(o, &at)?;
        if !grid.set_blocked(c, true) {
            return Err(LoadError::shape(
                at,
                format!(
                    "obstacle {c} is outside the {} × {} grid",
                    grid.width(),
                    grid.height()
                ),
            ));
        }
    }
    Ok(grid)
}

fn bad_dimensions(at: &str, found: &Value) -> LoadError {
    LoadError::shape(
        at,
        format!(
            "expected [width, height] whole numbers, found {}",
            node::describe(found)
        ),
    )
}

fn agent_list(v: &Value) -> Result<Vec<Agent>, LoadError> {
    let items = match v {
        Value::Null => return Ok(Vec::new()),
        other => node::sequence(other, "agents", "a list of agents")?,
    };
    if items.len() > MAX_AGENTS {
        return Err(LoadError::shape(
            "agents",
            format!(
                "{} agents is more than the {MAX_AGENTS} allowed",
                items.len()
            ),
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, a)| agent(a, &format!("agents[{i}]")))
        .collect()
}

fn agent(v: &Value, at: &str) -> Result<Agent, LoadError> {
    let m = node::mapping(v, at, "an agent with `name`, `start` and `goal`")?;
    node::only_keys(m, at, &["name", "start", "fetch", "goal"])?;
    let name = node::agent_name(node::required(m, "name", at)?, &node::join(at, "name"))?;
    let start = node::cell(node::required(m, "start", at)?, &node::join(at, "start"))?;
    let fetch_at = node::join(at, "fetch");
    let fetch = match node::get(m, "fetch") {
        None | Some(Value::Null) => Vec::new(),
        Some(list) => node::sequence(list, &fetch_at, "a list of [x, y] fetch points")?
            .iter()
            .enumerate()
            .map(|(k, c)| node::cell(c, &format!("{fetch_at}[{k}]")))
            .collect::<Result<_, _>>()?,
    };
    let goal = node::cell(node::required(m, "goal", at)?, &node::join(at, "goal"))?;
    Ok(Agent {
        name,
        start,
        fetch,
        goal,
    })
}

/// A fetch task the lab planned as two files, as one scenario: stage 1's goals become fetch
/// points, stage 2 must start at them and its goals are the final goals. Stage 2 may leave
/// out the map (it then shares stage 1's). Robots are paired by name; anything that does
/// not line up is refused, naming the robot and the cell.
pub fn read_two_stage(stage1: &str, stage2: &str) -> Result<Scenario, LoadError> {
    let (map1, first) = stage_parts(stage1).map_err(|e| e.in_document("stage 1"))?;
    let grid = map1.ok_or_else(|| {
        LoadError::shape("map", "missing; the first stage must hold the map").in_document("stage 1")
    })?;
    let (map2, second) = stage_parts(stage2).map_err(|e| e.in_document("stage 2"))?;
    if let Some(map2) = map2 {
        same_map(&grid, &map2)?;
    }
    unique_names(&first, "stage 1")?;
    unique_names(&second, "stage 2")?;
    if let Some(extra) = second
        .iter()
        .find(|b| !first.iter().any(|a| a.name == b.name))
    {
        return Err(LoadError::mismatch(format!(
            "robot {} is in stage 2 but not in stage 1",
            extra.name
        )));
    }
    let mut agents = Vec::with_capacity(first.len());
    for a in first {
        let Some(b) = second.iter().find(|b| b.name == a.name) else {
            return Err(LoadError::mismatch(format!(
                "robot {} is in stage 1 but not in stage 2",
                a.name
            )));
        };
        if b.start != a.goal {
            return Err(LoadError::mismatch(format!(
                "robot {}: stage 2 starts at {}, but stage 1 ends at {}; \
                 stage 2 must start where stage 1 ends",
                a.name, b.start, a.goal
            )));
        }
        let mut fetch = a.fetch;
        fetch.push(a.goal);
        fetch.extend(b.fetch.iter().copied());
        agents.push(Agent {
            name: a.name,
            start: a.start,
            fetch,
            goal: b.goal,
        });
    }
    Ok(Scenario::new(grid, agents))
}

/// A stage file's map (if it has one) and agents.
fn stage_parts(text: &str) -> Result<(Option<Grid>, Vec<Agent>), LoadError> {
    let root = node::parse(text)?;
    let top = node::mapping(&root, "", SCENARIO_SHAPE)?;
    let map = match node::get(top, "map") {
        Some(m) if !m.is_null() => Some(grid(m, "map")?),
        _ => None,
    };
    Ok((map, agents_from(&root)?))
}

fn same_map(a: &Grid, b: &Grid) -> Result<(), LoadError> {
    if (a.width(), a.height()) != (b.width(), b.height()) {
        return Err(LoadError::mismatch(format!(
            "the stages have different maps: stage 1 is {} × {}, stage 2 is {} × {}",
            a.width(),
            a.height(),
            b.width(),
            b.height()
        )));
    }
    let differs = (0..a.cell_count())
        .map(|i| a.cell_at(i))
        .find(|&c| a.is_blocked(c) != b.is_blocked(c));
    match differs {
        None => Ok(()),
        Some(c) => {
            let state = |g: &Grid| {
                if g.is_blocked(c) {
                    "an obstacle"
                } else {
                    "free"
                }
            };
            Err(LoadError::mismatch(format!(
                "the stages have different maps: {c} is {} in stage 1 but {} in stage 2",
                state(a),
                state(b)
            )))
        }
    }
}

fn unique_names(agents: &[Agent], stage: &str) -> Result<(), LoadError> {
    let mut seen: HashSet<&AgentName> = HashSet::new();
    match agents.iter().find(|a| !seen.insert(&a.name)) {
        None => Ok(()),
        Some(a) => Err(LoadError::mismatch(format!(
            "{stage} names robot {} twice; the stages are paired by robot name",
            a.name
        ))),
    }
}

/// The scenario as env.yaml: agents with `name`, `start`, `fetch` (only when there are fetch
/// points) and `goal`, then the map with obstacles as plain `[x, y]` lists in row order. No
/// tags, so PyYAML's `safe_load` reads it as well as the lab's `FullLoader`.
pub fn write_scenario(s: &Scenario) -> String {
    let mut out = String::new();
    if s.agents.is_empty() {
        out.push_str("agents: []\n");
    } else {
        out.push_str("agents:\n");
    }
    for a in &s.agents {
        let _ = writeln!(out, "- name: {}", emit::name(&a.name));
        let _ = writeln!(out, "  start: {}", emit::cell(a.start));
        if !a.fetch.is_empty() {
            let points: Vec<String> = a.fetch.iter().map(|&c| emit::cell(c)).collect();
            let _ = writeln!(out, "  fetch: [{}]", points.join(", "));
        }
        let _ = writeln!(out, "  goal: {}", emit::cell(a.goal));
    }
    out.push_str("map:\n");
    let _ = writeln!(
        out,
        "  dimensions: [{}, {}]",
        s.grid.width(),
        s.grid.height()
    );
    let obstacles: Vec<Cell> = s.grid.obstacles().collect();
    if obstacles.is_empty() {
        out.push_str("  obstacles: []\n");
    } else {
        out.push_str("  obstacles:\n");
        for c in obstacles {
            let _ = writeln!(out, "  - {}", emit::cell(c));
        }
    }
    out
}
