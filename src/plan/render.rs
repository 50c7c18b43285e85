//! Ray-cast rendering of a scene (parry3d BVH ray casts, one ray per pixel centre): depth,
//! instance ids, every object's amodal mask (all pixels whose ray hits it, whatever is in
//! front) and, per ordered pair, how many pixels of one object's amodal mask the other
//! covers from the camera (both hit, the other nearer).
use crate::error::{Error, Result};
use crate::math::V3;
use crate::object::depth::Grey;
use crate::object::{Geometry, Object};
use crate::plan::scene::{Bin, Camera, ScenePose};
use parry3d_f64::math::Vector as PV;
use parry3d_f64::query::{Ray, RayCast};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// An object placed in the world.
pub struct Placed<'a> {
    pub id: u16,
    pub object: &'a Object,
    pub pose: ScenePose,
}

/// What the camera sees. Pixel index = `v * width + u`.
#[derive(Debug, Clone)]
pub struct Render {
    pub width: u32,
    pub height: u32,
    /// Camera-frame depth (mm) of the first hit; 0 = no return.
    pub depth_mm: Vec<u16>,
    /// Id of the object seen at each pixel; 0 = bin or nothing.
    pub instances: Vec<u16>,
    /// Object ids in the order of the per-object vectors below.
    pub ids: Vec<u16>,
    /// Amodal mask per object.
    pub amodal: Vec<Vec<bool>>,
    pub amodal_px: Vec<usize>,
    pub visible_px: Vec<usize>,
    /// `cover[a][b]`: pixels of b's amodal mask where a is hit nearer than b.
    pub cover: Vec<Vec<usize>>,
    /// `front[a][b]`: pixels of b's amodal mask where a is what the camera sees and b is
    /// the next object behind it (a visibly lies over b there).
    pub front: Vec<Vec<usize>>,
    /// `direct[a][b]`: pixels of b's amodal mask where a is the next object in front of b
    /// (nothing between them on the ray).
    pub direct: Vec<Vec<usize>>,
    /// Sums of (u, v) over the pixels counted in `direct` (their mean is where they meet).
    pub direct_uv: Vec<Vec<[u64; 2]>>,
}

impl Render {
    /// Share of b's amodal mask covered by a (object indices, not ids).
    pub fn cover_ratio(&self, a: usize, b: usize) -> f64 {
        if self.amodal_px[b] == 0 {
            0.0
        } else {
            self.cover[a][b] as f64 / self.amodal_px[b] as f64
        }
    }

    /// Share of b's amodal mask where a lies directly over b (object indices).
    pub fn direct_ratio(&self, a: usize, b: usize) -> f64 {
        if self.amodal_px[b] == 0 {
            0.0
        } else {
            self.direct[a][b] as f64 / self.amodal_px[b] as f64
        }
    }

    /// Share of b's amodal mask where a is seen lying over b (object indices).
    pub fn front_ratio(&self, a: usize, b: usize) -> f64 {
        if self.amodal_px[b] == 0 {
            0.0
        } else {
            self.front[a][b] as f64 / self.amodal_px[b] as f64
        }
    }
}

