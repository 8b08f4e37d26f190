//! Robot presets: each names what it models — a body, its limits, the script's follower with
//! its gains and "reached" test, the control tick and how hard walls grip — so a prediction
//! says which robots it is about. The CLI (`simulate --preset`, `plan --preset`), the page's
//! controller choice and NMPC's limits all read this one list.
//!
//! - [`RobotPreset::PybulletCourse`]: the course's PyBullet scripts (final_challenge.py and
//!   its copies). Each robot's thread sets wheel velocities `20·cos θ ± 5·θ` rad/s on the
//!   kobuki ("turtlebot.urdf") as fast as it can loop while PyBullet steps in real time at
//!   240 Hz: 0.72 m/s forward and ω = 1.56·θ as PyBullet moves the kobuki, no other cap,
//!   the body's twist following the command as fast as the wheels' grip allows (8 m/s²,
//!   20 rad/s², shared). A waypoint is reached inside the square |dx|, |dy| < 0.4 m
//!   (`checkPosWithBias(…, 0.4)`). The body is a disk of radius 0.176 m and starts facing
//!   +x (`getQuaternionFromEuler([0, 0, 0])`).
//! - [`RobotPreset::PybulletStudent`]: the student's copy (final_challenge_rrt.py), the same
//!   robot and law with `dis_th = 0.1`: reached inside |dx|, |dy| < 0.1 m.
//! - [`RobotPreset::Turtlebot3Lab`]: the real TurtleBot3 Burgers with the lab's ROS follower
//!   (goal_pose_solution_multi.py, `navigation()`): linear = k·d·cos θ, angular = k_θ·θ,
//!   capped by the script at 1 m/s and 2.2 rad/s and by the Burger at 0.22 m/s, a waypoint
//!   reached inside the square |dx|, |dy| ≤ 0.05 m tested against the pose received before
//!   the last one, poses at 20 Hz from the camera and acted on one frame later, and the
//!   firmware's 0.5 s cmd_vel timeout while the script sends nothing (its 4 s sleep). The
//!   lab's obstacles are marks on the floor, so only robots are bodies.
//!
//! The PyBullet presets' wheels are force-limited velocity motors
//! ([`crate::robot::contact::pinned`]): a kobuki pressed on a cube's face may jam there.
//! - [`RobotPreset::BurgerSim`], [`RobotPreset::BurgerReal`], [`RobotPreset::BurgerPid`]:
//!   planlab's earlier models — the Burger's datasheet body with the report's follower
//!   variants at the lab's caps and a 5 cm disk tolerance — kept to compare controllers on
//!   one body.

use crate::robot::controller::{ControllerConfig, Disturbance, FollowerLaw, ReachedShape};
use crate::robot::model::{Grip, RobotModel};
use crate::robot::rollout::RolloutConfig;
use serde::{Deserialize, Serialize};

/// A named robot set-up; see the module documentation for what each models.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RobotPreset {
    /// The course's PyBullet scripts with the kobuki (see the module page).
    PybulletCourse,
    /// The student's PyBullet copy: the course's robot with a 0.1 m reached square.
    PybulletStudent,
    /// The real TurtleBot3 Burgers with the lab's ROS follower; only robots are bodies.
    Turtlebot3Lab,
    /// planlab's earlier Burger model with the report's simulation follower.
    BurgerSim,
    /// planlab's earlier Burger model with the report's real-robot follower.
    BurgerReal,
    /// planlab's earlier Burger model with the report's P+D follower.
    BurgerPid,
}

/// Every parameter a preset fixes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PresetParameters {
    /// The body and wheel limits.
    pub robot: RobotModel,
    /// The follower's law, gains, caps and reached test.
    pub controller: ControllerConfig,
    /// Control tick (s).
    pub dt: f64,
    /// Heading at the start; `None` faces each robot toward its first move.
    pub initial_heading: Option<f64>,
    /// Coulomb friction between a robot and a wall (see [`crate::robot::contact`]).
    pub wall_friction: f64,
    /// Whether the wheels are force-limited velocity motors that stall against a wall
    /// ([`crate::robot::contact::pinned`]).
    pub force_limited_wheels: bool,
    /// Whether the obstacles are bodies (PyBullet's cubes) or marks on the floor (the lab).
    pub solid_walls: bool,
    /// How far (m) the follower's path may stray from the plan's polyline (corner cutting
    /// inside the "reached" test, overshoot): what a planner must add to the footprint.
    pub tracking_margin_m: f64,
    /// Metres per plan cell where this robot usually runs.
    pub cell_size_m: f64,
}

/// The lab's ROS follower's gains as the script runs them (`k_linear = 1`, `k_angular = 4`).
const ROS_GAINS: FollowerLaw = FollowerLaw::Real {
    k_linear: 1.0,
    k_angular: 4.0,
};

impl RobotPreset {
    /// Every preset, in the order the CLI's help and the page list them.
    pub const ALL: [RobotPreset; 6] = [
        RobotPreset::PybulletCourse,
        RobotPreset::PybulletStudent,
        RobotPreset::Turtlebot3Lab,
        RobotPreset::BurgerSim,
        RobotPreset::BurgerReal,
        RobotPreset::BurgerPid,
    ];

