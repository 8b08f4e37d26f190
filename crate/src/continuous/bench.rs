//! The RRT* measurement: for each robot's whole task, the mean RRT* path length over
//! many seeds against the exact shortest path (visibility graph), and the time per 10 000
//! samples. The clock is passed in (`std::time::Instant` natively, `performance.now()` in
//! the browser), since library code never reads one itself.

use super::task::TaskSearch;
use super::tree::{derive_seed, TreeAlgo};
use super::workspace::Workspace;
use super::{agent_stops, geometry, visibility, Params, PlanFailure};
use crate::scenario::Scenario;
use crate::stepper::Stepper;
use serde::Serialize;
use std::sync::Arc;

/// One robot's figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchRow {
    /// The robot's name as the scenario writes it (`1`, `agent0`).
    pub agent: String,
    /// Exact shortest length through every stop.
    pub optimal: f64,
    /// Mean RRT* length over the seeds.
    pub mean: f64,
    /// The longest RRT* length over the seeds, in grid units.
    pub worst: f64,
    /// mean / optimal − 1.
    pub excess: f64,
    /// Mean wall-clock milliseconds per 10 000 samples.
    pub ms_per_10k: f64,
    /// The fastest seed's milliseconds per 10 000 samples: the speed without interference
    /// from other work on the machine.
    pub fastest_ms_per_10k: f64,
}

/// The RRT* measurement for every robot of a scenario.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchReport {
    /// How many seeds each robot's task was planned with.
    pub seeds: u64,
    /// The sample budget of each stage's tree.
    pub samples_per_stage: u32,
    /// One row per robot, in the scenario's order.
    pub rows: Vec<BenchRow>,
}

/// Runs RRT* for every robot of `scenario` with seeds `0..seeds`. `now_ms` reads a clock in
/// milliseconds.
pub fn rrt_star_quality(
    scenario: &Scenario,
    params: &Params,
    seeds: u64,
    now_ms: &mut dyn FnMut() -> f64,
) -> Result<BenchReport, PlanFailure> {
    let mut problems = scenario.validate();
    problems.extend(params.check());
    if !problems.is_empty() {
        return Err(PlanFailure::Invalid(problems));
    }
    let ws = Arc::new(Workspace::new(&scenario.grid, params.radius));
    let tree_params = params.tree_params(&ws);
    let mut rows = Vec::new();
    for (i, agent) in scenario.agents.iter().enumerate() {
        let stops = agent_stops(scenario, i);
        let optimal: f64 = stops
            .windows(2)
            .map(|w| visibility::shortest_path(&ws, w[0], w[1]).map(|(len, _)| len))
            .sum::<Option<f64>>()
            .unwrap_or(f64::INFINITY);
        let (mut total, mut worst, mut ms, mut samples) = (0.0, 0.0f64, 0.0, 0u64);
        let mut fastest = f64::INFINITY;
        for seed in 0..seeds {
            let mut search = TaskSearch::new(
                ws.clone(),
                TreeAlgo::RrtStar,
                tree_params,
                &stops,
                derive_seed(seed, &[i as u64, 0]),
            );
            let started = now_ms();
            let outcome = search.run_to_end();
            let run_ms = now_ms() - started;
            let run_samples: u64 = search
                .stages()
                .iter()
                .map(|s| s.samples_done() as u64)
                .sum();
            ms += run_ms;
            samples += run_samples;
            fastest = fastest.min(run_ms * 10_000.0 / run_samples.max(1) as f64);
            let paths = outcome.map_err(|failure| PlanFailure::NoPath {
                agent: agent.name.to_string(),
                failure,
            })?;
            let len = geometry::polyline_length(&super::join_stages(&paths));
            total += len;
            worst = worst.max(len);
        }
        let mean = total / seeds.max(1) as f64;
        rows.push(BenchRow {
            agent: agent.name.to_string(),
            optimal,
            mean,
            worst,
            excess: mean / optimal - 1.0,
            ms_per_10k: ms * 10_000.0 / samples.max(1) as f64,
            fastest_ms_per_10k: fastest,
        });
    }
    Ok(BenchReport {
        seeds,
        samples_per_stage: params.samples,
        rows,
    })
}
