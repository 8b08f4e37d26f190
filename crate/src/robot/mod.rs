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

use crate::scenario::Problem;

/// The least a numeric setting may be, for [`out_of_range`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum AtLeast {
    /// Zero or more: noise, latency, gains, friction, margins.
    Zero,
    /// More than zero: speeds, sizes, accelerations, times.
    AboveZero,
}

/// A problem for each of `settings` — its place, its name in words, its value — that is not a
/// finite number of at least `least`, in the order given ("wall friction must be zero or
/// more, got -1"). What every rollout, follower and robot setting check says.
pub(crate) fn out_of_range<'a>(
    settings: impl IntoIterator<Item = (&'a str, &'a str, f64)>,
    least: AtLeast,
) -> Vec<Problem> {
    settings
        .into_iter()
        .filter_map(|(at, name, v)| {
            let (fine, wanted) = match least {
                AtLeast::Zero => (v >= 0.0, "zero or more"),
                AtLeast::AboveZero => (v > 0.0, "a positive number"),
            };
            (!(v.is_finite() && fine))
                .then(|| Problem::new(at, format!("{name} must be {wanted}, got {v}")))
        })
        .collect()
}