    /// The name used on the command line and in the page.
    pub fn name(self) -> &'static str {
        match self {
            RobotPreset::PybulletCourse => "pybullet-course",
            RobotPreset::PybulletStudent => "pybullet-student",
            RobotPreset::Turtlebot3Lab => "turtlebot3-lab",
            RobotPreset::BurgerSim => "burger-sim",
            RobotPreset::BurgerReal => "burger-real",
            RobotPreset::BurgerPid => "burger-pid",
        }
    }

    /// The preset called `name` ([`RobotPreset::name`]), or `None` if there is none.
    pub fn from_name(name: &str) -> Option<RobotPreset> {
        RobotPreset::ALL.into_iter().find(|p| p.name() == name)
    }

    /// One line on what the preset models, for `--help` and the page.
    pub fn help(self) -> &'static str {
        match self {
            RobotPreset::PybulletCourse => {
                "the course's PyBullet scripts: kobuki r 0.176 m, 0.72 m/s, ω = 1.56·θ, \
                 wheels that slip (8 m/s²), reached in a 0.8 m square (dis_th 0.4), 240 Hz, \
                 cubes are solid and the force-limited wheels can jam on them"
            }
            RobotPreset::PybulletStudent => {
                "the student's PyBullet script (final_challenge_rrt.py): as pybullet-course \
                 but reached in a 0.2 m square (dis_th 0.1)"
            }
            RobotPreset::Turtlebot3Lab => {
                "the real TurtleBot3s with the lab's ROS follower: v = d·cos θ ≤ 0.22 m/s (the \
                 Burger's limit), ω = 4·θ ≤ 2.2 rad/s, reached in a 10 cm square on the \
                 previous pose, 20 Hz poses acted on a frame late, 0.5 s cmd_vel timeout, \
                 obstacles only drawn"
            }
            RobotPreset::BurgerSim => {
                "Burger r 0.105 m, v = 0.2·cos θ, ω = 2·θ ≤ 1 rad/s, 5 cm tolerance, 20 Hz"
            }
            RobotPreset::BurgerReal => {
                "Burger r 0.105 m, v = 0.5·d·cos θ ≤ 0.2 m/s, ω = 2·θ ≤ 1 rad/s, 5 cm, 20 Hz"
            }
            RobotPreset::BurgerPid => {
                "Burger r 0.105 m, PID on distance and heading (the report's P+D), 20 Hz"
            }
        }
    }

    /// Every parameter of the preset.
    pub fn parameters(self) -> PresetParameters {
        let burger = RobotModel::default();
        let burger_preset = |law| PresetParameters {
            robot: burger,
            controller: ControllerConfig {
                law,
                ..ControllerConfig::default()
            },
            dt: 0.05,
            initial_heading: None,
            wall_friction: 0.5,
            force_limited_wheels: false,
            solid_walls: true,
            tracking_margin_m: 0.05,
            cell_size_m: 1.0,
        };
        match self {
            RobotPreset::PybulletCourse => pybullet(0.4),
            RobotPreset::PybulletStudent => pybullet(0.1),
            RobotPreset::Turtlebot3Lab => PresetParameters {
                // The Burger's firmware limits, 0.22 m/s and 2.84 rad/s, are the binding ones
                // for speed; the script's `navigation()` caps its commands at 1 m/s and
                // 2.2 rad/s (the 0.2 / 1.0 caps belong to its unused `navigation_with_pid`).
                robot: burger,
                controller: ControllerConfig {
                    law: ROS_GAINS,
                    max_linear: 1.0,
                    max_angular: 2.2,
                    tolerance_m: 0.05,
                    reached_shape: ReachedShape::Square,
                    reached_on_previous_pose: true,
                    // The script sends no stop while it sleeps (its 4 s hold) or after the
                    // last waypoint; the Burger's firmware stops 0.5 s after the last command.
                    command_timeout_s: 0.5,
                    // The loop waits for a pose, then publishes its command: the wheels act
                    // on the pose of one 20 Hz frame earlier (camera → ArUco → script →
                    // Wi-Fi → the Burger's control cycle take at least that).
                    disturbance: Disturbance {
                        latency_s: 0.05,
                        ..Disturbance::default()
                    },
                },
                dt: 0.05,
                initial_heading: None,
                wall_friction: 0.5,
                force_limited_wheels: false,
                // The lab's obstacles are marks on the floor; the script never sees them.
                solid_walls: false,
                tracking_margin_m: 0.03,
                // The lab's arena: 11 cells across about a metre of floor.
                cell_size_m: 1.0 / 11.0,
            },
            RobotPreset::BurgerSim => burger_preset(FollowerLaw::sim()),
            RobotPreset::BurgerReal => burger_preset(FollowerLaw::real()),
            RobotPreset::BurgerPid => burger_preset(FollowerLaw::pid()),
        }
    }

    /// The rollout configuration this preset gives (async mode, no holds).
    pub fn rollout_config(self) -> RolloutConfig {
        let p = self.parameters();
        RolloutConfig {
            robot: p.robot,
            controller: p.controller,
            dt: p.dt,
            initial_heading: p.initial_heading,
            wall_friction: p.wall_friction,
            force_limited_wheels: p.force_limited_wheels,
            solid_walls: p.solid_walls,
            ..RolloutConfig::default()
        }
    }

    /// The clearance (in metres) a planner should keep from walls and other robots' centres'
    /// paths: the footprint plus the margin this preset's follower strays from the plan.
    pub fn planning_radius_m(self) -> f64 {
        let p = self.parameters();
        p.robot.radius_m + p.tracking_margin_m
    }

    /// [`Self::planning_radius_m`] in cells of the preset's usual arena.
    pub fn planning_radius_cells(self) -> f64 {
        self.planning_radius_m() / self.parameters().cell_size_m
    }
}

