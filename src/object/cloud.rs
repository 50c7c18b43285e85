//! Point-cloud distance: nearest sample with an estimated, consistently oriented normal.
//!
//! Normals: the sheet normal ([`sheet_normal`]): PCA of the 24 nearest neighbours, refitted
//! twice to those within 0.3 ρ of the sample's tangent plane, so that the other face of a wall
//! thinner than the sample spacing does not tilt it. Orientation:
//! a sample is *confident* when ray parity decides: marching from it along +n and −n,
//! a closed surface is crossed an even number of times going outward and an odd number going
//! inward; the even side is outward. Two marches count the crossings: a coarse one (sphere
//! tracing on the kd-tree, sheets of half-thickness 0.9 ρ, ρ = the mean neighbour distance,
//! starting 1.2 ρ out) that is robust to noise but merges a thin wall's two faces into one
//! sheet — which turns every normal on a cup's inner face into the wall — and a fine one
//! (a sheet is within [`FINE_BAND`] · ρ of a nearby sample's tangent plane, inside its patch)
//! that resolves them (run where a sample is beside a thin wall or the coarse march is
//! silent); a sample is confident when both decide alike or one decides alone (beside a
//! thin wall, the fine one).
//! The orientation then spreads
//! from all confident samples along a minimum spanning forest of the 12-NN graph (after
//! Hoppe et al. 1992) whose edge cost favours neighbours with parallel normals lying in each
//! other's tangent plane, and drops edges that run across a thin wall (offset mostly along
//! both normals, or parallel sheets each off the other's tangent plane on the same side by
//! more than [`WALL_OFFSET`] · ρ); across a sharp crease (normals within 73° of perpendicular) it takes the
//! orientation that makes the crease convex; two rounds of a neighbour majority vote remove isolated flips.
//! On the development cups' 8k-point clouds (065-g, 065-j: walls about 1.9 mm, spacing
//! 2.4 mm; `examples/normals_check`) the normals on the mesh's outward side rise from 62 / 59 %
//! to 92 / 89 % (median |cos| 0.90 → 0.998), the distance's sign 2 mm off the surface agrees
//! with the mesh's at 85 / 81 % (was 58 / 55 %); the spatula 90 → 97 %, the fork 95 → 98 %,
//! the other development clouds within 0.2 points (`experiments/README.md`).
//! Parts much thinner than the sample spacing (a wall under 0.2 ρ) and thin rims can
//! still get flipped normals. Supplied normals are kept.
//!
//! Signed distance to the nearest sample `q` with normal `n` and local spacing `ρ` (mean
//! distance to its 12 neighbours): with `a = (p − q)·n` and `t² = |p − q|² − a²`,
//! `d(p) = sign(a) · √(a² + max(0, t² − ρ²))` — point-to-plane over the sample's own
//! patch, Euclidean farther away. Thin parts ([`slab_partners`], [`thin_samples`]): a point
//! off one face of a wall thinner than the spacing is often nearer a sample of the other
//! face, whose normal points away from it, and a flipped normal there makes the space behind
//! it read as inside. Where the nearest sample has a *slab partner* on the part's other face
//! (opposite normal, each behind the other; `w` the partner's depth behind it) or lies on a
//! *thin sheet* (a complete cloud's fill reads outside on both sides of it; `w = 0`), the part
//! is taken as a slab about the mid-surface, `h = max(w, ρ)` thick
//! ([`SLAB_MIN_THICKNESS`]): with `o = a + w/2`, `d(p) = sign(|o| − h/2) · √((|o| − h/2)² +
//! max(0, t² − ρ²))`, outward normal `sign(o) · n` — whatever the sample's own orientation.
//! The minimum thickness is what the distance grid (cell ≈ ρ) and the surface the hold check
//! simulates need to see the wall: with the exact slab (`h = w`) the development probes
//! agreed far better with the mesh (the plate 2 mm off: 61.6 → 97.5 %), but the grids
//! missed walls thinner than a cell, the fingers crossed them, and fewer grasps held on the
//! meshes (MuJoCo, `ycb_cloud_dev_hard.txt`: 84 against 96 held of 128 with `h ≥ ρ`;
//! twenty-fourth session's code 78 of 105 delivered). The cost: within (ρ − w)/2 of a thin
//! wall's faces the distance reads inside (1 mm off the plate's faces 74 % of the probes, off
//! the cups' 6–9 %). Probes 5 mm off the mesh that agree in sign, before → now: plate
//! 69.5 → 97.9 %, cups 93.3 / 89.4 → 94.5 / 92.7 %, the other development clouds within
//! 0.3 points (`examples/normals_check`; the twenty-sixth session's table in
//! `experiments/README.md`). A cloud taken as complete (no camera) takes the sign
//! farther than [`FILL_BLOCK`] · ρ from the nearest sample from a flood fill of the space
//! its samples enclose ([`OutsideFill`]): on the development clouds the probes more than
//! 5 mm off the mesh that read inside though outside fell from up to 11 % (cups 6.5 / 11.2 %,
//! spatula 7.5 %, potted meat can 6.4 %, fork 5.1 %) to ≤ 0.5 %, none read outside though inside
//! (`examples/normals_check`); a block radius of 1.2 ρ let the fill leak into the can, the
//! bottle and the box, 1.5 ρ did not. Quality: within a few tenths of a millimetre on flat and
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
//! - The fine march: steps of at least [`FINE_STEP`] · ρ_min, at most
//!   `⌈diagonal / (FINE_STEP · ρ_min)⌉ + 1` of them.
//! - The fill: at most [`FILL_MAX_CELLS`] cells, each queued once.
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
/// The fine parity march ([`estimate_normals`]): a point is on a sample's sheet within this
/// multiple of the sample's spacing ρ of its tangent plane.
pub const FINE_BAND: f64 = 0.1;
/// An edge of the orientation graph crosses a thin wall when both samples lie off the other's
/// tangent plane, on the same side, by more than this multiple of their spacing
/// ([`estimate_normals`]).
pub const WALL_OFFSET: f64 = 0.2;
/// The fine parity march's step near the samples, as a multiple of the nearest sample's ρ.
pub const FINE_STEP: f64 = 0.05;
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

