//! What the native and the browser RRT tests both compute: a digest of trees and plans grown
//! from fixed seeds on the lab's map. The same seed must give the same digest on both.

use planlab::continuous::tree::{StageSearch, TreeAlgo};
use planlab::continuous::workspace::Workspace;
use planlab::continuous::{geometry::Point, plan, ContinuousAlgo, Params};
use planlab::grid::{Cell, Grid};
use planlab::scenario::{Agent, Scenario};
use std::fmt::Write;
use std::sync::Arc;

/// The obstacles of the student's final-challenge map (env_2.yaml), row by row.
fn lab_grid() -> Grid {
    let rows: [(i32, &[i32]); 4] = [
        (2, &[2, 3, 4, 5, 6]),
        (4, &[0, 1, 2, 3, 4, 7, 8, 9]),
        (6, &[3, 4, 5, 6, 7]),
        (8, &[0, 1, 2, 5, 6, 7, 8, 9]),
    ];
    let mut g = Grid::new(10, 10).unwrap();
    for (y, xs) in rows {
        for &x in xs {
            g.set_blocked(Cell::new(x, y), true);
        }
    }
    g
}

fn fnv(hash: &mut u64, bits: u64) {
    for byte in bits.to_le_bytes() {
        *hash ^= byte as u64;
        *hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
}

fn tree_line(algo: TreeAlgo, samples: u32, seed: u64) -> String {
    let ws = Arc::new(Workspace::new(&lab_grid(), 0.2));
    let params = Params {
        samples,
        ..Params::default()
    }
    .tree_params(&ws);
    let (from, to) = (Point::new(9.0, 9.0), Point::new(6.0, 0.0));
    let mut s = StageSearch::new(ws, algo, params, from, to, seed);
    while !s.is_done() {
        s.step();
    }
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for n in s.tree().nodes() {
        fnv(&mut h, n.point.x.to_bits());
        fnv(&mut h, n.point.y.to_bits());
        fnv(&mut h, n.parent.map_or(u64::MAX, u64::from));
        fnv(&mut h, n.cost.to_bits());
    }
    let best = s.best_cost().map_or("none".into(), |c| format!("{c:?}"));
    format!(
        "{algo:?} seed {seed}: {} nodes, best {best}, digest {h:016x}",
        s.tree().len()
    )
}

fn plan_line(algo: ContinuousAlgo, seed: u64) -> String {
    let scenario = Scenario::new(
        lab_grid(),
        vec![
            Agent::new(1, Cell::new(9, 9), Cell::new(3, 0)).with_fetch(vec![Cell::new(9, 6)]),
            Agent::new(2, Cell::new(0, 9), Cell::new(6, 0)).with_fetch(vec![Cell::new(0, 6)]),
        ],
    );
    let params = Params {
        samples: 1500,
        ..Params::default()
    };
    let name = algo.name();
    match plan(&scenario, &algo, &params, seed) {
        Ok((p, stats)) => {
            let mut h = 0xcbf2_9ce4_8422_2325u64;
            for a in &p.agents {
                for w in &a.waypoints {
                    fnv(&mut h, w.t as u64);
                    fnv(&mut h, w.x.to_bits());
                    fnv(&mut h, w.y.to_bits());
                }
            }
            format!(
                "{name} seed {seed}: {} waypoints, {} CBS nodes, digest {h:016x}",
                p.lab_cost(),
                stats.cbs_nodes
            )
        }
        Err(e) => format!("{name} seed {seed}: failed: {e}"),
    }
}

/// One line per run.
pub fn digest() -> String {
    let mut out = String::new();
    for seed in [1, 42] {
        let _ = writeln!(out, "{}", tree_line(TreeAlgo::Rrt, 3000, seed));
        let _ = writeln!(out, "{}", tree_line(TreeAlgo::RrtStar, 3000, seed));
    }
    for algo in ["cbs-rrt", "cbs-rrt-star", "hybrid"] {
        let _ = writeln!(
            out,
            "{}",
            plan_line(ContinuousAlgo::parse(algo).unwrap(), 7)
        );
    }
    out
}

/// The first line where two digests differ, for a readable failure.
pub fn first_difference(golden: &str, got: &str) -> Option<String> {
    if golden == got {
        return None;
    }
    let g: Vec<&str> = golden.lines().collect();
    let o: Vec<&str> = got.lines().collect();
    let k = (0..g.len().max(o.len()))
        .find(|&k| g.get(k) != o.get(k))
        .unwrap_or(0);
    Some(format!(
        "line {}: expected {:?}, got {:?}",
        k + 1,
        g.get(k).copied().unwrap_or("<end>"),
        o.get(k).copied().unwrap_or("<end>")
    ))
}
