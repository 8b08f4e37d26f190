//! Helpers shared by the integration tests.
#![allow(dead_code)]

use planlab::grid::Cell;
use planlab::scenario::Scenario;

/// Checks a plan against the scenario without sharing code with the planners: starts,
/// unit moves on free cells, fetch points in order, goals reached and kept, no vertex or swap
/// conflicts with finished robots parked. Returns every violation.
pub fn violations(s: &Scenario, paths: &[Vec<Cell>]) -> Vec<String> {
    let mut out = Vec::new();
    if paths.len() != s.agents.len() {
        out.push(format!("{} paths for {} robots", paths.len(), s.agents.len()));
        return out;
    }
    for (i, (a, p)) in s.agents.iter().zip(paths).enumerate() {
        if p.first() != Some(&a.start) {
            out.push(format!("robot {i} does not start at {}", a.start));
        }
        if p.last() != Some(&a.goal) {
            out.push(format!("robot {i} does not end at {}", a.goal));
        }
        for (t, w) in p.windows(2).enumerate() {
            if w[0].manhattan(w[1]) > 1 {
                out.push(format!("robot {i} jumps at t={}", t + 1));
            }
        }
        for (t, c) in p.iter().enumerate() {
            if !s.grid.is_free(*c) {
                out.push(format!("robot {i} on a wall at t={t}"));
            }
        }
        let mut next = 0;
        for c in p {
            while next < a.fetch.len() && *c == a.fetch[next] {
                next += 1;
            }
        }
        if next < a.fetch.len() {
            out.push(format!("robot {i} misses fetch point {}", next + 1));
        }
    }
    let at = |p: &Vec<Cell>, t: usize| p[t.min(p.len() - 1)];
    let end = paths.iter().map(|p| p.len()).max().unwrap_or(0);
    for t in 0..end {
        for i in 0..paths.len() {
            for j in i + 1..paths.len() {
                if at(&paths[i], t) == at(&paths[j], t) {
                    out.push(format!("robots {i} and {j} meet at t={t}"));
                }
                if t > 0
                    && at(&paths[i], t) == at(&paths[j], t - 1)
                    && at(&paths[j], t) == at(&paths[i], t - 1)
                {
                    out.push(format!("robots {i} and {j} swap at t={t}"));
                }
            }
        }
    }
    out
}

pub fn sum_of_costs(paths: &[Vec<Cell>]) -> u64 {
    paths.iter().map(|p| p.len() as u64 - 1).sum()
}
