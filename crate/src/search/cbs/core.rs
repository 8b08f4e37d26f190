//! The search proper, shared by optimal CBS and bounded-suboptimal EECBS: expanding a node
//! (choose a conflict, replan each of its two robots under one more constraint, bypass or
//! split), the MDDs that classify conflicts, and the CG / WDG heuristics. What differs
//! between the two is which node is expanded next (a [`Frontier`]) and the suboptimality
//! factor the low level may use (1 for CBS, w for EECBS's focal searches).

use super::choose::{Reasoning, Split};
use super::conflict::{all_conflicts, updated_conflicts, Conflict, ConflictClass};
use super::memo::{map_bytes, CappedMemo};
use super::tree::{AgentPath, ConstraintTree, CtNode};
use super::CbsOptions;
use crate::fast_hash::{FastHasher, FastMap};
use crate::search::budget::{self, OverBudget, SEARCH_MEMORY_LIMIT};
use crate::search::constraints::Constraint;
use crate::search::distance::SearchInstance;
use crate::search::heuristic::{min_weighted_cover, Heuristic};
use crate::search::mdd::{Mdd, MddBuilder};
use crate::search::outcome::Statistics;
use crate::search::space_time_astar::SpaceTimeSearch;
use std::cell::RefCell;
use std::hash::{Hash, Hasher};
use std::rc::Rc;

/// Nodes a two-robot search for one WDG edge weight may expand before settling for its
/// lower bound.
const PAIR_SEARCH_NODES: u64 = 16;

/// The most the memoised distance maps (corridor reasoning's) may take: 4 MB, every cell's
/// map on a 32 × 32 grid.
const DISTANCE_MEMO_BYTES: u64 = 4 << 20;

/// The most the memo of conflict splits may take, and the most the memo of MDDs may (each
/// counts against the search's memory limit with the tree and the other tables): a quarter
/// of the limit each. On a crowded map the splits memo holds millions of splits, and it
/// doubled past the limit while the tree still had room (8x8, 20 robots).
const MEMO_BYTES: u64 = SEARCH_MEMORY_LIMIT / 4;

/// The WDG weight of a pair that has no joint plan: larger than any real extra cost, small
/// enough that sums over a thousand robots cannot overflow.
const INFEASIBLE_PAIR: u64 = 1 << 20;

/// The high level's choice of the next node to expand.
pub(crate) trait Frontier {
    /// Node `id` (new, bypassed or given back) may be chosen.
    fn push(&mut self, tree: &ConstraintTree, id: u32);
    /// The next node to expand, taken off the lists, and whether it still needs its
    /// admissible heuristic computed before it may be expanded.
    fn pop(&mut self, tree: &ConstraintTree) -> Option<Chosen>;
    /// No solution costs less than this.
    fn lower_bound(&self, tree: &ConstraintTree) -> u64;
    /// Node `parent` was split into `children`: learn from how their estimates changed.
    fn expanded(&mut self, _tree: &ConstraintTree, _parent: u32, _children: &[u32]) {}
    /// The nodes it would choose among first, best first (EECBS's focal list).
    fn focal(&self, _tree: &ConstraintTree) -> Vec<u32> {
        Vec::new()
    }
}

/// A node the frontier chose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Chosen {
    pub id: u32,
    /// Its `h` is not computed yet: compute it and give the node back instead of expanding it.
    pub needs_h: bool,
    /// It may adopt a bypass (EECBS never bypasses at nodes chosen to raise the bound).
    pub may_bypass: bool,
}

/// What the core did in one step.
pub(crate) enum CoreStep {
    Split {
        node: u32,
        conflict: Conflict,
        class: Option<ConflictClass>,
        children: Vec<Child>,
    },
    Bypass {
        node: u32,
        conflict: Conflict,
        agent: usize,
    },
    Solved(u32),
    /// No node left: every resolution was infeasible.
    Exhausted,
    OutOfNodes,
    /// A low-level search would not fit in memory; the node is back on the open list.
    OverBudget(OverBudget),
}

/// Why the root could not be planned.
pub(crate) enum RootFailure {
    /// This (local) robot has no path at all.
    NoPath(usize),
    /// Planning this (local) robot would not fit in memory.
    OverBudget(usize, OverBudget),
}

