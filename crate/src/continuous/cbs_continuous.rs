//! Conflict-Based Search in continuous space and time, with RRT, RRT* or grid A* per stage
//! as the low level.
//!
//! Robots move along their polylines at no more than the nominal speed, one waypoint per
//! time step, and may wait on any waypoint. A conflict is two robots closer than 2r at some
//! moment (found exactly, step by step). Resolving it at step [t, t + 1] between robots a
//! and b makes two children: in one, a must keep out of the disk that holds every point
//! within 2r of b's motion during that step; in the other, the same with a and b swapped.
//! A robot obeys its constraints first by waiting (a time search over its waypoints), and
//! when waiting cannot help, by a detour: its path is replanned with the constraint disks as
//! obstacles. When the conflicting robot is already parked on its goal, the constraint
//! holds from t on, since the parked robot stays there in this branch; this prunes some
//! plans in which the other robot could have passed later (a known incompleteness).

use super::geometry::{point_segment_distance, Point};
use super::hybrid::{grid_astar, StagePlanner};
use super::motion::{first_close_approach, position_at, timed_positions};
use super::task::StageFailure;
use super::tree::{derive_seed, StageSearch, TreeAlgo, TreeParams};
use super::workspace::{Disk, Workspace};
use super::{join_stages, TreeSnapshot};
use crate::grid::Cell;
use crate::stepper::{Step, Stepper};
use serde::Serialize;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;

/// Robot `agent` must keep out of `disk` during every step t with `from_t <= t <= until_t`
/// (`None`: forever).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Constraint {
    pub agent: usize,
    pub centre: Point,
    pub radius: f64,
    pub from_t: usize,
    pub until_t: Option<usize>,
}

impl Constraint {
    fn active_at(&self, t: usize) -> bool {
        t >= self.from_t && self.until_t.is_none_or(|u| t <= u)
    }

    fn clear_of(&self, a: Point, b: Point) -> bool {
        point_segment_distance(self.centre, a, b) > self.radius
    }
}

/// Robots `a` and `b` come within `distance` (< 2r) of each other during step [t, t + 1].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Conflict {
    pub a: usize,
    pub b: usize,
    pub t: usize,
    pub distance: f64,
}

/// One node of the CBS tree, kept for the views (click a node: its paths and conflict).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CbsNode {
    pub id: u32,
    pub parent: Option<u32>,
    /// The constraint this node added to its parent's (none at the root).
    pub added: Option<Constraint>,
    pub constraints: Vec<Constraint>,
    /// Each robot's path (polyline through its stops).
    pub paths: Vec<Vec<Point>>,
    /// Each robot's position at t = 0, 1, ….
    pub motions: Vec<Vec<Point>>,
    /// Sum over robots of the step at which each reaches its goal for good.
    pub cost: u64,
    /// The earliest conflict, once the node has been looked at.
    pub conflict: Option<Conflict>,
}

/// What one CBS step did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum CbsEvent {
    /// Planned every robot alone.
    Root { cost: u64 },
    /// Took the cheapest open node: it had `conflict`; `children` are the new nodes
    /// (a child whose robot cannot obey its constraints is dropped).
    Expanded {
        node: u32,
        conflict: Conflict,
        children: Vec<u32>,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum CbsFailure {
    /// A robot has no path even alone.
    NoPath { agent: usize, failure: StageFailure },
    /// The node budget ran out; the cheapest open node's conflict is reported.
    NodeLimit {
        nodes: u32,
        conflict: Option<Conflict>,
    },
    /// Every branch was dropped: no robot could obey its constraints.
    Exhausted { nodes: u32 },
}

/// The conflict-free node.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CbsSolution {
    pub node: u32,
    pub motions: Vec<Vec<Point>>,
    pub paths: Vec<Vec<Point>>,
}

/// Tree-search totals over every low-level call.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LowLevelTotals {
    pub samples: u64,
    pub nodes: u64,
}

