//! Point-cloud distance: nearest sample with an estimated, consistently oriented normal.
//!
//! Normals: PCA of the 16 nearest neighbours (smallest-eigenvalue direction). Orientation:
//! first away from the cloud centroid, then propagated over the 16-NN graph from the point
//! farthest from the centroid (breadth first, in index order; flipping a normal when its
//! dot product with the neighbour it was reached from is negative). Supplied normals are kept.
//!
//! Signed distance to the nearest sample `q` with normal `n`:
//! `d(p) = sign((p − q)·n) · |p − q|`, gradient `sign · (p − q)/|p − q|`.
//! Quality: exact at the samples; between samples it over-estimates |d| by up to half the
//! sample spacing (1–2 mm for a 10k-point cloud of a mug). A partial (one-view) cloud has no
//! back surface: points behind it read as "inside" only within the local normal's half
//! space, so penetration through the unseen side is not detected.
use super::kdtree::KdTree;
use crate::math::V3;
use std::collections::VecDeque;

/// Estimate oriented normals (see module docs).
pub fn estimate_normals(pts: &[V3], tree: &KdTree) -> Vec<V3> {
    let n = pts.len();
    let k = 16.min(n);
    let centroid = pts.iter().sum::<V3>() / n.max(1) as f64;
    let mut nbrs = Vec::with_capacity(n);
    let mut normals = Vec::with_capacity(n);
    for p in pts {
        let nb = tree.knn(p, k);
        let mean = nb.iter().map(|e| pts[e.0]).sum::<V3>() / nb.len() as f64;
        let mut cov = nalgebra::Matrix3::<f64>::zeros();
        for e in &nb {
            let d = pts[e.0] - mean;
            cov += d * d.transpose();
        }
        let eig = nalgebra::SymmetricEigen::new(cov);
        let i = eig.eigenvalues.imin();
        let mut nv: V3 = eig.eigenvectors.column(i).into_owned();
        if nv.dot(&(p - centroid)) < 0.0 {
            nv = -nv;
        }
        normals.push(nv);
        nbrs.push(nb.iter().map(|e| e.0).collect::<Vec<_>>());
    }
    if n == 0 {
        return normals;
    }
    let start = (0..n)
        .max_by(|&a, &b| (pts[a] - centroid).norm_squared().total_cmp(&(pts[b] - centroid).norm_squared()))
        .unwrap_or(0);
    let mut seen = vec![false; n];
    let mut queue = VecDeque::new();
    for s in std::iter::once(start).chain(0..n) {
        if seen[s] {
            continue;
        }
        seen[s] = true;
        queue.push_back(s);
        while let Some(i) = queue.pop_front() {
            for &j in &nbrs[i] {
                if !seen[j] {
                    seen[j] = true;
                    if normals[j].dot(&normals[i]) < 0.0 {
                        normals[j] = -normals[j];
                    }
                    queue.push_back(j);
                }
            }
        }
    }
    normals
}

/// A labelled point cloud with a kd-tree and oriented normals.
#[derive(Debug, Clone)]
pub struct CloudField {
    pub points: Vec<V3>,
    pub normals: Vec<V3>,
    pub labels: Vec<usize>,
    pub tree: KdTree,
    /// One tree per part (over that part's points).
    pub part_trees: Vec<(KdTree, Vec<usize>)>,
}

impl CloudField {
    /// Build trees; estimate normals when none are given.
    pub fn new(points: Vec<V3>, normals: Option<Vec<V3>>, labels: Vec<usize>, nparts: usize) -> CloudField {
        let tree = KdTree::new(&points);
        let normals = match normals {
            Some(n) => n.into_iter().map(|v| v.try_normalize(1e-12).unwrap_or(V3::z())).collect(),
            None => estimate_normals(&points, &tree),
        };
        let part_trees = (0..nparts)
            .map(|p| {
                let ids: Vec<usize> = (0..points.len()).filter(|&i| labels[i] == p).collect();
                let pts: Vec<V3> = ids.iter().map(|&i| points[i]).collect();
                (KdTree::new(&pts), ids)
            })
            .collect();
        CloudField {
            points,
            normals,
            labels,
            tree,
            part_trees,
        }
    }

    /// Signed distance to the nearest sample (module docs).
    pub fn closest(&self, p: &V3) -> super::mesh::Closest {
        let (i, d2) = self.tree.nearest(p);
        let q = self.points[i];
        let n = self.normals[i];
        let d = p - q;
        let dist = d2.sqrt();
        let s = if d.dot(&n) < 0.0 { -1.0 } else { 1.0 };
        super::mesh::Closest {
            distance: s * dist,
            point: q,
            normal: if dist > 1e-9 { d * (s / dist) } else { n },
            part: self.labels[i],
        }
    }
}
