//! The continuous workspace made from a grid: each blocked cell (x, y) is the square
//! [x − ½, x + ½] × [y − ½, y + ½], the arena is [−½, W − ½] × [−½, H − ½] with wall outside,
//! and the robot is a disk of radius `radius`. A motion along a segment is free when the disk
//! swept along it touches no wall, decided exactly: the segment must stay farther than the
//! radius from every blocked square (the square inflated by the radius, with rounded
//! corners) and from the arena's border.

use super::geometry::{Aabb, Point};
use crate::grid::{Cell, Grid};

/// The free space of a grid for a disk robot of a given radius, in grid units (see the module
/// page).
#[derive(Clone, Debug, PartialEq)]
pub struct Workspace {
    grid: Grid,
    radius: f64,
}

impl Workspace {
    /// `radius` must be in (0, ½): a larger robot would not fit between a cell's centre and
    /// its walls, and callers check that before (see `Params::check`).
    pub fn new(grid: &Grid, radius: f64) -> Self {
        Workspace {
            grid: grid.clone(),
            radius,
        }
    }

    /// The grid the workspace was made from.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The robot's radius, in grid units (between 0 and ½).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The arena's outer rectangle.
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: Point::new(-0.5, -0.5),
            max: Point::new(
                self.grid.width() as f64 - 0.5,
                self.grid.height() as f64 - 0.5,
            ),
        }
    }

    /// The square a blocked cell occupies.
    pub fn cell_box(c: Cell) -> Aabb {
        let (x, y) = (c.x as f64, c.y as f64);
        Aabb {
            min: Point::new(x - 0.5, y - 0.5),
            max: Point::new(x + 0.5, y + 0.5),
        }
    }

    /// The centre of cell `c`, in grid units.
    pub fn cell_centre(c: Cell) -> Point {
        Point::new(c.x as f64, c.y as f64)
    }

    /// Every blocked square, in the grid's row-major order.
    pub fn obstacle_boxes(&self) -> Vec<Aabb> {
        self.grid.obstacles().map(Workspace::cell_box).collect()
    }

    /// Whether the robot's disk centred at `p` touches nothing.
    pub fn point_free(&self, p: Point) -> bool {
        self.segment_free(p, p)
    }

    /// Whether the robot's disk swept from `a` to `b` touches nothing.
    pub fn segment_free(&self, a: Point, b: Point) -> bool {
        self.segment_clearance_ok(a, b, 0.0)
    }

    /// Like [`Workspace::segment_free`] but lets the segment come `slack` closer than the
    /// radius: the visibility graph's tangent segments graze the inflated corners exactly,
    /// and rounding must not reject them.
    pub fn segment_clearance_ok(&self, a: Point, b: Point, slack: f64) -> bool {
        let r = self.radius - slack;
        // The arena is convex, so a segment stays inside the shrunk arena if its ends do.
        let arena = self.bounds();
        let inside = |p: Point| {
            p.x - arena.min.x > r
                && arena.max.x - p.x > r
                && p.y - arena.min.y > r
                && arena.max.y - p.y > r
        };
        if !inside(a) || !inside(b) {
            return false;
        }
        // Only squares overlapping the segment's bounding box grown by r can be touched.
        let x0 = (a.x.min(b.x) - r - 0.5).ceil() as i32;
        let x1 = (a.x.max(b.x) + r + 0.5).floor() as i32;
        let y0 = (a.y.min(b.y) - r - 0.5).ceil() as i32;
        let y1 = (a.y.max(b.y) + r + 0.5).floor() as i32;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let c = Cell::new(x, y);
                if self.grid.is_blocked(c) && Workspace::cell_box(c).distance_to_segment(a, b) <= r
                {
                    return false;
                }
            }
        }
        true
    }

    /// Area of the free space the robot's centre may occupy, roughly (cells not blocked);
    /// used for RRT*'s default γ.
    pub fn free_area(&self) -> f64 {
        (self.grid.cell_count() - self.grid.obstacle_count()) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ws() -> Workspace {
        let mut g = Grid::new(5, 5).unwrap();
        g.set_blocked(Cell::new(2, 2), true);
        Workspace::new(&g, 0.2)
    }

    #[test]
    fn grazing_a_corner_within_the_radius_is_a_collision() {
        let w = ws();
        // The square (2,2) spans [1.5, 2.5]²; its corner (2.5, 2.5).
        // A diagonal passing 0.15 from the corner collides, 0.25 from it does not.
        let off = |d: f64| {
            let n = Point::new(1.0, 1.0) * (1.0 / 2f64.sqrt());
            let c = Point::new(2.5, 2.5) + n * d;
            let t = Point::new(1.0, -1.0);
            (c - t, c + t)
        };
        let (a, b) = off(0.15);
        assert!(!w.segment_free(a, b));
        let (a, b) = off(0.25);
        assert!(w.segment_free(a, b));
    }

    #[test]
    fn walls_block() {
        let w = ws();
        assert!(w.point_free(Point::new(0.0, 0.0)));
        assert!(!w.point_free(Point::new(-0.35, 0.0)));
        assert!(!w.segment_free(Point::new(0.0, 2.0), Point::new(4.0, 2.0)));
        assert!(w.segment_free(Point::new(0.0, 1.0), Point::new(4.0, 1.0)));
    }
}
