//! The lab's waypoint follower. Each tick it looks at the heading error θ (the bearing to the
//! current waypoint minus the robot's heading, wrapped to [-π, π]) and the distance d to the
//! waypoint, and commands a twist, capped at the lab's 0.2 m/s and 1.0 rad/s:
//!
//! - simulation variant (the PyBullet script): linear = K1·cos θ, angular = K2·θ;
//! - real-robot variant (the ROS script): linear = k·d·cos θ, angular = k_θ·θ;
//! - PID: linear = PID(d)·cos θ, angular = PID(θ); with I = 0 this is the report's P+D.
//!
//! Optional seeded disturbances make runs less ideal: noise on the pose the controller sees
//! (as from the ArUco camera) and a latency between deciding a command and the wheels doing it.

use crate::robot::model::{wrap_angle, Pose, Twist};
use crate::robot::{out_of_range, AtLeast};
use crate::scenario::Problem;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The gains of one PID loop; `ki = 0` leaves out the integral (the report's P+D).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PidGains {
    /// Proportional gain: command per unit of error.
    pub kp: f64,
    /// Integral gain: command per unit of error × second (the integral is clamped so it alone never
    /// exceeds the cap).
    pub ki: f64,
    /// Derivative gain: command per unit of error per second.
    pub kd: f64,
}

/// How the follower turns heading error and distance into a command.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case")]
pub enum FollowerLaw {
    /// linear = k1·cos θ (m/s), angular = k2·θ (1/s): full speed until the waypoint.
    Sim {
        /// Forward speed gain (m/s).
        k1: f64,
        /// Turn gain (1/s): turn rate per radian of heading error.
        k2: f64,
    },
    /// linear = k_linear·d·cos θ (1/s), angular = k_angular·θ (1/s): slows into each waypoint.
    Real {
        /// Forward speed per metre of distance to the waypoint (1/s).
        k_linear: f64,
        /// Turn rate per radian of heading error (1/s).
        k_angular: f64,
    },
    /// PID on the distance (times cos θ) and on the heading error.
    Pid {
        /// The loop on the distance to the waypoint (m in, m/s out).
        linear: PidGains,
        /// The loop on the heading error (rad in, rad/s out).
        angular: PidGains,
    },
}

impl FollowerLaw {
    /// The PyBullet script's law: k1 = 0.2 m/s, k2 = 2.0 /s.
    pub fn sim() -> Self {
        FollowerLaw::Sim { k1: 0.2, k2: 2.0 }
    }

    /// The ROS script's law: k_linear = 0.5 /s, k_angular = 2.0 /s.
    pub fn real() -> Self {
        FollowerLaw::Real {
            k_linear: 0.5,
            k_angular: 2.0,
        }
    }

    /// The report's P+D: proportional and derivative terms, no integral.
    pub fn pid() -> Self {
        FollowerLaw::Pid {
            linear: PidGains {
                kp: 0.5,
                ki: 0.0,
                kd: 0.1,
            },
            angular: PidGains {
                kp: 2.0,
                ki: 0.0,
                kd: 0.2,
            },
        }
    }
}

/// Seeded imperfections. All zero means the ideal robot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Disturbance {
    /// Standard deviation of the position the controller sees (m), per axis.
    pub position_sigma_m: f64,
    /// Standard deviation of the heading the controller sees (rad).
    pub heading_sigma_rad: f64,
    /// Delay between computing a command and the wheels applying it (s), rounded to ticks.
    pub latency_s: f64,
    /// Seed of the noise's random stream, so a disturbed run can be repeated.
    pub seed: u64,
}

impl Default for Disturbance {
    fn default() -> Self {
        Disturbance {
            position_sigma_m: 0.0,
            heading_sigma_rad: 0.0,
            latency_s: 0.0,
            seed: 0,
        }
    }
}

/// The shape of the "reached" test around a waypoint.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReachedShape {
    /// Within `tolerance_m` of the waypoint (a disk).
    #[default]
    Disk,
    /// Both |dx| and |dy| below `tolerance_m`: the square the course's scripts test
    /// (`checkPosWithBias`, `check_goal_reached`), which reaches diagonal points from
    /// farther away than a disk does.
    Square,
}

