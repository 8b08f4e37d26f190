//! The exact shortest collision-free path for a disk robot, for judging how close RRT* gets.
//!
//! Inflating each blocked square by the robot radius rounds its corners into quarter circles.
//! A shortest path among such obstacles is made of straight pieces tangent to those circles
//! and arcs along them, wrapping only convex corners (corners with exactly one blocked cell
//! around them; the arena's outside counts as blocked). So the graph is: start and goal,
//! points where a tangent touches a corner circle (kept only on the corner's outer quarter,
//! the part of the circle that is really boundary), straight edges that keep clear of every
//! wall, and arcs between tangent points on the same circle in one turning direction.
//! Dijkstra on it gives the exact length (up to floating point).

use super::geometry::Point;
use super::workspace::Workspace;
use crate::grid::Cell;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::FRAC_PI_2;

/// How far a tangent segment may graze the inflated walls (they touch them exactly).
const GRAZE: f64 = 1e-7;

/// A convex corner: a circle of the robot's radius around it is part of the free space's
/// boundary on one quarter, the one facing away from its blocked cell.
#[derive(Clone, Copy, Debug)]
struct Corner {
    centre: Point,
    /// Direction from the corner towards its blocked cell's centre (±½, ±½).
    towards_cell: Point,
}

#[derive(Clone, Copy, Debug)]
struct VNode {
    point: Point,
    /// The corner circle this point is on, and whether the path goes round it
    /// counter-clockwise; `None` for the start and goal.
    on: Option<(usize, bool)>,
}

