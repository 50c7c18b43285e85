//! The unseen side of a one-view cloud: reflection through the object's centre, carved by the
//! view.
//!
//! A depth camera at `c` sees only the surface facing it; behind that surface, along each
//! camera ray, lies space it cannot see. Left open, the cloud's distance field reads that
//! space as inside only within each sample's normal half space, so fingers wrapping round to
//! the back pass through where the object really is, or close on nothing. The model here
//! (symmetry completion after Bohg et al. 2011, "Mind the gap", with their visibility check):
//!
//! 1. **Camera frame**: view axis `w = normalize(mean(points) − c)`, lateral axes `x, y ⟂ w`;
//!    every point has lateral coordinates `(x, y)` and depth `z = (p − c) · w > 0` (m).
//! 2. **Silhouette**: the points projected to the image plane `(x/z, y/z)` on a grid of
//!    [`SILHOUETTE_CELL`] × the median angular spacing (nearest-neighbour distance / depth);
//!    holes not connected to the outside are filled (dropped pixels), and a point is on the
//!    silhouette when its cell touches the outside. For a smooth object the silhouette lies
//!    near its contour generator, where the surface turns away from the camera: about the
//!    object's mid-depth.
//! 3. **Mid-plane**: `z = α + β x + γ y` (camera frame) fitted to the silhouette points by
//!    least squares, refitted once without the [`PLANE_TRIM`] share with the largest
//!    residuals; then moved back to the [`SILHOUETTE_DEPTH`] quantile of their residuals (a
//!    smooth rim's last samples lie in front of its edge: depth rises as the square root of
//!    the distance to it). Fewer than 3 silhouette points or a singular fit: `z = ` the 99th
//!    percentile depth.
//! 4. **Centre** `C`: where the ray through the centroid of the silhouette's area meets the
//!    mid-plane.
//! 5. **Reflection**: every observed point `p` (normal `n`, label `l`) gets the partner
//!    `p' = 2C − p` with normal `−n` and label `l` — exact for boxes, cylinders, spheres and
//!    flat parts in any pose, which are centrally symmetric. A partner is dropped where the
//!    view contradicts it: outside the silhouette's box or in an empty (seen-through) cell, in
//!    front of the nearest observed point of its cell by more than
//!    `τ = `[`MIN_THICKNESS_FACTOR`] × its source's spacing, or within `τ` of an observed point
//!    (the reflection of a sheet through a centre on it is the sheet).
//! 6. **The view's solid** ([`ViewSolid`]): per silhouette cell the range interval from the
//!    nearest observed point to the farthest point or partner of the cell, at least `τ` deep;
//!    outside the silhouette and outside the interval is outside. A completed cloud's distance
//!    takes its sign from this solid farther than [`VIEW_SIGN_BAND`] × ρ from the nearest
//!    sample (the partners leave gaps: the normal's sign would leak through them), from the
//!    nearest sample's normal nearer.
//!
//! Occupancy this implies: along a camera ray through a visible point, the space between the
//! camera and the point is free (it was seen through), from the point to the farthest partner
//! in its cell occupied, beyond free; the completed cloud then goes through everything a
//! complete cloud does (distance grid, settle check and hold test on its reconstructed
//! surface). The constants were chosen on one-view clouds of the development meshes
//! (`experiments/sets/ycb_partial_dev.txt`; `examples/surface_check`, `examples/unseen_check`).
//! Known failures: objects far from centrally symmetric (a mug's handle is reflected to the
//! far side, a banana's curve into an S, a hammer's head across its handle) — the view's
//! consistency check removes the partners that would stick out of the silhouette or in front
//! of what was seen, not those hidden behind it; hollow objects seen into (a bowl).
use super::kdtree::KdTree;
use crate::math::V3;

