//! The low level of CCBS: Safe Interval Path Planning (Phillips & Likhachev 2011) over one
//! robot's roadmap, through its stages in order, obeying CCBS constraints — as the reference
//! CCBS's `sipp.cpp` does, with whole time steps.
//!
//! A vertex constraint makes a vertex unsafe during an interval of time; what is left of the
//! time line at that vertex is its safe intervals. A move constraint forbids starting the
//! move u → v at the steps of an interval. A search state is (vertex, safe interval, stage)
//! with the earliest arrival time; from it the robot may wait at the vertex for any number
//! of steps inside the interval, then take an edge of its stage's block, departing at the
//! earliest step that no move constraint forbids and that lands inside a safe interval of
//! the next vertex. Arriving on the stage's goal (a fetch point) moves the robot on to the
//! next stage. The search ends on the task's goal in a safe interval that never ends, so
//! the robot may park there for ever. A* with the roadmap's exact per-stage distances as
//! heuristic returns the earliest possible arrival.
//!
//! A positive constraint (disjoint splitting, Andreychuk et al. 2021: the reference's
//! landmarks) says the robot *must* start the move u → v at some step of [lo, hi). The
//! robot's positive constraints are taken in time order as landmarks: a search state also
//! counts the landmarks done, the landmark's edge departed inside its window moves the count
//! on, and the goal counts only once every landmark is done.
//!
//! Among paths that arrive as early, it returns one with few collisions with the other
//! robots' current paths (a conflict-avoidance table, as CBS implementations commonly use
//! for tie-breaking): on a dense roadmap many paths cost the same, and picking one that
//! already misses the others saves the high level most of its splits.

use super::geometry::Point;
use super::roadmap::Roadmap;
use super::timed::{collide, unsafe_at_vertex, Action, CONFLICT_SLACK};
use crate::fast_hash::FastMap;
use serde::Serialize;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// One CCBS constraint on robot `agent`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Constraint {
    /// The constrained robot, as an index in the scenario's robot list (0-based).
    pub agent: usize,
    /// The move u → v it is about; u = v: being on vertex u.
    pub u: u32,
    /// The move's end vertex; equal to `u` for a vertex constraint.
    pub v: u32,
    /// Where u and v are, for the views.
    pub from: Point,
    /// Where v is, in grid units.
    pub to: Point,
    /// A move may not start at the whole steps in [lo, hi); a robot may not be on the vertex
    /// at any moment of the open interval (lo, hi). `hi = None`: for ever.
    pub lo: f64,
    /// The interval's end in time steps; `None`: it never ends.
    pub hi: Option<f64>,
    /// Turned round (moves only): the move *must* start at some whole step of [lo, hi).
    pub positive: bool,
    /// A keep-clear constraint: the robot must never come within 2r of another robot doing
    /// the move `from` → `to` from step `lo` to step `hi` (whole steps; `u`, `v` are that
    /// robot's vertices, not this one's). It rules out every action of the robot that would
    /// meet that move, waits and moves alike.
    pub keep_clear: bool,
}

impl Constraint {
    /// Whether the constraint is about being on a vertex rather than a move.
    pub fn is_vertex(&self) -> bool {
        !self.keep_clear && self.u == self.v
    }

    /// The other robot's move a keep-clear constraint keeps the robot clear of.
    fn kept_clear_of(&self) -> Action {
        Action {
            u: self.u,
            v: self.v,
            from: self.from,
            to: self.to,
            t0: self.lo as u32,
            t1: self.hi.map(|t| t as u32),
        }
    }

    /// The whole steps [lo, hi) a move constraint is about (`None`: no end).
    fn steps(&self) -> (u32, Option<u32>) {
        let to_step = |t: f64| t.max(0.0).ceil() as u32;
        (to_step(self.lo), self.hi.map(to_step))
    }
}

/// A positive constraint as the low level follows it: start u → v at a step of [lo, hi).
#[derive(Clone, Copy, Debug)]
struct Landmark {
    u: u32,
    v: u32,
    lo: u32,
    hi: Option<u32>,
}