pub struct CbsContinuous {
    ws: Arc<Workspace>,
    stops: Vec<Vec<Point>>,
    planners: Vec<Vec<StagePlanner>>,
    tree_params: TreeParams,
    speed: f64,
    radius: f64,
    seed: u64,
    node_limit: u32,
    nodes: Vec<CbsNode>,
    open: BinaryHeap<Reverse<(u64, u32)>>,
    /// Trees of the spatial planning behind each robot's path, per node and robot (shared
    /// between nodes, since most children keep most paths).
    trees: Vec<Vec<Arc<Vec<TreeSnapshot>>>>,
    totals: LowLevelTotals,
    expanded: u32,
    outcome: Option<Result<CbsSolution, CbsFailure>>,
}

impl CbsContinuous {
    /// `stops[i]` are robot i's points to visit (start first), `planners[i]` one planner per
    /// stage. The caller has checked the settings.
    pub fn new(
        ws: Arc<Workspace>,
        stops: Vec<Vec<Point>>,
        planners: Vec<Vec<StagePlanner>>,
        tree_params: TreeParams,
        speed: f64,
        seed: u64,
        node_limit: u32,
    ) -> Self {
        let radius = ws.radius();
        CbsContinuous {
            ws,
            stops,
            planners,
            tree_params,
            speed,
            radius,
            seed,
            node_limit,
            nodes: Vec::new(),
            open: BinaryHeap::new(),
            trees: Vec::new(),
            totals: LowLevelTotals::default(),
            expanded: 0,
            outcome: None,
        }
    }

    pub fn nodes(&self) -> &[CbsNode] {
        &self.nodes
    }

    pub fn totals(&self) -> &LowLevelTotals {
        &self.totals
    }

    /// The trees behind node `id`'s paths, per robot and stage.
    pub fn trees_of(&self, id: u32) -> Vec<TreeSnapshot> {
        self.trees
            .get(id as usize)
            .map(|per_agent| per_agent.iter().flat_map(|t| t.iter().cloned()).collect())
            .unwrap_or_default()
    }

    /// Plans robot `agent`'s path through its stops, each stage with its planner, avoiding
    /// `disks`; the attempt's seed is derived from `attempt`.
    fn plan_path(
        &mut self,
        agent: usize,
        disks: &[Disk],
        attempt: u64,
    ) -> Result<(Vec<Point>, Vec<TreeSnapshot>), StageFailure> {
        let ws = if disks.is_empty() {
            self.ws.clone()
        } else {
            Arc::new(self.ws.with_disks(disks))
        };
        let stops = self.stops[agent].clone();
        let mut stage_paths = Vec::new();
        let mut trees = Vec::new();
        for (k, w) in stops.windows(2).enumerate() {
            let (from, to) = (w[0], w[1]);
            let algo = match self.planners[agent][k] {
                StagePlanner::GridAStar => {
                    let cell = |p: Point| Cell::new(p.x as i32, p.y as i32);
                    let path = grid_astar(&ws, cell(from), cell(to)).ok_or(StageFailure {
                        stage: k,
                        from,
                        to,
                        samples: 0,
                        nodes: 0,
                    })?;
                    stage_paths.push(path);
                    continue;
                }
                StagePlanner::Rrt => TreeAlgo::Rrt,
                StagePlanner::RrtStar => TreeAlgo::RrtStar,
            };
            // Attempt 0 uses the seeds of planning each robot alone, so the root is the plan
            // `rrt` / `rrt-star` would make.
            let task_seed = derive_seed(self.seed, &[agent as u64, attempt]);
            let seed = derive_seed(task_seed, &[k as u64]);
            let mut stage = StageSearch::new(ws.clone(), algo, self.tree_params, from, to, seed);
            while !stage.is_done() {
                stage.step();
            }
            self.totals.samples += stage.samples_done() as u64;
            self.totals.nodes += stage.tree().len() as u64;
            trees.push(TreeSnapshot {
                agent,
                stage: k,
                edges: stage.tree().edges().collect(),
            });
            let path = stage.best_path().ok_or(StageFailure {
                stage: k,
                from,
                to,
                samples: stage.samples_done(),
                nodes: stage.tree().len(),
            })?;
            stage_paths.push(path);
        }
        Ok((join_stages(&stage_paths), trees))
    }