/// Silhouette grid cell as a multiple of the median angular spacing.
pub const SILHOUETTE_CELL: f64 = 2.0;
/// Share of silhouette points with the largest residuals dropped before the plane's refit.
pub const PLANE_TRIM: f64 = 0.2;
/// The quantile of the silhouette points' depth residuals the fitted plane is moved back to.
pub const SILHOUETTE_DEPTH: f64 = 0.75;
/// τ as a multiple of a point's spacing (mean distance to its 6 nearest points): a partner
/// within τ of an observed point, or more than τ in front of its cell's nearest observed
/// point, is dropped; every observed cell of the [`ViewSolid`] is at least τ deep.
pub const MIN_THICKNESS_FACTOR: f64 = 2.0;
/// Farther than this multiple of the nearest sample's spacing ρ, a completed cloud's distance
/// takes its sign from the [`ViewSolid`] rather than from the sample's normal.
pub const VIEW_SIGN_BAND: f64 = 2.0;
/// Largest silhouette grid side (cells); coarser cells beyond it.
pub const MAX_GRID_SIDE: usize = 1024;

/// How `load` treats the unseen side of a cloud whose camera position is known.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Unseen {
    /// Completion by reflection through the estimated centre, a point mirror (module docs).
    #[default]
    Mirror,
    /// No model: the cloud's distance field as it is (nothing behind the visible surface).
    Open,
}

impl Unseen {
    /// Every model, by name.
    pub const ALL: [(Unseen, &'static str); 2] = [(Unseen::Mirror, "mirror"), (Unseen::Open, "open")];

    /// The model's name.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(u, _)| *u == self)
            .map(|(_, n)| *n)
            .unwrap_or("mirror")
    }
}

impl std::str::FromStr for Unseen {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        Self::ALL.iter().find(|(_, n)| *n == s).map(|(u, _)| *u).ok_or_else(|| {
            let names: Vec<_> = Self::ALL.iter().map(|(_, n)| *n).collect();
            format!("unknown unseen-side model {s:?}; one of {}", names.join(", "))
        })
    }
}

/// The unseen-side model of a one-view cloud and what it did (recorded in the object and the
/// output file).
#[derive(Debug, Clone, PartialEq)]
pub struct Completion {
    pub model: Unseen,
    /// Camera position (m, object frame).
    pub camera: V3,
    /// Observed points.
    pub observed: usize,
    /// Silhouette points the plane was fitted to.
    pub silhouette: usize,
    /// Partners added behind the observed points.
    pub added: usize,
    /// The centre the view was reflected through (m, object frame).
    pub centre: Option<V3>,
    /// The mid-surface plane in the object frame: unit normal `n` (toward the camera's side)
    /// and offset `o`, the plane being `n · p = o` (m); `None` when nothing was fitted.
    pub plane: Option<(V3, f64)>,
}

impl Completion {
    /// The record of a view left as it is ([`Unseen::Open`]).
    pub fn open(camera: V3, observed: usize) -> Completion {
        Completion {
            model: Unseen::Open,
            camera,
            observed,
            silhouette: 0,
            added: 0,
            centre: None,
            plane: None,
        }
    }
}

/// The solid a completed view implies, as the sign of its distance field: per silhouette cell
/// (the camera's image grid of [`mirror_completion`]) the range interval `[r_front, r_back]`
/// from the camera that is occupied — from the nearest observed point to the farthest
/// partner, at least [`MIN_THICKNESS_FACTOR`] × the cell's spacing deep. A point whose
/// direction falls outside the silhouette, or whose range is outside its cell's interval, is
/// outside; cells inside the silhouette without a point (dropped pixels) say nothing.
#[derive(Debug, Clone)]
pub struct ViewSolid {
    camera: V3,
    /// Camera frame: lateral axes and view axis.
    axes: [V3; 3],
    /// Image-plane grid: lower corner (tangent coordinates), cell, cells per axis.
    lo: (f64, f64),
    cell: f64,
    nx: usize,
    ny: usize,
    /// Per cell: `Some((r_front, r_back))` (m), `None` for the outside; cells of filled
    /// holes hold `(∞, −∞)` (unknown).
    ranges: Vec<Option<(f64, f64)>>,
}

