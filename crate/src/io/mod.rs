//! Files in and out: the lab's YAML (scenarios, map-only and agents-only files, CBS
//! schedules), MovingAI benchmark maps and scenarios, and the per-stage schedule files the
//! robot scripts load. Readers take text and never panic, whatever it holds; every refusal is
//! a [`LoadError`] that says what is wrong and where.
//!
//! One file per format: [`scenario_yaml`] (env.yaml and friends), [`plan_yaml`]
//! (cbs_output.yaml), [`movingai`], [`stages`] (splitting a plan at its fetch points), and
//! [`detect`](fn@detect) here, which tells the browser's import what kind of file it was given.

mod emit;
mod error;
pub mod guard;
pub mod movingai;
mod node;
pub mod plan_yaml;
pub mod scenario_yaml;
pub mod stages;

pub use error::LoadError;
pub use movingai::{
    movingai_agents, read_movingai, read_movingai_map, read_movingai_scen, MovingAiTask,
};
pub use plan_yaml::{
    check_plan_fits, check_plan_on_map, grid_statistics, read_plan, rounded_seconds, write_plan,
};
pub use scenario_yaml::{
    combine, read_agents, read_map, read_scenario, read_two_stage, write_scenario,
};
pub use stages::{split_stages, StageError};

use crate::grid::Grid;
use crate::plan::Plan;
use crate::scenario::{Agent, Scenario};

/// File bytes as text, for the readers. Lab files are ASCII; anything that is not UTF-8 is
/// refused with the line where the first bad byte is (a binary file, or a Windows-1252 export).
/// Inputs larger than [`guard::MAX_INPUT_BYTES`] are refused before anything else.
pub fn decode(bytes: &[u8]) -> Result<&str, LoadError> {
    guard::check_size(bytes.len())?;
    std::str::from_utf8(bytes).map_err(|e| {
        let good = &bytes[..e.valid_up_to()];
        let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = good.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        LoadError::syntax(line, Some(column), "not UTF-8 text (a binary file?)")
    })
}

/// What an imported file turned out to be. The browser shows a scenario or a plan at once
/// and keeps half-documents (a map, agents, a MovingAI map or scenario list) until their
/// other half arrives.
#[derive(Clone, Debug, PartialEq)]
pub enum Document {
    /// `agents` and `map` (env.yaml, input.yaml, the benchmark instances).
    Scenario(Scenario),
    /// Only `map` (the course's final_challenge/env.yaml); agents come from another file.
    Map(Grid),
    /// Only `agents`, or `map:` left empty (actors.yaml); the map comes from another file.
    Agents(Vec<Agent>),
    /// A schedule with `schedule: {name: [{t, x, y}]}` (cbs_output.yaml).
    Plan(Plan),
    /// A MovingAI `.map`; its agents come from a `.scen`.
    MovingAiMap(Grid),
    /// A MovingAI `.scen`: one task per line, combined with its `.map` by
    /// [`movingai_agents`].
    MovingAiScen(Vec<MovingAiTask>),
    /// A PyBullet scene file (the course's `scene/*/*_env.yaml`): its `map.obstacles` places
    /// wall pieces by kind (`horizontal`, `vertical`, corners) at fractional positions for the
    /// 3-D simulation. Those are not grid cells, so only its agents are read; the grid of the
    /// same scene is in the file beside it without `_env`.
    SimulationScene(Vec<Agent>),
}

impl Document {
    /// A short name for messages ("a map-only file").
    pub fn kind(&self) -> &'static str {
        match self {
            Document::Scenario(_) => "a scenario",
            Document::Map(_) => "a map-only file",
            Document::Agents(_) => "an agents-only file",
            Document::Plan(_) => "a plan (schedule)",
            Document::MovingAiMap(_) => "a MovingAI map",
            Document::MovingAiScen(_) => "a MovingAI scenario list",
            Document::SimulationScene(_) => "a PyBullet scene (wall pieces, not grid cells)",
        }
    }
}

/// Reads any file planlab knows and says which kind it is. The file name decides for
/// MovingAI files (`.map`, `.scen`); otherwise the content does: a first line such as
/// `type octile` or `version 1` means MovingAI, anything else is read as YAML and classified
/// by its keys.
pub fn detect(file_name: &str, text: &str) -> Result<Document, LoadError> {
    let lower = file_name.to_ascii_lowercase();
    if lower.ends_with(".map") || movingai::looks_like_map(text) {
        return read_movingai_map(text).map(Document::MovingAiMap);
    }
    if lower.ends_with(".scen") || movingai::looks_like_scen(text) {
        return read_movingai_scen(text).map(Document::MovingAiScen);
    }
    let root = node::parse(text)?;
    let top = node::mapping(
        &root,
        "",
        "a mapping with `agents` and `map` (a scenario) or `schedule` (a plan)",
    )?;
    if node::get(top, "schedule").is_some() {
        return plan_yaml::plan_from(&root).map(Document::Plan);
    }
    let map = node::get(top, "map").filter(|m| !m.is_null());
    let has_agents = node::get(top, "agents").is_some();
    match (map, has_agents) {
        (Some(map), true) if scenario_yaml::is_wall_layout(map) => {
            scenario_yaml::scene_agents_from(&root).map(Document::SimulationScene)
        }
        (Some(_), true) => scenario_yaml::scenario_from(&root).map(Document::Scenario),
        (Some(_), false) => scenario_yaml::map_from(&root).map(Document::Map),
        (None, true) => scenario_yaml::agents_from(&root).map(Document::Agents),
        (None, false) => Err(LoadError::shape(
            "",
            format!(
                "not a planlab file: expected the keys `agents` and `map` (a scenario) or \
                 `schedule` (a plan), found {}",
                node::key_list(top)
            ),
        )),
    }
}
