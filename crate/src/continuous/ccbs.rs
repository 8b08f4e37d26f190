//! Continuous-time Conflict-Based Search (CCBS; Andreychuk, Yakovlev, Surynek, Atzmon and
//! Stern, "Multi-agent pathfinding with continuous time", AIJ 2022), built after the
//! reference code (PathPlanning/Continuous-CBS: cbs.cpp, sipp.cpp, heuristic.cpp).
//!
//! Robots are disks of radius r on roadmaps (see [`super::roadmap`]); an action is a straight
//! move between two vertices at constant speed, a wait of any number of whole steps, or the
//! park on the goal. Two robots conflict when their actions bring them closer than 2r
//! (decided exactly, [`super::timed`]). A conflict between robot a doing action m_a and robot
//! b doing m_b is resolved by two children: one where a may not do m_a during m_a's unsafe
//! interval against m_b (the starts from m_a's on at which m_a still collides with m_b; for a
//! wait, the time during which b's disk passes within 2r of the vertex), the other the same
//! for b. The low level ([`super::sipp`]) plans one robot over safe intervals obeying such
//! constraints, so one constraint covers a whole wait however long.
//!
//! The high level expands the cheapest node (sum over robots of the step each parks on its
//! goal; ties to fewer conflicts). Conflicts are prioritised as in the paper: the node's
//! conflicts are classified, earliest first, by replanning both robots with their new
//! constraint — cardinal (both get dearer) before semi-cardinal before the rest — and the
//! replans become the children, so none is done twice.
//!
//! ## The environment contract
//!
//! What the high level needs from the world, and all it needs (as libMultiRobotPlanning's
//! `cbs.hpp` asks of its `Environment`), so a grid CBS could share it:
//!
//! - `low_level(agent, constraints) -> Option<Path>`: the cheapest path of one robot that
//!   obeys every constraint on it (here: [`super::sipp::plan`] on the robot's roadmap);
//! - `path.cost`: a whole number that only grows with constraints (here: the arrival step);
//! - `first_conflict(path_a, path_b) -> Option<Conflict>`: the earliest pair of actions that
//!   collide (here: [`first_conflict`], exact in continuous time);
//! - `constraint(agent, its action, the other action) -> Constraint`: a constraint that
//!   forbids the agent's action over its unsafe interval and nothing that would not collide
//!   (here: [`constraint_against`]).
//!
//! Each step of the [`Stepper`] is one constraint-tree node (the root, or one expansion).
//! [`Ccbs::advance`] does the same work one low-level search at a time, so that the page can
//! spread one node's replanning over several frames.

use super::hybrid::StagePlanner;
use super::roadmap::{grid_block, tree_block, Block, GridMoves, Roadmap};
use super::sipp::{plan as sipp_plan, Avoid, Constraint, TimedPath};
use super::task::StageFailure;
use super::timed::{closest_approach, collide, unsafe_at_vertex, unsafe_starts, Action};
use super::tree::{derive_seed, StageSearch, TreeAlgo, TreeParams};
use super::workspace::Workspace;
use super::TreeSnapshot;
use crate::grid::Cell;
use crate::stepper::{Step, Stepper};
use serde::Serialize;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashSet};
use std::sync::Arc;

/// Robots `a` and `b` come within `distance` (< 2r) of each other at time `t`, doing
/// `action_a` and `action_b`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Conflict {
    pub a: usize,
    pub b: usize,
    pub action_a: Action,
    pub action_b: Action,
    pub t: f64,
    pub distance: f64,
}

/// How resolving a conflict changes the two robots' costs (the paper's classes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Cardinality {
    /// Both robots' paths get dearer.
    Cardinal,
    /// One robot's does.
    SemiCardinal,
    /// Neither: a path as cheap avoids it.
    NonCardinal,
}

/// One node of the constraint tree, kept for the views.
#[derive(Clone, Debug, PartialEq)]
pub struct CbsNode {
    pub id: u32,
    pub parent: Option<u32>,
    /// The constraints this node added to its parent's, all on one robot (none at the
    /// root): the conflicting action's, and with a multi-constraint those of the similar
    /// moves from the same vertex.
    pub added: Vec<Constraint>,
    pub constraints: Vec<Constraint>,
    pub paths: Vec<Arc<TimedPath>>,
    /// Sum over robots of the step each parks on its goal.
    pub cost: u64,
    /// The first conflict of every pair of robots that has one, earliest first.
    pub conflicts: Vec<Conflict>,
    /// The conflict the node was split on and its class, once expanded.
    pub split: Option<(Conflict, Cardinality)>,
}

