//! Explicit estimation CBS (Li, Ruml and Koenig, AAAI 2021): bounded-suboptimal CBS whose
//! plan costs at most w times the optimum, for a user-given w ≥ 1.
//!
//! - Low level: focal search (see [`crate::search::space_time_astar`]): each robot's path
//!   costs at most w times a proven lower bound on its shortest path, and has few conflicts
//!   with the other robots' paths.
//! - High level: explicit estimation search over three lists of the same nodes.
//!   CLEANUP orders them by the admissible lower bound f = Σ path bounds + h (h is the WDG,
//!   computed only for nodes chosen from CLEANUP); OPEN by the inadmissible estimate
//!   f̂ = cost + ĉ, where ĉ = d · (learnt cost per conflict) and d is the node's conflict
//!   count; FOCAL holds the OPEN nodes with f̂ ≤ w · min f̂, by fewest conflicts. The next
//!   node is FOCAL's best if its cost is within w of the lower bound LB = min f, else OPEN's
//!   best if that one is, else CLEANUP's best (which raises LB). Every expanded node's cost
//!   is within w · LB, so the first conflict-free one is a solution within w of the optimum.
//! - Online learning ("global", the paper's default): after each split, the best child's
//!   change in cost and in conflicts (one conflict is resolved per split) update the average
//!   cost of resolving one conflict, ĉ's factor.
//!
//! One step expands one constraint-tree node, as CBS does (a node chosen from CLEANUP first
//! gets its h, inside the same step). The plan's statistics carry the proven lower bound.

use super::cbs::core::{Chosen, Frontier};
use super::cbs::tree::ConstraintTree;
use super::cbs::{Cbs, CbsEvent, CbsOptions};
use super::distance::SearchInstance;
use super::outcome::Outcome;
use crate::stepper::{Step, Stepper};
use std::collections::BTreeSet;
use std::fmt;
use std::ops::Deref;
use std::rc::Rc;

/// A suboptimality factor w: finite and at least 1.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, serde::Serialize, serde::Deserialize)]
pub struct Suboptimality(f64);

impl Suboptimality {
    /// `w` if it is a number ≥ 1, else why not.
    pub fn new(w: f64) -> Result<Suboptimality, String> {
        if w.is_finite() && w >= 1.0 {
            Ok(Suboptimality(w))
        } else {
            Err(format!(
                "the suboptimality factor must be a number of at least 1 (1 = optimal), found {w}"
            ))
        }
    }

    /// The factor w.
    pub fn get(self) -> f64 {
        self.0
    }
}

impl Default for Suboptimality {
    /// 1.2, the factor the EECBS paper reports most.
    fn default() -> Self {
        Suboptimality(1.2)
    }
}

impl fmt::Display for Suboptimality {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// A node's keys on the three lists.
#[derive(Clone, Copy, Debug)]
struct Keys {
    f: u64,
    f_hat: u64,
    d: usize,
}

/// Which list a node was chosen from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChosenFrom {
    /// FOCAL: the cheap-enough node with the fewest conflicts.
    Focal,
    /// OPEN: the node of least estimated cost f̂.
    Open,
    /// CLEANUP: the node of least lower bound f, to raise the bound.
    Cleanup,
}

/// EES's three lists and the online-learnt estimate.
struct Ees {
    w: f64,
    cleanup: BTreeSet<(u64, usize, u64, u32)>,
    open: BTreeSet<(u64, u64, usize, u32)>,
    focal: BTreeSet<(usize, u64, u64, u32)>,
    /// Keys of nodes on the lists, by node id.
    keys: Vec<Option<Keys>>,
    /// The least f̂ the focal list was last built for.
    focal_for: u64,
    /// The proven lower bound (never decreases).
    bound: u64,
    /// Global online learning: Σ cost errors, Σ distance errors, count.
    cost_errors: f64,
    distance_errors: f64,
    errors: u64,
}

impl Ees {
    fn new(w: f64) -> Ees {
        Ees {
            w,
            cleanup: BTreeSet::new(),
            open: BTreeSet::new(),
            focal: BTreeSet::new(),
            keys: Vec::new(),
            focal_for: 0,
            bound: 0,
            cost_errors: 0.0,
            distance_errors: 0.0,
            errors: 0,
        }
    }

