//! CBS's sum of costs equals a brute-force joint search's optimum on random tiny instances,
//! with every combination of its improvements (rectangle and corridor reasoning on; with them
//! off, each improvement alone), and on open grids where rectangle reasoning splits with barriers; EECBS's is
//! within its factor of it, with a lower bound that is at most the optimum.

use planlab::check::check_grid_plan;
use planlab::grid::{Cell, Grid};
use planlab::scenario::{Agent, Scenario};
use planlab::search::cbs::{BanView, Cbs, CbsEvent, CbsOptions};
use planlab::search::distance::SearchInstance;
use planlab::search::eecbs::{Eecbs, Suboptimality};
use planlab::search::heuristic::Heuristic;
use planlab::search::outcome::Outcome;
use planlab::stepper::{Step, Stepper};
use proptest::prelude::*;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::rc::Rc;

/// Dijkstra over joint states (position, fetch stage, finished) of every robot. Each step
/// costs one per robot not yet finished; a robot on its goal with all fetch points done may
/// finish (free, and it stays there for good). Returns the optimal sum of costs.
fn joint_optimum(s: &Scenario) -> Option<u64> {
    let g = &s.grid;
    let n = s.agents.len();
    let w = g.width() as usize;
    // Robot state packed in 10 bits: cell (6), stage (2), finished (1).
    let pack = |cell: Cell, stage: usize, done: bool| -> u64 {
        (cell.y as u64 * w as u64 + cell.x as u64) | (stage as u64) << 6 | (done as u64) << 8
    };
    let cell_of = |r: u64| {
        Cell::new(
            ((r & 63) as usize % w) as i32,
            ((r & 63) as usize / w) as i32,
        )
    };
    let get = |state: u64, i: usize| state >> (10 * i) & 1023;
    let set = |state: u64, i: usize, r: u64| state & !(1023 << (10 * i)) | r << (10 * i);
    let advance = |i: usize, c: Cell, mut st: usize| {
        while st < s.agents[i].fetch.len() && s.agents[i].fetch[st] == c {
            st += 1;
        }
        st
    };
    let mut start = 0;
    for (i, a) in s.agents.iter().enumerate() {
        start = set(start, i, pack(a.start, advance(i, a.start, 0), false));
    }
    let mut dist: HashMap<u64, u64> = HashMap::new();
    let mut heap = BinaryHeap::new();
    dist.insert(start, 0);
    heap.push(Reverse((0u64, start)));
    let mut relax = |next: u64, cost: u64, heap: &mut BinaryHeap<Reverse<(u64, u64)>>| {
        if dist.get(&next).is_none_or(|&b| cost < b) {
            dist.insert(next, cost);
            heap.push(Reverse((cost, next)));
        }
    };
    while let Some(Reverse((d, state))) = heap.pop() {
        let done = |i: usize| get(state, i) >> 8 & 1 == 1;
        if (0..n).all(done) {
            return Some(d);
        }
        // Finishing a robot takes no time.
        for (i, a) in s.agents.iter().enumerate() {
            let r = get(state, i);
            if !done(i) && cell_of(r) == a.goal && (r >> 6 & 3) as usize == a.fetch.len() {
                relax(set(state, i, r | 1 << 8), d, &mut heap);
            }
        }
        // One time step: every unfinished robot waits or moves.
        let active: Vec<usize> = (0..n).filter(|&i| !done(i)).collect();
        let options: Vec<Vec<Cell>> = active
            .iter()
            .map(|&i| {
                let p = cell_of(get(state, i));
                std::iter::once(p).chain(g.free_neighbours(p)).collect()
            })
            .collect();
        let mut choice = vec![0usize; active.len()];
        'combos: loop {
            let mut next = state;
            for (k, &i) in active.iter().enumerate() {
                let c = options[k][choice[k]];
                let stage = advance(i, c, (get(state, i) >> 6 & 3) as usize);
                next = set(next, i, pack(c, stage, false));
            }
            let ok = (0..n).all(|i| {
                (i + 1..n).all(|j| {
                    let (ni, nj) = (cell_of(get(next, i)), cell_of(get(next, j)));
                    ni != nj && !(ni == cell_of(get(state, j)) && nj == cell_of(get(state, i)))
                })
            });
            if ok {
                relax(next, d + active.len() as u64, &mut heap);
            }
            let mut k = 0;
            loop {
                if k == active.len() {
                    break 'combos;
                }
                choice[k] += 1;
                if choice[k] < options[k].len() {
                    break;
                }
                choice[k] = 0;
                k += 1;
            }
        }
    }
    None
}