fn ray_box(o: &V3, d: &V3, c: &V3, h: &V3) -> Option<f64> {
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for k in 0..3 {
        let (lo, hi) = (c[k] - h[k], c[k] + h[k]);
        if d[k].abs() < 1e-15 {
            if o[k] < lo || o[k] > hi {
                return None;
            }
        } else {
            let (a, b) = ((lo - o[k]) / d[k], (hi - o[k]) / d[k]);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
    }
    (t0 <= t1).then_some(t0)
}

/// First hit (distance along the unit world ray) on an object, or `None`.
fn cast(obj: &Object, pose: &ScenePose, o: &V3, d: &V3) -> Option<f64> {
    let lo = pose.inverse_apply(o);
    let ld = pose.r().transpose() * d;
    let (bl, bh) = obj.bbox;
    let c = (bl + bh) / 2.0;
    let h = (bh - bl) / 2.0 + V3::repeat(1e-6);
    ray_box(&lo, &ld, &c, &h)?;
    let Geometry::Mesh { components, .. } = &obj.geometry else {
        return None;
    };
    let ray = Ray::new(PV::new(lo.x, lo.y, lo.z), PV::new(ld.x, ld.y, ld.z));
    components
        .iter()
        .filter_map(|c| c.mesh.cast_local_ray(&ray, 100.0, true))
        .fold(None, |m: Option<f64>, t| Some(m.map_or(t, |m| m.min(t))))
}

/// Render the scene. Deterministic (rows are computed in parallel, merged in order).
pub fn render(camera: &Camera, bin: &Bin, objects: &[Placed]) -> Render {
    let (w, h) = (camera.width, camera.height);
    let o = camera.origin();
    // per pixel: the sorted object hits
    let hits: Vec<Vec<(usize, f64)>> = (0..h)
        .into_par_iter()
        .flat_map_iter(|v| {
            (0..w).map(move |u| {
                let (d, _) = camera.ray(u, v);
                objects
                    .iter()
                    .enumerate()
                    .filter_map(|(i, p)| cast(p.object, &p.pose, &o, &d).map(|t| (i, t)))
                    .collect()
            })
        })
        .collect();
    assemble(camera, bin, objects, hits)
}

/// [`render`] with the objects rasterized instead of ray-cast: every triangle is projected,
/// and a pixel centre inside a projection hits its triangle where the pixel's ray meets the
/// triangle's plane — the hit a ray cast finds, up to round-off where a pixel centre lies on
/// an edge (a test checks the two renders agree). Used for the fitted scene of model-based
/// perception, where it is several times faster; ground truth keeps the ray cast. An object
/// reaching behind the camera's plane is ray-cast.
pub fn render_raster(camera: &Camera, bin: &Bin, objects: &[Placed]) -> Render {
    let n = (camera.width * camera.height) as usize;
    let per_object: Vec<Vec<(usize, f64)>> = objects
        .par_iter()
        .map(|p| raster_object(camera, p.object, &p.pose))
        .collect();
    let mut hits: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for (i, hs) in per_object.iter().enumerate() {
        for &(px, t) in hs {
            hits[px].push((i, t));
        }
    }
    assemble(camera, bin, objects, hits)
}

/// First hit (distance along the unit ray) of every pixel that `obj` at `pose` covers, by
/// rasterizing its triangles (see [`render_raster`]); pixel indices ascending.
fn raster_object(camera: &Camera, obj: &Object, pose: &ScenePose) -> Vec<(usize, f64)> {
    let Geometry::Mesh { components, .. } = &obj.geometry else {
        return Vec::new();
    };
    let (w, h) = (camera.width as usize, camera.height as usize);
    let r_cw = camera.r_wc().transpose();
    let o = camera.origin();
    let rc = r_cw * pose.r();
    let tc = r_cw * (pose.t() - o);
    let verts: Vec<Vec<V3>> = components
        .iter()
        .map(|c| {
            c.mesh
                .vertices()
                .iter()
                .map(|v| rc * V3::new(v.x, v.y, v.z) + tc)
                .collect()
        })
        .collect();
    const NEAR: f64 = 1e-4;
    if verts.iter().flatten().any(|v| v.z <= NEAR) {
        // behind the camera's plane: the ray cast handles it
        let mut out = Vec::new();
        for v in 0..camera.height {
            for u in 0..camera.width {
                let (d, _) = camera.ray(u, v);
                if let Some(t) = cast(obj, pose, &o, &d) {
                    out.push(((v * camera.width + u) as usize, t));
                }
            }
        }
        return out;
    }
    // continuous pixel coordinates, pixel centres at integers
    let proj = |x: &V3| {
        (
            camera.fx * x.x / x.z + camera.cx - 0.5,
            camera.fy * x.y / x.z + camera.cy - 0.5,
        )
    };
    let (mut lo, mut hi) = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
    for x in verts.iter().flatten() {
        let (a, b) = proj(x);
        lo = (lo.0.min(a), lo.1.min(b));
        hi = (hi.0.max(a), hi.1.max(b));
    }
    let clampi = |x: f64, m: usize| x.clamp(-1.0, m as f64) as i64;
    let (u0, v0) = (clampi(lo.0.ceil(), w).max(0), clampi(lo.1.ceil(), h).max(0));
    let (u1, v1) = (
        clampi(hi.0.floor(), w).min(w as i64 - 1),
        clampi(hi.1.floor(), h).min(h as i64 - 1),
    );
    if u1 < u0 || v1 < v0 {
        return Vec::new();
    }
    let bw = (u1 - u0 + 1) as usize;
    let mut buf = vec![f64::INFINITY; bw * (v1 - v0 + 1) as usize];
    let cross2 = |a: (f64, f64), b: (f64, f64), p: (f64, f64)| (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
    for (c, vs) in components.iter().zip(&verts) {
        for tri in c.mesh.indices() {
            let (a, b, cc) = (vs[tri[0] as usize], vs[tri[1] as usize], vs[tri[2] as usize]);
            let (pa, pb, pc) = (proj(&a), proj(&b), proj(&cc));
            let area = cross2(pa, pb, pc);
            if area.abs() < 1e-12 {
                continue;
            }
            let nrm = (b - a).cross(&(cc - a));
            let na = nrm.dot(&a);
            let tu0 = (pa.0.min(pb.0).min(pc.0).ceil() as i64).max(u0);
            let tu1 = (pa.0.max(pb.0).max(pc.0).floor() as i64).min(u1);
            let tv0 = (pa.1.min(pb.1).min(pc.1).ceil() as i64).max(v0);
            let tv1 = (pa.1.max(pb.1).max(pc.1).floor() as i64).min(v1);
            for v in tv0..=tv1 {
                for u in tu0..=tu1 {
                    let q = (u as f64, v as f64);
                    let (e0, e1, e2) = (cross2(pa, pb, q), cross2(pb, pc, q), cross2(pc, pa, q));
                    let inside = if area > 0.0 {
                        e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0
                    } else {
                        e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0
                    };
                    if !inside {
                        continue;
                    }
                    let d = V3::new(
                        (u as f64 + 0.5 - camera.cx) / camera.fx,
                        (v as f64 + 0.5 - camera.cy) / camera.fy,
                        1.0,
                    )
                    .normalize();
                    let den = nrm.dot(&d);
                    if den.abs() < 1e-15 {
                        continue;
                    }
                    let t = na / den;
                    let k = (v - v0) as usize * bw + (u - u0) as usize;
                    if t > 0.0 && t < buf[k] {
                        buf[k] = t;
                    }
                }
            }
        }
    }
    let mut out = Vec::new();
    for (k, &t) in buf.iter().enumerate() {
        if t.is_finite() {
            let (u, v) = (u0 as usize + k % bw, v0 as usize + k / bw);
            out.push((v * w + u, t));
        }
    }
    out
}

/// The render from every pixel's object hits (object index, distance along the unit ray):
/// the bin's walls and floor, depth and instances, amodal masks and the pair counts.
fn assemble(camera: &Camera, bin: &Bin, objects: &[Placed], mut hits: Vec<Vec<(usize, f64)>>) -> Render {
    let (w, h) = (camera.width, camera.height);
    let o = camera.origin();
    let boxes = bin.boxes();
    let n = objects.len();
    // per row: depth and instance, the hits sorted
    let rows: Vec<(Vec<u16>, Vec<u16>)> = hits
        .par_chunks_mut(w as usize)
        .enumerate()
        .map(|(v, row)| {
            let v = v as u32;
            let mut depth = vec![0u16; w as usize];
            let mut inst = vec![0u16; w as usize];
            for (u, hs) in row.iter_mut().enumerate() {
                let (d, kz) = camera.ray(u as u32, v);
                hs.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
                let tb = boxes
                    .iter()
                    .filter_map(|(c, hh)| ray_box(&o, &d, c, hh))
                    .fold(f64::INFINITY, f64::min);
                let (t, id) = match hs.first() {
                    Some(&(i, t)) if t <= tb => (t, objects[i].id),
                    _ => (tb, 0),
                };
                if t.is_finite() {
                    depth[u] = (t * kz * 1000.0).round().clamp(1.0, 65535.0) as u16;
                    inst[u] = id;
                }
            }
            (depth, inst)
        })
        .collect();
    let mut r = Render {
        width: w,
        height: h,
        depth_mm: Vec::with_capacity((w * h) as usize),
        instances: Vec::with_capacity((w * h) as usize),
        ids: objects.iter().map(|p| p.id).collect(),
        amodal: vec![vec![false; (w * h) as usize]; n],
        amodal_px: vec![0; n],
        visible_px: vec![0; n],
        cover: vec![vec![0; n]; n],
        front: vec![vec![0; n]; n],
        direct: vec![vec![0; n]; n],
        direct_uv: vec![vec![[0; 2]; n]; n],
    };
    for ((depth, inst), row) in rows.into_iter().zip(hits.chunks(w as usize)) {
        for (k, hs) in row.iter().enumerate() {
            let px = r.depth_mm.len() + k;
            for (j, &(b, _)) in hs.iter().enumerate() {
                r.amodal[b][px] = true;
                r.amodal_px[b] += 1;
                for &(a, _) in &hs[..j] {
                    r.cover[a][b] += 1;
                }
                if j > 0 {
                    let a = hs[j - 1].0;
                    r.direct[a][b] += 1;
                    r.direct_uv[a][b][0] += (px % w as usize) as u64;
                    r.direct_uv[a][b][1] += (px / w as usize) as u64;
                    if j == 1 && inst[k] == objects[a].id {
                        r.front[a][b] += 1;
                    }
                }
            }
            if inst[k] != 0
                && let Some(i) = r.ids.iter().position(|&x| x == inst[k])
            {
                r.visible_px[i] += 1;
            }
        }
        r.depth_mm.extend(depth);
        r.instances.extend(inst);
    }
    r
}

/// One object alone in front of `camera` (object frame = world frame): camera-frame depth
/// (mm, 0 = no return) of every pixel's first hit, as [`render`] computes it without a bin.
pub fn render_object(camera: &Camera, obj: &Object) -> Vec<u16> {
    let o = camera.origin();
    let pose = ScenePose::new(&crate::math::M3::identity(), &V3::zeros());
    (0..camera.height)
        .into_par_iter()
        .flat_map_iter(|v| {
            let pose = &pose;
            (0..camera.width).map(move |u| {
                let (d, kz) = camera.ray(u, v);
                cast(obj, pose, &o, &d).map_or(0, |t| (t * kz * 1000.0).round().clamp(1.0, 65535.0) as u16)
            })
        })
        .collect()
}

/// A one-view capture of an object (`dexgrasp objects render`): the camera at `distance` m
/// from the object's bounding-box centre, at azimuth `az` (about +z from +x) and elevation
/// `el` (rad), looking at the centre (OpenCV axes: x right, y down, z forward; world up +z,
/// or +y when looking straight down or up).
pub fn look_at_camera(obj: &Object, distance: f64, az: f64, el: f64, base: &Camera) -> Camera {
    let c = (obj.bbox.0 + obj.bbox.1) / 2.0;
    let pos = c + V3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin()) * distance;
    let z = (c - pos).normalize();
    let up = if z.cross(&V3::z()).norm() < 1e-6 {
        V3::y()
    } else {
        V3::z()
    };
    let x = z.cross(&up).normalize();
    let y = z.cross(&x);
    let r = crate::math::M3::from_columns(&[x, y, z]);
    Camera {
        position: [pos.x, pos.y, pos.z],
        rotation: crate::math::to_rows(&r),
        ..base.clone()
    }
}

/// A depth camera's faults on a rendered depth image (mm, 0 = no return), seeded: every pixel
/// with a return is dropped (set to 0) with probability `dropout`, else replaced with
/// probability `outliers` by a depth uniform within 5 cm of the image's returns (a flying
/// pixel), else perturbed by Gaussian noise of `sigma_mm`.
pub fn degrade(depth: &mut [u16], sigma_mm: f64, outliers: f64, dropout: f64, seed: u64) {
    use rand::{RngExt, SeedableRng};
    use rand_distr::{Distribution, Normal};
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let (lo, hi) = depth
        .iter()
        .filter(|&&d| d > 0)
        .fold((u16::MAX, 0u16), |(a, b), &d| (a.min(d), b.max(d)));
    if hi == 0 {
        return;
    }
    let noise = Normal::new(0.0, sigma_mm.max(0.0)).expect("finite σ");
    for d in depth.iter_mut().filter(|d| **d > 0) {
        let r: f64 = rng.random();
        let z = if r < dropout {
            0.0
        } else if r < dropout + outliers {
            rng.random_range((lo as f64 - 50.0).max(1.0)..hi as f64 + 50.0)
        } else {
            *d as f64 + noise.sample(&mut rng)
        };
        *d = z.round().clamp(0.0, 65535.0) as u16;
    }
}

/// A structured-light camera's depth faults (scene generation's sensor-noise variant,
/// [`SensorNoise::apply`]): Gaussian noise whose σ grows with the square of the range,
/// σ(z) = `sigma_mm` · (z / `reference_m`)², and pixels at depth edges (a 4-neighbour's depth
/// differs by more than `edge_step_mm`, or has no return) dropped with probability
/// `edge_dropout`, as such cameras lose the pixels their projector or camera sees at a grazing
/// angle or in shadow.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct SensorNoise {
    pub sigma_mm: f64,
    pub reference_m: f64,
    pub edge_step_mm: f64,
    pub edge_dropout: f64,
}