/// The kobuki in the PyBullet scripts, whose "reached" square has half-width `dis_th`.
///
/// The figures are the kobuki's as PyBullet moves it (tools/pybullet/step_response.py, the
/// URDF's bodies, wheels and casters under `setJointMotorControl2(…, force = 1)` at 240 Hz),
/// not the nominal 20 rad/s × 0.035 m: its wheels roll on an effective radius of about
/// 0.036 m, so the body drives at 0.72 m/s and turns at 1.56·θ; and it cannot follow a step
/// in its command at once, because its wheels slip: from rest it reaches 0.72 m/s in about
/// 0.09 s (8 m/s²), and swinging round from full speed it needs up to 0.3 s (turn changes
/// at about 20 rad/s², sharing the grip with the braking).
fn pybullet(dis_th: f64) -> PresetParameters {
    let (speed, turn_gain) = (0.72, 1.56);
    // ω = 1.56·θ with |θ| ≤ π: the script sets no other limit.
    let top_turn = turn_gain * std::f64::consts::PI;
    PresetParameters {
        robot: RobotModel {
            wheel_separation_m: 0.23,
            max_linear: speed,
            max_angular: top_turn,
            radius_m: 0.176,
            grip: Some(Grip {
                linear_accel: 8.0,
                angular_accel: 20.0,
            }),
        },
        controller: ControllerConfig {
            law: FollowerLaw::Sim {
                k1: speed,
                k2: turn_gain,
            },
            max_linear: speed,
            max_angular: top_turn,
            tolerance_m: dis_th,
            reached_shape: ReachedShape::Square,
            ..ControllerConfig::default()
        },
        dt: 1.0 / 240.0,
        initial_heading: Some(0.0),
        wall_friction: 0.5,
        // Every wheel is driven with setJointMotorControl2(…, VELOCITY_CONTROL, force = 1).
        force_limited_wheels: true,
        solid_walls: true,
        // Cutting a right-angle corner from inside the square strays up to about
        // (1 − 1/√2)·dis_th from the polyline, plus the turn's overshoot at 0.72 m/s (0.05 m
        // let CCBS's final-challenge plan graze a cube under pybullet-student: 0.1 m does not).
        tracking_margin_m: 0.1 + 0.3 * dis_th,
        cell_size_m: 1.0,
    }
}

impl std::fmt::Display for RobotPreset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_every_preset_is_a_valid_rollout() {
        for p in RobotPreset::ALL {
            assert_eq!(RobotPreset::from_name(p.name()), Some(p));
            let c = p.rollout_config();
            assert!(c.controller.problems().is_empty(), "{p}");
            assert!(p.planning_radius_m() > c.robot.radius_m);
            assert!(!p.help().is_empty());
        }
        assert_eq!(RobotPreset::from_name("pybullet"), None);
    }

    #[test]
    fn the_course_preset_is_the_scripts_kinematics() {
        let p = RobotPreset::PybulletCourse.parameters();
        assert_eq!(p.robot.radius_m, 0.176);
        assert_eq!(p.controller.tolerance_m, 0.4);
        assert_eq!(
            RobotPreset::PybulletStudent
                .parameters()
                .controller
                .tolerance_m,
            0.1
        );
        assert_eq!(p.controller.reached_shape, ReachedShape::Square);
        assert!((p.dt - 1.0 / 240.0).abs() < 1e-15);
        // The speed cap is the preset's, not the Burger's 0.22 m/s.
        assert_eq!(p.robot.max_linear, 0.72);
        let lab = RobotPreset::Turtlebot3Lab.parameters();
        // The script's navigation() caps; the Burger's own 0.22 m/s binds first.
        assert_eq!(
            (lab.controller.max_linear, lab.controller.max_angular),
            (1.0, 2.2)
        );
        assert_eq!((lab.robot.max_linear, lab.robot.max_angular), (0.22, 2.84));
        assert_eq!(lab.controller.command_timeout_s, 0.5);
        assert!(p.force_limited_wheels && !lab.force_limited_wheels);
        assert!(lab.controller.reached_on_previous_pose);
    }
}
