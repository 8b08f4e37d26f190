//! The horizon solver: iterative LQR with Gauss–Newton cost Hessians and box limits on the
//! commands (control-limited DDP: each step's command update solves a small box-constrained
//! quadratic program exactly, and feedback acts only on the commands not at a limit).
//!
//! Every quantity is exact: the dynamics Jacobians come from [`super::dynamics`], the cost
//! gradients from [`super::cost`]. An iteration is kept only if it lowers the cost (a
//! backtracking line search with a sufficient-decrease test), so the cost never rises
//! within a solve. The solution is warm-started from the previous one shifted by a tick, and
//! the number of iterations per solve is capped, so one control tick costs a bounded time.
//! All buffers are allocated when the solver is made; a solve allocates nothing.

use super::cost::{HorizonCost, StageDerivatives};
use super::dynamics::{step, step_with_jacobians, Control, State};
use nalgebra::{Matrix2, SMatrix};

type Gain = SMatrix<f64, 2, 5>;

/// Symmetric box limits on the commands: |v| ≤ max_linear, |ω| ≤ max_angular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest |v| the solver may command (m/s).
    pub max_linear: f64,
    /// Largest |ω| the solver may command (rad/s).
    pub max_angular: f64,
}

impl Limits {
    fn clamp(&self, u: Control) -> Control {
        Control::new(
            u[0].clamp(-self.max_linear, self.max_linear),
            u[1].clamp(-self.max_angular, self.max_angular),
        )
    }
}

/// What one solve did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveSummary {
    /// Iterations tried (accepted or not), at most the cap.
    pub iterations: usize,
    /// The horizon cost at the solution kept.
    pub cost: f64,
}

/// Smallest and largest Levenberg–Marquardt damping on the command Hessian.
const MIN_DAMPING: f64 = 1e-6;
const MAX_DAMPING: f64 = 1e8;
/// Step lengths tried by the line search, halving.
const LINE_SEARCH_STEPS: usize = 10;
/// Fraction of the predicted decrease a step must achieve.
const SUFFICIENT_DECREASE: f64 = 1e-4;
/// A solve stops when an iteration improves the cost by less than this, relative.
const RELATIVE_TOLERANCE: f64 = 1e-7;

/// One robot's horizon solver, holding its last solution to warm-start the next tick.
pub struct Solver {
    dt: f64,
    limits: Limits,
    max_iterations: usize,
    damping: f64,
    controls: Vec<Control>,
    states: Vec<State>,
    trial_controls: Vec<Control>,
    trial_states: Vec<State>,
    feedforward: Vec<Control>,
    feedback: Vec<Gain>,
    cost_history: Vec<f64>,
}

impl Solver {
    /// A solver for `horizon` steps of `dt` seconds, starting from standstill.
    pub fn new(horizon: usize, dt: f64, limits: Limits, max_iterations: usize) -> Solver {
        Solver {
            dt,
            limits,
            max_iterations,
            damping: MIN_DAMPING,
            controls: vec![Control::zeros(); horizon],
            states: vec![State::zeros(); horizon + 1],
            trial_controls: vec![Control::zeros(); horizon],
            trial_states: vec![State::zeros(); horizon + 1],
            feedforward: vec![Control::zeros(); horizon],
            feedback: vec![Gain::zeros(); horizon],
            cost_history: Vec::with_capacity(max_iterations + 1),
        }
    }

    /// The number of steps N in the horizon.
    pub fn horizon(&self) -> usize {
        self.controls.len()
    }

    /// The current command sequence (the first one is what the robot should do now).
    pub fn controls(&self) -> &[Control] {
        &self.controls
    }

    /// The predicted states z_0..=z_N of the last solve.
    pub fn states(&self) -> &[State] {
        &self.states
    }

    /// The cost before the last solve and after each accepted iteration of it.
    pub fn cost_history(&self) -> &[f64] {
        &self.cost_history
    }

    /// Warm start for the next tick: the plan from one tick later, last command held.
    pub fn shift(&mut self) {
        if self.controls.len() > 1 {
            self.controls.rotate_left(1);
            let n = self.controls.len();
            self.controls[n - 1] = self.controls[n - 2];
        }
    }

