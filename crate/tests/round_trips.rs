//! Any scenario or plan we can hold, written and read back, is the same: names of any text
//! (quotes, colons, unicode, words YAML would take for booleans), any finite float.

#![cfg(not(target_arch = "wasm32"))]

use planlab::grid::{Cell, Grid};
use planlab::io;
use planlab::plan::{AgentPlan, Coords, Plan, Waypoint};
use planlab::scenario::{Agent, AgentName, Scenario};
use proptest::prelude::*;

fn name() -> impl Strategy<Value = AgentName> {
    prop_oneof![
        any::<i64>().prop_map(AgentName::Int),
        // Any non-empty text, and text chosen to look like other YAML types.
        any::<String>()
            .prop_filter("names are not empty and within the limit", |s| {
                !s.is_empty() && s.chars().count() <= planlab::io::guard::MAX_NAME_CHARS
            })
            .prop_map(AgentName::Str),
        prop::sample::select(vec![
            "1", "yes", "No", "null", "~", "0x1F", "1e3", "- a", "a: b", "#c", "'q'", " sp",
            "tab\t", ".inf"
        ])
        .prop_map(|s| AgentName::Str(s.to_owned())),
    ]
}

fn cell() -> impl Strategy<Value = Cell> {
    (any::<i32>(), any::<i32>()).prop_map(|(x, y)| Cell::new(x, y))
}

fn scenario() -> impl Strategy<Value = Scenario> {
    (1u64..=12, 1u64..=12)
        .prop_flat_map(|(w, h)| {
            (
                Just((w, h)),
                prop::collection::vec(any::<bool>(), (w * h) as usize),
                prop::collection::vec(
                    (name(), cell(), prop::collection::vec(cell(), 0..3), cell()),
                    0..6,
                ),
            )
        })
        .prop_map(|((w, h), blocked, agents)| {
            let mut grid = Grid::new(w, h).unwrap();
            for (i, b) in blocked.into_iter().enumerate() {
                let c = grid.cell_at(i);
                grid.set_blocked(c, b);
            }
            let agents = agents
                .into_iter()
                .map(|(n, s, f, g)| Agent::new(n, s, g).with_fetch(f))
                .collect();
            Scenario::new(grid, agents)
        })
}

/// Coordinates on the largest map (the readers refuse points off every map): any float in
/// -0.5..=511.5, whole ones, and the awkward ones (-0, tiny, subnormal).
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        -0.5f64..=511.5,
        (0i32..512).prop_map(f64::from),
        prop::sample::select(vec![-0.0, 1e-7, 5e-324, -0.5, 511.5, 0.1 + 0.2]),
    ]
}

/// Grid plans hold cell centres: whole numbers.
fn cell_centre(v: f64) -> f64 {
    v.round().clamp(0.0, 511.0)
}

fn plan() -> impl Strategy<Value = Plan> {
    let agent = (
        name(),
        prop::collection::vec((1u32..5, finite(), finite()), 1..6),
    );
    (any::<bool>(), prop::collection::vec(agent, 1..4)).prop_map(|(continuous, agents)| {
        let mut seen = std::collections::HashSet::new();
        let agents = agents
            .into_iter()
            .filter(|(n, _)| seen.insert(n.clone()))
            .map(|(name, steps)| {
                let mut t = 0;
                let waypoints = steps
                    .into_iter()
                    .map(|(dt, x, y)| {
                        t += dt;
                        let (x, y) = if continuous {
                            (x, y)
                        } else {
                            (cell_centre(x), cell_centre(y))
                        };
                        Waypoint { t, x, y }
                    })
                    .collect();
                AgentPlan { name, waypoints }
            })
            .collect();
        let coords = if continuous {
            Coords::Continuous
        } else {
            Coords::Grid
        };
        Plan { coords, agents }
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn scenarios_round_trip(s in scenario()) {
        let text = io::write_scenario(&s);
        prop_assert_eq!(io::read_scenario(&text), Ok(s), "{}", text);
    }

    #[test]
    fn plans_round_trip(p in plan()) {
        let text = io::write_plan(&p, &[]);
        let back = io::read_plan(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        // A grid plan whose coordinates happen to be whole reads back as a grid plan, and a
        // continuous plan keeps its floats.
        prop_assert_eq!(back, p, "{}", text);
    }
}
