//! Memory budgets for the grid searches. A space-time search on a 512 × 512 map can visit
//! hundreds of millions of states and the distance maps grow with robots × cells, which
//! would kill a browser tab; every table that scales with the input is counted against a
//! limit (before it is built, or as a search stores its states), and a search that would
//! need more stops with a message saying how much and why.

use super::distance::SearchGrid;
use std::fmt;

/// The most memory one single-robot search (its state, constraint and conflict tables and its
/// nodes) or one instance's distance maps may take. Far above anything the benchmark needs
/// (a few MB), far below what a 32-bit WebAssembly page can hold.
pub const SEARCH_MEMORY_LIMIT: u64 = 512 << 20;

/// A table that would not fit in [`SEARCH_MEMORY_LIMIT`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OverBudget {
    /// What would be too big: "the space-time search for robot 3", "the distance maps".
    pub what: String,
    /// The bytes it would take.
    pub bytes: u64,
    /// The grid's width in cells, for the message.
    pub width: u32,
    /// The grid's height in cells, for the message.
    pub height: u32,
    /// The time horizon, for tables indexed by time.
    pub steps: Option<u32>,
}

fn megabytes(bytes: u64) -> u64 {
    bytes.div_ceil(1 << 20)
}

impl fmt::Display for OverBudget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} would need {} MB for a {} × {} map",
            self.what,
            megabytes(self.bytes),
            self.width,
            self.height
        )?;
        if let Some(t) = self.steps {
            write!(f, " over {t} steps")?;
        }
        write!(f, "; the limit is {} MB", megabytes(SEARCH_MEMORY_LIMIT))
    }
}

/// `Ok` if `bytes` fit the limit, else the reason, worded for `what` on `grid`.
pub fn check(
    what: impl FnOnce() -> String,
    bytes: u64,
    grid: &SearchGrid,
    steps: Option<u32>,
) -> Result<(), OverBudget> {
    if bytes <= SEARCH_MEMORY_LIMIT {
        return Ok(());
    }
    Err(OverBudget {
        what: what(),
        bytes,
        width: grid.width,
        height: grid.height,
        steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;

    #[test]
    fn the_message_names_the_need_the_map_the_horizon_and_the_limit() {
        let grid = SearchGrid::new(&Grid::new(512, 512).unwrap());
        let err = check(|| "the search".into(), 3 << 30, &grid, Some(1000)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "the search would need 3072 MB for a 512 × 512 map over 1000 steps; the limit is 512 MB"
        );
        assert!(check(|| unreachable!(), SEARCH_MEMORY_LIMIT, &grid, None).is_ok());
    }
}
