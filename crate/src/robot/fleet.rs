//! The fleet's tick: the one loop that moves every robot's body by one control tick, shared
//! by the rollout ([`crate::robot::rollout`], the waypoint followers) and the NMPC run
//! ([`crate::nmpc::controller`]). Each decides its robots' commands its own way, then hands
//! them to [`Fleet::tick`], which limits them to the body (speed caps, the wheels' grip, a
//! robot pinned against a wall), integrates the unicycle exactly over the tick, pushes bodies
//! out of walls and each other where they are solid, records the contacts that began and
//! keeps the clock. It lives in one place so that a fix to integration, contacts or the
//! collision count reaches both controllers; what the controllers keep for themselves is
//! when a robot has finished and when their run ends besides the time limit.

use crate::robot::collision::{Collision, CollisionMonitor, Point, World};
use crate::robot::contact;
use crate::robot::model::{Pose, RobotModel, Twist};
use crate::scenario::AgentName;

/// How the robots' bodies meet walls and each other.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bodies {
    /// Contacts are only counted: bodies pass through walls and each other (the NMPC run,
    /// whose cost is what keeps robots apart).
    Ghosts,
    /// Bodies are pushed out of walls (where walls are solid) and out of each other by the
    /// contact step ([`contact::resolve`]).
    Solid {
        /// Coulomb friction between a robot and a wall.
        wall_friction: f64,
        /// Whether the wheels are force-limited (PyBullet's motors), so a robot pressed
        /// against a wall may be unable to turn ([`contact::pinned`]).
        force_limited_wheels: bool,
    },
}

/// Everything the fleet's tick needs besides the world and the robots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FleetConfig {
    /// The body and wheel limits, the same for every robot; its grip (if any) limits how fast
    /// a command is reached.
    pub model: RobotModel,
    /// Control tick (s); the body is integrated exactly over it.
    pub dt: f64,
    /// Whether bodies are solid or only counted.
    pub bodies: Bodies,
    /// Whether blocked cells and the border are walls: contacts with them are counted and,
    /// with [`Bodies::Solid`], bodies are kept out of them. False for an arena whose
    /// obstacles are marks on the floor.
    pub walls: bool,
    /// Contacts are counted this much (m) before the disks meet; solid bodies still meet at
    /// their true radius.
    pub detection_margin_m: f64,
    /// Simulated time (s) from which [`Fleet::out_of_time`] holds.
    pub time_limit_s: f64,
}

/// What one tick did, for the views.
#[derive(Clone, Debug, PartialEq)]
pub struct Tick {
    /// Simulated time (s) at the end of the tick.
    pub time_s: f64,
    /// Contacts that began during this tick (usually none).
    pub new_collisions: Vec<Collision>,
}

/// Every robot's body, the contacts so far and the clock; build it with [`Fleet::new`] and
/// move it with [`Fleet::tick`].
#[derive(Clone, Debug)]
pub struct Fleet {
    world: World,
    config: FleetConfig,
    names: Vec<AgentName>,
    poses: Vec<Pose>,
    /// The twist each body moved with over the last tick.
    twists: Vec<Twist>,
    monitor: CollisionMonitor,
    collisions: Vec<Collision>,
    /// Per robot, the normal of the wall it was pushed out of on the last tick.
    pressed: Vec<Option<Point>>,
    /// Per robot, the normal of the wall it is pinned against this tick.
    pinned: Vec<Option<Point>>,
    /// Buffers for each tick's start and end positions.
    positions: (Vec<Point>, Vec<Point>),
    /// Ticks done; time is ticks × dt, so it does not drift by summing dt.
    ticks: u64,
    time_s: f64,
}

