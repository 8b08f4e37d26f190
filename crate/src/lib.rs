//! planlab's planning core: scenarios, the lab's YAML formats, planners run as steppers,
//! plan checks and robot rollouts. No web dependencies; builds for the host and wasm32.
//!
//! Data flows one way: [`scenario::Scenario`] → a planner (a [`stepper::Stepper`]) →
//! [`plan::Plan`] → checks, rollouts → views and export.

pub mod check;
pub mod continuous;
pub mod grid;
pub mod io;
pub mod plan;
pub mod robot;
pub mod scenario;
pub mod stepper;
