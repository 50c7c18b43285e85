//! Pose fitting of the known object models to what the camera sees (model-based perception).
//!
//! For every visible instance (≥ `min_pixels` pixels with depth), its model's 6-DoF pose
//! T = (R, t) (object frame → world) is fitted to the masked depth by Gauss–Newton
//! (Levenberg–Marquardt damped) on two kinds of residuals:
//! - **surface**: for each observed point p (back-projected masked pixel, world frame, at
//!   most `max_points`, an even stride over the mask), r = φ(Rᵀ(p − t)) with φ the model's
//!   signed distance (trilinear grid), Huber-weighted with threshold
//!   `huber`: the seen surface lies on the model ([`GRID_SPACING`]);
//! - **free space** (render-and-compare): each model surface point x facing the camera
//!   ([`MODEL_POINTS`] farthest-point samples) that projects into a pixel showing something
//!   else (another instance or the bin) at depth D, with camera-frame depth z < D − `margin`,
//!   gets r = √`free_weight` · (z − (D − margin)), Huber-weighted with threshold
//!   `free_huber`: the model must not stand in front of a surface the camera sees (a pixel
//!   whose 3 × 3 neighbourhood shows the instance itself is not tested: silhouette edges). Model points inside the bin's walls or floor get
//!   r = √`free_weight` · φ_bin(x).
//!
//! The pose update is a world-frame twist about the model's current centre c (its bounding
//! box centre in the world): x ↦ c + exp([ω]×)(x − c) + δ; the residual Jacobians are
//! ∂r/∂(δ, ω) = −(n, (p − c) × n) for the surface term (n = R ∇φ, moving the object moves
//! the point the other way in its frame) and (a, (x − c) × a) for the free-space term (a: the
//! camera's optical axis in the world).
//!
//! Starts: objects at rest in a bin lie in one of few stable poses, any turn about the
//! vertical; each of the model's six principal directions (±PCA axes of its surface samples)
//! pointed at the camera, turned about the optical axis in `yaw_starts` steps, its centre
//! behind the observed centroid by half the model's depth along the view. Every start runs
//! `coarse_iterations`, the `keep` best continue to `iterations`; the lowest cost wins (ties by
//! start order, so the fit is deterministic). Symmetric models need nothing special: any
//! equivalent pose renders the same masks.
use crate::error::{Error, Result};
use crate::math::{M3, V3};
use crate::object::Object;
use crate::object::grid::Grid;
use crate::plan::scene::{Bin, Camera, ScenePose};
use nalgebra::{Matrix6, Vector6};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Settings of the pose fit (see the module docs), chosen on development scenes only.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct FitParams {
    /// Smallest number of masked pixels with depth for an instance to be fitted.
    pub min_pixels: usize,
    /// Observed points used per instance (an even stride over its mask).
    pub max_points: usize,
    /// Turns about the optical axis per principal direction.
    pub yaw_starts: usize,
    /// Iterations of every start.
    pub coarse_iterations: usize,
    /// Starts that continue.
    pub keep: usize,
    /// Total iterations of a continuing start.
    pub iterations: usize,
    /// Huber threshold of the surface residual (m).
    pub huber: f64,
    /// Depth tolerance of the free-space test (m).
    pub margin: f64,
    /// Weight of a free-space or bin residual against a surface residual.
    pub free_weight: f64,
    /// Huber threshold of the free-space residual (m).
    pub free_huber: f64,
}

/// Spacing of a model's distance grid (m).
pub const GRID_SPACING: f64 = 0.004;
/// Model surface points checked against free space.
pub const MODEL_POINTS: usize = 256;

impl Default for FitParams {
    fn default() -> Self {
        FitParams {
            min_pixels: 10,
            max_points: 300,
            yaw_starts: 8,
            coarse_iterations: 6,
            keep: 4,
            iterations: 25,
            huber: 0.004,
            margin: 0.004,
            free_weight: 1.0,
            free_huber: 0.01,
        }
    }
}

/// What the fit needs of a model, computed once per model.
pub struct FitModel {
    /// Signed distance of the model (object frame, m).
    pub sdf: Grid,
    /// Farthest-point surface samples with outward normals (object frame).
    pub points: Vec<(V3, V3)>,
    /// Bounding-box centre (object frame).
    pub center: V3,
    /// Principal axes of the surface samples (columns, largest variance first).
    pub axes: M3,
}

