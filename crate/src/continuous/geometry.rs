//! Plane geometry for the continuous planners: points, and the exact distances between
//! points, segments and axis-aligned boxes that every collision test is built on.

use serde::{Deserialize, Serialize};
use std::ops::{Add, Mul, Sub};

/// A point or vector in the plane, in grid units (cell centres at whole numbers).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// The coordinate to the right.
    pub x: f64,
    /// The coordinate upwards.
    pub y: f64,
}

impl Point {
    /// The point (`x`, `y`).
    pub const fn new(x: f64, y: f64) -> Self {
        Point { x, y }
    }

    /// The dot product with `o`.
    pub fn dot(self, o: Point) -> f64 {
        self.x * o.x + self.y * o.y
    }

    /// z-component of the 3-D cross product: > 0 when `o` is counter-clockwise of `self`.
    pub fn cross(self, o: Point) -> f64 {
        self.x * o.y - self.y * o.x
    }

    /// The length of the vector.
    pub fn norm(self) -> f64 {
        // Not `hypot`: it is several times slower, and coordinates here are small.
        self.dot(self).sqrt()
    }

    /// The distance to `o`.
    pub fn dist(self, o: Point) -> f64 {
        (self - o).norm()
    }

    /// The squared distance to `o` (no square root, for comparisons).
    pub fn dist2(self, o: Point) -> f64 {
        let d = self - o;
        d.dot(d)
    }

    /// The vector turned a quarter turn counter-clockwise.
    pub fn perp(self) -> Point {
        Point::new(-self.y, self.x)
    }

    /// The point a fraction `s` of the way from `self` to `o`.
    pub fn lerp(self, o: Point, s: f64) -> Point {
        self + (o - self) * s
    }
}

impl Add for Point {
    type Output = Point;
    fn add(self, o: Point) -> Point {
        Point::new(self.x + o.x, self.y + o.y)
    }
}

impl Sub for Point {
    type Output = Point;
    fn sub(self, o: Point) -> Point {
        Point::new(self.x - o.x, self.y - o.y)
    }
}

impl Mul<f64> for Point {
    type Output = Point;
    fn mul(self, s: f64) -> Point {
        Point::new(self.x * s, self.y * s)
    }
}

/// A closed axis-aligned box `[min.x, max.x] × [min.y, max.y]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The corner with the smallest x and y.
    pub min: Point,
    /// The corner with the largest x and y.
    pub max: Point,
}

impl Aabb {
    /// The distance from `p` to the box (0 inside it).
    pub fn distance_to_point(&self, p: Point) -> f64 {
        let dx = (self.min.x - p.x).max(0.0).max(p.x - self.max.x);
        let dy = (self.min.y - p.y).max(0.0).max(p.y - self.max.y);
        (dx * dx + dy * dy).sqrt()
    }

    /// The four corners, anticlockwise from `min`.
    pub fn corners(&self) -> [Point; 4] {
        [
            self.min,
            Point::new(self.max.x, self.min.y),
            self.max,
            Point::new(self.min.x, self.max.y),
        ]
    }

    /// Whether the segment `a`–`b` meets the box (Liang–Barsky clipping).
    pub fn intersects_segment(&self, a: Point, b: Point) -> bool {
        let d = b - a;
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-d.x, a.x - self.min.x),
            (d.x, self.max.x - a.x),
            (-d.y, a.y - self.min.y),
            (d.y, self.max.y - a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }

    /// Exact distance between the segment `a`–`b` and the box. Two disjoint convex sets in
    /// the plane are closest at a vertex of one of them, so it is enough to try the
    /// segment's ends against the box and the box's corners against the segment.
    pub fn distance_to_segment(&self, a: Point, b: Point) -> f64 {
        if self.intersects_segment(a, b) {
            return 0.0;
        }
        let ends = self.distance_to_point(a).min(self.distance_to_point(b));
        self.corners()
            .iter()
            .map(|&c| point_segment_distance(c, a, b))
            .fold(ends, f64::min)
    }
}

/// Distance from `p` to the closest point of the segment `a`–`b`.
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let d = b - a;
    let len2 = d.dot(d);
    if len2 == 0.0 {
        return p.dist(a);
    }
    let s = ((p - a).dot(d) / len2).clamp(0.0, 1.0);
    p.dist(a + d * s)
}

/// Length of a polyline.
pub fn polyline_length(points: &[Point]) -> f64 {
    points.windows(2).map(|w| w[0].dist(w[1])).sum()
}

/// Total turning angle of a polyline in radians: the sum of the absolute changes of heading
/// at its vertices, skipping zero-length pieces (waits).
pub fn total_turning(points: &[Point]) -> f64 {
    let headings: Vec<Point> = points
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| d.norm() > 1e-12)
        .collect();
    headings
        .windows(2)
        .map(|h| h[0].cross(h[1]).atan2(h[0].dot(h[1])).abs())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Aabb {
        Aabb {
            min: Point::new(0.0, 0.0),
            max: Point::new(1.0, 1.0),
        }
    }

    #[test]
    fn segment_box_distance_cases() {
        let b = unit_box();
        // Crossing the box.
        assert_eq!(
            b.distance_to_segment(Point::new(-1.0, 0.5), Point::new(2.0, 0.5)),
            0.0
        );
        // Parallel above it.
        let d = b.distance_to_segment(Point::new(-1.0, 1.3), Point::new(2.0, 1.3));
        assert!((d - 0.3).abs() < 1e-12);
        // Passing a corner diagonally: closest at the corner (1, 1).
        let d = b.distance_to_segment(Point::new(2.0, 1.0), Point::new(1.0, 2.0));
        assert!((d - 0.5f64.sqrt()).abs() < 1e-12);
        // Ending short of it.
        let d = b.distance_to_segment(Point::new(3.0, 0.5), Point::new(1.5, 0.5));
        assert!((d - 0.5).abs() < 1e-12);
    }

    #[test]
    fn turning_ignores_waits_and_counts_both_directions() {
        let p = |x, y| Point::new(x, y);
        let path = [p(0., 0.), p(1., 0.), p(1., 0.), p(1., 1.), p(2., 1.)];
        let t = total_turning(&path);
        assert!((t - std::f64::consts::PI).abs() < 1e-12);
        assert!((polyline_length(&path) - 3.0).abs() < 1e-12);
    }
}