impl Default for SensorNoise {
    fn default() -> Self {
        SensorNoise {
            sigma_mm: 1.0,
            reference_m: 0.8,
            edge_step_mm: 10.0,
            edge_dropout: 0.5,
        }
    }
}

impl SensorNoise {
    /// Degrade a `w × h` depth image (mm, 0 = no return) in place, seeded; edges are found on
    /// the clean image, so the result depends only on it and the seed.
    pub fn apply(&self, depth: &mut [u16], w: usize, h: usize, seed: u64) {
        use rand::{RngExt, SeedableRng};
        use rand_distr::{Distribution, StandardNormal};
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let clean = depth.to_vec();
        let mut edge = vec![false; w * h];
        for_each_neighbour_pair(w, h, |a, b| {
            let (da, db) = (clean[a], clean[b]);
            if (da == 0) != (db == 0) || (da as f64 - db as f64).abs() > self.edge_step_mm {
                edge[a] = true;
                edge[b] = true;
            }
        });
        for (i, d) in depth.iter_mut().enumerate() {
            if *d == 0 {
                continue;
            }
            // two draws per pixel with a return, whatever happens to it
            let drop: f64 = rng.random();
            let n: f64 = StandardNormal.sample(&mut rng);
            if edge[i] && drop < self.edge_dropout {
                *d = 0;
                continue;
            }
            let z = *d as f64;
            let sigma = self.sigma_mm * (z / 1000.0 / self.reference_m).powi(2);
            *d = (z + sigma * n).round().clamp(1.0, 65535.0) as u16;
        }
    }
}

