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
//! space, so penetration through the unseen side is not detected — unless its camera is known
//! and the view is completed ([`super::unseen`]): then, farther than
//! [`super::unseen::VIEW_SIGN_BAND`] × ρ from the nearest sample, the sign is the view
//! solid's (inside the silhouette and between the observed range and the partners').
//!
//! Outliers: [`isolated_points`] finds samples with fewer than [`OUTLIER_NEIGHBOURS`]
//! neighbours within [`OUTLIER_RADIUS_FACTOR`] × the cloud's median spacing, far sparser
//! than their own neighbourhood, or off the plane of their neighbours; cloud loading drops them before normals are estimated and
//! reports the count.
//!
//! Bounds (every loop here terminates for any finite input, NaN included):
//! - PCA: `SymmetricEigen::try_new` with at most [`EIGEN_MAX_SWEEPS`] QR sweeps; a covariance
//!   that does not converge (non-finite input) gives the normal +z.
//! - Ray-parity marching: a sample's ρ is its mean distance to the neighbours kept in the
//!   orientation graph, or to its raw k nearest when none are kept, floored at
//!   `ρ_min = max(¼ median ρ, 2·10⁻⁴ · diagonal)`; every step advances by at least ρ_min / 2,
//!   and the march stops after `⌈2 · diagonal / ρ_min⌉ + 1 ≤ 10⁴ + 1` steps. (Before this
//!   bound, a stray point whose neighbour edges were all dropped had ρ = 0 and its own march
//!   never advanced: the hang of `tests/data/normals_hang.ply`.)
//! - Orientation spreading: every heap pop marks one sample done and pushes at most k edges,
//!   so it runs at most n·k pops; the vote runs twice.
//! - k-NN: the kd-tree visits each node at most once per query.
use super::kdtree::KdTree;
use crate::math::V3;

/// Neighbours (besides itself) the outlier tests look at.
pub const OUTLIER_NEIGHBOURS: usize = 6;
/// The outlier radius as a multiple of the cloud's median distance to the
/// [`OUTLIER_NEIGHBOURS`]-th nearest neighbour.
pub const OUTLIER_RADIUS_FACTOR: f64 = 3.0;
/// A sample whose [`OUTLIER_NEIGHBOURS`]-th neighbour distance exceeds this multiple of the
/// median of its neighbours' own such distances is an outlier (a stray point hovering off a
/// denser surface).
pub const OUTLIER_DENSITY_RATIO: f64 = 2.5;
/// A sample farther than this multiple of its mean neighbour distance from the plane of its 12
/// nearest others hovers off the surface (noise there is far smaller than the spacing).
pub const OUTLIER_PLANE_FACTOR: f64 = 0.7;
/// Iteration cap of the 3×3 eigen-decomposition (nalgebra QR sweeps); 3×3 covariances of
/// finite points converge in well under 20.
pub const EIGEN_MAX_SWEEPS: usize = 100;

