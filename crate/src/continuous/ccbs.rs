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
//! goal, plus the high-level heuristic; ties to fewer conflicts). The improvements of
//! Andreychuk et al. (AAAI 2021), each switchable ([`CcbsOptions`]): conflicts are
//! prioritised — classified, earliest first, by replanning both robots with their new
//! constraint, cardinal (both get dearer) before semi-cardinal before the rest, the replans
//! becoming the children so none is done twice; disjoint splitting (positive constraints,
//! [`super::split`]); and the greedy high-level heuristic over the conflicting pairs,
//! evaluated lazily when a node comes up. Besides: bypass (Boyarski et al. 2015), pairwise
//! bounds in the heuristic from a small two-robot CCBS (Li et al. 2019), and keep-clear
//! splits for conflicts that are not cardinal ([`super::split::keep_clear_split`]: one
//! robot must keep clear of the other's move as a whole).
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
//!   (here: [`super::split::constraint_against`]).
//!
//! Each step of the [`Stepper`] is one constraint-tree node (the root, or one expansion).
//! [`Ccbs::advance`] does the same work one piece at a time (500 tree samples of a roadmap,
//! or one low-level search), so that the page can spread one node over several frames.

pub use super::ccbs_conflict::{all_conflicts, first_conflict, Cardinality, Conflict};
use super::ccbs_roadmaps::RoadmapBuild;
use super::hybrid::StagePlanner;
use super::roadmap::{GridMoves, Roadmap};
use super::sipp::{plan as sipp_plan, Avoid, Constraint, TimedPath};
use super::split::{constraint_set_key, keep_clear_split, split, ConstraintKey, Split};
use super::task::StageFailure;
use super::tree::TreeParams;
use super::workspace::Workspace;
use super::TreeSnapshot;
use crate::stepper::{Step, Stepper};
use serde::Serialize;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::sync::Arc;

/// The CBS improvements of Andreychuk et al. (AAAI 2021), each switchable (all on by
/// default; the brute-force optimality test runs every combination).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct CcbsOptions {
    /// Disjoint splitting: one child forbids a move over its unsafe interval, the other
    /// makes the robot take it inside that interval (a positive constraint), so the two
    /// subtrees share no solution.
    pub disjoint_splitting: bool,
    /// Conflict prioritisation: split on a cardinal conflict (both robots get dearer) before
    /// a semi-cardinal one before the rest, found by replanning both robots; off: the
    /// earliest conflict.
    pub prioritise: bool,
    /// The high-level heuristic: every conflict of a node is classified, each conflicting
    /// pair bounded by the larger of its cardinal conflict's least cost increase (the
    /// reference's `hlh_type` 2) and a two-robot CCBS's bound on the pair's joint cost (a
    /// weighted dependency graph, Li et al. 2019), and the greedy sum over robot-disjoint
    /// pairs is added to the node's cost before it is expanded.
    pub heuristic: bool,
    /// Bypass (Boyarski et al., IJCAI 2015): a replan made while classifying a node's
    /// conflicts that costs no more than the robot's path there and leaves the node with
    /// fewer conflicting pairs replaces that path in the node instead of splitting (it obeys
    /// the node's constraints and the child's, so the node's cost and solutions are
    /// unchanged).
    pub bypass: bool,
    /// Keep-clear splits ([`super::split::keep_clear_split`]) for conflicts that are not
    /// cardinal: the robot whose replan got no dearer must keep clear of the other robot's
    /// move as a whole (every way of meeting it forbidden at once), the other child delays
    /// that move by one step.
    pub keep_clear: bool,
}

impl Default for CcbsOptions {
    fn default() -> Self {
        CcbsOptions {
            disjoint_splitting: true,
            prioritise: true,
            heuristic: true,
            bypass: true,
            keep_clear: true,
        }
    }
}