fn scenario_strategy() -> impl Strategy<Value = Scenario> {
    (2u32..=6, 2u32..=6, 1usize..=3, any::<u64>()).prop_map(|(w, h, robots, seed)| {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut grid = Grid::new(w as u64, h as u64).unwrap();
        for y in 0..h as i32 {
            for x in 0..w as i32 {
                if rng.random_bool(0.2) {
                    grid.set_blocked(Cell::new(x, y), true);
                }
            }
        }
        let mut free: Vec<Cell> = (0..h as i32)
            .flat_map(|y| (0..w as i32).map(move |x| Cell::new(x, y)))
            .filter(|&c| grid.is_free(c))
            .collect();
        let pick = |rng: &mut rand_chacha::ChaCha8Rng, free: &mut Vec<Cell>| {
            let k = rng.random_range(0..free.len());
            free.swap_remove(k)
        };
        // Three robots only on small grids: the joint search grows with cells³.
        let robots = robots
            .min(free.len() / 2)
            .min(if w * h <= 16 { 3 } else { 2 });
        let all_free = free.clone();
        let mut goals_free = free.clone();
        let mut agents = Vec::new();
        for i in 0..robots {
            let start = pick(&mut rng, &mut free);
            let goal = pick(&mut rng, &mut goals_free);
            let fetch_count = rng.random_range(0..=1usize);
            let fetch = (0..fetch_count)
                .map(|_| all_free[rng.random_range(0..all_free.len())])
                .collect();
            agents.push(Agent::new(i as i64, start, goal).with_fetch(fetch));
        }
        Scenario::new(grid, agents)
    })
}

fn strongest() -> CbsOptions {
    CbsOptions {
        max_nodes: 5_000,
        ..CbsOptions::all_improvements()
    }
}

