//! `planlab bench-rrt`: the RRT* measurement of issue 5.

use super::continuous_args::ContinuousArgs;
use super::files::{load_scenario, report_problems};
use super::numbers::whole;
use planlab::continuous::bench::rrt_star_quality;
use std::path::PathBuf;
use std::process::ExitCode;

/// Path length within 5 % of the exact shortest path, mean over the seeds.
const LENGTH_FLOOR: f64 = 0.05;
/// Milliseconds per 10 000 samples natively.
const TIME_FLOOR_MS: f64 = 30.0;

/// Measure RRT* on every robot's task: mean path length over seeds 0..N against the exact
/// shortest collision-free path (visibility graph over the inflated obstacles), and the time
/// per 10 000 samples. Build with --release for meaningful times.
#[derive(clap::Args)]
#[command(
    after_help = "Example (from the repository's folder, built with --release):\n  \
    planlab bench-rrt static/scenarios/final_challenge.yaml --seeds 20 --samples 10000"
)]
pub struct Args {
    /// The scenario (env.yaml), or with --agents a map file.
    pub scenario: PathBuf,
    /// An agents file (actors.yaml) whose robots are placed on SCENARIO's map.
    #[arg(long, value_name = "AGENTS_FILE")]
    pub agents: Option<PathBuf>,
    /// Seeds 0..N (1 ≤ N ≤ 10000).
    #[arg(long, value_name = "N", default_value_t = 20, value_parser = whole(1u64..=10_000))]
    pub seeds: u64,
    #[command(flatten)]
    pub settings: ContinuousArgs,
}

pub fn run(args: Args) -> ExitCode {
    let scenario = match load_scenario(&args.scenario, args.agents.as_deref()) {
        Ok(s) => s,
        Err(p) => return report_problems(&p),
    };
    let params = match args.settings.checked_params() {
        Ok(p) => p,
        Err(p) => return report_problems(&p),
    };
    let started = std::time::Instant::now();
    let mut clock = || started.elapsed().as_secs_f64() * 1000.0;
    let report = match rrt_star_quality(&scenario, &params, args.seeds, &mut clock) {
        Ok(r) => r,
        Err(e) => return report_problems(&[e.to_string()]),
    };
    println!(
        "RRT*, {} samples per stage, mean over seeds 0..{}",
        report.samples_per_stage, report.seeds
    );
    println!(
        "{:<8} {:>10} {:>10} {:>10} {:>8} {:>10} {:>12}",
        "robot", "shortest", "mean", "worst", "excess", "ms/10k", "fastest ms"
    );
    let mut pass = true;
    for r in &report.rows {
        println!(
            "{:<8} {:>10.4} {:>10.4} {:>10.4} {:>7.2}% {:>10.2} {:>12.2}",
            r.agent,
            r.optimal,
            r.mean,
            r.worst,
            r.excess * 100.0,
            r.ms_per_10k,
            r.fastest_ms_per_10k
        );
        pass &= r.excess <= LENGTH_FLOOR && r.ms_per_10k < TIME_FLOOR_MS;
    }
    println!(
        "floors: mean length within {:.0}% of the shortest, mean under {TIME_FLOOR_MS} ms per \
         10 000 samples: {} (ms/10k is wall-clock: other load on the machine inflates it; \
         'fastest ms' is the quickest seed)",
        LENGTH_FLOOR * 100.0,
        if pass { "met" } else { "NOT met" }
    );
    // A benchmark reports; it does not judge. Load on the machine moves the times, so the
    // floors are shown above and never turned into an exit code.
    ExitCode::SUCCESS
}
