//! How CCBS splits a conflict into the constraints of its two children: unsafe intervals,
//! multi-constraints and disjoint splitting (Andreychuk, Yakovlev, Boyarski, Stern,
//! "Improving continuous-time conflict based search", AAAI 2021; the reference's
//! `get_constraint`, `get_multiconstraint` and positive constraints).
//!
//! Why the splits lose no solution. For two moves, whether m_a started at t_a + d_a collides
//! with m_b started at t_b + d_b depends only on d_a − d_b (shifting both by the same time
//! changes nothing), and the set of offsets that collide is an interval containing 0 (the
//! points (t, δ) where two constant-velocity disks overlap form a convex set; its shadow on
//! δ is an interval). m_a's unsafe starts [t_a, t_a + W) are the offsets that collide with
//! m_b at t_b, m_b's [t_b, t_b + W') those that collide with m_a at t_a, so any start of m_a
//! in its interval and any start of m_b in its interval collide: every solution obeys one of
//! the two children.

use super::ccbs::Conflict;
use super::roadmap::Roadmap;
use super::sipp::Constraint;
use super::timed::{closest_approach, collide, unsafe_at_vertex, unsafe_starts, Action};

/// The constraints of a split's two children, for robots `conflict.a` and `conflict.b`.
#[derive(Clone, Debug, PartialEq)]
pub struct Split {
    /// What each child adds for its own robot (the robot it replans).
    pub negative: [Vec<Constraint>; 2],
    /// Disjoint splitting: side `i`'s child, besides, makes the *other* side's robot take
    /// its conflicting move inside that move's unsafe interval (a positive constraint).
    pub positive: [Option<Constraint>; 2],
}

/// The split of `c` between robots on roadmaps `maps`, centres closer than `min_dist`
/// colliding. Two moves get multi-constraints (the reference's `get_multiconstraint`,
/// widened): the sets A ∋ m_a and B ∋ m_b of similar moves (same start vertex and start, or
/// same end vertex and arrival) in which every move of A collides with every move of B;
/// each move of A is forbidden until its first start that is safe against every move of B,
/// and the other way round. The argument above holds for each pair of A × B, so the split
/// stays sound whatever the sets. A wait or the park
/// gets the single vertex constraint.
///
/// With `disjoint`, one robot p of two moves (the one with fewer positive constraints in
/// `existing`, else robot a) keeps only its own move's constraint N_p, and the other child
/// gets the positive constraint "p starts that move inside N_p's interval" besides its own
/// negative ones: the two children then share no solution (the reference's disjoint
/// splitting). Waits are split as without it: their vertex intervals are measured against
/// the other action at its one start time only.
pub fn split(
    maps: [&Roadmap; 2],
    c: &Conflict,
    min_dist: f64,
    existing: &[Constraint],
    disjoint: bool,
) -> Split {
    let (a, b, d) = (c.action_a, c.action_b, min_dist);
    if a.is_wait() || b.is_wait() {
        return Split {
            negative: [
                vec![constraint_against(c.a, &a, &b, d)],
                vec![constraint_against(c.b, &b, &a, d)],
            ],
            positive: [None, None],
        };
    }
    let (more_a, more_b) = (similar_moves(maps[0], &a), similar_moves(maps[1], &b));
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
    let mut negative = [
        forbid(c.a, &set_a, &set_b, d),
        forbid(c.b, &set_b, &set_a, d),
    ];
    let mut positive = [None, None];
    if disjoint {
        let positives = |agent: usize| {
            existing
                .iter()
                .filter(|x| x.agent == agent && x.positive)
                .count()
        };
        // Side p keeps N_p for its own move only: "p takes m_p in the interval" is then the
        // exact opposite of that child's constraint.
        let p = usize::from(positives(c.b) < positives(c.a));
        negative[p].truncate(1);
        positive[1 - p] = Some(Constraint {
            positive: true,
            ..negative[p][0]
        });
    }
    Split { negative, positive }
}