    /// Improves the command sequence from `z0` for `cost` (whose horizon must equal the
    /// solver's), at most `max_iterations` iterations.
    pub fn solve(&mut self, z0: &State, cost: &HorizonCost) -> SolveSummary {
        debug_assert_eq!(cost.horizon(), self.horizon());
        for u in &mut self.controls {
            *u = self.limits.clamp(*u);
        }
        let mut current = rollout(z0, &self.controls, &mut self.states, cost, self.dt);
        self.cost_history.clear();
        self.cost_history.push(current);
        self.damping = MIN_DAMPING;
        let mut iterations = 0;
        while iterations < self.max_iterations {
            iterations += 1;
            let (slope, curvature) = self.backward_pass(cost);
            let mut accepted = None;
            let mut alpha = 1.0;
            for _ in 0..LINE_SEARCH_STEPS {
                let trial = self.forward_pass(z0, cost, alpha);
                let predicted = -(alpha * slope + 0.5 * alpha * alpha * curvature);
                if trial < current && current - trial >= SUFFICIENT_DECREASE * predicted.max(0.0) {
                    accepted = Some(trial);
                    break;
                }
                alpha /= 2.0;
            }
            match accepted {
                Some(trial) => {
                    std::mem::swap(&mut self.controls, &mut self.trial_controls);
                    std::mem::swap(&mut self.states, &mut self.trial_states);
                    let improvement = current - trial;
                    current = trial;
                    self.cost_history.push(current);
                    self.damping = (self.damping / 4.0).max(MIN_DAMPING);
                    if improvement < RELATIVE_TOLERANCE * current.max(1.0) {
                        break;
                    }
                }
                None => {
                    // The quadratic model was not trusted enough: damp it and retry.
                    self.damping *= 10.0;
                    if self.damping > MAX_DAMPING {
                        break;
                    }
                }
            }
        }
        SolveSummary {
            iterations,
            cost: current,
        }
    }

    /// Computes the feedforward and feedback gains around the current trajectory; returns
    /// the predicted change of cost for a full step as (linear, quadratic) coefficients.
    fn backward_pass(&mut self, cost: &HorizonCost) -> (f64, f64) {
        let n = self.horizon();
        let mut d = StageDerivatives::default();
        cost.terminal_derivatives(&self.states[n], &mut d);
        let mut vx = d.lx;
        let mut vxx = d.lxx;
        let (mut slope, mut curvature) = (0.0, 0.0);
        for k in (0..n).rev() {
            let (z, u) = (&self.states[k], &self.controls[k]);
            let (_, a, b) = step_with_jacobians(z, u, self.dt);
            cost.stage_derivatives(k, z, u, &mut d);
            let qx = d.lx + a.transpose() * vx;
            let qu = d.lu + b.transpose() * vx;
            let vxx_b = vxx * b;
            let qxx = d.lxx + a.transpose() * vxx * a;
            let quu = d.luu + b.transpose() * vxx_b;
            let qux = d.lux + vxx_b.transpose() * a;
            let damped = quu + Matrix2::identity() * self.damping;
            let lower = Control::new(-self.limits.max_linear, -self.limits.max_angular) - u;
            let upper = Control::new(self.limits.max_linear, self.limits.max_angular) - u;
            let (kff, free) = box_qp(&damped, &qu, &lower, &upper);
            let gain = match free {
                [true, true] => -(damped.try_inverse().unwrap_or_else(Matrix2::zeros)) * qux,
                [true, false] => {
                    let mut g = Gain::zeros();
                    g.set_row(0, &(-qux.row(0) / damped[(0, 0)]));
                    g
                }
                [false, true] => {
                    let mut g = Gain::zeros();
                    g.set_row(1, &(-qux.row(1) / damped[(1, 1)]));
                    g
                }
                [false, false] => Gain::zeros(),
            };
            vx = qx + gain.transpose() * (quu * kff + qu) + qux.transpose() * kff;
            let cross = gain.transpose() * qux;
            vxx = qxx + gain.transpose() * quu * gain + cross + cross.transpose();
            vxx = (vxx + vxx.transpose()) * 0.5;
            slope += kff.dot(&qu);
            curvature += kff.dot(&(quu * kff));
            self.feedforward[k] = kff;
            self.feedback[k] = gain;
        }
        (slope, curvature)
    }

    /// Rolls out the updated commands with step length `alpha` into the trial buffers and
    /// returns their cost.
    fn forward_pass(&mut self, z0: &State, cost: &HorizonCost, alpha: f64) -> f64 {
        self.trial_states[0] = *z0;
        let mut total = 0.0;
        for k in 0..self.horizon() {
            let deviation = self.trial_states[k] - self.states[k];
            let u = self.controls[k] + alpha * self.feedforward[k] + self.feedback[k] * deviation;
            let u = self.limits.clamp(u);
            self.trial_controls[k] = u;
            total += cost.stage(k, &self.trial_states[k], &u);
            self.trial_states[k + 1] = step(&self.trial_states[k], &u, self.dt);
        }
        total + cost.terminal(&self.trial_states[self.horizon()])
    }
}