/// Every combination of the other improvements with rectangle, corridor and pseudo-corridor
/// reasoning on (and shared target reasoning with target reasoning); and with those off,
/// each improvement alone, none at all, and all the others together.
fn all_options() -> Vec<CbsOptions> {
    let mut v = Vec::new();
    for pc in [false, true] {
        for bypass in [false, true] {
            for heuristic in [Heuristic::None, Heuristic::Cg, Heuristic::Wdg] {
                for target_reasoning in [false, true] {
                    v.push(CbsOptions {
                        prioritize_conflicts: pc,
                        bypass,
                        heuristic,
                        target_reasoning,
                        rectangle_reasoning: true,
                        corridor_reasoning: true,
                        pseudo_corridor_reasoning: true,
                        shared_target_reasoning: target_reasoning,
                        max_nodes: 5_000,
                    });
                }
            }
        }
    }
    let plain = CbsOptions {
        max_nodes: 5_000,
        ..CbsOptions::classic()
    };
    v.extend([
        plain,
        CbsOptions {
            prioritize_conflicts: true,
            ..plain
        },
        CbsOptions {
            bypass: true,
            ..plain
        },
        CbsOptions {
            heuristic: Heuristic::Cg,
            ..plain
        },
        CbsOptions {
            heuristic: Heuristic::Wdg,
            ..plain
        },
        CbsOptions {
            target_reasoning: true,
            ..plain
        },
        CbsOptions {
            rectangle_reasoning: true,
            ..plain
        },
        CbsOptions {
            corridor_reasoning: true,
            ..plain
        },
        CbsOptions {
            pseudo_corridor_reasoning: true,
            ..plain
        },
        // Shared target reasoning refines target splits, so it needs target reasoning on.
        CbsOptions {
            target_reasoning: true,
            shared_target_reasoning: true,
            ..plain
        },
        CbsOptions {
            rectangle_reasoning: false,
            corridor_reasoning: false,
            pseudo_corridor_reasoning: false,
            ..strongest()
        },
    ]);
    v
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 200,
        rng_seed: proptest::test_runner::RngSeed::Fixed(2026),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]
    #[test]
    fn cbs_sum_of_costs_is_the_joint_optimum(s in scenario_strategy()) {
        prop_assume!(!s.agents.is_empty() && s.validate().is_empty());
        let optimum = joint_optimum(&s);
        let instance = match SearchInstance::new(&s) {
            Ok(i) => Rc::new(i),
            Err(_) => {
                // A robot cut off from a stop: the joint search agrees nothing works.
                prop_assert_eq!(optimum, None);
                return Ok(());
            }
        };
        // Unsolvable instances make CBS grow its tree without end: a small budget shows it
        // never claims a plan.
        let max_nodes = if optimum.is_some() { 5_000 } else { 30 };
        for options in all_options() {
            let options = CbsOptions { max_nodes, ..options };
            let outcome = Cbs::new(Rc::clone(&instance), options).run_to_end();
            match (&outcome, optimum) {
                (Outcome::Solved(sol), Some(best)) => {
                    prop_assert_eq!(check_grid_plan(&s, &sol.plan), vec![]);
                    prop_assert_eq!(sol.statistics.sum_of_costs, best, "options {:?}", options);
                }
                (Outcome::Solved(_), None) => prop_assert!(false, "CBS solved an unsolvable instance"),
                // Plain CBS may run out of nodes on a hard tiny instance; its bound must still
                // be sound, and the full set of improvements must not need that excuse.
                (Outcome::BudgetExhausted { lower_bound, .. }, Some(best)) if options != strongest() => {
                    prop_assert!(*lower_bound <= best, "bound {} above optimum {}", lower_bound, best);
                }
                (_, Some(best)) => prop_assert!(false, "CBS gave {:?}, optimum {}", outcome, best),
                (_, None) => {}
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 120,
        rng_seed: proptest::test_runner::RngSeed::Fixed(2027),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]
    #[test]
    fn eecbs_is_within_its_factor_of_the_joint_optimum(s in scenario_strategy()) {
        prop_assume!(!s.agents.is_empty() && s.validate().is_empty());
        let Some(optimum) = joint_optimum(&s) else { return Ok(()) };
        let instance = Rc::new(SearchInstance::new(&s).expect("a solvable instance"));
        for w in [1.0, 1.1, 1.5, 3.0] {
            for heuristic in [Heuristic::None, Heuristic::Wdg] {
                let options = CbsOptions { heuristic, ..strongest() };
                let w = Suboptimality::new(w).unwrap();
                let outcome = Eecbs::new(Rc::clone(&instance), options, w).run_to_end();
                let Outcome::Solved(sol) = &outcome else {
                    return Err(TestCaseError::fail(format!("EECBS w = {w} gave {outcome:?}, optimum {optimum}")));
                };
                prop_assert_eq!(check_grid_plan(&s, &sol.plan), vec![]);
                let st = &sol.statistics;
                let bound = st.lower_bound.expect("EECBS reports its bound");
                prop_assert!(bound <= optimum, "bound {} above optimum {}", bound, optimum);
                prop_assert!(st.sum_of_costs >= optimum);
                prop_assert!(st.sum_of_costs as f64 <= w.get() * bound as f64 + 1e-9,
                    "w = {}: cost {} above w × bound {}", w, st.sum_of_costs, bound);
                prop_assert!(st.suboptimality_ratio().unwrap() <= w.get() + 1e-9);
                if w.get() == 1.0 {
                    prop_assert_eq!(st.sum_of_costs, optimum);
                }
            }
        }
    }
}

/// Runs CBS on `s` with each of `settings`, asserting each gets a checked plan costing the
/// joint `optimum`; `counts` is told of every split (with the search, to look at its nodes)
/// and says how many of the splits a seeded family is about it made. Their sum.
fn optimal_with_each(
    s: &Scenario,
    optimum: u64,
    settings: [CbsOptions; 2],
    mut counts: impl FnMut(&Cbs, &CbsEvent) -> usize,
) -> usize {
    let instance = Rc::new(SearchInstance::new(s).unwrap());
    let mut counted = 0;
    for options in settings {
        let mut cbs = Cbs::new(Rc::clone(&instance), options);
        let outcome = loop {
            match cbs.step() {
                Step::Working(event @ CbsEvent::Split { .. }) => counted += counts(&cbs, &event),
                Step::Working(_) => {}
                Step::Finished(outcome) => break outcome,
            }
        };
        let Outcome::Solved(sol) = &outcome else {
            panic!("{options:?} gave {outcome:?}, optimum {optimum}");
        };
        assert_eq!(check_grid_plan(s, &sol.plan), vec![]);
        assert_eq!(sol.statistics.sum_of_costs, optimum, "{options:?} on {s:?}");
    }
    counted
}

/// 1 for a split one of whose children has a constraint `is_kind` picks out, else 0.
fn split_with(event: &CbsEvent, is_kind: impl Fn(&BanView) -> bool) -> usize {
    match event {
        CbsEvent::Split { children, .. } => {
            usize::from(children.iter().any(|c| is_kind(&c.constraint)))
        }
        _ => 0,
    }
}

/// Two or three robots crossing open grids the same way (where rectangles form), seeded: CBS
/// with rectangle reasoning alone and with every improvement gets the joint optimum, and
/// the barriers are really used.
#[test]
fn rectangle_reasoning_keeps_cbs_optimal_on_open_grids() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(14);
    let alone = CbsOptions {
        rectangle_reasoning: true,
        max_nodes: 5_000,
        ..CbsOptions::classic()
    };
    let mut barrier_splits = 0;
    for _ in 0..120 {
        let (w, h) = (rng.random_range(4..=6), rng.random_range(4..=6));
        let grid = Grid::new(w, h).unwrap();
        // Starts in the lower-left quarter, goals in the upper-right one: every robot moves
        // right and up, so shortest paths cross in rectangles.
        let quarter = |low: bool| -> Vec<Cell> {
            let (xs, ys) = if low {
                (0..w as i32 / 2, 0..h as i32 / 2)
            } else {
                (w as i32 / 2..w as i32, h as i32 / 2..h as i32)
            };
            ys.flat_map(|y| xs.clone().map(move |x| Cell::new(x, y)))
                .collect()
        };
        let (mut starts, mut goals) = (quarter(true), quarter(false));
        let robots = if w * h <= 16 { 3 } else { 2 };
        let agents: Vec<Agent> = (0..robots)
            .map(|i| {
                let start = starts.swap_remove(rng.random_range(0..starts.len()));
                let goal = goals.swap_remove(rng.random_range(0..goals.len()));
                Agent::new(i, start, goal)
            })
            .collect();
        let s = Scenario::new(grid, agents);
        let optimum = joint_optimum(&s).expect("open grids are solvable");
        barrier_splits += optimal_with_each(&s, optimum, [alone, strongest()], |_, event| {
            split_with(event, |c| matches!(c, BanView::Barrier { .. }))
        });
    }
    assert!(barrier_splits > 0, "no rectangle was split on");
    eprintln!("{barrier_splits} splits with barriers");
}

