//! Conflicts between two robots' paths, how they are resolved (two constraints, one per
//! robot) and how they are classified by the robots' MDDs.

use crate::search::constraints::Constraint;

/// Where a conflict between robots `a < b` (indices into the search's robots) happens. For an
/// edge conflict, `from → to` is robot a's move; robot b moves `to → from`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ConflictKind {
    /// Both robots are on `cell` at time step `t`.
    Vertex {
        /// The shared cell, as a row-major index into the search grid.
        cell: u32,
        /// The time step of the clash (0 is the start).
        t: u32,
    },
    /// The robots swap cells between time steps `t - 1` and `t`.
    Edge {
        /// Robot a's cell before the move (row-major search-grid index).
        from: u32,
        /// Robot a's cell after the move (row-major search-grid index).
        to: u32,
        /// The time step at which the swap completes.
        t: u32,
    },
    /// Robot `parked` (a or b) finished on its goal `cell` by `t`, and the other one is there
    /// at `t` (target reasoning, Li et al. 2021).
    Target {
        /// The parked robot's goal cell (row-major search-grid index).
        cell: u32,
        /// The time step at which the other robot is on that goal.
        t: u32,
        /// Which robot is parked there: `a` or `b` of the conflict.
        parked: usize,
    },
}

/// Two robots in one cell at once, or swapping cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Conflict {
    /// The first robot, as an index into the search's robots; always less than `b`.
    pub a: usize,
    /// The second robot, as an index into the search's robots.
    pub b: usize,
    /// Where and when they meet.
    pub kind: ConflictKind,
}

impl Conflict {
    /// The (arrival) time step of the conflict.
    pub fn time(&self) -> u32 {
        match self.kind {
            ConflictKind::Vertex { t, .. }
            | ConflictKind::Edge { t, .. }
            | ConflictKind::Target { t, .. } => t,
        }
    }

    /// Conflicts are kept sorted by time, then robots, so "the earliest" is well defined.
    pub(super) fn order_key(&self) -> (u32, usize, usize, ConflictKind) {
        (self.time(), self.a, self.b, self.kind)
    }

    /// The two ways out: ban robot a, or ban robot b. A target conflict's: the parked robot
    /// finishes later, or the other keeps off that goal from `t` on; every solution is in
    /// one of them, so the split keeps CBS optimal.
    pub(super) fn resolutions(&self) -> [(usize, Constraint); 2] {
        match self.kind {
            ConflictKind::Target { cell, t, parked } => {
                let other = if parked == self.a { self.b } else { self.a };
                [
                    (parked, Constraint::Unfinished { goal: cell, t }),
                    (other, Constraint::From { cell, t }),
                ]
            }
            ConflictKind::Vertex { cell, t } => [
                (self.a, Constraint::Vertex { cell, t }),
                (self.b, Constraint::Vertex { cell, t }),
            ],
            ConflictKind::Edge { from, to, t } => [
                (self.a, Constraint::Edge { from, to, t }),
                (
                    self.b,
                    Constraint::Edge {
                        from: to,
                        to: from,
                        t,
                    },
                ),
            ],
        }
    }
}

/// How a conflict's resolution would change costs (from the two robots' MDDs).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum ConflictClass {
    /// Both children cost more.
    Cardinal,
    /// One child costs more.
    SemiCardinal,
    /// Neither child needs to cost more.
    NonCardinal,
}

/// Where the robot is at `t` (parked on its last cell after its path ends).
fn at(path: &[u32], t: usize) -> u32 {
    path[t.min(path.len() - 1)]
}

/// Every conflict between robot `a`'s and robot `b`'s paths (`a < b`), appended to `out`.
/// With `targets`, meeting a robot parked on its goal is a target conflict.
pub(super) fn pair_conflicts(
    a: usize,
    pa: &[u32],
    b: usize,
    pb: &[u32],
    targets: bool,
    out: &mut Vec<Conflict>,
) {
    let end = pa.len().max(pb.len());
    for t in 0..end {
        let (ca, cb) = (at(pa, t), at(pb, t));
        if ca == cb {
            let parked = if t + 1 >= pa.len() {
                Some(a)
            } else if t + 1 >= pb.len() {
                Some(b)
            } else {
                None
            };
            let (cell, t) = (ca, t as u32);
            let kind = match parked {
                Some(parked) if targets => ConflictKind::Target { cell, t, parked },
                _ => ConflictKind::Vertex { cell, t },
            };
            out.push(Conflict { a, b, kind });
        } else if t > 0 {
            let (pa0, pb0) = (at(pa, t - 1), at(pb, t - 1));
            if pa0 == cb && pb0 == ca {
                out.push(Conflict {
                    a,
                    b,
                    kind: ConflictKind::Edge {
                        from: pa0,
                        to: ca,
                        t: t as u32,
                    },
                });
            }
        }
    }
}

/// Every conflict among `paths`, sorted.
pub(super) fn all_conflicts(paths: &[&[u32]], targets: bool) -> Vec<Conflict> {
    let mut out = Vec::new();
    for a in 0..paths.len() {
        for b in a + 1..paths.len() {
            pair_conflicts(a, paths[a], b, paths[b], targets, &mut out);
        }
    }
    out.sort_by_key(Conflict::order_key);
    out
}

/// The conflicts of `paths` after robot `agent`'s path changed, from the old list (sorted).
pub(super) fn updated_conflicts(
    old: &[Conflict],
    paths: &[&[u32]],
    agent: usize,
    targets: bool,
) -> Vec<Conflict> {
    let mut out: Vec<Conflict> = old
        .iter()
        .filter(|c| c.a != agent && c.b != agent)
        .copied()
        .collect();
    for other in 0..paths.len() {
        if other != agent {
            let (a, b) = (agent.min(other), agent.max(other));
            pair_conflicts(a, paths[a], b, paths[b], targets, &mut out);
        }
    }
    out.sort_by_key(Conflict::order_key);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parked_robot_conflicts_with_one_passing_later_and_swaps_are_edges() {
        // Robot 0 parks on cell 2 at t = 1; robot 1 passes through it at t = 3.
        let parked: &[u32] = &[1, 2];
        let passing: &[u32] = &[5, 4, 3, 2, 1];
        let c = all_conflicts(&[parked, passing], false);
        assert_eq!(
            c,
            vec![Conflict {
                a: 0,
                b: 1,
                kind: ConflictKind::Vertex { cell: 2, t: 3 }
            }]
        );
        let target = all_conflicts(&[parked, passing], true);
        assert_eq!(
            target[0].kind,
            ConflictKind::Target {
                cell: 2,
                t: 3,
                parked: 0
            }
        );
        assert_eq!(
            target[0].resolutions(),
            [
                (0, Constraint::Unfinished { goal: 2, t: 3 }),
                (1, Constraint::From { cell: 2, t: 3 })
            ]
        );
        let swap = all_conflicts(&[&[0, 1], &[1, 0]], false);
        assert_eq!(
            swap[0].kind,
            ConflictKind::Edge {
                from: 0,
                to: 1,
                t: 1
            }
        );
        // Replanning robot 1 away from the swap keeps the others' conflicts only.
        let updated = updated_conflicts(&swap, &[&[0, 1], &[1, 2]], 1, false);
        assert!(updated.is_empty());
    }
}