/// One node of the constraint tree, kept for the views.
#[derive(Clone, Debug, PartialEq)]
pub struct CbsNode {
    /// The node's number: the root is 0, the rest count up in creation order.
    pub id: u32,
    /// The node this one was split from; `None` for the root.
    pub parent: Option<u32>,
    /// The constraints this node added to its parent's, all on one robot (none at the
    /// root): the conflicting action's, and with a multi-constraint those of the similar
    /// moves from the same vertex.
    pub added: Vec<Constraint>,
    /// Every constraint in force at this node: its ancestors' and its own `added`.
    pub constraints: Vec<Constraint>,
    /// One timed path per robot, in the scenario's order, obeying `constraints`.
    pub paths: Vec<Arc<TimedPath>>,
    /// Sum over robots of the step each parks on its goal.
    pub cost: u64,
    /// The high-level heuristic: a lower bound on what resolving the node's conflicts adds
    /// to `cost` (0 until the node's conflicts are classified, or without the heuristic).
    pub h: u64,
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
    Root {
        /// The root's cost: the sum over robots of the step each parks on its goal.
        cost: u64,
    },
    /// Split node `node` on `conflict`; `children` are the new nodes (a child whose robot
    /// cannot obey its constraints is dropped).
    Expanded {
        /// The node that was expanded.
        node: u32,
        /// The conflict it was split on.
        conflict: Conflict,
        /// How the conflict was classified before the split (cardinal, semi-cardinal or neither).
        cardinality: Cardinality,
        /// The ids of the children kept.
        children: Vec<u32>,
    },
}

/// Why CCBS found no plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum CbsFailure {
    /// A robot has no path even alone.
    NoPath {
        /// The robot without a path (index in the scenario's robot list, 0-based).
        agent: usize,
        /// Why its stage planner failed.
        failure: StageFailure,
    },
    /// The node budget ran out; the cheapest open node's conflict is reported.
    NodeLimit {
        /// How many nodes had been expanded when the limit was hit.
        nodes: u32,
        /// The conflict of the cheapest open node, if there was one (boxed to keep the type small).
        conflict: Option<Box<Conflict>>,
    },
    /// Every branch was dropped: no robot could obey its constraints.
    Exhausted {
        /// How many nodes had been expanded when the open list ran dry.
        nodes: u32,
    },
}

/// The conflict-free node.
#[derive(Clone, Debug, PartialEq)]
pub struct CbsSolution {
    /// The id of the constraint-tree node that holds the solution.
    pub node: u32,
    /// One timed path per robot, in the scenario's order, free of conflicts.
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
/// Most high-level expansions of the two-robot CCBS behind a pairwise bound of the
/// heuristic.
const PAIR_NODES: u32 = 32;
/// Most conflicts of a node classified before it is split, when prioritising without the
/// heuristic (which classifies every conflict).
const CONFLICTS_CLASSIFIED: usize = 4;

/// Tree-search totals over every roadmap built.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LowLevelTotals {
    /// Tree samples drawn while building the roadmaps.
    pub samples: u64,
    /// Tree nodes the roadmaps' trees ended with.
    pub nodes: u64,
    /// Low-level (SIPP) searches run.
    pub searches: u64,
}

/// A conflict's split and each side's replan (`None`: the robot cannot obey it).
struct Classified {
    split: Split,
    replans: [Option<Arc<TimedPath>>; 2],
    class: Cardinality,
}

/// A node being expanded: the conflicts looked at so far, split and replanned.
struct Expansion {
    node: u32,
    candidates: Vec<Conflict>,
    classified: Vec<Classified>,
    /// The next conflict's split and robot a's replan, before robot b's.
    half: Option<(Split, Option<Arc<TimedPath>>)>,
}

