//! Robots in motion: the robot model, the lab's waypoint follower, rollouts of a plan in three
//! execution modes, collision detection, the challenge's score, the fix (holds that remove
//! robot–robot collisions) and the real arena's perspective transform.

pub mod arena;
pub mod budget;
pub mod collision;
pub mod controller;
pub mod export;
pub mod fix;
pub mod model;
pub mod rollout;
pub mod score;
