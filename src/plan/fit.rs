//! Pose fitting of the known object models to what the camera sees (model-based perception).
//!
//! For every visible instance (≥ `min_pixels` pixels with depth), its model's 6-DoF pose
//! T = (R, t) (object frame → world) is fitted to the masked depth by Levenberg–Marquardt
//! (Marquardt's per-parameter damping) on these residuals:
//! - **surface**: for each observed point p (back-projected masked pixel, world frame, at
//!   most `max_points`, an even stride over the mask), r = φ(Rᵀ(p − t)) with φ the model's
//!   signed distance (trilinear grid of [`GRID_SPACING`]), Huber-weighted with threshold
//!   `huber`: the seen surface lies on the model;
//! - **silhouette** (render-and-compare): each model surface point x facing the camera
//!   ([`MODEL_POINTS`] farthest-point samples) that would be seen — it projects to continuous
//!   pixel coordinates (u, v) whose pixel has a return at depth D and its camera-frame depth
//!   z ≤ D + `margin` (a point clearly behind what the camera sees is hidden) — gets
//!   r = √`free_weight` · max(DT(u, v) − 1, 0) · z / f, with DT the exact Euclidean distance
//!   transform of the instance's mask (px, bilinear between pixel centres, over a window
//!   around the mask and continued by the distance to it outside; one pixel of tolerance): the
//!   lateral distance (m) by which the model sticks out of its mask where the camera would see
//!   it, Huber-weighted with threshold `free_huber`;
//! - **own surface in front**: where that pixel shows the instance itself, the model must not
//!   stand in front of the seen surface: r = √`free_weight` · (z − (D − margin)) when
//!   negative (without it the seen top face fits the model's bottom face);
//! - **bin**: model points inside the bin's walls or floor get r = √`free_weight` · φ_bin(x).
//!
//! The pose update is a world-frame twist about the model's current centre c (its bounding
//! box centre in the world): x ↦ c + exp(ω×)(x − c) + δ; the residual Jacobians are
//! ∂r/∂(δ, ω) = −(n, (p − c) × n) for the surface term (n = R ∇φ, moving the object moves
//! the point the other way in its frame) and (g, (x − c) × g) for the others (g: the
//! residual's world gradient at x).
//!
//! Starts: model directions pointed at the camera — its six principal directions (±PCA axes
//! of its surface samples) and `sphere_directions` spread over a Fibonacci sphere — each
//! turned about the optical axis in `yaw_starts` steps, and the model's principal axes laid
//! onto the observed points' (four proper sign choices); each placed so that the mean of its
//! camera-facing samples falls on the observed centroid. A partly hidden object's seen points
//! are one end of it, not its middle, so each start is also slid along the model's long axis
//! (projected on the image plane) until the seen points' end lies at the model's end, both
//! ways; with `anchors` 1 the placement with the lowest screening cost is kept, with 2 (the
//! default) all three are starts. Three stages: every start runs
//! `screen_iterations` on every `2 · coarse_stride`-th point, the `screen_keep` best run
//! `coarse_iterations` on every `coarse_stride`-th point, the `keep` best `iterations` on all
//! points; the lowest cost wins (ties by start order, so the fit is deterministic). Symmetric
//! models need nothing special: any equivalent pose renders the same masks.
use crate::error::Result;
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
    /// Model directions spread over the sphere (besides its six principal directions) that
    /// are pointed at the camera.
    pub sphere_directions: usize,
    /// Turns about the optical axis per direction.
    pub yaw_starts: usize,
    /// Iterations of every start in the screening stage (every `2 · coarse_stride`-th point).
    pub screen_iterations: usize,
    /// Starts that survive the screening.
    pub screen_keep: usize,
    /// Iterations of every screened start.
    pub coarse_iterations: usize,
    /// The coarse stage uses every `coarse_stride`-th observed and model point.
    pub coarse_stride: usize,
    /// Starts that continue to the last stage.
    pub keep: usize,
    /// Iterations of the last stage (every point).
    pub iterations: usize,
    /// Huber threshold of the surface residual (m).
    pub huber: f64,
    /// Depth tolerance of the silhouette test (m): model points farther than what the camera
    /// sees by more than this are hidden.
    pub margin: f64,
    /// Weight of a silhouette or bin residual against a surface residual.
    pub free_weight: f64,
    /// Huber threshold of the silhouette residual (m).
    pub free_huber: f64,
    /// Placements tried per start rotation besides the centred one: the model slid along its
    /// projected long axis so that one end of what the camera sees lies at the matching end of
    /// the model (0: centred only; 1: both ends, the best of the three by the screening cost;
    /// 2: both ends, each its own start — the default).
    pub anchors: usize,
}