impl CbsNode {
    /// The conflict to show: the one split on, else the earliest.
    pub fn conflict(&self) -> Option<Conflict> {
        self.split.map(|s| s.0).or(self.conflicts.first().copied())
    }

    /// Each robot's position at t = 0, 1, …, its arrival.
    pub fn motions(&self) -> Vec<Vec<super::geometry::Point>> {
        self.paths.iter().map(|p| p.positions()).collect()
    }
}

/// What one high-level step did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum CbsEvent {
    /// Planned every robot alone.
    Root { cost: u64 },
    /// Split node `node` on `conflict`; `children` are the new nodes (a child whose robot
    /// cannot obey its constraints is dropped).
    Expanded {
        node: u32,
        conflict: Conflict,
        cardinality: Cardinality,
        children: Vec<u32>,
    },
}

/// Why CCBS found no plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum CbsFailure {
    /// A robot has no path even alone.
    NoPath { agent: usize, failure: StageFailure },
    /// The node budget ran out; the cheapest open node's conflict is reported.
    NodeLimit {
        nodes: u32,
        conflict: Option<Box<Conflict>>,
    },
    /// Every branch was dropped: no robot could obey its constraints.
    Exhausted { nodes: u32 },
}

/// The conflict-free node.
#[derive(Clone, Debug, PartialEq)]
pub struct CbsSolution {
    pub node: u32,
    pub paths: Vec<Arc<TimedPath>>,
}

impl CbsSolution {
    /// Each robot's position at every whole step.
    pub fn motions(&self) -> Vec<Vec<super::geometry::Point>> {
        self.paths.iter().map(|p| p.positions()).collect()
    }
}

/// What one call of [`Ccbs::advance`] did.
#[derive(Clone, Debug, PartialEq)]
pub enum Progress {
    /// One piece of a high-level step (a roadmap built, a low-level search); more to come.
    Partial,
    /// A high-level step completed, as [`Stepper::step`] reports it.
    Step(Step<CbsEvent, Result<CbsSolution, CbsFailure>>),
}

/// Most states one low-level search may expand.
const LOW_LEVEL_EXPANSIONS: usize = 100_000;
/// Most conflicts of a node classified before it is split.
const CONFLICTS_CLASSIFIED: usize = 4;

/// Tree-search totals over every roadmap built.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LowLevelTotals {
    pub samples: u64,
    pub nodes: u64,
    /// Low-level (SIPP) searches run.
    pub searches: u64,
}

/// One child of a split: the constraints it adds and its robot's replan (`None`: the robot
/// cannot obey them).
type Side = (Vec<Constraint>, Option<Arc<TimedPath>>);

/// A node being expanded: the conflicts looked at so far and their two replans.
struct Expansion {
    node: u32,
    candidates: Vec<Conflict>,
    /// Per classified conflict: the constraint and the replan for each side.
    replans: Vec<[Side; 2]>,
}

enum Phase {
    /// Building robot i's roadmap.
    Roadmaps(usize),
    /// Planning robot i alone for the root.
    Root(Vec<Arc<TimedPath>>),
    /// Choosing the next node.
    Search,
    Expanding(Expansion),
    Done(Result<CbsSolution, CbsFailure>),
}

/// Everything CCBS is built from.
#[derive(Clone, Debug)]
pub struct CcbsSetup {
    pub ws: Arc<Workspace>,
    /// Per robot: its points to visit, start first.
    pub stops: Vec<Vec<super::geometry::Point>>,
    /// Per robot: one planner per stage.
    pub planners: Vec<Vec<StagePlanner>>,
    pub tree_params: TreeParams,
    pub grid_moves: GridMoves,
    pub speed: f64,
    pub seed: u64,
    pub node_limit: u32,
}

pub struct Ccbs {
    setup: CcbsSetup,
    min_dist: f64,
    maps: Vec<Arc<Roadmap>>,
    trees: Vec<Vec<TreeSnapshot>>,
    nodes: Vec<CbsNode>,
    /// (cost, conflicts, newest first): best first, and among equals the deepest, so a
    /// plateau of equal costs is searched down rather than across.
    open: BinaryHeap<Reverse<(u64, usize, Reverse<u32>)>>,
    /// The constraint sets of every node made, so a node reached again by splitting in
    /// another order is not searched twice.
    seen: HashSet<Vec<ConstraintKey>>,
    totals: LowLevelTotals,
    expanded: u32,
    phase: Phase,
}

