//! Grid search: single-robot A*, space-time A* and conflict-based search for many robots.

pub mod cbs;
pub mod constraints;
pub mod distance;
pub mod heuristic;
pub mod mdd;
pub mod outcome;
pub mod space_time_astar;