/// Per move of `mine`: not before its first start that is safe against every move of
/// `other`.
fn forbid(agent: usize, mine: &[Action], other: &[Action], d: f64) -> Vec<Constraint> {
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
                positive: false,
                keep_clear: false,
            }
        })
        .collect()
}

/// A constraint as exact bits, for telling constraint sets apart (a keep-clear constraint's
/// vertices are the other robot's, so its points count too).
pub type ConstraintKey = (usize, u32, u32, u64, Option<u64>, bool, Option<[u64; 4]>);

/// The constraint set in a canonical order.
pub fn constraint_set_key(constraints: &[Constraint]) -> Vec<ConstraintKey> {
    let mut key: Vec<ConstraintKey> = constraints
        .iter()
        .map(|c| {
            let hi = c.hi.map(f64::to_bits);
            let clear = c
                .keep_clear
                .then(|| [c.from.x, c.from.y, c.to.x, c.to.y].map(f64::to_bits));
            (c.agent, c.u, c.v, c.lo.to_bits(), hi, c.positive, clear)
        })
        .collect();
    key.sort_unstable();
    key.dedup();
    key
}

/// The other moves the robot could have made instead of `m`, along the other edges of the
/// same stage's block: from the same vertex at the same start, and into the same vertex
/// with the same arrival (a dense roadmap has many ways into one spot; each would otherwise
/// be split on one by one).
fn similar_moves(map: &Roadmap, m: &Action) -> Vec<Action> {
    let Some(t1) = m.t1 else {
        return Vec::new();
    };
    let Some(stage) = map
        .edges_from(m.u)
        .iter()
        .find(|e| e.to == m.v)
        .map(|e| e.stage)
    else {
        return Vec::new();
    };
    let from_same = map
        .edges_from(m.u)
        .iter()
        .filter(|e| e.stage == stage && e.to != m.v)
        .map(|e| Action {
            u: m.u,
            v: e.to,
            from: m.from,
            to: map.point(e.to),
            t0: m.t0,
            t1: Some(m.t0 + e.steps),
        });
    let into_same = map
        .edges_from(m.v)
        .iter()
        .filter(|e| e.stage == stage && e.to != m.u && e.steps <= t1)
        .map(|e| Action {
            u: e.to,
            v: m.v,
            from: map.point(e.to),
            to: m.to,
            t0: t1 - e.steps,
            t1: Some(t1),
        });
    from_same.chain(into_same).collect()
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
        positive: false,
        keep_clear: false,
    }
}

/// The keep-clear split of conflict `c`, side `s` (0: robot a, 1: robot b) keeping clear:
/// side s's child makes robot s keep clear of the other robot's move m_o as it is done in
/// the conflict (started at t_o), and the other child forbids the other robot to start m_o
/// at t_o. A solution either starts m_o at t_o, and then robot s must not meet it, or does
/// not: every solution obeys one of the two children. Against the ordinary split this
/// forbids robot s every way of meeting m_o at once, not only its own conflicting action
/// (on a dense roadmap the robot has many equally cheap ways that all meet m_o, and the
/// ordinary split takes them one by one), while the other child only delays m_o by one
/// step. `None` when the other robot's action is not a move (a wait or park has no such
/// one-step opposite).
pub fn keep_clear_split(c: &Conflict, s: usize) -> Option<Split> {
    let (agents, actions) = ([c.a, c.b], [c.action_a, c.action_b]);
    let m = actions[1 - s];
    let t1 = m.t1?;
    if m.is_wait() {
        return None;
    }
    let base = Constraint {
        agent: agents[s],
        u: m.u,
        v: m.v,
        from: m.from,
        to: m.to,
        lo: f64::from(m.t0),
        hi: Some(f64::from(t1)),
        positive: false,
        keep_clear: true,
    };
    let not_then = Constraint {
        agent: agents[1 - s],
        hi: Some(f64::from(m.t0 + 1)),
        keep_clear: false,
        ..base
    };
    let mut negative = [Vec::new(), Vec::new()];
    negative[s].push(base);
    negative[1 - s].push(not_then);
    Some(Split {
        negative,
        positive: [None, None],
    })
}