/// Two robots swapping ends of a corridor (a free middle row, the rows beside it walls but
/// for a few seeded pockets and bypasses), seeded: CBS with corridor reasoning alone and
/// with every improvement gets the joint optimum, and the range constraints are really used.
#[test]
fn corridor_reasoning_keeps_cbs_optimal_in_corridors() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    let alone = CbsOptions {
        corridor_reasoning: true,
        max_nodes: 5_000,
        ..CbsOptions::classic()
    };
    let mut corridor_splits = 0;
    for _ in 0..100 {
        let w = rng.random_range(5..=9);
        let mut grid = Grid::new(w, 3).unwrap();
        for x in 0..w as i32 {
            for y in [0, 2] {
                if !rng.random_bool(0.2) {
                    grid.set_blocked(Cell::new(x, y), true);
                }
            }
        }
        let (left, right) = (
            rng.random_range(0..2),
            w as i32 - 1 - rng.random_range(0..2),
        );
        let agents = vec![
            Agent::new(0, Cell::new(left, 1), Cell::new(right, 1)),
            Agent::new(1, Cell::new(right, 1), Cell::new(left, 1)),
        ];
        let s = Scenario::new(grid, agents);
        let Some(optimum) = joint_optimum(&s) else {
            continue;
        };
        corridor_splits += optimal_with_each(&s, optimum, [alone, strongest()], |_, event| {
            split_with(event, |c| matches!(c, BanView::Before { .. }))
        });
    }
    assert!(corridor_splits > 0, "no corridor was split on");
    eprintln!("{corridor_splits} splits with range constraints");
}