impl Fleet {
    /// Robots called `names` at `poses` (the same length), at rest, at time 0.
    pub fn new(world: World, names: Vec<AgentName>, poses: Vec<Pose>, config: FleetConfig) -> Self {
        let n = poses.len();
        let monitor = CollisionMonitor::new(n, config.model.radius_m + config.detection_margin_m);
        Fleet {
            world,
            config,
            names,
            twists: vec![Twist::default(); n],
            monitor: if config.walls {
                monitor
            } else {
                monitor.without_walls()
            },
            collisions: Vec::new(),
            pressed: vec![None; n],
            pinned: vec![None; n],
            positions: (Vec::with_capacity(n), Vec::with_capacity(n)),
            poses,
            ticks: 0,
            time_s: 0.0,
        }
    }

    /// The arena the robots drive in.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The settings the fleet was built with.
    pub fn config(&self) -> &FleetConfig {
        &self.config
    }

    /// The robots' names, in their order.
    pub fn names(&self) -> &[AgentName] {
        &self.names
    }

    /// Every robot's pose now (m, rad).
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }

    /// The twist each robot's body moved with over the last tick.
    pub fn twists(&self) -> &[Twist] {
        &self.twists
    }

    /// Every contact so far, robot–robot and robot–wall, in the order they began.
    pub fn collisions(&self) -> &[Collision] {
        &self.collisions
    }

    /// Simulated time (s) since the start: ticks × dt, rounded to the nanosecond.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Whether the clock has reached the configured time limit.
    pub fn out_of_time(&self) -> bool {
        self.time_s >= self.config.time_limit_s
    }

    /// Moves every robot by one tick with the twist `asks[i]` its wheels are asked for (one
    /// per robot, in order): capped to the model, reached as far as the grip allows, zero for
    /// a robot pinned against a wall, integrated exactly; then solid bodies are pushed apart,
    /// the contacts that began are recorded and the clock moves on by dt.
    pub fn tick(&mut self, asks: &[Twist]) -> Tick {
        assert_eq!(asks.len(), self.poses.len(), "one command per robot");
        let FleetConfig {
            model, dt, bodies, ..
        } = self.config;
        // The tick's start and end positions, in buffers kept from tick to tick.
        let (mut from, mut to) = std::mem::take(&mut self.positions);
        from.clear();
        from.extend(self.poses.iter().map(|p| (p.x, p.y)));
        for (i, &ask) in asks.iter().enumerate() {
            let pose = self.poses[i];
            let mut applied = model.accelerate(self.twists[i], model.saturate(ask), dt);
            self.pinned[i] = match bodies {
                Bodies::Solid {
                    wall_friction,
                    force_limited_wheels: true,
                } => self.pressed[i].filter(|&normal| {
                    contact::pinned(applied, pose.heading, normal, &model, wall_friction)
                }),
                _ => None,
            };
            if self.pinned[i].is_some() {
                applied = Twist::default();
            }
            self.twists[i] = applied;
            self.poses[i] = model.advance(pose, applied, dt);
        }
        to.clear();
        to.extend(self.poses.iter().map(|p| (p.x, p.y)));
        if let Bodies::Solid { wall_friction, .. } = bodies {
            contact::resolve(
                self.config.walls.then_some(&self.world),
                model.radius_m,
                wall_friction,
                &from,
                &mut to,
                &mut self.pressed,
                self.monitor.wall_clearances(),
            );
            for i in 0..to.len() {
                // A pinned robot did not move, so it still touches the wall it pressed
                // against (unless another robot shoved it off).
                if self.pressed[i].is_none() && to[i] == from[i] {
                    self.pressed[i] = self.pinned[i];
                }
                (self.poses[i].x, self.poses[i].y) = to[i];
            }
        }
        let new_collisions =
            self.monitor
                .observe(&self.world, &self.names, self.time_s, dt, &from, &to);
        self.positions = (from, to);
        self.collisions.extend(new_collisions.iter().cloned());
        self.ticks += 1;
        // Rounded to nanoseconds so reports read 226.6, not 226.60000000000002.
        self.time_s = (self.ticks as f64 * dt * 1e9).round() / 1e9;
        Tick {
            time_s: self.time_s,
            new_collisions,
        }
    }
}