/// Indices of isolated samples, and the radius used (m). With `d(i)` the distance from sample
/// `i` to its [`OUTLIER_NEIGHBOURS`]-th nearest other sample, `i` is isolated when
/// `d(i) > OUTLIER_RADIUS_FACTOR · median_j d(j)` (fewer than k neighbours within a radius that
/// follows the cloud's own density) or `d(i) > OUTLIER_DENSITY_RATIO · median_{j ∈ kNN(i)} d(j)`
/// (far sparser than the surface around it) or it lies farther than
/// `OUTLIER_PLANE_FACTOR` × its mean 12-neighbour distance from the plane of its 12 nearest
/// others (hovering off the surface). Empty for clouds of fewer than `2 · OUTLIER_NEIGHBOURS`
/// points. On the demo mug cloud (8000 points) with 160 points uniform in its box grown by
/// 2 cm, a numpy replica of these rules drops 136 of the 160 (those left lie within about
/// 1.5 mm of the surface) and 5 of the 8000 surface points.
pub fn isolated_points(pts: &[V3]) -> (Vec<usize>, f64) {
    let k = OUTLIER_NEIGHBOURS;
    if pts.len() < 2 * k {
        return (Vec::new(), 0.0);
    }
    let tree = KdTree::new(pts);
    use rayon::prelude::*;
    // the query point itself comes back first (distance 0)
    let nn: Vec<Vec<(usize, f64)>> = pts.par_iter().map(|p| tree.knn(p, k + 1)).collect();
    let dk: Vec<f64> = nn.iter().map(|v| v[k].1.sqrt()).collect();
    let median = |mut v: Vec<f64>| -> f64 {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let radius = OUTLIER_RADIUS_FACTOR * median(dk.clone());
    // off-surface test: distance to the plane of the 12 nearest others over their mean distance
    let off_plane: Vec<bool> = pts
        .par_iter()
        .map(|p| {
            let nb = tree.knn(p, 13);
            let others: Vec<V3> = nb[1..].iter().map(|e| pts[e.0]).collect();
            let spacing = nb[1..].iter().map(|e| e.1.sqrt()).sum::<f64>() / 12.0;
            let mean = others.iter().sum::<V3>() / others.len() as f64;
            let cov = others.iter().fold(nalgebra::Matrix3::zeros(), |c, q| {
                c + (q - mean) * (q - mean).transpose()
            });
            (p - mean).dot(&plane_normal(&cov)).abs() > OUTLIER_PLANE_FACTOR * spacing
        })
        .collect();
    let out = (0..pts.len())
        .filter(|&i| {
            dk[i] > radius
                || dk[i] > OUTLIER_DENSITY_RATIO * median(nn[i][1..].iter().map(|e| dk[e.0]).collect())
                || off_plane[i]
        })
        .collect();
    (out, radius)
}

/// Unit normal of a 3×3 covariance: the eigenvector of its smallest eigenvalue, from
/// `SymmetricEigen::try_new` capped at [`EIGEN_MAX_SWEEPS`]; +z when it does not converge or
/// the input is not finite.
pub fn plane_normal(cov: &nalgebra::Matrix3<f64>) -> V3 {
    match nalgebra::SymmetricEigen::try_new(*cov, f64::EPSILON, EIGEN_MAX_SWEEPS) {
        Some(eig) => {
            let n: V3 = eig.eigenvectors.column(eig.eigenvalues.imin()).into_owned();
            if n.iter().all(|c| c.is_finite()) { n } else { V3::z() }
        }
        None => V3::z(),
    }
}

/// Scatter matrix `Σ (p − p̄)(p − p̄)ᵀ` of `pts` about their mean `p̄` (m²; the covariance
/// times the count); zero for no points.
pub fn scatter<I: Iterator<Item = V3> + Clone>(pts: I) -> nalgebra::Matrix3<f64> {
    let n = pts.clone().count();
    if n == 0 {
        return nalgebra::Matrix3::zeros();
    }
    let mean = pts.clone().sum::<V3>() / n as f64;
    pts.fold(nalgebra::Matrix3::zeros(), |c, p| {
        c + (p - mean) * (p - mean).transpose()
    })
}

/// Points (the sample itself included) whose covariance gives a sample's PCA normal.
pub const NORMAL_NEIGHBOURS: usize = 12;

/// Unoriented PCA normal ([`plane_normal`]) of the points of `pts` that `nb` (k-NN results:
/// index, squared distance) names.
pub fn pca_normal(pts: &[V3], nb: &[(usize, f64)]) -> V3 {
    plane_normal(&scatter(nb.iter().map(|e| pts[e.0])))
}

/// Estimate oriented normals (see module docs).
pub fn estimate_normals(pts: &[V3], tree: &KdTree) -> Vec<V3> {
    let n = pts.len();
    let k = NORMAL_NEIGHBOURS.min(n);
    let centroid = pts.iter().sum::<V3>() / n.max(1) as f64;
    use rayon::prelude::*;
    let est: Vec<(V3, Vec<usize>)> = pts
        .par_iter()
        .map(|p| {
            let nb = tree.knn(p, k);
            let nv = pca_normal(pts, &nb);
            (nv, nb.iter().map(|e| e.0).filter(|&j| pts[j] != *p).collect::<Vec<_>>())
        })
        .collect();
    let (mut normals, raw_nbrs): (Vec<V3>, Vec<Vec<usize>>) = est.into_iter().unzip();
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
            raw_nbrs[i]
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
    let mean_dist = |i: usize, js: &mut dyn Iterator<Item = usize>| -> Option<f64> {
        let (s, c) = js.fold((0.0, 0usize), |(s, c), j| (s + (pts[j] - pts[i]).norm(), c + 1));
        (c > 0).then(|| s / c as f64)
    };
    let rho_raw: Vec<f64> = (0..n)
        .map(|i| {
            mean_dist(i, &mut nbrs[i].iter().copied())
                .or_else(|| mean_dist(i, &mut raw_nbrs[i].iter().copied()))
                .unwrap_or(0.0)
        })
        .collect();
    let (blo, bhi) = pts.iter().fold(
        (V3::repeat(f64::INFINITY), V3::repeat(f64::NEG_INFINITY)),
        |(a, b), p| (a.inf(p), b.sup(p)),
    );
    let diag = (bhi - blo).norm();
    // ρ is floored (module docs), so every step of the march advances by at least
    // h_min = ρ_min / 2 and the march takes at most diag / h_min steps
    let rho_min = {
        let mut s = rho_raw.clone();
        s.sort_by(f64::total_cmp);
        (0.25 * s[n / 2]).max(2e-4 * diag)
    };
    let rho: Vec<f64> = rho_raw.iter().map(|r| r.max(rho_min)).collect();
    let max_steps = if rho_min > 0.0 {
        (2.0 * diag / rho_min).ceil() as usize + 1
    } else {
        0
    };
    let crossings = |i: usize, dir: V3| -> usize {
        let mut t = 1.2 * rho[i];
        let mut in_sheet = false;
        let mut count = 0;
        let mut steps = 0;
        while t < diag && steps < max_steps {
            steps += 1;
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
    /// A completed one-view cloud: the solid its view implies, which decides the sign
    /// farther than [`super::unseen::VIEW_SIGN_BAND`] × ρ from the nearest sample.
    pub view: Option<Box<super::unseen::ViewSolid>>,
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
            view: None,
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
        let mut s = if a < 0.0 { -1.0 } else { 1.0 };
        // away from the samples a completed view's solid decides: a gap between the
        // observed points and their partners must not read as inside far from both
        if let Some(v) = &self.view
            && dist > super::unseen::VIEW_SIGN_BAND * rho
            && let Some(inside) = v.inside(p)
        {
            s = if inside { -1.0 } else { 1.0 };
        }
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

    fn fibonacci_sphere(n: usize, r: f64) -> Vec<V3> {
        (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let phi = i as f64 * 2.399_963_229_728_653;
                let s = (1.0 - z * z).sqrt();
                V3::new(s * phi.cos(), s * phi.sin(), z) * r
            })
            .collect()
    }

    #[test]
    fn stray_points_and_duplicates_terminate() {
        // a stray point just off the surface, a cluster of coincident points and a far
        // outlier: each used to be able to stall the parity march (ρ = 0)
        let mut pts = fibonacci_sphere(400, 0.04);
        pts.push(V3::new(0.0, 0.0, 0.047));
        for _ in 0..13 {
            pts.push(V3::new(0.1, 0.1, 0.1));
        }
        let tree = KdTree::new(&pts);
        let t0 = std::time::Instant::now();
        let nr = estimate_normals(&pts, &tree);
        assert_eq!(nr.len(), pts.len());
        assert!(nr.iter().all(|n| n.iter().all(|c| c.is_finite())));
        assert!(t0.elapsed().as_secs_f64() < 5.0);
        // the sphere itself is still oriented outward
        let bad = (0..400).filter(|&i| pts[i].dot(&nr[i]) < 0.0).count();
        assert!(bad <= 4, "{bad} inward normals");
    }

    #[test]
    fn isolated_points_found() {
        let mut pts = fibonacci_sphere(2000, 0.04);
        let far = [
            V3::new(0.0, 0.0, 0.0),
            V3::new(0.06, 0.0, 0.0),
            V3::new(0.0, -0.07, 0.02),
        ];
        pts.extend(far);
        let (out, radius) = isolated_points(&pts);
        assert_eq!(out, vec![2000, 2001, 2002], "radius {radius}");
        // spacing of 2000 points on a 4 cm sphere is about 3 mm
        assert!(radius > 0.003 && radius < 0.03, "{radius}");
        assert!(isolated_points(&pts[..5]).0.is_empty());
    }

    #[test]
    fn plane_normal_is_bounded_on_bad_input() {
        let flat = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1e-9);
        assert!((plane_normal(&flat).z.abs() - 1.0).abs() < 1e-12);
        let nan = nalgebra::Matrix3::from_element(f64::NAN);
        assert_eq!(plane_normal(&nan), V3::z());
    }
}
