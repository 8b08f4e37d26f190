//! What the controller minimises over its horizon, with exact first derivatives and
//! Gauss–Newton second derivatives (each term is a weighted square of a residual; its
//! Hessian is taken as 2·w·JᵀJ, which is positive semidefinite, so the solver's quadratic
//! models always have a minimum).
//!
//! Per step k of the horizon (state z_k after k commands, command u_k):
//! - tracking: `track·|p_k − r_k|²` (terminal step: `track_terminal`), p = (x, y);
//! - heading: `heading·|(cos θ_k, sin θ_k) − (cos φ_k, sin φ_k)|²`, φ_k the direction in which
//!   the reference moves into r_k (no term where it stands still). Without it a robot that
//!   stopped facing across its next move would stay stopped: at v = 0 turning does not move
//!   the robot, so the position terms give ω no gradient at all;
//! - effort: `effort_v·v² + effort_w·ω²`;
//! - smoothness: `smooth_v·(v − v_prev)² + smooth_w·(ω − ω_prev)²`;
//! - walls: `wall·max(0, c_wall − d(p))²`, d = signed distance to the nearest blocked square
//!   or the border;
//! - robots: `robot·max(0, c_robot − |p_k − q_k|)²` for every other robot's predicted q_k.

use super::dynamics::{Control, State};
use crate::grid::{Cell, Grid};
use nalgebra::{SMatrix, Vector2};
use serde::{Deserialize, Serialize};

/// The cost weights. Units: per m² for positions, per (m/s)² and (rad/s)² for commands.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Weights {
    /// Weight of the squared distance (m²) from the reference at steps 1 … N − 1.
    pub track: f64,
    /// Weight of the squared distance (m²) from the reference at the horizon's last step, N.
    pub track_terminal: f64,
    /// Weight of the heading's squared mismatch with the direction the reference moves in.
    pub heading: f64,
    /// Weight of the squared linear speed command v ((m/s)²).
    pub effort_v: f64,
    /// Weight of the squared turn rate command ω ((rad/s)²).
    pub effort_w: f64,
    /// Weight of the squared change of v from the previous command.
    pub smooth_v: f64,
    /// Weight of the squared change of ω from the previous command.
    pub smooth_w: f64,
    /// Weight of the squared intrusion (m²) into the wall clearance.
    pub wall: f64,
    /// Weight of the squared intrusion (m²) into another robot's clearance.
    pub robot: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            track: 1.0,
            track_terminal: 5.0,
            heading: 0.1,
            effort_v: 0.01,
            effort_w: 0.005,
            smooth_v: 0.5,
            smooth_w: 0.02,
            wall: 400.0,
            robot: 400.0,
        }
    }
}

impl Weights {
    /// Every weight that is negative or not a number, by its field name, in field order.
    pub fn invalid(&self) -> Vec<&'static str> {
        let all = [
            ("track", self.track),
            ("track_terminal", self.track_terminal),
            ("heading", self.heading),
            ("effort_v", self.effort_v),
            ("effort_w", self.effort_w),
            ("smooth_v", self.smooth_v),
            ("smooth_w", self.smooth_w),
            ("wall", self.wall),
            ("robot", self.robot),
        ];
        all.into_iter()
            .filter(|(_, w)| !(w.is_finite() && *w >= 0.0))
            .map(|(name, _)| name)
            .collect()
    }
}

/// Signed distance from a point (metres) to the walls: blocked cells are squares of side
/// `cell_size` centred on `cell·cell_size`, and everything outside the grid is wall.
#[derive(Clone, Copy, Debug)]
pub struct WallField<'a> {
    /// The map; blocked cells and everything outside it are wall.
    pub grid: &'a Grid,
    /// Side of one grid cell in metres.
    pub cell_size: f64,
}

impl WallField<'_> {
    /// The signed distance to the nearest wall square within `reach` of `p`, and its
    /// gradient (a unit vector pointing away from that wall); `None` if no wall is that close.
    /// Negative inside a wall.
    pub fn nearest(&self, p: Vector2<f64>, reach: f64) -> Option<(f64, Vector2<f64>)> {
        let s = self.cell_size;
        // Cells whose squares can touch the disk of radius `reach` around p.
        let lo = |c: f64| ((c - reach) / s + 0.5).floor() as i32;
        let hi = |c: f64| ((c + reach) / s + 0.5).floor() as i32;
        let mut best: Option<(f64, Vector2<f64>)> = None;
        for cy in lo(p.y)..=hi(p.y) {
            for cx in lo(p.x)..=hi(p.x) {
                let cell = Cell::new(cx, cy);
                if self.grid.is_free(cell) {
                    continue;
                }
                let centre = Vector2::new(cx as f64 * s, cy as f64 * s);
                let (d, g) = square_signed_distance(p - centre, s / 2.0);
                if d < reach && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, g));
                }
            }
        }
        best
    }
}

