//! Rectangle reasoning with MDDs ("RM": Li, Harabor, Stuckey, Felner, Ma, Koenig, AAAI 2019;
//! as CBSH2-RTC's `RectangleReasoning.cpp` builds it, Li et al., AIJ 2021).
//!
//! Two robots that cross an open area in Manhattan-optimal moves, one mostly along rows and
//! the other mostly along columns, can meet in any cell of the rectangle their moves span:
//! plain CBS splits on every one of those cells, one at a time, and each child costs the
//! same. A rectangle conflict is split once, with a *barrier* per robot: a line of cells on
//! the rectangle's far side, each banned at the time the robot would reach it moving
//! Manhattan-optimally. Every pair of conflict-free paths keeps off at least one of the two
//! barriers, so the split keeps CBS optimal, and each barrier blocks the robot's current path,
//! so both children differ from the node.
//!
//! The barriers are the *modified* ones: only the stretch of the line the robot's MDD can
//! reach at those times. Where that stretch has gaps (walls, constraints), CBSH2-RTC bans
//! every piece; planlab bans the one piece the robot's path crosses, a weaker constraint (so
//! still a sound split) that keeps one constraint per tree node.

use super::conflict::ConflictClass;
use crate::search::constraints::Constraint;
use crate::search::mdd::Mdd;

/// (row, column) of a cell.
type Point = (i64, i64);

/// A rectangle conflict: its class and the barrier for each of the two robots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Rectangle {
    pub class: ConflictClass,
    pub barriers: [Constraint; 2],
}

struct Frame {
    width: u32,
}

impl Frame {
    fn point(&self, cell: u32) -> Point {
        ((cell / self.width) as i64, (cell % self.width) as i64)
    }

    fn cell(&self, (row, col): Point) -> u32 {
        (row * i64::from(self.width) + col) as u32
    }
}

fn manhattan(a: Point, b: Point) -> i64 {
    (a.0 - b.0).abs() + (a.1 - b.1).abs()
}

/// Is the robot certainly at its path's cell at `t`: its MDD has that one cell there?
fn single(path: &[u32], mdd: &Mdd, t: usize) -> bool {
    mdd.single_cell(t as u32) == Some(path[t])
}

/// Times up to the conflict where the robot is certainly on its path and moves from there to
/// the conflict Manhattan-optimally (candidate rectangle corners on its side).
fn start_candidates(frame: &Frame, path: &[u32], mdd: &Mdd, t: usize) -> Vec<usize> {
    let at = frame.point(path[t]);
    (0..=t)
        .filter(|&s| single(path, mdd, s) && manhattan(frame.point(path[s]), at) == (t - s) as i64)
        .collect()
}

/// Times from the path's end back to the conflict, the same way.
fn goal_candidates(frame: &Frame, path: &[u32], mdd: &Mdd, t: usize) -> Vec<usize> {
    let at = frame.point(path[t]);
    (t..path.len())
        .rev()
        .filter(|&g| single(path, mdd, g) && manhattan(frame.point(path[g]), at) == (g - t) as i64)
        .collect()
}

/// CBSH2-RTC's test for RM: both robots move, in the same directions, over a rectangle of
/// more than one cell that neither starts in the middle of.
fn is_rectangle(s1: Point, s2: Point, g1: Point, g2: Point) -> bool {
    !(s1 == s2
        || s1 == g1
        || s2 == g2
        || (s1.0 - g1.0) * (s2.0 - g2.0) < 0
        || (s1.1 - g1.1) * (s2.1 - g2.1) < 0
        || ((s2.0 - s1.0) * (s1.0 - g1.0) < 0 && (s2.1 - s1.1) * (s1.1 - g1.1) < 0)
        || ((s1.0 - s2.0) * (s2.0 - g2.0) < 0 && (s1.1 - s2.1) * (s2.1 - g2.1) < 0)
        || (s1.0 == g1.0 && s2.1 == g2.1)
        || (s1.1 == g1.1 && s2.0 == g2.0))
}