/// Spacing of a model's distance grid (m).
pub const GRID_SPACING: f64 = 0.004;
/// Model surface points checked against the silhouette.
pub const MODEL_POINTS: usize = 256;

impl Default for FitParams {
    fn default() -> Self {
        FitParams {
            min_pixels: 10,
            max_points: 300,
            sphere_directions: 26,
            yaw_starts: 8,
            screen_iterations: 6,
            screen_keep: 24,
            coarse_iterations: 10,
            coarse_stride: 2,
            keep: 4,
            iterations: 30,
            huber: 0.004,
            margin: 0.004,
            free_weight: 1.0,
            free_huber: 0.01,
            anchors: 2,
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
    /// Model points seen outside the instance's mask, in front of its own seen surface or inside
    /// the bin, at the fitted pose.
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
    /// The bin's boxes (centre, half extents), world frame.
    bin_boxes: Vec<(V3, V3)>,
    /// Euclidean distance (px) to the instance's mask over a window around it.
    dt: Window,
    p: &'a FitParams,
}

impl Problem<'_> {
    /// Cost, and the normal equations (JᵀWJ, JᵀWr) when `lin`; `stride` > 1 uses every
    /// stride-th observed and model point (the coarse stage; costs are scaled back). Every
    /// term is ≥ 0, so once the partial cost exceeds `bound` the evaluation stops and returns
    /// an infinite cost (a trial step that cannot be accepted).
    fn eval(&self, r: &M3, t: &V3, lin: bool, stride: usize, bound: f64) -> (f64, Matrix6<f64>, Vector6<f64>, usize) {
        let kf = stride as f64;
        let over = (f64::INFINITY, Matrix6::zeros(), Vector6::zeros(), 0);
        let c = r * self.model.center + t;
        let mut h = Matrix6::zeros();
        let mut g = Vector6::zeros();
        let mut cost = 0.0;
        let mut viol = 0;
        let rt = r.transpose();
        let k = self.p.huber;
        for p in self.observed.iter().step_by(stride) {
            let (d, gr) = self.model.sdf.eval_lerp(&(rt * (p - t)));
            let n = r * gr;
            let a = d.abs();
            // Huber as iteratively reweighted least squares; the cost is Huber's ρ (×2)
            let w = if a <= k { 1.0 } else { k / a };
            let rho = if a <= k { d * d } else { 2.0 * k * a - k * k };
            let m = -(p - c).cross(&n);
            let j = Vector6::new(-n.x, -n.y, -n.z, m.x, m.y, m.z);
            if lin {
                add_outer(&mut h, w, &j);
                g += w * d * j;
            }
            cost += rho;
            if cost * kf > bound {
                return over;
            }
        }
        let cam = self.view.camera;
        let (wd, ht) = (cam.width as i64, cam.height as i64);
        let fw = self.p.free_weight;
        let bn = self.view.bin;
        let (hx, hy, bw, bh) = (bn.inner[0] / 2.0, bn.inner[1] / 2.0, bn.wall, bn.height);
        // a residual d with IRLS weight w and cost ρ, all scaled by `fw`
        let mut add = |d: f64, w: f64, rho: f64, j: Vector6<f64>, cost: &mut f64| {
            *cost += fw * rho;
            if lin {
                add_outer(&mut h, fw * w, &j);
                g += fw * w * d * j;
            }
        };
        for (s, sn) in self.model.points.iter().step_by(stride) {
            if cost * kf > bound {
                return over;
            }
            let x = r * s + t;
            // bin walls and floor
            let bin = |x: &V3| {
                self.bin_boxes
                    .iter()
                    .map(|(c, h)| crate::plan::scene::box_sdf(&(x - c), h))
                    .fold(f64::INFINITY, f64::min)
            };
            // inside the cavity or outside the bin's outer box nothing is inside a wall
            let (ax, ay) = (x.x.abs(), x.y.abs());
            let clear = (ax < hx && ay < hy && x.z > 0.0) || ax > hx + bw || ay > hy + bw || x.z > bh || x.z < -bw;
            let b = if clear { f64::INFINITY } else { bin(&x) };
            if b < 0.0 {
                let e = 1e-5;
                let gb = V3::new(
                    bin(&(x + V3::x() * e)) - b,
                    bin(&(x + V3::y() * e)) - b,
                    bin(&(x + V3::z() * e)) - b,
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
            // continuous pixel coordinates (pixel centres at integers)
            let uf = cam.fx * xc.x / xc.z + cam.cx - 0.5;
            let vf = cam.fy * xc.y / xc.z + cam.cy - 0.5;
            // the nearest pixel (f64::round, without its libm call); off the image: nothing
            if uf <= -0.5 || vf <= -0.5 {
                continue;
            }
            let (u, v) = (round_nonneg(uf), round_nonneg(vf));
            if u >= wd || v >= ht {
                continue;
            }
            let pix = (v * wd + u) as usize;
            let dm = self.view.depth_mm[pix];
            // no return: unknown; something clearly in front: the point is hidden
            if dm == 0 || xc.z > dm as f64 / 1000.0 + self.p.margin {
                continue;
            }
            let k = self.p.free_huber;
            let huber = |d: f64| {
                if d <= k {
                    (1.0, d * d)
                } else {
                    (k / d, 2.0 * k * d - k * k)
                }
            };
            if self.view.instances[pix] == self.id {
                // on its own mask the model must not stand in front of the seen surface
                let lim = dm as f64 / 1000.0 - self.p.margin;
                if xc.z < lim {
                    let d = xc.z - lim;
                    let (w, rho) = huber(-d);
                    let a = self.axis;
                    let m = (x - c).cross(&a);
                    add(d, w, rho, Vector6::new(a.x, a.y, a.z, m.x, m.y, m.z), &mut cost);
                    viol += 1;
                }
                continue;
            }
            let (dt, du, dv) = self.silhouette_distance(uf, vf);
            if dt <= 1.0 {
                continue;
            }
            // lateral distance (m) to the instance's mask, one pixel of tolerance
            let f = 0.5 * (cam.fx + cam.fy);
            let d = (dt - 1.0) * xc.z / f;
            let gc = V3::new(
                du * cam.fx / f,
                dv * cam.fy / f,
                (dt - 1.0) / f - (du * cam.fx * xc.x + dv * cam.fy * xc.y) / (xc.z * f),
            );
            let gw = self.r_cw.transpose() * gc;
            let (w, rho) = huber(d);
            let m = (x - c).cross(&gw);
            add(d, w, rho, Vector6::new(gw.x, gw.y, gw.z, m.x, m.y, m.z), &mut cost);
            viol += 1;
        }
        // the rank-one updates filled the upper triangle
        for i in 0..6 {
            for j in 0..i {
                h[(i, j)] = h[(j, i)];
            }
        }
        (cost * kf, h * kf, g * kf, viol)
    }

    /// The distance (px) from continuous pixel coordinates (u, v) to the instance's mask,
    /// bilinear between pixel centres inside the distance window, continued outside it by
    /// the distance to the window (1-Lipschitz), and its derivatives in u and v.
    fn silhouette_distance(&self, u: f64, v: f64) -> (f64, f64, f64) {
        let win = &self.dt;
        let (x0, y0) = (win.x0 as f64, win.y0 as f64);
        let (uc, vc) = (
            u.clamp(x0, x0 + (win.w - 1) as f64),
            v.clamp(y0, y0 + (win.h - 1) as f64),
        );
        let (lu, lv) = (uc - x0, vc - y0);
        // lu, lv ≥ 0: truncation is the floor (without a libm call)
        let (u0, v0) = (
            (lu as usize).min(win.w.saturating_sub(2)),
            (lv as usize).min(win.h.saturating_sub(2)),
        );
        let (a, b) = (lu - u0 as f64, lv - v0 as f64);
        let at = |x: usize, y: usize| win.data[(y * win.w + x).min(win.data.len() - 1)] as f64;
        let (d00, d10, d01, d11) = (at(u0, v0), at(u0 + 1, v0), at(u0, v0 + 1), at(u0 + 1, v0 + 1));
        let d = d00 * (1.0 - a) * (1.0 - b) + d10 * a * (1.0 - b) + d01 * (1.0 - a) * b + d11 * a * b;
        let mut du = (d10 - d00) * (1.0 - b) + (d11 - d01) * b;
        let mut dv = (d01 - d00) * (1.0 - a) + (d11 - d10) * a;
        let (ou, ov) = (u - uc, v - vc);
        if ou == 0.0 && ov == 0.0 {
            return (d, du, dv);
        }
        let out = ou.hypot(ov);
        if out > 0.0 {
            // outside the window: the field grows with the distance to it
            du = if ou != 0.0 { ou / out } else { du };
            dv = if ov != 0.0 { ov / out } else { dv };
        }
        (d + out, du, dv)
    }

    /// Median |φ| of the observed points at (r, t).
    fn median_residual(&self, r: &M3, t: &V3) -> f64 {
        let mut res: Vec<f64> = self
            .observed
            .iter()
            .map(|x| self.model.sdf.eval_lerp(&(r.transpose() * (x - t))).0.abs())
            .collect();
        res.sort_by(f64::total_cmp);
        res[res.len() / 2]
    }

    /// Levenberg–Marquardt from (r, t) for `iters` iterations; returns the pose and cost.
    fn refine(&self, mut r: M3, mut t: V3, iters: usize, stride: usize) -> (M3, V3, f64) {
        let mut lambda = 1e-3;
        let (mut cost, mut h, mut g, _) = self.eval(&r, &t, true, stride, f64::INFINITY);
        for _ in 0..iters {
            // Marquardt's scaling: each parameter damped by its own curvature (metres and
            // radians differ by the lever arm squared)
            let floor = h.diagonal().max() * 1e-9 + 1e-15;
            let mut a = h;
            for k in 0..6 {
                a[(k, k)] += lambda * h[(k, k)].max(floor);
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
            // a trial costing more than the current pose is rejected: its evaluation may stop early
            let (c2cost, h2, g2, _) = self.eval(&r2, &t2, true, stride, cost);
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
    crate::plan::perceive::check_images(view.camera, view.depth_mm, view.instances)?;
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
        bin_boxes: view.bin.boxes(),
        dt: Window::around(w, h, &px, &|i| view.instances[i] == id),
        p,
    })
}

/// The fit's cost, silhouette and bin violations and median |φ| (m) of instance `id` at `pose`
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
    let (cost, _, _, viol) = prob.eval(&r, &t, false, 1, f64::INFINITY);
    Some((cost, viol, prob.median_residual(&r, &t)))
}

fn fit_one(prob: &Problem, id: u16) -> FittedPose {
    let p = prob.p;
    let m = prob.model;
    let centroid = prob.observed.iter().fold(V3::zeros(), |a, b| a + b) / prob.observed.len() as f64;
    // toward the camera
    let up = -prob.axis;
    // model directions pointed at the camera: its six principal directions, then an even
    // spread (a Fibonacci sphere)
    let mut dirs: Vec<V3> = (0..6)
        .map(|k| m.axes.column(k % 3).into_owned() * if k < 3 { 1.0 } else { -1.0 })
        .collect();
    let n = p.sphere_directions;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    for i in 0..n {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
        let rr = (1.0 - z * z).sqrt();
        let phi = golden * i as f64;
        dirs.push(V3::new(rr * phi.cos(), rr * phi.sin(), z));
    }
    let mut rots: Vec<M3> = Vec::new();
    let yaws = p.yaw_starts.max(1);
    for a in &dirs {
        let base = crate::math::rotation_between(a, &up);
        for y in 0..yaws {
            let yaw = crate::math::axis_angle(&up, y as f64 * std::f64::consts::TAU / yaws as f64);
            rots.push(yaw * base);
        }
    }
    // the model's principal axes onto the observed points' (every proper signed match)
    let cov = crate::object::cloud::scatter(prob.observed.iter().map(|x| x - centroid));
    let eig = nalgebra::SymmetricEigen::new(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]).then(a.cmp(&b)));
    let obs_axes = M3::from_columns(&order.map(|k| eig.eigenvectors.column(k).into_owned()));
    let mut ma = m.axes;
    let c3 = ma.column(0).cross(&ma.column(1));
    ma.set_column(2, &c3);
    for sx in [1.0, -1.0] {
        for sy in [1.0, -1.0] {
            let mut o = obs_axes;
            o.set_column(0, &(obs_axes.column(0) * sx));
            o.set_column(1, &(obs_axes.column(1) * sy));
            let c2 = o.column(0).cross(&o.column(1));
            o.set_column(2, &c2);
            rots.push(crate::math::orthonormalize(&(o * ma.transpose())));
        }
    }
    let starts: Vec<(M3, V3)> = rots
        .into_iter()
        .map(|r| (r, centred_start(m, &r, &centroid, &up)))
        .collect();
    let starts = if p.anchors == 0 {
        starts
    } else {
        anchored(prob, starts, &centroid, &up)
    };
    // stages: (iterations, point stride, survivors)
    let stages = [
        (p.screen_iterations, 2 * p.coarse_stride.max(1), p.screen_keep),
        (p.coarse_iterations, p.coarse_stride.max(1), p.keep),
        (p.iterations, 1, 1),
    ];
    let mut runs: Vec<(f64, usize, M3, V3)> = starts.iter().enumerate().map(|(i, (r, t))| (0.0, i, *r, *t)).collect();
    for (iters, stride, keep) in stages {
        runs = runs
            .into_iter()
            .map(|(_, i, r, t)| {
                let (r, t, c) = prob.refine(r, t, iters, stride);
                (c, i, r, t)
            })
            .collect();
        // lowest cost first, ties by start order
        runs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        runs.truncate(keep.max(1));
    }
    let best = runs.into_iter().next();
    let (_, _, r, t) = best.expect("at least one start");
    let (_, _, _, viol) = prob.eval(&r, &t, false, 1, f64::INFINITY);
    FittedPose {
        id,
        pose: ScenePose::new(&r, &t),
        median_residual: prob.median_residual(&r, &t),
        free_violations: viol,
        points: prob.observed.len(),
    }
}

/// The model's samples (object frame) whose normals face the camera (`up`: toward it) at
/// rotation `r`.
fn facing<'a>(m: &'a FitModel, r: &'a M3, up: &'a V3) -> impl Iterator<Item = &'a V3> + 'a {
    m.points
        .iter()
        .filter(move |(_, sn)| (r * sn).dot(up) > 0.2)
        .map(|(s, _)| s)
}

