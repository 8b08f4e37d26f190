//! Conflicts between two robots' paths, how they are resolved (two constraints, one per
//! robot) and how they are classified by the robots' MDDs.

use crate::search::constraints::Constraint;

/// Where a conflict between robots `a < b` (indices into the search's robots) happens. For an
/// edge conflict, `from → to` is robot a's move; robot b moves `to → from`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ConflictKind {
    Vertex { cell: u32, t: u32 },
    Edge { from: u32, to: u32, t: u32 },
}

/// Two robots in one cell at once, or swapping cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Conflict {
    pub a: usize,
    pub b: usize,
    pub kind: ConflictKind,
}

impl Conflict {
    /// The (arrival) time step of the conflict.
    pub fn time(&self) -> u32 {
        match self.kind {
            ConflictKind::Vertex { t, .. } | ConflictKind::Edge { t, .. } => t,
        }
    }

    /// Conflicts are kept sorted by time, then robots, so "the earliest" is well defined.
    pub(super) fn order_key(&self) -> (u32, usize, usize, ConflictKind) {
        (self.time(), self.a, self.b, self.kind)
    }

    /// The two ways out: ban robot a, or ban robot b.
    pub(super) fn resolutions(&self) -> [(usize, Constraint); 2] {
        match self.kind {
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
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
pub(super) fn pair_conflicts(a: usize, pa: &[u32], b: usize, pb: &[u32], out: &mut Vec<Conflict>) {
    let end = pa.len().max(pb.len());
    for t in 0..end {
        let (ca, cb) = (at(pa, t), at(pb, t));
        if ca == cb {
            out.push(Conflict {
                a,
                b,
                kind: ConflictKind::Vertex {
                    cell: ca,
                    t: t as u32,
                },
            });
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
pub(super) fn all_conflicts(paths: &[&[u32]]) -> Vec<Conflict> {
    let mut out = Vec::new();
    for a in 0..paths.len() {
        for b in a + 1..paths.len() {
            pair_conflicts(a, paths[a], b, paths[b], &mut out);
        }
    }
    out.sort_by_key(Conflict::order_key);
    out
}

/// The conflicts of `paths` after robot `agent`'s path changed, from the old list (sorted).
pub(super) fn updated_conflicts(old: &[Conflict], paths: &[&[u32]], agent: usize) -> Vec<Conflict> {
    let mut out: Vec<Conflict> = old
        .iter()
        .filter(|c| c.a != agent && c.b != agent)
        .copied()
        .collect();
    for other in 0..paths.len() {
        if other != agent {
            let (a, b) = (agent.min(other), agent.max(other));
            pair_conflicts(a, paths[a], b, paths[b], &mut out);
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
        let c = all_conflicts(&[parked, passing]);
        assert_eq!(
            c,
            vec![Conflict {
                a: 0,
                b: 1,
                kind: ConflictKind::Vertex { cell: 2, t: 3 }
            }]
        );
        let swap = all_conflicts(&[&[0, 1], &[1, 0]]);
        assert_eq!(
            swap[0].kind,
            ConflictKind::Edge {
                from: 0,
                to: 1,
                t: 1
            }
        );
        // Replanning robot 1 away from the swap keeps the others' conflicts only.
        let updated = updated_conflicts(&swap, &[&[0, 1], &[1, 2]], 1);
        assert!(updated.is_empty());
    }
}