/// Neighbours the sheet normal ([`sheet_normal`]) starts from: twice [`NORMAL_NEIGHBOURS`], so
/// that a patch is wide against a wall's thickness.
pub const SHEET_NEIGHBOURS: usize = 24;
/// A neighbour belongs to a sample's own sheet when it lies within this multiple of the
/// sample's spacing ρ of the sample's tangent plane ([`sheet_normal`]).
pub const SHEET_BAND: f64 = 0.3;
/// Refits of [`sheet_normal`] after the first PCA.
pub const SHEET_REFITS: usize = 2;

/// Unoriented normal of the sheet a sample lies on, robust to a second sheet close behind it
/// (the two faces of a wall thinner than the sample spacing, which a plain PCA of the nearest
/// points mixes into one thick, badly conditioned patch). `nb`: the sample's
/// [`SHEET_NEIGHBOURS`] nearest points (index, squared distance; the sample first), `rho`: its
/// spacing (mean distance to its [`NORMAL_NEIGHBOURS`] − 1 nearest others). PCA of all of
/// them, then [`SHEET_REFITS`] times: PCA of those within [`SHEET_BAND`] · ρ of the plane
/// through the sample with the last normal (the sample always kept; the last normal kept
/// when fewer than 4 remain). On the development cups (065-g, 065-j; walls about 1.9 mm,
/// spacing 2.4 mm, 8000 points; `examples/normals_check`) the median |cos| to the mesh normal
/// rises from 0.90–0.93 to 0.998–0.999 (5th percentile 0.26–0.30 → 0.51–0.57); on solid
/// parts it changes little.
pub fn sheet_normal(pts: &[V3], nb: &[(usize, f64)], rho: f64) -> V3 {
    let Some(&(i, _)) = nb.first() else {
        return V3::z();
    };
    let mut n = pca_normal(pts, nb);
    for _ in 0..SHEET_REFITS {
        let kept: Vec<V3> = nb
            .iter()
            .map(|e| pts[e.0])
            .filter(|q| (q - pts[i]).dot(&n).abs() < SHEET_BAND * rho || *q == pts[i])
            .collect();
        if kept.len() < 4 {
            break;
        }
        n = plane_normal(&scatter(kept.into_iter()));
    }
    n
}