/// Two robots swapping the ends of a row of an open grid (a few seeded walls elsewhere), a
/// third one on some, seeded: CBS with pseudo-corridor reasoning alone and with every
/// improvement gets the joint optimum, and head-on meetings in the open are really split
/// with range constraints.
#[test]
fn pseudo_corridor_reasoning_keeps_cbs_optimal_head_on() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(15);
    let alone = CbsOptions {
        pseudo_corridor_reasoning: true,
        max_nodes: 5_000,
        ..CbsOptions::classic()
    };
    let mut range_splits = 0;
    for _ in 0..120 {
        let (w, h) = (rng.random_range(4..=6), rng.random_range(2..=5));
        let mut grid = Grid::new(w, h).unwrap();
        let row = rng.random_range(0..h as i32);
        for y in (0..h as i32).filter(|&y| y != row) {
            for x in 0..w as i32 {
                if rng.random_bool(0.15) {
                    grid.set_blocked(Cell::new(x, y), true);
                }
            }
        }
        let (left, right) = (Cell::new(0, row), Cell::new(w as i32 - 1, row));
        let mut agents = vec![Agent::new(0, left, right), Agent::new(1, right, left)];
        if w * h <= 20 && rng.random_bool(0.5) {
            let free: Vec<Cell> = (0..h as i32)
                .filter(|&y| y != row)
                .flat_map(|y| (0..w as i32).map(move |x| Cell::new(x, y)))
                .filter(|&c| !grid.is_blocked(c))
                .collect();
            if free.len() >= 2 {
                let start = free[rng.random_range(0..free.len())];
                let goal = free[rng.random_range(0..free.len())];
                agents.push(Agent::new(2, start, goal));
            }
        }
        let s = Scenario::new(grid, agents);
        if !s.validate().is_empty() {
            continue;
        }
        let Some(optimum) = joint_optimum(&s) else {
            continue;
        };
        range_splits += optimal_with_each(&s, optimum, [alone, strongest()], |_, event| {
            split_with(event, |c| matches!(c, BanView::Before { .. }))
        });
    }
    assert!(
        range_splits > 0,
        "no head-on meeting was split with range constraints"
    );
    eprintln!("{range_splits} splits with range constraints");
}

/// A robot parked on its goal in the middle row of a three-row grid (seeded walls in the
/// outer rows) and two robots crossing that row after it arrived, one behind the other,
/// seeded: CBS with shared target reasoning alone (with target reasoning) and with every
/// improvement gets the joint optimum, and some "keep off the goal" child really replans
/// both crossing robots.
#[test]
fn shared_target_reasoning_keeps_cbs_optimal_past_a_parked_robot() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(16);
    let alone = CbsOptions {
        target_reasoning: true,
        shared_target_reasoning: true,
        max_nodes: 5_000,
        ..CbsOptions::classic()
    };
    let mut shared_splits = 0;
    for _ in 0..100 {
        let w = rng.random_range(5..=7);
        let mut grid = Grid::new(w, 3).unwrap();
        for x in 0..w as i32 {
            for y in [0, 2] {
                if rng.random_bool(0.3) {
                    grid.set_blocked(Cell::new(x, y), true);
                }
            }
        }
        let goal = Cell::new(rng.random_range(2..w as i32 - 2), 1);
        let parked_start = Cell::new(goal.x, 2 * rng.random_range(0..2));
        grid.set_blocked(parked_start, false);
        let end = w as i32 - 1;
        let agents = vec![
            Agent::new(0, parked_start, goal),
            Agent::new(1, Cell::new(0, 1), Cell::new(end - 1, 1)),
            Agent::new(2, Cell::new(1, 1), Cell::new(end, 1)),
        ];
        let s = Scenario::new(grid, agents);
        let Some(optimum) = joint_optimum(&s) else {
            continue;
        };
        shared_splits += optimal_with_each(&s, optimum, [alone, strongest()], |cbs, event| {
            let CbsEvent::Split { node, children, .. } = event else {
                return 0;
            };
            let before = cbs.node_paths(node.id).unwrap();
            let replanned = |child| {
                let after = cbs.node_paths(child).unwrap();
                before.iter().zip(&after).filter(|(b, a)| b != a).count()
            };
            children
                .iter()
                .filter_map(|c| c.node)
                .filter(|&(child, _)| replanned(child) > 1)
                .count()
        });
    }
    assert!(shared_splits > 0, "no target split replanned two robots");
    eprintln!("{shared_splits} target splits replanned two robots");
}
