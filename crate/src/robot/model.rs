//! The robot: a differential-drive (unicycle) body with the TurtleBot3 Burger's limits, and
//! the exact motion over one fixed control tick.
//!
//! Units are metres, seconds and radians throughout; the plan's cell coordinates become
//! metres through [`crate::robot::collision::World::cell_size_m`].

use serde::{Deserialize, Serialize};

/// Where a robot is and which way it faces (radians, counter-clockwise from +x).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position to the right, in metres.
    pub x: f64,
    /// Position upwards, in metres.
    pub y: f64,
    /// Heading in radians, counter-clockwise from +x, kept in [-π, π].
    pub heading: f64,
}

/// A body velocity command: forward speed (m/s) and turn rate (rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Forward speed (m/s); negative drives backwards.
    pub linear: f64,
    /// Turn rate (rad/s), counter-clockwise positive.
    pub angular: f64,
}

/// The robot's physical description. Defaults are the TurtleBot3 Burger's datasheet values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotModel {
    /// Distance between the wheels (m); converts a twist into wheel speeds.
    pub wheel_separation_m: f64,
    /// Fastest forward or backward speed the firmware accepts (m/s).
    pub max_linear: f64,
    /// Fastest turn rate the firmware accepts (rad/s).
    pub max_angular: f64,
    /// Radius of the disk that contains the robot's footprint (m).
    pub radius_m: f64,
    /// How fast the wheels' grip lets the body change its twist; `None` for a robot taken to
    /// follow its commands within one tick.
    pub grip: Option<Grip>,
}

/// The fastest change of forward speed (m/s²) and of turn rate (rad/s²) the wheels can
/// push the body to. Both come from the same friction at the wheels' contacts, so together
/// they bound an ellipse: a robot braking hard turns slowly, as a kobuki in PyBullet does
/// when it swings round from full speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grip {
    /// Fastest change of forward speed (m/s²).
    pub linear_accel: f64,
    /// Fastest change of turn rate (rad/s²).
    pub angular_accel: f64,
}

impl Default for RobotModel {
    fn default() -> Self {
        RobotModel {
            wheel_separation_m: 0.160,
            max_linear: 0.22,
            max_angular: 2.84,
            radius_m: 0.105,
            grip: None,
        }
    }
}

impl RobotModel {
    /// What the robot actually does with a command: each component clamped to the body
    /// limits, as the TurtleBot3 firmware does before it drives the wheels.
    pub fn saturate(&self, command: Twist) -> Twist {
        Twist {
            linear: clamp_finite(command.linear, self.max_linear),
            angular: clamp_finite(command.angular, self.max_angular),
        }
    }

    /// The twist the body reaches over one tick of `dt` when the wheels ask for `wanted`
    /// while it moves at `current`: all of it if the grip allows, else as far toward it as
    /// the friction ellipse lets, keeping the direction of the change.
    pub fn accelerate(&self, current: Twist, wanted: Twist, dt: f64) -> Twist {
        let Some(grip) = self.grip else {
            return wanted;
        };
        let (dv, dw) = (
            wanted.linear - current.linear,
            wanted.angular - current.angular,
        );
        let need = (dv / (grip.linear_accel * dt)).hypot(dw / (grip.angular_accel * dt));
        if need <= 1.0 {
            return wanted;
        }
        Twist {
            linear: current.linear + dv / need,
            angular: current.angular + dw / need,
        }
    }

    /// Left and right wheel rim speeds (m/s) for a twist, for plots and checks.
    pub fn wheel_speeds(&self, twist: Twist) -> (f64, f64) {
        let half = twist.angular * self.wheel_separation_m / 2.0;
        (twist.linear - half, twist.linear + half)
    }

    /// The pose after driving `twist` (already saturated) for `dt` seconds. Integrated
    /// exactly along the arc, so the result does not depend on the tick length.
    pub fn advance(&self, pose: Pose, twist: Twist, dt: f64) -> Pose {
        let Twist {
            linear: v,
            angular: w,
        } = twist;
        let turn = w * dt;
        let (x, y) = if turn.abs() < 1e-9 {
            // Straight (or nearly): the arc formula divides by ω; use its limit.
            let mid = pose.heading + turn / 2.0;
            (pose.x + v * dt * mid.cos(), pose.y + v * dt * mid.sin())
        } else {
            let r = v / w;
            let h1 = pose.heading + turn;
            (
                pose.x + r * (h1.sin() - pose.heading.sin()),
                pose.y - r * (h1.cos() - pose.heading.cos()),
            )
        };
        Pose {
            x,
            y,
            heading: wrap_angle(pose.heading + turn),
        }
    }
}