/// The translation that puts the mean of the model's camera-facing samples at rotation `r` on
/// the observed centroid (the bounding-box centre when none faces the camera).
fn centred_start(m: &FitModel, r: &M3, centroid: &V3, up: &V3) -> V3 {
    let (sum, n) = facing(m, r, up).fold((V3::zeros(), 0usize), |(a, n), s| (a + s, n + 1));
    let front = if n > 0 { sum / n as f64 } else { m.center };
    centroid - r * front
}

/// `x.round()` (halves away from zero) for x > −0.5, by truncation: the same value, without
/// the libm call.
#[inline]
fn round_nonneg(x: f64) -> i64 {
    if x < 0.0 {
        return 0;
    }
    let t = x as i64;
    t + i64::from(x - t as f64 >= 0.5)
}

/// h += w · j jᵀ on the upper triangle (the caller mirrors it).
#[inline]
fn add_outer(h: &mut Matrix6<f64>, w: f64, j: &Vector6<f64>) {
    for a in 0..6 {
        let wa = w * j[a];
        for b in a..6 {
            h[(a, b)] += wa * j[b];
        }
    }
}

/// Each start (r, t) with the model slid along its long axis projected on the image plane, so
/// that the end of the observed points lies at the model's end, both ways (`anchors`); with
/// `anchors` 1 the lowest screening cost of the three placements is kept, with 2 all are starts.
fn anchored(prob: &Problem, starts: Vec<(M3, V3)>, centroid: &V3, up: &V3) -> Vec<(M3, V3)> {
    let m = prob.model;
    let stride = 2 * prob.p.coarse_stride.max(1);
    let mut out = Vec::with_capacity(starts.len() * 3);
    for (r, t) in starts {
        let a = r * m.axes.column(0);
        let e = a - up * a.dot(up);
        if e.norm() < 1e-6 {
            out.push((r, t));
            continue;
        }
        let e = e.normalize();
        let (mut a0, mut a1) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in facing(m, &r, up) {
            let k = e.dot(&(r * s + t - centroid));
            a0 = a0.min(k);
            a1 = a1.max(k);
        }
        let (mut o0, mut o1) = (f64::INFINITY, f64::NEG_INFINITY);
        for x in &prob.observed {
            let k = e.dot(&(x - centroid));
            o0 = o0.min(k);
            o1 = o1.max(k);
        }
        let mut cand = vec![(r, t)];
        if a0.is_finite() && o0.is_finite() {
            for d in [o0 - a0, o1 - a1] {
                if d.abs() > 0.005 {
                    cand.push((r, t + e * d));
                }
            }
        }
        if prob.p.anchors >= 2 {
            out.extend(cand);
        } else {
            // the first of the lowest cost; a placement's evaluation stops once it costs more
            let mut best = (f64::INFINITY, r, t);
            for (r, t) in cand {
                let c = prob.eval(&r, &t, false, stride, best.0).0;
                if c < best.0 {
                    best = (c, r, t);
                }
            }
            out.push((best.1, best.2));
        }
    }
    out
}