/// The shortest path's length and its turning points (start, tangent points, goal; the arcs
/// between tangent points on one circle are shorter than the robot radius and drawn
/// straight). `None` when the goal cannot be reached.
pub fn shortest_path(ws: &Workspace, from: Point, to: Point) -> Option<(f64, Vec<Point>)> {
    let corners = convex_corners(ws);
    let r = ws.radius();
    let mut nodes = vec![
        VNode {
            point: from,
            on: None,
        },
        VNode {
            point: to,
            on: None,
        },
    ];
    let mut edges: Vec<Vec<(usize, f64)>> = vec![Vec::new(), Vec::new()];
    let add_node = |nodes: &mut Vec<VNode>, edges: &mut Vec<Vec<(usize, f64)>>, n| {
        nodes.push(n);
        edges.push(Vec::new());
        nodes.len() - 1
    };
    let clear = |a: Point, b: Point| ws.segment_clearance_ok(a, b, GRAZE);
    if clear(from, to) {
        edges[0].push((1, from.dist(to)));
    }
    let on_boundary = |c: &Corner, t: Point| {
        let v = t - c.centre;
        v.x * c.towards_cell.x <= 1e-12 && v.y * c.towards_cell.y <= 1e-12
    };
    // Turning direction at a tangent point t on circle c when moving along d.
    let ccw = |c: &Corner, t: Point, d: Point| (t - c.centre).cross(d) > 0.0;

    // Start and goal to each circle.
    for (ci, c) in corners.iter().enumerate() {
        for (end, leaving) in [(0usize, true), (1usize, false)] {
            let p = nodes[end].point;
            for t in point_tangents(p, c.centre, r) {
                if !on_boundary(c, t) || !clear(p, t) {
                    continue;
                }
                let d = if leaving { t - p } else { p - t };
                let id = add_node(
                    &mut nodes,
                    &mut edges,
                    VNode {
                        point: t,
                        on: Some((ci, ccw(c, t, d))),
                    },
                );
                if leaving {
                    edges[0].push((id, p.dist(t)));
                } else {
                    edges[id].push((1, p.dist(t)));
                }
            }
        }
    }
    // Circle to circle, both ways.
    for i in 0..corners.len() {
        for j in i + 1..corners.len() {
            let (ci, cj) = (&corners[i], &corners[j]);
            for (ti, tj) in bitangents(ci.centre, cj.centre, r) {
                if !on_boundary(ci, ti) || !on_boundary(cj, tj) || !clear(ti, tj) {
                    continue;
                }
                let len = ti.dist(tj);
                for (a, ta, b, tb) in [(i, ti, j, tj), (j, tj, i, ti)] {
                    let d = tb - ta;
                    let (ca, cb) = (&corners[a], &corners[b]);
                    let na = add_node(
                        &mut nodes,
                        &mut edges,
                        VNode {
                            point: ta,
                            on: Some((a, ccw(ca, ta, d))),
                        },
                    );
                    let nb = add_node(
                        &mut nodes,
                        &mut edges,
                        VNode {
                            point: tb,
                            on: Some((b, ccw(cb, tb, d))),
                        },
                    );
                    edges[na].push((nb, len));
                }
            }
        }
    }
    // Arcs: on each circle and direction, chain the tangent points in turning order.
    let mut by_circle: Vec<[Vec<(f64, usize)>; 2]> = vec![[Vec::new(), Vec::new()]; corners.len()];
    for (id, n) in nodes.iter().enumerate() {
        if let Some((ci, turn_ccw)) = n.on {
            let v = n.point - corners[ci].centre;
            by_circle[ci][usize::from(turn_ccw)].push((v.y.atan2(v.x), id));
        }
    }
    for (ci, dirs) in by_circle.iter_mut().enumerate() {
        // Angles relative to the start of the corner's outer quarter, so that no quarter
        // straddles the ±π cut.
        let c = &corners[ci];
        let q = c.centre - c.towards_cell - c.centre;
        // A little below the quarter's start, since tangent points may fall a rounding
        // error outside it.
        let base = q.y.atan2(q.x) - FRAC_PI_2 / 2.0 - 1e-6;
        for (k, list) in dirs.iter_mut().enumerate() {
            for a in list.iter_mut() {
                a.0 = (a.0 - base).rem_euclid(std::f64::consts::TAU);
            }
            list.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for w in list.windows(2) {
                let ((a0, n0), (a1, n1)) = (w[0], w[1]);
                let arc = r * (a1 - a0);
                // Counter-clockwise goes up in angle, clockwise down.
                if k == 1 {
                    edges[n0].push((n1, arc));
                } else {
                    edges[n1].push((n0, arc));
                }
            }
        }
    }
    dijkstra(&edges, 0, 1).map(|(len, ids)| (len, ids.iter().map(|&i| nodes[i].point).collect()))
}

/// Corners with exactly one blocked cell among the four around them, outside counting as
/// blocked.
fn convex_corners(ws: &Workspace) -> Vec<Corner> {
    let g = ws.grid();
    let solid = |x: i32, y: i32| !g.in_bounds(Cell::new(x, y)) || g.is_blocked(Cell::new(x, y));
    let mut out = Vec::new();
    // Corner (i − ½, j − ½) touches cells (i−1, j−1), (i, j−1), (i−1, j), (i, j).
    for j in 0..=g.height() as i32 {
        for i in 0..=g.width() as i32 {
            let around = [(i - 1, j - 1), (i, j - 1), (i - 1, j), (i, j)];
            let blocked: Vec<(i32, i32)> =
                around.into_iter().filter(|&(x, y)| solid(x, y)).collect();
            if let [(x, y)] = blocked[..] {
                if g.in_bounds(Cell::new(x, y)) {
                    let centre = Point::new(i as f64 - 0.5, j as f64 - 0.5);
                    out.push(Corner {
                        centre,
                        towards_cell: Point::new(x as f64, y as f64) - centre,
                    });
                }
            }
        }
    }
    out
}

/// The two points where lines from `p` touch the circle (centre `c`, radius `r`).
fn point_tangents(p: Point, c: Point, r: f64) -> Vec<Point> {
    let v = p - c;
    let d = v.norm();
    if d <= r {
        return Vec::new();
    }
    let a = (r / d).acos();
    let u = v * (1.0 / d);
    [a, -a]
        .iter()
        .map(|&t| c + Point::new(u.x * t.cos() - u.y * t.sin(), u.x * t.sin() + u.y * t.cos()) * r)
        .collect()
}

