//! CCBS is optimal for the roadmap it searches: on tiny grids (grid roadmap, one step per
//! cell) its sum of costs equals that of a brute-force joint search over the same roadmap,
//! written here apart from the CCBS code (its own collision test, its own search). The
//! radii include 0.35, where two robots turning into and out of one cell at the same time
//! (centres 0.71 apart) collide although a grid planner would allow it.

use planlab::check::check_continuous_plan;
use planlab::continuous::ccbs::{CbsFailure, CcbsOptions};
use planlab::continuous::geometry::Point;
use planlab::continuous::hybrid::{StageChoice, StagePlanner};
use planlab::continuous::roadmap::Roadmap;
use planlab::continuous::{cbs_search, plan_from_motions, Params};
use planlab::grid::{Cell, Grid};
use planlab::scenario::{Agent, Scenario};
use planlab::stepper::Stepper;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

/// Smallest distance between two robots moving linearly over one step, by its own formula.
fn closest(a0: Point, a1: Point, b0: Point, b1: Point) -> f64 {
    let (dx, dy) = (b0.x - a0.x, b0.y - a0.y);
    let (vx, vy) = ((b1.x - b0.x) - (a1.x - a0.x), (b1.y - b0.y) - (a1.y - a0.y));
    let vv = vx * vx + vy * vy;
    let s = if vv > 0.0 {
        (-(dx * vx + dy * vy) / vv).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((dx + vx * s).powi(2) + (dy + vy * s).powi(2)).sqrt()
}

/// Per robot: vertex, stage, parked for good.
type Joint = Vec<(u32, usize, bool)>;

/// The least sum of arrival steps over joint plans on `maps` (every edge one step), robots
/// kept `min_dist` apart; Dijkstra over joint states, each robot waiting, taking an edge of
/// its stage, or parking for good on its goal.
fn brute_force(maps: &[Roadmap], min_dist: f64) -> Option<u64> {
    let advance = |m: &Roadmap, mut k: usize, v: u32| {
        while k + 1 < m.stages() && v == m.stops()[k + 1] {
            k += 1;
        }
        k
    };
    let start: Joint = maps
        .iter()
        .map(|m| (m.stops()[0], advance(m, 0, m.stops()[0]), false))
        .collect();
    let mut best: HashMap<Joint, u64> = HashMap::new();
    let mut open = BinaryHeap::new();
    best.insert(start.clone(), 0);
    open.push(Reverse((0u64, start)));
    while let Some(Reverse((cost, state))) = open.pop() {
        if best.get(&state) != Some(&cost) {
            continue;
        }
        if state.iter().all(|s| s.2) {
            return Some(cost);
        }
        // Every robot's options: (next vertex, stage, parked).
        let options: Vec<Vec<(u32, usize, bool)>> = state
            .iter()
            .zip(maps)
            .map(|(&(v, k, parked), m)| {
                if parked {
                    return vec![(v, k, true)];
                }
                let mut o = vec![(v, k, false)];
                if k + 1 == m.stages() && v == m.stops()[m.stages()] {
                    o.push((v, k, true));
                }
                for e in m.edges_from(v).iter().filter(|e| e.stage as usize == k) {
                    o.push((e.to, advance(m, k, e.to), false));
                }
                o
            })
            .collect();
        let mut pick = vec![0usize; maps.len()];
        loop {
            let next: Joint = (0..maps.len()).map(|i| options[i][pick[i]]).collect();
            let safe = (0..maps.len()).all(|i| {
                (i + 1..maps.len()).all(|j| {
                    let p = |r: usize, v: u32| maps[r].point(v);
                    closest(
                        p(i, state[i].0),
                        p(i, next[i].0),
                        p(j, state[j].0),
                        p(j, next[j].0),
                    ) >= min_dist
                })
            });
            if safe {
                // Robots still on their way pay one step; one that parks pays nothing more.
                let c = cost + next.iter().filter(|s| !s.2).count() as u64;
                if best.get(&next).is_none_or(|&b| c < b) {
                    best.insert(next.clone(), c);
                    open.push(Reverse((c, next)));
                }
            }
            let mut i = 0;
            while i < maps.len() {
                pick[i] += 1;
                if pick[i] < options[i].len() {
                    break;
                }
                pick[i] = 0;
                i += 1;
            }
            if i == maps.len() {
                break;
            }
        }
    }
    None
}

fn random_instance(rng: &mut ChaCha8Rng) -> Scenario {
    let (w, h) = (rng.random_range(2..=4u64), rng.random_range(2..=4u64));
    let mut g = Grid::new(w, h).unwrap();
    let cells = (w * h) as usize;
    for _ in 0..rng.random_range(0..=cells / 4) {
        g.set_blocked(g.cell_at(rng.random_range(0..cells)), true);
    }
    let mut free: Vec<Cell> = (0..cells)
        .map(|i| g.cell_at(i))
        .filter(|&c| g.is_free(c))
        .collect();
    let robots = if cells <= 9 {
        rng.random_range(2..=3)
    } else {
        2
    };
    let pick = |free: &mut Vec<Cell>, rng: &mut ChaCha8Rng| {
        free.swap_remove(rng.random_range(0..free.len()))
    };
    let mut agents = Vec::new();
    if free.len() < 2 * robots + 1 {
        return Scenario::new(g, agents);
    }
    let all: Vec<Cell> = free.clone();
    for i in 0..robots {
        let start = pick(&mut free, rng);
        let goal = pick(&mut free, rng);
        let mut a = Agent::new(i as i64 + 1, start, goal);
        if rng.random_bool(0.4) {
            a = a.with_fetch(vec![all[rng.random_range(0..all.len())]]);
        }
        agents.push(a);
    }
    Scenario::new(g, agents)
}

/// Every combination of disjoint splitting, prioritisation and the high-level heuristic,
/// each with bypass and keep-clear splits both on and both off (all 32 combinations took
/// over a quarter of an hour unoptimised).
fn every_option_set() -> Vec<CcbsOptions> {
    (0..16)
        .map(|bits| CcbsOptions {
            disjoint_splitting: bits & 1 != 0,
            prioritise: bits & 2 != 0,
            heuristic: bits & 4 != 0,
            bypass: bits & 8 != 0,
            keep_clear: bits & 8 != 0,
        })
        .collect()
}

#[test]
// 310 s in release on the loaded 2-core machine since bypass, keep-clear splits and the
// pairwise bounds (16 option sets x 24 instances); unoptimised it would take CI past its
// budget: `cargo test --release -p planlab --test ccbs_brute_force`.
#[cfg_attr(
    debug_assertions,
    ignore = "minutes even optimised: run with --release"
)]
fn ccbs_matches_a_brute_force_joint_search_on_tiny_roadmaps() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut compared = 0;
    let mut attempts = 0;
    let mut gave_up = 0;
    // Every instance is solved with each of the 16 option sets: 24 instances × 16 runs.
    while compared < 24 * 16 && attempts < 400 {
        attempts += 1;
        let scenario = random_instance(&mut rng);
        if scenario.agents.len() < 2 || !scenario.validate().is_empty() {
            continue;
        }
        let radius = if rng.random_bool(0.5) { 0.2 } else { 0.35 };
        let mut optimum = None;
        for options in every_option_set() {
            let params = Params {
                radius,
                speed: 1.0,
                cbs_node_limit: 5000,
                ccbs: options,
                ..Params::default()
            };
            let choice = StageChoice::All(StagePlanner::GridAStar);
            let Ok(mut cbs) = cbs_search(&scenario, &choice, &params, 0) else {
                break;
            };
            let outcome = cbs.run_to_end();
            let maps: Vec<Roadmap> = (0..scenario.agents.len())
                .filter_map(|i| cbs.roadmap(i).cloned())
                .collect();
            if maps.len() < scenario.agents.len() {
                break; // some robot has no path at all
            }
            let best = *optimum.get_or_insert_with(|| brute_force(&maps, 2.0 * radius));
            match (&outcome, best) {
                (Ok(sol), Some(best)) => {
                    let motions = sol.motions();
                    let cost: u64 = motions.iter().map(|m| m.len() as u64 - 1).sum();
                    assert_eq!(cost, best, "r = {radius}, {options:?}: {scenario:?}");
                    let plan = plan_from_motions(&scenario, &motions);
                    let v = check_continuous_plan(&scenario, &plan, radius);
                    assert!(v.is_empty(), "{options:?}: {v:?}");
                    compared += 1;
                }
                (Err(CbsFailure::Exhausted { .. }), None) => compared += 1,
                // CBS without a heuristic can need many nodes on a step-aside puzzle: unknown.
                (Err(CbsFailure::NodeLimit { .. }), _) => gave_up += 1,
                (o, b) => panic!(
                    "r = {radius}, {options:?}: CCBS {:?} but brute force {b:?}: {scenario:?}",
                    o.as_ref().err()
                ),
            }
        }
    }
    assert!(compared >= 16 * 16, "only {compared} runs compared");
    assert!(
        gave_up * 10 <= compared,
        "{gave_up} node-limit stops, {compared} compared"
    );
}