/// A robot's timed path: its actions from t = 0 (moves and waits), ending with the park on
/// its goal; `cost` is the step it arrives there for good.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimedPath {
    /// The actions in order from t = 0, the last one the park on the goal.
    pub actions: Vec<Action>,
    /// The time step at which the robot arrives on its goal for good.
    pub cost: u32,
}

impl TimedPath {
    /// Positions at t = 0, 1, …, cost (linear in between, as the plan format means).
    pub fn positions(&self) -> Vec<Point> {
        let mut out = Vec::with_capacity(self.cost as usize + 1);
        for a in &self.actions {
            let Some(t1) = a.t1 else { break };
            if out.is_empty() {
                out.push(a.from);
            }
            for t in a.t0 + 1..=t1 {
                out.push(a.position(f64::from(t)));
            }
        }
        if out.is_empty() {
            out.extend(self.actions.first().map(|a| a.from));
        }
        out
    }
}

/// Safe whole-step intervals [start, end] of one vertex (`end = u32::MAX`: for ever).
fn safe_intervals(unsafe_spans: &mut [(f64, f64)]) -> Vec<(u32, u32)> {
    unsafe_spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::new();
    let mut free_from = 0.0f64;
    for &(lo, hi) in unsafe_spans.iter() {
        // A stay [arrive, leave] must not meet (lo, hi): leave ≤ lo, arrive ≥ hi.
        if lo.floor() >= free_from.ceil() && lo >= 0.0 {
            out.push((free_from.ceil() as u32, lo.floor() as u32));
        }
        free_from = free_from.max(hi);
    }
    if free_from.is_finite() {
        out.push((free_from.ceil() as u32, u32::MAX));
    }
    out
}

#[derive(Clone, Copy)]
struct State {
    v: u32,
    interval: u32,
    stage: u16,
    /// Landmarks done on the way here.
    done: u16,
    arrive: u32,
    /// Collisions with the other robots' paths on the way here.
    collisions: u32,
    parent: u32,
}

/// The other robots' current paths, to break ties towards paths that miss them.
#[derive(Clone, Copy, Debug)]
pub struct Avoid<'a> {
    /// The other robots' paths.
    pub paths: &'a [&'a TimedPath],
    /// Centres closer than this collide (2r).
    pub min_dist: f64,
}

impl Avoid<'_> {
    /// Nothing to avoid.
    pub const NONE: Avoid<'static> = Avoid {
        paths: &[],
        min_dist: 0.0,
    };

    /// How many of the other paths' actions `x` collides with.
    fn collisions(&self, x: &Action) -> u32 {
        let mut n = 0;
        for p in self.paths {
            // Actions are in time order: skip those over before x starts.
            let first = p
                .actions
                .partition_point(|a| a.t1.is_some_and(|t1| t1 <= x.t0));
            for a in &p.actions[first..] {
                if x.t1.is_some_and(|t1| a.t0 >= t1) {
                    break;
                }
                n += u32::from(collide(x, a, self.min_dist));
            }
        }
        n
    }
}

/// Other robots' moves the robot must keep clear of (keep-clear constraints), each with its
/// bounding box grown by the separation, to skip the moves that are far away.
struct KeepClear {
    moves: Vec<(Action, Point, Point)>,
    min_dist: f64,
}

impl KeepClear {
    fn new(constraints: &[Constraint], min_dist: f64) -> Self {
        let r = min_dist + 2.0 * CONFLICT_SLACK;
        let moves = constraints
            .iter()
            // Only moves are kept clear of: they end, so a departure past them is free.
            .filter(|c| c.keep_clear && c.hi.is_some())
            .map(|c| {
                let m = c.kept_clear_of();
                let lo = Point::new(m.from.x.min(m.to.x) - r, m.from.y.min(m.to.y) - r);
                let hi = Point::new(m.from.x.max(m.to.x) + r, m.from.y.max(m.to.y) + r);
                (m, lo, hi)
            })
            .collect();
        KeepClear { moves, min_dist }
    }

