//! The prediction model the solver differentiates: the unicycle over one step `dt`, with the
//! previous command carried in the state so that smoothness (the change of command between
//! ticks) is an ordinary stage cost.
//!
//! State `z = [x, y, heading, v_prev, ω_prev]`, control `u = [v, ω]`. The motion is the exact
//! arc for constant (v, ω): the chord has length `v·dt·sinc(ω·dt/2)` and points along the
//! mid-step heading `heading + ω·dt/2`. Written this way the arc has no division by ω, so the
//! step and its Jacobians are smooth everywhere, straight lines included.

use nalgebra::{SMatrix, SVector, Vector2};

/// The model's state `[x, y, heading, v_prev, ω_prev]` (m, m, rad, m/s, rad/s).
pub type State = SVector<f64, 5>;
/// The command `[v, ω]` (m/s, rad/s) held over one step.
pub type Control = Vector2<f64>;
/// ∂z'/∂z.
pub type StateJacobian = SMatrix<f64, 5, 5>;
/// ∂z'/∂u.
pub type ControlJacobian = SMatrix<f64, 5, 2>;

/// Below this |a| the series of sinc is used: the quotient loses digits near 0.
const SERIES_BELOW: f64 = 1e-3;

/// sin(a)/a and its derivative.
fn sinc_and_slope(a: f64) -> (f64, f64) {
    if a.abs() < SERIES_BELOW {
        let a2 = a * a;
        (1.0 - a2 / 6.0 + a2 * a2 / 120.0, -a / 3.0 + a * a2 / 30.0)
    } else {
        let (s, c) = a.sin_cos();
        (s / a, (a * c - s) / (a * a))
    }
}

/// The state after applying `u` for `dt` seconds.
pub fn step(z: &State, u: &Control, dt: f64) -> State {
    let (v, w) = (u[0], u[1]);
    let half_turn = w * dt / 2.0;
    let (sinc, _) = sinc_and_slope(half_turn);
    let chord = v * dt * sinc;
    let (s, c) = (z[2] + half_turn).sin_cos();
    State::new(z[0] + chord * c, z[1] + chord * s, z[2] + w * dt, v, w)
}

/// The next state and the Jacobians of [`step`] with respect to state and control.
pub fn step_with_jacobians(
    z: &State,
    u: &Control,
    dt: f64,
) -> (State, StateJacobian, ControlJacobian) {
    let (v, w) = (u[0], u[1]);
    let half_turn = w * dt / 2.0;
    let (sinc, sinc_slope) = sinc_and_slope(half_turn);
    let chord = v * dt * sinc;
    let (s, c) = (z[2] + half_turn).sin_cos();
    let next = State::new(z[0] + chord * c, z[1] + chord * s, z[2] + w * dt, v, w);

    let mut a = StateJacobian::zeros();
    a[(0, 0)] = 1.0;
    a[(1, 1)] = 1.0;
    a[(2, 2)] = 1.0;
    a[(0, 2)] = -chord * s;
    a[(1, 2)] = chord * c;

    // d chord / dω = v·dt·sinc'(a)·dt/2; the mid-step heading moves by dt/2 per unit ω.
    let dchord_dw = v * dt * sinc_slope * dt / 2.0;
    let mut b = ControlJacobian::zeros();
    b[(0, 0)] = dt * sinc * c;
    b[(1, 0)] = dt * sinc * s;
    b[(0, 1)] = dchord_dw * c - chord * s * dt / 2.0;
    b[(1, 1)] = dchord_dw * s + chord * c * dt / 2.0;
    b[(2, 1)] = dt;
    b[(3, 0)] = 1.0;
    b[(4, 1)] = 1.0;
    (next, a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of `step`, one column per perturbed input.
    fn numeric_jacobians(z: &State, u: &Control, dt: f64) -> (StateJacobian, ControlJacobian) {
        let h = 1e-6;
        let mut a = StateJacobian::zeros();
        for i in 0..5 {
            let mut zp = *z;
            let mut zm = *z;
            zp[i] += h;
            zm[i] -= h;
            a.set_column(i, &((step(&zp, u, dt) - step(&zm, u, dt)) / (2.0 * h)));
        }
        let mut b = ControlJacobian::zeros();
        for i in 0..2 {
            let mut up = *u;
            let mut um = *u;
            up[i] += h;
            um[i] -= h;
            b.set_column(i, &((step(z, &up, dt) - step(z, &um, dt)) / (2.0 * h)));
        }
        (a, b)
    }

    #[test]
    fn jacobians_match_finite_differences_turning_and_straight() {
        let z = State::new(1.0, -2.0, 0.7, 0.1, -0.3);
        for u in [
            Control::new(0.2, 1.5),
            Control::new(-0.1, -2.8),
            Control::new(0.22, 0.0),
            Control::new(0.15, 1e-4),
        ] {
            let (next, a, b) = step_with_jacobians(&z, &u, 0.1);
            assert_eq!(next, step(&z, &u, 0.1));
            let (na, nb) = numeric_jacobians(&z, &u, 0.1);
            assert!((a - na).abs().max() < 1e-8, "A {a} vs {na}");
            assert!((b - nb).abs().max() < 1e-8, "B {b} vs {nb}");
        }
    }

    /// The prediction is the plant: the same motion as the rollout's robot model.
    #[test]
    fn prediction_equals_the_robot_model() {
        use crate::robot::model::{wrap_angle, Pose, RobotModel, Twist};
        let model = RobotModel::default();
        let pose = Pose {
            x: 2.0,
            y: 3.0,
            heading: -2.9,
        };
        for (v, w) in [(0.22, 2.84), (0.1, 0.0), (-0.15, -1.3), (0.2, 1e-7)] {
            let moved = model.advance(
                pose,
                Twist {
                    linear: v,
                    angular: w,
                },
                0.1,
            );
            let z = step(
                &State::new(pose.x, pose.y, pose.heading, 0.0, 0.0),
                &Control::new(v, w),
                0.1,
            );
            // The model divides by ω on arcs, which costs it digits when ω is tiny.
            let gap = (moved.x - z[0]).hypot(moved.y - z[1]);
            assert!(gap < 1e-9, "v {v} ω {w}: {gap}");
            assert!((moved.heading - wrap_angle(z[2])).abs() < 1e-12);
        }
    }

    #[test]
    fn a_quarter_circle_ends_where_geometry_says() {
        // Radius v/ω = 0.2 m, turning left from heading +y through π/2: ends 0.2 m left and
        // 0.2 m up of the start, whatever the number of steps.
        let quarter = std::f64::consts::FRAC_PI_2;
        let steps = 7;
        let dt = quarter / steps as f64;
        let mut z = State::new(1.0, 2.0, quarter, 0.0, 0.0);
        for _ in 0..steps {
            z = step(&z, &Control::new(0.2, 1.0), dt);
        }
        assert!(
            (z[0] - 0.8).abs() < 1e-12 && (z[1] - 2.2).abs() < 1e-12,
            "{z}"
        );
    }
}