/// Signed distance from offset `q` (point minus centre) to a square of half-side `h`, with
/// its gradient.
fn square_signed_distance(q: Vector2<f64>, h: f64) -> (f64, Vector2<f64>) {
    let sign = |a: f64| if a < 0.0 { -1.0 } else { 1.0 };
    let ex = q.x.abs() - h;
    let ey = q.y.abs() - h;
    if ex > 0.0 || ey > 0.0 {
        let o = Vector2::new(ex.max(0.0), ey.max(0.0));
        let d = o.norm();
        (d, Vector2::new(sign(q.x) * o.x, sign(q.y) * o.y) / d)
    } else if ex > ey {
        (ex, Vector2::new(sign(q.x), 0.0))
    } else {
        (ey, Vector2::new(0.0, sign(q.y)))
    }
}

/// Derivatives of one stage's cost: gradient in z and u, and Gauss–Newton Hessian blocks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageDerivatives {
    /// Gradient of the cost in the state z = [x, y, heading, v_prev, ω_prev].
    pub lx: SMatrix<f64, 5, 1>,
    /// Gradient of the cost in the command u = [v, ω].
    pub lu: Vector2<f64>,
    /// Gauss–Newton Hessian block ∂²l/∂z².
    pub lxx: SMatrix<f64, 5, 5>,
    /// Gauss–Newton Hessian block ∂²l/∂u².
    pub luu: SMatrix<f64, 2, 2>,
    /// Gauss–Newton mixed block ∂²l/∂u∂z.
    pub lux: SMatrix<f64, 2, 5>,
}

/// One robot's cost over one horizon: everything the solver needs to know about the world.
#[derive(Clone, Copy, Debug)]
pub struct HorizonCost<'a> {
    /// The weights of the cost's terms.
    pub weights: &'a Weights,
    /// Signed distance to the walls, for the wall term.
    pub walls: WallField<'a>,
    /// Keep at least this far from walls (the robot's radius plus a margin), metres.
    pub wall_clearance: f64,
    /// Keep centres at least this far apart (two radii plus a margin), metres.
    pub robot_clearance: f64,
    /// `reference[k]` is where z_k should be, k = 0..=N (entry 0 is unused).
    pub reference: &'a [Vector2<f64>],
    /// Other robots' predicted positions, N + 1 per robot, one robot after another.
    pub others: &'a [Vector2<f64>],
}