/// A distance transform over a window of the image: pixels `x0 .. x0 + w`, `y0 .. y0 + h`.
struct Window {
    x0: usize,
    y0: usize,
    w: usize,
    h: usize,
    data: Vec<f32>,
}

/// Pixels of margin around a mask's bounding box in its distance window.
const WINDOW_PAD: usize = 48;

impl Window {
    /// The distance to the pixels where `inside` holds, over the bounding box of `px` (pixel
    /// indices of an image `iw` wide, `ih` high) grown by [`WINDOW_PAD`].
    fn around(iw: usize, ih: usize, px: &[usize], inside: &dyn Fn(usize) -> bool) -> Window {
        let (mut lo, mut hi) = ((usize::MAX, usize::MAX), (0, 0));
        for &i in px {
            let (x, y) = (i % iw, i / iw);
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        let x0 = lo.0.saturating_sub(WINDOW_PAD);
        let y0 = lo.1.saturating_sub(WINDOW_PAD);
        let x1 = (hi.0 + WINDOW_PAD + 1).min(iw);
        let y1 = (hi.1 + WINDOW_PAD + 1).min(ih);
        let (w, h) = (x1.saturating_sub(x0).max(2), y1.saturating_sub(y0).max(2));
        let data = distance_transform(w, h, &|k| {
            let (x, y) = (x0 + k % w, y0 + k / w);
            x < iw && y < ih && inside(y * iw + x)
        });
        Window { x0, y0, w, h, data }
    }
}

/// Exact Euclidean distance (px) of every pixel to the nearest pixel where `inside` holds
/// (Felzenszwalb & Huttenlocher's lower envelope of parabolas, rows then columns); a large
/// value everywhere when no pixel is inside.
pub fn distance_transform(w: usize, h: usize, inside: &dyn Fn(usize) -> bool) -> Vec<f32> {
    const FAR: f64 = 1e12;
    let mut f: Vec<f64> = (0..w * h).map(|i| if inside(i) { 0.0 } else { FAR }).collect();
    fn pass(f: &mut [f64], n: usize, stride: usize, start: usize, buf: &mut (Vec<f64>, Vec<usize>, Vec<f64>)) {
        let (g, vv, z) = buf;
        g.clear();
        g.extend((0..n).map(|q| f[start + q * stride]));
        vv.clear();
        z.clear();
        vv.push(0);
        z.push(f64::NEG_INFINITY);
        z.push(f64::INFINITY);
        for q in 1..n {
            loop {
                let p = vv[vv.len() - 1];
                let s = ((g[q] + (q * q) as f64) - (g[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
                if s <= z[vv.len() - 1] && vv.len() > 1 {
                    vv.pop();
                    z.pop();
                } else {
                    vv.push(q);
                    z.pop();
                    z.push(s);
                    z.push(f64::INFINITY);
                    break;
                }
            }
        }
        let mut k = 0;
        for q in 0..n {
            while z[k + 1] < q as f64 {
                k += 1;
            }
            let p = vv[k];
            let d = q as f64 - p as f64;
            f[start + q * stride] = d * d + g[p];
        }
    }
    let mut buf = (Vec::new(), Vec::new(), Vec::new());
    for y in 0..h {
        pass(&mut f, w, 1, y * w, &mut buf);
    }
    for x in 0..w {
        pass(&mut f, h, w, x, &mut buf);
    }
    f.iter().map(|&d| d.min(FAR).sqrt() as f32).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::object::procedural::cuboid;
    use crate::plan::render::{Placed, render};
    use std::path::Path;

    /// `round_nonneg` is `f64::round` on (−0.5, ∞): halves, their neighbours one ulp off, and
    /// a spread of pixel coordinates.
    #[test]
    fn round_nonneg_is_round() {
        let mut xs = vec![-0.49999999999999994, -0.25, -0.0, 0.0, 0.5, 1.5, 2.5, 319.5, 1e9 + 0.5];
        for k in 0..2000 {
            let h = k as f64 * 0.5;
            xs.extend([h, h.next_up(), h.next_down(), k as f64 * 0.1234567]);
        }
        for x in xs.into_iter().filter(|&x| x > -0.5) {
            assert_eq!(round_nonneg(x), x.round() as i64, "{x:e}");
        }
    }

    fn bar() -> Object {
        let m = cuboid(V3::zeros(), V3::new(0.05, 0.02, 0.01));
        Object::from_part_meshes("bar", Path::new("<bar>"), [("body", &m)]).unwrap()
    }

    /// A 10 × 4 × 2 cm bar leaning on a cube in the default bin, seen by the default camera.
    fn scene() -> (Object, Object, [ScenePose; 2]) {
        let cube = {
            let m = cuboid(V3::zeros(), V3::repeat(0.03));
            Object::from_part_meshes("cube", Path::new("<cube>"), [("body", &m)]).unwrap()
        };
        let r = crate::math::axis_angle(&V3::z(), 0.7) * crate::math::axis_angle(&V3::y(), 0.35);
        let poses = [
            ScenePose::new(&r, &V3::new(0.01, -0.02, 0.04)),
            ScenePose::new(&M3::identity(), &V3::new(0.08, 0.03, 0.03)),
        ];
        (bar(), cube, poses)
    }

    fn view_of(objs: &[(&Object, ScenePose)]) -> (Camera, Bin, Vec<u16>, Vec<u16>) {
        let (cam, bin) = (Camera::default(), Bin::default());
        let placed: Vec<Placed> = objs
            .iter()
            .enumerate()
            .map(|(i, (o, p))| Placed {
                id: i as u16 + 1,
                object: o,
                pose: *p,
            })
            .collect();
        let r = render(&cam, &bin, &placed);
        (cam, bin, r.depth_mm, r.instances)
    }

    fn view<'a>(camera: &'a Camera, bin: &'a Bin, depth_mm: &'a [u16], instances: &'a [u16]) -> View<'a> {
        View {
            camera,
            bin,
            depth_mm,
            instances,
        }
    }

    /// The largest distance between the bar's corners at two poses, over the bar's four
    /// symmetries (half turns about its axes).
    fn corner_error(a: &ScenePose, b: &ScenePose) -> f64 {
        let h = V3::new(0.05, 0.02, 0.01);
        let flips = [
            V3::new(1., 1., 1.),
            V3::new(1., -1., -1.),
            V3::new(-1., 1., -1.),
            V3::new(-1., -1., 1.),
        ];
        flips
            .iter()
            .map(|f| {
                (0..8)
                    .map(|k| {
                        let c = V3::new(
                            if k & 1 == 0 { -h.x } else { h.x },
                            if k & 2 == 0 { -h.y } else { h.y },
                            if k & 4 == 0 { -h.z } else { h.z },
                        );
                        (a.apply(&c) - b.apply(&c.component_mul(f))).norm()
                    })
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn the_distance_transform_is_exact() {
        let (w, h) = (23, 17);
        let inside = |i: usize| matches!(i, 40 | 41 | 200 | 333);
        let dt = distance_transform(w, h, &inside);
        for (i, d) in dt.iter().enumerate() {
            let brute = [40usize, 41, 200, 333]
                .iter()
                .map(|&k| {
                    (((i % w) as f64 - (k % w) as f64).powi(2) + ((i / w) as f64 - (k / w) as f64).powi(2)).sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            assert!((*d as f64 - brute).abs() < 1e-4, "pixel {i}: {d} vs {brute}");
        }
    }

    #[test]
    fn the_jacobian_matches_finite_differences() {
        let (bar, cube, poses) = scene();
        let (cam, bin, depth, inst) = view_of(&[(&bar, poses[0]), (&cube, poses[1])]);
        let view = view(&cam, &bin, &depth, &inst);
        let fm = FitModel::new(&bar);
        let p = FitParams::default();
        let prob = problem(&view, 1, &fm, &p).unwrap();
        // away from the optimum, so that every residual kind is active and smooth
        let r = crate::math::axis_angle(&V3::x(), 0.1) * poses[0].r();
        let t = poses[0].t() + V3::new(0.004, -0.003, 0.002);
        let (c0, _, g, _) = prob.eval(&r, &t, true, 1, f64::INFINITY);
        assert!(c0 > 0.0);
        let c = r * fm.center + t;
        for k in 0..6 {
            let e = 1e-6;
            let cost_at = |s: f64| {
                let mut v = Vector6::zeros();
                v[k] = s;
                let rot = crate::math::exp_so3(&V3::new(v[3], v[4], v[5]));
                let r2 = rot * r;
                let t2 = c + V3::new(v[0], v[1], v[2]) - r2 * fm.center;
                prob.eval(&r2, &t2, false, 1, f64::INFINITY).0
            };
            // the cost is Σ w ρ, its gradient 2 Jᵀ W r (Huber's ρ is scaled to match)
            let fd = (cost_at(e) - cost_at(-e)) / (2.0 * e);
            assert!(
                (fd - 2.0 * g[k]).abs() <= 1e-3 * fd.abs().max(1e-4),
                "dof {k}: fd {fd:.6e} analytic {:.6e}",
                2.0 * g[k]
            );
        }
    }

    #[test]
    fn a_leaning_bar_is_fitted_from_its_masked_depth() {
        let (bar, cube, poses) = scene();
        let (cam, bin, depth, inst) = view_of(&[(&bar, poses[0]), (&cube, poses[1])]);
        let view = view(&cam, &bin, &depth, &inst);
        let fm = FitModel::new(&bar);
        let p = FitParams::default();
        // from a pose 2 cm and 20° off, the local refinement comes back
        let prob = problem(&view, 1, &fm, &p).unwrap();
        let r0 = crate::math::axis_angle(&V3::new(1.0, 1.0, 0.0).normalize(), 0.35) * poses[0].r();
        let t0 = poses[0].t() + V3::new(0.015, -0.01, 0.008);
        let (r, t, _) = prob.refine(r0, t0, p.iterations, 1);
        let e = corner_error(&ScenePose::new(&r, &t), &poses[0]);
        assert!(e < 0.002, "refined corner error {e}");
        // and the whole fit finds it from the starts
        let f = fit_scene(&view, &[1], &|id| (id == 1).then_some(&fm), &p).unwrap();
        assert_eq!(f.len(), 1);
        let e = corner_error(&f[0].pose, &poses[0]);
        assert!(e < 0.002, "fitted corner error {e}");
        assert!(f[0].median_residual < 5e-4, "{}", f[0].median_residual);
    }

    /// A 20 cm bar on the floor, its first 12 cm hidden under a plate: the start centred on
    /// what the camera sees is 6 cm off along the bar; the anchored start puts the seen end at
    /// the model's end.
    #[test]
    fn an_occluded_bar_start_is_anchored_at_its_seen_end() {
        let long = {
            let m = cuboid(V3::zeros(), V3::new(0.10, 0.015, 0.01));
            Object::from_part_meshes("long bar", Path::new("<long>"), [("body", &m)]).unwrap()
        };
        let plate = {
            let m = cuboid(V3::zeros(), V3::new(0.08, 0.05, 0.005));
            Object::from_part_meshes("plate", Path::new("<plate>"), [("body", &m)]).unwrap()
        };
        let truth = ScenePose::new(&M3::identity(), &V3::new(0.0, 0.0, 0.01));
        let over = ScenePose::new(&M3::identity(), &V3::new(-0.06, 0.0, 0.06));
        let (cam, bin, depth, inst) = view_of(&[(&long, truth), (&plate, over)]);
        let view = view(&cam, &bin, &depth, &inst);
        let fm = FitModel::new(&long);
        // the best placement alone
        let mut p = FitParams {
            anchors: 1,
            ..FitParams::default()
        };
        let prob = problem(&view, 1, &fm, &p).unwrap();
        let centroid = prob.observed.iter().fold(V3::zeros(), |a, b| a + b) / prob.observed.len() as f64;
        let up = -prob.axis;
        // the centred start of the true rotation, as fit_one places it
        let centred = (M3::identity(), centred_start(&fm, &M3::identity(), &centroid, &up));
        let off = |t: &V3| (t - truth.t()).norm();
        assert!(off(&centred.1) > 0.04, "centred start {} m off", off(&centred.1));
        let best = anchored(&prob, vec![centred], &centroid, &up);
        assert_eq!(best.len(), 1);
        assert!(off(&best[0].1) < 0.01, "anchored start {} m off", off(&best[0].1));
        // with every placement kept: the centred one and both ends
        p.anchors = 2;
        let prob = problem(&view, 1, &fm, &p).unwrap();
        let all = anchored(&prob, vec![centred], &centroid, &up);
        assert_eq!(all.len(), 3);
        assert!(all.iter().any(|(_, t)| off(t) < 0.01));
        // and the whole fit finds the bar's pose, either way
        for a in [1, 2] {
            p.anchors = a;
            let f = fit_scene(&view, &[1], &|id| (id == 1).then_some(&fm), &p).unwrap();
            assert!(
                off(&f[0].pose.t()) < 0.005,
                "anchors {a}: fitted {} m off",
                off(&f[0].pose.t())
            );
        }
    }
}