/// Settings of a one-view capture ([`write_capture`], `dexgrasp objects render`).
#[derive(Debug, Clone, PartialEq)]
pub struct CaptureParams {
    /// Camera distance from the object's bounding-box centre (m).
    pub distance: f64,
    /// Azimuth about +z from +x and elevation above the xy plane (degrees).
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    /// Image size and focal length (pixels).
    pub width: u32,
    pub height: u32,
    pub focal: f64,
    /// [`degrade`]'s σ (mm), flying-pixel and dropout shares, and seed.
    pub noise_mm: f64,
    pub outliers: f64,
    pub dropout: f64,
    pub seed: u64,
    /// Also write the view as a labelled cloud `view.ply` (object frame, camera-facing
    /// normals, each point labelled with the part of the nearest mesh surface) + sidecar.
    pub cloud: bool,
}

/// A one-view capture of an object ([`capture`]): the depth image a camera would give, the
/// object's pixels, and the camera's intrinsics and pose (camera → object frame).
#[derive(Debug, Clone)]
pub struct Capture {
    /// Depth (mm, 0 = no return), row-major, after [`degrade`].
    pub depth: Vec<u16>,
    /// The object's pixels before dropout.
    pub mask: Vec<bool>,
    /// OpenCV intrinsics: the renderer's rays pass through pixel centres at u + 0.5, OpenCV
    /// puts pixel centres at integer coordinates, so its principal point is half a pixel less.
    pub intrinsics: crate::object::depth::Intrinsics,
    pub pose: crate::object::depth::CameraPose,
}

