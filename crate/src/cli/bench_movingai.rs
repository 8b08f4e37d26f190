//! `planlab bench --map F.map --scen F.scen --agents 10,20,…`: the MovingAI convention, the
//! first k tasks of each scen file as one instance per k, under a per-instance time limit.

use super::files::{located, read_text};
use super::planning::PlanningArgs;
use planlab::check::check_grid_plan;
use planlab::io;
use planlab::scenario::Scenario;
use planlab::search::outcome::Outcome;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// How `bench --map` prints its rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Csv,
    Json,
}

/// The figures for one k over every scen file given.
#[derive(Debug, Serialize)]
struct Row {
    agents: usize,
    instances: usize,
    solved: usize,
    /// Median wall time of the solved instances.
    median_time_s: Option<f64>,
    /// Σ over the solved instances of their sum of costs.
    sum_of_costs: u64,
    /// Σ over the solved instances of the proven lower bounds (bounded-suboptimal planners).
    lower_bound: Option<u64>,
}

/// Robot counts from `--agents 10,20,30`.
#[derive(Clone, Debug)]
pub struct AgentCounts(pub Vec<usize>);

/// `--agents 10,20,30`: robot counts, each at least 1.
pub fn parse_agent_counts(text: &str) -> Result<AgentCounts, String> {
    text.split(',')
        .map(|part| match part.trim().parse::<usize>() {
            Ok(k) if k > 0 => Ok(k),
            _ => Err(format!(
                "expected robot counts separated by commas (10,20,30), found {part:?}"
            )),
        })
        .collect::<Result<_, _>>()
        .map(AgentCounts)
}

/// Runs the MovingAI benchmark: per k in `counts` (10, 20, … up to the tasks every scen file
/// has when `None`), the first k tasks of each scen file on `map`. Stops after the first k
/// that no instance solved: larger k only get harder.
pub fn run(
    map: &Path,
    scens: &[PathBuf],
    counts: Option<&[usize]>,
    planning: &PlanningArgs,
    format: Format,
) -> ExitCode {
    let loaded = (|| -> Result<_, String> {
        let grid = io::read_movingai_map(&read_text(map)?).map_err(|e| located(map, e))?;
        let mut tasks = Vec::new();
        for scen in scens {
            let t = io::read_movingai_scen(&read_text(scen)?).map_err(|e| located(scen, e))?;
            tasks.push((scen, t));
        }
        Ok((grid, tasks))
    })();
    let (grid, tasks) = match loaded {
        Ok(l) => l,
        Err(e) => return super::files::report_problems(&[e]),
    };
    let most = tasks.iter().map(|(_, t)| t.len()).min().unwrap_or(0);
    let counts: Vec<usize> = match counts {
        Some(c) => c.to_vec(),
        None => (1..=most / 10).map(|i| i * 10).collect(),
    };
    let mut rows = Vec::new();
    let mut invalid = 0;
    for &k in &counts {
        let mut row = Row {
            agents: k,
            instances: 0,
            solved: 0,
            median_time_s: None,
            sum_of_costs: 0,
            lower_bound: None,
        };
        let mut times = Vec::new();
        for (scen, t) in &tasks {
            let agents = match io::movingai_agents(&grid, t, k) {
                Ok(a) => a,
                Err(e) => return super::files::report_problems(&[located(scen, e)]),
            };
            let scenario = Scenario::new(grid.clone(), agents);
            row.instances += 1;
            let (outcome, took) = match planning.run(&scenario) {
                Ok(r) => r,
                Err(problems) => return super::files::report_problems(&problems),
            };
            if let Outcome::Solved(sol) = outcome {
                if !check_grid_plan(&scenario, &sol.plan).is_empty() {
                    eprintln!("{}: k = {k}: INVALID plan", scen.display());
                    invalid += 1;
                    continue;
                }
                row.solved += 1;
                times.push(took.as_secs_f64());
                row.sum_of_costs += sol.statistics.sum_of_costs;
                if let Some(b) = sol.statistics.lower_bound {
                    row.lower_bound = Some(row.lower_bound.unwrap_or(0) + b);
                }
            }
        }
        times.sort_by(f64::total_cmp);
        row.median_time_s = times.get(times.len() / 2).copied();
        let none_solved = row.solved == 0;
        if format == Format::Csv {
            print_csv(&row, rows.is_empty());
        }
        rows.push(row);
        if none_solved {
            break;
        }
    }
    if format == Format::Json {
        println!(
            "{}",
            serde_json::to_string_pretty(&rows).expect("rows serialise")
        );
    }
    if invalid > 0 {
        eprintln!("{invalid} plans failed the independent checker");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}

fn print_csv(row: &Row, header: bool) {
    if header {
        println!("agents,instances,solved,median_time_s,sum_of_costs,lower_bound");
    }
    let opt = |v: Option<String>| v.unwrap_or_default();
    println!(
        "{},{},{},{},{},{}",
        row.agents,
        row.instances,
        row.solved,
        opt(row.median_time_s.map(|t| format!("{t:.4}"))),
        row.sum_of_costs,
        opt(row.lower_bound.map(|b| b.to_string()))
    );
}
