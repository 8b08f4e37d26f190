//! Planner speed: the lab's 10 × 10 fetch scenario (two robots, one fetch point each) and an
//! 8 × 8 benchmark instance with 12 robots, by optimal CBS with every improvement on.
//! `cargo bench -p planlab --bench planners`

use criterion::{criterion_group, criterion_main, Criterion};
use planlab::grid::Cell;
use planlab::io;
use planlab::scenario::{Agent, Scenario};
use planlab::search::outcome::Outcome;
use planlab::search::planner::{planner, Algorithm, PlannerOptions};
use planlab::stepper::Stepper;
use std::hint::black_box;

const LAB_ENV: &str = include_str!("../../tests/fixtures/lab/student/env_2.yaml");
const EIGHT_BY_EIGHT_12: &str =
    include_str!("../../tests/fixtures/benchmark/8x8_obst12/map_8by8_obst12_agents12_ex13.yaml");

fn lab() -> Scenario {
    Scenario::new(
        io::read_scenario(LAB_ENV).unwrap().grid,
        vec![
            Agent::new(1, Cell::new(9, 9), Cell::new(3, 0)).with_fetch(vec![Cell::new(9, 6)]),
            Agent::new(2, Cell::new(0, 9), Cell::new(6, 0)).with_fetch(vec![Cell::new(0, 6)]),
        ],
    )
}

fn plan(s: &Scenario, algo: Algorithm) -> u64 {
    match planner(s, algo, PlannerOptions::default())
        .unwrap()
        .run_to_end()
    {
        Outcome::Solved(sol) => sol.statistics.sum_of_costs,
        other => panic!("{}", other.describe()),
    }
}

fn benches(c: &mut Criterion) {
    let lab = lab();
    c.bench_function("cbs lab 10x10 2 robots with fetch", |b| {
        b.iter(|| plan(black_box(&lab), Algorithm::Cbs))
    });
    let eight = io::read_scenario(EIGHT_BY_EIGHT_12).unwrap();
    c.bench_function("cbs 8x8 12 robots", |b| {
        b.iter(|| plan(black_box(&eight), Algorithm::Cbs))
    });
    c.bench_function("prioritised 8x8 12 robots", |b| {
        b.iter(|| plan(black_box(&eight), Algorithm::Prioritised))
    });
}

criterion_group!(planner_benches, benches);
criterion_main!(planner_benches);