impl CaptureParams {
    /// The settings' ranges: distance and focal positive, the image 1–4096 px, angles
    /// finite, noise ≥ 0, outlier and dropout shares in [0, 1] and together at most 1.
    pub fn validate(&self) -> Result<()> {
        let p = self;
        let ok = p.distance.is_finite()
            && p.distance > 0.0
            && (1..=4096).contains(&p.width)
            && (1..=4096).contains(&p.height)
            && p.focal.is_finite()
            && p.focal > 0.0
            && [p.azimuth_deg, p.elevation_deg, p.noise_mm]
                .iter()
                .all(|x| x.is_finite())
            && p.noise_mm >= 0.0
            && (0.0..=1.0).contains(&p.outliers)
            && (0.0..=1.0).contains(&p.dropout)
            && p.outliers + p.dropout <= 1.0;
        match ok {
            true => Ok(()),
            false => Err(Error::Config(
                "capture: distance and focal must be positive, the size 1–4096 px, noise ≥ 0, outlier and dropout shares in [0, 1]"
                    .into(),
            )),
        }
    }
}

impl Capture {
    /// The view's points in the object frame, as a depth camera's cloud of the capture's
    /// files gives them ([`crate::object::depth::depth_cloud`] with the mask and pose), and
    /// the camera's position.
    pub fn points(&self) -> (Vec<V3>, V3) {
        let r = crate::math::from_rows(&self.pose.rotation);
        let t = V3::from(self.pose.translation);
        let pts = crate::object::depth::backproject(&self.depth, &self.mask, &self.intrinsics, &r, &t);
        (pts, t)
    }
}

