//! A seeded generator of lab-style scenarios: a 10 × 10 arena with maze-like walls (straight
//! wall runs of 2–4 cells, about a fifth of the floor, every free cell reachable from every
//! other), 2–6 robots, each with a start, one or two fetch points and a goal. The tests and
//! `planlab bench-ccbs` plan these with continuous CBS and grid CBS side by side.

use crate::grid::{Cell, Grid};
use crate::scenario::{Agent, Scenario};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The arena's side, as in the course's lab.
pub const SIDE: u32 = 10;
/// Wall cells aimed for.
const WALL_CELLS: usize = 20;

/// The scenario of `seed` (the same seed, the same scenario, on every platform).
pub fn lab_scenario(seed: u64) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let grid = maze(&mut rng);
    let mut free: Vec<Cell> = (0..grid.cell_count())
        .map(|i| grid.cell_at(i))
        .filter(|&c| grid.is_free(c))
        .collect();
    let robots = rng.random_range(2..=6usize);
    // Starts and goals each distinct; fetch points anywhere free but not on a start or goal.
    free.shuffle(&mut rng);
    let (starts, rest) = free.split_at(robots);
    let (goals, rest) = rest.split_at(robots);
    let agents = (0..robots)
        .map(|i| {
            let fetches = rng.random_range(1..=2usize);
            let fetch = (0..fetches)
                .map(|_| rest[rng.random_range(0..rest.len())])
                .collect();
            Agent::new(i as i64 + 1, starts[i], goals[i]).with_fetch(fetch)
        })
        .collect();
    Scenario::new(grid, agents)
}

/// Wall runs dropped at random, each kept only if every free cell stays connected.
fn maze(rng: &mut ChaCha8Rng) -> Grid {
    let mut grid = Grid::new(u64::from(SIDE), u64::from(SIDE)).unwrap_or_else(|_| unreachable!());
    let side = SIDE as i32;
    let mut walls = 0;
    for _ in 0..200 {
        if walls >= WALL_CELLS {
            break;
        }
        let len = rng.random_range(2..=4);
        let across = rng.random_bool(0.5);
        let (x, y) = (rng.random_range(0..side), rng.random_range(0..side));
        let run: Vec<Cell> = (0..len)
            .map(|k| {
                if across {
                    Cell::new(x + k, y)
                } else {
                    Cell::new(x, y + k)
                }
            })
            .filter(|&c| grid.is_free(c))
            .collect();
        for &c in &run {
            grid.set_blocked(c, true);
        }
        if connected(&grid) {
            walls += run.len();
        } else {
            for &c in &run {
                grid.set_blocked(c, false);
            }
        }
    }
    grid
}

/// Whether every free cell reaches every other by 4-connected moves.
fn connected(grid: &Grid) -> bool {
    let free = (0..grid.cell_count()).filter(|&i| grid.is_free(grid.cell_at(i)));
    let Some(first) = free.clone().next() else {
        return true;
    };
    let mut seen = vec![false; grid.cell_count()];
    let mut stack = vec![first];
    seen[first] = true;
    let mut count = 1;
    while let Some(i) = stack.pop() {
        for n in grid.free_neighbours(grid.cell_at(i)) {
            if let Some(j) = grid.index(n).filter(|&j| !seen[j]) {
                seen[j] = true;
                count += 1;
                stack.push(j);
            }
        }
    }
    count == free.count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenarios_are_valid_connected_and_reproducible() {
        for seed in 0..30 {
            let s = lab_scenario(seed);
            assert!(s.validate().is_empty(), "seed {seed}: {:?}", s.validate());
            assert!(connected(&s.grid));
            assert!((2..=6).contains(&s.agents.len()));
            assert!(s.grid.obstacle_count() >= 10, "seed {seed} has walls");
            assert_eq!(s, lab_scenario(seed));
        }
    }
}
