//! The continuous-time check of a plan, for robots that are disks of radius `r` moving in a
//! straight line at constant speed between consecutive waypoints (linear in `t`) and staying
//! at their last waypoint afterwards. Written apart from the planners, with its own geometry.
//!
//! Blocked cell (x, y) is the square [x−½, x+½] × [y−½, y+½]; the arena is
//! [−½, W−½] × [−½, H−½]. A robot touches a wall when its centre comes closer than `r` to a
//! blocked square or to the border; two robots collide when their centres come closer than
//! 2r. Distances are computed exactly per segment (no sampling along the motion).

use super::Violation;
use crate::grid::Cell;
use crate::plan::{Plan, Waypoint};
use crate::scenario::Scenario;

/// Slack for floating-point round-off: a plan that keeps exactly `r` from a wall passes.
const EPS: f64 = 1e-9;

/// Every violation of a plan driven by disks of radius `radius`.
pub fn check_continuous_plan(scenario: &Scenario, plan: &Plan, radius: f64) -> Vec<Violation> {
    let mut violations = Vec::new();
    if !(0.0..0.5).contains(&radius) {
        violations.push(Violation::new(
            "",
            format!("robot radius {radius} must be at least 0 and below half a cell"),
        ));
        return violations;
    }
    let mut paths = Vec::new();
    for agent in &scenario.agents {
        let who = format!("robot {}", agent.name);
        let Some(path) = plan.agent(&agent.name) else {
            violations.push(Violation::new(who, "has no path in the plan"));
            continue;
        };
        let w = &path.waypoints;
        if check_timing(&who, w, &mut violations) {
            check_stops(&who, agent.stops().collect(), w, &mut violations);
            check_walls(scenario, &who, w, radius, &mut violations);
            paths.push((agent.name.to_string(), w.as_slice()));
        }
    }
    for a in &plan.agents {
        if scenario.agent_index(&a.name).is_none() {
            violations.push(Violation::new(
                format!("robot {}", a.name),
                "is in the plan but not in the scenario",
            ));
        }
    }
    for i in 0..paths.len() {
        for j in i + 1..paths.len() {
            check_separation(&paths[i], &paths[j], 2.0 * radius, &mut violations);
        }
    }
    violations
}

/// Waypoints must start at t = 0 and go strictly forward in time with finite coordinates.
fn check_timing(who: &str, w: &[Waypoint], violations: &mut Vec<Violation>) -> bool {
    let Some(first) = w.first() else {
        violations.push(Violation::new(who, "has an empty path"));
        return false;
    };
    let before = violations.len();
    if first.t != 0 {
        violations.push(Violation::new(
            who,
            format!("starts at t = {}, not 0", first.t),
        ));
    }
    for (k, p) in w.iter().enumerate() {
        if !(p.x.is_finite() && p.y.is_finite()) {
            violations.push(Violation::new(
                format!("{who}, waypoint {k}"),
                "has a coordinate that is not a number",
            ));
        }
        if k > 0 && p.t <= w[k - 1].t {
            violations.push(Violation::new(
                format!("{who}, waypoint {k}"),
                format!(
                    "has t = {} after t = {}; time must increase",
                    p.t,
                    w[k - 1].t
                ),
            ));
        }
    }
    violations.len() == before
}

/// The path starts on the start's centre, passes each fetch point's centre in order and
/// ends on the goal's centre.
fn check_stops(who: &str, stops: Vec<Cell>, w: &[Waypoint], violations: &mut Vec<Violation>) {
    let at = |p: &Waypoint, c: Cell| (p.x - c.x as f64).hypot(p.y - c.y as f64) <= 1e-6;
    let (start, goal) = (stops[0], stops[stops.len() - 1]);
    if !at(&w[0], start) {
        violations.push(Violation::new(
            who,
            format!(
                "starts at ({}, {}), not at its start {start}",
                w[0].x, w[0].y
            ),
        ));
    }
    let mut from = 0;
    for (k, &f) in stops[1..stops.len() - 1].iter().enumerate() {
        match w[from..].iter().position(|p| at(p, f)) {
            Some(i) => from += i,
            None => {
                violations.push(Violation::new(
                    who,
                    format!("never reaches fetch point {} {f} (in order)", k + 1),
                ));
                return;
            }
        }
    }
    let last = w[w.len() - 1];
    if !at(&last, goal) {
        violations.push(Violation::new(
            who,
            format!("ends at ({}, {}), not at its goal {goal}", last.x, last.y),
        ));
    }
}