/// Render one view of `obj` ([`look_at_camera`], [`render_object`], [`degrade`]); an error
/// when the settings are out of range or the object is not in view.
pub fn capture(obj: &Object, p: &CaptureParams) -> Result<Capture> {
    use crate::object::depth::{CameraPose, Intrinsics};
    p.validate()?;
    let base = Camera {
        width: p.width,
        height: p.height,
        fx: p.focal,
        fy: p.focal,
        cx: p.width as f64 / 2.0,
        cy: p.height as f64 / 2.0,
        ..Default::default()
    };
    let cam = look_at_camera(
        obj,
        p.distance,
        p.azimuth_deg.to_radians(),
        p.elevation_deg.to_radians(),
        &base,
    );
    let clean = render_object(&cam, obj);
    if clean.iter().all(|&d| d == 0) {
        return Err(Error::Config("capture: the object is not in view of the camera".into()));
    }
    let mut depth = clean.clone();
    degrade(&mut depth, p.noise_mm, p.outliers, p.dropout, p.seed);
    Ok(Capture {
        depth,
        mask: clean.iter().map(|&d| d > 0).collect(),
        intrinsics: Intrinsics {
            width: p.width,
            height: p.height,
            fx: p.focal,
            fy: p.focal,
            cx: base.cx - 0.5,
            cy: base.cy - 0.5,
            depth_scale: 0.001,
        },
        pose: CameraPose {
            translation: cam.position,
            rotation: cam.rotation,
        },
    })
}

/// Render one view of `obj` ([`capture`]) and write it into `out` as a depth camera would:
/// `depth.png` (16-bit, mm), `mask.png` (the object's pixels before dropout),
/// `intrinsics.json` (OpenCV, [`Capture::intrinsics`]) and `camera_pose.json` (camera →
/// object frame), each atomically; with `cloud`, also `view.ply` (+ `view.parts.json`) and
/// the camera sidecar `view.camera.json` ([`crate::object::sidecar_path`]). Returns the
/// pixels with a depth.
pub fn write_capture(obj: &Object, p: &CaptureParams, out: &Path) -> Result<usize> {
    use crate::object::depth::DepthInput;
    let c = capture(obj, p)?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    write_png16(&out.join("depth.png"), p.width, p.height, &c.depth)?;
    write_mask(&out.join("mask.png"), p.width, p.height, &c.mask)?;
    let k_json = serde_json::to_string_pretty(&c.intrinsics).map_err(|e| Error::Config(e.to_string()))?;
    let pose_json = serde_json::to_string_pretty(&c.pose).map_err(|e| Error::Config(e.to_string()))?;
    crate::output::write_atomic(&out.join("intrinsics.json"), k_json.as_bytes())?;
    crate::output::write_atomic(&out.join("camera_pose.json"), pose_json.as_bytes())?;
    if p.cloud {
        let input = DepthInput {
            depth: out.join("depth.png"),
            intrinsics: out.join("intrinsics.json"),
            mask: Some(out.join("mask.png")),
            mask_id: None,
            camera_pose: Some(out.join("camera_pose.json")),
        };
        let (raw, _) = crate::object::depth::depth_cloud(&input)?;
        let labels: Vec<i64> = raw.points.iter().map(|q| obj.closest(q).part as i64).collect();
        let view = out.join("view.ply");
        crate::object::write_labelled_cloud(&obj.parts, &view, &raw.points, raw.normals.as_deref(), &labels)?;
        // the camera beside the cloud: loading it models the unseen side (object::unseen)
        let side = crate::object::sidecar_path(&view, crate::object::CAMERA_SIDECAR);
        crate::output::write_atomic(&side, pose_json.as_bytes())?;
    }
    Ok(c.depth.iter().filter(|&&d| d > 0).count())
}

/// Call `f(i, j)` for every pair of 4-neighbour pixels of a row-major `w × h` image, each
/// pair once (right and lower neighbour of every pixel), in row order.
pub fn for_each_neighbour_pair(w: usize, h: usize, mut f: impl FnMut(usize, usize)) {
    for v in 0..h {
        for u in 0..w {
            let i = v * w + u;
            if u + 1 < w {
                f(i, i + 1);
            }
            if v + 1 < h {
                f(i, i + w);
            }
        }
    }
}

/// Pixels of a grey image.
/// Encode a grey PNG ([`crate::object::depth::encode_grey`]).
fn encode(w: u32, h: u32, data: Grey) -> Result<Vec<u8>> {
    crate::object::depth::encode_grey(w, h, data).map_err(|e| Error::Scene(format!("png: {e}")))
}

/// Write a 16-bit grey PNG atomically.
pub fn write_png16(path: &Path, w: u32, h: u32, data: &[u16]) -> Result<()> {
    crate::output::write_atomic(path, &encode(w, h, Grey::Sixteen(data))?)
}

/// Write an 8-bit mask PNG (255 = set) atomically.
pub fn write_mask(path: &Path, w: u32, h: u32, mask: &[bool]) -> Result<()> {
    let d: Vec<u8> = mask.iter().map(|&m| if m { 255 } else { 0 }).collect();
    crate::output::write_atomic(path, &encode(w, h, Grey::Eight(&d))?)
}