    /// The earliest timing of `path` (waiting on waypoints where needed) that obeys every
    /// constraint on `agent`; `None` if waiting alone cannot do it.
    fn schedule(
        &self,
        agent: usize,
        path: &[Point],
        constraints: &[Constraint],
    ) -> Option<Vec<Point>> {
        let mine: Vec<&Constraint> = constraints.iter().filter(|c| c.agent == agent).collect();
        let w = timed_positions(path, self.speed);
        let last = w.len() - 1;
        // After the last constraint starts or ends, nothing changes with time, so the goal is
        // reachable by then plus one pass along the path, or never.
        let settle = mine
            .iter()
            .map(|c| c.until_t.unwrap_or(c.from_t))
            .max()
            .unwrap_or(0);
        let horizon = settle + w.len() + 1;
        let step_ok =
            |t: usize, a: Point, b: Point| mine.iter().all(|c| !c.active_at(t) || c.clear_of(a, b));
        let parked_ok = |t: usize| {
            mine.iter()
                .all(|c| c.until_t.is_some_and(|u| u < t) || c.clear_of(w[last], w[last]))
        };
        // reach[t][k]: the robot can be at waypoint k at time t.
        let mut reach = vec![vec![false; w.len()]];
        reach[0][0] = true;
        for t in 0..=horizon {
            if reach[t][last] && parked_ok(t) {
                return Some(trace_back(&reach, &w, t, &step_ok));
            }
            let mut next = vec![false; w.len()];
            let mut any = false;
            for k in (0..w.len()).filter(|&k| reach[t][k]) {
                if step_ok(t, w[k], w[k]) {
                    next[k] = true;
                    any = true;
                }
                if k < last && step_ok(t, w[k], w[k + 1]) {
                    next[k + 1] = true;
                    any = true;
                }
            }
            if !any {
                return None;
            }
            reach.push(next);
        }
        None
    }

    /// A path and motion for `agent` that obey `constraints`: the current path retimed if
    /// possible, else a detour round the constraint disks that do not cover one of its stops.
    fn replan(
        &mut self,
        agent: usize,
        current: &[Point],
        constraints: &[Constraint],
        attempt: u64,
    ) -> Option<Replanned> {
        if let Some(m) = self.schedule(agent, current, constraints) {
            return Some((current.to_vec(), m, None));
        }
        let stops = &self.stops[agent];
        let disks: Vec<Disk> = constraints
            .iter()
            .filter(|c| c.agent == agent)
            .filter(|c| stops.iter().all(|&s| s.dist(c.centre) > c.radius))
            .map(|c| Disk {
                centre: c.centre,
                radius: c.radius,
            })
            .collect();
        let (path, trees) = self.plan_path(agent, &disks, attempt).ok()?;
        let m = self.schedule(agent, &path, constraints)?;
        Some((path, m, Some(trees)))
    }

    fn earliest_conflict(&self, motions: &[Vec<Point>]) -> Option<Conflict> {
        let mut best: Option<Conflict> = None;
        for a in 0..motions.len() {
            for b in a + 1..motions.len() {
                if let Some((t, distance)) =
                    first_close_approach(&motions[a], &motions[b], 2.0 * self.radius)
                {
                    if best.is_none_or(|c| t < c.t) {
                        best = Some(Conflict { a, b, t, distance });
                    }
                }
            }
        }
        best
    }

    fn push_node(&mut self, mut node: CbsNode, trees: Vec<Arc<Vec<TreeSnapshot>>>) -> u32 {
        node.cost = node.motions.iter().map(|m| m.len() as u64 - 1).sum();
        node.conflict = self.earliest_conflict(&node.motions);
        let id = node.id;
        self.open.push(Reverse((node.cost, id)));
        self.nodes.push(node);
        self.trees.push(trees);
        id
    }

    fn root(&mut self) -> Result<u64, CbsFailure> {
        let mut paths = Vec::new();
        let mut motions = Vec::new();
        let mut trees = Vec::new();
        for agent in 0..self.stops.len() {
            let (path, t) = self
                .plan_path(agent, &[], 0)
                .map_err(|failure| CbsFailure::NoPath { agent, failure })?;
            motions.push(timed_positions(&path, self.speed));
            paths.push(path);
            trees.push(Arc::new(t));
        }
        let node = CbsNode {
            id: 0,
            parent: None,
            added: None,
            constraints: Vec::new(),
            paths,
            motions,
            cost: 0,
            conflict: None,
        };
        let id = self.push_node(node, trees);
        Ok(self.nodes[id as usize].cost)
    }

