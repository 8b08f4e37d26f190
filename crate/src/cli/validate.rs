//! `planlab validate`: load a scenario and list every problem with it.

use super::files::{located, read_text, report_problems};
use planlab::io::{self, Document};
use planlab::scenario::Scenario;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Load a file and print every problem with it.
///
/// A scenario (agents + map) is checked as a plan input: starts, fetch points and goals
/// inside the grid and off obstacles, no two robots sharing a start or a goal, unique names,
/// at least one and at most 1000 agents. Other files planlab reads (a map-only env.yaml, an
/// agents-only actors.yaml, a cbs_output.yaml schedule, MovingAI .map/.scen) are loaded and
/// summarised. Problems go to stderr, one per line, and the exit code is 1; a file without
/// problems gets a one-line summary on stdout and exit code 0.
#[derive(clap::Args)]
#[command(after_help = "Examples (from the repository's folder):\n  \
    planlab validate static/scenarios/final_challenge.yaml\n  \
    planlab validate tests/fixtures/lab/course/turtlebot_simulation_pybullet/final_challenge/env.yaml \
    --agents tests/fixtures/lab/course/turtlebot_simulation_pybullet/final_challenge/actors.yaml")]
pub struct Args {
    /// The file to check: a scenario, or with --agents a map file (env.yaml).
    pub file: PathBuf,
    /// An agents file (actors.yaml) whose robots are placed on FILE's map.
    #[arg(long, value_name = "AGENTS_FILE")]
    pub agents: Option<PathBuf>,
}

pub fn run(args: Args) -> ExitCode {
    let outcome = match &args.agents {
        Some(agents) => map_and_agents(&args.file, agents),
        None => single(&args.file),
    };
    match outcome {
        Ok(summary) => {
            println!("{summary}");
            ExitCode::SUCCESS
        }
        Err(problems) => report_problems(&problems),
    }
}

fn map_and_agents(map_file: &Path, agents_file: &Path) -> Result<String, Vec<String>> {
    let map_text = read_text(map_file).map_err(|e| vec![e])?;
    let agents_text = read_text(agents_file).map_err(|e| vec![e])?;
    let grid = io::read_map(&map_text).map_err(|e| vec![located(map_file, e)])?;
    let agents = io::read_agents(&agents_text).map_err(|e| vec![located(agents_file, e)])?;
    // Every problem is about an agent, so it is reported against the agents file.
    let scenario = io::combine(grid, agents);
    checked(&scenario, agents_file)
        .map(|s| format!("{} + {}: {s}", map_file.display(), agents_file.display()))
}

fn single(file: &Path) -> Result<String, Vec<String>> {
    let text = read_text(file).map_err(|e| vec![e])?;
    let name = file
        .file_name()
        .map_or(String::new(), |n| n.to_string_lossy().into_owned());
    let doc = io::detect(&name, &text).map_err(|e| vec![located(file, e)])?;
    let shown = file.display();
    let kind = doc.kind();
    let summary = match doc {
        Document::Scenario(s) => return checked(&s, file).map(|s| format!("{shown}: {s}")),
        Document::Map(g) | Document::MovingAiMap(g) => format!(
            "{shown}: {kind} with a {} × {} grid and {} obstacles loads fine; \
             give its agents with --agents to check a scenario",
            g.width(),
            g.height(),
            g.obstacle_count()
        ),
        Document::Agents(a) => format!(
            "{shown}: an agents-only file with {} agents loads fine; check it on a map with \
             `planlab validate MAP --agents {shown}`",
            a.len()
        ),
        Document::SimulationScene(a) => format!(
            "{shown}: a PyBullet scene with {} agents; its walls are 3-D wall pieces, not grid \
             cells, so validate the grid file beside it (without `_env`)",
            a.len()
        ),
        Document::Plan(p) => format!(
            "{shown}: a plan for {} agents loads fine (cost {}, makespan {}, {} coordinates)",
            p.agents.len(),
            p.lab_cost(),
            p.makespan(),
            match p.coords {
                planlab::plan::Coords::Grid => "grid",
                planlab::plan::Coords::Continuous => "continuous",
            }
        ),
        Document::MovingAiScen(tasks) => format!(
            "{shown}: a MovingAI scenario list with {} tasks loads fine; \
             make a scenario with `planlab convert --map MAP --scen {shown} --agents K -o OUT`",
            tasks.len()
        ),
    };
    Ok(summary)
}

/// The scenario's one-line summary, or every problem, each prefixed with `file`.
pub fn checked(s: &Scenario, file: &Path) -> Result<String, Vec<String>> {
    let problems = s.validate();
    if !problems.is_empty() {
        return Err(problems
            .iter()
            .map(|p| format!("{}: {p}", file.display()))
            .collect());
    }
    let fetch: usize = s.agents.iter().map(|a| a.fetch.len()).sum();
    Ok(format!(
        "ok: {} × {} grid, {} obstacles, {} agents, {fetch} fetch points",
        s.grid.width(),
        s.grid.height(),
        s.grid.obstacle_count(),
        s.agents.len()
    ))
}
