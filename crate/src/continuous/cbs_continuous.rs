//! Conflict-Based Search in continuous space and time, with RRT, RRT* or grid A* per stage
//! as the low level.
//!
//! Robots move along the edges of their roadmaps (each stage's RRT / RRT* tree, or the grid
//! for grid-A* stages) at no more than the nominal speed, one waypoint per time step, and
//! may wait on any roadmap node. A conflict is two robots closer than 2r at some moment
//! (found exactly, step by step). Resolving it at step [t, t + 1] between robots a and b
//! makes two children: in one, a must keep out of the disk that holds every point within 2r
//! of b's motion during that step; in the other, the same with a and b swapped. The low
//! level (`roadmap::plan_in_time`) obeys constraints by waiting or by detouring along other
//! roadmap edges; if the trees hold no way round, they are grown again with the constraint
//! disks as obstacles. When the conflicting robot is already parked on its goal, the
//! constraint holds from t on, since the parked robot stays there in this branch; this
//! prunes some plans in which the other robot could have passed later (a known
//! incompleteness).

use super::geometry::{point_segment_distance, Point};
use super::hybrid::{grid_astar, StagePlanner};
use super::motion::{first_close_approach, position_at};
use super::roadmap::{plan_in_time, Roadmap};
use super::task::StageFailure;
use super::tree::{derive_seed, StageSearch, TreeAlgo, TreeParams};
use super::workspace::{Disk, Workspace};
use super::TreeSnapshot;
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
    pub(crate) fn active_at(&self, t: usize) -> bool {
        t >= self.from_t && self.until_t.is_none_or(|u| t <= u)
    }

    pub(crate) fn clear_of(&self, a: Point, b: Point) -> bool {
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
}

/// A robot's roadmaps, one per stage; shared between CBS nodes, since most children keep
/// most robots' roadmaps.
type AgentMaps = Arc<Vec<Arc<Roadmap>>>;