/// How the follower turns the heading error and distance into a twist, and when a waypoint counts
/// as reached.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerConfig {
    /// The control law (simulation, real-robot or PID).
    pub law: FollowerLaw,
    /// The script's caps on the commands (m/s, rad/s), below the robot's own limits.
    pub max_linear: f64,
    /// The cap on the turn rate command (rad/s); see `max_linear`.
    pub max_angular: f64,
    /// A waypoint counts as reached within this distance (m): the disk's radius or the
    /// square's half-width, by `reached_shape`.
    pub tolerance_m: f64,
    /// Whether "reached" is a disk or a square around the waypoint.
    pub reached_shape: ReachedShape,
    /// Test "reached" against the pose of the previous tick, as the lab's ROS follower does
    /// (it checks the last pose message before waiting for the next one), so a robot turns
    /// away from a waypoint one tick later.
    pub reached_on_previous_pose: bool,
    /// While the follower sends nothing (it sleeps through a hold, or has stopped at its
    /// goal), the wheels keep doing the last command this long (s) before stopping: the
    /// TurtleBot3 firmware's 0.5 s cmd_vel timeout, since the lab's script publishes no stop.
    /// 0 stops at once.
    pub command_timeout_s: f64,
    /// Noise on the pose seen and latency of the wheels; all zero by default.
    pub disturbance: Disturbance,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig {
            law: FollowerLaw::sim(),
            max_linear: 0.2,
            max_angular: 1.0,
            tolerance_m: 0.05,
            reached_shape: ReachedShape::Disk,
            reached_on_previous_pose: false,
            command_timeout_s: 0.0,
            disturbance: Disturbance::default(),
        }
    }
}

impl ControllerConfig {
    /// Every setting that would make the follower misbehave, each at the field it is about
    /// (`max_linear`, `disturbance.latency_s`, `law.k1`, …; a rollout puts them under
    /// `controller.`), in field order. Empty when the follower is usable.
    pub fn problems(&self) -> Vec<Problem> {
        let d = &self.disturbance;
        let mut out = out_of_range(
            [
                ("max_linear", "linear cap", self.max_linear),
                ("max_angular", "angular cap", self.max_angular),
                ("tolerance_m", "waypoint tolerance", self.tolerance_m),
            ],
            AtLeast::AboveZero,
        );
        out.extend(out_of_range(
            [
                (
                    "disturbance.position_sigma_m",
                    "position noise",
                    d.position_sigma_m,
                ),
                (
                    "disturbance.heading_sigma_rad",
                    "heading noise",
                    d.heading_sigma_rad,
                ),
                ("disturbance.latency_s", "latency", d.latency_s),
                (
                    "command_timeout_s",
                    "command timeout",
                    self.command_timeout_s,
                ),
            ],
            AtLeast::Zero,
        ));
        let gains: Vec<(&str, &str, f64)> = match self.law {
            FollowerLaw::Sim { k1, k2 } => {
                vec![("law.k1", "gain K1", k1), ("law.k2", "gain K2", k2)]
            }
            FollowerLaw::Real {
                k_linear,
                k_angular,
            } => vec![
                ("law.k_linear", "gain k_linear", k_linear),
                ("law.k_angular", "gain k_angular", k_angular),
            ],
            FollowerLaw::Pid { linear, angular } => vec![
                ("law.linear.kp", "gain linear kp", linear.kp),
                ("law.linear.ki", "gain linear ki", linear.ki),
                ("law.linear.kd", "gain linear kd", linear.kd),
                ("law.angular.kp", "gain angular kp", angular.kp),
                ("law.angular.ki", "gain angular ki", angular.ki),
                ("law.angular.kd", "gain angular kd", angular.kd),
            ],
        };
        out.extend(out_of_range(gains, AtLeast::Zero));
        out
    }
}

/// One PID channel's memory: the last error (for D) and the running integral (for I).
#[derive(Clone, Copy, Debug, Default)]
struct PidState {
    last_error: Option<f64>,
    integral: f64,
}