pub(crate) struct Child {
    pub agent: usize,
    pub constraint: Constraint,
    /// The new node, or `None` when the robot has no path under the new constraint.
    pub node: Option<u32>,
}

/// The search over a subset of the instance's robots (all of them for the user's search; two
/// for a WDG edge weight) with extra constraints given up front.
pub(crate) struct CbsCore {
    pub instance: Rc<SearchInstance>,
    /// Instance robot index for each local robot.
    pub agents: Vec<usize>,
    pub base: Vec<Vec<Constraint>>,
    pub options: CbsOptions,
    /// The low level's suboptimality factor: 1 for optimal CBS.
    pub suboptimality: f64,
    pub tree: ConstraintTree,
    pub frontier: Box<dyn Frontier>,
    pub low: SpaceTimeSearch,
    mdd_builder: MddBuilder,
    /// Each path's MDD, by (robot, path origin), capped at [`MEMO_BYTES`].
    pub(super) mdds: CappedMemo<(usize, u32), Rc<Mdd>>,
    /// WDG edge weights, by (robots, constraint sets): the same pair under the same
    /// constraints recurs in many branches (CBS resolves the same conflicts in different
    /// orders), and there its two-robot search has the same answer (CBSH2-RTC's lookup
    /// table, keyed by the pair's constraints).
    pair_weights: FastMap<(usize, usize, u32, u32), u64>,
    /// Whether a pair's MDDs conflict on every joint path, by (robots, constraint sets).
    dependencies: FastMap<(usize, usize, u32, u32), bool>,
    /// The constraint set of each robot's path, by (robot, path origin): an id shared by
    /// every path planned under the same constraints, in whatever order they were added.
    constraint_sets: FastMap<(usize, u32), u32>,
    /// The ids given out so far, by (robot, hash of its sorted constraints): each with a
    /// path origin that has those constraints, against which a new set is compared (so
    /// equal hashes of different sets get different ids).
    set_ids: FastMap<(usize, u64), Vec<(u32, u32)>>,
    /// Shortest cost of a robot under a constraint set, by (robot, constraint set) (learnt
    /// by EECBS's pair searches, whose own paths may be longer).
    shortest: FastMap<(usize, u32), u64>,
    /// The split (with its class) found for a conflict between two paths, by (conflict,
    /// path serials): a conflict between two paths no split replanned is classified and
    /// reasoned about once, not at every node below (as CBSH2-RTC copies the parent's
    /// classified conflicts). Capped at [`MEMO_BYTES`].
    pub(super) splits: CappedMemo<(Conflict, u32, u32), Split>,
    /// The serial the next path gets.
    next_serial: u32,
    /// Steps from every cell to a cell, by that cell (corridor reasoning's travel times ask
    /// for the same corridor ends again and again); shared with the pair searches.
    distances: Rc<RefCell<FastMap<u32, Rc<[u32]>>>>,
    pub statistics: Statistics,
}

impl CbsCore {
    pub fn new(
        instance: Rc<SearchInstance>,
        agents: Vec<usize>,
        base: Vec<Vec<Constraint>>,
        options: CbsOptions,
        suboptimality: f64,
        frontier: Box<dyn Frontier>,
    ) -> Self {
        CbsCore {
            instance,
            agents,
            base,
            options,
            suboptimality,
            tree: ConstraintTree::default(),
            frontier,
            low: SpaceTimeSearch::default(),
            mdd_builder: MddBuilder::default(),
            mdds: CappedMemo::new(MEMO_BYTES),
            pair_weights: FastMap::default(),
            dependencies: FastMap::default(),
            constraint_sets: FastMap::default(),
            set_ids: FastMap::default(),
            shortest: FastMap::default(),
            splits: CappedMemo::new(MEMO_BYTES),
            next_serial: 0,
            distances: Rc::default(),
            statistics: Statistics::default(),
        }
    }

    fn optimal(&self) -> bool {
        self.suboptimality <= 1.0
    }

