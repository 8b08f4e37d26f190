//! Where robots may be: the world (walls as cell squares plus the border) and continuous
//! collision detection for disk-shaped robots, robot–wall and robot–robot, one report per
//! contact episode. Shared by every rollout (the P+D follower, NMPC).
//!
//! Geometry is in metres: cell (x, y) is the square of side `cell_size_m` centred on
//! (x·s, y·s), and everything outside the grid's rectangle is wall. Over one tick each robot
//! is taken to move along the straight chord of its arc (at 0.22 m/s and 20 Hz the chord is
//! within 0.1 mm of the arc), and contact is checked over the whole chord, not only at its
//! ends, so a fast robot cannot tunnel through a corner.

use crate::grid::{Cell, Grid};
use crate::robot::arena::Arena;
use crate::scenario::AgentName;
use serde::Serialize;

/// A point or vector (x, y) in metres, in the world's frame.
pub type Point = (f64, f64);

/// A contact must clear by this much (m) before the next contact counts as a new episode;
/// without it a robot grazing a wall would be counted again on every tick.
pub const RELEASE_MARGIN_M: f64 = 0.005;

/// Disks the contact step left exactly touching count as touching despite rounding.
const TOUCH_SLOP_M: f64 = 1e-9;

/// Where the robots drive: the grid's walls in metres (or mapped onto a real arena) and the border
/// round it.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    grid: Grid,
    cell_size_m: f64,
    /// The real arena the plan is mapped onto, if any: then every point goes through its
    /// homography, not a cell size.
    arena: Option<Arena>,
}

impl World {
    /// A world of `grid` with square cells `cell_size_m` metres wide; fails unless the size is a
    /// positive finite number.
    pub fn new(grid: Grid, cell_size_m: f64) -> Result<World, String> {
        if !(cell_size_m.is_finite() && cell_size_m > 0.0) {
            return Err(format!(
                "cell size must be a positive number of metres, got {cell_size_m}"
            ));
        }
        Ok(World {
            grid,
            cell_size_m,
            arena: None,
        })
    }

    /// The plan on a real arena: every waypoint goes through the markers' homography into
    /// the camera frame (metres), and every reported place comes back through its inverse,
    /// so a skewed (non-square) marker set is followed exactly. Walls have no metric shape
    /// there (a mapped cell is a quadrilateral; the lab's obstacles are marks on the floor),
    /// so a rollout on such a world must not have solid walls.
    pub fn on_arena(grid: Grid, arena: Arena) -> World {
        World {
            grid,
            cell_size_m: arena.cell_size_m(),
            arena: Some(arena),
        }
    }

    /// The real arena, for a world made by [`World::on_arena`].
    pub fn arena(&self) -> Option<&Arena> {
        self.arena.as_ref()
    }

    /// The map the world was made from.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Metres per cell; on a real arena the mean of its sides' (for scales, not points).
    pub fn cell_size_m(&self) -> f64 {
        self.cell_size_m
    }

    /// A plan's grid coordinates in metres.
    pub fn to_metres(&self, p: Point) -> Point {
        match &self.arena {
            Some(arena) => arena.to_real(p),
            None => (p.0 * self.cell_size_m, p.1 * self.cell_size_m),
        }
    }

    /// Metres back to the plan's grid coordinates (for reports and views).
    pub fn to_grid_units(&self, p: Point) -> Point {
        match &self.arena {
            Some(arena) => arena.to_sim(p),
            None => (p.0 / self.cell_size_m, p.1 / self.cell_size_m),
        }
    }

    /// The closest any point of the segment `a → b` comes to a wall, and the wall point
    /// where that happens. Distance 0 means the segment touches or enters a wall.
    pub fn wall_clearance(&self, a: Point, b: Point) -> (f64, Point) {
        self.wall_clearance_within(a, b, 2.0 * self.cell_size_m)
    }

