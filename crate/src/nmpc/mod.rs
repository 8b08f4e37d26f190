//! Nonlinear model-predictive control for the robots: each robot, every control tick,
//! optimises its next N commands to follow its reference while keeping clear of walls and
//! of the other robots' predicted motion, then applies the first command.

pub mod controller;
pub mod cost;
pub mod dynamics;
pub mod reference;
pub mod solver;
