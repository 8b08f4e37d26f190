//! CCBS's conflicts: which actions of two robots' timed paths collide, found exactly in
//! continuous time ([`super::timed`]), and how resolving one changes the robots' costs.

use super::sipp::TimedPath;
use super::timed::{closest_approach, collide, Action};
use serde::Serialize;
use std::sync::Arc;

/// Robots `a` and `b` come within `distance` (< 2r) of each other at time `t`, doing
/// `action_a` and `action_b`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Conflict {
    /// The first robot, as an index in the scenario's robot list (0-based).
    pub a: usize,
    /// The second robot, as an index in the scenario's robot list (0-based).
    pub b: usize,
    /// What robot `a` is doing when they come too close.
    pub action_a: Action,
    /// What robot `b` is doing when they come too close.
    pub action_b: Action,
    /// The moment of closest approach, in time steps (not necessarily whole).
    pub t: f64,
    /// Their centres' distance then, in grid units.
    pub distance: f64,
}

/// How resolving a conflict changes the two robots' costs (the paper's classes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Cardinality {
    /// Both robots' paths get dearer.
    Cardinal,
    /// One robot's does.
    SemiCardinal,
    /// Neither: a path as cheap avoids it.
    NonCardinal,
}

/// The earliest collision between two robots' paths, found by walking both action lists in
/// time order and testing every pair of actions that overlap in time.
pub fn first_conflict(
    a: usize,
    pa: &TimedPath,
    b: usize,
    pb: &TimedPath,
    min_dist: f64,
) -> Option<Conflict> {
    let (mut i, mut j) = (0, 0);
    while i < pa.actions.len() && j < pb.actions.len() {
        let (x, y) = (&pa.actions[i], &pb.actions[j]);
        if collide(x, y, min_dist) {
            let (t, distance) = closest_approach(x, y)?;
            return Some(Conflict {
                a,
                b,
                action_a: *x,
                action_b: *y,
                t,
                distance,
            });
        }
        match (x.t1, y.t1) {
            (None, None) => return None,
            (Some(ex), Some(ey)) if ex == ey => {
                i += 1;
                j += 1;
            }
            (Some(ex), ey) if ey.is_none_or(|ey| ex < ey) => i += 1,
            _ => j += 1,
        }
    }
    None
}

/// The first conflict of every pair of robots, earliest first (ties by robots).
pub fn all_conflicts(paths: &[Arc<TimedPath>], min_dist: f64) -> Vec<Conflict> {
    let mut out = Vec::new();
    for a in 0..paths.len() {
        for b in a + 1..paths.len() {
            out.extend(first_conflict(a, &paths[a], b, &paths[b], min_dist));
        }
    }
    out.sort_by(|x, y| x.t.total_cmp(&y.t).then((x.a, x.b).cmp(&(y.a, y.b))));
    out
}