/// The common tangents of two circles of radius `r`, as pairs of touching points.
fn bitangents(c1: Point, c2: Point, r: f64) -> Vec<(Point, Point)> {
    let v = c2 - c1;
    let d = v.norm();
    if d == 0.0 {
        return Vec::new();
    }
    let u = v * (1.0 / d);
    let n = u.perp();
    let mut out = vec![(c1 + n * r, c2 + n * r), (c1 - n * r, c2 - n * r)];
    if d > 2.0 * r {
        // Inner tangents cross at the midpoint; the touching point is at angle θ from u with
        // cos θ = r / (d / 2).
        let cos = 2.0 * r / d;
        let sin = (1.0 - cos * cos).sqrt();
        for s in [sin, -sin] {
            let w = u * cos + n * s;
            out.push((c1 + w * r, c2 - w * r));
        }
    }
    out
}

#[derive(PartialEq)]
struct Entry(f64, usize);
impl Eq for Entry {}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

fn dijkstra(edges: &[Vec<(usize, f64)>], from: usize, to: usize) -> Option<(f64, Vec<usize>)> {
    let mut dist = vec![f64::INFINITY; edges.len()];
    let mut prev = vec![usize::MAX; edges.len()];
    let mut heap = BinaryHeap::new();
    dist[from] = 0.0;
    heap.push(Entry(0.0, from));
    while let Some(Entry(d, u)) = heap.pop() {
        if d > dist[u] {
            continue;
        }
        if u == to {
            let mut path = vec![to];
            while let Some(&p) = path.last().map(|&n| &prev[n]).filter(|&&p| p != usize::MAX) {
                path.push(p);
            }
            path.reverse();
            return Some((d, path));
        }
        for &(v, w) in &edges[u] {
            if d + w < dist[v] {
                dist[v] = d + w;
                prev[v] = u;
                heap.push(Entry(d + w, v));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;

    #[test]
    fn straight_when_nothing_is_in_the_way() {
        let ws = Workspace::new(&Grid::new(5, 5).unwrap(), 0.2);
        let (len, path) = shortest_path(&ws, Point::new(0.0, 0.0), Point::new(4.0, 3.0)).unwrap();
        assert!((len - 5.0).abs() < 1e-12);
        assert_eq!(path.len(), 2);
    }

    #[test]
    fn around_one_block_matches_the_hand_computed_length() {
        let mut g = Grid::new(5, 5).unwrap();
        g.set_blocked(Cell::new(2, 2), true);
        let ws = Workspace::new(&g, 0.2);
        let (len, _) = shortest_path(&ws, Point::new(0.0, 2.0), Point::new(4.0, 2.0)).unwrap();
        // Tangent from (0, 2) to the circle at (1.5, 2.5), the block's top side, and back down
        // symmetrically; each arc turns by the tangent's slope angle.
        let d2: f64 = 1.5 * 1.5 + 0.5 * 0.5;
        let tangent = (d2 - 0.04).sqrt();
        let turn = (0.5f64).atan2(1.5) + (0.2 / d2.sqrt()).asin();
        let expected = 2.0 * tangent + 2.0 * 0.2 * turn + 1.0;
        assert!((len - expected).abs() < 1e-9, "{len} vs {expected}");
    }

    #[test]
    fn walled_in_goal_has_no_path() {
        let mut g = Grid::new(5, 5).unwrap();
        for x in 0..5 {
            g.set_blocked(Cell::new(x, 2), true);
        }
        let ws = Workspace::new(&g, 0.2);
        assert!(shortest_path(&ws, Point::new(0.0, 0.0), Point::new(0.0, 4.0)).is_none());
    }
}
