//! Timed motion: a path turned into one position per time step, and the exact closest
//! approach of two such motions. Between consecutive time steps a robot moves in a straight
//! line at constant speed, so these positions, interpolated linearly, are the motion itself.

use super::geometry::Point;

/// Positions at t = 0, 1, 2, … along `path` at no more than `speed` per step. Every vertex
/// of the path is reached at a whole time step (a segment of length L takes ⌈L / speed⌉
/// steps), so interpolating the result never cuts a corner the planner did not check.
pub fn timed_positions(path: &[Point], speed: f64) -> Vec<Point> {
    let mut out: Vec<Point> = path.first().copied().into_iter().collect();
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = a.dist(b);
        if len == 0.0 {
            continue;
        }
        push_segment(&mut out, a, b, steps_for(len, speed));
    }
    out
}

/// Whole time steps a segment of length `len` takes at no more than `speed` per step.
pub fn steps_for(len: f64, speed: f64) -> usize {
    // The small allowance keeps 1.0 / 0.5 from becoming 3 steps through rounding.
    ((len / speed) - 1e-9).ceil().max(1.0) as usize
}

/// Appends the positions after each of `steps` equal steps from `a` to `b` (ending on `b`).
pub fn push_segment(out: &mut Vec<Point>, a: Point, b: Point, steps: usize) {
    for i in 1..steps {
        out.push(a.lerp(b, i as f64 / steps as f64));
    }
    out.push(b);
}

/// The position at time `t` of a motion that stays at its last position once finished.
pub fn position_at(motion: &[Point], t: usize) -> Point {
    motion[t.min(motion.len() - 1)]
}

/// Smallest distance between two robots moving linearly from a0 to a1 and from b0 to b1 over
/// the same time interval, computed exactly (a quadratic in time).
pub fn closest_approach(a0: Point, a1: Point, b0: Point, b1: Point) -> f64 {
    let d0 = b0 - a0;
    let dv = (b1 - a1) - d0;
    let vv = dv.dot(dv);
    let s = if vv == 0.0 {
        0.0
    } else {
        (-d0.dot(dv) / vv).clamp(0.0, 1.0)
    };
    (d0 + dv * s).norm()
}

/// The first time interval [t, t + 1] in which two motions come closer than `min_dist`, with
/// the closest distance in it.
pub fn first_close_approach(a: &[Point], b: &[Point], min_dist: f64) -> Option<(usize, f64)> {
    let end = a.len().max(b.len());
    // Also the interval after both have finished, in case both are already parked too close.
    (0..end).find_map(|t| {
        let d = closest_approach(
            position_at(a, t),
            position_at(a, t + 1),
            position_at(b, t),
            position_at(b, t + 1),
        );
        (d < min_dist).then_some((t, d))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertices_fall_on_whole_time_steps() {
        let p = |x, y| Point::new(x, y);
        let m = timed_positions(&[p(0., 0.), p(1., 0.), p(1., 0.7)], 0.5);
        assert_eq!(m.len(), 5);
        assert_eq!(m[2], p(1., 0.));
        assert_eq!(m[4], p(1., 0.7));
        assert!((m[3].y - 0.35).abs() < 1e-12);
    }

    #[test]
    fn closest_approach_of_crossing_robots() {
        let p = |x, y| Point::new(x, y);
        // Head-on swap along a line meets in the middle.
        assert!(closest_approach(p(0., 0.), p(1., 0.), p(1., 0.), p(0., 0.)) < 1e-12);
        // Parallel motion keeps its distance.
        let d = closest_approach(p(0., 0.), p(1., 0.), p(0., 0.5), p(1., 0.5));
        assert!((d - 0.5).abs() < 1e-12);
        let a = [p(0., 0.), p(1., 0.)];
        let b = [p(3., 0.), p(2., 0.), p(1.2, 0.)];
        assert_eq!(first_close_approach(&a, &b, 0.4).map(|x| x.0), Some(1));
    }
}