/// Axis-aligned bounds (min corner, max corner) of `pts`; (+∞, −∞) for none.
fn bounds(pts: &[V3]) -> (V3, V3) {
    pts.iter().fold(
        (V3::repeat(f64::INFINITY), V3::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    )
}

/// Estimate oriented normals (see module docs).
pub fn estimate_normals(pts: &[V3], tree: &KdTree) -> Vec<V3> {
    let n = pts.len();
    let k = NORMAL_NEIGHBOURS.min(n);
    let ks = SHEET_NEIGHBOURS.min(n);
    let centroid = pts.iter().sum::<V3>() / n.max(1) as f64;
    use rayon::prelude::*;
    let est: Vec<(V3, (Vec<usize>, f64))> = pts
        .par_iter()
        .map(|p| {
            let wide = tree.knn(p, ks);
            let nb = &wide[..k.min(wide.len())];
            let others: Vec<usize> = nb.iter().map(|e| e.0).filter(|&j| pts[j] != *p).collect();
            let rho = others.iter().map(|&j| (pts[j] - p).norm()).sum::<f64>() / others.len().max(1) as f64;
            (sheet_normal(pts, &wide, rho), (others, rho))
        })
        .collect();
    let (mut normals, nb_spacing): (Vec<V3>, Vec<(Vec<usize>, f64)>) = est.into_iter().unzip();
    let (raw_nbrs, spacing): (Vec<Vec<usize>>, Vec<f64>) = nb_spacing.into_iter().unzip();
    if n == 0 {
        return normals;
    }
    // Prim's minimum spanning tree over the kNN graph; an edge costs
    // 1 − |nᵢ·nⱼ| + |(pⱼ − pᵢ)·nᵢ| / |pⱼ − pᵢ|, so the orientation travels along the surface
    // (similar normals, neighbours in the tangent plane) before it crosses a thin wall.
    let raw = normals.clone();
    // the orientation graph keeps only edges that run along the surface: an edge crosses a
    // thin wall (inner to outer face of a cup) and would carry the orientation through it
    // when its offset is mostly along both normals, or when the two sheets are parallel and
    // each sample lies off the other's tangent plane on the same side by more than
    // WALL_OFFSET · ρ (on one curved sheet the two offsets have opposite signs)
    let crosses_wall = |i: usize, j: usize| -> bool {
        let d = pts[j] - pts[i];
        let l = d.norm().max(1e-12);
        let (a, b) = (d.dot(&raw[i]), d.dot(&raw[j]));
        if (a / l).abs() > 0.7 && (b / l).abs() > 0.7 {
            return true;
        }
        let c = raw[i].dot(&raw[j]);
        let b = if c < 0.0 { -b } else { b };
        c.abs() > 0.7 && a * b > 0.0 && a.abs() > WALL_OFFSET * spacing[i] && b.abs() > WALL_OFFSET * spacing[j]
    };
    let nbrs: Vec<Vec<usize>> = (0..n)
        .map(|i| raw_nbrs[i].iter().copied().filter(|&j| !crosses_wall(i, j)).collect())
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
            // with no kept edge: the mean distance to the raw k nearest, `spacing`
            mean_dist(i, &mut nbrs[i].iter().copied()).unwrap_or(spacing[i])
        })
        .collect();
    let (blo, bhi) = bounds(pts);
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
    // The fine march resolves sheets closer than ρ (a thin wall's two faces): a step from
    // the sample is on a sheet when it lies within FINE_BAND · ρ_j of the tangent plane of
    // one of its 4 nearest samples j, inside that sample's patch (lateral distance < ρ_j);
    // steps of FINE_STEP · ρ near the samples, sphere tracing farther away. It starts on
    // the sample's own sheet, so only the sheets the ray crosses count.
    let fine_min_step = FINE_STEP * rho_min;
    let fine_max_steps = if rho_min > 0.0 {
        (diag / fine_min_step).ceil() as usize + 1
    } else {
        0
    };
    let fine_crossings = |i: usize, dir: V3| -> usize {
        let mut t = 0.0;
        let mut in_sheet = true;
        let mut count = 0;
        let mut steps = 0;
        while t < diag && steps < fine_max_steps {
            steps += 1;
            let x = pts[i] + dir * t;
            let nb = tree.knn(&x, 4);
            let hit = nb.iter().any(|&(j, d2)| {
                let a = (x - pts[j]).dot(&raw[j]);
                a.abs() < FINE_BAND * rho[j] && d2 - a * a < rho[j] * rho[j]
            });
            if hit && !in_sheet {
                count += 1;
            }
            in_sheet = hit;
            let (j0, d0) = (nb[0].0, nb[0].1.sqrt());
            t += if d0 < 1.5 * rho[j0] {
                (FINE_STEP * rho[j0]).max(fine_min_step)
            } else {
                (d0 - rho[j0]).max(0.5 * rho_min)
            };
        }
        count
    };
    // A sample is confident when both marches decide (its two parities differ) alike, or
    // one decides and the other does not — but beside a thin wall (an edge of the sample
    // crosses one) the coarse march's word alone is not enough. The fine march runs where
    // the coarse one may be wrong or silent: beside a thin wall or undecided.
    let decide = |f: usize, b: usize| (f != b).then_some(f == 0);
    let parity: Vec<Option<bool>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let coarse = decide(crossings(i, raw[i]) % 2, crossings(i, -raw[i]) % 2);
            let near_wall = nbrs[i].len() < raw_nbrs[i].len();
            let fine = (coarse.is_none() || near_wall)
                .then(|| decide(fine_crossings(i, raw[i]) % 2, fine_crossings(i, -raw[i]) % 2))
                .flatten();
            match (coarse, fine) {
                (Some(c), Some(f)) => (c == f).then_some(c),
                // beside a thin wall the coarse march alone is right 72–76 % of the time
                // on the development cups (the fine march alone 94–95 %): undecided
                (Some(_), None) if near_wall => None,
                (c, f) => c.or(f),
            }
        })
        .collect();
    let mut confident = vec![false; n];
    for (i, p) in parity.iter().enumerate() {
        if let Some(outward) = *p {
            confident[i] = true;
            if !outward {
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
    /// A cloud taken as complete (no camera; [`CloudField::enclose`]): the space its samples enclose ([`OutsideFill`]),
    /// which decides the sign farther than [`FILL_BLOCK`] × ρ from the nearest sample.
    pub fill: Option<Box<OutsideFill>>,
    /// Per sample, its partner on the other face of a thin part ([`slab_partners`]), or
    /// `u32::MAX`: near it the part is a slab about their mid-surface (module docs).
    pub slab: Vec<u32>,
    /// Per sample, whether it lies on a thin sheet: the fill ([`CloudField::enclose`]) reads
    /// outside on both sides of it ([`thin_samples`]); empty without a fill. Near such a
    /// sample the part is a slab about it (module docs).
    pub thin: Vec<bool>,
}

/// Whether each sample lies on a thin sheet: stepping from it along `+n` and along `−n` by
/// 2, 2.5, … [`SLAB_DEPTH`] ρ, the first cell of `fill` that is not blocked reads outside on both sides.
/// A point behind such a sample is as likely on the sheet's far side as in its material, so
/// [`CloudField::closest`] takes the sheet as a slab about the sample, whatever its normal's
/// orientation.
pub fn thin_samples(points: &[V3], normals: &[V3], spacing: &[f64], fill: &OutsideFill) -> Vec<bool> {
    let side = |q: &V3, n: V3, r: f64| {
        (4..=(2.0 * SLAB_DEPTH) as usize)
            .map(|k| fill.inside(&(q + n * (0.5 * k as f64 * r))))
            .find(|v| v.is_some())
            .flatten()
    };
    points
        .iter()
        .zip(normals)
        .zip(spacing)
        .map(|((q, n), &r)| side(q, *n, r) == Some(false) && side(q, -n, r) == Some(false))
        .collect()
}

/// A sample's slab partner lies within this multiple of its spacing ρ of it, or of its
/// normal line up to [`SLAB_DEPTH`] · ρ behind it ([`slab_partners`]).
pub const SLAB_REACH: f64 = 2.0;
/// How far behind a sample ([`SLAB_REACH`]) its slab partner is looked for: the depth of the
/// thin-sheet test ([`thin_samples`]).
pub const SLAB_DEPTH: f64 = 5.0;
/// A thin part ([`CloudField::closest`]) is modelled as a slab about its mid-surface at
/// least this multiple of the sample spacing ρ thick, so that the distance grid (its cell
/// about ρ) still sees a wall thinner than its cell.
pub const SLAB_MIN_THICKNESS: f64 = 1.0;
/// A slab partner's normal is within this cosine of the opposite of the sample's.
pub const SLAB_COS: f64 = -0.5;

/// Each sample's partner on the other face of a thin part, or `u32::MAX`: among its 16
/// nearest others within [`SLAB_REACH`] · ρ, else among the samples nearest to points on
/// its normal line behind it (every ½ ρ down to [`SLAB_DEPTH`] · ρ), those facing away from
/// it (`n_i · n_j < SLAB_COS`) that it and they both lie behind (`(q_j − q_i)·n_i < 0` and
/// `(q_i − q_j)·n_j < 0`: the two faces of a slab, not the two sides of a gap, whose normals
/// face each other); of the 16 neighbours, the one nearest its normal line.
pub fn slab_partners(points: &[V3], normals: &[V3], spacing: &[f64], tree: &KdTree) -> Vec<u32> {
    let facing_away = |i: usize, j: usize| {
        let (d, n, m) = (points[j] - points[i], normals[i], normals[j]);
        j != i && n.dot(&m) < SLAB_COS && d.dot(&n) < 0.0 && d.dot(&m) > 0.0
    };
    points
        .iter()
        .enumerate()
        .map(|(i, q)| {
            let (n, rho) = (normals[i], spacing[i]);
            let r = SLAB_REACH * rho;
            let mut best = (f64::INFINITY, u32::MAX);
            for (j, d2) in tree.knn(q, 17) {
                if d2 <= r * r && facing_away(i, j) {
                    let a = (points[j] - q).dot(&n);
                    if d2 - a * a < best.0 {
                        best = (d2 - a * a, j as u32);
                    }
                }
            }
            if best.1 == u32::MAX {
                let steps = (2.0 * SLAB_DEPTH) as usize;
                best.1 = (1..=steps)
                    .map(|k| tree.nearest(&(q - n * (0.5 * k as f64 * rho))).0)
                    .find(|&j| facing_away(i, j))
                    .map_or(u32::MAX, |j| j as u32);
            }
            best.1
        })
        .collect()
}

/// One kd-tree per part over that part's points, with the points' indices.
fn part_trees(points: &[V3], labels: &[usize], nparts: usize) -> Vec<(KdTree, Vec<usize>)> {
    (0..nparts)
        .map(|p| {
            let ids: Vec<usize> = (0..points.len()).filter(|&i| labels[i] == p).collect();
            let pts: Vec<V3> = ids.iter().map(|&i| points[i]).collect();
            (KdTree::new(&pts), ids)
        })
        .collect()
}

/// Samples block the cells within this multiple of their spacing ρ ([`OutsideFill`]).
/// 2: on the development clouds (8k points) no interior was reached through the gaps of
/// random sampling, and an opening (a cup's mouth, a handle's loop) is many ρ wide.
pub const FILL_BLOCK: f64 = 2.0;
/// The fill's cell edge as a multiple of the cloud's median spacing.
pub const FILL_CELL: f64 = 0.5;
/// Most cells of the fill's grid (the cell grows to stay under it).
pub const FILL_MAX_CELLS: usize = 1 << 22;

/// The space a complete cloud encloses, by a flood fill: on a grid over the cloud's box
/// grown by two cells plus [`FILL_BLOCK`] · ρ_max, a cell is *blocked* when its centre lies
/// within [`FILL_BLOCK`] · ρ_i of a sample i, and every unblocked cell that the fill reaches
/// from the grid's border (6-connected) is outside; the unblocked cells it does not reach are
/// inside. Far from the samples this decides the sign instead of the nearest sample's
/// normal, so that one flipped normal (a cup's rim, a fork's tine) does not make the whole
/// region of space nearest to it read as inside, and a cup's open cavity reads as outside
/// whatever its inner face's normals. Cost: one pass over each sample's cube of cells and one
/// breadth-first fill, at most [`FILL_MAX_CELLS`] cells.
#[derive(Debug, Clone)]
pub struct OutsideFill {
    lo: V3,
    cell: f64,
    dims: [usize; 3],
    /// 0 blocked, 1 reached from the border (outside), 2 enclosed (inside)
    state: Vec<u8>,
}

/// Index of cell `c` (x fastest) in a grid of `dims` cells.
fn cell_index(dims: &[usize; 3], c: [usize; 3]) -> usize {
    (c[2] * dims[1] + c[1]) * dims[0] + c[0]
}

impl OutsideFill {
    /// The fill of `points` with spacings `spacing` (m); `None` for an empty cloud or a
    /// degenerate spacing.
    pub fn new(points: &[V3], spacing: &[f64]) -> Option<OutsideFill> {
        let mut sp: Vec<f64> = spacing.iter().copied().filter(|r| r.is_finite() && *r > 0.0).collect();
        if points.is_empty() || sp.is_empty() {
            return None;
        }
        sp.sort_by(f64::total_cmp);
        let rho_max = sp[sp.len() - 1];
        let (lo, hi) = bounds(points);
        if !(lo.iter().chain(hi.iter()).all(|v| v.is_finite())) {
            return None;
        }
        let mut cell = FILL_CELL * sp[sp.len() / 2];
        let (lo, hi) = loop {
            let margin = FILL_BLOCK * rho_max + 2.0 * cell;
            let (l, h) = (lo - V3::repeat(margin), hi + V3::repeat(margin));
            let cells: f64 = (h - l).iter().map(|e| (e / cell).ceil().max(1.0)).product();
            if cells <= FILL_MAX_CELLS as f64 {
                break (l, h);
            }
            cell *= (cells / FILL_MAX_CELLS as f64).cbrt() * 1.01;
        };
        let dims = [0, 1, 2].map(|a| ((hi[a] - lo[a]) / cell).ceil().max(1.0) as usize);
        let at = |x: usize, y: usize, z: usize| cell_index(&dims, [x, y, z]);
        let mut state = vec![2u8; dims[0] * dims[1] * dims[2]];
        for (p, &r) in points.iter().zip(spacing) {
            let r = FILL_BLOCK
                * if r.is_finite() && r > 0.0 {
                    r.min(rho_max)
                } else {
                    sp[0]
                };
            let range = |a: usize| {
                let a0 = (((p[a] - r - lo[a]) / cell).floor().max(0.0) as usize).min(dims[a] - 1);
                let a1 = (((p[a] + r - lo[a]) / cell).floor().max(0.0) as usize).min(dims[a] - 1);
                a0..=a1
            };
            for z in range(2) {
                for y in range(1) {
                    for x in range(0) {
                        let c = lo + V3::new(x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5) * cell;
                        if (c - p).norm_squared() <= r * r {
                            state[at(x, y, z)] = 0;
                        }
                    }
                }
            }
        }
        // breadth-first fill from every unblocked border cell
        let mut queue = std::collections::VecDeque::new();
        for z in 0..dims[2] {
            for y in 0..dims[1] {
                for x in 0..dims[0] {
                    let border = x == 0 || y == 0 || z == 0 || x + 1 == dims[0] || y + 1 == dims[1] || z + 1 == dims[2];
                    if border && state[at(x, y, z)] == 2 {
                        state[at(x, y, z)] = 1;
                        queue.push_back([x, y, z]);
                    }
                }
            }
        }
        while let Some(c) = queue.pop_front() {
            for (a, d) in [(0, -1i64), (0, 1), (1, -1), (1, 1), (2, -1), (2, 1)] {
                let v = c[a] as i64 + d;
                if v < 0 || v >= dims[a] as i64 {
                    continue;
                }
                let mut nb = c;
                nb[a] = v as usize;
                let k = cell_index(&dims, nb);
                if state[k] == 2 {
                    state[k] = 1;
                    queue.push_back(nb);
                }
            }
        }
        Some(OutsideFill { lo, cell, dims, state })
    }

    /// Whether `p` is enclosed by the cloud: `Some(true)` inside, `Some(false)` outside
    /// (reached from the border, or beyond the grid), `None` in a blocked cell (near the samples).
    pub fn inside(&self, p: &V3) -> Option<bool> {
        let mut idx = [0usize; 3];
        for a in 0..3 {
            let f = (p[a] - self.lo[a]) / self.cell;
            if !(f >= 0.0 && f < self.dims[a] as f64) {
                return Some(false);
            }
            idx[a] = f as usize;
        }
        match self.state[cell_index(&self.dims, idx)] {
            0 => None,
            1 => Some(false),
            _ => Some(true),
        }
    }

    /// The share of the grid's unblocked cells that are enclosed (0 for an open cloud).
    pub fn enclosed_share(&self) -> f64 {
        let free = self.state.iter().filter(|&&s| s != 0).count();
        self.state.iter().filter(|&&s| s == 2).count() as f64 / free.max(1) as f64
    }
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
        let spacing: Vec<f64> = points
            .iter()
            .map(|p| {
                let nb = tree.knn(p, 13);
                nb.iter().skip(1).map(|e| e.1.sqrt()).sum::<f64>() / (nb.len().max(2) - 1) as f64
            })
            .collect();
        let part_trees = part_trees(&points, &labels, nparts);
        let slab = slab_partners(&points, &normals, &spacing, &tree);
        CloudField {
            points,
            normals,
            labels,
            spacing,
            tree,
            part_trees,
            view: None,
            fill: None,
            slab,
            thin: Vec::new(),
        }
    }

    /// The same cloud with new part labels (`labels[i] < nparts` for sample `i`): the
    /// geometry (tree, normals, spacing, slab partners, thin sheets, fill, view solid) is kept,
    /// only the part trees are rebuilt.
    pub fn with_labels(&self, labels: Vec<usize>, nparts: usize) -> CloudField {
        CloudField {
            part_trees: part_trees(&self.points, &labels, nparts),
            labels,
            ..self.clone()
        }
    }

    /// Take the cloud as complete: compute its [`OutsideFill`] (the far-field sign). Cloud
    /// loading does this for every cloud without a camera.
    pub fn enclose(&mut self) {
        self.fill = OutsideFill::new(&self.points, &self.spacing).map(Box::new);
        self.thin = match &self.fill {
            Some(f) => thin_samples(&self.points, &self.normals, &self.spacing, f),
            None => Vec::new(),
        };
    }

    /// Signed distance to the nearest sample (module docs).
    pub fn closest(&self, p: &V3) -> super::mesh::Closest {
        let (i, d2) = self.tree.nearest(p);
        let (q, n, rho) = (self.points[i], self.normals[i], self.spacing[i]);
        let d = p - q;
        let a = d.dot(&n);
        // the Euclidean part beyond the sample's own patch (module docs)
        let lateral = ((d2 - a * a).max(0.0) - rho * rho).max(0.0);
        let partner = self.slab.get(i).map(|&j| j as usize).filter(|&j| j < self.points.len());
        // (inside, distance, the outward normal of a thin part's nearer face)
        let (inside, dist, face) = if partner.is_some() || self.thin.get(i).copied().unwrap_or(false) {
            // a thin part: a slab about the mid-surface between the sample and its partner,
            // w thick (0 without a partner) but at least SLAB_MIN_THICKNESS · ρ
            let w = partner.map_or(0.0, |j| -(self.points[j] - q).dot(&n)).max(0.0);
            let h = w.max(SLAB_MIN_THICKNESS * rho);
            let off = a + 0.5 * w;
            let dn = off.abs() - 0.5 * h;
            (
                dn < 0.0,
                (dn * dn + lateral).sqrt(),
                Some(if off < 0.0 { -n } else { n }),
            )
        } else {
            (a < 0.0, (a * a + lateral).sqrt(), None)
        };
        let mut s = if inside { -1.0 } else { 1.0 };
        // away from the samples a completed view's solid decides: a gap between the
        // observed points and their partners must not read as inside far from both
        if let Some(v) = &self.view
            && dist > super::unseen::VIEW_SIGN_BAND * rho
            && let Some(inside) = v.inside(p)
        {
            s = if inside { -1.0 } else { 1.0 };
        } else if self.view.is_none()
            && let Some(f) = &self.fill
            && d2 > (FILL_BLOCK * rho).powi(2)
            && let Some(inside) = f.inside(p)
        {
            s = if inside { -1.0 } else { 1.0 };
        }
        super::mesh::Closest {
            distance: s * dist,
            point: q,
            normal: match face {
                // the far field's sign may disagree with the slab's: the other face's normal
                Some(f) => {
                    if (s < 0.0) == inside {
                        f
                    } else {
                        -f
                    }
                }
                None if dist > 1e-9 => d * (s / dist),
                None => n,
            },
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

    /// A cup: open cylinder walls 1.5 mm thick (outer radius 30 mm, 60 mm tall) on a
    /// 1.5 mm floor, sampled at about 2.5 mm (thinner than the spacing); each sample with the
    /// outward normal of the solid wall it lies on.
    fn thin_cup() -> (Vec<V3>, Vec<V3>) {
        use rand::{RngExt, SeedableRng, rngs::StdRng};
        let mut rng = StdRng::seed_from_u64(7);
        let (ro, t, h) = (0.03, 0.0015, 0.06);
        let ri = ro - t;
        let sheets = [
            (2.0 * std::f64::consts::PI * ro * h, 0),
            (2.0 * std::f64::consts::PI * ri * (h - t), 1),
            (std::f64::consts::PI * ro * ro, 2),
            (std::f64::consts::PI * ri * ri, 3),
            (std::f64::consts::PI * (ro * ro - ri * ri), 4),
        ];
        let (mut pts, mut nrm) = (Vec::new(), Vec::new());
        for (area, kind) in sheets {
            for _ in 0..(area / (0.0025f64 * 0.0025)).round() as usize {
                let phi = rng.random::<f64>() * std::f64::consts::TAU;
                let (c, s) = (phi.cos(), phi.sin());
                let u: f64 = rng.random();
                let (p, n) = match kind {
                    0 => (V3::new(ro * c, ro * s, u * h), V3::new(c, s, 0.0)),
                    1 => (V3::new(ri * c, ri * s, t + u * (h - t)), V3::new(-c, -s, 0.0)),
                    2 => (V3::new(c, s, 0.0) * (ro * u.sqrt()), -V3::z()),
                    3 => (V3::new(c, s, 0.0) * (ri * u.sqrt()) + V3::z() * t, V3::z()),
                    _ => (
                        V3::new(c, s, 0.0) * (ri * ri + u * (ro * ro - ri * ri)).sqrt() + V3::z() * h,
                        V3::z(),
                    ),
                };
                pts.push(p);
                nrm.push(n);
            }
        }
        (pts, nrm)
    }

    #[test]
    fn a_wall_thinner_than_the_spacing_keeps_both_faces_outward() {
        let (pts, truth) = thin_cup();
        let tree = KdTree::new(&pts);
        let nr = estimate_normals(&pts, &tree);
        let outward = nr.iter().zip(&truth).filter(|(n, t)| n.dot(t) > 0.0).count();
        let aligned = nr.iter().zip(&truth).filter(|(n, t)| n.dot(t).abs() > 0.9).count();
        let share = |k: usize| k as f64 / pts.len() as f64;
        assert!(
            share(aligned) > 0.9,
            "{} of {} normals within 26° of the wall's",
            aligned,
            pts.len()
        );
        assert!(share(outward) > 0.95, "{} of {} normals outward", outward, pts.len());
        // the cloud's distance: inside the cup's opening is outside the solid
        let mut field = CloudField::new(pts, None, vec![0; truth.len()], 1);
        field.enclose();
        for z in [0.01, 0.03, 0.05] {
            for r in [0.0, 0.015, 0.026] {
                let d = field.closest(&V3::new(r, 0.0, z)).distance;
                assert!(d > 0.0, "({r}, 0, {z}) inside the cup reads {d}");
            }
        }
    }

    #[test]
    fn open_space_reads_outside_whatever_the_nearest_normal() {
        // the cup with every normal of its inner wall and floor flipped into the wall: the
        // cavity's middle, farther than FILL_BLOCK · ρ from any sample, still reads outside
        let (pts, truth) = thin_cup();
        let flipped: Vec<V3> = pts
            .iter()
            .zip(&truth)
            .map(|(p, n)| {
                let inner = (p.xy().norm() < 0.029 && n.z.abs() < 0.5) || (n.z > 0.5 && p.z < 0.01);
                if inner { -n } else { *n }
            })
            .collect();
        let mut field = CloudField::new(pts.clone(), Some(flipped), vec![0; pts.len()], 1);
        field.enclose();
        let fill = field.fill.as_ref().expect("a cloud has a fill");
        assert_eq!(fill.inside(&V3::new(0.0, 0.0, 0.03)), Some(false));
        assert_eq!(fill.inside(&V3::new(0.0, 0.0, 0.0)), None, "the floor is blocked");
        for z in [0.015, 0.03, 0.05] {
            let d = field.closest(&V3::new(0.0, 0.0, z)).distance;
            assert!(d > 0.0, "(0, 0, {z}) in the cavity reads {d}");
        }
        // with the nearest normal alone (no fill, no thin walls) the flipped normals make the
        // cavity inside: the test can fail
        let mut bare = field.clone();
        bare.fill = None;
        bare.thin.clear();
        bare.slab = vec![u32::MAX; pts.len()];
        assert!(bare.closest(&V3::new(0.0, 0.0, 0.03)).distance < 0.0);
        // a closed sphere encloses its centre: inside though its nearest normals point in
        let sphere = fibonacci_sphere(3000, 0.04);
        let inward: Vec<V3> = sphere.iter().map(|p| -p.normalize()).collect();
        let mut ball = CloudField::new(sphere.clone(), Some(inward), vec![0; sphere.len()], 1);
        ball.enclose();
        let f = ball.fill.as_ref().unwrap();
        assert_eq!(f.inside(&V3::zeros()), Some(true));
        assert_eq!(f.inside(&V3::new(0.0, 0.0, 0.08)), Some(false));
        assert!(ball.closest(&V3::zeros()).distance < 0.0);
        assert!(f.enclosed_share() > 0.05, "{}", f.enclosed_share());
    }

    #[test]
    fn both_faces_of_a_wall_thinner_than_the_spacing_read_outside() {
        // a 0.9 mm plate (10 × 10 cm) sampled at about 2.5 mm on each face, one normal in
        // five flipped: a point off one face is often nearer a sample of the other face, or
        // one whose normal points away from it
        use rand::{RngExt, SeedableRng, rngs::StdRng};
        let mut rng = StdRng::seed_from_u64(3);
        let t = 0.0009;
        let (mut pts, mut nrm) = (Vec::new(), Vec::new());
        for face in [1.0, -1.0] {
            for _ in 0..1600 {
                let (x, y) = (rng.random::<f64>() * 0.1, rng.random::<f64>() * 0.1);
                pts.push(V3::new(x, y, if face > 0.0 { t } else { 0.0 }));
                let flip = if rng.random::<f64>() < 0.2 { -1.0 } else { 1.0 };
                nrm.push(V3::z() * face * flip);
            }
        }
        let mut field = CloudField::new(pts.clone(), Some(nrm), vec![0; pts.len()], 1);
        field.enclose();
        let partnered = field.slab.iter().filter(|&&j| j != u32::MAX).count();
        let thin = field.thin.iter().filter(|&&b| b).count();
        assert!(
            partnered > pts.len() / 2,
            "{partnered} of {} with a slab partner",
            pts.len()
        );
        assert!(thin > pts.len() * 9 / 10, "{thin} of {} on a thin sheet", pts.len());
        // new labels keep the geometry (the segmenter relabels clouds)
        let relabelled = field.with_labels((0..pts.len()).map(|i| i % 2).collect(), 2);
        assert_eq!((&relabelled.slab, &relabelled.thin), (&field.slab, &field.thin));
        assert!(relabelled.fill.is_some());
        assert_eq!(relabelled.part_trees[1].1.len(), pts.len() / 2);
        let mut bare = field.clone();
        bare.slab = vec![u32::MAX; pts.len()];
        bare.thin.clear();
        let (mut wrong, mut wrong_bare, mut total) = (0, 0, 0);
        for _ in 0..2000 {
            let (x, y) = (0.02 + rng.random::<f64>() * 0.06, 0.02 + rng.random::<f64>() * 0.06);
            for (z, outside) in [(t + 0.002, true), (-0.002, true), (t / 2.0, false)] {
                let p = V3::new(x, y, z);
                total += 1;
                wrong += usize::from((field.closest(&p).distance > 0.0) != outside);
                wrong_bare += usize::from((bare.closest(&p).distance > 0.0) != outside);
            }
        }
        assert!(wrong * 200 < total, "{wrong} of {total} probes with the wrong sign");
        // without the partners and the sheet flags the nearest normal decides: the test can fail
        assert!(wrong_bare * 10 > total, "{wrong_bare} of {total} without partners");
        // 2 mm off a face: the distance to a slab at least ρ thick about the mid-surface
        let p = V3::new(0.05, 0.05, t + 0.002);
        let (i, _) = field.tree.nearest(&p);
        let h = field.spacing[i].max(t);
        let c = field.closest(&p);
        assert!(
            (c.distance - (0.002 + t / 2.0 - h / 2.0)).abs() < 2e-4,
            "{} (ρ {})",
            c.distance,
            field.spacing[i]
        );
        assert!(c.normal.z > 0.99, "{:?}", c.normal);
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
