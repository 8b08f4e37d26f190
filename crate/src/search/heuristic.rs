//! Admissible high-level heuristics for CBS (Felner et al. 2018, Li et al. 2019): a lower
//! bound on how much the sum of costs must still grow, from a graph whose vertices are
//! robots and whose edges say "these two cannot both keep their current cost".
//!
//! - CG: an edge per cardinal conflict (weight 1); h = minimum vertex cover.
//! - WDG: an edge per pair with a cardinal conflict, weighted by the exact extra cost of solving that pair
//!   alone (a two-robot CBS); h = minimum edge-weighted vertex cover, i.e. the least total
//!   extra cost x_i ≥ 0 with x_i + x_j ≥ w_ij on every edge.
//!
//! Both are admissible for any subset of edges, so a component too large to solve exactly
//! falls back to a weight-sum over a greedy matching, still a lower bound.

/// Which high-level heuristic CBS uses (`--heuristic none|cg|wdg`).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Heuristic {
    /// h = 0: plain (I)CBS.
    None,
    /// Cardinal conflict graph.
    Cg,
    /// Weighted pairwise dependency graph.
    #[default]
    Wdg,
}

/// Components larger than this get the matching bound instead of the exact cover.
const EXACT_COMPONENT_LIMIT: usize = 14;

/// The minimum edge-weighted vertex cover of a graph on vertices `0..n`. Edges are
/// `(i, j, w)` with `i != j`; repeated pairs use their largest weight.
pub fn min_weighted_cover(n: usize, edges: &[(usize, usize, u32)]) -> u32 {
    let mut weight = vec![vec![0u32; n]; n];
    for &(i, j, w) in edges {
        weight[i][j] = weight[i][j].max(w);
        weight[j][i] = weight[i][j];
    }
    let mut component = vec![usize::MAX; n];
    let mut total = 0;
    for root in 0..n {
        if component[root] != usize::MAX || weight[root].iter().all(|&w| w == 0) {
            continue;
        }
        let mut members = vec![root];
        component[root] = root;
        let mut k = 0;
        while k < members.len() {
            let v = members[k];
            for u in 0..n {
                if weight[v][u] > 0 && component[u] == usize::MAX {
                    component[u] = root;
                    members.push(u);
                }
            }
            k += 1;
        }
        total += if members.len() <= EXACT_COMPONENT_LIMIT {
            exact_cover(&members, &weight)
        } else {
            matching_bound(&members, &weight)
        };
    }
    total
}

fn exact_cover(members: &[usize], weight: &[Vec<u32>]) -> u32 {
    // Highest degree first prunes soonest.
    let mut order = members.to_vec();
    order
        .sort_by_key(|&v| std::cmp::Reverse(members.iter().filter(|&&u| weight[v][u] > 0).count()));
    let mut value = vec![0u32; weight.len()];
    let mut best = matching_upper(&order, weight);
    branch(&order, 0, 0, weight, &mut value, &mut best);
    best
}

/// An easy feasible cover (every vertex takes its largest edge weight), the first bound to beat.
fn matching_upper(members: &[usize], weight: &[Vec<u32>]) -> u32 {
    members
        .iter()
        .map(|&v| members.iter().map(|&u| weight[v][u]).max().unwrap_or(0))
        .sum()
}

fn branch(
    order: &[usize],
    k: usize,
    cost: u32,
    weight: &[Vec<u32>],
    value: &mut [u32],
    best: &mut u32,
) {
    if cost >= *best {
        return;
    }
    if k == order.len() {
        *best = cost;
        return;
    }
    let v = order[k];
    // v must cover what its already-valued neighbours leave of their edges.
    let need = order[..k]
        .iter()
        .map(|&u| weight[v][u].saturating_sub(value[u]))
        .max()
        .unwrap_or(0);
    let most = order[k + 1..]
        .iter()
        .map(|&u| weight[v][u])
        .max()
        .unwrap_or(0)
        .max(need);
    for x in need..=most {
        value[v] = x;
        branch(order, k + 1, cost + x, weight, value, best);
    }
    value[v] = 0;
}

fn matching_bound(members: &[usize], weight: &[Vec<u32>]) -> u32 {
    let mut edges: Vec<(u32, usize, usize)> = Vec::new();
    for (a, &i) in members.iter().enumerate() {
        for &j in &members[a + 1..] {
            if weight[i][j] > 0 {
                edges.push((weight[i][j], i, j));
            }
        }
    }
    edges.sort_by(|x, y| y.0.cmp(&x.0).then((x.1, x.2).cmp(&(y.1, y.2))));
    let mut used = vec![false; weight.len()];
    let mut total = 0;
    for (w, i, j) in edges {
        if !used[i] && !used[j] {
            used[i] = true;
            used[j] = true;
            total += w;
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute_force(n: usize, edges: &[(usize, usize, u32)]) -> u32 {
        let maxw = edges.iter().map(|e| e.2).max().unwrap_or(0);
        let mut best = u32::MAX;
        let mut x = vec![0u32; n];
        loop {
            if edges.iter().all(|&(i, j, w)| x[i] + x[j] >= w) {
                best = best.min(x.iter().sum());
            }
            let mut k = 0;
            while k < n && x[k] == maxw {
                x[k] = 0;
                k += 1;
            }
            if k == n {
                return best;
            }
            x[k] += 1;
        }
    }

    #[test]
    fn a_triangle_needs_two_and_a_path_one() {
        assert_eq!(min_weighted_cover(3, &[(0, 1, 1), (1, 2, 1), (0, 2, 1)]), 2);
        assert_eq!(min_weighted_cover(3, &[(0, 1, 1), (1, 2, 1)]), 1);
        assert_eq!(min_weighted_cover(4, &[(0, 1, 2), (1, 2, 1), (2, 3, 3)]), 5);
        assert_eq!(min_weighted_cover(2, &[]), 0);
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]
        #[test]
        fn exact_cover_matches_brute_force(
            n in 2usize..6,
            raw in proptest::collection::vec((0usize..6, 0usize..6, 1u32..4), 0..8),
        ) {
            let edges: Vec<_> = raw.into_iter().filter(|&(i, j, _)| i < n && j < n && i != j).collect();
            prop_assert_eq!(min_weighted_cover(n, &edges), brute_force(n, &edges));
        }
    }
}