impl ViewSolid {
    /// Whether `p` lies in the solid; `None` where the view says nothing (a filled hole).
    pub fn inside(&self, p: &V3) -> Option<bool> {
        let q = p - self.camera;
        let z = q.dot(&self.axes[2]);
        if z.is_nan() || z <= 1e-9 {
            return Some(false);
        }
        let (a, b) = (q.dot(&self.axes[0]) / z, q.dot(&self.axes[1]) / z);
        let (fi, fj) = ((a - self.lo.0) / self.cell + 1.0, (b - self.lo.1) / self.cell + 1.0);
        if !(fi >= 0.0 && fj >= 0.0 && fi < self.nx as f64 && fj < self.ny as f64) {
            return Some(false);
        }
        match self.ranges[fi as usize + self.nx * fj as usize] {
            None => Some(false),
            Some((f, b)) if f > b => None,
            Some((f, b)) => {
                let r = q.norm();
                Some(r >= f && r <= b)
            }
        }
    }
}

/// The partners of a one-view cloud (module docs): points, normals and labels to append,
/// the record, and the solid the completed view implies ([`ViewSolid`]; `None` when nothing
/// was completed). `points`, `normals`, `labels` have equal lengths; `camera` in their frame.
pub fn mirror_completion(
    points: &[V3],
    normals: &[V3],
    labels: &[usize],
    camera: &V3,
) -> (Vec<V3>, Vec<V3>, Vec<usize>, Completion, Option<ViewSolid>) {
    let mut rec = Completion {
        model: Unseen::Mirror,
        ..Completion::open(*camera, points.len())
    };
    match reflect(points, normals, labels, camera, &mut rec) {
        Some((p, n, l, solid)) => {
            rec.added = p.len();
            (p, n, l, rec, Some(solid))
        }
        None => (Vec::new(), Vec::new(), Vec::new(), rec, None),
    }
}