/// Simulates `controls` from `z0` into `states` and returns the total cost.
fn rollout(
    z0: &State,
    controls: &[Control],
    states: &mut [State],
    cost: &HorizonCost,
    dt: f64,
) -> f64 {
    states[0] = *z0;
    let mut total = 0.0;
    for (k, u) in controls.iter().enumerate() {
        total += cost.stage(k, &states[k], u);
        states[k + 1] = step(&states[k], u, dt);
    }
    total + cost.terminal(&states[controls.len()])
}

/// Minimises ½ xᵀHx + gᵀx over lower ≤ x ≤ upper for a positive definite 2 × 2 H, exactly:
/// the unconstrained minimum if it is inside the box, else the best of the four edges (on
/// each edge the minimum is the clamped one-dimensional minimum). Also says which
/// components are strictly inside their bounds.
fn box_qp(h: &Matrix2<f64>, g: &Control, lower: &Control, upper: &Control) -> (Control, [bool; 2]) {
    let inside = |x: &Control, i: usize| lower[i] < x[i] && x[i] < upper[i];
    if let Some(inv) = h.try_inverse() {
        let x = -(inv * g);
        if (0..2).all(|i| lower[i] <= x[i] && x[i] <= upper[i]) {
            return (x, [inside(&x, 0), inside(&x, 1)]);
        }
    }
    let objective = |x: &Control| 0.5 * x.dot(&(h * x)) + g.dot(x);
    let mut best = (Control::zeros(), [false, false], f64::INFINITY);
    for fixed in 0..2 {
        let other = 1 - fixed;
        for bound in [lower[fixed], upper[fixed]] {
            let mut x = Control::zeros();
            x[fixed] = bound;
            x[other] = if h[(other, other)] > 0.0 {
                (-(g[other] + h[(other, fixed)] * bound) / h[(other, other)])
                    .clamp(lower[other], upper[other])
            } else {
                0.0f64.clamp(lower[other], upper[other])
            };
            let value = objective(&x);
            if value < best.2 {
                let mut free = [false, false];
                free[other] = inside(&x, other);
                best = (x, free, value);
            }
        }
    }
    (best.0, best.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, Grid};
    use crate::nmpc::cost::{WallField, Weights};
    use nalgebra::Vector2;

    fn corridor() -> Grid {
        let mut g = Grid::new(6, 3).unwrap();
        for x in 0..6 {
            if x != 3 {
                g.set_blocked(Cell::new(x, 2), true);
            }
        }
        g
    }

    /// ∂J/∂u_k by the adjoint method from the exact stage derivatives and Jacobians.
    fn adjoint_gradient(
        z0: &State,
        controls: &[Control],
        cost: &HorizonCost,
        dt: f64,
    ) -> Vec<Control> {
        let n = controls.len();
        let mut states = vec![*z0; n + 1];
        for k in 0..n {
            states[k + 1] = step(&states[k], &controls[k], dt);
        }
        let mut d = StageDerivatives::default();
        cost.terminal_derivatives(&states[n], &mut d);
        let mut lambda = d.lx;
        let mut grad = vec![Control::zeros(); n];
        for k in (0..n).rev() {
            let (_, a, b) = step_with_jacobians(&states[k], &controls[k], dt);
            cost.stage_derivatives(k, &states[k], &controls[k], &mut d);
            grad[k] = d.lu + b.transpose() * lambda;
            lambda = d.lx + a.transpose() * lambda;
        }
        grad
    }

    fn total_cost(z0: &State, controls: &[Control], cost: &HorizonCost, dt: f64) -> f64 {
        let mut states = vec![*z0; controls.len() + 1];
        rollout(z0, controls, &mut states, cost, dt)
    }

    fn setup(n: usize) -> (Grid, Weights, Vec<Vector2<f64>>, Vec<Vector2<f64>>) {
        // A reference that runs into the corridor's wall, and another robot in the way, so
        // every term is active somewhere along the horizon.
        let reference = (0..=n)
            .map(|k| Vector2::new(0.5 + 0.05 * k as f64, 1.0 + 0.04 * k as f64))
            .collect();
        let others = (0..=n)
            .map(|k| Vector2::new(1.2 - 0.01 * k as f64, 1.3))
            .collect();
        (corridor(), Weights::default(), reference, others)
    }

    #[test]
    fn gradient_through_the_rollout_matches_finite_differences() {
        let n = 20;
        let dt = 0.1;
        let (grid, weights, reference, others) = setup(n);
        let cost = HorizonCost {
            weights: &weights,
            walls: WallField {
                grid: &grid,
                cell_size: 1.0,
            },
            wall_clearance: 0.2,
            robot_clearance: 0.3,
            reference: &reference,
            others: &others,
        };
        let z0 = State::new(0.5, 1.0, 0.6, 0.05, 0.0);
        let controls: Vec<Control> = (0..n)
            .map(|k| Control::new(0.2 - 0.004 * k as f64, 0.8 * (k as f64 * 0.4).sin()))
            .collect();
        let exact = adjoint_gradient(&z0, &controls, &cost, dt);
        let h = 1e-6;
        for k in 0..n {
            for i in 0..2 {
                let mut plus = controls.clone();
                let mut minus = controls.clone();
                plus[k][i] += h;
                minus[k][i] -= h;
                let numeric = (total_cost(&z0, &plus, &cost, dt)
                    - total_cost(&z0, &minus, &cost, dt))
                    / (2.0 * h);
                let scale = numeric.abs().max(1.0);
                assert!(
                    (numeric - exact[k][i]).abs() < 1e-5 * scale,
                    "dJ/du[{k}][{i}]: exact {} vs numeric {numeric}",
                    exact[k][i]
                );
            }
        }
        // The walls and the other robot both contributed.
        let free = HorizonCost {
            others: &[],
            wall_clearance: 0.0,
            ..cost
        };
        assert!(total_cost(&z0, &controls, &cost, dt) > total_cost(&z0, &controls, &free, dt));
    }

    #[test]
    fn solving_never_raises_the_cost_and_reaches_a_constrained_stationary_point() {
        let n = 20;
        let dt = 0.1;
        let (grid, weights, reference, others) = setup(n);
        let cost = HorizonCost {
            weights: &weights,
            walls: WallField {
                grid: &grid,
                cell_size: 1.0,
            },
            wall_clearance: 0.2,
            robot_clearance: 0.3,
            reference: &reference,
            others: &others,
        };
        let limits = Limits {
            max_linear: 0.22,
            max_angular: 2.84,
        };
        let z0 = State::new(0.5, 1.0, 0.0, 0.0, 0.0);
        let mut solver = Solver::new(n, dt, limits, 200);
        let summary = solver.solve(&z0, &cost);
        let history = solver.cost_history();
        assert!(history.len() > 2, "{history:?}");
        assert!(history.windows(2).all(|w| w[1] < w[0]), "{history:?}");
        assert_eq!(summary.cost, *history.last().unwrap());
        // First-order optimality with bounds: each gradient component is ~0 unless its
        // command sits at a limit and the gradient pushes outward.
        let grad = adjoint_gradient(&z0, solver.controls(), &cost, dt);
        let bound = [limits.max_linear, limits.max_angular];
        for (k, (g, u)) in grad.iter().zip(solver.controls()).enumerate() {
            for i in 0..2 {
                let at_upper = u[i] >= bound[i] - 1e-9 && g[i] <= 0.0;
                let at_lower = u[i] <= -bound[i] + 1e-9 && g[i] >= 0.0;
                assert!(
                    at_upper || at_lower || g[i].abs() < 1e-3,
                    "step {k} component {i}: gradient {} at u = {}",
                    g[i],
                    u[i]
                );
            }
            assert!(u[0].abs() <= bound[0] && u[1].abs() <= bound[1]);
        }
    }

    #[test]
    fn box_qp_is_exact_on_edges_and_corners() {
        let h = Matrix2::new(2.0, 0.5, 0.5, 1.0);
        let g = Control::new(-10.0, 0.2);
        let (lo, hi) = (Control::new(-1.0, -1.0), Control::new(1.0, 1.0));
        let (x, free) = box_qp(&h, &g, &lo, &hi);
        // Brute force over a fine grid of the box.
        let objective = |x: &Control| 0.5 * x.dot(&(h * x)) + g.dot(x);
        let mut best = f64::INFINITY;
        for i in 0..=400 {
            for j in 0..=400 {
                let p = Control::new(-1.0 + i as f64 / 200.0, -1.0 + j as f64 / 200.0);
                best = best.min(objective(&p));
            }
        }
        assert!(objective(&x) <= best + 1e-12);
        assert_eq!(x[0], 1.0);
        assert_eq!(free, [false, true]);
    }
}