    /// The moves whose grown box meets the segment a–b's box.
    fn near(&self, a: Point, b: Point) -> impl Iterator<Item = &Action> + '_ {
        let (lo, hi) = (
            Point::new(a.x.min(b.x), a.y.min(b.y)),
            Point::new(a.x.max(b.x), a.y.max(b.y)),
        );
        self.moves
            .iter()
            .filter(move |(_, l, h)| l.x <= hi.x && h.x >= lo.x && l.y <= hi.y && h.y >= lo.y)
            .map(|(m, _, _)| m)
    }

    /// The unsafe spans they put on a robot standing on `p`.
    fn spans_at(&self, p: Point, out: &mut Vec<(f64, f64)>) {
        for m in self.near(p, p) {
            if let Some((lo, hi)) = unsafe_at_vertex(p, m, self.min_dist) {
                out.push((lo, hi.unwrap_or(f64::INFINITY)));
            }
        }
    }

    /// The first departure at or after `t` of the move `x` (started at `x.t0`) that no
    /// forbidden range covers and that meets none of the moves kept clear of.
    fn earliest_departure(
        &self,
        mut t: u32,
        x: &Action,
        forbidden: &[(u32, Option<u32>)],
    ) -> Option<u32> {
        let near: Vec<&Action> = self.near(x.from, x.to).collect();
        loop {
            t = earliest_departure(t, forbidden)?;
            let moved = x.shifted_to(t);
            if !near.iter().any(|m| collide(&moved, m, self.min_dist)) {
                return Some(t);
            }
            t += 1;
        }
    }
}

/// Whole steps a robot may not start each constrained move at, as [lo, hi) ranges.
type Forbidden = FastMap<(u32, u32), Vec<(u32, Option<u32>)>>;