    /// The largest integer cost within w of `bound`.
    fn within(&self, bound: u64) -> u64 {
        (self.w * bound as f64 + 1e-9).floor() as u64
    }

    /// ĉ for a node of `cost`, lower bound `f` and `d` conflicts, from what was learnt.
    fn cost_to_go(&self, cost: u64, f: u64, d: usize) -> u64 {
        let learnt = if self.errors == 0 {
            0
        } else {
            let n = self.errors as f64;
            let per_conflict = if n <= self.distance_errors {
                self.cost_errors / n * 10.0
            } else {
                self.cost_errors / (n - self.distance_errors)
            };
            (d as f64 * per_conflict).max(0.0) as u64
        };
        // f̂ is never below f.
        learnt.max(f.saturating_sub(cost))
    }

    fn remove(&mut self, id: u32) -> Keys {
        let k = self.keys[id as usize].take().expect("a listed node");
        self.cleanup.remove(&(k.f, k.d, k.f_hat, id));
        self.open.remove(&(k.f_hat, k.f, k.d, id));
        self.focal.remove(&(k.d, k.f, k.f_hat, id));
        k
    }

    /// Rebuilds FOCAL if OPEN's least f̂ changed.
    fn update_focal(&mut self) {
        let Some(&(least, ..)) = self.open.first() else {
            return;
        };
        if least == self.focal_for {
            return;
        }
        let (old, new) = (self.within(self.focal_for), self.within(least));
        if least < self.focal_for {
            self.focal.clear();
        }
        let from = if least > self.focal_for { old + 1 } else { 0 };
        self.focal_for = least;
        for &(f_hat, f, d, id) in self
            .open
            .range((from, 0, 0, 0)..=(new, u64::MAX, usize::MAX, u32::MAX))
        {
            self.focal.insert((d, f, f_hat, id));
        }
    }

    fn choose(&mut self, tree: &ConstraintTree) -> Option<(u32, ChosenFrom)> {
        self.update_focal();
        let &(f, ..) = self.cleanup.first()?;
        self.bound = self.bound.max(f);
        let limit = self.within(self.bound);
        let cost = |id: u32| tree.node(id).cost;
        if let Some(&(.., id)) = self.focal.first().filter(|e| cost(e.3) <= limit) {
            return Some((id, ChosenFrom::Focal));
        }
        if let Some(&(.., id)) = self.open.first().filter(|e| cost(e.3) <= limit) {
            return Some((id, ChosenFrom::Open));
        }
        self.cleanup.first().map(|e| (e.3, ChosenFrom::Cleanup))
    }
}

impl Frontier for Ees {
    fn push(&mut self, tree: &ConstraintTree, id: u32) {
        let node = tree.node(id);
        let (f, d) = (node.lower_bound(), node.conflict_count());
        let f_hat = node.cost + self.cost_to_go(node.cost, f, d);
        if self.keys.len() <= id as usize {
            self.keys.resize(id as usize + 1, None);
        }
        if self.keys[id as usize].is_some() {
            self.remove(id);
        }
        self.keys[id as usize] = Some(Keys { f, f_hat, d });
        self.cleanup.insert((f, d, f_hat, id));
        self.open.insert((f_hat, f, d, id));
        if f_hat <= self.within(self.focal_for) {
            self.focal.insert((d, f, f_hat, id));
        }
    }

    fn pop(&mut self, tree: &ConstraintTree) -> Option<Chosen> {
        let (id, from) = self.choose(tree)?;
        self.remove(id);
        Some(Chosen {
            id,
            needs_h: from == ChosenFrom::Cleanup || id == 0,
            may_bypass: from != ChosenFrom::Cleanup,
        })
    }

    /// The bound as of the last choice: the node chosen then may be off the lists now, and
    /// its f counted.
    fn lower_bound(&self, _tree: &ConstraintTree) -> u64 {
        self.bound
    }