impl Ccbs {
    /// The caller has checked the settings and the stops.
    pub fn new(setup: CcbsSetup) -> Self {
        Ccbs {
            min_dist: 2.0 * setup.ws.radius(),
            setup,
            maps: Vec::new(),
            trees: Vec::new(),
            nodes: Vec::new(),
            open: BinaryHeap::new(),
            seen: HashSet::new(),
            totals: LowLevelTotals::default(),
            expanded: 0,
            phase: Phase::Roadmaps(0),
        }
    }

    pub fn nodes(&self) -> &[CbsNode] {
        &self.nodes
    }

    pub fn totals(&self) -> &LowLevelTotals {
        &self.totals
    }

    /// Robot `agent`'s roadmap, once built.
    pub fn roadmap(&self, agent: usize) -> Option<&Roadmap> {
        self.maps.get(agent).map(|m| &**m)
    }

    /// The trees every robot's roadmap was made from.
    pub fn trees(&self) -> Vec<TreeSnapshot> {
        self.trees.iter().flatten().cloned().collect()
    }

    /// Robot `agent`'s roadmap: one block per stage from its planner.
    fn build_roadmap(&mut self, agent: usize) -> Result<Roadmap, StageFailure> {
        let s = &self.setup;
        let stops = &s.stops[agent];
        let mut blocks: Vec<Block> = Vec::new();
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
            let algo = match s.planners[agent][k] {
                StagePlanner::GridAStar => {
                    let block = grid_block(&s.ws, cell_of(from), cell_of(to), s.grid_moves)
                        .ok_or(unreachable(0, 0))?;
                    blocks.push(block);
                    continue;
                }
                StagePlanner::Rrt => TreeAlgo::Rrt,
                StagePlanner::RrtStar => TreeAlgo::RrtStar,
            };
            // The seeds of planning each robot alone (`rrt`, `rrt-star`).
            let seed = derive_seed(derive_seed(s.seed, &[agent as u64, 0]), &[k as u64]);
            let mut stage = StageSearch::new(s.ws.clone(), algo, s.tree_params, from, to, seed);
            // The whole budget even for RRT: the roadmap needs room to give way, not just
            // the first path.
            while stage.samples_done() < s.tree_params.samples {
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
            blocks.push(tree_block(stage.tree(), goal, &s.ws));
        }
        self.trees.push(trees);
        let map = Roadmap::from_blocks(&blocks, s.speed);
        let reach = map.steps_to_finish(0, map.stops()[0]);
        if reach == u32::MAX {
            // Some stage's block does not join its start to its goal (a grid stage whose
            // goal is walled off).
            let stage = (0..map.stages())
                .find(|&k| map.steps_to_finish(k, map.stops()[k]) == u32::MAX)
                .unwrap_or(0);
            return Err(StageFailure {
                stage,
                from: stops[stage],
                to: stops[stage + 1],
                samples: 0,
                nodes: map.len(),
            });
        }
        Ok(map)
    }

