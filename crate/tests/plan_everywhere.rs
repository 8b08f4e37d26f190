//! CBS plans the same in the browser as natively: an embedded benchmark instance and the
//! lab's fetch scenario, planned and written as cbs_output.yaml, against a golden file that
//! both targets check. (Set PLANLAB_BLESS=1 natively to rewrite the golden file.)
//!
//! In the browser:
//! CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
//! CHROMEDRIVER=/usr/bin/chromedriver \
//! cargo test -p planlab --target wasm32-unknown-unknown --no-default-features --test plan_everywhere

use planlab::grid::Cell;
use planlab::io;
use planlab::scenario::{Agent, Scenario};
use planlab::search::outcome::Outcome;
use planlab::search::planner::{planner, Algorithm, PlannerOptions};
use planlab::stepper::Stepper;

const BENCH: &str =
    include_str!("../../tests/fixtures/benchmark/8x8_obst12/map_8by8_obst12_agents12_ex13.yaml");
const LAB_ENV: &str = include_str!("../../tests/fixtures/lab/student/env_2.yaml");
const GOLDEN: &str = include_str!("golden/cbs_plans.yaml");

fn lab() -> Scenario {
    Scenario::new(
        io::read_scenario(LAB_ENV).unwrap().grid,
        vec![
            Agent::new(1, Cell::new(9, 9), Cell::new(3, 0)).with_fetch(vec![Cell::new(9, 6)]),
            Agent::new(2, Cell::new(0, 9), Cell::new(6, 0)).with_fetch(vec![Cell::new(0, 6)]),
        ],
    )
}

/// Both plans as the lab's YAML, one after the other.
fn plans() -> String {
    let mut out = String::new();
    for s in [io::read_scenario(BENCH).unwrap(), lab()] {
        match planner(&s, Algorithm::Cbs, PlannerOptions::default())
            .unwrap()
            .run_to_end()
        {
            Outcome::Solved(sol) => out.push_str(&io::write_plan(&sol.plan, &[])),
            other => panic!("not solved: {}", other.describe()),
        }
        out.push_str("---\n");
    }
    out
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn native_plans_match_the_golden_file() {
    if std::env::var_os("PLANLAB_BLESS").is_some() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/cbs_plans.yaml");
        std::fs::write(path, plans()).unwrap();
        return;
    }
    assert_eq!(plans(), GOLDEN);
}

#[cfg(target_arch = "wasm32")]
mod browser {
    use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};
    wasm_bindgen_test_configure!(run_in_browser);

    #[wasm_bindgen_test]
    fn browser_plans_match_the_golden_file() {
        assert_eq!(super::plans(), super::GOLDEN);
    }
}