    /// As [`World::wall_clearance`], but only walls within `limit` of the segment are looked
    /// at: a clearance of `limit` or more may be reported as any value ≥ `limit`. Contact
    /// checks need only "closer than the radius?", and the few cells that can answer that
    /// are far cheaper than the two-cell neighbourhood.
    pub fn wall_clearance_within(&self, a: Point, b: Point, limit: f64) -> (f64, Point) {
        let s = self.cell_size_m;
        let (lo_x, lo_y) = (-0.5 * s, -0.5 * s);
        let hi_x = (self.grid.width() as f64 - 0.5) * s;
        let hi_y = (self.grid.height() as f64 - 0.5) * s;
        // Distance to each border line is linear along the segment, so its minimum is at an
        // end; a negative value means that end is outside the arena.
        let mut best = (f64::INFINITY, a);
        for p in [a, b] {
            for (d, wall_point) in [
                (p.0 - lo_x, (lo_x, p.1)),
                (hi_x - p.0, (hi_x, p.1)),
                (p.1 - lo_y, (p.0, lo_y)),
                (hi_y - p.1, (p.0, hi_y)),
            ] {
                if d.max(0.0) < best.0 {
                    best = (d.max(0.0), wall_point);
                }
            }
        }
        // Only blocked cells near the segment can be closer than the border already is.
        for (lo, hi) in self.blocked_boxes_near(a, b, best.0.min(limit)) {
            let found = segment_box_distance(a, b, lo, hi);
            if found.0 < best.0 {
                best = found;
            }
        }
        best
    }
}

impl World {
    /// Whether the segment `a → b` comes within `r` of a wall (the border or a blocked
    /// cell): `wall_clearance_within(a, b, limit).0 <= r` for any `limit > r`, answered
    /// from only the cells that overlap the segment's box grown by `r`, stopping at the first
    /// wall found. The contact checks ask this every tick for every robot.
    pub fn wall_within(&self, a: Point, b: Point, r: f64) -> bool {
        let s = self.cell_size_m;
        let (lo_x, lo_y) = (-0.5 * s, -0.5 * s);
        let hi_x = (self.grid.width() as f64 - 0.5) * s;
        let hi_y = (self.grid.height() as f64 - 0.5) * s;
        for p in [a, b] {
            if p.0 - lo_x <= r || hi_x - p.0 <= r || p.1 - lo_y <= r || hi_y - p.1 <= r {
                return true;
            }
        }
        self.blocked_boxes_near(a, b, r)
            .any(|(lo, hi)| segment_box_distance(a, b, lo, hi).0 <= r)
    }

    /// The boxes `(lo, hi)` of the blocked cells that reach into the bounding box of `a → b`
    /// grown by `reach`: the only cells that can come within `reach` of the segment. Cell c
    /// spans [(c − ½)·s, (c + ½)·s].
    fn blocked_boxes_near(
        &self,
        a: Point,
        b: Point,
        reach: f64,
    ) -> impl Iterator<Item = (Point, Point)> + '_ {
        let s = self.cell_size_m;
        let cells = move |u0: f64, u1: f64| {
            ceil_to_i64((u0.min(u1) - reach) / s - 0.5)
                ..=floor_to_i64((u0.max(u1) + reach) / s + 0.5)
        };
        let columns = cells(a.0, b.0);
        cells(a.1, b.1)
            .flat_map(move |cy| columns.clone().map(move |cx| (cx, cy)))
            .filter_map(move |(cx, cy)| {
                let cell = Cell::new(i32::try_from(cx).ok()?, i32::try_from(cy).ok()?);
                self.grid.is_blocked(cell).then(|| {
                    let centre = (cx as f64 * s, cy as f64 * s);
                    (
                        (centre.0 - s / 2.0, centre.1 - s / 2.0),
                        (centre.0 + s / 2.0, centre.1 + s / 2.0),
                    )
                })
            })
    }
}

/// ⌊x⌋ as an integer without a libm call (`f64::floor` is one on baseline x86-64, and the
/// contact checks take several per robot per tick). Saturates like `as`; NaN gives 0.
pub(crate) fn floor_to_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t - 1
    } else {
        t
    }
}

