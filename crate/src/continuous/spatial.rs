//! A bucket grid over the arena for the trees' nearest-node and near-radius queries: each
//! query looks at a few buckets instead of every node, so 20 000 samples stay fast. Results
//! are deterministic (buckets and their contents are visited in a fixed order, ties go to the
//! lower id), so the same seed grows the same tree everywhere.

use super::geometry::{Aabb, Point};

/// Points in square buckets of a fixed side over the arena, by id (their insertion order).
#[derive(Clone, Debug)]
pub struct BucketGrid {
    origin: Point,
    bucket: f64,
    cols: usize,
    rows: usize,
    /// Points and their ids per bucket, row-major. Stored inline (not as ids into one
    /// array) so that a query reads memory in order.
    buckets: Vec<Vec<(Point, u32)>>,
    len: usize,
}

impl BucketGrid {
    /// `bucket` is the side of one bucket; about the near radius is a good size.
    pub fn new(bounds: Aabb, bucket: f64) -> Self {
        let cols = (((bounds.max.x - bounds.min.x) / bucket).ceil() as usize).max(1);
        let rows = (((bounds.max.y - bounds.min.y) / bucket).ceil() as usize).max(1);
        BucketGrid {
            origin: bounds.min,
            bucket,
            cols,
            rows,
            buckets: vec![Vec::new(); cols * rows],
            len: 0,
        }
    }

    /// How many points have been inserted.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no point has been inserted yet.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn bucket_of(&self, p: Point) -> (usize, usize) {
        let c = ((p.x - self.origin.x) / self.bucket).floor();
        let r = ((p.y - self.origin.y) / self.bucket).floor();
        (
            (c.max(0.0) as usize).min(self.cols - 1),
            (r.max(0.0) as usize).min(self.rows - 1),
        )
    }

    /// Adds a point; its id is the number of points added before it.
    pub fn insert(&mut self, p: Point) -> u32 {
        let id = self.len as u32;
        let (c, r) = self.bucket_of(p);
        self.buckets[r * self.cols + c].push((p, id));
        self.len += 1;
        id
    }

    /// The id of the point closest to `q` (the lowest id among equals); `None` when empty.
    pub fn nearest(&self, q: Point) -> Option<u32> {
        if self.is_empty() {
            return None;
        }
        let (qc, qr) = self.bucket_of(q);
        // How far q is from the nearest side of its own bucket: every point in ring k
        // (k ≥ 1) is at least that plus (k − 1) buckets away.
        let (bx, by) = (
            self.origin.x + qc as f64 * self.bucket,
            self.origin.y + qr as f64 * self.bucket,
        );
        let inset = (q.x - bx)
            .min(bx + self.bucket - q.x)
            .min(q.y - by)
            .min(by + self.bucket - q.y)
            .max(0.0);
        let mut best: Option<(f64, u32)> = None;
        let max_ring = self.cols.max(self.rows);
        for ring in 0..=max_ring {
            if let Some((d2, _)) = best {
                let reach = if ring == 0 {
                    0.0
                } else {
                    inset + (ring - 1) as f64 * self.bucket
                };
                if reach * reach > d2 {
                    break;
                }
            }
            self.for_ring(qc, qr, ring, |entries| {
                for &(p, id) in entries {
                    let d2 = p.dist2(q);
                    if best.is_none_or(|(bd, bid)| d2 < bd || (d2 == bd && id < bid)) {
                        best = Some((d2, id));
                    }
                }
            });
        }
        best.map(|(_, id)| id)
    }

    /// Ids of every point within `radius` of `q` (inclusive), in a fixed order (bucket by
    /// bucket, then by id).
    pub fn within(&self, q: Point, radius: f64, out: &mut Vec<u32>) {
        out.clear();
        let lo = self.bucket_of(Point::new(q.x - radius, q.y - radius));
        let hi = self.bucket_of(Point::new(q.x + radius, q.y + radius));
        let r2 = radius * radius;
        for row in lo.1..=hi.1 {
            for col in lo.0..=hi.0 {
                for &(p, id) in &self.buckets[row * self.cols + col] {
                    if p.dist2(q) <= r2 {
                        out.push(id);
                    }
                }
            }
        }
    }

    /// Calls `f` with the contents of every bucket on the square ring `ring` buckets away
    /// from (qc, qr).
    fn for_ring(&self, qc: usize, qr: usize, ring: usize, mut f: impl FnMut(&[(Point, u32)])) {
        let (qc, qr, k) = (qc as isize, qr as isize, ring as isize);
        for row in (qr - k)..=(qr + k) {
            if row < 0 || row >= self.rows as isize {
                continue;
            }
            let on_edge = row == qr - k || row == qr + k;
            let step = if on_edge { 1 } else { (2 * k).max(1) as usize };
            for col in ((qc - k)..=(qc + k)).step_by(step) {
                if col >= 0 && col < self.cols as isize {
                    f(&self.buckets[row as usize * self.cols + col as usize]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn queries_match_brute_force() {
        let bounds = Aabb {
            min: Point::new(-0.5, -0.5),
            max: Point::new(9.5, 9.5),
        };
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut grid = BucketGrid::new(bounds, 0.4);
        let mut pts = Vec::new();
        let mut out = Vec::new();
        for _ in 0..500 {
            let p = Point::new(rng.random_range(-0.5..9.5), rng.random_range(-0.5..9.5));
            pts.push(p);
            grid.insert(p);
            let q = Point::new(rng.random_range(-0.5..9.5), rng.random_range(-0.5..9.5));
            let brute = (0..pts.len())
                .min_by(|&a, &b| pts[a].dist2(q).total_cmp(&pts[b].dist2(q)))
                .unwrap() as u32;
            assert_eq!(grid.nearest(q), Some(brute));
            grid.within(q, 0.9, &mut out);
            out.sort_unstable();
            let brute: Vec<u32> = (0..pts.len() as u32)
                .filter(|&i| pts[i as usize].dist2(q) <= 0.81)
                .collect();
            assert_eq!(out, brute);
        }
    }
}