/// The earliest-arriving path over `map` that obeys `constraints` (the robot's own), with
/// few collisions with `avoid` among those, or `None` if there is none within
/// `max_expansions` expanded states.
pub fn plan(
    map: &Roadmap,
    constraints: &[Constraint],
    avoid: Avoid,
    max_expansions: usize,
) -> Option<TimedPath> {
    let mut spans: FastMap<u32, Vec<(f64, f64)>> = FastMap::default();
    let mut forbidden: Forbidden = FastMap::default();
    let mut landmarks: Vec<Landmark> = Vec::new();
    let keep_clear = KeepClear::new(constraints, avoid.min_dist);
    if !keep_clear.moves.is_empty() {
        let mut out = Vec::new();
        for v in 0..map.len() as u32 {
            out.clear();
            keep_clear.spans_at(map.point(v), &mut out);
            if !out.is_empty() {
                spans.entry(v).or_default().extend_from_slice(&out);
            }
        }
    }
    for c in constraints {
        let hi = c.hi.unwrap_or(f64::INFINITY);
        if c.keep_clear {
            continue;
        } else if c.is_vertex() {
            spans.entry(c.u).or_default().push((c.lo, hi));
        } else if c.positive {
            let (lo, hi) = c.steps();
            landmarks.push(Landmark {
                u: c.u,
                v: c.v,
                lo,
                hi,
            });
        } else {
            forbidden.entry((c.u, c.v)).or_default().push(c.steps());
        }
    }
    landmarks.sort_by_key(|l| (l.lo, l.hi.unwrap_or(u32::MAX)));
    // A landmark whose window its own negative constraints cover cannot be met.
    let blocked = |l: &Landmark| {
        let moves = forbidden.get(&(l.u, l.v)).map_or(&[][..], |f| &f[..]);
        earliest_departure(l.lo, moves).is_none_or(|t| l.hi.is_some_and(|hi| t >= hi))
    };
    if landmarks.iter().any(blocked) {
        return None;
    }
    // Arriving anywhere at or after a landmark's window closes is too late for it.
    let missed = |done: u16, land: u32| {
        landmarks
            .get(done as usize)
            .is_some_and(|l| l.hi.is_some_and(|hi| land >= hi))
    };
    let intervals: FastMap<u32, Vec<(u32, u32)>> = spans
        .into_iter()
        .map(|(v, mut s)| (v, safe_intervals(&mut s)))
        .collect();
    let whole = [(0u32, u32::MAX)];
    let safe = |v: u32| intervals.get(&v).map_or(&whole[..], |s| &s[..]);

    let last = map.stages() - 1;
    let stops = map.stops();
    let advance = |mut stage: usize, v: u32| {
        while stage < last && v == stops[stage + 1] {
            stage += 1;
        }
        stage
    };
    let start = stops[0];
    // The robot is on its start at t = 0, so the start's first safe interval must hold it.
    safe(start).first().filter(|i| i.0 == 0)?;
    let stage0 = advance(0, start);
    let h = |stage: usize, v: u32| map.steps_to_finish(stage, v);
    if h(stage0, start) == u32::MAX {
        return None;
    }
    let mut states = vec![State {
        v: start,
        interval: 0,
        stage: stage0 as u16,
        done: 0,
        arrive: 0,
        collisions: 0,
        parent: u32::MAX,
    }];
    type Key = (u32, u32, u16, u16);
    let mut best: FastMap<Key, (u32, u32)> = FastMap::default();
    best.insert((start, 0, stage0 as u16, 0), (0, 0));
    // (f, fewer collisions, larger arrival first, index): deterministic order.
    let mut open = BinaryHeap::new();
    open.push(Reverse((h(stage0, start), 0u32, Reverse(0u32), 0u32)));
    let mut expansions = 0;
    while let Some(Reverse((_, _, Reverse(arrive), i))) = open.pop() {
        let s = states[i as usize];
        if best.get(&(s.v, s.interval, s.stage, s.done)) != Some(&(arrive, s.collisions)) {
            continue;
        }
        let (_, stay_until) = safe(s.v)[s.interval as usize];
        let next_landmark = landmarks.get(s.done as usize);
        if next_landmark.is_none()
            && s.stage as usize == last
            && s.v == stops[last + 1]
            && stay_until == u32::MAX
        {
            return Some(unwind(map, &states, i));
        }
        if expansions >= max_expansions {
            return None;
        }
        expansions += 1;
        for e in map.edges_from(s.v) {
            if e.stage != s.stage {
                continue;
            }
            let moves = forbidden.get(&(s.v, e.to)).map_or(&[][..], |f| &f[..]);
            let stage = advance(s.stage as usize, e.to);
            let hn = h(stage, e.to);
            if hn == u32::MAX {
                continue;
            }
            // The move as an ordinary one, and as the next landmark if it is that edge.
            let as_landmark = next_landmark
                .filter(|l| l.u == s.v && l.v == e.to)
                .map(|l| (l.lo, l.hi, s.done + 1));
            let ways = [Some((0, None, s.done)), as_landmark];
            let edge = Action {
                u: s.v,
                v: e.to,
                from: map.point(s.v),
                to: map.point(e.to),
                t0: 0,
                t1: Some(e.steps),
            };
            for (lo, hi, done) in ways.into_iter().flatten() {
                for (j, &(open_at, close_at)) in safe(e.to).iter().enumerate() {
                    let earliest = arrive.max(lo).max(open_at.saturating_sub(e.steps));
                    let depart = if keep_clear.moves.is_empty() {
                        earliest_departure(earliest, moves)
                    } else if earliest > stay_until {
                        None
                    } else {
                        keep_clear.earliest_departure(earliest, &edge, moves)
                    };
                    let Some(depart) = depart else {
                        continue;
                    };
                    let land = depart.saturating_add(e.steps);
                    if depart > stay_until
                        || land > close_at
                        || land < open_at
                        || hi.is_some_and(|hi| depart >= hi)
                        || missed(done, land)
                    {
                        continue;
                    }
                    let key = (e.to, j as u32, stage as u16, done);
                    if best.get(&key).is_some_and(|&(g, _)| g < land) {
                        continue;
                    }
                    let mut collisions = s.collisions;
                    if !avoid.paths.is_empty() {
                        let at = |t0, t1, to: u32| Action {
                            u: s.v,
                            v: to,
                            from: map.point(s.v),
                            to: map.point(to),
                            t0,
                            t1: Some(t1),
                        };
                        if depart > arrive {
                            collisions += avoid.collisions(&at(arrive, depart, s.v));
                        }
                        collisions += avoid.collisions(&at(depart, land, e.to));
                    }
                    if best.get(&key).is_some_and(|&b| b <= (land, collisions)) {
                        continue;
                    }
                    best.insert(key, (land, collisions));
                    states.push(State {
                        v: e.to,
                        interval: j as u32,
                        stage: stage as u16,
                        done,
                        arrive: land,
                        collisions,
                        parent: i,
                    });
                    let f = land.saturating_add(hn);
                    open.push(Reverse((
                        f,
                        collisions,
                        Reverse(land),
                        states.len() as u32 - 1,
                    )));
                }
            }
        }
    }
    None
}

