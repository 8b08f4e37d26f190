//! RRT*: like RRT, but the new node hangs under the cheapest collision-free parent among the
//! nodes near it, and then every near node that is cheaper to reach through the new node is
//! rewired under it (costs of all its descendants follow). The near radius shrinks as
//! γ (ln n / n)^½ and never exceeds the step size.

use super::geometry::Point;
use super::tree::{Extension, Rejection, Rewire, StageSearch};

/// Rewire only for a real gain, so rounding never flips an edge back and forth.
const MIN_GAIN: f64 = 1e-9;

/// The near radius for a tree of `n` nodes.
pub fn near_radius(gamma: f64, step: f64, n: usize) -> f64 {
    let n = n.max(2) as f64;
    (gamma * (portable_ln(n) / n).sqrt()).min(step)
}

/// Natural logarithm of x ≥ 1 from basic arithmetic only. `f64::ln` comes from the platform's
/// maths library, which may differ in the last bit between glibc and the browser build; a
/// different radius would grow a different tree from the same seed.
fn portable_ln(x: f64) -> f64 {
    // x = m · 2^e with m in [1, 2), read from the bits (x is a normal number here).
    let bits = x.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    // ln m = 2 atanh(s) = 2 (s + s³/3 + s⁵/5 + …), s = (m − 1)/(m + 1) ≤ 1/3.
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let (mut term, mut sum) = (s, 0.0);
    for k in 0..16 {
        sum += term / (2 * k + 1) as f64;
        term *= s2;
    }
    e as f64 * std::f64::consts::LN_2 + 2.0 * sum
}

/// Adds one sample; returns the nearest node, what happened and the rewired edges.
pub fn extend(s: &mut StageSearch, sample: Point) -> (u32, Extension, Vec<Rewire>) {
    let nearest = s.tree.nearest(sample);
    let from = s.tree.node(nearest).point;
    let point = s.steer(from, sample);
    if point == from {
        let why = Rejection::AlreadyInTree;
        return (nearest, Extension::Rejected { point, why }, Vec::new());
    }
    if !s.ws.point_free(point) {
        let why = Rejection::PointBlocked;
        return (nearest, Extension::Rejected { point, why }, Vec::new());
    }
    let radius = near_radius(s.params.gamma, s.params.step, s.tree.len());
    let mut near = std::mem::take(&mut s.near);
    s.tree.within(point, radius, &mut near);
    if !near.contains(&nearest) {
        near.push(nearest);
    }
    // Cheapest parent first; ids break ties so the order never depends on the platform.
    // (cost through j, j, distance to j); distances are kept for the rewiring below.
    let mut candidates: Vec<(f64, u32, f64)> = near
        .iter()
        .map(|&j| {
            let n = s.tree.node(j);
            let d = n.point.dist(point);
            (n.cost + d, j, d)
        })
        .collect();
    let order = |a: &(f64, u32, f64), b: &(f64, u32, f64)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
    let free_from = |j: u32| s.ws.segment_free(s.tree.node(j).point, point);
    // The cheapest one is usually free, so sort only when it is not.
    let cheapest = candidates.iter().copied().min_by(order);
    let parent = match cheapest {
        Some(c) if free_from(c.1) => Some(c),
        _ => {
            candidates.sort_unstable_by(order);
            candidates
                .iter()
                .skip(1)
                .find(|&&(_, j, _)| free_from(j))
                .copied()
        }
    };
    let Some((cost, parent, _)) = parent else {
        s.near = near;
        let why = Rejection::EdgeBlocked;
        return (nearest, Extension::Rejected { point, why }, Vec::new());
    };
    let id = s.add_node(point, parent, cost);
    let mut rewired = Vec::new();
    for &(_, j, d) in &candidates {
        if j == parent {
            continue;
        }
        let n = *s.tree.node(j);
        let through_new = cost + d;
        if through_new + MIN_GAIN < n.cost && s.ws.segment_free(point, n.point) {
            // Only the root has no parent, and nothing is cheaper than the root.
            let Some(old_parent) = n.parent else { continue };
            s.tree.reparent(j, id, through_new);
            rewired.push(Rewire {
                node: j,
                old_parent,
                new_parent: id,
            });
        }
    }
    s.near = near;
    (nearest, Extension::Added { id, point, parent }, rewired)
}

#[cfg(test)]
mod tests {
    #[test]
    fn portable_ln_matches_the_library_closely() {
        for n in [1.0, 2.0, 3.0, 10.0, 1234.0, 20_000.0, 1e6] {
            let d: f64 = super::portable_ln(n) - f64::ln(n);
            assert!(d.abs() < 1e-12, "ln {n}: off by {d}");
        }
    }
}
