//! Point-cloud distance: nearest sample with an estimated, consistently oriented normal.
//!
//! Normals: PCA of the 12 nearest neighbours (smallest-eigenvalue direction). Orientation
//! (after Hoppe et al. 1992): the point farthest from the centroid points away from it; the
//! orientation then propagates along a minimum spanning tree of the 12-NN graph whose edge
//! cost favours neighbours with parallel normals lying in each other's tangent plane (so it
//! goes around the rim of a thin wall rather than through it); where the two normals are
//! nearly perpendicular (a sharp edge) the new one points away from the centroid instead;
//! two rounds of a neighbour majority vote remove isolated flips. Thin rims (a can's lid,
//! a cup's lip) and parts thinner than the sample spacing still get some flipped normals
//! (3.5 % of an 8k-point YCB potted-meat can, all on the lid rim).
//! Supplied normals are kept.
//!
//! Signed distance to the nearest sample `q` with normal `n` and local spacing `ρ` (mean
//! distance to its 12 neighbours): with `a = (p − q)·n` and `t² = |p − q|² − a²`,
//! `d(p) = sign(a) · √(a² + max(0, t² − ρ²))` — point-to-plane over the sample's own
//! patch, Euclidean farther away. Quality: within a few tenths of a millimetre on flat and
//! gently curved regions of a 10k-point cloud of a mug; at sharp edges and across parts thinner
//! than the sample spacing (a knife blade) the sign can be wrong. A partial (one-view) cloud has no
//! back surface: points behind it read as "inside" only within the local normal's half
//! space, so penetration through the unseen side is not detected.
use super::kdtree::KdTree;
use crate::math::V3;

/// Estimate oriented normals (see module docs).
pub fn estimate_normals(pts: &[V3], tree: &KdTree) -> Vec<V3> {
    let n = pts.len();
    let k = 12.min(n);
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
        let nv: V3 = eig.eigenvectors.column(i).into_owned();
        normals.push(nv);
        nbrs.push(nb.iter().map(|e| e.0).filter(|&j| pts[j] != *p).collect::<Vec<_>>());
    }
    if n == 0 {
        return normals;
    }
    // Prim's minimum spanning tree over the kNN graph; an edge costs
    // 1 − |nᵢ·nⱼ| + |(pⱼ − pᵢ)·nᵢ| / |pⱼ − pᵢ|, so the orientation travels along the surface
    // (similar normals, neighbours in the tangent plane) before it crosses a thin wall.
    let raw = normals.clone();
    let cost = |i: usize, j: usize| -> f64 {
        let d = pts[j] - pts[i];
        let l = d.norm().max(1e-12);
        1.0 - raw[i].dot(&raw[j]).abs() + (d.dot(&raw[i]) / l).abs()
    };
    let start = (0..n)
        .max_by(|&a, &b| {
            (pts[a] - centroid)
                .norm_squared()
                .total_cmp(&(pts[b] - centroid).norm_squared())
        })
        .unwrap_or(0);
    let mut done = vec![false; n];
    let mut heap = std::collections::BinaryHeap::new();
    let mut flip = vec![false; n];
    for s in std::iter::once(start).chain(0..n) {
        if done[s] {
            continue;
        }
        // a new component: orient its seed away from the centroid
        if normals[s].dot(&(pts[s] - centroid)) < 0.0 {
            flip[s] = true;
        }
        done[s] = true;
        let ns = if flip[s] { -normals[s] } else { normals[s] };
        normals[s] = ns;
        for &j in &nbrs[s] {
            heap.push(Edge(cost(s, j), s, j));
        }
        while let Some(Edge(_, from, to)) = heap.pop() {
            if done[to] {
                continue;
            }
            done[to] = true;
            let c = normals[to].dot(&normals[from]);
            // across a sharp edge (normals near perpendicular) the dot product says little:
            // fall back to pointing away from the centroid
            let flip = if c.abs() > 0.3 {
                c < 0.0
            } else {
                normals[to].dot(&(pts[to] - centroid)) < 0.0
            };
            if flip {
                normals[to] = -normals[to];
            }
            for &j in &nbrs[to] {
                if !done[j] {
                    heap.push(Edge(cost(to, j), to, j));
                }
            }
        }
    }
    // two passes of a weighted majority vote among neighbours (Jacobi style, so the result
    // does not depend on the visiting order) remove isolated flips
    for _ in 0..2 {
        let votes: Vec<f64> = (0..n)
            .map(|i| nbrs[i].iter().map(|&j| normals[i].dot(&normals[j])).sum::<f64>())
            .collect();
        for (i, v) in votes.iter().enumerate() {
            if *v < 0.0 {
                normals[i] = -normals[i];
            }
        }
    }
    normals
}

/// Min-heap edge (cost, from, to); ties broken by indices for determinism.
struct Edge(f64, usize, usize);
impl PartialEq for Edge {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == std::cmp::Ordering::Equal
    }
}
impl Eq for Edge {}
impl PartialOrd for Edge {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Edge {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1)).then(o.2.cmp(&self.2))
    }
}

/// A labelled point cloud with a kd-tree and oriented normals.
#[derive(Debug, Clone)]
pub struct CloudField {
    pub points: Vec<V3>,
    pub normals: Vec<V3>,
    pub labels: Vec<usize>,
    /// Local sample spacing per point (m).
    pub spacing: Vec<f64>,
    pub tree: KdTree,
    /// One tree per part (over that part's points).
    pub part_trees: Vec<(KdTree, Vec<usize>)>,
}

impl CloudField {
    /// Build trees; estimate normals when none are given.
    pub fn new(points: Vec<V3>, normals: Option<Vec<V3>>, labels: Vec<usize>, nparts: usize) -> CloudField {
        let tree = KdTree::new(&points);
        let normals = match normals {
            Some(n) => n
                .into_iter()
                .map(|v| v.try_normalize(1e-12).unwrap_or(V3::z()))
                .collect(),
            None => estimate_normals(&points, &tree),
        };
        let spacing = points
            .iter()
            .map(|p| {
                let nb = tree.knn(p, 13);
                nb.iter().skip(1).map(|e| e.1.sqrt()).sum::<f64>() / (nb.len().max(2) - 1) as f64
            })
            .collect();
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
            spacing,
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
        let a = d.dot(&n);
        let rho = self.spacing[i];
        let t2 = (d2 - a * a).max(0.0);
        let dist = (a * a + (t2 - rho * rho).max(0.0)).sqrt();
        let s = if a < 0.0 { -1.0 } else { 1.0 };
        super::mesh::Closest {
            distance: s * dist,
            point: q,
            normal: if dist > 1e-9 { d * (s / dist) } else { n },
            part: self.labels[i],
        }
    }
}