enum Phase {
    /// Building a robot's roadmap (robots in order).
    Roadmaps(RoadmapBuild),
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
    /// The free space the robots' disks move in, with their radius.
    pub ws: Arc<Workspace>,
    /// Per robot: its points to visit, start first.
    pub stops: Vec<Vec<super::geometry::Point>>,
    /// Per robot: one planner per stage.
    pub planners: Vec<Vec<StagePlanner>>,
    /// The RRT / RRT* settings for stages planned by a tree.
    pub tree_params: TreeParams,
    /// How cells are joined on stages planned over the grid.
    pub grid_moves: GridMoves,
    /// Nominal speed in cells per time step, the same for every robot; sets how long each roadmap
    /// edge takes.
    pub speed: f64,
    /// Base seed of the trees' random streams, so a run can be repeated.
    pub seed: u64,
    /// Most high-level nodes expanded before giving up with [`CbsFailure::NodeLimit`].
    pub node_limit: u32,
    /// Which CCBS improvements are on.
    pub options: CcbsOptions,
}

/// The CCBS search as a stepper: it first builds each robot's roadmap (a piece of work per
/// [`Ccbs::advance`]), plans the root, then expands one constraint-tree node per step.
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
    /// Nodes put back on the open list with their heuristic, and their classified
    /// conflicts, to be split without replanning again when they come up.
    evaluated: HashMap<u32, Expansion>,
    totals: LowLevelTotals,
    expanded: u32,
    /// Paths replaced by bypass so far.
    bypasses: u32,
    /// The f of the node chosen last (the least on the open list when it was chosen).
    last_f: u64,
    /// Pairwise lower bounds already found: (robot a, robot b, their constraints) → least
    /// sum of the two robots' costs.
    pair_bounds: HashMap<(usize, usize, Vec<ConstraintKey>), u64>,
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
            evaluated: HashMap::new(),
            totals: LowLevelTotals::default(),
            expanded: 0,
            bypasses: 0,
            last_f: 0,
            pair_bounds: HashMap::new(),
            phase: Phase::Roadmaps(RoadmapBuild::new(0)),
        }
    }

    /// Every constraint-tree node made so far, by id.
    pub fn nodes(&self) -> &[CbsNode] {
        &self.nodes
    }

    /// How many times a node's path was replaced by bypass instead of splitting.
    pub fn bypasses(&self) -> u32 {
        self.bypasses
    }

    /// The low-level totals so far (samples, tree nodes, SIPP searches).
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
        self.open.push(Reverse((
            node.cost + node.h,
            node.conflicts.len(),
            Reverse(id),
        )));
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
            Phase::Roadmaps(mut b) => match b.build_piece(&self.setup, &mut self.totals) {
                Ok(None) => {
                    self.phase = Phase::Roadmaps(b);
                    Progress::Partial
                }
                Ok(Some(map)) => {
                    self.maps.push(Arc::new(map));
                    self.trees.push(b.trees);
                    let next = b.agent + 1;
                    self.phase = if next < self.setup.stops.len() {
                        Phase::Roadmaps(RoadmapBuild::new(next))
                    } else {
                        Phase::Root(Vec::new())
                    };
                    Progress::Partial
                }
                Err(failure) => {
                    let agent = b.agent;
                    self.finish(Err(CbsFailure::NoPath { agent, failure }))
                }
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
                    h: 0,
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
    /// expanding it (or splits it at once if its conflicts were classified before).
    fn choose(&mut self) -> Progress {
        let Some(Reverse((f, _, Reverse(id)))) = self.open.pop() else {
            let nodes = self.expanded;
            return self.finish(Err(CbsFailure::Exhausted { nodes }));
        };
        self.last_f = f;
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
        if let Some(x) = self.evaluated.remove(&id) {
            return self.expand(x);
        }
        let count = self.classified_count(node.conflicts.len());
        let node = &self.nodes[id as usize];
        let candidates = node.conflicts.iter().take(count).copied().collect();
        self.phase = Phase::Expanding(Expansion {
            node: id,
            candidates,
            classified: Vec::new(),
            half: None,
        });
        Progress::Partial
    }

    /// One low-level search towards classifying the node's conflicts;
    /// once done (a cardinal conflict found when prioritising without the heuristic, or
    /// every candidate classified), puts the node back with its heuristic if that raised
    /// it, else splits it.
    fn classify(&mut self, mut x: Expansion) -> Progress {
        let conflict = x.candidates[x.classified.len()];
        let node = &self.nodes[x.node as usize];
        let constraints = node.constraints.clone();
        let others = node.paths.clone();
        let with = |c: &[Constraint]| {
            let mut all = constraints.clone();
            all.extend_from_slice(c);
            all
        };
        // Robot a's search in one call, robot b's in the next.
        let Some((sides, pa)) = x.half.take() else {
            let maps = [&*self.maps[conflict.a], &*self.maps[conflict.b]];
            let disjoint = self.setup.options.disjoint_splitting;
            let sides = split(maps, &conflict, self.min_dist, &constraints, disjoint);
            let pa = self.low_level(conflict.a, &with(&sides.negative[0]), &others);
            if self.bypass(&x, conflict.a, &pa) {
                return Progress::Partial;
            }
            x.half = Some((sides, pa));
            self.phase = Phase::Expanding(x);
            return Progress::Partial;
        };
        let pb = self.low_level(conflict.b, &with(&sides.negative[1]), &others);
        if self.bypass(&x, conflict.b, &pb) {
            return Progress::Partial;
        }
        let replans = [pa, pb];
        let class = self.cardinality(x.node, &conflict, &replans);
        x.classified.push(Classified {
            split: sides,
            replans,
            class,
        });
        let o = self.setup.options;
        let cardinal_found = class == Cardinality::Cardinal && !o.heuristic;
        if !cardinal_found && x.classified.len() < x.candidates.len() {
            self.phase = Phase::Expanding(x);
            return Progress::Partial;
        }
        if o.heuristic {
            let Some(h) = self.heuristic(&x) else {
                // Some conflict neither robot can resolve: no solution below this node.
                return Progress::Partial;
            };
            let node = &mut self.nodes[x.node as usize];
            if h > node.h {
                node.h = h;
                let key = (node.cost + h, node.conflicts.len(), Reverse(x.node));
                self.open.push(Reverse(key));
                self.evaluated.insert(x.node, x);
                return Progress::Partial;
            }
        }
        self.expand(x)
    }

    /// Bypass: if `replan` (robot `agent`'s path under the node's constraints and one
    /// child's) costs no more than its path in node `x.node` and leaves fewer conflicting
    /// pairs, it becomes the node's path and the node's classification starts again with
    /// its new conflicts (`true`). Each bypass lowers the node's conflict count, so it ends.
    fn bypass(&mut self, x: &Expansion, agent: usize, replan: &Option<Arc<TimedPath>>) -> bool {
        if !self.setup.options.bypass {
            return false;
        }
        let Some(p) = replan else { return false };
        let node = &self.nodes[x.node as usize];
        if p.cost > node.paths[agent].cost {
            return false;
        }
        let mut paths = node.paths.clone();
        paths[agent] = p.clone();
        let conflicts = all_conflicts(&paths, self.min_dist);
        if conflicts.len() >= node.conflicts.len() {
            return false;
        }
        self.bypasses += 1;
        let id = x.node;
        let count = self.classified_count(conflicts.len());
        let candidates = conflicts.iter().take(count).copied().collect();
        let node = &mut self.nodes[id as usize];
        node.paths = paths;
        node.conflicts = conflicts;
        self.phase = if node.conflicts.is_empty() {
            // The node is now a solution: back on the open list at its cost.
            self.open.push(Reverse((node.cost, 0, Reverse(id))));
            Phase::Search
        } else {
            Phase::Expanding(Expansion {
                node: id,
                candidates,
                classified: Vec::new(),
                half: None,
            })
        };
        true
    }

    /// How many of a node's `conflicts` conflicts are classified before it is split.
    fn classified_count(&self, conflicts: usize) -> usize {
        let o = self.setup.options;
        if o.heuristic {
            conflicts
        } else if o.prioritise {
            CONFLICTS_CLASSIFIED
        } else {
            1
        }
    }

    /// The greedy high-level heuristic over the node's conflicting pairs (`None`: some
    /// conflict has no replan on either side, so the node has no solution). A pair's bound
    /// is the larger of its cardinal conflict's least cost rise and what a small CCBS over
    /// the two robots alone ([`Ccbs::pair_bound`]) proves their joint cost exceeds their
    /// paths' (the weighted dependency graph of Li et al., IJCAI 2019); robot-disjoint pairs
    /// add up, largest first.
    fn heuristic(&mut self, x: &Expansion) -> Option<u64> {
        let mut bounds = Vec::new();
        for (c, k) in x.candidates.iter().zip(&x.classified) {
            let paths = &self.nodes[x.node as usize].paths;
            let rise = |agent: usize, p: &Option<Arc<TimedPath>>| {
                p.as_ref().map(|p| u64::from(p.cost - paths[agent].cost))
            };
            let rises = [rise(c.a, &k.replans[0]), rise(c.b, &k.replans[1])];
            let least = match rises {
                [None, None] => return None,
                [Some(d), None] | [None, Some(d)] => d,
                [Some(d), Some(e)] => d.min(e),
            };
            let cardinal = if k.class == Cardinality::Cardinal {
                least
            } else {
                0
            };
            let base = u64::from(paths[c.a].cost) + u64::from(paths[c.b].cost);
            let pair = self.pair_bound(x.node, c.a, c.b).saturating_sub(base);
            bounds.push((cardinal.max(pair), c.a, c.b));
        }
        // Largest first, each robot counted once: the increases of disjoint pairs add up.
        bounds.sort_by(|x, y| y.cmp(x));
        let mut used = HashSet::new();
        let mut h = 0;
        for (least, a, b) in bounds {
            if least > 0 && !used.contains(&a) && !used.contains(&b) {
                used.extend([a, b]);
                h += least;
            }
        }
        Some(h)
    }

    /// A lower bound on the least sum of costs of robots `a` and `b` obeying node `node`'s
    /// constraints on them, ignoring the other robots: a CCBS over the two alone from their
    /// paths in the node, without the heuristic, stopped after [`PAIR_NODES`] expansions
    /// (then the least f on its open list, still a lower bound). Remembered per constraint
    /// set, as the pair's cost depends on nothing else.
    fn pair_bound(&mut self, node: u32, a: usize, b: usize) -> u64 {
        let n = &self.nodes[node as usize];
        let mine: Vec<Constraint> = n
            .constraints
            .iter()
            .filter(|c| c.agent == a || c.agent == b)
            .map(|c| Constraint {
                agent: usize::from(c.agent == b),
                ..*c
            })
            .collect();
        let key = (a, b, constraint_set_key(&mine));
        if let Some(&bound) = self.pair_bounds.get(&key) {
            return bound;
        }
        let base = u64::from(n.paths[a].cost) + u64::from(n.paths[b].cost);
        let st = &self.setup;
        let setup = CcbsSetup {
            ws: st.ws.clone(),
            stops: vec![st.stops[a].clone(), st.stops[b].clone()],
            planners: vec![st.planners[a].clone(), st.planners[b].clone()],
            node_limit: PAIR_NODES,
            options: CcbsOptions {
                heuristic: false,
                ..st.options
            },
            ..st.clone()
        };
        let mut sub = Ccbs::new(setup);
        sub.maps = vec![self.maps[a].clone(), self.maps[b].clone()];
        sub.push_node(CbsNode {
            id: 0,
            parent: None,
            added: Vec::new(),
            constraints: mine,
            paths: vec![n.paths[a].clone(), n.paths[b].clone()],
            cost: 0,
            h: 0,
            conflicts: Vec::new(),
            split: None,
        });
        sub.phase = Phase::Search;
        let outcome = loop {
            if let Progress::Step(Step::Finished(o)) = sub.advance() {
                break o;
            }
        };
        self.totals.searches += sub.totals.searches;
        let bound = match outcome {
            Ok(sol) => sol.paths.iter().map(|p| u64::from(p.cost)).sum(),
            Err(CbsFailure::NodeLimit { .. }) => sub.last_f.max(base),
            Err(_) => base,
        };
        self.pair_bounds.insert(key, bound);
        bound
    }

    /// Splits the node on its best classified conflict: cardinal before semi-cardinal
    /// before the rest when prioritising, earliest first among equals.
    fn expand(&mut self, mut x: Expansion) -> Progress {
        self.expanded += 1;
        let rank = |c: Cardinality| match c {
            Cardinality::Cardinal => 0,
            Cardinality::SemiCardinal => 1,
            Cardinality::NonCardinal => 2,
        };
        let pick = if self.setup.options.prioritise {
            (0..x.classified.len())
                .min_by_key(|&i| (rank(x.classified[i].class), i))
                .unwrap_or(0)
        } else {
            0
        };
        let conflict = x.candidates[pick];
        let Classified {
            split: mut sides,
            mut replans,
            class,
        } = x.classified.swap_remove(pick);
        if let Some((keep, r)) = self.keep_clear(x.node, &conflict, class, &replans) {
            sides = keep;
            replans = r;
        }
        self.nodes[x.node as usize].split = Some((conflict, class));
        let mut children = Vec::new();
        let [na, nb] = sides.negative;
        let [pa, pb] = sides.positive;
        let [ra, rb] = replans;
        for (agent, mut added, positive, path) in
            [(conflict.a, na, pa, ra), (conflict.b, nb, pb, rb)]
        {
            let Some(path) = path else { continue };
            added.extend(positive);
            let parent = &self.nodes[x.node as usize];
            let mut constraints = parent.constraints.clone();
            constraints.extend_from_slice(&added);
            if !self.seen.insert(constraint_set_key(&constraints)) {
                continue;
            }
            let parent = &self.nodes[x.node as usize];
            let mut paths = parent.paths.clone();
            paths[agent] = path;
            let child = CbsNode {
                id: self.nodes.len() as u32,
                parent: Some(x.node),
                added,
                constraints,
                paths,
                cost: 0,
                h: 0,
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

    /// The keep-clear split of a conflict that is not cardinal, with both sides replanned
    /// (`None`: switched off, cardinal, or the other robot's action is not a move). The
    /// robot that keeps clear is one whose replan got no dearer.
    fn keep_clear(
        &mut self,
        node: u32,
        c: &Conflict,
        class: Cardinality,
        replans: &[Option<Arc<TimedPath>>; 2],
    ) -> Option<(Split, [Option<Arc<TimedPath>>; 2])> {
        if !self.setup.options.keep_clear || class == Cardinality::Cardinal {
            return None;
        }
        let paths = &self.nodes[node as usize].paths;
        let cheap = |agent: usize, p: &Option<Arc<TimedPath>>| {
            p.as_ref().is_some_and(|p| p.cost <= paths[agent].cost)
        };
        let order = if cheap(c.a, &replans[0]) {
            [0, 1]
        } else {
            [1, 0]
        };
        let sides = order
            .into_iter()
            .filter(|&s| cheap([c.a, c.b][s], &replans[s]))
            .find_map(|s| keep_clear_split(c, s))?;
        let node = &self.nodes[node as usize];
        let (constraints, others) = (node.constraints.clone(), node.paths.clone());
        let mut replan = |agent: usize, added: &[Constraint]| {
            let mut all = constraints.clone();
            all.extend_from_slice(added);
            self.low_level(agent, &all, &others)
        };
        let ra = replan(c.a, &sides.negative[0]);
        let rb = replan(c.b, &sides.negative[1]);
        Some((sides, [ra, rb]))
    }

    fn cardinality(
        &self,
        node: u32,
        c: &Conflict,
        replans: &[Option<Arc<TimedPath>>; 2],
    ) -> Cardinality {
        let paths = &self.nodes[node as usize].paths;
        let dearer = |agent: usize, p: &Option<Arc<TimedPath>>| {
            p.as_ref().is_none_or(|p| p.cost > paths[agent].cost)
        };
        match (dearer(c.a, &replans[0]), dearer(c.b, &replans[1])) {
            (true, true) => Cardinality::Cardinal,
            (false, false) => Cardinality::NonCardinal,
            _ => Cardinality::SemiCardinal,
        }
    }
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