/// ⌈x⌉ as an integer, as [`floor_to_i64`].
pub(crate) fn ceil_to_i64(x: f64) -> i64 {
    floor_to_i64(-x).saturating_neg()
}

/// Distance from the segment `a → b` to the box [lo, hi], and the nearest box point.
fn segment_box_distance(a: Point, b: Point, lo: Point, hi: Point) -> (f64, Point) {
    if let Some(entry) = segment_enters_box(a, b, lo, hi) {
        return (0.0, entry);
    }
    // Disjoint convex shapes in the plane: the closest pair has a vertex of one of them.
    let clamp = |p: Point| (p.0.clamp(lo.0, hi.0), p.1.clamp(lo.1, hi.1));
    let mut best = (f64::INFINITY, a);
    for end in [a, b] {
        let q = clamp(end);
        let d = dist(end, q);
        if d < best.0 {
            best = (d, q);
        }
    }
    for corner in [lo, (hi.0, lo.1), hi, (lo.0, hi.1)] {
        let d = dist(corner, closest_on_segment(a, b, corner));
        if d < best.0 {
            best = (d, corner);
        }
    }
    best
}

/// The first point of the segment inside the closed box, by slab clipping.
fn segment_enters_box(a: Point, b: Point, lo: Point, hi: Point) -> Option<Point> {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (start, delta, min, max) in [(a.0, b.0 - a.0, lo.0, hi.0), (a.1, b.1 - a.1, lo.1, hi.1)] {
        if delta == 0.0 {
            if start < min || start > max {
                return None;
            }
        } else {
            let (mut u, mut v) = ((min - start) / delta, (max - start) / delta);
            if u > v {
                std::mem::swap(&mut u, &mut v);
            }
            t0 = t0.max(u);
            t1 = t1.min(v);
            if t0 > t1 {
                return None;
            }
        }
    }
    Some(lerp(a, b, t0))
}

fn closest_on_segment(a: Point, b: Point, p: Point) -> Point {
    let d = (b.0 - a.0, b.1 - a.1);
    let len2 = d.0 * d.0 + d.1 * d.1;
    if len2 == 0.0 {
        return a;
    }
    let t = (((p.0 - a.0) * d.0 + (p.1 - a.1) * d.1) / len2).clamp(0.0, 1.0);
    lerp(a, b, t)
}

fn lerp(a: Point, b: Point, t: f64) -> Point {
    (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t)
}

/// Euclidean distance. The plain square root of the sum of squares, not `hypot`: glibc's
/// correctly rounded hypot was a third of a rollout's time, and at arena scale (metres)
/// the squares can neither overflow nor underflow.
pub fn dist(a: Point, b: Point) -> f64 {
    let (dx, dy) = (a.0 - b.0, a.1 - b.1);
    (dx * dx + dy * dy).sqrt()
}

/// The first fraction s ∈ [0, 1] of the tick at which two points moving linearly from
/// `a0`/`b0` to `a1`/`b1` come within `reach` of each other, if they do.
pub fn first_approach(a0: Point, a1: Point, b0: Point, b1: Point, reach: f64) -> Option<f64> {
    // Relative position r(s) = r0 + s·dr; solve |r(s)|² = reach² for the first root.
    let r0 = (b0.0 - a0.0, b0.1 - a0.1);
    let dr = ((b1.0 - a1.0) - r0.0, (b1.1 - a1.1) - r0.1);
    let c = r0.0 * r0.0 + r0.1 * r0.1 - reach * reach;
    if c <= 0.0 {
        return Some(0.0);
    }
    let a = dr.0 * dr.0 + dr.1 * dr.1;
    let b = 2.0 * (r0.0 * dr.0 + r0.1 * dr.1);
    let disc = b * b - 4.0 * a * c;
    if a == 0.0 || disc < 0.0 || b >= 0.0 {
        return None;
    }
    let s = (-b - disc.sqrt()) / (2.0 * a);
    (s <= 1.0).then_some(s.max(0.0))
}

