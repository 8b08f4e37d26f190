//! Robots in motion: named robot presets, the robot model, the lab's waypoint followers,
//! rollouts of a plan in three execution modes, the fleet tick they share with NMPC,
//! collision detection and a contact step (robots slide along or jam on walls and shove each
//! other), the challenge's score, the fix (holds that remove robot–robot collisions) and the
//! real arena's perspective transform.

pub mod arena;
pub mod budget;
pub mod collision;
pub mod contact;
pub mod controller;
pub mod export;
pub mod fix;
pub mod fleet;
pub mod model;
pub mod preset;
pub mod rollout;
pub mod score;
