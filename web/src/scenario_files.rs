//! From the files a user opens to one scenario, using the core's readers only: one scenario
//! file, a map plus an agents file, a two-stage pair, or a MovingAI map plus scen. The
//! messages are the core's, prefixed with the file they are about.

use crate::browser::TextFile;
use planlab::io::{self, Document};
use planlab::plan::Plan;
use planlab::scenario::Scenario;
use planlab::search::outcome::Statistics;

/// Robots taken from a MovingAI `.scen` (its first rows), as the CLI's `--agents` default
/// would for a classroom-sized problem.
pub const MOVINGAI_AGENTS: usize = 8;

/// What a set of files turned out to hold.
#[derive(Clone, Debug, PartialEq)]
pub enum Imported {
    Scenario(Scenario),
    /// A plan (cbs_output.yaml) for the scenario on screen.
    Plan(Plan),
    /// A scenario and a plan for it, opened together.
    ScenarioAndPlan(Scenario, Plan),
}

/// What the files hold together, and a label saying where it came from: a scenario, a plan
/// (opened alone, for the scenario on screen), or one of each.
pub fn import_any(files: &[TextFile]) -> Result<(Imported, String), String> {
    let plan_at = files
        .iter()
        .enumerate()
        .find_map(|(k, f)| match io::detect(&f.name, &f.text) {
            Ok(Document::Plan(plan)) => Some((k, plan)),
            _ => None,
        });
    let Some((k, plan)) = plan_at else {
        return import(files).map(|(s, source)| (Imported::Scenario(s), source));
    };
    let rest: Vec<TextFile> = files
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != k)
        .map(|(_, f)| f.clone())
        .collect();
    if rest.is_empty() {
        return Ok((Imported::Plan(plan), files[k].name.clone()));
    }
    let (scenario, source) = import(&rest)?;
    io::check_plan_fits(&plan, &scenario).map_err(|m| format!("{}: {m}", files[k].name))?;
    Ok((
        Imported::ScenarioAndPlan(scenario, plan),
        format!("{source} + {}", files[k].name),
    ))
}

/// The scenario the files describe together, and a label saying where it came from.
pub fn import(files: &[TextFile]) -> Result<(Scenario, String), String> {
    let names = files
        .iter()
        .map(|f| f.name.as_str())
        .collect::<Vec<_>>()
        .join(" + ");
    let documents = files
        .iter()
        .map(|f| io::detect(&f.name, &f.text).map_err(|e| format!("{}: {e}", f.name)))
        .collect::<Result<Vec<_>, _>>()?;
    let scenario = match documents.as_slice() {
        [Document::Scenario(s)] => s.clone(),
        [Document::Map(grid), Document::Agents(agents)]
        | [Document::Agents(agents), Document::Map(grid)] => {
            io::combine(grid.clone(), agents.clone())
        }
        [Document::Scenario(_), Document::Scenario(_)] => two_stage(&files[0], &files[1])?,
        [Document::MovingAiMap(grid), Document::MovingAiScen(tasks)]
        | [Document::MovingAiScen(tasks), Document::MovingAiMap(grid)] => {
            let agents = io::movingai_agents(grid, tasks, MOVINGAI_AGENTS.min(tasks.len()))
                .map_err(|e| format!("{names}: {e}"))?;
            io::combine(grid.clone(), agents)
        }
        [single] => return Err(format!("{names}: {}", lonely(single))),
        [] => return Err("no file was given".into()),
        _ => {
            let kinds: Vec<String> = files
                .iter()
                .zip(&documents)
                .map(|(f, d)| format!("{} is {}", f.name, d.kind()))
                .collect();
            return Err(format!(
                "these files do not make one scenario ({}); open one scenario, a map with an \
                 agents file, a two-stage pair, or a MovingAI .map with its .scen",
                kinds.join(", ")
            ));
        }
    };
    Ok((scenario, names))
}

/// A two-stage pair in either order: the stage whose goals are the other's starts is first.
fn two_stage(a: &TextFile, b: &TextFile) -> Result<Scenario, String> {
    io::read_two_stage(&a.text, &b.text)
        .or_else(|first_error| io::read_two_stage(&b.text, &a.text).map_err(|_| first_error))
        .map_err(|e| format!("{} + {} as a two-stage pair: {e}", a.name, b.name))
}

/// Why a file that is only half a scenario cannot be shown alone.
fn lonely(document: &Document) -> String {
    match document {
        Document::Map(_) => {
            "this file holds only a map; open it together with an agents file".into()
        }
        Document::Agents(_) | Document::SimulationScene(_) => {
            format!(
                "this is {}; open it together with a map file",
                document.kind()
            )
        }
        Document::MovingAiMap(_) => {
            "a MovingAI map needs its .scen file too; open both together".into()
        }
        Document::MovingAiScen(_) => {
            "a MovingAI .scen needs its .map file too; open both together".into()
        }
        Document::Plan(_) => {
            "this is a plan (a schedule), not a scenario; open the scenario it was planned for"
                .into()
        }
        Document::Scenario(_) => "this is a scenario".into(),
    }
}

/// How a plan was found, for the `statistics` section `planlab plan` writes after it.
pub struct PlanningRecord<'a> {
    /// The command-line name of the planner (`cbs`, `cbs-staged`, `prioritised`).
    pub algorithm: &'a str,
    pub statistics: &'a Statistics,
    /// The page's own measurement of the planning time.
    pub runtime_s: f64,
}

/// cbs_output.yaml text of a plan, exactly what the CLI writes: `planlab plan` (but for
/// `runtime_s`) for a plan found here, the schedule alone for one that was opened.
pub fn to_cbs_output(plan: &Plan, found: Option<PlanningRecord>) -> String {
    match found {
        Some(r) => io::write_plan(
            plan,
            &[io::grid_statistics(r.algorithm, r.statistics, r.runtime_s)],
        ),
        None => io::write_plan(plan, &[]),
    }
}

/// The per-stage files the robot script loads (`cbs_output_fetch_1.yaml`, ...), named and
/// written as `planlab convert --split PLAN --scenario ENV -o cbs_output.yaml` writes them.
pub fn to_stage_files(scenario: &Scenario, plan: &Plan) -> Result<Vec<(String, String)>, String> {
    let stages = io::split_stages(scenario, plan).map_err(|e| e.to_string())?;
    Ok(stages
        .iter()
        .enumerate()
        .map(|(k, stage)| {
            (
                format!("cbs_output_fetch_{}.yaml", k + 1),
                io::write_plan(stage, &[]),
            )
        })
        .collect())
}

/// env.yaml text of a scenario, exactly what the CLI writes (also what localStorage and
/// share links hold).
pub fn to_env_yaml(scenario: &Scenario) -> String {
    io::write_scenario(scenario)
}
