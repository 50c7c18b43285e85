//! Point-cloud distance: nearest sample with an estimated, consistently oriented normal.
//!
//! Normals: PCA of the 12 nearest neighbours (smallest-eigenvalue direction). Orientation:
//! a sample is *confident* when ray parity decides: marching from it along +n and −n
//! (sphere tracing on the kd-tree, sheets of half-thickness ρ = the mean neighbour distance),
//! a closed surface is crossed an even number of times going outward and an odd number going
//! inward; the even side is outward. The orientation then spreads
//! from all confident samples along a minimum spanning forest of the 12-NN graph (after
//! Hoppe et al. 1992) whose edge cost favours neighbours with parallel normals lying in each
//! other's tangent plane, and drops edges that run across a thin wall (offset mostly along
//! both normals); across a sharp crease (normals within 73° of perpendicular) it takes the
//! orientation that makes the crease convex; two rounds of a neighbour majority vote remove isolated flips.
//! Parts thinner than the sample spacing (a knife blade) and thin rims (a can's lid) can
//! still get flipped normals. Supplied normals are kept.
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
    use rayon::prelude::*;
    let est: Vec<(V3, Vec<usize>)> = pts
        .par_iter()
        .map(|p| {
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
            (nv, nb.iter().map(|e| e.0).filter(|&j| pts[j] != *p).collect::<Vec<_>>())
        })
        .collect();
    let (mut normals, nbrs): (Vec<V3>, Vec<Vec<usize>>) = est.into_iter().unzip();
    if n == 0 {
        return normals;
    }
    // Prim's minimum spanning tree over the kNN graph; an edge costs
    // 1 − |nᵢ·nⱼ| + |(pⱼ − pᵢ)·nᵢ| / |pⱼ − pᵢ|, so the orientation travels along the surface
    // (similar normals, neighbours in the tangent plane) before it crosses a thin wall.
    let raw = normals.clone();
    // the orientation graph keeps only edges that run along the surface at one end at least:
    // an edge whose offset is mostly along both normals crosses a thin wall (inner to outer
    // wall of a cup) and would carry the orientation through it
    let nbrs: Vec<Vec<usize>> = (0..n)
        .map(|i| {
            nbrs[i]
                .iter()
                .copied()
                .filter(|&j| {
                    let d = pts[j] - pts[i];
                    let l = d.norm().max(1e-12);
                    !((d.dot(&raw[i]) / l).abs() > 0.7 && (d.dot(&raw[j]) / l).abs() > 0.7)
                })
                .collect()
        })
        .collect();
    let cost = |i: usize, j: usize| -> f64 {
        let d = pts[j] - pts[i];
        let l = d.norm().max(1e-12);
        1.0 - raw[i].dot(&raw[j]).abs() + (d.dot(&raw[i]) / l).abs()
    };
    // Confident samples: ray parity. From a sample, march (sphere tracing on the kd-tree)
    // along +n and −n and count the sample sheets crossed; toward the outside of a closed
    // surface the count is even, toward the inside odd. Where the two parities differ the
    // even side is outward; elsewhere (one-view clouds, noisy spots) the sample is undecided.
    let rho: Vec<f64> = (0..n)
        .map(|i| nbrs[i].iter().map(|&j| (pts[j] - pts[i]).norm()).sum::<f64>() / nbrs[i].len().max(1) as f64)
        .collect();
    let (blo, bhi) = pts.iter().fold(
        (V3::repeat(f64::INFINITY), V3::repeat(f64::NEG_INFINITY)),
        |(a, b), p| (a.inf(p), b.sup(p)),
    );
    let diag = (bhi - blo).norm();
    let crossings = |i: usize, dir: V3| -> usize {
        let mut t = 1.2 * rho[i];
        let mut in_sheet = false;
        let mut count = 0;
        while t < diag {
            let (j, d2) = tree.nearest(&(pts[i] + dir * t));
            let d = d2.sqrt();
            let thr = 0.9 * rho[j];
            if d < thr {
                if !in_sheet {
                    count += 1;
                    in_sheet = true;
                }
                t += 0.5 * rho[j];
            } else {
                in_sheet = false;
                t += (d - thr).max(0.5 * rho[j]);
            }
        }
        count
    };
    let parity: Vec<(usize, usize)> = (0..n)
        .into_par_iter()
        .map(|i| (crossings(i, raw[i]) % 2, crossings(i, -raw[i]) % 2))
        .collect();
    let mut confident = vec![false; n];
    for (i, &(f, b)) in parity.iter().enumerate() {
        if f != b {
            confident[i] = true;
            if f == 1 {
                normals[i] = -normals[i];
            }
        }
    }
    // Orientation spreads from all confident samples at once along a minimum spanning
    // forest; a component without any confident sample is seeded pointing away from the
    // centroid.
    let mut done = vec![false; n];
    let mut heap = std::collections::BinaryHeap::new();
    for i in (0..n).filter(|&i| confident[i]) {
        done[i] = true;
        for &j in &nbrs[i] {
            heap.push(Edge(cost(i, j), i, j));
        }
    }
    for s in std::iter::once(usize::MAX).chain(0..n) {
        if s != usize::MAX {
            if done[s] {
                continue;
            }
            done[s] = true;
            if normals[s].dot(&(pts[s] - centroid)) < 0.0 {
                normals[s] = -normals[s];
            }
            for &j in &nbrs[s] {
                heap.push(Edge(cost(s, j), s, j));
            }
        }
        while let Some(Edge(_, from, to)) = heap.pop() {
            if done[to] {
                continue;
            }
            done[to] = true;
            let c = normals[to].dot(&normals[from]);
            // across a sharp crease the dot product says little: take the orientation that
            // makes the crease convex, (n_to − n_from)·(p_to − p_from) > 0
            let flip = if c.abs() > 0.3 {
                c < 0.0
            } else {
                (normals[to] - normals[from]).dot(&(pts[to] - pts[from]))
                    < (-normals[to] - normals[from]).dot(&(pts[to] - pts[from]))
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

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn sphere_normals_point_outward() {
        // points on a sphere of radius 4 cm
        let mut pts = Vec::new();
        let n = 3000;
        for i in 0..n {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let phi = i as f64 * 2.399_963_229_728_653;
            let r = (1.0 - z * z).sqrt();
            pts.push(V3::new(r * phi.cos(), r * phi.sin(), z) * 0.04);
        }
        let tree = KdTree::new(&pts);
        let nr = estimate_normals(&pts, &tree);
        let bad = pts.iter().zip(&nr).filter(|(p, n)| p.dot(n) < 0.0).count();
        assert_eq!(bad, 0, "sphere: {bad} inward normals");
    }
}