impl PidState {
    /// `diff` measures the change of error between ticks (wrapped for angles).
    fn output(
        &mut self,
        gains: PidGains,
        error: f64,
        dt: f64,
        cap: f64,
        diff: impl Fn(f64, f64) -> f64,
    ) -> f64 {
        let derivative = self.last_error.map_or(0.0, |prev| diff(error, prev) / dt);
        self.last_error = Some(error);
        if gains.ki > 0.0 {
            // Anti-windup: the integral term alone never asks for more than the cap.
            let limit = cap / gains.ki;
            self.integral = (self.integral + error * dt).clamp(-limit, limit);
        }
        gains.kp * error + gains.ki * self.integral + gains.kd * derivative
    }
}

/// What the follower decided on one tick, with the quantities the plots show.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decision {
    /// The capped command decided now (applied after the latency).
    pub command: Twist,
    /// The heading error θ the law saw (rad, in [-π, π]).
    pub heading_error: f64,
    /// The distance d to the waypoint the law saw (m).
    pub distance_m: f64,
}

/// One robot's controller: the law, its PID memory, its noise source and latency line.
#[derive(Clone, Debug)]
pub struct Follower {
    config: ControllerConfig,
    linear_pid: PidState,
    angular_pid: PidState,
    rng: ChaCha8Rng,
    /// Commands decided but not yet applied, oldest first.
    in_flight: VecDeque<Twist>,
    latency_ticks: usize,
}

