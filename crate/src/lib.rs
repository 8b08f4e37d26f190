//! planlab's planning core: scenarios, the lab's YAML formats, planners run as steppers,
//! plan checks and robot rollouts. No web dependencies; builds for the host and wasm32.
//!
//! Data flows one way: [`scenario::Scenario`] → a planner (a [`stepper::Stepper`]) →
//! [`plan::Plan`] → checks, rollouts → views and export. Grid planning goes through one
//! front door, [`search::planner`] (the CLI, the browser and the tests alike); its page
//! shows how to step CBS and inspect its tree.
//!
//! Plan a scenario, then roll the plan out with the robots' follower:
//!
//! ```
//! use planlab::grid::{Cell, Grid};
//! use planlab::robot::collision::World;
//! use planlab::robot::rollout::{Rollout, RolloutConfig};
//! use planlab::scenario::{Agent, Scenario};
//! use planlab::search::planner::{planner, Algorithm, PlannerOptions};
//! use planlab::stepper::Stepper;
//!
//! // Two robots swapping the ends of an open 6 × 3 room.
//! let grid = Grid::new(6, 3).unwrap();
//! let robots = vec![
//!     Agent::new(1, Cell::new(0, 1), Cell::new(5, 1)),
//!     Agent::new(2, Cell::new(5, 1), Cell::new(0, 1)),
//! ];
//! let scenario = Scenario::new(grid.clone(), robots);
//! let mut cbs = planner(&scenario, Algorithm::Cbs, PlannerOptions::default()).unwrap();
//! let solution = cbs.run_to_end().solution().cloned().expect("they pass each other");
//! assert_eq!(solution.statistics.sum_of_costs, 12); // one of them sidesteps
//!
//! // The plan driven by the default robot preset, on cells of 1 m.
//! let world = World::new(grid, 1.0).unwrap();
//! let mut rollout = Rollout::new(world, &solution.plan, RolloutConfig::default()).unwrap();
//! let report = rollout.run_to_end();
//! assert!(report.robots.iter().all(|r| r.finished), "{report:?}");
//! ```

#![warn(missing_docs)]

pub mod check;
pub mod continuous;
pub mod grid;
pub mod io;
pub mod nmpc;
pub mod palette;
pub mod plan;
pub mod robot;
pub mod scenario;
pub mod search;
pub mod stepper;
