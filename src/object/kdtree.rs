//! A static 3-d tree over points for nearest and k-nearest queries.
use crate::math::V3;

/// Static kd-tree (indices into the point array it was built from).
#[derive(Debug, Clone)]
pub struct KdTree {
    pts: Vec<V3>,
    idx: Vec<u32>,
    // node layout: implicit, over idx[lo..hi], split at mid on axis depth % 3
}

impl KdTree {
    /// Build over `pts` (copied). O(n log² n).
    pub fn new(pts: &[V3]) -> KdTree {
        let mut t = KdTree {
            pts: pts.to_vec(),
            idx: (0..pts.len() as u32).collect(),
        };
        let n = t.idx.len();
        t.build(0, n, 0);
        t
    }
    fn build(&mut self, lo: usize, hi: usize, depth: usize) {
        if hi - lo <= 1 {
            return;
        }
        let ax = depth % 3;
        let mid = (lo + hi) / 2;
        let pts = &self.pts;
        self.idx[lo..hi].select_nth_unstable_by(mid - lo, |&a, &b| {
            pts[a as usize][ax].total_cmp(&pts[b as usize][ax]).then(a.cmp(&b))
        });
        self.build(lo, mid, depth + 1);
        self.build(mid + 1, hi, depth + 1);
    }
    /// Number of points.
    pub fn len(&self) -> usize {
        self.pts.len()
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.pts.is_empty()
    }
    /// Index and squared distance of the nearest point (ties: smaller index).
    pub fn nearest(&self, q: &V3) -> (usize, f64) {
        let mut best = (usize::MAX, f64::INFINITY);
        self.nn(q, 0, self.idx.len(), 0, &mut best);
        best
    }
    fn nn(&self, q: &V3, lo: usize, hi: usize, depth: usize, best: &mut (usize, f64)) {
        if lo >= hi {
            return;
        }
        let mid = (lo + hi) / 2;
        let i = self.idx[mid] as usize;
        let p = &self.pts[i];
        let d2 = (p - q).norm_squared();
        if d2 < best.1 || (d2 == best.1 && i < best.0) {
            *best = (i, d2);
        }
        let ax = depth % 3;
        let diff = q[ax] - p[ax];
        let (first, second) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.nn(q, first.0, first.1, depth + 1, best);
        if diff * diff <= best.1 {
            self.nn(q, second.0, second.1, depth + 1, best);
        }
    }
    /// The `k` nearest points, sorted by distance (index, squared distance).
    pub fn knn(&self, q: &V3, k: usize) -> Vec<(usize, f64)> {
        let mut heap: Vec<(usize, f64)> = Vec::with_capacity(k + 1);
        self.knn_rec(q, k, 0, self.idx.len(), 0, &mut heap);
        heap
    }
    fn knn_rec(&self, q: &V3, k: usize, lo: usize, hi: usize, depth: usize, heap: &mut Vec<(usize, f64)>) {
        if lo >= hi || k == 0 {
            return;
        }
        let mid = (lo + hi) / 2;
        let i = self.idx[mid] as usize;
        let p = &self.pts[i];
        let d2 = (p - q).norm_squared();
        if heap.len() < k || d2 < heap[heap.len() - 1].1 {
            let pos = heap.partition_point(|e| e.1 < d2 || (e.1 == d2 && e.0 < i));
            heap.insert(pos, (i, d2));
            heap.truncate(k);
        }
        let ax = depth % 3;
        let diff = q[ax] - p[ax];
        let (first, second) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.knn_rec(q, k, first.0, first.1, depth + 1, heap);
        if heap.len() < k || diff * diff <= heap[heap.len() - 1].1 {
            self.knn_rec(q, k, second.0, second.1, depth + 1, heap);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng, rngs::StdRng};
    #[test]
    fn matches_brute_force() {
        let mut rng = StdRng::seed_from_u64(1);
        let pts: Vec<V3> = (0..500)
            .map(|_| V3::new(rng.random(), rng.random(), rng.random()))
            .collect();
        let t = KdTree::new(&pts);
        for _ in 0..50 {
            let q = V3::new(rng.random(), rng.random(), rng.random());
            let mut all: Vec<(usize, f64)> = pts
                .iter()
                .enumerate()
                .map(|(i, p)| (i, (p - q).norm_squared()))
                .collect();
            all.sort_by(|a, b| a.1.total_cmp(&b.1));
            assert_eq!(t.nearest(&q).0, all[0].0);
            let k = t.knn(&q, 8);
            assert_eq!(
                k.iter().map(|e| e.0).collect::<Vec<_>>(),
                all[..8].iter().map(|e| e.0).collect::<Vec<_>>()
            );
        }
    }
}