/// Partners of the seen points: points, normals, labels, and the view's solid; `None` for a
/// view that cannot be completed (too few points, a point beside or behind the camera, no
/// silhouette grid or centre). Records the silhouette, the plane and the centre in `rec`.
type Partners = (Vec<V3>, Vec<V3>, Vec<usize>, ViewSolid);
fn reflect(points: &[V3], normals: &[V3], labels: &[usize], camera: &V3, rec: &mut Completion) -> Option<Partners> {
    let n = points.len();
    if n < 8 {
        return None;
    }
    let mean = points.iter().sum::<V3>() / n as f64;
    let w = (mean - camera).try_normalize(1e-12)?;
    let helper = if w.x.abs() < 0.9 { V3::x() } else { V3::y() };
    let ex = w.cross(&helper).normalize();
    let ey = w.cross(&ex);
    // camera-frame coordinates
    let cam: Vec<V3> = points
        .iter()
        .map(|p| {
            let q = p - camera;
            V3::new(q.dot(&ex), q.dot(&ey), q.dot(&w))
        })
        .collect();
    if cam.iter().any(|q| q.z.is_nan() || q.z <= 1e-9) {
        // a point beside or behind the camera: not one view from that camera
        return None;
    }
    let tree = KdTree::new(points);
    use rayon::prelude::*;
    let k = 7.min(n);
    // per point: mean distance to its k − 1 nearest others, and its angular spacing (the
    // nearest other's distance over the depth)
    let (spacing, mut ang): (Vec<f64>, Vec<f64>) = points
        .par_iter()
        .zip(&cam)
        .map(|(p, q)| {
            let nb = tree.knn(p, k);
            let s: f64 = nb.iter().skip(1).map(|(_, d2)| d2.sqrt()).sum();
            let nearest = nb.get(1).map(|x| x.1.sqrt()).unwrap_or(0.0);
            (s / (nb.len().saturating_sub(1)).max(1) as f64, nearest / q.z)
        })
        .unzip();
    ang.sort_by(f64::total_cmp);
    let img: Vec<(f64, f64)> = cam.iter().map(|q| (q.x / q.z, q.y / q.z)).collect();
    let (mut lo, mut hi) = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
    for &(a, b) in &img {
        lo = (lo.0.min(a), lo.1.min(b));
        hi = (hi.0.max(a), hi.1.max(b));
    }
    let ext = (hi.0 - lo.0).max(hi.1 - lo.1);
    let mut cell = SILHOUETTE_CELL * ang[n / 2];
    if !cell.is_finite() || cell <= 0.0 || !ext.is_finite() {
        return None;
    }
    cell = cell.max(ext / (MAX_GRID_SIDE - 2) as f64);
    // one empty cell of margin on every side: the outside is connected
    let nx = ((hi.0 - lo.0) / cell).floor() as usize + 3;
    let ny = ((hi.1 - lo.1) / cell).floor() as usize + 3;
    let cell_of = |&(a, b): &(f64, f64)| {
        let i = (((a - lo.0) / cell).floor() as usize + 1).min(nx - 2);
        let j = (((b - lo.1) / cell).floor() as usize + 1).min(ny - 2);
        i + nx * j
    };
    let mut occ = vec![false; nx * ny];
    for p in &img {
        occ[cell_of(p)] = true;
    }
    // the outside: empty cells reached from the border through empty cells
    let mut outside = vec![false; nx * ny];
    let mut stack = vec![0usize];
    outside[0] = true;
    while let Some(c) = stack.pop() {
        let (i, j) = (c % nx, c / nx);
        let mut push = |c2: usize| {
            if !occ[c2] && !outside[c2] {
                outside[c2] = true;
                stack.push(c2);
            }
        };
        if i > 0 {
            push(c - 1);
        }
        if i + 1 < nx {
            push(c + 1);
        }
        if j > 0 {
            push(c - nx);
        }
        if j + 1 < ny {
            push(c + nx);
        }
    }
    let on_silhouette = |c: usize| outside[c - 1] || outside[c + 1] || outside[c - nx] || outside[c + nx];
    let sil: Vec<usize> = (0..n).filter(|&i| on_silhouette(cell_of(&img[i]))).collect();
    rec.silhouette = sil.len();

    // z = α + β x + γ y by least squares, then once more without the worst residuals
    let fit = |idx: &[usize]| -> Option<[f64; 3]> {
        if idx.len() < 3 {
            return None;
        }
        let mut a = nalgebra::Matrix3::<f64>::zeros();
        let mut b = V3::zeros();
        for &i in idx {
            let r = V3::new(1.0, cam[i].x, cam[i].y);
            a += r * r.transpose();
            b += r * cam[i].z;
        }
        // a fit whose lateral spread is degenerate (all on a line) is refused
        let ev = nalgebra::SymmetricEigen::try_new(a, 1e-15, super::cloud::EIGEN_MAX_SWEEPS)?;
        let (mn, mx) = ev
            .eigenvalues
            .iter()
            .fold((f64::INFINITY, 0f64), |(l, h), &e| (l.min(e), h.max(e)));
        if mn.is_nan() || mn <= 1e-12 * mx {
            return None;
        }
        let x = a.try_inverse()? * b;
        x.iter().all(|v| v.is_finite()).then_some([x[0], x[1], x[2]])
    };
    let plane = fit(&sil).and_then(|p0| {
        let mut res: Vec<(f64, usize)> = sil
            .iter()
            .map(|&i| ((cam[i].z - p0[0] - p0[1] * cam[i].x - p0[2] * cam[i].y).abs(), i))
            .collect();
        res.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let keep = ((res.len() as f64) * (1.0 - PLANE_TRIM)).ceil() as usize;
        let idx: Vec<usize> = res[..keep.max(3).min(res.len())].iter().map(|x| x.1).collect();
        fit(&idx).or(Some(p0))
    });
    // the silhouette points lie a little in front of the contour generator (a smooth rim's
    // last samples are shallower than its edge, the depth rising as √ of the distance to
    // it): the plane moves back to the SILHOUETTE_DEPTH quantile of their residuals
    let plane = plane.map(|[a, b, g]| {
        let mut res: Vec<f64> = sil
            .iter()
            .map(|&i| cam[i].z - a - b * cam[i].x - g * cam[i].y)
            .collect();
        res.sort_by(f64::total_cmp);
        let q = res[((res.len() - 1) as f64 * SILHOUETTE_DEPTH).round() as usize];
        [a + q.max(0.0), b, g]
    });
    let [alpha, beta, gamma] = plane.unwrap_or_else(|| {
        let mut z: Vec<f64> = cam.iter().map(|q| q.z).collect();
        z.sort_by(f64::total_cmp);
        [z[((n - 1) as f64 * 0.99) as usize], 0.0, 0.0]
    });
    // plane z − βx − γy = α in camera coordinates; its normal toward the camera (−z side)
    let nc = V3::new(beta, gamma, -1.0);
    let scale = nc.norm();
    let n_obj = (ex * nc.x + ey * nc.y + w * nc.z) / scale;
    rec.plane = Some((n_obj, n_obj.dot(camera) - alpha / scale));
    let (mut pp, mut pn, mut pl) = (Vec::new(), Vec::new(), Vec::new());
    // per cell: nearest observed range, farthest range (partners included), largest spacing
    let mut ranges: Vec<Option<(f64, f64)>> = (0..nx * ny)
        .map(|c| match (occ[c], outside[c]) {
            (false, true) => None,
            _ => Some((f64::INFINITY, f64::NEG_INFINITY)),
        })
        .collect();
    let mut cell_spacing = vec![0f64; nx * ny];
    for i in 0..n {
        let c = cell_of(&img[i]);
        let r = cam[i].norm();
        if let Some((f, b)) = ranges[c].as_mut() {
            *f = f.min(r);
            *b = b.max(r);
        }
        cell_spacing[c] = cell_spacing[c].max(spacing[i]);
    }
    // the centre: the ray through the silhouette's centroid (filled holes included) meets
    // the mid-plane there
    let centre = {
        let (mut sa, mut sb, mut k) = (0.0, 0.0, 0usize);
        for (c, _) in outside.iter().enumerate().filter(|(_, o)| !**o) {
            sa += lo.0 + ((c % nx) as f64 - 0.5) * cell;
            sb += lo.1 + ((c / nx) as f64 - 0.5) * cell;
            k += 1;
        }
        let d = V3::new(sa / k.max(1) as f64, sb / k.max(1) as f64, 1.0).normalize();
        let den = d.z - beta * d.x - gamma * d.y;
        let s = alpha / den;
        if !s.is_finite() || s <= 0.0 {
            return None;
        }
        d * s
    };
    rec.centre = Some(camera + ex * centre.x + ey * centre.y + w * centre.z);
    for i in 0..n {
        let q2 = centre * 2.0 - cam[i];
        if q2.z.is_nan() || q2.z <= 1e-9 {
            continue;
        }
        let im = (q2.x / q2.z, q2.y / q2.z);
        let inside_box = im.0 >= lo.0 && im.1 >= lo.1 && im.0 <= hi.0 && im.1 <= hi.1;
        let tol = MIN_THICKNESS_FACTOR * spacing[i];
        // consistent with the view: inside the silhouette, not in front of what was seen
        let c2 = cell_of(&im);
        let seen_through = match ranges[c2] {
            None => true,
            Some((f, _)) => q2.norm() < f - tol,
        };
        if !inside_box || seen_through {
            continue;
        }
        let p2 = camera + ex * q2.x + ey * q2.y + w * q2.z;
        // on the observed surface already (a sheet through the centre, the silhouette)
        if tree.nearest(&p2).1.sqrt() < tol {
            continue;
        }
        pp.push(p2);
        pn.push(-normals[i]);
        pl.push(labels[i]);
        if let Some((_, b)) = ranges[c2].as_mut() {
            *b = b.max(q2.norm());
        }
    }
    // every observed cell at least a thin slab deep
    for (c, rg) in ranges.iter_mut().enumerate() {
        if let Some((f, b)) = rg.as_mut()
            && f.is_finite()
        {
            *b = b.max(*f + MIN_THICKNESS_FACTOR * cell_spacing[c]);
        }
    }
    let solid = ViewSolid {
        camera: *camera,
        axes: [ex, ey, w],
        lo,
        cell,
        nx,
        ny,
        ranges,
    };
    Some((pp, pn, pl, solid))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The visible half of a sphere of radius `rad` at `centre` seen from `cam`: points on a
    /// fine latitude-longitude net whose normal faces the camera, with outward normals.
    fn visible_sphere(centre: V3, rad: f64, cam: V3) -> (Vec<V3>, Vec<V3>) {
        let (mut p, mut nn) = (Vec::new(), Vec::new());
        for i in 0..120 {
            for j in 0..240 {
                let th = std::f64::consts::PI * (i as f64 + 0.5) / 120.0;
                let ph = 2.0 * std::f64::consts::PI * j as f64 / 240.0;
                let n = V3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                let x = centre + n * rad;
                if n.dot(&(cam - x)) > 0.0 {
                    p.push(x);
                    nn.push(n);
                }
            }
        }
        (p, nn)
    }

    #[test]
    fn a_half_sphere_is_completed_near_the_sphere_and_behind_its_points() {
        let (c, rad, cam) = (V3::new(0.01, -0.02, 0.03), 0.04, V3::new(0.3, 0.2, 0.25));
        let (p, n) = visible_sphere(c, rad, cam);
        let labels = vec![0; p.len()];
        let (q, qn, ql, rec, solid) = mirror_completion(&p, &n, &labels, &cam);
        assert!(rec.silhouette > 50, "{rec:?}");
        assert!(q.len() > p.len() / 2, "{} partners of {}", q.len(), p.len());
        assert_eq!((qn.len(), ql.len(), rec.added), (q.len(), q.len(), q.len()));
        // partners near the sphere, facing away: under perspective the contour circle lies
        // R²/D ≈ 3.7 mm in front of the centre and the silhouette's cells reach a little
        // inside it, so the centre comes out about 5 mm toward the camera (measured 5.5 mm)
        // and the reflection up to twice that off
        let mut err: Vec<f64> = q.iter().map(|x| ((x - c).norm() - rad).abs()).collect();
        err.sort_by(f64::total_cmp);
        eprintln!(
            "partners off the sphere: median {} m, 90 % {} m; centre off {:?}",
            err[err.len() / 2],
            err[err.len() * 9 / 10],
            rec.centre.map(|x| x - c)
        );
        assert!(err[err.len() / 2] < 0.006, "median {}", err[err.len() / 2]);
        assert!(err[err.len() * 9 / 10] < 0.012, "90 % {}", err[err.len() * 9 / 10]);
        for (x, nx) in q.iter().zip(&qn) {
            assert!(nx.dot(&(x - cam)) > -1e-9, "a partner's normal faces the camera");
            assert!(((x - c).normalize()).dot(nx) > 0.5);
        }
        // the plane passes near the centre, facing the camera; so does the centre
        let (pn, po) = rec.plane.unwrap();
        assert!((pn.dot(&c) - po).abs() < 0.007, "{:?}", rec.plane);
        assert!((rec.centre.unwrap() - c).norm() < 0.007, "{:?}", rec.centre);
        assert!(pn.dot(&(cam - c).normalize()) > 0.95);
        // the view's solid: the centre inside, beside, in front and far behind outside
        let v = solid.unwrap();
        let d = (c - cam).normalize();
        let side = d.cross(&V3::z()).normalize();
        assert_eq!(v.inside(&c), Some(true));
        assert_eq!(v.inside(&(c + side * (rad * 1.3))), Some(false));
        assert_eq!(v.inside(&(c - d * (rad * 1.3))), Some(false));
        assert_eq!(v.inside(&(c + d * (rad * 1.3))), Some(false));
        assert_eq!(v.inside(&(c + d * (rad * 0.7))), Some(true));
    }

    #[test]
    fn a_tilted_sheet_gets_no_partners_and_degenerate_views_none() {
        // a flat square seen obliquely is its own mid-surface: nothing behind it
        let cam = V3::new(0.0, -0.3, 0.3);
        let mut p = Vec::new();
        for i in 0..60 {
            for j in 0..60 {
                p.push(V3::new(i as f64 * 1e-3 - 0.03, j as f64 * 1e-3 - 0.03, 0.0));
            }
        }
        let n = vec![V3::z(); p.len()];
        let l = vec![0; p.len()];
        let (q, _, _, rec, _) = mirror_completion(&p, &n, &l, &cam);
        assert!(rec.silhouette > 100);
        assert!(q.len() < p.len() / 50, "{} partners on a sheet", q.len());
        // the camera among the points: no completion, no panic
        let (q, ..) = mirror_completion(&p, &n, &l, &V3::zeros());
        assert!(q.is_empty());
        let (q, ..) = mirror_completion(&p[..5], &n[..5], &l[..5], &cam);
        assert!(q.is_empty());
    }
}