/// Clamps to [-limit, limit]; a NaN command (a broken gain) becomes "stop".
fn clamp_finite(value: f64, limit: f64) -> f64 {
    if value.is_nan() {
        0.0
    } else {
        value.clamp(-limit, limit)
    }
}

/// An angle wrapped to [-π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let mut w = (a + PI).rem_euclid(TAU) - PI;
    // rem_euclid maps π to -π; keep +π for an input of exactly π, as atan2 would.
    if w == -PI && a > 0.0 {
        w = PI;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn commands_are_clamped_to_the_burger_limits() {
        let m = RobotModel::default();
        let t = m.saturate(Twist {
            linear: 1.0,
            angular: -10.0,
        });
        assert_eq!(t.linear, 0.22);
        assert_eq!(t.angular, -2.84);
        let stop = m.saturate(Twist {
            linear: f64::NAN,
            angular: 0.5,
        });
        assert_eq!(stop.linear, 0.0);
        let (left, right) = m.wheel_speeds(Twist {
            linear: 0.1,
            angular: 1.0,
        });
        assert!((left - 0.02).abs() < 1e-12 && (right - 0.18).abs() < 1e-12);
    }

    #[test]
    fn grip_bounds_the_change_of_twist_by_an_ellipse() {
        let kinematic = RobotModel::default();
        let rest = Twist::default();
        let full = Twist {
            linear: 0.7,
            angular: 0.0,
        };
        assert_eq!(kinematic.accelerate(rest, full, 0.01), full);
        let m = RobotModel {
            grip: Some(Grip {
                linear_accel: 8.0,
                angular_accel: 20.0,
            }),
            ..RobotModel::default()
        };
        // Straight from rest: 8 m/s² for 0.01 s.
        let t = m.accelerate(rest, full, 0.01);
        assert!((t.linear - 0.08).abs() < 1e-12 && t.angular == 0.0, "{t:?}");
        // A small change within the grip is reached at once.
        let near = Twist {
            linear: 0.05,
            angular: 0.1,
        };
        assert_eq!(m.accelerate(rest, near, 0.01), near);
        // Braking and turning at once share the ellipse: the change keeps its direction
        // and lies on the ellipse's edge.
        let swing = Twist {
            linear: -0.7,
            angular: 3.0,
        };
        let t = m.accelerate(full, swing, 0.01);
        let (dv, dw) = (t.linear - 0.7, t.angular);
        assert!(((dv / 0.08).hypot(dw / 0.2) - 1.0).abs() < 1e-12, "{t:?}");
        assert!((dw / dv - 3.0 / -1.4).abs() < 1e-12, "{t:?}");
    }

    #[test]
    fn straight_and_arc_motion_are_exact() {
        let m = RobotModel::default();
        let p0 = Pose {
            x: 1.0,
            y: 2.0,
            heading: PI / 2.0,
        };
        let straight = m.advance(
            p0,
            Twist {
                linear: 0.2,
                angular: 0.0,
            },
            2.0,
        );
        assert!((straight.x - 1.0).abs() < 1e-12 && (straight.y - 2.4).abs() < 1e-12);
        // A quarter circle of radius 0.2 m turning left from +y ends 0.2 m to the left.
        let quarter = PI / 2.0;
        let arc = m.advance(
            p0,
            Twist {
                linear: 0.2,
                angular: 1.0,
            },
            quarter,
        );
        assert!((arc.x - 0.8).abs() < 1e-12, "{arc:?}");
        assert!((arc.y - 2.2).abs() < 1e-12, "{arc:?}");
        assert!((arc.heading - PI).abs() < 1e-12);
    }

    #[test]
    fn angles_wrap_into_minus_pi_to_pi() {
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(-3.0 * PI / 2.0) - PI / 2.0).abs() < 1e-12);
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(7.0 * PI) - PI).abs() < 1e-9);
    }
}