impl FitModel {
    /// Grid and samples of `obj` (a mesh model).
    pub fn new(obj: &Object) -> FitModel {
        let m = 3.0 * GRID_SPACING + 0.01;
        let (lo, hi) = (obj.bbox.0.add_scalar(-m), obj.bbox.1.add_scalar(m));
        let sdf = Grid::build(lo, hi, GRID_SPACING, |x| obj.sdf(x));
        let pts: Vec<V3> = obj.samples.iter().map(|s| s.0).collect();
        let idx = crate::object::sample::farthest_point_sampling(&pts, MODEL_POINTS.min(pts.len()));
        let points: Vec<(V3, V3)> = idx.iter().map(|&i| (obj.samples[i].0, obj.samples[i].1)).collect();
        let center = (obj.bbox.0 + obj.bbox.1) / 2.0;
        let mean = pts.iter().fold(V3::zeros(), |a, b| a + b) / pts.len().max(1) as f64;
        let cov = crate::object::cloud::scatter(pts.iter().map(|x| x - mean));
        let eig = nalgebra::SymmetricEigen::new(cov);
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]).then(a.cmp(&b)));
        let axes = M3::from_columns(&order.map(|k| eig.eigenvectors.column(k).into_owned()));
        FitModel {
            sdf,
            points,
            center,
            axes,
        }
    }
}

/// One fitted instance.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FittedPose {
    pub id: u16,
    pub pose: ScenePose,
    /// Median |φ| of the observed points at the fitted pose (m).
    pub median_residual: f64,
    /// Model points standing in front of what the camera sees, at the fitted pose.
    pub free_violations: usize,
    /// Observed points used.
    pub points: usize,
}

/// The camera's view of the scene: depth (mm, 0 = no return) and instance ids, row-major.
pub struct View<'a> {
    pub camera: &'a Camera,
    pub bin: &'a Bin,
    pub depth_mm: &'a [u16],
    pub instances: &'a [u16],
}

struct Problem<'a> {
    view: &'a View<'a>,
    model: &'a FitModel,
    id: u16,
    observed: Vec<V3>,
    r_cw: M3,
    origin: V3,
    axis: V3,
    p: &'a FitParams,
}

