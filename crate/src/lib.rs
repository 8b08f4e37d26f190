//! planlab's planning core: scenarios, the lab's YAML formats, planners run as steppers,
//! plan checks and robot rollouts. No web dependencies; builds for the host and wasm32.
//!
//! Data flows one way: [`scenario::Scenario`] → a planner (a [`stepper::Stepper`]) →
//! [`plan::Plan`] → checks, rollouts → views and export. Grid planning goes through one
//! front door, [`search::planner`] (the CLI, the browser and the tests alike); its page
//! shows how to step CBS and inspect its tree.
//!
//! Read a scenario in the lab's YAML, plan it with CBS, check the plan with the independent
//! checker and write it as the lab's `cbs_output.yaml`:
//!
//! ```
//! use planlab::check::check_grid_plan;
//! use planlab::io::{read_plan, read_scenario, write_plan};
//! use planlab::search::planner::{planner, Algorithm, PlannerOptions};
//! use planlab::stepper::Stepper;
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     // Two robots swapping the ends of a corridor with one passing pocket (env.yaml's format:
//!     // cells are [x, y], y up).
//!     let env = "
//! agents:
//! - {name: 1, start: [0, 0], goal: [4, 0]}
//! - {name: 2, start: [4, 0], goal: [0, 0]}
//! map:
//!   dimensions: [5, 2]
//!   obstacles: [[0, 1], [1, 1], [3, 1], [4, 1]]
//! ";
//!     let scenario = read_scenario(env)?;
//!     let mut cbs = planner(&scenario, Algorithm::Cbs, PlannerOptions::default())
//!         .expect("the scenario has no problems");
//!     let outcome = cbs.run_to_end();
//!     let solution = outcome.solution().expect("one robot waits in the pocket");
//!     assert_eq!(solution.statistics.sum_of_costs, 11);
//!
//!     // The checker shares no code with the planner: no conflicts, every rule kept.
//!     assert!(check_grid_plan(&scenario, &solution.plan).is_empty());
//!
//!     // The lab's schedule file; its `cost` counts waypoints, starts included.
//!     let yaml = write_plan(&solution.plan, &[]);
//!     assert!(yaml.starts_with("cost: 13\nschedule:\n"));
//!     assert_eq!(read_plan(&yaml)?, solution.plan);
//!     Ok(())
//! }
//! ```

#![warn(missing_docs)]

pub mod check;
pub mod continuous;
mod fast_hash;
pub mod grid;
pub mod io;
pub mod nmpc;
pub mod palette;
pub mod plan;
pub mod planner_choice;
pub mod robot;
pub mod scenario;
pub mod search;
pub mod stepper;