type Point = (f64, f64);

fn check_walls(
    scenario: &Scenario,
    who: &str,
    w: &[Waypoint],
    r: f64,
    violations: &mut Vec<Violation>,
) {
    let grid = &scenario.grid;
    let (lo_x, hi_x) = (-0.5 + r, grid.width() as f64 - 0.5 - r);
    let (lo_y, hi_y) = (-0.5 + r, grid.height() as f64 - 0.5 - r);
    // The arena is convex, so checking the waypoints checks every segment between them.
    for p in w {
        if p.x < lo_x - EPS || p.x > hi_x + EPS || p.y < lo_y - EPS || p.y > hi_y + EPS {
            violations.push(Violation::new(
                format!("{who}, t = {}", p.t),
                format!("at ({}, {}) it touches the arena's border", p.x, p.y),
            ));
        }
    }
    for seg in w.windows(2) {
        let (p, q) = ((seg[0].x, seg[0].y), (seg[1].x, seg[1].y));
        // Only squares whose centre lies within r + ½ of the segment's bounding box can be
        // touched.
        let reach = r + 0.5;
        let x0 = (p.0.min(q.0) - reach).floor().max(0.0) as i32;
        let x1 = (p.0.max(q.0) + reach).ceil().min(grid.width() as f64 - 1.0) as i32;
        let y0 = (p.1.min(q.1) - reach).floor().max(0.0) as i32;
        let y1 = (p.1.max(q.1) + reach)
            .ceil()
            .min(grid.height() as f64 - 1.0) as i32;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = Cell::new(x, y);
                if !grid.is_blocked(c) {
                    continue;
                }
                let d = segment_square_distance(p, q, (x as f64, y as f64));
                if d < r - EPS {
                    violations.push(Violation::new(
                        format!("{who}, t = {} → {}", seg[0].t, seg[1].t),
                        format!(
                            "moving ({}, {}) → ({}, {}) it comes {d:.3} from obstacle {c} \
                             (radius {r})",
                            p.0, p.1, q.0, q.1
                        ),
                    ));
                }
            }
        }
    }
}

/// Exact distance between segment pq and the unit square centred on `c`: zero if they
/// meet; otherwise the closest pair involves an endpoint of one and the other shape, since
/// both are convex.
fn segment_square_distance(p: Point, q: Point, c: Point) -> f64 {
    let (min, max) = ((c.0 - 0.5, c.1 - 0.5), (c.0 + 0.5, c.1 + 0.5));
    if segment_meets_box(p, q, min, max) {
        return 0.0;
    }
    let corners = [min, (max.0, min.1), max, (min.0, max.1)];
    corners
        .iter()
        .map(|&k| point_segment_distance(k, p, q))
        .chain([
            point_box_distance(p, min, max),
            point_box_distance(q, min, max),
        ])
        .fold(f64::INFINITY, f64::min)
}