    /// Robot `local`'s path under `constraints`, avoiding `others` where it is free to;
    /// `origin` is the node it is planned for.
    fn plan<'a>(
        &mut self,
        local: usize,
        constraints: &[Constraint],
        others: impl Iterator<Item = &'a [u32]> + Clone,
        origin: u32,
    ) -> Result<Option<AgentPath>, OverBudget> {
        let inst = Rc::clone(&self.instance);
        let task = &inst.tasks[self.agents[local]];
        let found =
            self.low
                .plan_bounded(&inst.grid, task, constraints, others, self.suboptimality);
        self.statistics.low_level_expanded += self.low.expanded();
        Ok(found?.map(|(cells, lower_bound)| AgentPath {
            cells,
            origin,
            lower_bound: u64::from(lower_bound),
            serial: self.new_serial(),
        }))
    }

    /// Bytes the memo tables hold, counted with the tree against the memory limit.
    fn memo_bytes(&self) -> u64 {
        // A set id's entry in `set_ids` is a vector that almost always holds one id: its
        // first push allocates room for four (32 bytes).
        let set_id_lists = self.set_ids.len() as u64 * 32;
        let distances = self.distances.borrow();
        let distance_maps = distances.len() as u64 * self.instance.grid.cell_count() as u64 * 4;
        self.splits.bytes()
            + self.mdds.bytes()
            + map_bytes(&self.pair_weights)
            + map_bytes(&self.dependencies)
            + map_bytes(&self.constraint_sets)
            + map_bytes(&self.set_ids)
            + set_id_lists
            + map_bytes(&self.shortest)
            + map_bytes(&distances)
            + distance_maps
    }

    /// Steps from every cell to `target`, memoised up to [`DISTANCE_MEMO_BYTES`].
    pub(super) fn distances_to(&self, target: u32) -> Rc<[u32]> {
        let mut memo = self.distances.borrow_mut();
        if let Some(d) = memo.get(&target) {
            return Rc::clone(d);
        }
        let grid = &self.instance.grid;
        let d: Rc<[u32]> = grid.distances_to(target).into();
        if (memo.len() + 1) as u64 * grid.cell_count() as u64 * 4 <= DISTANCE_MEMO_BYTES {
            memo.insert(target, Rc::clone(&d));
        }
        d
    }

    fn new_serial(&mut self) -> u32 {
        self.next_serial += 1;
        self.next_serial - 1
    }

    /// Plans the root: each robot alone (avoiding those planned before it where free to),
    /// or the paths given.
    pub fn root(&mut self, given: Option<Vec<Rc<AgentPath>>>) -> Result<(), RootFailure> {
        let paths = match given {
            Some(p) => p,
            None => {
                let mut paths: Vec<Rc<AgentPath>> = Vec::with_capacity(self.agents.len());
                for i in 0..self.agents.len() {
                    let base = self.base[i].clone();
                    let planned: Vec<Rc<AgentPath>> = paths.clone();
                    let others = planned.iter().map(|p| p.cells.as_slice());
                    let path = self
                        .plan(i, &base, others, 0)
                        .map_err(|e| RootFailure::OverBudget(i, e))?
                        .ok_or(RootFailure::NoPath(i))?;
                    paths.push(Rc::new(path));
                }
                paths
            }
        };
        self.next_serial = self.next_serial.max(paths.len() as u32);
        let cells: Vec<&[u32]> = paths.iter().map(|p| p.cells.as_slice()).collect();
        let conflicts = all_conflicts(&cells, self.options.target_reasoning);
        let root = CtNode {
            parent: None,
            constraint: None,
            shared: Vec::new(),
            cost: paths.iter().map(|p| p.cost()).sum(),
            path_bound: paths.iter().map(|p| p.lower_bound).sum(),
            new_paths: paths.into_iter().enumerate().collect(),
            h: 0,
            h_computed: false,
            conflicts,
            released: None,
        };
        self.tree.add(root);
        if self.optimal() {
            self.compute_h(0);
        }
        self.statistics.high_level_generated = 1;
        self.frontier.push(&self.tree, 0);
        Ok(())
    }

    /// Robot `agent`'s MDD of its path's cost under node `id`'s constraints (cached per path).
    pub(super) fn mdd(&mut self, id: u32, agent: usize) -> Rc<Mdd> {
        let path = Rc::clone(self.tree.path(id, agent));
        if let Some(m) = self.mdds.get(&(agent, path.origin)) {
            return Rc::clone(m);
        }
        let constraints = self.tree.constraints_of(id, agent, &self.base[agent]);
        let inst = Rc::clone(&self.instance);
        let mdd = Rc::new(self.mdd_builder.build(
            &inst.grid,
            &inst.tasks[self.agents[agent]],
            &constraints,
            path.cost() as u32,
        ));
        self.mdds
            .insert((agent, path.origin), Rc::clone(&mdd), mdd.bytes());
        mdd
    }

    /// Sets node `id`'s admissible heuristic (never below what its parent promised).
    fn compute_h(&mut self, id: u32) {
        let h = self.heuristic(id);
        let node = self.tree.node(id);
        let parent_bound = node.parent.map_or(0, |p| self.tree.node(p).lower_bound());
        let h = h.max(parent_bound.saturating_sub(node.path_bound));
        let node = &mut self.tree.nodes[id as usize];
        node.h = h;
        node.h_computed = true;
    }

    fn heuristic(&mut self, id: u32) -> u64 {
        if self.options.heuristic == Heuristic::None {
            return 0;
        }
        let conflicts = self.tree.node(id).conflicts.clone();
        let mut pairs: Vec<(usize, usize)> = conflicts.iter().map(|c| (c.a, c.b)).collect();
        pairs.sort_unstable();
        pairs.dedup();
        let mut edges = Vec::new();
        let mut raised = 0;
        for (a, b) in pairs {
            if self.optimal() {
                // The splits are memoised: the node is usually expanded right after its h
                // is computed, on one of these. A cardinal rectangle counts too (both its
                // barriers cost more).
                let cardinal = conflicts
                    .iter()
                    .filter(|c| c.a == a && c.b == b)
                    .any(|&c| self.classified_split(id, c).class == Some(ConflictClass::Cardinal));
                // Only pairs known to cost at least one more are worth a two-robot search;
                // leaving the others out keeps the bound admissible.
                if cardinal {
                    let w = match self.options.heuristic {
                        Heuristic::Wdg => self.pair_weight(id, a, b).max(1),
                        _ => 1,
                    };
                    edges.push((a, b, w as u32));
                } else if self.options.heuristic == Heuristic::Wdg && self.dependent(id, a, b) {
                    // No cardinal conflict, but their MDDs cannot be merged without one:
                    // the pair pays at least one more, and its search says how much.
                    let w = self.pair_weight(id, a, b).max(1);
                    edges.push((a, b, w as u32));
                }
            } else if self.options.heuristic == Heuristic::Wdg {
                // Suboptimal paths say nothing about cardinality: every conflicting pair gets
                // a two-robot search, from which each robot's shortest cost is learnt too.
                let w = self.pair_weight(id, a, b);
                if w > 0 {
                    edges.push((a, b, w as u32));
                }
            }
        }
        if !self.optimal() {
            raised = self.raised_path_bounds(id);
        }
        min_weighted_cover(self.agents.len(), &edges) as u64 + raised
    }

    /// The id of robot `agent`'s constraint set at node `id` (see `constraint_sets`).
    fn constraint_set(&mut self, id: u32, agent: usize) -> u32 {
        let origin = self.tree.path(id, agent).origin;
        if let Some(&set) = self.constraint_sets.get(&(agent, origin)) {
            return set;
        }
        let sorted = |tree: &ConstraintTree, node: u32, base: &[Constraint]| {
            let mut c = tree.constraints_of(node, agent, base);
            c.sort_unstable();
            c
        };
        let mine = sorted(&self.tree, origin, &self.base[agent]);
        let hash = {
            let mut h = FastHasher::default();
            mine.hash(&mut h);
            h.finish()
        };
        let candidates = self
            .set_ids
            .get(&(agent, hash))
            .map_or(&[][..], Vec::as_slice);
        let known = candidates
            .iter()
            .find(|&&(_, other)| sorted(&self.tree, other, &self.base[agent]) == mine)
            .map(|&(set, _)| set);
        let set = known.unwrap_or_else(|| {
            // The map only grows, so its length was never an id before.
            let set = self.constraint_sets.len() as u32;
            self.set_ids
                .entry((agent, hash))
                .or_default()
                .push((set, origin));
            set
        });
        self.constraint_sets.insert((agent, origin), set);
        set
    }

    /// Do robots a and b at node `id` conflict on every pair of shortest paths (their MDDs
    /// cannot be merged)? Memoised per pair of constraint sets, as the pair weights are (the
    /// MDDs of shortest paths depend on nothing else).
    fn dependent(&mut self, id: u32, a: usize, b: usize) -> bool {
        let key = (a, b, self.constraint_set(id, a), self.constraint_set(id, b));
        if let Some(&d) = self.dependencies.get(&key) {
            return d;
        }
        let (ma, mb) = (self.mdd(id, a), self.mdd(id, b));
        let d = ma.always_conflicts_with(&mb, &self.instance.grid);
        self.dependencies.insert(key, d);
        d
    }

    /// How much the shortest costs learnt by pair searches raise node `id`'s path bounds.
    fn raised_path_bounds(&mut self, id: u32) -> u64 {
        let paths = self.tree.paths(id, self.agents.len());
        let mut raised = 0;
        for (r, p) in paths.iter().enumerate() {
            let set = self.constraint_set(id, r);
            if let Some(s) = self.shortest.get(&(r, set)) {
                raised += s.saturating_sub(p.lower_bound);
            }
        }
        raised
    }

    /// How much more robots a and b must pay together than alone (on shortest paths) under
    /// node `id`'s constraints: a two-robot CBS, or its lower bound if that runs out of nodes.
    fn pair_weight(&mut self, id: u32, a: usize, b: usize) -> u64 {
        let (pa, pb) = (
            Rc::clone(self.tree.path(id, a)),
            Rc::clone(self.tree.path(id, b)),
        );
        let key = (a, b, self.constraint_set(id, a), self.constraint_set(id, b));
        if let Some(&w) = self.pair_weights.get(&key) {
            return w;
        }
        let base = vec![
            self.tree.constraints_of(id, a, &self.base[a]),
            self.tree.constraints_of(id, b, &self.base[b]),
        ];
        let options = CbsOptions {
            prioritize_conflicts: true,
            bypass: true,
            heuristic: Heuristic::Cg,
            max_nodes: PAIR_SEARCH_NODES,
            ..self.options
        };
        let mut sub = CbsCore::new(
            Rc::clone(&self.instance),
            vec![self.agents[a], self.agents[b]],
            base,
            options,
            1.0,
            Box::new(super::BestFirst::default()),
        );
        sub.distances = Rc::clone(&self.distances);
        sub.low = std::mem::take(&mut self.low);
        sub.mdd_builder = std::mem::take(&mut self.mdd_builder);
        // Optimal CBS's paths are shortest already; EECBS's may not be, so the pair search
        // plans its own.
        if self.optimal() {
            // The pair search's root has these paths under these constraints: their MDDs
            // are the ones this search built already.
            for (local, robot) in [(0, a), (1, b)] {
                let mdd = self.mdd(id, robot);
                // Shared with this search's memo, which counts it.
                sub.mdds.insert((local, 0), mdd, 0);
            }
        }
        let given = self.optimal().then(|| {
            [&pa, &pb]
                .into_iter()
                .enumerate()
                .map(|(i, p)| Rc::new(AgentPath::optimal(p.cells.clone(), 0, i as u32)))
                .collect::<Vec<_>>()
        });
        let together = match sub.root(given) {
            Err(_) => None,
            Ok(()) => loop {
                match sub.expand() {
                    CoreStep::Solved(n) => break Some(sub.tree.node(n).cost),
                    CoreStep::OutOfNodes | CoreStep::OverBudget(_) => {
                        break Some(sub.frontier.lower_bound(&sub.tree))
                    }
                    CoreStep::Exhausted => break None,
                    _ => {}
                }
            },
        };
        let alone = if sub.tree.len() > 0 {
            let root = sub.tree.paths(0, 2);
            self.shortest.insert((a, key.2), root[0].cost());
            self.shortest.insert((b, key.3), root[1].cost());
            root[0].cost() + root[1].cost()
        } else {
            pa.cost() + pb.cost()
        };
        self.low = std::mem::take(&mut sub.low);
        self.mdd_builder = std::mem::take(&mut sub.mdd_builder);
        self.statistics.low_level_expanded += sub.statistics.low_level_expanded;
        // No joint plan for the pair means none below this node at all: weigh it so the
        // node is never chosen before a real one.
        let w = together.map_or(INFEASIBLE_PAIR, |t| t.saturating_sub(alone));
        self.pair_weights.insert(key, w);
        w
    }

    /// The robots besides `agent` that a split's `constraint` binds: with shared target
    /// reasoning, a target split's "keep off the goal from t on" binds every robot but the
    /// parked one whose path is on that goal at t or later. Any solution in which the parked
    /// robot finishes by t keeps all of them off it from then on, so the split still loses
    /// none; each of them is replanned in that child, and binding only those keeps a robot's
    /// constraints changing only where it is replanned (the MDD and memo caches rely on it).
    fn sharing(
        &self,
        reasoning: Reasoning,
        agent: usize,
        constraint: Constraint,
        paths: &[Rc<AgentPath>],
        resolutions: &[(usize, Constraint); 2],
    ) -> Vec<usize> {
        let Constraint::From { cell, t } = constraint else {
            return Vec::new();
        };
        if !self.options.shared_target_reasoning || reasoning != Reasoning::Target {
            return Vec::new();
        }
        let parked = resolutions
            .iter()
            .map(|&(robot, _)| robot)
            .find(|&robot| robot != agent)
            .expect("a split binds two robots");
        (0..paths.len())
            .filter(|&r| r != agent && r != parked)
            .filter(|&r| paths[r].cells.iter().skip(t as usize).any(|&c| c == cell))
            .collect()
    }

    /// May node `id` adopt `path` for `agent` (its conflicts would be `conflicts`) instead of
    /// splitting? Optimal CBS: same cost, fewer conflicts. EECBS: fewer conflicts, and the
    /// node and the path stay within the bound.
    fn bypass_allowed(&self, id: u32, agent: usize, path: &AgentPath, conflicts: usize) -> bool {
        let node = self.tree.node(id);
        let old = self.tree.path(id, agent);
        if conflicts >= node.conflicts.len() {
            return false;
        }
        if self.optimal() {
            return path.cost() == old.cost();
        }
        let w = self.suboptimality;
        let cost = node.cost - old.cost() + path.cost();
        cost as f64 <= w * self.frontier.lower_bound(&self.tree) as f64
            && path.cost() as f64 <= w * old.lower_bound as f64
    }

    pub fn expand(&mut self) -> CoreStep {
        let chosen = loop {
            let Some(chosen) = self.frontier.pop(&self.tree) else {
                return CoreStep::Exhausted;
            };
            let id = chosen.id;
            if self.tree.node(id).conflicts.is_empty() {
                return CoreStep::Solved(id);
            }
            if chosen.needs_h && !self.tree.node(id).h_computed {
                self.compute_h(id);
                self.frontier.push(&self.tree, id);
                continue;
            }
            break chosen;
        };
        let id = chosen.id;
        if self.statistics.high_level_expanded >= self.options.max_nodes {
            self.frontier.push(&self.tree, id);
            return CoreStep::OutOfNodes;
        }
        let n = self.tree.len();
        if let Err(too_big) = budget::check(
            || format!("the constraint tree and its memo tables ({n} nodes so far)"),
            self.tree.bytes + self.memo_bytes(),
            &self.instance.grid,
            None,
        ) {
            self.frontier.push(&self.tree, id);
            return CoreStep::OverBudget(too_big);
        }
        self.statistics.high_level_expanded += 1;
        let Split {
            conflict,
            class,
            reasoning,
            resolutions,
        } = self.choose_conflict(id);
        let paths = self.tree.paths(id, self.agents.len());
        // Each child: its robot and constraint, the other robots the constraint binds, and
        // their new paths (`None` when one of them has no path under it).
        let mut planned = Vec::with_capacity(2);
        for (agent, constraint) in resolutions {
            let shared = self.sharing(reasoning, agent, constraint, &paths, &resolutions);
            let mut new_paths = Some(Vec::with_capacity(1 + shared.len()));
            for &robot in std::iter::once(&agent).chain(&shared) {
                let mut constraints = self.tree.constraints_of(id, robot, &self.base[robot]);
                constraints.push(constraint);
                let others = paths
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| i != robot)
                    .map(|(_, p)| p.cells.as_slice());
                // The path's origin is the child made for it, set once the child exists.
                match self.plan(robot, &constraints, others, u32::MAX) {
                    Ok(Some(mut path)) => {
                        // Constraints only grow down the tree: the parent's bound still holds.
                        path.lower_bound = path.lower_bound.max(paths[robot].lower_bound);
                        if let Some(v) = &mut new_paths {
                            v.push((robot, path));
                        }
                    }
                    Ok(None) => {
                        new_paths = None;
                        break;
                    }
                    Err(too_big) => {
                        self.frontier.push(&self.tree, id);
                        return CoreStep::OverBudget(too_big);
                    }
                }
            }
            planned.push((agent, constraint, shared, new_paths));
        }
        let cells: Vec<&[u32]> = paths.iter().map(|p| p.cells.as_slice()).collect();
        let parent_conflicts = &self.tree.node(id).conflicts;
        let child_conflicts: Vec<Option<Vec<Conflict>>> = planned
            .iter()
            .map(|(_, _, _, new_paths)| {
                let new_paths = new_paths.as_ref()?;
                let mut cells = cells.clone();
                for (robot, path) in new_paths {
                    cells[*robot] = &path.cells;
                }
                let mut conflicts = parent_conflicts.clone();
                for (robot, _) in new_paths {
                    conflicts = updated_conflicts(
                        &conflicts,
                        &cells,
                        *robot,
                        self.options.target_reasoning,
                    );
                }
                Some(conflicts)
            })
            .collect();
        if self.options.bypass && chosen.may_bypass && class != Some(ConflictClass::Cardinal) {
            for ((agent, _, _, new_paths), conflicts) in planned.iter().zip(&child_conflicts) {
                // Only a child that replanned its one robot can stand in for the node.
                let (Some([(_, path)]), Some(conflicts)) = (new_paths.as_deref(), conflicts) else {
                    continue;
                };
                if self.bypass_allowed(id, *agent, path, conflicts.len()) {
                    let old = self.tree.path(id, *agent);
                    // The node's constraints are unchanged: so are the path's origin and bound.
                    let adopted = Rc::new(AgentPath {
                        cells: path.cells.clone(),
                        origin: old.origin,
                        lower_bound: old.lower_bound,
                        serial: path.serial,
                    });
                    self.tree.adopt(id, *agent, adopted, conflicts.clone());
                    self.frontier.push(&self.tree, id);
                    return CoreStep::Bypass {
                        node: id,
                        conflict,
                        agent: *agent,
                    };
                }
            }
        }
        let node_cost = self.tree.node(id).cost;
        let node_bound = self.tree.node(id).path_bound;
        let mut children = Vec::with_capacity(2);
        let mut made = Vec::with_capacity(2);
        for ((agent, constraint, shared, new_paths), conflicts) in
            planned.into_iter().zip(child_conflicts)
        {
            let (Some(new_paths), Some(conflicts)) = (new_paths, conflicts) else {
                children.push(Child {
                    agent,
                    constraint,
                    node: None,
                });
                continue;
            };
            let child_id = self.tree.len() as u32;
            let (mut cost, mut path_bound) = (node_cost, node_bound);
            let new_paths = new_paths
                .into_iter()
                .map(|(robot, mut path)| {
                    let old = &paths[robot];
                    cost = cost - old.cost() + path.cost();
                    path_bound = path_bound - old.lower_bound + path.lower_bound;
                    path.origin = child_id;
                    (robot, Rc::new(path))
                })
                .collect();
            let child = CtNode {
                parent: Some(id),
                constraint: Some((agent, constraint)),
                shared,
                cost,
                path_bound,
                new_paths,
                h: 0,
                h_computed: false,
                conflicts,
                released: None,
            };
            self.tree.add(child);
            // h is computed when the node is first chosen (CBSH2-RTC's "computed when
            // popped"; EECBS: when chosen to raise the bound), so the children never chosen
            // never pay for it; until then the parent's bound is the child's (path-max).
            let parent_bound = self.tree.node(id).lower_bound();
            let node = &mut self.tree.nodes[child_id as usize];
            node.h = parent_bound.saturating_sub(node.path_bound);
            self.statistics.high_level_generated += 1;
            self.frontier.push(&self.tree, child_id);
            made.push(child_id);
            children.push(Child {
                agent,
                constraint,
                node: Some(child_id),
            });
        }
        if !made.is_empty() {
            self.frontier.expanded(&self.tree, id, &made);
        }
        self.tree.release_conflicts(id);
        CoreStep::Split {
            node: id,
            conflict,
            class,
            children,
        }
    }
}
