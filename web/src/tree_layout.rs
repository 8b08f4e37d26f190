//! A tidy layout for a tree drawn top down, in the style of Reingold and Tilford ("Tidier
//! Drawings of Trees", 1981): each subtree is laid out on its own, then its children's
//! subtrees are pushed together left to right as close as their contours (the leftmost and
//! rightmost extent of each row) allow, and the parent is centred over its first and last
//! child. So children sit under their parent, boxes of one row never overlap, and edges never
//! cross. Boxes may have different widths (a constraint-tree box holds its constraint).
//!
//! Unlike Walker's refinement, small subtrees between two big ones are not spread out evenly;
//! they sit left-packed, which keeps the layout one pass and still tidy.

/// Where every node goes: its centre's x (≥ half its width, so the drawing starts at 0) and
/// its depth (its row).
#[derive(Clone, Debug, PartialEq)]
pub struct TreeLayout {
    pub x: Vec<f64>,
    pub depth: Vec<usize>,
    /// The drawing's width: the right edge of the rightmost box.
    pub width: f64,
    /// How many rows there are.
    pub rows: usize,
}

/// One row's extent of a subtree, relative to the subtree's root: its left and right edge.
type Contour = Vec<(f64, f64)>;

/// Lays out the forest given by `parents` (node `i`'s parent, which must come before it;
/// a node whose parent does not is drawn as a root) with node `i` `widths[i]` wide and at
/// least `gap` between neighbouring boxes of a row. Children keep their index order.
pub fn tidy_layout(parents: &[Option<usize>], widths: &[f64], gap: f64) -> TreeLayout {
    let n = parents.len().min(widths.len());
    let parent_of = |i: usize| parents[i].filter(|&p| p < i);
    let mut children = vec![Vec::new(); n];
    let mut roots = Vec::new();
    for i in 0..n {
        match parent_of(i) {
            Some(p) => children[p].push(i),
            None => roots.push(i),
        }
    }
    // Children have larger indices than their parent: walking backwards lays every subtree
    // out before its root.
    let mut contours: Vec<Contour> = vec![Vec::new(); n];
    let mut offset = vec![0.0; n];
    for v in (0..n).rev() {
        let half = widths[v] / 2.0;
        let mut contour = vec![(-half, half)];
        if !children[v].is_empty() {
            let row: Vec<Contour> = children[v]
                .iter()
                .map(|&c| std::mem::take(&mut contours[c]))
                .collect();
            let (at, merged) = pack_row(&row, gap);
            let mid = (at[0] + at[at.len() - 1]) / 2.0;
            for (&c, x) in children[v].iter().zip(at) {
                offset[c] = x - mid;
            }
            contour.extend(merged.into_iter().map(|(l, r)| (l - mid, r - mid)));
        }
        contours[v] = contour;
    }
    let row: Vec<Contour> = roots
        .iter()
        .map(|&r| std::mem::take(&mut contours[r]))
        .collect();
    let mut x = vec![0.0; n];
    let mut depth = vec![0; n];
    if !roots.is_empty() {
        let (at, _) = pack_row(&row, gap);
        for (&r, at) in roots.iter().zip(at) {
            x[r] = at;
        }
    }
    for i in 0..n {
        if let Some(p) = parent_of(i) {
            x[i] = x[p] + offset[i];
            depth[i] = depth[p] + 1;
        }
    }
    let left = (0..n)
        .map(|i| x[i] - widths[i] / 2.0)
        .fold(f64::INFINITY, f64::min);
    let shift = if left.is_finite() { -left } else { 0.0 };
    x.iter_mut().for_each(|x| *x += shift);
    let width = (0..n).map(|i| x[i] + widths[i] / 2.0).fold(0.0, f64::max);
    let rows = depth.iter().max().map_or(0, |d| d + 1);
    TreeLayout {
        x,
        depth,
        width,
        rows,
    }
}