/// Liang–Barsky clipping of the segment against the box.
fn segment_meets_box(p: Point, q: Point, min: Point, max: Point) -> bool {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (denominator, numerator) in [
        (-dx, p.0 - min.0),
        (dx, max.0 - p.0),
        (-dy, p.1 - min.1),
        (dy, max.1 - p.1),
    ] {
        if denominator == 0.0 {
            if numerator < 0.0 {
                return false;
            }
        } else {
            let t = numerator / denominator;
            if denominator < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

fn point_box_distance(p: Point, min: Point, max: Point) -> f64 {
    let dx = (min.0 - p.0).max(0.0).max(p.0 - max.0);
    let dy = (min.1 - p.1).max(0.0).max(p.1 - max.1);
    dx.hypot(dy)
}

fn point_segment_distance(k: Point, p: Point, q: Point) -> f64 {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let len2 = dx * dx + dy * dy;
    let s = if len2 == 0.0 {
        0.0
    } else {
        (((k.0 - p.0) * dx + (k.1 - p.1) * dy) / len2).clamp(0.0, 1.0)
    };
    (k.0 - p.0 - s * dx).hypot(k.1 - p.1 - s * dy)
}

/// Where a robot is at time `t` (linear between waypoints, parked after the last).
fn position(w: &[Waypoint], t: f64) -> Point {
    let last = w[w.len() - 1];
    if t >= last.t as f64 {
        return (last.x, last.y);
    }
    let k = w.partition_point(|p| (p.t as f64) <= t).max(1);
    let (a, b) = (w[k - 1], w[k]);
    let s = (t - a.t as f64) / (b.t - a.t) as f64;
    (a.x + s * (b.x - a.x), a.y + s * (b.y - a.y))
}

/// Reports each episode in which two robots come closer than `min_gap`: between any two
/// consecutive times at which either robot has a waypoint, both move linearly, so their
/// distance is minimised in closed form.
fn check_separation(
    (name_a, a): &(String, &[Waypoint]),
    (name_b, b): &(String, &[Waypoint]),
    min_gap: f64,
    violations: &mut Vec<Violation>,
) {
    let mut times: Vec<u32> = a.iter().chain(b.iter()).map(|p| p.t).collect();
    times.sort_unstable();
    times.dedup();
    let mut in_contact = false;
    // Closest approach of the current episode: (time, distance).
    let mut worst = (0.0, f64::INFINITY);
    let mut report = |worst: (f64, f64)| {
        violations.push(Violation::new(
            format!("t = {:.2}", worst.0),
            format!(
                "robots {name_a} and {name_b} are {:.3} apart, closer than {min_gap}",
                worst.1
            ),
        ));
    };
    let intervals = times.windows(2).map(|w| (w[0] as f64, w[1] as f64));
    // A single shared time (both robots never move) still needs one look.
    let intervals: Vec<(f64, f64)> = if times.len() == 1 {
        vec![(times[0] as f64, times[0] as f64)]
    } else {
        intervals.collect()
    };
    for (t0, t1) in intervals {
        let (pa0, pb0) = (position(a, t0), position(b, t0));
        let (pa1, pb1) = (position(a, t1), position(b, t1));
        let d0 = (pa0.0 - pb0.0, pa0.1 - pb0.1);
        let d1 = (pa1.0 - pb1.0, pa1.1 - pb1.1);
        let v = (d1.0 - d0.0, d1.1 - d0.1);
        let vv = v.0 * v.0 + v.1 * v.1;
        let s = if vv == 0.0 {
            0.0
        } else {
            (-(d0.0 * v.0 + d0.1 * v.1) / vv).clamp(0.0, 1.0)
        };
        let dist = (d0.0 + s * v.0).hypot(d0.1 + s * v.1);
        if dist < min_gap - EPS {
            in_contact = true;
            if dist < worst.1 {
                worst = (t0 + s * (t1 - t0), dist);
            }
        } else if in_contact {
            report(worst);
            in_contact = false;
            worst = (0.0, f64::INFINITY);
        }
    }
    if in_contact {
        report(worst);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::plan::{AgentPlan, Coords};
    use crate::scenario::{Agent, AgentName};

    fn wp(t: u32, x: f64, y: f64) -> Waypoint {
        Waypoint { t, x, y }
    }

    fn plan(paths: Vec<(i64, Vec<Waypoint>)>) -> Plan {
        Plan {
            coords: Coords::Continuous,
            agents: paths
                .into_iter()
                .map(|(n, waypoints)| AgentPlan {
                    name: AgentName::Int(n),
                    waypoints,
                })
                .collect(),
        }
    }

    /// A 5 × 3 grid with one obstacle in the middle, (2, 1).
    fn scenario(agents: Vec<Agent>) -> Scenario {
        let mut g = Grid::new(5, 3).unwrap();
        g.set_blocked(Cell::new(2, 1), true);
        Scenario::new(g, agents)
    }

    #[test]
    fn cutting_a_corner_of_an_obstacle_is_caught_without_sampling() {
        let s = scenario(vec![Agent::new(1, Cell::new(1, 0), Cell::new(3, 2))]);
        // The diagonal through the obstacle's corner region: no waypoint is near it.
        let p = plan(vec![(1, vec![wp(0, 1.0, 0.0), wp(4, 3.0, 2.0)])]);
        let v = check_continuous_plan(&s, &p, 0.2);
        assert_eq!(v.len(), 1, "{v:?}");
        assert!(v[0].message.contains("obstacle (2, 1)"), "{}", v[0]);
        // Going round below keeps 0.5 from the obstacle, enough for r = 0.2.
        let p = plan(vec![(
            1,
            vec![wp(0, 1.0, 0.0), wp(2, 3.0, 0.0), wp(4, 3.0, 2.0)],
        )]);
        assert_eq!(check_continuous_plan(&s, &p, 0.2), vec![]);
        // But not for r = 0.6 … which is refused as more than half a cell anyway.
        assert_eq!(check_continuous_plan(&s, &p, 0.6).len(), 1);
    }

    #[test]
    fn segment_square_distance_matches_hand_computed_values() {
        // Passing the corner (1.5, 1.5) of the square centred at (1, 1) diagonally.
        let d = segment_square_distance((1.5, 2.5), (2.5, 1.5), (1.0, 1.0));
        assert!((d - (0.5f64).hypot(0.5)).abs() < 1e-12, "{d}");
        assert_eq!(
            segment_square_distance((0.0, 1.0), (2.0, 1.0), (1.0, 1.0)),
            0.0
        );
        let d = segment_square_distance((0.0, 2.0), (2.0, 2.0), (1.0, 1.0));
        assert!((d - 0.5).abs() < 1e-12);
    }

    #[test]
    fn robots_crossing_between_waypoints_are_caught() {
        let s = scenario(vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(4, 0)),
            Agent::new(2, Cell::new(4, 0), Cell::new(0, 0)),
        ]);
        // Head-on along y = 0: they meet at x = 2 at t = 2, with no waypoint there.
        let p = plan(vec![
            (1, vec![wp(0, 0.0, 0.0), wp(4, 4.0, 0.0)]),
            (2, vec![wp(0, 4.0, 0.0), wp(4, 0.0, 0.0)]),
        ]);
        let v = check_continuous_plan(&s, &p, 0.2);
        assert_eq!(
            v.iter().map(|v| v.to_string()).collect::<Vec<_>>(),
            vec!["t = 2.00: robots 1 and 2 are 0.000 apart, closer than 0.4"]
        );
    }

    #[test]
    fn a_parked_robot_is_still_an_obstacle() {
        let s = scenario(vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(1, 0)),
            Agent::new(2, Cell::new(3, 0), Cell::new(0, 0)),
        ]);
        let p = plan(vec![
            (1, vec![wp(0, 0.0, 0.0), wp(1, 1.0, 0.0)]),
            (2, vec![wp(0, 3.0, 0.0), wp(6, 0.0, 0.0)]),
        ]);
        let v = check_continuous_plan(&s, &p, 0.2);
        assert_eq!(v.len(), 1, "{v:?}");
        assert!(v[0].to_string().contains("robots 1 and 2"));
    }

    #[test]
    fn stops_and_timing_are_checked() {
        let s = scenario(vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(4, 0)).with_fetch(vec![Cell::new(4, 2)])
        ]);
        let p = plan(vec![(1, vec![wp(1, 0.0, 0.0), wp(1, 4.0, 0.0)])]);
        let v: Vec<String> = check_continuous_plan(&s, &p, 0.2)
            .iter()
            .map(|v| v.to_string())
            .collect();
        assert_eq!(
            v,
            vec![
                "robot 1: starts at t = 1, not 0",
                "robot 1, waypoint 1: has t = 1 after t = 1; time must increase"
            ]
        );
        let p = plan(vec![(1, vec![wp(0, 0.0, 0.0), wp(4, 4.0, 0.0)])]);
        let v = check_continuous_plan(&s, &p, 0.2);
        assert_eq!(
            v[0].to_string(),
            "robot 1: never reaches fetch point 1 (4, 2) (in order)"
        );
    }
}
