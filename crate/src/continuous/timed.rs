//! Timed actions of disk robots and the exact geometry CCBS needs between them: whether two
//! actions collide, and over which interval one action is unsafe against another.
//!
//! An action is a straight move at constant speed from one roadmap vertex to another between
//! two whole time steps, a wait on a vertex (from = to), or the final park on the goal (no
//! end). Two robots collide when their centres come closer than `min_dist` (2r) at some
//! moment both actions are under way. Everything here is closed form, as in the reference
//! CCBS's `check_conflict` and `get_wait_constraint` (PathPlanning/Continuous-CBS); the
//! unsafe start times of a move are found by testing each whole step exactly instead of the
//! reference's bisection, since moves here start on whole steps only.

use super::geometry::Point;
use serde::Serialize;

/// Two centres count as colliding below `min_dist` plus this slack, so a plan that CCBS
/// accepts keeps a margin above the independent checker's round-off allowance.
pub const CONFLICT_SLACK: f64 = 1e-6;

/// One timed action of a robot on its roadmap.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Action {
    /// Roadmap vertex the action leaves (for a wait or park: the vertex it stays on).
    pub u: u32,
    /// Roadmap vertex the action ends on (= `u` for a wait or park).
    pub v: u32,
    /// Where `u` is, in grid units.
    pub from: Point,
    /// Where `v` is, in grid units.
    pub to: Point,
    /// Whole time step the action starts.
    pub t0: u32,
    /// Whole time step it ends; `None` for the final park, which lasts for ever.
    pub t1: Option<u32>,
}

impl Action {
    /// A wait or park on one vertex.
    pub fn is_wait(&self) -> bool {
        self.u == self.v
    }

    fn end(&self) -> f64 {
        self.t1.map_or(f64::INFINITY, f64::from)
    }

    fn velocity(&self) -> Point {
        match self.t1 {
            Some(t1) if t1 > self.t0 && !self.is_wait() => {
                (self.to - self.from) * (1.0 / f64::from(t1 - self.t0))
            }
            _ => Point::new(0.0, 0.0),
        }
    }

    /// The position at time `t` (inside the action's span).
    pub fn position(&self, t: f64) -> Point {
        self.from + self.velocity() * (t - f64::from(self.t0))
    }

    /// The same action started `s` instead of `t0`.
    pub fn shifted_to(&self, s: u32) -> Action {
        Action {
            t0: s,
            t1: self.t1.map(|t1| t1 - self.t0 + s),
            ..*self
        }
    }
}

/// Where two actions come closest while both are under way: the time and the distance.
/// `None` when their spans do not overlap for a positive time (a shared instant is covered
/// by the neighbouring actions).
pub fn closest_approach(a: &Action, b: &Action) -> Option<(f64, f64)> {
    let start = f64::from(a.t0.max(b.t0));
    let end = a.end().min(b.end());
    if start >= end {
        return None;
    }
    // Relative position w + v τ for τ in [0, end − start].
    let w = b.position(start) - a.position(start);
    let v = b.velocity() - a.velocity();
    let vv = v.dot(v);
    let tau = if vv == 0.0 {
        0.0
    } else {
        (-w.dot(v) / vv).clamp(0.0, end - start)
    };
    Some((start + tau, (w + v * tau).norm()))
}

/// Whether the robots doing `a` and `b` come closer than `min_dist`.
pub fn collide(a: &Action, b: &Action, min_dist: f64) -> bool {
    closest_approach(a, b).is_some_and(|(_, d)| d < min_dist + CONFLICT_SLACK)
}

/// The whole steps at which the move `mine` may not start because it would collide with
/// `other`: from `mine.t0` up to the first safe start (exclusive), `None` for ever (the other
/// robot is parked in the way). Each start is tested exactly; the set ends once `other` is
/// over, so the scan is short.
pub fn unsafe_starts(mine: &Action, other: &Action, min_dist: f64) -> Option<u32> {
    let other_end = other.t1?;
    let mut s = mine.t0;
    while s < other_end && collide(&mine.shifted_to(s), other, min_dist) {
        s += 1;
    }
    Some(s.max(mine.t0 + 1))
}