impl Problem<'_> {
    /// Cost, and the normal equations (JᵀWJ, JᵀWr) when `lin`.
    fn eval(&self, r: &M3, t: &V3, lin: bool) -> (f64, Matrix6<f64>, Vector6<f64>, usize) {
        let c = r * self.model.center + t;
        let mut h = Matrix6::zeros();
        let mut g = Vector6::zeros();
        let mut cost = 0.0;
        let mut viol = 0;
        let rt = r.transpose();
        let k = self.p.huber;
        for p in &self.observed {
            let (d, gr) = self.model.sdf.eval(&(rt * (p - t)));
            let n = r * gr;
            let a = d.abs();
            // Huber as iteratively reweighted least squares; the cost is Huber's ρ (×2)
            let w = if a <= k { 1.0 } else { k / a };
            let rho = if a <= k { d * d } else { 2.0 * k * a - k * k };
            let m = -(p - c).cross(&n);
            let j = Vector6::new(-n.x, -n.y, -n.z, m.x, m.y, m.z);
            if lin {
                h += w * j * j.transpose();
                g += w * d * j;
            }
            cost += rho;
        }
        let cam = self.view.camera;
        let (wd, ht) = (cam.width as i64, cam.height as i64);
        let fw = self.p.free_weight;
        // a residual d with IRLS weight w and cost ρ, all scaled by `fw`
        let mut add = |d: f64, w: f64, rho: f64, j: Vector6<f64>, cost: &mut f64| {
            *cost += fw * rho;
            if lin {
                h += fw * w * j * j.transpose();
                g += fw * w * d * j;
            }
        };
        for (s, sn) in &self.model.points {
            let x = r * s + t;
            // bin walls and floor
            let b = self.view.bin.sdf(&x);
            if b < 0.0 {
                let e = 1e-5;
                let gb = V3::new(
                    self.view.bin.sdf(&(x + V3::x() * e)) - b,
                    self.view.bin.sdf(&(x + V3::y() * e)) - b,
                    self.view.bin.sdf(&(x + V3::z() * e)) - b,
                ) / e;
                let m = (x - c).cross(&gb);
                add(b, 1.0, b * b, Vector6::new(gb.x, gb.y, gb.z, m.x, m.y, m.z), &mut cost);
                viol += 1;
            }
            if (r * sn).dot(&(self.origin - x)) <= 0.0 {
                continue;
            }
            let xc = self.r_cw * (x - self.origin);
            if xc.z <= 1e-6 {
                continue;
            }
            let u = (cam.fx * xc.x / xc.z + cam.cx).floor() as i64;
            let v = (cam.fy * xc.y / xc.z + cam.cy).floor() as i64;
            if u < 0 || v < 0 || u >= wd || v >= ht {
                continue;
            }
            let i = (v * wd + u) as usize;
            let dm = self.view.depth_mm[i];
            if dm == 0 || self.own_near(u, v) {
                continue;
            }
            let lim = dm as f64 / 1000.0 - self.p.margin;
            if xc.z < lim {
                let a = self.axis;
                let m = (x - c).cross(&a);
                let d = xc.z - lim;
                // Huber-weighted like the surface term, threshold `free_huber`
                let k = self.p.free_huber;
                let (w, rho) = if -d <= k {
                    (1.0, d * d)
                } else {
                    (k / -d, 2.0 * k * -d - k * k)
                };
                add(d, w, rho, Vector6::new(a.x, a.y, a.z, m.x, m.y, m.z), &mut cost);
                viol += 1;
            }
        }
        (cost, h, g, viol)
    }

    /// Whether pixel (u, v) or one of its 8 neighbours shows this instance (a model point
    /// at the silhouette's edge may project one pixel off it).
    fn own_near(&self, u: i64, v: i64) -> bool {
        let (w, h) = (self.view.camera.width as i64, self.view.camera.height as i64);
        (-1..=1).any(|dv| {
            (-1..=1).any(|du| {
                let (x, y) = (u + du, v + dv);
                x >= 0 && y >= 0 && x < w && y < h && self.view.instances[(y * w + x) as usize] == self.id
            })
        })
    }

    /// Median |φ| of the observed points at (r, t).
    fn median_residual(&self, r: &M3, t: &V3) -> f64 {
        let mut res: Vec<f64> = self
            .observed
            .iter()
            .map(|x| self.model.sdf.eval(&(r.transpose() * (x - t))).0.abs())
            .collect();
        res.sort_by(f64::total_cmp);
        res[res.len() / 2]
    }

    /// Levenberg–Marquardt from (r, t) for `iters` iterations; returns the pose and cost.
    fn refine(&self, mut r: M3, mut t: V3, iters: usize) -> (M3, V3, f64) {
        let mut lambda = 1e-3;
        let (mut cost, mut h, mut g, _) = self.eval(&r, &t, true);
        for _ in 0..iters {
            let scale = h.diagonal().max().max(1e-12);
            let mut a = h;
            for k in 0..6 {
                a[(k, k)] += lambda * scale;
            }
            let Some(ch) = a.cholesky() else {
                lambda *= 10.0;
                continue;
            };
            let mut s = -ch.solve(&g);
            // trust region: 1 cm, 0.2 rad per step
            let dn = V3::new(s[0], s[1], s[2]).norm();
            let wn = V3::new(s[3], s[4], s[5]).norm();
            let f = (0.01 / dn.max(1e-12)).min(0.2 / wn.max(1e-12)).min(1.0);
            s *= f;
            let c = r * self.model.center + t;
            let rot = crate::math::exp_so3(&V3::new(s[3], s[4], s[5]));
            let r2 = crate::math::orthonormalize(&(rot * r));
            let c2 = c + V3::new(s[0], s[1], s[2]);
            let t2 = c2 - r2 * self.model.center;
            let (c2cost, h2, g2, _) = self.eval(&r2, &t2, true);
            if c2cost < cost {
                (r, t, cost, h, g) = (r2, t2, c2cost, h2, g2);
                lambda = (lambda / 3.0).max(1e-7);
            } else {
                lambda *= 4.0;
                if lambda > 1e4 {
                    break;
                }
            }
        }
        (r, t, cost)
    }
}

/// Fit the model of every instance in `ids` that the view shows (see the module docs);
/// `model(id)` gives its fit model. Instances are fitted in parallel, each independently, so
/// the result does not depend on the thread count. Returns the fitted instances in `ids`
/// order (those with fewer than `min_pixels` pixels are left out).
pub fn fit_scene<'m>(
    view: &View,
    ids: &[u16],
    model: &(dyn Fn(u16) -> Option<&'m FitModel> + Sync),
    p: &FitParams,
) -> Result<Vec<FittedPose>> {
    let (w, h) = (view.camera.width as usize, view.camera.height as usize);
    if view.depth_mm.len() != w * h || view.instances.len() != w * h {
        return Err(Error::Scene(format!(
            "images are {} and {} pixels, the camera says {w} × {h}",
            view.depth_mm.len(),
            view.instances.len()
        )));
    }
    let fitted: Vec<Option<FittedPose>> = ids
        .par_iter()
        .map(|&id| {
            let prob = problem(view, id, model(id)?, p)?;
            Some(fit_one(&prob, id))
        })
        .collect();
    Ok(fitted.into_iter().flatten().collect())
}