    /// Robot `agent`'s cheapest path under `constraints`, breaking ties towards missing the
    /// other robots' paths `others` (its own entry, if there, is skipped).
    fn low_level(
        &mut self,
        agent: usize,
        constraints: &[Constraint],
        others: &[Arc<TimedPath>],
    ) -> Option<Arc<TimedPath>> {
        self.totals.searches += 1;
        let mine: Vec<Constraint> = constraints
            .iter()
            .filter(|c| c.agent == agent)
            .copied()
            .collect();
        let paths: Vec<&TimedPath> = others
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != agent)
            .map(|(_, p)| &**p)
            .collect();
        let avoid = Avoid {
            paths: &paths,
            min_dist: self.min_dist,
        };
        sipp_plan(&self.maps[agent], &mine, avoid, LOW_LEVEL_EXPANSIONS).map(Arc::new)
    }

    fn push_node(&mut self, mut node: CbsNode) -> u32 {
        node.cost = node.paths.iter().map(|p| u64::from(p.cost)).sum();
        node.conflicts = all_conflicts(&node.paths, self.min_dist);
        let id = node.id;
        self.open
            .push(Reverse((node.cost, node.conflicts.len(), Reverse(id))));
        self.nodes.push(node);
        id
    }

    fn finish(&mut self, outcome: Result<CbsSolution, CbsFailure>) -> Progress {
        self.phase = Phase::Done(outcome.clone());
        Progress::Step(Step::Finished(outcome))
    }

    /// One piece of work: a robot's roadmap, one low-level search, or choosing a node.
    pub fn advance(&mut self) -> Progress {
        match std::mem::replace(&mut self.phase, Phase::Search) {
            Phase::Done(outcome) => {
                self.phase = Phase::Done(outcome.clone());
                Progress::Step(Step::Finished(outcome))
            }
            Phase::Roadmaps(agent) => match self.build_roadmap(agent) {
                Ok(map) => {
                    self.maps.push(Arc::new(map));
                    self.phase = if agent + 1 < self.setup.stops.len() {
                        Phase::Roadmaps(agent + 1)
                    } else {
                        Phase::Root(Vec::new())
                    };
                    Progress::Partial
                }
                Err(failure) => self.finish(Err(CbsFailure::NoPath { agent, failure })),
            },
            Phase::Root(mut paths) => {
                let agent = paths.len();
                let before: Vec<Arc<TimedPath>> = paths.clone();
                let Some(path) = self.low_level(agent, &[], &before) else {
                    let stops = &self.setup.stops[agent];
                    let failure = StageFailure {
                        stage: 0,
                        from: stops[0],
                        to: stops[stops.len() - 1],
                        samples: 0,
                        nodes: self.maps[agent].len(),
                    };
                    return self.finish(Err(CbsFailure::NoPath { agent, failure }));
                };
                paths.push(path);
                if paths.len() < self.setup.stops.len() {
                    self.phase = Phase::Root(paths);
                    return Progress::Partial;
                }
                let root = CbsNode {
                    id: 0,
                    parent: None,
                    added: Vec::new(),
                    constraints: Vec::new(),
                    paths,
                    cost: 0,
                    conflicts: Vec::new(),
                    split: None,
                };
                self.push_node(root);
                let cost = self.nodes[0].cost;
                Progress::Step(Step::Working(CbsEvent::Root { cost }))
            }
            Phase::Search => self.choose(),
            Phase::Expanding(x) => self.classify(x),
        }
    }

    /// Takes the cheapest open node: the solution if it has no conflict, else starts
    /// expanding it.
    fn choose(&mut self) -> Progress {
        let Some(Reverse((_, _, Reverse(id)))) = self.open.pop() else {
            let nodes = self.expanded;
            return self.finish(Err(CbsFailure::Exhausted { nodes }));
        };
        let node = &self.nodes[id as usize];
        if node.conflicts.is_empty() {
            let solution = CbsSolution {
                node: id,
                paths: node.paths.clone(),
            };
            return self.finish(Ok(solution));
        }
        if self.expanded >= self.setup.node_limit {
            let failure = CbsFailure::NodeLimit {
                nodes: self.expanded,
                conflict: node.conflicts.first().copied().map(Box::new),
            };
            return self.finish(Err(failure));
        }
        self.expanded += 1;
        let candidates = node
            .conflicts
            .iter()
            .take(CONFLICTS_CLASSIFIED)
            .copied()
            .collect();
        self.phase = Phase::Expanding(Expansion {
            node: id,
            candidates,
            replans: Vec::new(),
        });
        Progress::Partial
    }

    /// One low-level search towards classifying the node's conflicts; splits the node once
    /// a cardinal conflict is found or every candidate is classified.
    fn classify(&mut self, mut x: Expansion) -> Progress {
        let k = x.replans.len();
        let conflict = x.candidates[k];
        let [ca, cb] = self.split_constraints(&conflict);
        let with = |c: &[Constraint]| {
            let mut all = self.nodes[x.node as usize].constraints.clone();
            all.extend_from_slice(c);
            all
        };
        let (all_a, all_b) = (with(&ca), with(&cb));
        let others = self.nodes[x.node as usize].paths.clone();
        // One conflict's two searches per call.
        let pa = self.low_level(conflict.a, &all_a, &others);
        let pb = self.low_level(conflict.b, &all_b, &others);
        x.replans.push([(ca, pa), (cb, pb)]);
        let class = self.cardinality(x.node, &conflict, &x.replans[k]);
        let done = class == Cardinality::Cardinal || x.replans.len() == x.candidates.len();
        if !done {
            self.phase = Phase::Expanding(x);
            return Progress::Partial;
        }
        let classes: Vec<Cardinality> = (0..x.replans.len())
            .map(|i| self.cardinality(x.node, &x.candidates[i], &x.replans[i]))
            .collect();
        let pick = [Cardinality::Cardinal, Cardinality::SemiCardinal]
            .iter()
            .find_map(|c| classes.iter().position(|k| k == c))
            .unwrap_or(0);
        let (conflict, class) = (x.candidates[pick], classes[pick]);
        let sides = x.replans.swap_remove(pick);
        self.nodes[x.node as usize].split = Some((conflict, class));
        let mut children = Vec::new();
        for (agent, (c, path)) in [conflict.a, conflict.b].into_iter().zip(sides) {
            let Some(path) = path else { continue };
            let parent = &self.nodes[x.node as usize];
            let mut constraints = parent.constraints.clone();
            constraints.extend_from_slice(&c);
            if !self.seen.insert(constraint_set_key(&constraints)) {
                continue;
            }
            let parent = &self.nodes[x.node as usize];
            let mut paths = parent.paths.clone();
            paths[agent] = path;
            let child = CbsNode {
                id: self.nodes.len() as u32,
                parent: Some(x.node),
                added: c,
                constraints,
                paths,
                cost: 0,
                conflicts: Vec::new(),
                split: None,
            };
            children.push(self.push_node(child));
        }
        Progress::Step(Step::Working(CbsEvent::Expanded {
            node: x.node,
            conflict,
            cardinality: class,
            children,
        }))
    }

    fn cardinality(&self, node: u32, c: &Conflict, sides: &[Side; 2]) -> Cardinality {
        let paths = &self.nodes[node as usize].paths;
        let dearer = |agent: usize, p: &Option<Arc<TimedPath>>| {
            p.as_ref().is_none_or(|p| p.cost > paths[agent].cost)
        };
        match (dearer(c.a, &sides[0].1), dearer(c.b, &sides[1].1)) {
            (true, true) => Cardinality::Cardinal,
            (false, false) => Cardinality::NonCardinal,
            _ => Cardinality::SemiCardinal,
        }
    }
}