/// What a robot touched.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CollisionKind {
    /// A blocked cell or the border.
    Wall,
    /// Another robot.
    Robot,
}

/// One contact episode: when it began, where (grid units, the plan's frame) and who.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Collision {
    /// Whether it hit a wall or another robot.
    pub kind: CollisionKind,
    /// The robot's name for a wall contact; both robots' names for a robot contact.
    pub who: Vec<AgentName>,
    /// The robots' indices in the rollout, in the order of `who`.
    #[serde(skip)]
    pub robots: Vec<usize>,
    /// Simulated time (s) at which the contact began.
    pub time_s: f64,
    /// For a wall: the wall point touched; for two robots: the midpoint of their centres.
    pub x: f64,
    /// The y coordinate of that point, in grid units (the plan's frame, as `x`).
    pub y: f64,
}

/// Watches robots tick by tick and reports each contact episode once, when it begins.
#[derive(Clone, Debug)]
pub struct CollisionMonitor {
    radius_m: f64,
    robots: usize,
    touching_wall: Vec<bool>,
    /// False where the obstacles are only marks on the floor: no robot–wall contacts.
    walls_are_solid: bool,
    /// Upper triangle of the pair matrix, row-major.
    touching_pair: Vec<bool>,
    /// Per robot, a lower bound on its clearance from the walls near where it last was, so
    /// the walls need not be searched on ticks where it is plainly far from them.
    clear: Vec<WallClearance>,
}

/// A certified lower bound on the clearance from every wall near a point: the clearance at
/// `at` is at least `clearance`, so a point `d` away from `at` clears by `clearance − d`
/// (the distance to a fixed set changes no faster than the point moves). Skipping a wall
/// search on its word gives exactly the answer the search would.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallClearance {
    at: Point,
    clearance: f64,
}

/// How far a robot moves before its [`WallClearance`] is taken again when the old one no
/// longer vouches for it (near a wall it would otherwise be retaken every tick).
const CLEARANCE_REFRESH_M: f64 = 0.02;

impl WallClearance {
    /// Vouches for nothing.
    pub const UNKNOWN: WallClearance = WallClearance {
        at: (f64::INFINITY, f64::INFINITY),
        clearance: f64::NEG_INFINITY,
    };

    /// The clearance at `at`, looked for up to one cell away.
    pub fn of(world: &World, at: Point) -> WallClearance {
        let limit = world.cell_size_m();
        let (found, _) = world.wall_clearance_within(at, at, limit);
        WallClearance {
            at,
            clearance: found.min(limit),
        }
    }

    /// Whether every wall is certainly more than `r` from `p`.
    pub fn clears(&self, p: Point, r: f64) -> bool {
        dist(p, self.at) < self.clearance - r
    }
}

impl CollisionMonitor {
    /// A monitor for `robots` disks of radius `radius_m` (m), none of them touching anything yet.
    pub fn new(robots: usize, radius_m: f64) -> Self {
        CollisionMonitor {
            radius_m,
            robots,
            touching_wall: vec![false; robots],
            walls_are_solid: true,
            touching_pair: vec![false; robots * robots],
            clear: vec![WallClearance::UNKNOWN; robots],
        }
    }

    /// Per robot, what is known of its clearance from the walls (for the contact step).
    pub fn wall_clearances(&self) -> &[WallClearance] {
        &self.clear
    }

    /// A monitor that reports robot–robot contacts only (an arena whose obstacles are
    /// drawn, not built).
    pub fn without_walls(mut self) -> Self {
        self.walls_are_solid = false;
        self
    }