/// The fit problem of one instance; `None` when it has fewer than `min_pixels` pixels.
fn problem<'a>(view: &'a View<'a>, id: u16, model: &'a FitModel, p: &'a FitParams) -> Option<Problem<'a>> {
    let cam = view.camera;
    let (w, h) = (cam.width as usize, cam.height as usize);
    let r_wc = cam.r_wc();
    let origin = cam.origin();
    let px: Vec<usize> = (0..w * h)
        .filter(|&i| view.instances[i] == id && view.depth_mm[i] > 0)
        .collect();
    if px.len() < p.min_pixels.max(1) {
        return None;
    }
    let stride = px.len().div_ceil(p.max_points.max(1));
    let observed: Vec<V3> = px
        .iter()
        .step_by(stride)
        .map(|&i| {
            let z = view.depth_mm[i] as f64 / 1000.0;
            origin + r_wc * cam.backproject((i % w) as f64, (i / w) as f64, z)
        })
        .collect();
    Some(Problem {
        view,
        model,
        id,
        observed,
        r_cw: r_wc.transpose(),
        origin,
        axis: r_wc.column(2).into_owned(),
        p,
    })
}

/// The fit's cost, free-space violations and median |φ| (m) of instance `id` at `pose`
/// (`None` when the instance has fewer than `min_pixels` pixels): how well a given pose
/// explains the view.
pub fn score_pose(
    view: &View,
    id: u16,
    model: &FitModel,
    pose: &ScenePose,
    p: &FitParams,
) -> Option<(f64, usize, f64)> {
    let prob = problem(view, id, model, p)?;
    let (r, t) = (pose.r(), pose.t());
    let (cost, _, _, viol) = prob.eval(&r, &t, false);
    Some((cost, viol, prob.median_residual(&r, &t)))
}

fn fit_one(prob: &Problem, id: u16) -> FittedPose {
    let p = prob.p;
    let m = prob.model;
    let centroid = prob.observed.iter().fold(V3::zeros(), |a, b| a + b) / prob.observed.len() as f64;
    // toward the camera
    let up = -prob.axis;
    let mut starts: Vec<(M3, V3)> = Vec::new();
    for k in 0..6 {
        let a = m.axes.column(k % 3).into_owned() * if k < 3 { 1.0 } else { -1.0 };
        // rotation taking model direction `a` to `up`
        let base = rotation_between(&a, &up);
        for y in 0..p.yaw_starts.max(1) {
            let yaw = crate::math::axis_angle(&up, y as f64 * std::f64::consts::TAU / p.yaw_starts.max(1) as f64);
            let r = yaw * base;
            // half the model's depth along the view, behind the seen centroid
            let (lo, hi) = m
                .points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (s, _)| {
                    let d = (r * (s - m.center)).dot(&prob.axis);
                    (l.min(d), h.max(d))
                });
            let c = centroid + prob.axis * 0.4 * (hi - lo);
            starts.push((r, c - r * m.center));
        }
    }
    let mut runs: Vec<(f64, usize, M3, V3)> = starts
        .iter()
        .enumerate()
        .map(|(i, (r, t))| {
            let (r, t, c) = prob.refine(*r, *t, p.coarse_iterations);
            (c, i, r, t)
        })
        .collect();
    runs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    runs.truncate(p.keep.max(1));
    let rest = p.iterations.saturating_sub(p.coarse_iterations);
    let mut best: Option<(f64, usize, M3, V3)> = None;
    for (_, i, r, t) in runs {
        let (r, t, c) = prob.refine(r, t, rest);
        if best.as_ref().is_none_or(|b| c < b.0 || (c == b.0 && i < b.1)) {
            best = Some((c, i, r, t));
        }
    }
    let (_, _, r, t) = best.expect("at least one start");
    let (_, _, _, viol) = prob.eval(&r, &t, false);
    FittedPose {
        id,
        pose: ScenePose::new(&r, &t),
        median_residual: prob.median_residual(&r, &t),
        free_violations: viol,
        points: prob.observed.len(),
    }
}

/// The smallest rotation taking unit vector `a` to unit vector `b`.
fn rotation_between(a: &V3, b: &V3) -> M3 {
    let (a, b) = (a.normalize(), b.normalize());
    let c = a.cross(&b);
    let s = c.norm();
    let d = a.dot(&b);
    if s < 1e-9 {
        if d > 0.0 {
            return M3::identity();
        }
        // half turn about any axis perpendicular to a
        let q = if a.x.abs() < 0.9 { V3::x() } else { V3::y() };
        return crate::math::axis_angle(&a.cross(&q).normalize(), std::f64::consts::PI);
    }
    crate::math::axis_angle(&(c / s), s.atan2(d))
}