impl Ccbs {
    /// The two children's constraints for `c`. Two moves get multi-constraints (Andreychuk
    /// et al. 2021, the reference's `get_multiconstraint`): the sets A ∋ a and B ∋ b of moves
    /// from the same vertices at the same start in which every move of A collides with every
    /// move of B, and each move of A is forbidden until its first start that is safe against
    /// every move of B (and the other way round). Any solution that starts a move of A and
    /// a move of B inside their intervals would collide, so the split loses no solution.
    /// A wait or the park gets the single vertex constraint.
    fn split_constraints(&self, c: &Conflict) -> [Vec<Constraint>; 2] {
        let (a, b, d) = (c.action_a, c.action_b, self.min_dist);
        if a.is_wait() || b.is_wait() {
            return [
                vec![constraint_against(c.a, &a, &b, d)],
                vec![constraint_against(c.b, &b, &a, d)],
            ];
        }
        let (more_a, more_b) = (
            similar_moves(&self.maps[c.a], &a),
            similar_moves(&self.maps[c.b], &b),
        );
        let (mut set_a, mut set_b) = (vec![a], vec![b]);
        for i in 0..more_a.len().max(more_b.len()) {
            if let Some(x) = more_a.get(i) {
                if set_b.iter().all(|y| collide(x, y, d)) {
                    set_a.push(*x);
                }
            }
            if let Some(y) = more_b.get(i) {
                if set_a.iter().all(|x| collide(x, y, d)) {
                    set_b.push(*y);
                }
            }
        }
        let forbid = |agent: usize, mine: &[Action], other: &[Action]| -> Vec<Constraint> {
            mine.iter()
                .map(|m| {
                    let hi = other
                        .iter()
                        .map(|o| unsafe_starts(m, o, d).unwrap_or(u32::MAX))
                        .min()
                        .unwrap_or(u32::MAX);
                    Constraint {
                        agent,
                        u: m.u,
                        v: m.v,
                        from: m.from,
                        to: m.to,
                        lo: f64::from(m.t0),
                        hi: (hi != u32::MAX).then_some(f64::from(hi)),
                    }
                })
                .collect()
        };
        [forbid(c.a, &set_a, &set_b), forbid(c.b, &set_b, &set_a)]
    }
}

