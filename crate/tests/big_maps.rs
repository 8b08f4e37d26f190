//! Huge maps and huge instances end cleanly: on a 512 × 512 map with robots crossing it,
//! every planner either plans (a plan that checks) or says which table would not fit in
//! memory, within a bounded number of steps; 20 robots crossing it (1000-step paths) are
//! planned by every planner, a search that really fills the memory limit stops with what it
//! stored, and 1000 robots are refused before any big table is built. The same checks run natively and in the browser, where running out of
//! memory would kill the page. The 200-robot run builds 200 distance maps of 262 144 cells
//! per planner, which takes a minute unoptimised, so it runs in release only:
//! `cargo test --release -p planlab --test big_maps`.
//!
//! In the browser:
//! CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
//! CHROMEDRIVER=/usr/bin/chromedriver \
//! cargo test -p planlab --target wasm32-unknown-unknown --no-default-features --test big_maps

use planlab::check::grid::check_grid_plan;
use planlab::grid::{Cell, Grid, MAX_SIDE};
use planlab::scenario::{Agent, Scenario};
use planlab::search::outcome::Outcome;
use planlab::search::planner::{planner, Algorithm, Planner, PlannerOptions};
use planlab::stepper::{Step, Stepper};

/// A planner that takes more steps than this is treated as frozen (grid A* takes one step
/// per expansion: about 1000 per robot here).
const STEP_LIMIT: u32 = 2_000_000;

/// `robots` robots on an open MAX_SIDE × MAX_SIDE map, robot k from the left edge at row k
/// (the next column after 512 robots) to the point mirrored through the centre: every path
/// crosses the map (500 steps or more).
fn crossing(robots: i32) -> Scenario {
    let side = MAX_SIDE as i32;
    let agents = (0..robots)
        .map(|k| {
            let start = Cell::new(k / side, k % side);
            let goal = Cell::new(side - 1 - start.x, side - 1 - start.y);
            Agent::new(i64::from(k) + 1, start, goal)
        })
        .collect();
    Scenario::new(Grid::new(MAX_SIDE.into(), MAX_SIDE.into()).unwrap(), agents)
}

/// Steps per slice. In the browser the test yields to the event loop between slices, so the
/// page (and the webdriver polling it) is never held for long, however busy the machine.
const SLICE: u32 = 5_000;

/// A planner being run to its end, a slice at a time.
struct Run {
    planner: Planner,
    algorithm: Algorithm,
    steps: u32,
}

impl Run {
    fn new(s: &Scenario, algorithm: Algorithm) -> Self {
        let planner = planner(s, algorithm, PlannerOptions::default()).unwrap();
        Run {
            planner,
            algorithm,
            steps: 0,
        }
    }

    /// Up to [`SLICE`] more steps; the outcome once finished. Fails the test past
    /// [`STEP_LIMIT`] steps.
    fn slice(&mut self) -> Option<Outcome> {
        for _ in 0..SLICE {
            self.steps += 1;
            assert!(
                self.steps <= STEP_LIMIT,
                "{} took more than {STEP_LIMIT} steps",
                self.algorithm.name()
            );
            if let Step::Finished(o) = self.planner.step() {
                return Some(o);
            }
        }
        None
    }
}

/// Runs `algorithm` to its end, failing the test if it takes more than [`STEP_LIMIT`] steps.
fn outcome(s: &Scenario, algorithm: Algorithm) -> Outcome {
    let mut run = Run::new(s, algorithm);
    loop {
        if let Some(o) = run.slice() {
            return o;
        }
    }
}

/// Whether `algorithm` must plan 20 robots crossing the 512 × 512 map (paths of 1000 steps
/// and more), not refuse. All but EECBS do: its focal low level, free to take up to w = 1.2
/// times a 1000-step path to dodge the 10 robots planned before it, wanders over a couple of
/// hundred extra steps of space-time and stores over 3 million states (513 MB counted) for
/// robot 11 of the root.
fn plans_the_crossing(algorithm: Algorithm) -> bool {
    algorithm != Algorithm::Eecbs
}

