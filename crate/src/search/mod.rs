//! Grid search: single-robot A*, space-time A* and conflict-based search for many robots.

pub mod astar;
pub mod budget;
pub mod cbs;
pub mod constraints;
pub mod distance;
pub mod eecbs;
pub mod heuristic;
pub mod mdd;
pub mod outcome;
pub mod planner;
pub mod prioritised;
pub mod space_time_astar;
pub mod staged;
pub mod watch;
