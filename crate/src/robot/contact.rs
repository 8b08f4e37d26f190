//! Contacts simulated: after every robot has driven its tick, disks that entered a wall or
//! each other are pushed back out, so a robot that hits a wall slides along it or jams, and
//! a robot that runs into another shoves it. A collision therefore changes what happens next,
//! and a robot pinned against a cube never reaches its goal ("did not finish").
//!
//! The step is exact and analytic rather than a general rigid-body engine: every body is a
//! disk (the robots) or an axis-aligned box (blocked cells, the border), so the deepest
//! contact of a disk has a closed form. Each pass moves every overlapping disk out along the
//! contact normal by its penetration (robot pairs share it half and half), and Coulomb
//! friction takes up to `friction × penetration` of the motion along the wall: a robot that
//! drives into a wall steeper than atan(1 / friction) from its surface sticks, a glancing
//! one slides. A few passes settle the corners where two contacts meet.
//!
//! Robots whose wheels are force-limited velocity motors (PyBullet's `setJointMotorControl2(…,
//! VELOCITY_CONTROL, force = 1)`) cannot always turn while pressed against a wall: see
//! [`pinned`].

use crate::grid::Cell;
use crate::robot::collision::{ceil_to_i64, dist, floor_to_i64, Point, WallClearance, World};
use crate::robot::model::{RobotModel, Twist};

/// Passes over all contacts per tick; two walls and a robot at once settle in three.
const PASSES: usize = 4;

/// Pushes every robot at `to` (having moved from `from` this tick) out of the walls (none if
/// `walls` is `None`) and out of each other. `radius_m` is the disks' radius; `friction` the
/// Coulomb coefficient between a robot and a wall. `pressed[i]` is set to the normal (out of
/// the wall) of the last wall robot `i` was pushed out of this tick, `None` if it touched none.
/// Walls are not searched for robot `i` where `clear[i]` vouches it is farther than its
/// radius from them (`clear` may be empty).
pub fn resolve(
    walls: Option<&World>,
    radius_m: f64,
    friction: f64,
    from: &[Point],
    to: &mut [Point],
    pressed: &mut [Option<Point>],
    clear: &[WallClearance],
) {
    pressed.fill(None);
    for _ in 0..PASSES {
        let mut moved = false;
        for (i, p) in to.iter_mut().enumerate() {
            let Some(world) = walls else { break };
            if clear.get(i).is_some_and(|c| c.clears(*p, radius_m)) {
                continue;
            }
            if let Some((normal, depth)) = deepest_wall_contact(world, *p, radius_m) {
                *p = push_with_friction(from[i], *p, normal, depth, friction);
                pressed[i] = Some(normal);
                moved = true;
            }
        }
        for i in 0..to.len() {
            for j in i + 1..to.len() {
                let (a, b) = (to[i], to[j]);
                let gap = dist(a, b);
                let depth = 2.0 * radius_m - gap;
                if depth <= 0.0 {
                    continue;
                }
                // Coincident centres have no normal; pick +x so the two still separate.
                let n = if gap > 1e-12 {
                    ((b.0 - a.0) / gap, (b.1 - a.1) / gap)
                } else {
                    (1.0, 0.0)
                };
                let half = depth / 2.0;
                to[i] = (a.0 - n.0 * half, a.1 - n.1 * half);
                to[j] = (b.0 + n.0 * half, b.1 + n.1 * half);
                moved = true;
            }
        }
        if !moved {
            return;
        }
    }
}

/// Whether a robot pressed against a wall (unit `normal` out of it) is pinned there by the
/// `twist` its follower commands, when each wheel is a velocity motor with a force limit
/// and the wheels grip the floor sideways, as PyBullet's kobuki does
/// (`setJointMotorControl2(…, VELOCITY_CONTROL, force = 1)`).
///
/// Pushing into the wall, the wheels cannot reach their target speeds, so each motor
/// saturates at its force limit in the direction of its target; the two limits are equal,
/// so the forces are `F·sign(target)`. Without turning, a robot whose wheels do not slip
/// sideways can only move along its heading, which the wall blocks; to turn it needs more
/// yaw torque, `|F_r − F_l|·track/2`, than the wall's friction on its rim resists,
/// `μ·N·radius` with `N` the wheels' push along the normal. Both wheels driving forward —
/// the usual case: the law's forward term dominates unless the heading error is large —
/// push with equal forces, all into the wall and no torque: the robot stays pinned facing
/// the wall, and keeps being pinned while its follower keeps commanding the same. One
/// wheel reversed or stopped gives torque, and the robot turns off as a kinematic one would.
/// The force limit itself cancels out; only the signs, the track, the radius and the
/// friction enter.
pub fn pinned(
    twist: Twist,
    heading: f64,
    normal: Point,
    model: &RobotModel,
    friction: f64,
) -> bool {
    let facing = heading.cos() * normal.0 + heading.sin() * normal.1;
    let (left, right) = model.wheel_speeds(twist);
    let (f_left, f_right) = (sign(left), sign(right));
    // The wheels push along the heading; the wall takes the share along its normal
    // (facing < 0 is facing the wall).
    let pressing = -(f_left + f_right) * facing;
    if pressing <= 0.0 {
        return false;
    }
    let torque = (f_right - f_left).abs() * model.wheel_separation_m / 2.0;
    torque <= friction * pressing * model.radius_m
}

fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The move out of a wall by `depth` along `normal`, with the motion along the wall (since
/// `from`) cut by up to `friction × depth`.
fn push_with_friction(from: Point, p: Point, normal: Point, depth: f64, friction: f64) -> Point {
    let out = (p.0 + normal.0 * depth, p.1 + normal.1 * depth);
    let motion = (out.0 - from.0, out.1 - from.1);
    let along = motion.0 * normal.0 + motion.1 * normal.1;
    let tangent = (motion.0 - along * normal.0, motion.1 - along * normal.1);
    let slide = dist(tangent, (0.0, 0.0));
    if slide == 0.0 {
        return out;
    }
    let kept = (slide - friction * depth).max(0.0) / slide;
    (
        out.0 - tangent.0 * (1.0 - kept),
        out.1 - tangent.1 * (1.0 - kept),
    )
}

/// The deepest overlap of the disk at `p` with the border or a blocked cell: the unit normal
/// pointing out of the wall and the penetration depth.
fn deepest_wall_contact(world: &World, p: Point, radius_m: f64) -> Option<(Point, f64)> {
    let s = world.cell_size_m();
    let grid = world.grid();
    let (lo_x, lo_y) = (-0.5 * s, -0.5 * s);
    let hi_x = (grid.width() as f64 - 0.5) * s;
    let hi_y = (grid.height() as f64 - 0.5) * s;
    let mut best: Option<(Point, f64)> = None;
    let mut consider = |normal: Point, depth: f64| {
        if depth > 0.0 && best.is_none_or(|(_, d)| depth > d) {
            best = Some((normal, depth));
        }
    };
    consider((1.0, 0.0), lo_x + radius_m - p.0);
    consider((-1.0, 0.0), p.0 + radius_m - hi_x);
    consider((0.0, 1.0), lo_y + radius_m - p.1);
    consider((0.0, -1.0), p.1 + radius_m - hi_y);
    // Cell c spans [(c − ½)·s, (c + ½)·s]: those reaching into [u − r, u + r].
    let span =
        |u: f64| ceil_to_i64((u - radius_m) / s - 0.5)..=floor_to_i64((u + radius_m) / s + 0.5);
    for cy in span(p.1) {
        for cx in span(p.0) {
            let (Ok(x), Ok(y)) = (i32::try_from(cx), i32::try_from(cy)) else {
                continue;
            };
            if !grid.is_blocked(Cell::new(x, y)) {
                continue;
            }
            let (c0, c1) = (cx as f64 * s, cy as f64 * s);
            let lo = (c0 - s / 2.0, c1 - s / 2.0);
            let hi = (c0 + s / 2.0, c1 + s / 2.0);
            if let Some((normal, depth)) = disk_box_contact(p, radius_m, lo, hi) {
                consider(normal, depth);
            }
        }
    }
    best
}

/// Overlap of a disk with an axis-aligned box: the normal out of the box and the depth.
fn disk_box_contact(p: Point, r: f64, lo: Point, hi: Point) -> Option<(Point, f64)> {
    let q = (p.0.clamp(lo.0, hi.0), p.1.clamp(lo.1, hi.1));
    let (dx, dy) = (p.0 - q.0, p.1 - q.1);
    let d = dist((dx, dy), (0.0, 0.0));
    if d > 0.0 {
        return (d < r).then(|| ((dx / d, dy / d), r - d));
    }
    // The centre is inside the box: leave through the nearest face.
    let faces = [
        ((-1.0, 0.0), p.0 - lo.0),
        ((1.0, 0.0), hi.0 - p.0),
        ((0.0, -1.0), p.1 - lo.1),
        ((0.0, 1.0), hi.1 - p.1),
    ];
    let (normal, inside) = faces
        .into_iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("four faces");
    Some((normal, inside + r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;

    /// A 5 × 3 room, cell (2, 1) blocked.
    fn room() -> World {
        let mut g = Grid::new(5, 3).unwrap();
        g.set_blocked(Cell::new(2, 1), true);
        World::new(g, 1.0).unwrap()
    }

    fn clearance(w: &World, p: Point) -> f64 {
        w.wall_clearance(p, p).0
    }

    #[test]
    fn a_head_on_push_into_a_wall_jams_at_the_surface() {
        let w = room();
        // Driving +x at y = 1 straight into the face x = 1.5 of cell (2, 1).
        let from = [(1.3, 1.0)];
        let mut to = [(1.4, 1.0)];
        resolve(Some(&w), 0.2, 0.5, &from, &mut to, &mut [None; 2], &[]);
        assert!(
            (to[0].0 - 1.3).abs() < 1e-12 && (to[0].1 - 1.0).abs() < 1e-12,
            "{to:?}"
        );
        assert!((clearance(&w, to[0]) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn a_glancing_contact_slides_and_friction_slows_it() {
        let w = room();
        // Moving mostly along the face (+y) and a little into it (+x).
        let from = [(1.3, 0.5)];
        let step = [(1.32, 0.6)];
        let mut frictionless = step;
        resolve(
            Some(&w),
            0.2,
            0.0,
            &from,
            &mut frictionless,
            &mut [None; 2],
            &[],
        );
        assert!((frictionless[0].0 - 1.3).abs() < 1e-12);
        assert!(
            (frictionless[0].1 - 0.6).abs() < 1e-12,
            "slides the full 0.1 m"
        );
        let mut rough = step;
        resolve(Some(&w), 0.2, 1.0, &from, &mut rough, &mut [None; 2], &[]);
        // Penetration 0.02 m with μ = 1 takes 0.02 m off the 0.1 m slide.
        assert!((rough[0].1 - 0.58).abs() < 1e-12, "{rough:?}");
        // Steeper than atan(1/μ): it sticks.
        let mut steep = [(1.4, 0.55)];
        resolve(Some(&w), 0.2, 1.0, &from, &mut steep, &mut [None; 2], &[]);
        assert!((steep[0].1 - 0.5).abs() < 1e-12, "{steep:?}");
    }

    #[test]
    fn corners_and_the_border_push_radially_and_inward() {
        let w = room();
        // Near the corner (1.5, 1.5) of the blocked cell, approaching diagonally.
        let c = (1.5, 1.5);
        let mut to = [(1.4, 1.6)];
        resolve(
            Some(&w),
            0.2,
            0.0,
            &[(1.3, 1.7)],
            &mut to,
            &mut [None; 2],
            &[],
        );
        let d = (to[0].0 - c.0).hypot(to[0].1 - c.1);
        assert!((d - 0.2).abs() < 1e-12, "{to:?}");
        // Outside the arena on the left: pushed back in to touch the border.
        let mut out = [(-0.6, 0.0)];
        resolve(
            Some(&w),
            0.2,
            0.0,
            &[(-0.2, 0.0)],
            &mut out,
            &mut [None; 2],
            &[],
        );
        assert!((out[0].0 + 0.3).abs() < 1e-12, "{out:?}");
    }

    #[test]
    fn robots_shove_each_other_apart_equally() {
        let w = World::new(Grid::new(6, 1).unwrap(), 1.0).unwrap();
        let from = [(1.0, 0.0), (2.0, 0.0)];
        let mut to = [(1.4, 0.0), (1.8, 0.0)];
        resolve(Some(&w), 0.2, 0.5, &from, &mut to, &mut [None; 2], &[]);
        assert!((to[0].0 - 1.4).abs() < 1e-12 && (to[1].0 - 1.8).abs() < 1e-12);
        let mut hit = [(1.5, 0.0), (1.7, 0.0)];
        resolve(Some(&w), 0.2, 0.5, &from, &mut hit, &mut [None; 2], &[]);
        let gap = hit[1].0 - hit[0].0;
        assert!((gap - 0.4).abs() < 1e-12, "{hit:?}");
        assert!((hit[0].0 - 1.4).abs() < 1e-12);
    }

    #[test]
    fn a_disk_deep_inside_a_cell_leaves_by_the_nearest_face() {
        let w = room();
        let mut to = [(2.3, 1.1)];
        resolve(
            Some(&w),
            0.2,
            0.0,
            &[(2.3, 1.1)],
            &mut to,
            &mut [None; 2],
            &[],
        );
        assert!(clearance(&w, to[0]) >= 0.2 - 1e-12, "{to:?}");
        assert!((to[0].0 - 2.7).abs() < 1e-12);
    }

    #[test]
    fn stalled_wheels_pin_a_robot_unless_one_wheel_reverses() {
        let kobuki = RobotModel {
            wheel_separation_m: 0.23,
            max_linear: 0.7,
            max_angular: 4.78,
            radius_m: 0.176,
            grip: None,
        };
        // The wall's normal points -x; the robot faces it at 75° from its surface.
        let normal = (-1.0, 0.0);
        let heading = 15f64.to_radians();
        let forward_and_turning = Twist {
            linear: 0.66,
            angular: -0.53,
        };
        assert!(pinned(forward_and_turning, heading, normal, &kobuki, 0.5));
        // Pointing away from the wall: nothing holds it.
        assert!(!pinned(
            forward_and_turning,
            heading + 3.0,
            normal,
            &kobuki,
            0.5
        ));
        // A turn hard enough to reverse the inner wheel makes torque and no push: free.
        let spin = Twist {
            linear: 0.1,
            angular: 2.0,
        };
        assert!(kobuki.wheel_speeds(spin).0 < 0.0);
        assert!(!pinned(spin, heading, normal, &kobuki, 0.5));
        // One wheel stopped: torque 0.115·F against friction 0.5·F·cos(15°)·0.176 ≈ 0.085·F.
        let pivot = Twist {
            linear: 0.115,
            angular: 1.0,
        };
        assert!(kobuki.wheel_speeds(pivot).0.abs() < 1e-12);
        assert!(!pinned(pivot, heading, normal, &kobuki, 0.5));
        assert!(pinned(pivot, heading, normal, &kobuki, 1.0));
    }
}
