//! Helpers shared by the continuous planners' tests: the lab map, and geometric predicates
//! written independently of the planners' own (no shared code with `workspace.rs`).

use super::geometry::Point;
use crate::grid::{Cell, Grid};

/// The student's final-challenge map (env_2.yaml): obstacles read straight from the file.
pub fn lab_grid() -> Grid {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/lab/student/turtlebot_simulation_pybullet/final_challenge/env_2.yaml"
    );
    let text = std::fs::read_to_string(path).expect("the lab fixture is there");
    let doc: serde_yaml::Value = serde_yaml::from_str(&text).expect("the fixture is YAML");
    let untag = |v: &serde_yaml::Value| match v {
        serde_yaml::Value::Tagged(t) => t.value.clone(),
        other => other.clone(),
    };
    let pair = |v: &serde_yaml::Value| -> (i64, i64) {
        let v = untag(v);
        let s = v.as_sequence().expect("a pair");
        (s[0].as_i64().unwrap(), s[1].as_i64().unwrap())
    };
    let map = &doc["map"];
    let (w, h) = pair(&map["dimensions"]);
    let mut g = Grid::new(w as u64, h as u64).unwrap();
    for o in map["obstacles"].as_sequence().unwrap() {
        let (x, y) = pair(o);
        g.set_blocked(Cell::new(x as i32, y as i32), true);
    }
    g
}

fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

fn on_segment(p: Point, a: Point, b: Point) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

fn segments_cross(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on_segment(c, a, b))
        || (o2 == 0.0 && on_segment(d, a, b))
        || (o3 == 0.0 && on_segment(a, c, d))
        || (o4 == 0.0 && on_segment(b, c, d))
}

fn point_to_segment(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let l2 = dx * dx + dy * dy;
    let s = if l2 == 0.0 {
        0.0
    } else {
        (((p.x - a.x) * dx + (p.y - a.y) * dy) / l2).clamp(0.0, 1.0)
    };
    ((a.x + s * dx - p.x).powi(2) + (a.y + s * dy - p.y).powi(2)).sqrt()
}

fn segment_to_segment(a: Point, b: Point, c: Point, d: Point) -> f64 {
    if segments_cross(a, b, c, d) {
        return 0.0;
    }
    point_to_segment(a, c, d)
        .min(point_to_segment(b, c, d))
        .min(point_to_segment(c, a, b))
        .min(point_to_segment(d, a, b))
}

/// Distance from segment a–b to the unit square of cell `c`, by brute force over the
/// square's four sides (zero when an end lies inside).
pub fn segment_to_cell(a: Point, b: Point, c: Cell) -> f64 {
    let (x0, x1, y0, y1) = (
        c.x as f64 - 0.5,
        c.x as f64 + 0.5,
        c.y as f64 - 0.5,
        c.y as f64 + 0.5,
    );
    let inside = |p: Point| p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1;
    if inside(a) || inside(b) {
        return 0.0;
    }
    let corners = [
        Point::new(x0, y0),
        Point::new(x1, y0),
        Point::new(x1, y1),
        Point::new(x0, y1),
    ];
    (0..4)
        .map(|i| segment_to_segment(a, b, corners[i], corners[(i + 1) % 4]))
        .fold(f64::INFINITY, f64::min)
}

/// Whether a robot of radius `r` swept along a–b keeps clear of every blocked cell and of
/// the arena border, checked against every obstacle.
pub fn brute_segment_clear(grid: &Grid, r: f64, a: Point, b: Point) -> bool {
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    let in_arena =
        |p: Point| p.x - r > -0.5 && p.x + r < w - 0.5 && p.y - r > -0.5 && p.y + r < h - 0.5;
    in_arena(a) && in_arena(b) && grid.obstacles().all(|c| segment_to_cell(a, b, c) > r)
}

/// Smallest distance over continuous time between any two robots whose positions are given
/// per time step and interpolated linearly, sampled finely and also at the exact minimum of
/// each step (brute force: 64 sub-steps per step).
pub fn min_separation(motions: &[Vec<Point>]) -> f64 {
    let at = |m: &Vec<Point>, t: usize| m[t.min(m.len() - 1)];
    let end = motions.iter().map(|m| m.len()).max().unwrap_or(0);
    let mut best = f64::INFINITY;
    for i in 0..motions.len() {
        for j in i + 1..motions.len() {
            for t in 0..end {
                for k in 0..=64 {
                    let s = k as f64 / 64.0;
                    let p = at(&motions[i], t).lerp(at(&motions[i], t + 1), s);
                    let q = at(&motions[j], t).lerp(at(&motions[j], t + 1), s);
                    best = best.min(p.dist(q));
                }
            }
        }
    }
    best
}