/// Puts subtrees side by side, each as far left as the ones before it allow: their roots'
/// positions (the first at 0) and the row's merged contour.
fn pack_row(subtrees: &[Contour], gap: f64) -> (Vec<f64>, Contour) {
    let mut merged: Contour = Vec::new();
    let mut at = Vec::with_capacity(subtrees.len());
    for contour in subtrees {
        let shift = if merged.is_empty() {
            0.0
        } else {
            merged
                .iter()
                .zip(contour)
                .map(|(&(_, right), &(left, _))| right + gap - left)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        for (d, &(left, right)) in contour.iter().enumerate() {
            match merged.get_mut(d) {
                // Every row of this subtree lies right of the rows before it.
                Some(row) => row.1 = right + shift,
                None => merged.push((left + shift, right + shift)),
            }
        }
        at.push(shift);
    }
    (at, merged)
}

#[cfg(test)]
mod tests {
    use super::*;
    // The front end's unit tests run in headless Chromium, as its other tests do: a plain
    // #[test] is never run on wasm32.
    use wasm_bindgen_test::wasm_bindgen_test as test;
    wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

    const GAP: f64 = 0.3;
    const EPS: f64 = 1e-9;

    /// Checks what the layout promises; panics naming the first broken promise.
    fn check(parents: &[Option<usize>], widths: &[f64], layout: &TreeLayout) {
        let n = parents.len();
        let left = |i: usize| layout.x[i] - widths[i] / 2.0;
        let right = |i: usize| layout.x[i] + widths[i] / 2.0;
        assert!((0..n).all(|i| left(i) >= -EPS), "the drawing starts at 0");
        assert!((0..n).any(|i| left(i).abs() < EPS));
        assert!((0..n).all(|i| right(i) <= layout.width + EPS));
        for i in 0..n {
            let kids: Vec<usize> = (0..n).filter(|&c| parents[c] == Some(i)).collect();
            for &c in &kids {
                assert_eq!(layout.depth[c], layout.depth[i] + 1, "child {c} under {i}");
            }
            if let (Some(&first), Some(&last)) = (kids.first(), kids.last()) {
                let mid = (layout.x[first] + layout.x[last]) / 2.0;
                assert!(
                    (layout.x[i] - mid).abs() < EPS,
                    "{i} centred over its children"
                );
            }
        }
        for d in 0..layout.rows {
            let mut row: Vec<usize> = (0..n).filter(|&i| layout.depth[i] == d).collect();
            row.sort_by(|&a, &b| layout.x[a].total_cmp(&layout.x[b]));
            for pair in row.windows(2) {
                let (a, b) = (pair[0], pair[1]);
                assert!(left(b) - right(a) >= GAP - EPS, "boxes {a} and {b} overlap");
                // Edges between two rows cross exactly when two children's order differs
                // from their parents' order.
                if let (Some(pa), Some(pb)) = (parents[a], parents[b]) {
                    assert!(
                        layout.x[pa] <= layout.x[pb] + EPS,
                        "edges to {a} and {b} cross"
                    );
                }
            }
        }
    }

    /// Every tree of `n` nodes whose parents come first (parent of i is any j < i).
    fn every_tree(n: usize, f: &mut impl FnMut(&[Option<usize>])) {
        fn go(parents: &mut Vec<Option<usize>>, n: usize, f: &mut impl FnMut(&[Option<usize>])) {
            if parents.len() == n {
                return f(parents);
            }
            for p in 0..parents.len() {
                parents.push(Some(p));
                go(parents, n, f);
                parents.pop();
            }
        }
        go(&mut vec![None], n, f);
    }

    #[test]
    fn every_tree_of_up_to_seven_nodes_is_tidy_with_mixed_widths() {
        let mut count = 0;
        for n in 1..=7 {
            every_tree(n, &mut |parents| {
                let widths: Vec<f64> = (0..n).map(|i| 1.0 + (i % 3) as f64 * 0.7).collect();
                check(parents, &widths, &tidy_layout(parents, &widths, GAP));
                count += 1;
            });
        }
        assert_eq!(count, 1 + 1 + 2 + 6 + 24 + 120 + 720);
    }

    /// A constraint tree as plain CBS grows one: binary splits of a leaf picked by a
    /// deterministic walk, 103 nodes.
    #[test]
    fn a_cbs_shaped_tree_of_103_nodes_is_tidy() {
        let mut parents = vec![None];
        let mut leaves = vec![0usize];
        let mut pick = 7usize;
        while parents.len() < 103 {
            pick = (pick * 31 + 17) % 101;
            let leaf = leaves.remove(pick % leaves.len());
            for _ in 0..2 {
                leaves.push(parents.len());
                parents.push(Some(leaf));
            }
        }
        let widths: Vec<f64> = (0..parents.len())
            .map(|i| 2.0 + (i % 5) as f64 * 0.4)
            .collect();
        let layout = tidy_layout(&parents, &widths, GAP);
        check(&parents, &widths, &layout);
        assert!(layout.rows > 5);
    }

    #[test]
    fn a_chain_is_a_column_and_two_leaves_sit_either_side() {
        let layout = tidy_layout(&[None, Some(0), Some(1)], &[1.0; 3], GAP);
        assert_eq!(layout.x, vec![0.5; 3]);
        assert_eq!((layout.rows, layout.width), (3, 1.0));
        let layout = tidy_layout(&[None, Some(0), Some(0)], &[1.0; 3], GAP);
        let expected = [1.15, 0.5, 1.8];
        assert!(
            layout
                .x
                .iter()
                .zip(expected)
                .all(|(x, e)| (x - e).abs() < EPS),
            "{:?}",
            layout.x
        );
    }

    #[test]
    fn nothing_to_lay_out_and_a_parent_out_of_order_is_a_root() {
        let empty = tidy_layout(&[], &[], GAP);
        assert_eq!((empty.rows, empty.width), (0, 0.0));
        let layout = tidy_layout(&[Some(1), None], &[1.0; 2], GAP);
        assert_eq!(layout.depth, vec![0, 0]);
        check(&[None, None], &[1.0; 2], &layout);
    }
}