/// The first step at or after `t` that no forbidden range covers.
fn earliest_departure(mut t: u32, forbidden: &[(u32, Option<u32>)]) -> Option<u32> {
    loop {
        let Some(&(_, hi)) = forbidden
            .iter()
            .find(|&&(lo, hi)| t >= lo && hi.is_none_or(|h| t < h))
        else {
            return Some(t);
        };
        t = hi?;
    }
}

/// The actions leading to state `end`: a wait wherever the robot departs later than it
/// arrived, then the move, and the park on the goal.
fn unwind(map: &Roadmap, states: &[State], end: u32) -> TimedPath {
    let mut chain = vec![end];
    while states[*chain.last().unwrap_or(&end) as usize].parent != u32::MAX {
        chain.push(states[*chain.last().unwrap_or(&end) as usize].parent);
    }
    chain.reverse();
    let mut actions = Vec::new();
    let wait = |v: u32, t0: u32, t1: Option<u32>| Action {
        u: v,
        v,
        from: map.point(v),
        to: map.point(v),
        t0,
        t1,
    };
    for w in chain.windows(2) {
        let (a, b) = (states[w[0] as usize], states[w[1] as usize]);
        let steps = map
            .edges_from(a.v)
            .iter()
            .filter(|e| e.to == b.v && e.stage == a.stage)
            .map(|e| e.steps)
            .next()
            .unwrap_or(1);
        let depart = b.arrive - steps;
        if depart > a.arrive {
            actions.push(wait(a.v, a.arrive, Some(depart)));
        }
        actions.push(Action {
            u: a.v,
            v: b.v,
            from: map.point(a.v),
            to: map.point(b.v),
            t0: depart,
            t1: Some(b.arrive),
        });
    }
    let goal = states[end as usize];
    actions.push(wait(goal.v, goal.arrive, None));
    TimedPath {
        actions,
        cost: goal.arrive,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuous::roadmap::{grid_block, GridMoves};
    use crate::continuous::workspace::Workspace;
    use crate::grid::{Cell, Grid};

    fn corridor() -> (Roadmap, Workspace) {
        let g = Grid::new(5, 1).unwrap();
        let ws = Workspace::new(&g, 0.2);
        let b = grid_block(&ws, Cell::new(0, 0), Cell::new(4, 0), GridMoves::Four).unwrap();
        (Roadmap::from_blocks(&[b], 0.5), ws)
    }

    #[test]
    fn safe_intervals_leave_room_only_where_a_stay_misses_every_span() {
        let mut spans = vec![(3.2, 3.8), (7.0, 9.5), (8.0, 8.5)];
        assert_eq!(
            safe_intervals(&mut spans),
            vec![(0, 3), (4, 7), (10, u32::MAX)]
        );
        let mut forever = vec![(2.5, f64::INFINITY)];
        assert_eq!(safe_intervals(&mut forever), vec![(0, 2)]);
    }

    #[test]
    fn a_move_constraint_is_obeyed_by_waiting() {
        let (map, _) = corridor();
        let free = plan(&map, &[], Avoid::NONE, 1000).unwrap();
        assert_eq!(free.cost, 8);
        let (u, v) = (map.stops()[0], free.actions[0].v);
        let c = Constraint {
            agent: 0,
            u,
            v,
            from: map.point(u),
            to: map.point(v),
            lo: 0.0,
            hi: Some(5.0),
            positive: false,
            keep_clear: false,
        };
        let p = plan(&map, &[c], Avoid::NONE, 1000).unwrap();
        assert_eq!(p.cost, 13);
        assert_eq!(
            p.actions[0],
            Action {
                t1: Some(5),
                ..p.actions[0]
            }
        );
        assert!(p.actions[0].is_wait());
        assert_eq!(p.positions().len(), 14);
    }

    #[test]
    fn a_positive_constraint_makes_the_robot_take_the_move_inside_its_window() {
        let (map, _) = corridor();
        let free = plan(&map, &[], Avoid::NONE, 1000).unwrap();
        // The second move of the free path, which starts at step 2, must start in [5, 7).
        let m = free.actions[1];
        let c = Constraint {
            agent: 0,
            u: m.u,
            v: m.v,
            from: m.from,
            to: m.to,
            lo: 5.0,
            hi: Some(7.0),
            positive: true,
            keep_clear: false,
        };
        let p = plan(&map, &[c], Avoid::NONE, 1000).unwrap();
        assert_eq!(p.cost, free.cost + 3);
        let taken = p.actions.iter().find(|a| (a.u, a.v) == (m.u, m.v)).unwrap();
        assert_eq!(taken.t0, 5);
        // A window its own negative constraint covers cannot be met.
        let no = Constraint {
            positive: false,
            lo: 4.0,
            hi: Some(8.0),
            ..c
        };
        assert_eq!(plan(&map, &[c, no], Avoid::NONE, 1000), None);
        // A window that closes before the robot can get there cannot be met either.
        let early = Constraint {
            lo: 0.0,
            hi: Some(1.0),
            ..c
        };
        assert_eq!(plan(&map, &[early], Avoid::NONE, 1000), None);
    }

    #[test]
    fn a_keep_clear_constraint_is_obeyed_by_every_action() {
        let (map, _) = corridor();
        let free = plan(&map, &[], Avoid::NONE, 1000).unwrap();
        assert_eq!(free.cost, 8);
        // Another robot comes head-on from (2, 0) to (1, 0) over steps 2 to 4.
        let other = Action {
            u: 0,
            v: 0,
            from: Point::new(2.0, 0.0),
            to: Point::new(1.0, 0.0),
            t0: 2,
            t1: Some(4),
        };
        let c = Constraint {
            agent: 0,
            u: 7,
            v: 8,
            from: other.from,
            to: other.to,
            lo: 2.0,
            hi: Some(4.0),
            positive: false,
            keep_clear: true,
        };
        let avoid = Avoid {
            paths: &[],
            min_dist: 0.4,
        };
        let p = plan(&map, &[c], avoid, 1000).unwrap();
        for a in &p.actions {
            assert!(!collide(a, &other, 0.4), "{a:?} meets the move");
        }
        // It waits on its start until step 3 (leaving at 2 would meet the move at 4).
        assert_eq!(p.cost, 11);
        assert!(p.actions[0].is_wait() && p.actions[0].t1 == Some(3));
    }

    #[test]
    fn a_vertex_constraint_on_the_goal_delays_the_park() {
        let (map, _) = corridor();
        let goal = map.stops()[1];
        let c = Constraint {
            agent: 0,
            u: goal,
            v: goal,
            from: map.point(goal),
            to: map.point(goal),
            lo: 6.5,
            hi: Some(20.2),
            positive: false,
            keep_clear: false,
        };
        let p = plan(&map, &[c], Avoid::NONE, 1000).unwrap();
        assert_eq!(p.cost, 21);
        let forever = Constraint { hi: None, ..c };
        assert_eq!(plan(&map, &[forever], Avoid::NONE, 1000), None);
    }
}