    fn expanded(&mut self, tree: &ConstraintTree, parent: u32, children: &[u32]) {
        // The best child by f̂, then fewer conflicts.
        let Some(best) = children
            .iter()
            .filter_map(|&c| self.keys.get(c as usize).copied().flatten().map(|k| (k, c)))
            .min_by_key(|(k, _)| (k.f_hat, k.d))
        else {
            return;
        };
        let p = tree.node(parent);
        let child = tree.node(best.1);
        self.distance_errors += 1.0 + best.0.d as f64 - p.conflict_count() as f64;
        self.cost_errors += child.cost as f64 - p.cost as f64;
        self.errors += 1;
    }

    fn focal(&self, _tree: &ConstraintTree) -> Vec<u32> {
        self.focal.iter().map(|e| e.3).collect()
    }
}

/// EECBS as a stepper: CBS's events, node views and inspection (through `Deref`), EES's
/// choice of nodes, focal low-level searches within w.
pub struct Eecbs(Cbs);

impl Eecbs {
    /// An EECBS search over `instance` with bound `w`, nothing expanded yet.
    pub fn new(instance: Rc<SearchInstance>, options: CbsOptions, w: Suboptimality) -> Eecbs {
        Eecbs(Cbs::with_frontier(
            instance,
            options,
            w.get(),
            Box::new(Ees::new(w.get())),
            "try a larger suboptimality factor, or prioritised planning",
            true,
        ))
    }
}

impl From<Eecbs> for Cbs {
    /// The CT stepper inside, for drivers that handle any constraint-tree search alike.
    fn from(e: Eecbs) -> Cbs {
        e.0
    }
}

impl Deref for Eecbs {
    type Target = Cbs;
    fn deref(&self) -> &Cbs {
        &self.0
    }
}

impl Stepper for Eecbs {
    type Event = CbsEvent;
    type Outcome = Outcome;

    fn step(&mut self) -> Step<CbsEvent, Outcome> {
        self.0.step()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, Grid};
    use crate::scenario::{Agent, Scenario};

    /// Two robots swapping ends of a corridor with one passing pocket: conflicts to split on.
    fn crossing() -> Rc<SearchInstance> {
        let mut grid = Grid::new(5, 2).unwrap();
        for x in [0, 1, 3, 4] {
            grid.set_blocked(Cell::new(x, 1), true);
        }
        let agents = vec![
            Agent::new(1, Cell::new(0, 0), Cell::new(4, 0)),
            Agent::new(2, Cell::new(4, 0), Cell::new(0, 0)),
        ];
        Rc::new(SearchInstance::new(&Scenario::new(grid, agents)).unwrap())
    }

    #[test]
    fn the_factor_must_be_a_number_of_at_least_one() {
        assert!(Suboptimality::new(1.0).is_ok());
        for bad in [0.99, -1.0, f64::NAN, f64::INFINITY] {
            let err = Suboptimality::new(bad).unwrap_err();
            assert!(err.contains("at least 1"), "{err}");
        }
    }

    #[test]
    fn the_focal_list_names_tree_nodes_and_the_plan_keeps_its_bound() {
        let w = Suboptimality::new(1.5).unwrap();
        let mut eecbs = Eecbs::new(crossing(), CbsOptions::default(), w);
        let mut saw_focal = false;
        let outcome = loop {
            match eecbs.step() {
                Step::Working(_) => {
                    let focal = eecbs.focal_nodes();
                    saw_focal |= !focal.is_empty();
                    assert!(focal.iter().all(|&id| (id as usize) < eecbs.node_count()));
                }
                Step::Finished(o) => break o,
            }
        };
        assert!(saw_focal, "EECBS chose from a focal list");
        let st = outcome.solution().expect("solved").statistics.clone();
        let bound = st.lower_bound.unwrap();
        assert!(bound <= st.sum_of_costs);
        assert!(st.sum_of_costs as f64 <= 1.5 * bound as f64);
        // Same input, same tree and plan.
        let again = Eecbs::new(crossing(), CbsOptions::default(), w).run_to_end();
        assert_eq!(again, outcome);
    }
}