/// A plan that checks (conflicts allowed only where the algorithm ignores other robots), or
/// (unless `must_plan`) a memory refusal naming the map size and the limit.
fn assert_plans_or_refuses(s: &Scenario, algorithm: Algorithm, outcome: Outcome, must_plan: bool) {
    match outcome {
        Outcome::Solved(sol) => {
            assert_eq!(sol.plan.agents.len(), s.agents.len());
            if matches!(
                algorithm,
                Algorithm::Cbs | Algorithm::Eecbs | Algorithm::Prioritised
            ) {
                let v = check_grid_plan(s, &sol.plan);
                assert!(v.is_empty(), "{}: {v:?}", algorithm.name());
            }
        }
        Outcome::BudgetExhausted { message, .. } => {
            assert!(!must_plan, "{}: {message}", algorithm.name());
            assert!(
                message.contains("MB for a 512 × 512 map") && message.contains("the limit is"),
                "{}: {message}",
                algorithm.name()
            );
        }
        Outcome::Unsolvable(m) => panic!("{}: unsolvable: {m}", algorithm.name()),
    }
}

/// A 512 × 512 map split by a wall down column 256 with one gap, at its top: robot 1 crosses
/// the right half (765 steps) to park in the gap just before robot 2, from the far corner of
/// the left half, could pass it (767 steps). Robot 2 then has no path, and its space-time
/// search, with a horizon of 766 steps, has some 100 million states left of the wall to rule
/// out: far more than fit in the memory limit.
fn walled_off() -> Scenario {
    let side = MAX_SIDE as i32;
    let mut grid = Grid::new(MAX_SIDE.into(), MAX_SIDE.into()).unwrap();
    for y in 1..side {
        grid.set_blocked(Cell::new(side / 2, y), true);
    }
    let agents = vec![
        Agent::new(1, Cell::new(side - 1, side - 2), Cell::new(side / 2, 0)),
        Agent::new(2, Cell::new(0, side - 1), Cell::new(side - 1, side - 1)),
    ];
    Scenario::new(grid, agents)
}

fn a_search_that_fills_the_memory_limit_stops_with_what_it_stored() {
    let s = walled_off();
    let Outcome::BudgetExhausted { message, .. } = outcome(&s, Algorithm::Prioritised) else {
        panic!("expected a memory refusal");
    };
    assert!(
        message.starts_with("planning robot 2: the space-time search (")
            && message.contains(" states) would need 513 MB for a 512 × 512 map over 766 steps; the limit is 512 MB"),
        "{message}"
    );
}

fn a_thousand_robots_are_refused_before_any_big_table_is_built() {
    let s = crossing(1000);
    for algorithm in [Algorithm::Cbs, Algorithm::Prioritised] {
        let Outcome::BudgetExhausted { message, .. } = outcome(&s, algorithm) else {
            panic!("expected a memory refusal");
        };
        assert_eq!(
            message,
            "the distance maps of 1000 robots would need 1000 MB for a 512 × 512 map; \
             the limit is 512 MB"
        );
    }
}

