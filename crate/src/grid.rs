//! The arena: a rectangle of unit cells, some blocked. Cell (x, y) has x to the right and
//! y up, as in the lab's files and plots; the border outside the rectangle is wall.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Largest width or height a grid may have. Keeps every per-cell table small enough for the
/// browser (512 × 512 = 262 144 cells).
pub const MAX_SIDE: u32 = 512;

/// A grid cell. Signed so that a neighbour of the border (x = -1) can be written down and
/// then rejected by [`Grid::in_bounds`], instead of wrapping around.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Cell {
    /// Column, counted from 0 at the left; negative or ≥ width is off the grid.
    pub x: i32,
    /// Row, counted from 0 at the bottom (y points up); negative or ≥ height is off the grid.
    pub y: i32,
}

impl Cell {
    /// The cell in column `x`, row `y`.
    pub const fn new(x: i32, y: i32) -> Self {
        Cell { x, y }
    }

    /// The number of 4-connected moves between the two cells on an open grid.
    pub fn manhattan(self, other: Cell) -> u32 {
        self.x.abs_diff(other.x) + self.y.abs_diff(other.y)
    }

    /// The four cells one step away (right, up, left, down), in bounds or not.
    pub fn neighbours4(self) -> [Cell; 4] {
        let Cell { x, y } = self;
        [
            Cell::new(x + 1, y),
            Cell::new(x, y + 1),
            Cell::new(x - 1, y),
            Cell::new(x, y - 1),
        ]
    }
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// Why a grid could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GridSizeError {
    /// The width asked for, in cells.
    pub width: u64,
    /// The height asked for, in cells.
    pub height: u64,
}

impl fmt::Display for GridSizeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "dimensions {} × {} are outside 1..={MAX_SIDE} per side",
            self.width, self.height
        )
    }
}

impl std::error::Error for GridSizeError {}

/// The map: `width × height` unit cells, each free or blocked, with wall all round.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Grid {
    width: u32,
    height: u32,
    /// Row-major, index `y * width + x`.
    blocked: Vec<bool>,
}

impl Grid {
    /// An empty grid. Sizes are checked before anything is allocated, so a file claiming a
    /// billion columns is refused cheaply.
    pub fn new(width: u64, height: u64) -> Result<Grid, GridSizeError> {
        let side_ok = |s: u64| (1..=MAX_SIDE as u64).contains(&s);
        if !side_ok(width) || !side_ok(height) {
            return Err(GridSizeError { width, height });
        }
        Ok(Grid {
            width: width as u32,
            height: height as u32,
            blocked: vec![false; (width * height) as usize],
        })
    }

    /// Columns, in cells (1 ..= [`MAX_SIDE`]).
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Rows, in cells (1 ..= [`MAX_SIDE`]).
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Every cell, free or blocked: `width × height`.
    pub fn cell_count(&self) -> usize {
        self.blocked.len()
    }

    /// Whether `c` lies inside the rectangle (free or blocked).
    pub fn in_bounds(&self, c: Cell) -> bool {
        c.x >= 0 && c.y >= 0 && (c.x as u32) < self.width && (c.y as u32) < self.height
    }

    /// Row-major index of an in-bounds cell; `None` outside the grid.
    pub fn index(&self, c: Cell) -> Option<usize> {
        self.in_bounds(c)
            .then(|| c.y as usize * self.width as usize + c.x as usize)
    }

    /// The cell at a row-major index (the inverse of [`Grid::index`]).
    pub fn cell_at(&self, index: usize) -> Cell {
        let w = self.width as usize;
        Cell::new((index % w) as i32, (index / w) as i32)
    }

    /// Blocked cells and cells outside the grid are both not free.
    pub fn is_free(&self, c: Cell) -> bool {
        self.index(c).is_some_and(|i| !self.blocked[i])
    }

    /// Whether `c` is an obstacle cell; false off the grid (the border is not a cell).
    pub fn is_blocked(&self, c: Cell) -> bool {
        self.index(c).is_some_and(|i| self.blocked[i])
    }

    /// Blocks or frees an in-bounds cell; returns false (and changes nothing) outside.
    pub fn set_blocked(&mut self, c: Cell, blocked: bool) -> bool {
        match self.index(c) {
            Some(i) => {
                self.blocked[i] = blocked;
                true
            }
            None => false,
        }
    }

    /// Blocked cells in row-major order (y, then x), so output files are stable.
    pub fn obstacles(&self) -> impl Iterator<Item = Cell> + '_ {
        self.blocked
            .iter()
            .enumerate()
            .filter(|(_, &b)| b)
            .map(|(i, _)| self.cell_at(i))
    }

    /// How many cells are blocked.
    pub fn obstacle_count(&self) -> usize {
        self.blocked.iter().filter(|&&b| b).count()
    }

    /// Free 4-connected neighbours of `c`.
    pub fn free_neighbours(&self, c: Cell) -> impl Iterator<Item = Cell> + '_ {
        c.neighbours4().into_iter().filter(|&n| self.is_free(n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_outside_the_limits_are_refused_before_allocating() {
        assert!(Grid::new(0, 5).is_err());
        assert!(Grid::new(5, 513).is_err());
        assert!(Grid::new(u64::MAX, u64::MAX).is_err());
        let g = Grid::new(512, 512).unwrap();
        assert_eq!(g.cell_count(), 512 * 512);
    }

    #[test]
    fn index_and_cell_at_are_inverse_and_y_is_up() {
        let g = Grid::new(4, 3).unwrap();
        for i in 0..g.cell_count() {
            assert_eq!(g.index(g.cell_at(i)), Some(i));
        }
        assert_eq!(g.index(Cell::new(0, 1)), Some(4));
        assert_eq!(g.index(Cell::new(4, 0)), None);
        assert_eq!(g.index(Cell::new(-1, 0)), None);
    }

    #[test]
    fn neighbours_skip_walls_and_border() {
        let mut g = Grid::new(3, 3).unwrap();
        g.set_blocked(Cell::new(1, 0), true);
        let n: Vec<_> = g.free_neighbours(Cell::new(0, 0)).collect();
        assert_eq!(n, vec![Cell::new(0, 1)]);
        assert_eq!(g.obstacles().collect::<Vec<_>>(), vec![Cell::new(1, 0)]);
    }
}