    /// The constraint that keeps `agent` clear of `other`'s motion during step t.
    fn constraint_against(&self, agent: usize, other: &[Point], t: usize) -> Constraint {
        let (p, q) = (position_at(other, t), position_at(other, t + 1));
        let parked = t + 1 >= other.len() - 1;
        Constraint {
            agent,
            centre: p.lerp(q, 0.5),
            radius: 2.0 * self.radius + p.dist(q) / 2.0,
            from_t: t,
            until_t: if parked { None } else { Some(t) },
        }
    }

    fn expand(&mut self, id: u32, conflict: Conflict) -> Vec<u32> {
        let parent = self.nodes[id as usize].clone();
        let mut children = Vec::new();
        for (agent, other) in [(conflict.a, conflict.b), (conflict.b, conflict.a)] {
            let c = self.constraint_against(agent, &parent.motions[other], conflict.t);
            let mut constraints = parent.constraints.clone();
            constraints.push(c);
            let child_id = self.nodes.len() as u32;
            let Some((path, motion, new_trees)) =
                self.replan(agent, &parent.paths[agent], &constraints, child_id as u64)
            else {
                continue;
            };
            let mut paths = parent.paths.clone();
            let mut motions = parent.motions.clone();
            paths[agent] = path;
            motions[agent] = motion;
            let mut trees = self.trees[id as usize].clone();
            if let Some(t) = new_trees {
                trees[agent] = Arc::new(t);
            }
            let node = CbsNode {
                id: child_id,
                parent: Some(id),
                added: Some(c),
                constraints,
                paths,
                motions,
                cost: 0,
                conflict: None,
            };
            children.push(self.push_node(node, trees));
        }
        children
    }
}

/// A robot's new path, its timing, and the trees of the detour (`None`: the old path,
/// retimed).
type Replanned = (Vec<Point>, Vec<Point>, Option<Vec<TreeSnapshot>>);

/// Walks back from (t, last waypoint) through reachable states to recover one timing.
fn trace_back(
    reach: &[Vec<bool>],
    w: &[Point],
    t_end: usize,
    step_ok: &dyn Fn(usize, Point, Point) -> bool,
) -> Vec<Point> {
    let mut k = w.len() - 1;
    let mut out = vec![w[k]];
    for t in (0..t_end).rev() {
        // Prefer having moved (arrive as late as the waits allow, wait as early as needed).
        if k > 0 && reach[t][k - 1] && step_ok(t, w[k - 1], w[k]) {
            k -= 1;
        }
        out.push(w[k]);
    }
    out.reverse();
    out
}

impl Stepper for CbsContinuous {
    type Event = CbsEvent;
    type Outcome = Result<CbsSolution, CbsFailure>;

    fn step(&mut self) -> Step<CbsEvent, Self::Outcome> {
        if let Some(o) = &self.outcome {
            return Step::Finished(o.clone());
        }
        if self.nodes.is_empty() {
            return match self.root() {
                Ok(cost) => Step::Working(CbsEvent::Root { cost }),
                Err(f) => {
                    self.outcome = Some(Err(f.clone()));
                    Step::Finished(Err(f))
                }
            };
        }
        let Some(Reverse((_, id))) = self.open.pop() else {
            let f = CbsFailure::Exhausted {
                nodes: self.expanded,
            };
            self.outcome = Some(Err(f.clone()));
            return Step::Finished(Err(f));
        };
        let node = &self.nodes[id as usize];
        let Some(conflict) = node.conflict else {
            let solution = CbsSolution {
                node: id,
                motions: node.motions.clone(),
                paths: node.paths.clone(),
            };
            self.outcome = Some(Ok(solution.clone()));
            return Step::Finished(Ok(solution));
        };
        if self.expanded >= self.node_limit {
            let f = CbsFailure::NodeLimit {
                nodes: self.expanded,
                conflict: Some(conflict),
            };
            self.outcome = Some(Err(f.clone()));
            return Step::Finished(Err(f));
        }
        self.expanded += 1;
        let children = self.expand(id, conflict);
        Step::Working(CbsEvent::Expanded {
            node: id,
            conflict,
            children,
        })
    }
}
