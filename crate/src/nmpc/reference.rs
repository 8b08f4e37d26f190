//! What each robot tracks. In plan mode, the plan's path in time: waypoint k is due at
//! `k_t · seconds_per_step`, and between waypoints the reference moves in a straight line at
//! constant speed (the plan's own meaning, see [`crate::plan::Waypoint`]). In straight mode,
//! the seed's setup: a point running from the robot straight toward its next stop, walls or
//! not.

use crate::plan::Waypoint;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReferenceMode {
    /// Track the plan's timed path.
    Plan,
    /// Head straight for the next fetch point or the goal (the seed's NMPC; stalls at walls).
    Straight,
}

/// A plan's path for one robot as positions (metres) at times (seconds).
#[derive(Clone, Debug, PartialEq)]
pub struct TimedPath {
    times: Vec<f64>,
    points: Vec<Vector2<f64>>,
}

impl TimedPath {
    /// The path of `waypoints` (grid units, strictly increasing `t`, at least one).
    pub fn new(waypoints: &[Waypoint], seconds_per_step: f64, cell_size: f64) -> TimedPath {
        TimedPath {
            times: waypoints
                .iter()
                .map(|w| w.t as f64 * seconds_per_step)
                .collect(),
            points: waypoints
                .iter()
                .map(|w| Vector2::new(w.x, w.y) * cell_size)
                .collect(),
        }
    }

    /// When the last waypoint is due.
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }

    /// Where the reference is at time `t`: before the start at the start, after the end at
    /// the end.
    pub fn at(&self, t: f64) -> Vector2<f64> {
        let next = self.times.partition_point(|&ti| ti <= t);
        if next == 0 {
            return self.points[0];
        }
        if next == self.times.len() {
            return self.points[next - 1];
        }
        let (t0, t1) = (self.times[next - 1], self.times[next]);
        let s = (t - t0) / (t1 - t0);
        self.points[next - 1] + (self.points[next] - self.points[next - 1]) * s
    }

    /// The due time of the first waypoint due at or after `after_s` that lies within `tol`
    /// of `target`.
    pub fn first_visit(&self, target: Vector2<f64>, after_s: f64, tol: f64) -> Option<f64> {
        self.times
            .iter()
            .zip(&self.points)
            .find(|(&t, p)| t >= after_s && (*p - target).norm() <= tol)
            .map(|(&t, _)| t)
    }

    /// The first position that differs from the start, if the path moves at all.
    pub fn first_move(&self) -> Option<Vector2<f64>> {
        self.points
            .iter()
            .find(|p| (*p - self.points[0]).norm() > 1e-9)
            .copied()
    }

    /// Fills `out[k]` with the reference at `clock + k·dt`, never past `hold_s` (the due
    /// time of a fetch point not yet visited: the reference waits there for the robot).
    pub fn sample(&self, clock: f64, dt: f64, hold_s: f64, out: &mut [Vector2<f64>]) {
        for (k, r) in out.iter_mut().enumerate() {
            *r = self.at((clock + k as f64 * dt).min(hold_s));
        }
    }
}

/// Fills `out[k]` with the point `k·dt·speed` along the straight line from `from` to
/// `target`, stopping at the target.
pub fn sample_straight(
    from: Vector2<f64>,
    target: Vector2<f64>,
    speed: f64,
    dt: f64,
    out: &mut [Vector2<f64>],
) {
    let gap = target - from;
    let length = gap.norm();
    for (k, r) in out.iter_mut().enumerate() {
        let travelled = (k as f64 * dt * speed).min(length);
        *r = if length > 0.0 {
            from + gap * (travelled / length)
        } else {
            target
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path() -> TimedPath {
        let w = |t, x, y| Waypoint { t, x, y };
        // Right one cell, wait one step, up one cell.
        TimedPath::new(
            &[
                w(0, 0.0, 0.0),
                w(1, 1.0, 0.0),
                w(2, 1.0, 0.0),
                w(3, 1.0, 1.0),
            ],
            4.0,
            0.5,
        )
    }

    #[test]
    fn the_plan_is_followed_at_its_own_pace_with_waits() {
        let p = path();
        assert_eq!(p.duration(), 12.0);
        assert_eq!(p.at(-1.0), Vector2::new(0.0, 0.0));
        assert_eq!(p.at(2.0), Vector2::new(0.25, 0.0));
        assert_eq!(p.at(6.0), Vector2::new(0.5, 0.0));
        assert_eq!(p.at(10.0), Vector2::new(0.5, 0.25));
        assert_eq!(p.at(99.0), Vector2::new(0.5, 0.5));
        assert_eq!(p.first_visit(Vector2::new(0.5, 0.0), 0.0, 1e-6), Some(4.0));
        assert_eq!(p.first_visit(Vector2::new(0.5, 0.0), 5.0, 1e-6), Some(8.0));
        assert_eq!(p.first_visit(Vector2::new(3.0, 0.0), 0.0, 1e-6), None);
        assert_eq!(p.first_move(), Some(Vector2::new(0.5, 0.0)));
    }

    #[test]
    fn sampling_waits_at_an_unvisited_fetch_point() {
        let p = path();
        let mut out = [Vector2::zeros(); 4];
        p.sample(2.0, 1.0, 4.0, &mut out);
        assert_eq!(out[0], Vector2::new(0.25, 0.0));
        assert_eq!(out[2], Vector2::new(0.5, 0.0));
        assert_eq!(out[3], Vector2::new(0.5, 0.0));
    }

    #[test]
    fn the_straight_reference_runs_into_whatever_is_in_the_way() {
        let mut out = [Vector2::zeros(); 5];
        sample_straight(
            Vector2::new(0.0, 0.0),
            Vector2::new(0.0, -0.3),
            1.0,
            0.1,
            &mut out,
        );
        assert!((out[2] - Vector2::new(0.0, -0.2)).norm() < 1e-12);
        assert!((out[4] - Vector2::new(0.0, -0.3)).norm() < 1e-12);
    }
}