/// The open interval of time during which a robot standing on `p` would be closer than
/// `min_dist` to the robot doing `other` (closed form: a quadratic in time), or `None` if it
/// never is. The end is `None` when `other` parks there for ever.
pub fn unsafe_at_vertex(p: Point, other: &Action, min_dist: f64) -> Option<(f64, Option<f64>)> {
    let r = min_dist + CONFLICT_SLACK;
    let (t0, end) = (f64::from(other.t0), other.end());
    let w = other.from - p;
    let v = other.velocity();
    // |w + v τ|² < r²  ⇔  a τ² + 2 b τ + c < 0.
    let (a, b, c) = (v.dot(v), w.dot(v), w.dot(w) - r * r);
    let (lo, hi) = if a == 0.0 {
        if c >= 0.0 {
            return None;
        }
        (t0, end)
    } else {
        let disc = b * b - a * c;
        if disc <= 0.0 {
            return None;
        }
        let root = disc.sqrt();
        (
            (t0 + (-b - root) / a).max(t0),
            (t0 + (-b + root) / a).min(end),
        )
    };
    if lo >= hi {
        return None;
    }
    Some((lo, hi.is_finite().then_some(hi)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mv(u: u32, v: u32, from: (f64, f64), to: (f64, f64), t0: u32, t1: Option<u32>) -> Action {
        Action {
            u,
            v,
            from: Point::new(from.0, from.1),
            to: Point::new(to.0, to.1),
            t0,
            t1,
        }
    }

    /// Distance sampled finely over the overlap: an independent check of the closed form.
    fn sampled_min(a: &Action, b: &Action) -> f64 {
        let start = f64::from(a.t0.max(b.t0));
        let end = a.end().min(b.end()).min(start + 50.0);
        (0..=10_000)
            .map(|i| start + (end - start) * f64::from(i) / 10_000.0)
            .map(|t| a.position(t).dist(b.position(t)))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn closest_approach_matches_sampling() {
        let cases = [
            (
                mv(0, 1, (0., 0.), (2., 0.), 0, Some(4)),
                mv(2, 3, (2., 0.), (0., 0.), 1, Some(3)),
            ),
            (
                mv(0, 1, (0., 0.), (1., 1.), 2, Some(5)),
                mv(2, 2, (0.5, 0.9), (0.5, 0.9), 0, None),
            ),
            (
                mv(0, 1, (0., 0.), (0., 3.), 0, Some(6)),
                mv(2, 3, (-1., 1.), (1., 1.), 1, Some(3)),
            ),
        ];
        for (a, b) in cases {
            let (_, d) = closest_approach(&a, &b).unwrap();
            assert!((d - sampled_min(&a, &b)).abs() < 1e-3, "{a:?} {b:?}: {d}");
        }
        // Spans that only touch do not overlap.
        let a = mv(0, 1, (0., 0.), (1., 0.), 0, Some(2));
        let b = mv(1, 1, (1., 0.), (1., 0.), 2, None);
        assert_eq!(closest_approach(&a, &b), None);
    }

    #[test]
    fn unsafe_starts_end_at_the_first_safe_start() {
        // b crosses a's edge at x = 1 during [2, 4]; a's move along y = 0 takes 2 steps.
        let a = mv(0, 1, (0., 0.), (2., 0.), 0, Some(2));
        let b = mv(2, 3, (1., -1.), (1., 1.), 2, Some(4));
        let hi = unsafe_starts(&a.shifted_to(2), &b, 0.4).unwrap();
        assert_eq!(hi, 3);
        for s in 2..hi {
            assert!(collide(&a.shifted_to(s), &b, 0.4), "start {s}");
        }
        assert!(!collide(&a.shifted_to(hi), &b, 0.4));
        let parked = mv(4, 4, (1., 0.1), (1., 0.1), 0, None);
        assert_eq!(unsafe_starts(&a, &parked, 0.4), None);
    }

    #[test]
    fn vertex_interval_is_where_the_distance_is_short() {
        let b = mv(0, 1, (0., 0.), (4., 0.), 0, Some(8));
        let p = Point::new(2.0, 0.3);
        let (lo, hi) = unsafe_at_vertex(p, &b, 0.4).unwrap();
        let hi = hi.unwrap();
        for i in 0..=800 {
            let t = f64::from(i) / 100.0;
            let close = b.position(t).dist(p) < 0.4;
            if close {
                assert!(t > lo - 1e-9 && t < hi + 1e-9, "t = {t} in ({lo}, {hi})");
            } else {
                assert!(
                    t <= lo + 1e-3 || t >= hi - 1e-3,
                    "t = {t} outside ({lo}, {hi})"
                );
            }
        }
        assert_eq!(unsafe_at_vertex(Point::new(2.0, 1.0), &b, 0.4), None);
        let parked = mv(1, 1, (2., 0.), (2., 0.), 3, None);
        assert_eq!(unsafe_at_vertex(p, &parked, 0.4), Some((3.0, None)));
    }
}
