//! Which conflict a node is split on, and with which constraints: conflicts are classified by
//! the robots' MDDs (cardinal, semi-cardinal, non-cardinal), and the symmetry reasoning that
//! is switched on turns a conflict into a stronger split (target, corridor or
//! pseudo-corridor, rectangle). As CBSH2-RTC's `classifyConflicts` and `chooseConflict`: the
//! most cardinal split first, then by reasoning (target, corridor, rectangle, plain), then
//! the earliest.

use super::conflict::{Conflict, ConflictClass, ConflictKind};
use super::core::CbsCore;
use super::rectangle::find_rectangle;
use crate::search::constraints::Constraint;

/// The reasoning behind a split, in the order splits of one class are preferred.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Reasoning {
    Target,
    Corridor,
    Rectangle,
    /// A vertex or edge conflict split by banning that vertex or move.
    Plain,
}

/// The conflict a node is split on and the two children's constraints.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Split {
    /// The conflict as found between the two robots' paths (what the views show).
    pub conflict: Conflict,
    /// The split's class (a rectangle's own); `None` without conflict prioritisation.
    pub class: Option<ConflictClass>,
    pub reasoning: Reasoning,
    /// One constraint per child, with the robot it binds.
    pub resolutions: [(usize, Constraint); 2],
}

impl CbsCore {
    pub(super) fn classify(&mut self, id: u32, c: &Conflict) -> ConflictClass {
        let (ma, mb) = (self.mdd(id, c.a), self.mdd(id, c.b));
        let (ca, cb) = match c.kind {
            // The parked robot must finish later: it always pays.
            ConflictKind::Target { cell, t, parked } => {
                let other = if parked == c.a { &mb } else { &ma };
                let other_pays = other.single_cell(t) == Some(cell);
                if parked == c.a {
                    (true, other_pays)
                } else {
                    (other_pays, true)
                }
            }
            ConflictKind::Vertex { cell, t } => (
                ma.single_cell(t) == Some(cell),
                mb.single_cell(t) == Some(cell),
            ),
            ConflictKind::Edge { from, to, t } => (
                ma.single_cell(t - 1) == Some(from) && ma.single_cell(t) == Some(to),
                mb.single_cell(t - 1) == Some(to) && mb.single_cell(t) == Some(from),
            ),
        };
        match (ca, cb) {
            (true, true) => ConflictClass::Cardinal,
            (false, false) => ConflictClass::NonCardinal,
            _ => ConflictClass::SemiCardinal,
        }
    }

    /// Is robot `r`'s path at node `id` a shortest one under its constraints?
    fn on_shortest_path(&self, id: u32, r: usize) -> bool {
        let p = self.tree.path(id, r);
        p.cost() == p.lower_bound
    }

    /// Is either robot of `c` on a shortest path at node `id`? Only then do MDDs of their
    /// path costs say what a resolution costs (as EECBS classifies).
    fn on_shortest_paths(&self, id: u32, c: &Conflict) -> bool {
        self.on_shortest_path(id, c.a) || self.on_shortest_path(id, c.b)
    }

    /// The split for conflict `c` of class `class` at node `id`: a corridor's or a
    /// rectangle's, if that reasoning is on and finds one, else the conflict's own
    /// resolutions.
    fn split_for(&mut self, id: u32, c: Conflict, class: ConflictClass) -> Split {
        let plain = Split {
            conflict: c,
            class: Some(class),
            reasoning: match c.kind {
                ConflictKind::Target { .. } => Reasoning::Target,
                _ => Reasoning::Plain,
            },
            resolutions: c.resolutions(),
        };
        if self.options.corridor_reasoning {
            if let Some(resolutions) = self.corridor_split(id, &c) {
                return Split {
                    reasoning: Reasoning::Corridor,
                    resolutions,
                    ..plain
                };
            }
        }
        if self.options.pseudo_corridor_reasoning && class == ConflictClass::Cardinal {
            let (ma, mb) = (self.mdd(id, c.a), self.mdd(id, c.b));
            if let Some(resolutions) = self.pseudo_corridor_split(id, &c, (&ma, &mb)) {
                return Split {
                    reasoning: Reasoning::Corridor,
                    resolutions,
                    ..plain
                };
            }
        }
        let ConflictKind::Vertex { t, .. } = c.kind else {
            return plain;
        };
        // CBSH2-RTC looks for rectangles behind non-cardinal vertex conflicts that happen
        // before both robots finish; MDDs of the path costs describe shortest paths only.
        if !self.options.rectangle_reasoning
            || class == ConflictClass::Cardinal
            || !self.on_shortest_path(id, c.a)
            || !self.on_shortest_path(id, c.b)
        {
            return plain;
        }
        let (pa, pb) = (
            self.tree.path(id, c.a).clone(),
            self.tree.path(id, c.b).clone(),
        );
        if t as usize >= pa.cells.len() || t as usize >= pb.cells.len() {
            return plain;
        }
        let (ma, mb) = (self.mdd(id, c.a), self.mdd(id, c.b));
        let width = self.instance.grid.width;
        match find_rectangle(width, t as usize, (&pa.cells, &ma), (&pb.cells, &mb)) {
            Some(r) => Split {
                class: Some(r.class),
                reasoning: Reasoning::Rectangle,
                resolutions: [(c.a, r.barriers[0]), (c.b, r.barriers[1])],
                ..plain
            },
            None => plain,
        }
    }

    /// Conflict `c`'s split at node `id` with its class: what [`Self::split_for`] makes of
    /// it, memoised per conflict and pair of paths (it depends only on the two paths and the
    /// constraints they were planned under).
    pub(super) fn classified_split(&mut self, id: u32, c: Conflict) -> Split {
        let key = (
            c,
            self.tree.path(id, c.a).serial,
            self.tree.path(id, c.b).serial,
        );
        if let Some(&split) = self.splits.get(&key) {
            return split;
        }
        let class = if self.on_shortest_paths(id, &c) {
            self.classify(id, &c)
        } else {
            ConflictClass::NonCardinal
        };
        let split = self.split_for(id, c, class);
        // A split is a function of its key, and the split itself holds nothing outside it.
        self.splits.insert(key, split, 0);
        split
    }

    /// The split to make at node `id`. With prioritisation: the most cardinal, then by
    /// reasoning, then the earliest; without: the earliest conflict (as a rectangle if it is
    /// one and rectangle reasoning is on).
    pub(super) fn choose_conflict(&mut self, id: u32) -> Split {
        let conflicts = self.tree.node(id).conflicts.clone();
        if !self.options.prioritize_conflicts {
            let c = conflicts[0];
            let classified =
                self.options.rectangle_reasoning || self.options.pseudo_corridor_reasoning;
            let class = if classified && self.on_shortest_paths(id, &c) {
                self.classify(id, &c)
            } else {
                ConflictClass::NonCardinal
            };
            return Split {
                class: None,
                ..self.split_for(id, c, class)
            };
        }
        let mut best: Option<Split> = None;
        for c in conflicts {
            let split = self.classified_split(id, c);
            let key = (split.class, split.reasoning);
            if key == (Some(ConflictClass::Cardinal), Reasoning::Target) {
                return split;
            }
            if best.is_none_or(|b| key < (b.class, b.reasoning)) {
                best = Some(split);
            }
        }
        best.expect("a node with conflicts was chosen")
    }
}