/// Read a 16-bit grey PNG: (width, height, values) ([`crate::object::depth::read_png_grey`]
/// with the bit depth checked).
pub fn read_png16(path: &Path) -> Result<(u32, u32, Vec<u16>)> {
    let (w, h, v, bits) = crate::object::depth::read_png_grey(path)?;
    if bits != 16 {
        return Err(Error::malformed(
            "16-bit PNG",
            path,
            format!("expected 16-bit greyscale, found {bits}-bit"),
        ));
    }
    Ok((w, h, v))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::M3;
    use crate::object::procedural::cuboid;
    use std::path::Path;

    fn cube_object(half: f64) -> Object {
        let m = cuboid(V3::zeros(), V3::repeat(half));
        Object::from_part_meshes("box", Path::new("<box>"), [("body", &m)]).unwrap()
    }

    /// A capture kept in memory ([`capture`], [`Object::from_view`]) is the object that the
    /// capture's files load as (`view.ply` with its camera sidecar), up to the files' decimals.
    #[test]
    fn a_view_in_memory_loads_as_its_files_do() {
        let obj = crate::object::procedural::demo_object().unwrap();
        let p = CaptureParams {
            distance: 0.45,
            azimuth_deg: 40.0,
            elevation_deg: 35.0,
            width: 160,
            height: 120,
            focal: 150.0,
            noise_mm: 1.0,
            outliers: 0.02,
            dropout: 0.01,
            seed: 3,
            cloud: true,
        };
        let dir = std::env::temp_dir().join(format!("dexgrasp-view-{}", std::process::id()));
        write_capture(&obj, &p, &dir).unwrap();
        let from_files = Object::load(&dir.join("view.ply"), 1.0).unwrap();
        let c = capture(&obj, &p).unwrap();
        let (pts, camera) = c.points();
        let labels: Vec<usize> = pts.iter().map(|q| obj.closest(q).part).collect();
        let unseen = crate::object::unseen::Unseen::Mirror;
        let mem = Object::from_view(Path::new("<view>"), "view", pts, &labels, &obj.parts, camera, unseen).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        assert_eq!(mem.parts, from_files.parts);
        assert_eq!(mem.samples.len(), from_files.samples.len());
        let (a, b) = (mem.unseen.as_ref().unwrap(), from_files.unseen.as_ref().unwrap());
        assert_eq!((a.observed, a.added), (b.observed, b.added));
        for (x, y) in mem.samples.iter().zip(&from_files.samples) {
            assert!((x.0 - y.0).norm() < 1e-4, "{:?} vs {:?}", x.0, y.0);
            assert_eq!(x.2, y.2);
        }
    }

    #[test]
    fn sensor_noise_grows_with_range_and_drops_edge_pixels_only() {
        // left half at 0.4 m, right half at 0.8 m, a no-return column in the middle
        let (w, h) = (40usize, 400usize);
        let clean: Vec<u16> = (0..w * h)
            .map(|i| match i % w {
                20 => 0,
                x if x < 20 => 400,
                _ => 800,
            })
            .collect();
        let n = SensorNoise::default();
        let mut a = clean.clone();
        n.apply(&mut a, w, h, 7);
        let mut b = clean.clone();
        n.apply(&mut b, w, h, 7);
        assert_eq!(a, b, "seeded");
        let std = |lo: usize, hi: usize, z: f64| {
            let v: Vec<f64> = (0..w * h)
                .filter(|i| (lo..hi).contains(&(i % w)) && a[*i] > 0)
                .map(|i| a[i] as f64 - z)
                .collect();
            (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
        };
        // σ(0.4 m) = 0.25 mm (rounding to whole mm adds ~0.29), σ(0.8 m) = 1 mm
        let (near, far) = (std(2, 17, 400.0), std(23, 38, 800.0));
        assert!(far > 0.9 && far < 1.2, "{far}");
        assert!(near < 0.6, "{near}");
        // drops only beside the no-return column (its edges), about half of them
        let dropped: Vec<usize> = (0..w * h).filter(|&i| clean[i] > 0 && a[i] == 0).collect();
        assert!(dropped.iter().all(|&i| matches!(i % w, 19 | 21)), "{dropped:?}");
        let share = dropped.len() as f64 / (2 * h) as f64;
        assert!((share - 0.5).abs() < 0.1, "{share}");
    }

    /// The rasterized render is the ray-cast one: a mug (handle, thin walls) leaning on a
    /// turned box, both over the bin floor, from the default camera.
    #[test]
    fn the_rasterized_render_is_the_ray_cast_one() {
        let mug = crate::object::procedural::demo_object().unwrap();
        let bx = cube_object(0.04);
        let cam = Camera::default();
        let tilt = crate::math::axis_angle(&V3::new(1.0, 0.3, 0.0).normalize(), 0.5);
        let turn = crate::math::axis_angle(&V3::z(), 0.7);
        let placed = [
            Placed {
                id: 3,
                object: &bx,
                pose: ScenePose::new(&turn, &V3::new(0.02, -0.01, 0.04)),
            },
            Placed {
                id: 5,
                object: &mug,
                pose: ScenePose::new(&tilt, &V3::new(-0.03, 0.02, 0.09)),
            },
        ];
        let (a, b) = (
            render(&cam, &Bin::default(), &placed),
            render_raster(&cam, &Bin::default(), &placed),
        );
        let n = a.depth_mm.len();
        let depth_off = (0..n).filter(|&i| a.depth_mm[i].abs_diff(b.depth_mm[i]) > 1).count();
        let inst_off = (0..n).filter(|&i| a.instances[i] != b.instances[i]).count();
        assert!(depth_off <= 2 && inst_off <= 2, "{depth_off} {inst_off}");
        assert!(a.visible_px.iter().all(|&x| x > 1000), "{:?}", a.visible_px);
        for k in 0..2 {
            let off = (0..n).filter(|&i| a.amodal[k][i] != b.amodal[k][i]).count();
            assert!(off <= 2, "object {k}: {off} pixels differ");
            for j in 0..2 {
                assert!(a.cover[k][j].abs_diff(b.cover[k][j]) <= 2);
                assert!(a.direct[k][j].abs_diff(b.direct[k][j]) <= 2);
            }
        }
        // the mug covers part of the box, so the pair counts are not trivially zero
        assert!(a.cover[1][0] > 100, "{}", a.cover[1][0]);
    }

    #[test]
    fn stacked_boxes_render_with_exact_depth_and_cover() {
        // a 10 cm box on the floor, a 4 cm box on its top centre
        let big = cube_object(0.05);
        let small = cube_object(0.02);
        let cam = Camera::default();
        let placed = [
            Placed {
                id: 1,
                object: &big,
                pose: ScenePose::new(&M3::identity(), &V3::new(0.0, 0.0, 0.05)),
            },
            Placed {
                id: 2,
                object: &small,
                pose: ScenePose::new(&M3::identity(), &V3::new(0.0, 0.0, 0.12)),
            },
        ];
        let r = render(&cam, &Bin::default(), &placed);
        let px = |u: u32, v: u32| (v * cam.width + u) as usize;
        // centre pixel sees the small box's top at 0.8 − 0.14 m
        assert_eq!(r.instances[px(160, 120)], 2);
        assert!((r.depth_mm[px(160, 120)] as i32 - 660).abs() <= 1);
        // the big box top at 0.7 m a little off centre, the floor at 0.8 m in a corner
        assert_eq!(r.instances[px(160 + 20, 120)], 1);
        assert!((r.depth_mm[px(180, 120)] as i32 - 700).abs() <= 1);
        assert_eq!(r.instances[px(5, 5)], 0);
        // silhouette areas: top faces seen at 600 px focal length (side faces seen too in
        // perspective make them slightly larger)
        let small_top = (0.04 * 600.0 / 0.66f64).powi(2);
        let big_top = (0.1 * 600.0 / 0.7f64).powi(2);
        assert!(
            (r.visible_px[1] as f64 - small_top).abs() < 0.1 * small_top,
            "{}",
            r.visible_px[1]
        );
        assert!((r.amodal_px[0] as f64) > big_top * 0.95);
        // the small box lies directly over the big one on exactly its visible pixels
        assert_eq!(r.cover[1][0], r.amodal_px[1]);
        assert_eq!(r.direct[1][0], r.amodal_px[1]);
        assert_eq!(r.front[1][0], r.visible_px[1]);
        assert_eq!(r.cover[0][1], 0);
        assert!((r.cover_ratio(1, 0) - r.amodal_px[1] as f64 / r.amodal_px[0] as f64).abs() < 1e-12);
        // PNG round trip of the depth image
        let dir = std::env::temp_dir().join(format!("dexgrasp_render_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("depth.png");
        write_png16(&f, r.width, r.height, &r.depth_mm).unwrap();
        let (w, h, d) = read_png16(&f).unwrap();
        assert_eq!((w, h), (cam.width, cam.height));
        assert_eq!(d, r.depth_mm);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
