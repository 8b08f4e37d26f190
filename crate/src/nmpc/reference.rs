//! What each robot tracks. In plan mode, the plan's path in time: waypoint k is due at
//! `k_t · seconds_per_step`, and between waypoints the reference moves in a straight line at
//! constant speed (the plan's own meaning, see [`crate::plan::Waypoint`]). In straight mode,
//! the seed's setup: a point running from the robot straight toward its next stop, walls or
//! not.

use crate::grid::Cell;
use crate::plan::{AgentPlan, Coords, Waypoint};
use crate::scenario::Agent;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// What a robot under NMPC tracks (`plan` or `straight` in settings files).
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

/// How close (grid units) a continuous plan's waypoint must come to a stop to count as
/// passing it; RRT paths end near, not exactly at, their goals.
const CONTINUOUS_STOP_TOLERANCE: f64 = 0.5;
/// The same for grid plans: exactly on the cell centre, up to round-off.
const GRID_STOP_TOLERANCE: f64 = 1e-6;

/// A robot's reference from its path in the plan, and the due time (s) of each of its fetch
/// points on it. The path must start at the robot's start, pass its fetch points in order
/// and end at its goal; a continuous plan's waypoints that pass within half a cell of a stop
/// are moved onto it, so the reference runs exactly through every stop.
pub fn plan_reference(
    agent: &Agent,
    path: &AgentPlan,
    coords: Coords,
    seconds_per_step: f64,
    cell_size: f64,
) -> Result<(TimedPath, Vec<f64>), String> {
    let mut w = path.waypoints.clone();
    if w.is_empty() {
        return Err("has an empty path in the plan".into());
    }
    if let Some(k) = w.iter().position(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(format!(
            "waypoint {k} has a coordinate that is not a number"
        ));
    }
    if let Some(k) = (1..w.len()).find(|&k| w[k].t < w[k - 1].t) {
        return Err(format!("waypoint {k} goes back in time"));
    }
    let tol = match coords {
        Coords::Grid => GRID_STOP_TOLERANCE,
        Coords::Continuous => CONTINUOUS_STOP_TOLERANCE,
    };
    let near = |p: &Waypoint, c: Cell| (p.x - c.x as f64).hypot(p.y - c.y as f64) <= tol;
    let snap = |p: &mut Waypoint, c: Cell| {
        p.x = c.x as f64;
        p.y = c.y as f64;
    };
    let last = w.len() - 1;
    if !near(&w[0], agent.start) {
        return Err(format!(
            "the plan starts at ({}, {}), not at its start {}",
            w[0].x, w[0].y, agent.start
        ));
    }
    if !near(&w[last], agent.goal) {
        return Err(format!(
            "the plan ends at ({}, {}), not at its goal {}",
            w[last].x, w[last].y, agent.goal
        ));
    }
    snap(&mut w[0], agent.start);
    snap(&mut w[last], agent.goal);
    let mut due = Vec::with_capacity(agent.fetch.len());
    let mut from = 0;
    for (k, &fetch) in agent.fetch.iter().enumerate() {
        let Some(i) = (from..w.len()).find(|&i| near(&w[i], fetch)) else {
            return Err(format!(
                "the plan does not pass through fetch point {fetch} (fetch[{k}]) in order"
            ));
        };
        snap(&mut w[i], fetch);
        due.push(w[i].t as f64 * seconds_per_step);
        from = i;
    }
    Ok((TimedPath::new(&w, seconds_per_step, cell_size), due))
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
        assert_eq!(p.first_move(), Some(Vector2::new(0.5, 0.0)));
    }

    #[test]
    fn continuous_paths_are_snapped_onto_the_stops_and_grid_paths_must_hit_them() {
        let agent =
            Agent::new(1, Cell::new(0, 0), Cell::new(2, 0)).with_fetch(vec![Cell::new(1, 1)]);
        let w = |t, x, y| Waypoint { t, x, y };
        let path = AgentPlan {
            name: 1.into(),
            waypoints: vec![w(0, 0.0, 0.0), w(1, 0.9, 1.2), w(2, 1.98, 0.1)],
        };
        let (timed, due) = plan_reference(&agent, &path, Coords::Continuous, 2.0, 1.0).unwrap();
        assert_eq!(due, vec![2.0]);
        assert_eq!(timed.at(2.0), Vector2::new(1.0, 1.0));
        assert_eq!(timed.at(4.0), Vector2::new(2.0, 0.0));
        let err = plan_reference(&agent, &path, Coords::Grid, 2.0, 1.0).unwrap_err();
        assert_eq!(err, "the plan ends at (1.98, 0.1), not at its goal (2, 0)");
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