    /// Checks the tick from `t0` to `t0 + dt` in which robot i moved from `from[i]` to
    /// `to[i]` (metres). Returns the episodes that began during it.
    pub fn observe(
        &mut self,
        world: &World,
        names: &[AgentName],
        t0: f64,
        dt: f64,
        from: &[Point],
        to: &[Point],
    ) -> Vec<Collision> {
        let r = self.radius_m + TOUCH_SLOP_M;
        let mut begun = Vec::new();
        for i in (0..self.robots).filter(|_| self.walls_are_solid) {
            let (a, b) = (from[i], to[i]);
            let release = r + RELEASE_MARGIN_M;
            let clear = &mut self.clear[i];
            if !clear.clears(b, release) && dist(b, clear.at) > CLEARANCE_REFRESH_M {
                *clear = WallClearance::of(world, b);
            }
            // Every point of the chord is within the farther end's distance of `at`.
            if clear.clears(a, release) && clear.clears(b, release) {
                self.touching_wall[i] = false;
                continue;
            }
            if self.touching_wall[i] {
                if !world.wall_within(b, b, release) {
                    self.touching_wall[i] = false;
                }
                continue;
            }
            if !world.wall_within(a, b, r) {
                continue;
            }
            // Clearance over a growing prefix of the segment only falls, so bisection finds
            // the first moment of contact.
            let touches = |s: f64| world.wall_within(a, lerp(a, b, s), r);
            let s = if touches(0.0) {
                0.0
            } else {
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..40 {
                    let mid = (lo + hi) / 2.0;
                    if touches(mid) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                hi
            };
            let centre = lerp(a, b, s);
            let (_, wall_point) = world.wall_clearance(centre, centre);
            let place = world.to_grid_units(wall_point);
            self.touching_wall[i] = true;
            begun.push(Collision {
                kind: CollisionKind::Wall,
                who: vec![names[i].clone()],
                robots: vec![i],
                time_s: t0 + s * dt,
                x: place.0,
                y: place.1,
            });
        }
        for i in 0..self.robots {
            for j in i + 1..self.robots {
                let pair = i * self.robots + j;
                if self.touching_pair[pair] {
                    if dist(to[i], to[j]) > 2.0 * r + RELEASE_MARGIN_M {
                        self.touching_pair[pair] = false;
                    }
                    continue;
                }
                let Some(s) = first_approach(from[i], to[i], from[j], to[j], 2.0 * r) else {
                    continue;
                };
                let (pi, pj) = (lerp(from[i], to[i], s), lerp(from[j], to[j], s));
                let place = world.to_grid_units(((pi.0 + pj.0) / 2.0, (pi.1 + pj.1) / 2.0));
                self.touching_pair[pair] = true;
                begun.push(Collision {
                    kind: CollisionKind::Robot,
                    who: vec![names[i].clone(), names[j].clone()],
                    robots: vec![i, j],
                    time_s: t0 + s * dt,
                    x: place.0,
                    y: place.1,
                });
            }
        }
        begun
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world() -> World {
        // 3 × 3 with the centre blocked.
        let mut g = Grid::new(3, 3).unwrap();
        g.set_blocked(Cell::new(1, 1), true);
        World::new(g, 1.0).unwrap()
    }

    #[test]
    fn clearance_to_cells_and_border() {
        let w = world();
        // At the centre of cell (0, 0): 0.5 m from the border on two sides and from (1, 1).
        let (d, _) = w.wall_clearance((0.0, 0.0), (0.0, 0.0));
        assert!((d - 0.5).abs() < 1e-12);
        // Near the corner of the blocked cell (0.5, 0.5): diagonal distance.
        let (d, p) = w.wall_clearance((0.3, 0.3), (0.3, 0.3));
        assert!((d - (0.08f64).sqrt()).abs() < 1e-12);
        assert_eq!(p, (0.5, 0.5));
        // A segment passing through the blocked square touches it.
        let (d, p) = w.wall_clearance((0.0, 1.0), (2.0, 1.0));
        assert_eq!(d, 0.0);
        assert_eq!(p, (0.5, 1.0));
        // Outside the arena is wall.
        assert_eq!(w.wall_clearance((-0.6, 0.0), (-0.6, 0.0)).0, 0.0);
        assert_eq!(
            World::new(Grid::new(1, 1).unwrap(), 0.0).unwrap_err(),
            "cell size must be a positive number of metres, got 0"
        );
    }

    #[test]
    fn a_corner_cut_between_ticks_is_caught() {
        let w = world();
        // Both ends are 0.5 m clear of the blocked square, but the chord x + y = 0.9 passes
        // 0.071 m from its corner (0.5, 0.5).
        let (d_end_a, _) = w.wall_clearance((0.0, 0.9), (0.0, 0.9));
        let (d_end_b, _) = w.wall_clearance((0.9, 0.0), (0.9, 0.0));
        assert!(d_end_a > 0.105 && d_end_b > 0.105);
        let mut m = CollisionMonitor::new(1, 0.105);
        let names = [AgentName::Int(1)];
        let hits = m.observe(&w, &names, 2.0, 0.1, &[(0.0, 0.9)], &[(0.9, 0.0)]);
        assert_eq!(hits.len(), 1);
        assert_eq!(hits[0].kind, CollisionKind::Wall);
        assert!(hits[0].time_s > 2.0 && hits[0].time_s < 2.1);
    }

    #[test]
    fn first_approach_solves_for_the_contact_time() {
        // Head-on at 1 m/s each, starting 2 m apart, contact at 0.2 m: s = 0.9.
        let s = first_approach((0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (1.0, 0.0), 0.2).unwrap();
        assert!((s - 0.9).abs() < 1e-12);
        // Parallel, never closer than 1 m.
        assert_eq!(
            first_approach((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0), 0.2),
            None
        );
        // Moving apart.
        assert_eq!(
            first_approach((0.0, 0.0), (-1.0, 0.0), (0.5, 0.0), (1.0, 0.0), 0.2),
            None
        );
        // Already touching.
        assert_eq!(
            first_approach((0.0, 0.0), (0.0, 0.0), (0.1, 0.0), (0.1, 0.0), 0.2),
            Some(0.0)
        );
    }

    #[test]
    fn one_report_per_contact_episode() {
        let w = World::new(Grid::new(10, 1).unwrap(), 1.0).unwrap();
        let names = [AgentName::Int(1), AgentName::Int(2)];
        let mut m = CollisionMonitor::new(2, 0.105);
        let mut all = Vec::new();
        // Robot 2 sits at x = 5; robot 1 drives through it and out the other side, then
        // comes back: two episodes.
        let path: Vec<f64> = (0..=60)
            .map(|k| 4.0 + k as f64 * 0.05)
            .chain((0..=60).map(|k| 7.0 - k as f64 * 0.05))
            .collect();
        for (k, pair) in path.windows(2).enumerate() {
            all.extend(m.observe(
                &w,
                &names,
                k as f64 * 0.1,
                0.1,
                &[(pair[0], 0.0), (5.0, 0.0)],
                &[(pair[1], 0.0), (5.0, 0.0)],
            ));
        }
        let robot_hits: Vec<_> = all
            .iter()
            .filter(|c| c.kind == CollisionKind::Robot)
            .collect();
        assert_eq!(robot_hits.len(), 2, "{all:?}");
        // First contact when the centres are 0.21 m apart: x = 4.79, 15.8 ticks in.
        assert!(
            // The 1e-9 m touch slop moves it by nanoseconds.
            (robot_hits[0].time_s - 1.58).abs() < 1e-6,
            "{:?}",
            robot_hits[0]
        );
        assert!((robot_hits[0].x - 4.895).abs() < 1e-6);
        assert_eq!(
            robot_hits[0].who,
            vec![AgentName::Int(1), AgentName::Int(2)]
        );
        // The corridor is one cell high: both robots are 0.5 m from the walls, no wall hits.
        assert!(all.iter().all(|c| c.kind == CollisionKind::Robot));
    }

    /// Distance from a point to the walls by brute force: every blocked square and the four
    /// border half-planes.
    fn point_clearance(w: &World, p: Point) -> f64 {
        let g = w.grid();
        let (wd, ht) = (g.width() as f64, g.height() as f64);
        let mut best = (p.0 + 0.5)
            .min(wd - 0.5 - p.0)
            .min(p.1 + 0.5)
            .min(ht - 0.5 - p.1)
            .max(0.0);
        for c in g.obstacles() {
            let (cx, cy) = (c.x as f64, c.y as f64);
            let dx = ((p.0 - cx).abs() - 0.5).max(0.0);
            let dy = ((p.1 - cy).abs() - 0.5).max(0.0);
            best = best.min(dx.hypot(dy));
        }
        best
    }

    #[cfg(not(target_arch = "wasm32"))]
    proptest::proptest! {
        #[test]
        fn clearance_of_a_segment_is_the_least_over_its_points(
            blocked in proptest::collection::vec((0i32..6, 0i32..6), 0..10),
            a in (-0.4f64..5.4, -0.4f64..5.4),
            b in (-0.4f64..5.4, -0.4f64..5.4),
        ) {
            let mut g = Grid::new(6, 6).unwrap();
            for (x, y) in blocked {
                g.set_blocked(Cell::new(x, y), true);
            }
            let w = World::new(g, 1.0).unwrap();
            let (d, _) = w.wall_clearance(a, b);
            let sampled = (0..=2000)
                .map(|k| point_clearance(&w, lerp(a, b, k as f64 / 2000.0)))
                .fold(f64::INFINITY, f64::min);
            // Sampling can only overestimate, by at most half a sample spacing.
            let spacing = dist(a, b) / 2000.0;
            proptest::prop_assert!(d <= sampled + 1e-9, "{} > {}", d, sampled);
            proptest::prop_assert!(d >= sampled - spacing - 1e-9, "{} < {}", d, sampled);
        }

        #[test]
        fn the_quick_wall_test_and_the_clearance_certificate_agree_with_the_search(
            blocked in proptest::collection::vec((0i32..6, 0i32..6), 0..10),
            a in (-0.4f64..5.4, -0.4f64..5.4),
            b in (-0.4f64..5.4, -0.4f64..5.4),
            at in (-0.4f64..5.4, -0.4f64..5.4),
            r in 0.01f64..0.6,
        ) {
            let mut g = Grid::new(6, 6).unwrap();
            for (x, y) in blocked {
                g.set_blocked(Cell::new(x, y), true);
            }
            let w = World::new(g, 1.0).unwrap();
            let searched = w.wall_clearance_within(a, b, 2.0 * r + 1.0).0;
            proptest::prop_assert_eq!(w.wall_within(a, b, r), searched <= r);
            let cert = WallClearance::of(&w, at);
            if cert.clears(a, r) && cert.clears(b, r) {
                proptest::prop_assert!(searched > r, "certified clear, but {} <= {}", searched, r);
            }
            // Rounding to cells without libm: as floor and ceil.
            let u = a.0 * 7.3 - b.1;
            proptest::prop_assert_eq!(floor_to_i64(u), u.floor() as i64);
            proptest::prop_assert_eq!(ceil_to_i64(u), u.ceil() as i64);
        }

        #[test]
        fn first_approach_agrees_with_sampling(
            a0 in (-2.0f64..2.0, -2.0f64..2.0), a1 in (-2.0f64..2.0, -2.0f64..2.0),
            b0 in (-2.0f64..2.0, -2.0f64..2.0), b1 in (-2.0f64..2.0, -2.0f64..2.0),
        ) {
            let reach = 0.21;
            let gap = |s: f64| dist(lerp(a0, a1, s), lerp(b0, b1, s));
            let sampled = (0..=4000).map(|k| k as f64 / 4000.0).find(|&s| gap(s) <= reach);
            match first_approach(a0, a1, b0, b1, reach) {
                Some(s) => {
                    proptest::prop_assert!(gap(s) <= reach + 1e-9);
                    if let Some(t) = sampled {
                        proptest::prop_assert!(s <= t + 1e-9);
                    }
                }
                None => proptest::prop_assert!(sampled.is_none(), "missed contact at {:?}", sampled),
            }
        }
    }
}