/// A constraint as exact bits, for telling constraint sets apart.
type ConstraintKey = (usize, u32, u32, u64, Option<u64>);

/// The constraint set in a canonical order.
fn constraint_set_key(constraints: &[Constraint]) -> Vec<ConstraintKey> {
    let mut key: Vec<ConstraintKey> = constraints
        .iter()
        .map(|c| (c.agent, c.u, c.v, c.lo.to_bits(), c.hi.map(f64::to_bits)))
        .collect();
    key.sort_unstable();
    key.dedup();
    key
}

/// The other moves the robot could have started instead of `m`: from the same vertex, at
/// the same time, along the other edges of the same stage's block.
fn similar_moves(map: &Roadmap, m: &Action) -> Vec<Action> {
    let edges = map.edges_from(m.u);
    let Some(stage) = edges.iter().find(|e| e.to == m.v).map(|e| e.stage) else {
        return Vec::new();
    };
    edges
        .iter()
        .filter(|e| e.stage == stage && e.to != m.v)
        .map(|e| Action {
            u: m.u,
            v: e.to,
            from: m.from,
            to: map.point(e.to),
            t0: m.t0,
            t1: Some(m.t0 + e.steps),
        })
        .collect()
}

impl Stepper for Ccbs {
    type Event = CbsEvent;
    type Outcome = Result<CbsSolution, CbsFailure>;

    fn step(&mut self) -> Step<CbsEvent, Self::Outcome> {
        loop {
            if let Progress::Step(step) = self.advance() {
                return step;
            }
        }
    }
}

/// The earliest collision between two robots' paths, found by walking both action lists in
/// time order and testing every pair of actions that overlap in time.
pub fn first_conflict(
    a: usize,
    pa: &TimedPath,
    b: usize,
    pb: &TimedPath,
    min_dist: f64,
) -> Option<Conflict> {
    let (mut i, mut j) = (0, 0);
    while i < pa.actions.len() && j < pb.actions.len() {
        let (x, y) = (&pa.actions[i], &pb.actions[j]);
        if collide(x, y, min_dist) {
            let (t, distance) = closest_approach(x, y)?;
            return Some(Conflict {
                a,
                b,
                action_a: *x,
                action_b: *y,
                t,
                distance,
            });
        }
        match (x.t1, y.t1) {
            (None, None) => return None,
            (Some(ex), Some(ey)) if ex == ey => {
                i += 1;
                j += 1;
            }
            (Some(ex), ey) if ey.is_none_or(|ey| ex < ey) => i += 1,
            _ => j += 1,
        }
    }
    None
}

/// The first conflict of every pair of robots, earliest first (ties by robots).
pub fn all_conflicts(paths: &[Arc<TimedPath>], min_dist: f64) -> Vec<Conflict> {
    let mut out = Vec::new();
    for a in 0..paths.len() {
        for b in a + 1..paths.len() {
            out.extend(first_conflict(a, &paths[a], b, &paths[b], min_dist));
        }
    }
    out.sort_by(|x, y| x.t.total_cmp(&y.t).then((x.a, x.b).cmp(&(y.a, y.b))));
    out
}

/// The constraint that forbids `agent`'s action `mine` over its unsafe interval against
/// `other`: for a move, the steps it may not start at; for a wait or the park, the time
/// during which the vertex is unsafe.
pub fn constraint_against(
    agent: usize,
    mine: &Action,
    other: &Action,
    min_dist: f64,
) -> Constraint {
    let (lo, hi) = if mine.is_wait() {
        unsafe_at_vertex(mine.from, other, min_dist).unwrap_or_else(|| {
            // Only round-off can bring two colliding actions here: forbid a sliver round
            // the moment of closest approach.
            let t = closest_approach(mine, other).map_or(f64::from(mine.t0), |c| c.0);
            (t - 1e-6, Some(t + 1e-6))
        })
    } else {
        let hi = unsafe_starts(mine, other, min_dist);
        (f64::from(mine.t0), hi.map(f64::from))
    };
    Constraint {
        agent,
        u: mine.u,
        v: mine.v,
        from: mine.from,
        to: mine.to,
        lo,
        hi,
    }
}

/// The cell whose centre is `p` (stops are cell centres).
fn cell_of(p: super::geometry::Point) -> Cell {
    Cell::new(p.x.round() as i32, p.y.round() as i32)
}