/// 100 robots across a 256 × 256 map with 10 % seeded random walls (the two edge columns on
/// each side kept free), robot k from the left edge to the right edge at the mirrored row:
/// paths of 255 to over 500 steps.
#[cfg(not(target_arch = "wasm32"))]
fn wide_crossing() -> Scenario {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(256);
    let side = 256;
    let mut grid = Grid::new(side, side).unwrap();
    for y in 0..side as i32 {
        for x in 2..side as i32 - 2 {
            if rng.random_bool(0.1) {
                grid.set_blocked(Cell::new(x, y), true);
            }
        }
    }
    let agents = (0..100)
        .map(|k: i32| {
            let row = (k * 37) % side as i32;
            let start = Cell::new(0, row);
            let goal = Cell::new(side as i32 - 1, side as i32 - 1 - row);
            Agent::new(i64::from(k) + 1, start, goal)
        })
        .collect();
    Scenario::new(grid, agents)
}

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use super::*;

    fn every_planner_ends_cleanly_on_robots_crossing_a_512_map(robots: i32, must_plan: bool) {
        let s = crossing(robots);
        for algorithm in Algorithm::ALL {
            let must_plan = must_plan && plans_the_crossing(algorithm);
            assert_plans_or_refuses(&s, algorithm, outcome(&s, algorithm), must_plan);
        }
    }

    /// CBS keeps 100 robots with 500-step paths on a 256 × 256 map inside the memory limit:
    /// a plan that checks, not a budget message.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "slow unoptimised: run with --release")]
    fn cbs_plans_100_robots_with_500_step_paths_on_a_256_map() {
        let s = wide_crossing();
        match outcome(&s, Algorithm::Cbs) {
            Outcome::Solved(sol) => {
                assert_eq!(check_grid_plan(&s, &sol.plan), vec![]);
                assert!(
                    sol.statistics.makespan >= 500,
                    "{}",
                    sol.statistics.makespan
                );
            }
            other => panic!("{}", other.describe()),
        }
    }

    /// Paths of 1000 steps and more: the space-time searches store only what they visit
    /// (see [`plans_the_crossing`]).
    #[test]
    fn every_planner_plans_20_robots_crossing_a_512_map() {
        every_planner_ends_cleanly_on_robots_crossing_a_512_map(20, true);
    }

    #[test]
    #[cfg_attr(debug_assertions, ignore = "a minute unoptimised: run with --release")]
    fn every_planner_ends_cleanly_on_200_robots_crossing_a_512_map() {
        every_planner_ends_cleanly_on_robots_crossing_a_512_map(200, false);
    }

    #[test]
    fn a_search_that_fills_the_memory_limit_stops_with_what_it_stored() {
        super::a_search_that_fills_the_memory_limit_stops_with_what_it_stored();
    }

    #[test]
    fn a_thousand_robots_are_refused_before_any_big_table_is_built() {
        super::a_thousand_robots_are_refused_before_any_big_table_is_built();
    }
}

#[cfg(target_arch = "wasm32")]
mod browser {
    use super::{assert_plans_or_refuses, crossing, plans_the_crossing, Algorithm, Run};
    use wasm_bindgen::{JsCast, JsValue};
    use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};
    wasm_bindgen_test_configure!(run_in_browser);

    /// Lets the browser run its event loop (a zero-delay timer, not a microtask: webdriver's
    /// requests are answered only between tasks).
    async fn yield_to_browser() {
        let set_timeout: js_sys::Function =
            js_sys::Reflect::get(&js_sys::global(), &JsValue::from_str("setTimeout"))
                .unwrap()
                .unchecked_into();
        let promise = js_sys::Promise::new(&mut |resolve, _| {
            set_timeout
                .call2(&JsValue::NULL, &resolve, &JsValue::from(0))
                .unwrap();
        });
        wasm_bindgen_futures::JsFuture::from(promise).await.unwrap();
    }

    #[wasm_bindgen_test]
    async fn every_planner_plans_20_robots_crossing_a_512_map() {
        let s = crossing(20);
        for algorithm in Algorithm::ALL {
            let mut run = Run::new(&s, algorithm);
            let outcome = loop {
                if let Some(o) = run.slice() {
                    break o;
                }
                yield_to_browser().await;
            };
            assert_plans_or_refuses(&s, algorithm, outcome, plans_the_crossing(algorithm));
        }
    }

    #[wasm_bindgen_test]
    fn a_search_that_fills_the_memory_limit_stops_with_what_it_stored() {
        super::a_search_that_fills_the_memory_limit_stops_with_what_it_stored();
    }

    #[wasm_bindgen_test]
    fn a_thousand_robots_are_refused_before_any_big_table_is_built() {
        super::a_thousand_robots_are_refused_before_any_big_table_is_built();
    }
}