impl Follower {
    /// `robot_index` gives each robot its own noise stream from the one seed.
    pub fn new(config: ControllerConfig, robot_index: usize, dt: f64) -> Self {
        let latency_ticks = (config.disturbance.latency_s / dt).round() as usize;
        let seed = config
            .disturbance
            .seed
            .wrapping_add((robot_index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        Follower {
            config,
            linear_pid: PidState::default(),
            angular_pid: PidState::default(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            in_flight: std::iter::repeat_n(Twist::default(), latency_ticks).collect(),
            latency_ticks,
        }
    }

    /// The pose as the controller's sensor reports it (the true pose plus noise).
    pub fn sense(&mut self, truth: Pose) -> Pose {
        let d = self.config.disturbance;
        if d.position_sigma_m == 0.0 && d.heading_sigma_rad == 0.0 {
            return truth;
        }
        Pose {
            x: truth.x + d.position_sigma_m * gaussian(&mut self.rng),
            y: truth.y + d.position_sigma_m * gaussian(&mut self.rng),
            heading: wrap_angle(truth.heading + d.heading_sigma_rad * gaussian(&mut self.rng)),
        }
    }

    /// Whether `seen` passes the configured "reached" test for `target`.
    pub fn reached(&self, seen: Pose, target: (f64, f64)) -> bool {
        let tol = self.config.tolerance_m;
        match self.config.reached_shape {
            ReachedShape::Disk => distance(seen, target) <= tol,
            ReachedShape::Square => {
                (seen.x - target.0).abs() < tol && (seen.y - target.1).abs() < tol
            }
        }
    }

    /// The law's command toward `target` from the sensed pose, capped.
    pub fn decide(&mut self, seen: Pose, target: (f64, f64), dt: f64) -> Decision {
        let distance_m = distance(seen, target);
        let bearing = (target.1 - seen.y).atan2(target.0 - seen.x);
        let heading_error = wrap_angle(bearing - seen.heading);
        let c = self.config;
        let (linear, angular) = match c.law {
            FollowerLaw::Sim { k1, k2 } => (k1 * heading_error.cos(), k2 * heading_error),
            FollowerLaw::Real {
                k_linear,
                k_angular,
            } => (
                k_linear * distance_m * heading_error.cos(),
                k_angular * heading_error,
            ),
            FollowerLaw::Pid {
                linear: lg,
                angular: ag,
            } => {
                let along = self
                    .linear_pid
                    .output(lg, distance_m, dt, c.max_linear, |e, p| e - p);
                let turn = self
                    .angular_pid
                    .output(ag, heading_error, dt, c.max_angular, |e, p| {
                        wrap_angle(e - p)
                    });
                (along * heading_error.cos(), turn)
            }
        };
        Decision {
            command: Twist {
                linear: cap(linear, c.max_linear),
                angular: cap(angular, c.max_angular),
            },
            heading_error,
            distance_m,
        }
    }

    /// A new waypoint is a new error signal: forget the old one so D does not kick.
    pub fn new_waypoint(&mut self) {
        self.linear_pid = PidState::default();
        self.angular_pid = PidState::default();
    }

    /// Queues the command decided this tick and returns the one the wheels apply now.
    pub fn actuate(&mut self, decided: Twist) -> Twist {
        if self.latency_ticks == 0 {
            return decided;
        }
        self.in_flight.push_back(decided);
        self.in_flight.pop_front().unwrap_or_default()
    }

    /// True while commands decided earlier are still reaching the wheels.
    pub fn has_commands_in_flight(&self) -> bool {
        self.in_flight
            .iter()
            .any(|t| t.linear != 0.0 || t.angular != 0.0)
    }
}

fn distance(p: Pose, target: (f64, f64)) -> f64 {
    crate::robot::collision::dist((p.x, p.y), target)
}

fn cap(v: f64, limit: f64) -> f64 {
    if v.is_nan() {
        0.0
    } else {
        v.clamp(-limit, limit)
    }
}

/// A standard normal sample (Box–Muller), from the seeded stream only.
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    // 1 - u is in (0, 1], so the log is finite.
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const DT: f64 = 0.05;

    fn follower(law: FollowerLaw) -> Follower {
        Follower::new(
            ControllerConfig {
                law,
                ..ControllerConfig::default()
            },
            0,
            DT,
        )
    }

    fn at_origin(heading: f64) -> Pose {
        Pose {
            x: 0.0,
            y: 0.0,
            heading,
        }
    }

    #[test]
    fn sim_law_by_hand() {
        let mut f = follower(FollowerLaw::Sim { k1: 0.15, k2: 0.8 });
        // Target straight ahead: θ = 0 → linear = K1, angular = 0.
        let d = f.decide(at_origin(0.0), (2.0, 0.0), DT);
        assert_eq!(
            d.command,
            Twist {
                linear: 0.15,
                angular: 0.0
            }
        );
        assert_eq!(d.distance_m, 2.0);
        // Target at 60° to the left: linear = 0.15·cos 60° = 0.075, angular = 0.8·π/3.
        let d = f.decide(at_origin(0.0), (0.5, 0.5 * 3f64.sqrt()), DT);
        assert!((d.heading_error - PI / 3.0).abs() < 1e-12);
        assert!((d.command.linear - 0.075).abs() < 1e-12);
        assert!((d.command.angular - 0.8 * PI / 3.0).abs() < 1e-12);
        // Target behind and a little to the right: θ ≈ -170°, so it backs up and turns right
        // at the 1.0 rad/s cap.
        let d = f.decide(at_origin(PI / 2.0), (-0.1736, -0.9848), DT);
        assert!(d.command.linear < 0.0);
        assert_eq!(d.command.angular, 1.0);
    }

    #[test]
    fn heading_error_wraps_the_short_way_round() {
        let mut f = follower(FollowerLaw::sim());
        // Facing 170°, target at -170°: the short way is +20°, not -340°.
        let heading = 170f64.to_radians();
        let target = ((-170f64).to_radians().cos(), (-170f64).to_radians().sin());
        let d = f.decide(at_origin(heading), target, DT);
        assert!((d.heading_error - 20f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn real_law_by_hand_and_capped() {
        let mut f = follower(FollowerLaw::Real {
            k_linear: 0.5,
            k_angular: 2.0,
        });
        // d = 0.2 m ahead: linear = 0.5·0.2 = 0.1 m/s.
        let d = f.decide(at_origin(0.0), (0.2, 0.0), DT);
        assert!((d.command.linear - 0.1).abs() < 1e-12);
        // d = 3 m ahead: 1.5 m/s is capped to 0.2.
        let d = f.decide(at_origin(0.0), (3.0, 0.0), DT);
        assert_eq!(d.command.linear, 0.2);
        // θ = 0.3 rad, d = 0.3 m: angular = 0.6 rad/s, linear = 0.5·0.3·cos 0.3.
        let d = f.decide(at_origin(-0.3), (0.3, 0.0), DT);
        assert!((d.heading_error - 0.3).abs() < 1e-12);
        assert!((d.command.angular - 0.6).abs() < 1e-12);
        assert!((d.command.linear - 0.15 * 0.3f64.cos()).abs() < 1e-12);
    }

    #[test]
    fn pid_derivative_and_integral_by_hand() {
        let gains = PidGains {
            kp: 1.0,
            ki: 0.0,
            kd: 0.5,
        };
        let mut f = follower(FollowerLaw::Pid {
            linear: PidGains {
                kp: 0.1,
                ki: 0.0,
                kd: 0.0,
            },
            angular: gains,
        });
        // First tick: no derivative yet, ω = 1.0·0.4 = 0.4.
        let d1 = f.decide(at_origin(-0.4), (1.0, 0.0), DT);
        assert!((d1.command.angular - 0.4).abs() < 1e-12);
        // Error falls to 0.3 in one tick: D = 0.5·(0.3-0.4)/0.05 = -1.0, ω = 0.3 - 1.0 = -0.7.
        let d2 = f.decide(at_origin(-0.3), (1.0, 0.0), DT);
        assert!((d2.command.angular + 0.7).abs() < 1e-12, "{d2:?}");
        // A new waypoint forgets the last error: no derivative kick.
        f.new_waypoint();
        let d3 = f.decide(at_origin(-0.3), (1.0, 0.0), DT);
        assert!((d3.command.angular - 0.3).abs() < 1e-12);

        let mut i_only = PidState::default();
        let g = PidGains {
            kp: 0.0,
            ki: 2.0,
            kd: 0.0,
        };
        let sub = |e: f64, p: f64| e - p;
        assert!((i_only.output(g, 1.0, 0.1, 1.0, sub) - 0.2).abs() < 1e-12);
        assert!((i_only.output(g, 1.0, 0.1, 1.0, sub) - 0.4).abs() < 1e-12);
        // Anti-windup: the integral stops growing once Ki·I reaches the cap.
        for _ in 0..100 {
            i_only.output(g, 1.0, 0.1, 1.0, sub);
        }
        assert!((i_only.output(g, 1.0, 0.1, 1.0, sub) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn latency_delays_commands_by_whole_ticks() {
        let config = ControllerConfig {
            disturbance: Disturbance {
                latency_s: 0.1,
                ..Disturbance::default()
            },
            ..ControllerConfig::default()
        };
        let mut f = Follower::new(config, 0, DT);
        let go = Twist {
            linear: 0.2,
            angular: 0.0,
        };
        assert_eq!(f.actuate(go), Twist::default());
        assert_eq!(f.actuate(Twist::default()), Twist::default());
        assert_eq!(f.actuate(Twist::default()), go);
        assert!(!f.has_commands_in_flight());
    }

    #[test]
    fn noise_is_seeded_and_per_robot() {
        let config = ControllerConfig {
            disturbance: Disturbance {
                position_sigma_m: 0.01,
                heading_sigma_rad: 0.02,
                latency_s: 0.0,
                seed: 7,
            },
            ..ControllerConfig::default()
        };
        let truth = at_origin(0.0);
        let a: Vec<Pose> = {
            let mut f = Follower::new(config, 0, DT);
            (0..5).map(|_| f.sense(truth)).collect()
        };
        let again: Vec<Pose> = {
            let mut f = Follower::new(config, 0, DT);
            (0..5).map(|_| f.sense(truth)).collect()
        };
        let other = Follower::new(config, 1, DT).sense(truth);
        assert_eq!(a, again);
        assert_ne!(a[0], other);
        assert!(a.iter().all(|p| p.x.abs() < 0.1 && p.heading.abs() < 0.2));
    }

    #[test]
    fn bad_settings_are_named() {
        let mut c = ControllerConfig {
            max_linear: 0.0,
            ..ControllerConfig::default()
        };
        c.law = FollowerLaw::Sim {
            k1: f64::NAN,
            k2: 1.0,
        };
        let p: Vec<String> = c.problems().iter().map(|p| p.to_string()).collect();
        assert_eq!(
            p,
            vec![
                "max_linear: linear cap must be a positive number, got 0",
                "law.k1: gain K1 must be zero or more, got NaN"
            ]
        );
        assert!(ControllerConfig::default().problems().is_empty());
    }
}