/// Most states one low-level search may expand.
const LOW_LEVEL_EXPANSIONS: usize = 200_000;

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
    /// The roadmaps and the trees they came from, per node and robot.
    maps: Vec<Vec<AgentMaps>>,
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
            maps: Vec::new(),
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

    /// Builds robot `agent`'s roadmap for each stage: its grid, or a tree grown by its
    /// planner round `disks`; the attempt's seed is derived from `attempt`.
    fn plan_roadmaps(
        &mut self,
        agent: usize,
        disks: &[Disk],
        attempt: u64,
    ) -> Result<(Vec<Arc<Roadmap>>, Vec<TreeSnapshot>), StageFailure> {
        let ws = if disks.is_empty() {
            self.ws.clone()
        } else {
            Arc::new(self.ws.with_disks(disks))
        };
        let stops = self.stops[agent].clone();
        let mut maps = Vec::new();
        let mut trees = Vec::new();
        for (k, w) in stops.windows(2).enumerate() {
            let (from, to) = (w[0], w[1]);
            let unreachable = |samples, nodes| StageFailure {
                stage: k,
                from,
                to,
                samples,
                nodes,
            };
            let algo = match self.planners[agent][k] {
                StagePlanner::GridAStar => {
                    // The grid needs no detour round disks: waiting and moving on it already
                    // reach every cell.
                    let cell = |p: Point| Cell::new(p.x as i32, p.y as i32);
                    grid_astar(&self.ws, cell(from), cell(to)).ok_or(unreachable(0, 0))?;
                    maps.push(Arc::new(Roadmap::grid(
                        self.ws.clone(),
                        cell(from),
                        cell(to),
                        self.speed,
                    )));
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
            let goal = stage
                .goal_node()
                .ok_or(unreachable(stage.samples_done(), stage.tree().len()))?;
            maps.push(Arc::new(Roadmap::from_tree(stage.tree(), goal, self.speed)));
        }
        Ok((maps, trees))
    }

    /// A motion for `agent` that obeys `constraints` on its current roadmaps, or else on
    /// trees grown again round the constraint disks that do not cover one of its stops.
    fn replan(
        &mut self,
        agent: usize,
        current: &AgentMaps,
        constraints: &[Constraint],
        attempt: u64,
    ) -> Option<Replanned> {
        let mine: Vec<Constraint> = constraints
            .iter()
            .filter(|c| c.agent == agent)
            .copied()
            .collect();
        if let Some(m) = plan_in_time(current, &mine, LOW_LEVEL_EXPANSIONS) {
            return Some((m, None));
        }
        if self.planners[agent]
            .iter()
            .all(|&p| p == StagePlanner::GridAStar)
        {
            return None;
        }
        let stops = &self.stops[agent];
        let disks: Vec<Disk> = mine
            .iter()
            .filter(|c| stops.iter().all(|&s| s.dist(c.centre) > c.radius))
            .map(|c| Disk {
                centre: c.centre,
                radius: c.radius,
            })
            .collect();
        let (maps, trees) = self.plan_roadmaps(agent, &disks, attempt).ok()?;
        let maps = Arc::new(maps);
        let m = plan_in_time(&maps, &mine, LOW_LEVEL_EXPANSIONS)?;
        Some((m, Some((maps, trees))))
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

    fn push_node(
        &mut self,
        mut node: CbsNode,
        maps: Vec<AgentMaps>,
        trees: Vec<Arc<Vec<TreeSnapshot>>>,
    ) -> u32 {
        node.cost = node.motions.iter().map(|m| m.len() as u64 - 1).sum();
        node.conflict = self.earliest_conflict(&node.motions);
        let id = node.id;
        self.open.push(Reverse((node.cost, id)));
        self.nodes.push(node);
        self.maps.push(maps);
        self.trees.push(trees);
        id
    }

    fn root(&mut self) -> Result<u64, CbsFailure> {
        let mut motions = Vec::new();
        let mut maps = Vec::new();
        let mut trees = Vec::new();
        for agent in 0..self.stops.len() {
            let (m, t) = self
                .plan_roadmaps(agent, &[], 0)
                .map_err(|failure| CbsFailure::NoPath { agent, failure })?;
            let motion = plan_in_time(&m, &[], LOW_LEVEL_EXPANSIONS).ok_or(CbsFailure::NoPath {
                agent,
                failure: StageFailure {
                    stage: 0,
                    from: self.stops[agent][0],
                    to: self.stops[agent][self.stops[agent].len() - 1],
                    samples: 0,
                    nodes: 0,
                },
            })?;
            motions.push(motion);
            maps.push(Arc::new(m));
            trees.push(Arc::new(t));
        }
        let node = CbsNode {
            id: 0,
            parent: None,
            added: None,
            constraints: Vec::new(),
            motions,
            cost: 0,
            conflict: None,
        };
        let id = self.push_node(node, maps, trees);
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
            let current = self.maps[id as usize][agent].clone();
            let Some((motion, regrown)) =
                self.replan(agent, &current, &constraints, child_id as u64)
            else {
                continue;
            };
            let mut motions = parent.motions.clone();
            motions[agent] = motion;
            let mut maps = self.maps[id as usize].clone();
            let mut trees = self.trees[id as usize].clone();
            if let Some((m, t)) = regrown {
                maps[agent] = m;
                trees[agent] = Arc::new(t);
            }
            let node = CbsNode {
                id: child_id,
                parent: Some(id),
                added: Some(c),
                constraints,
                motions,
                cost: 0,
                conflict: None,
            };
            children.push(self.push_node(node, maps, trees));
        }
        children
    }
}

/// A robot's new motion, and the roadmaps and trees it was grown again on (`None`: the old
/// ones sufficed).
type Replanned = (Vec<Point>, Option<(AgentMaps, Vec<TreeSnapshot>)>);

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