/// Does robot 1 cross the rectangle's rows (moving vertically, robot 2 horizontally)?
fn first_moves_vertically(s1: Point, s2: Point, rg: Point) -> bool {
    if s1.0 == s2.0 {
        (s1.1 - s2.1) * (s2.1 - rg.1) < 0
    } else {
        (s1.0 - s2.0) * (s2.0 - rg.0) >= 0
    }
}

/// 2 cardinal, 1 semi-cardinal, 0 non-cardinal: how many robots leave the rectangle at its
/// far corner's row or column (so must pay to avoid the barrier).
fn classify(s1: Point, s2: Point, g1: Point, g2: Point, rg: Point) -> u8 {
    // CBSH2-RTC's test, which puts the equal-row case on the other side of `>=`.
    let crossing = (s1.0 == s2.0 && (s1.1 - s2.1) * (s2.1 - rg.1) >= 0)
        || (s1.0 != s2.0 && (s1.0 - s2.0) * (s2.0 - rg.0) < 0);
    let (c1, c2) = if crossing {
        (rg.0 == g1.0, rg.1 == g2.1)
    } else {
        (rg.1 == g1.1, rg.0 == g2.0)
    };
    u8::from(c1) + u8::from(c2)
}

/// The rectangle's corner nearest the robots' starts.
fn corner_rs(s1: Point, s2: Point, g1: Point) -> Point {
    let axis = |s1: i64, s2: i64, g1: i64| match s1.cmp(&g1) {
        std::cmp::Ordering::Equal => s1,
        std::cmp::Ordering::Less => s1.max(s2),
        std::cmp::Ordering::Greater => s1.min(s2),
    };
    (axis(s1.0, s2.0, g1.0), axis(s1.1, s2.1, g1.1))
}

/// The rectangle's corner nearest the robots' goals.
fn corner_rg(s1: Point, g1: Point, g2: Point) -> Point {
    let axis = |s1: i64, g1: i64, g2: i64| match s1.cmp(&g1) {
        std::cmp::Ordering::Equal => g1,
        std::cmp::Ordering::Less => g1.min(g2),
        std::cmp::Ordering::Greater => g1.max(g2),
    };
    (axis(s1.0, g1.0, g2.0), axis(s1.1, g1.1, g2.1))
}

/// Is `path` at `cell` at `t` (parked on its last cell after it ends)?
fn traverses(path: &[u32], cell: u32, t: u32) -> bool {
    path.get(t as usize)
        .map_or(path.last() == Some(&cell), |&c| c == cell)
}

fn blocks(width: u32, barrier: &Constraint, path: &[u32]) -> bool {
    barrier
        .barrier_cells(width)
        .any(|(cell, t)| traverses(path, cell, t))
}

/// The modified barrier along the line from `ri` to `rg` (one row or one column), `rg` at
/// time `rg_t`: the stretches of it the MDD reaches at the barrier's times, and of those the
/// first the robot's `path` crosses.
fn modified_barrier(
    frame: &Frame,
    mdd: &Mdd,
    path: &[u32],
    ri: Point,
    rg: Point,
    rg_t: i64,
) -> Option<Constraint> {
    let step = ((rg.0 - ri.0).signum(), (rg.1 - ri.1).signum());
    let ri_t = rg_t - manhattan(ri, rg);
    let at = |t: i64| frame.cell((ri.0 + (t - ri_t) * step.0, ri.1 + (t - ri_t) * step.1));
    let t_max = rg_t.min(i64::from(mdd.cost()));
    let mut stretch_start: Option<i64> = None;
    for t in ri_t.max(0)..=t_max {
        let reached = mdd.has_cell(t as u32, at(t));
        if reached && stretch_start.is_none() {
            stretch_start = Some(t);
        }
        let end = match (reached, stretch_start) {
            (false, Some(_)) => t - 1,
            (true, Some(_)) if t == t_max => t,
            _ => continue,
        };
        let from = stretch_start.take().expect("a stretch is open");
        let barrier = Constraint::Barrier {
            from: at(from),
            to: at(end),
            t: end as u32,
        };
        if blocks(frame.width, &barrier, path) {
            return Some(barrier);
        }
    }
    None
}

