//! `planlab compare`: several continuous planners on one scenario, side by side.

use super::continuous_args::ContinuousArgs;
use super::files::{load_scenario, report_problems, write_text};
use planlab::continuous::compare::{compare, svg, table};
use planlab::continuous::ContinuousAlgo;
use std::path::PathBuf;
use std::process::ExitCode;

/// Run several planners on one scenario and compare path length, planning time, tree
/// nodes and smoothness (total turning angle), as a table and optionally as SVG plots.
#[derive(clap::Args)]
#[command(
    after_help = "Examples (from the repository's folder; rrt and rrt-star plan each robot \
    alone, so they refuse scenarios whose robots would meet, as the final challenge's do):\n  \
    planlab compare static/scenarios/final_challenge.yaml --algos hybrid,cbs-rrt --svg cmp.svg\n  \
    planlab compare static/scenarios/room_four_robots.yaml --algos hybrid --samples 2000 --seed 3"
)]
pub struct Args {
    /// The scenario (env.yaml), or with --agents a map file.
    pub scenario: PathBuf,
    /// An agents file (actors.yaml) whose robots are placed on SCENARIO's map.
    #[arg(long, value_name = "AGENTS_FILE")]
    pub agents: Option<PathBuf>,
    /// Comma-separated planners: rrt, rrt-star, cbs-rrt, cbs-rrt-star, hybrid.
    #[arg(long, value_delimiter = ',', required = true)]
    pub algos: Vec<String>,
    /// Seed of every planner's random samples.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write side-by-side plots (obstacles, stops, paths, trees) to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    #[command(flatten)]
    pub settings: ContinuousArgs,
}

pub fn run(args: Args) -> ExitCode {
    let inputs = (
        parse_algos(&args.algos),
        args.settings.checked_params(),
        load_scenario(&args.scenario, args.agents.as_deref()),
    );
    let (algos, params, scenario) = match inputs {
        (Ok(a), Ok(p), Ok(s)) => (a, p, s),
        (a, p, s) => {
            let problems: Vec<String> = [a.err(), p.err(), s.err()]
                .into_iter()
                .flatten()
                .flatten()
                .collect();
            return report_problems(&problems);
        }
    };
    let started = std::time::Instant::now();
    let mut clock = || started.elapsed().as_secs_f64() * 1000.0;
    let entries = compare(&scenario, &algos, &params, args.seed, &mut clock);
    print!("{}", table(&entries));
    if let Some(path) = &args.svg {
        if let Err(e) = write_text(path, &svg(&scenario, &entries)) {
            return report_problems(&[e]);
        }
    }
    if entries.iter().all(|e| e.result.is_ok()) {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn parse_algos(names: &[String]) -> Result<Vec<ContinuousAlgo>, Vec<String>> {
    let mut problems = Vec::new();
    let algos = names
        .iter()
        .filter_map(|name| {
            let algo = ContinuousAlgo::parse(name.trim());
            if algo.is_none() {
                problems.push(format!(
                    "--algos: unknown planner {name:?}; choose from rrt, rrt-star, cbs-rrt, \
                     cbs-rrt-star, hybrid"
                ));
            }
            algo
        })
        .collect();
    if problems.is_empty() {
        Ok(algos)
    } else {
        Err(problems)
    }
}