impl HorizonCost<'_> {
    /// The number of steps N in the horizon (one less than the reference's points).
    pub fn horizon(&self) -> usize {
        self.reference.len() - 1
    }

    /// Cost of stage k < N: command u_k, plus the position terms of z_k for k ≥ 1 (z_0 is
    /// given, so its cost is a constant the solver need not see).
    pub fn stage(&self, k: usize, z: &State, u: &Control) -> f64 {
        let w = self.weights;
        let dv = u[0] - z[3];
        let dw = u[1] - z[4];
        let control = w.effort_v * u[0] * u[0]
            + w.effort_w * u[1] * u[1]
            + w.smooth_v * dv * dv
            + w.smooth_w * dw * dw;
        if k == 0 {
            control
        } else {
            control + self.position_cost(k, z, w.track)
        }
    }

    /// Cost of the horizon's last state z_N: its position terms with the terminal tracking weight.
    pub fn terminal(&self, z: &State) -> f64 {
        self.position_cost(self.horizon(), z, self.weights.track_terminal)
    }

    /// Writes into `d` the derivatives of stage k's cost ([`HorizonCost::stage`]) at `z`, `u`.
    pub fn stage_derivatives(&self, k: usize, z: &State, u: &Control, d: &mut StageDerivatives) {
        let w = self.weights;
        *d = StageDerivatives::default();
        let dv = u[0] - z[3];
        let dw = u[1] - z[4];
        d.lu[0] = 2.0 * (w.effort_v * u[0] + w.smooth_v * dv);
        d.lu[1] = 2.0 * (w.effort_w * u[1] + w.smooth_w * dw);
        d.lx[3] = -2.0 * w.smooth_v * dv;
        d.lx[4] = -2.0 * w.smooth_w * dw;
        d.luu[(0, 0)] = 2.0 * (w.effort_v + w.smooth_v);
        d.luu[(1, 1)] = 2.0 * (w.effort_w + w.smooth_w);
        d.lxx[(3, 3)] = 2.0 * w.smooth_v;
        d.lxx[(4, 4)] = 2.0 * w.smooth_w;
        d.lux[(0, 3)] = -2.0 * w.smooth_v;
        d.lux[(1, 4)] = -2.0 * w.smooth_w;
        if k > 0 {
            self.position_derivatives(k, z, w.track, d);
        }
    }

    /// Writes into `d` the derivatives of the terminal cost ([`HorizonCost::terminal`]) at `z`; its
    /// command blocks stay zero.
    pub fn terminal_derivatives(&self, z: &State, d: &mut StageDerivatives) {
        *d = StageDerivatives::default();
        self.position_derivatives(self.horizon(), z, self.weights.track_terminal, d);
    }

    fn position_cost(&self, k: usize, z: &State, track: f64) -> f64 {
        let p = Vector2::new(z[0], z[1]);
        let mut cost = track * (p - self.reference[k]).norm_squared();
        self.for_each_penalty(k, p, |weight, gap, _| cost += weight * gap * gap);
        if let Some(direction) = self.reference_direction(k) {
            let facing = Vector2::new(z[2].cos(), z[2].sin());
            cost += self.weights.heading * (facing - direction).norm_squared();
        }
        cost
    }

    /// The unit direction in which the reference moves from step k − 1 to step k, if it
    /// moves.
    fn reference_direction(&self, k: usize) -> Option<Vector2<f64>> {
        if k == 0 || self.weights.heading == 0.0 {
            return None;
        }
        let step = self.reference[k] - self.reference[k - 1];
        let length = step.norm();
        (length > 1e-9).then(|| step / length)
    }

    fn position_derivatives(&self, k: usize, z: &State, track: f64, d: &mut StageDerivatives) {
        let p = Vector2::new(z[0], z[1]);
        let mut grad = 2.0 * track * (p - self.reference[k]);
        let mut hess = SMatrix::<f64, 2, 2>::identity() * (2.0 * track);
        // Each penalty is weight·gap², gap = clearance − distance, ∂gap/∂p = −n.
        self.for_each_penalty(k, p, |weight, gap, n| {
            grad -= 2.0 * weight * gap * n;
            hess += 2.0 * weight * n * n.transpose();
        });
        d.lx[0] += grad.x;
        d.lx[1] += grad.y;
        if let Some(direction) = self.reference_direction(k) {
            // |f(θ) − φ|², f = (cos θ, sin θ): gradient 2·sin(θ − φ) (φ as an angle),
            // Gauss–Newton Hessian 2·|f'|² = 2.
            let (sin, cos) = z[2].sin_cos();
            let w = self.weights.heading;
            d.lx[2] += 2.0 * w * (sin * direction.x - cos * direction.y);
            d.lxx[(2, 2)] += 2.0 * w;
        }
        for r in 0..2 {
            for c in 0..2 {
                d.lxx[(r, c)] += hess[(r, c)];
            }
        }
    }

    /// Calls `f(weight, gap, n)` for every active penalty at position p of step k, where
    /// the positive gap is how far inside the clearance p is and n the unit direction in
    /// which the distance grows.
    fn for_each_penalty(
        &self,
        k: usize,
        p: Vector2<f64>,
        mut f: impl FnMut(f64, f64, Vector2<f64>),
    ) {
        let w = self.weights;
        if w.wall > 0.0 {
            if let Some((dist, n)) = self.walls.nearest(p, self.wall_clearance) {
                f(w.wall, self.wall_clearance - dist, n);
            }
        }
        if w.robot > 0.0 {
            let stride = self.reference.len();
            for other in self.others.chunks_exact(stride) {
                let diff = p - other[k];
                let dist = diff.norm();
                if dist < self.robot_clearance {
                    // Exactly on top of each other: any direction separates them.
                    let n = if dist > 1e-12 {
                        diff / dist
                    } else {
                        Vector2::x()
                    };
                    f(w.robot, self.robot_clearance - dist, n);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_grid() -> Grid {
        let mut g = Grid::new(5, 5).unwrap();
        g.set_blocked(Cell::new(2, 2), true);
        g
    }

    #[test]
    fn distance_to_a_square_its_corner_and_the_border() {
        let g = field_grid();
        let walls = WallField {
            grid: &g,
            cell_size: 1.0,
        };
        // 0.2 right of the square's right face.
        let (d, n) = walls.nearest(Vector2::new(2.7, 2.0), 0.3).unwrap();
        assert!((d - 0.2).abs() < 1e-12 && (n - Vector2::x()).norm() < 1e-12);
        // Diagonal from the top-right corner (2.5, 2.5).
        let (d, n) = walls.nearest(Vector2::new(2.6, 2.6), 0.3).unwrap();
        assert!((d - 0.02f64.sqrt()).abs() < 1e-12);
        assert!((n - Vector2::new(1.0, 1.0).normalize()).norm() < 1e-12);
        // The border is at x = -0.5.
        let (d, n) = walls.nearest(Vector2::new(-0.4, 1.0), 0.3).unwrap();
        assert!((d - 0.1).abs() < 1e-12 && (n - Vector2::x()).norm() < 1e-12);
        // Inside the square: negative, pointing out through the nearest face.
        let (d, n) = walls.nearest(Vector2::new(2.0, 2.4), 0.3).unwrap();
        assert!((d + 0.1).abs() < 1e-12 && (n - Vector2::y()).norm() < 1e-12);
        assert_eq!(walls.nearest(Vector2::new(1.0, 1.0), 0.3), None);
    }

    /// The analytic gradient of each stage (and the terminal cost) equals central
    /// differences, with every penalty active.
    #[test]
    fn stage_gradients_match_finite_differences() {
        let g = field_grid();
        let weights = Weights::default();
        // Moving up and right, so the heading term is active too.
        let reference: Vec<_> = (0..4)
            .map(|k| Vector2::new(1.0 + 0.1 * k as f64, 1.0 + 0.05 * k as f64))
            .collect();
        // One other robot near the point we test, at every step.
        let others = vec![Vector2::new(2.85, 1.9); 4];
        let cost = HorizonCost {
            weights: &weights,
            walls: WallField {
                grid: &g,
                cell_size: 1.0,
            },
            wall_clearance: 0.2,
            robot_clearance: 0.3,
            reference: &reference,
            others: &others,
        };
        let z = State::new(2.65, 1.8, 0.3, 0.1, -0.5);
        let u = Control::new(0.18, 0.9);
        let mut d = StageDerivatives::default();
        cost.stage_derivatives(2, &z, &u, &mut d);
        let h = 1e-6;
        for i in 0..5 {
            let (mut zp, mut zm) = (z, z);
            zp[i] += h;
            zm[i] -= h;
            let numeric = (cost.stage(2, &zp, &u) - cost.stage(2, &zm, &u)) / (2.0 * h);
            assert!(
                (numeric - d.lx[i]).abs() < 1e-5,
                "lx[{i}] {} vs {numeric}",
                d.lx[i]
            );
        }
        for i in 0..2 {
            let (mut up, mut um) = (u, u);
            up[i] += h;
            um[i] -= h;
            let numeric = (cost.stage(2, &z, &up) - cost.stage(2, &z, &um)) / (2.0 * h);
            assert!(
                (numeric - d.lu[i]).abs() < 1e-5,
                "lu[{i}] {} vs {numeric}",
                d.lu[i]
            );
        }
        cost.terminal_derivatives(&z, &mut d);
        for i in 0..3 {
            let (mut zp, mut zm) = (z, z);
            zp[i] += h;
            zm[i] -= h;
            let numeric = (cost.terminal(&zp) - cost.terminal(&zm)) / (2.0 * h);
            assert!((numeric - d.lx[i]).abs() < 1e-5);
        }
        // The penalties really were active (so the check covered them).
        let far = HorizonCost {
            others: &[],
            ..cost
        };
        assert!(cost.stage(2, &z, &u) > far.stage(2, &z, &u));
        assert!(far.walls.nearest(Vector2::new(z[0], z[1]), 0.2).is_some());
    }
}