/// The two robots' barriers for the rectangle `rs`..`rg`, or `None` if a robot's MDD does
/// not reach its barrier where its path crosses it.
#[allow(clippy::too_many_arguments)]
fn barriers(
    frame: &Frame,
    (p1, m1): (&[u32], &Mdd),
    (p2, m2): (&[u32], &Mdd),
    rs: Point,
    rg: Point,
    s1: Point,
    s2: Point,
    rg_t: i64,
) -> Option<[Constraint; 2]> {
    // The barrier across a robot's way: a vertically moving robot meets the rectangle's far
    // row (from the column of Rs to Rg), a horizontally moving one its far column.
    let row_barrier = (rg.0, rs.1);
    let column_barrier = (rs.0, rg.1);
    let (b1, b2) = if first_moves_vertically(s1, s2, rg) {
        (row_barrier, column_barrier)
    } else {
        (column_barrier, row_barrier)
    };
    Some([
        modified_barrier(frame, m1, p1, b1, rg, rg_t)?,
        modified_barrier(frame, m2, p2, b2, rg, rg_t)?,
    ])
}

/// The best rectangle conflict behind the vertex conflict of paths `p1` and `p2` at time `t`
/// (`t` before either path ends), with the robots' MDDs of their path costs: the most
/// cardinal, then the largest, as CBSH2-RTC chooses. `width` is the grid's.
pub(super) fn find_rectangle(
    width: u32,
    t: usize,
    (p1, m1): (&[u32], &Mdd),
    (p2, m2): (&[u32], &Mdd),
) -> Option<Rectangle> {
    let frame = Frame { width };
    let at = frame.point(p1[t]);
    let (s1s, g1s) = (
        start_candidates(&frame, p1, m1, t),
        goal_candidates(&frame, p1, m1, t),
    );
    let (s2s, g2s) = (
        start_candidates(&frame, p2, m2, t),
        goal_candidates(&frame, p2, m2, t),
    );
    let mut best: Option<(u8, i64, [Constraint; 2])> = None;
    for &t1s in &s1s {
        for &t1g in &g1s {
            let (s1, g1) = (frame.point(p1[t1s]), frame.point(p1[t1g]));
            if manhattan(s1, g1) != (t1g - t1s) as i64 {
                continue;
            }
            for &t2s in &s2s {
                for &t2g in &g2s {
                    let (s2, g2) = (frame.point(p2[t2s]), frame.point(p2[t2g]));
                    if manhattan(s2, g2) != (t2g - t2s) as i64 || !is_rectangle(s1, s2, g1, g2) {
                        continue;
                    }
                    let rg = corner_rg(s1, g1, g2);
                    let rs = corner_rs(s1, s2, g1);
                    let area = ((rs.0 - rg.0).abs() + 1) * ((rs.1 - rg.1).abs() + 1);
                    let class = classify(s1, s2, g1, g2, rg);
                    if best.is_some_and(|(c, a, _)| (class, area) <= (c, a)) {
                        continue;
                    }
                    let rg_t = t as i64 + manhattan(rg, at);
                    let Some(b) = barriers(&frame, (p1, m1), (p2, m2), rs, rg, s1, s2, rg_t) else {
                        continue;
                    };
                    if class == 2 {
                        return Some(rectangle(class, b));
                    }
                    best = Some((class, area, b));
                }
            }
        }
    }
    best.map(|(class, _, b)| rectangle(class, b))
}

fn rectangle(class: u8, barriers: [Constraint; 2]) -> Rectangle {
    let class = match class {
        2 => ConflictClass::Cardinal,
        1 => ConflictClass::SemiCardinal,
        _ => ConflictClass::NonCardinal,
    };
    Rectangle { class, barriers }
}
