//! Scene generation: objects dropped into a bin with rapier3d until they settle, rendered
//! by ray casting, with the ground truth written beside the images.
//!
//! **Drop**: objects are drawn from a set file (uniformly, with replacement), each gets a
//! uniformly random orientation and a random x, y over the central `spawn_spread` share of
//! the bin, and enters at
//! `spawn_height` every `spawn_interval` s; after the last one the world runs until every
//! body moves slower than 5 mm/s and 0.05 rad/s, or `max_settle` s. Colliders: the object's
//! V-HACD convex decomposition (as in the physics validation), density 500 kg/m³,
//! friction 0.5, CCD on. Objects that leave the bin are dropped from the scene.
//!
//! **Ground truth** (`gt.json`), from one ray-cast render with every object's hits:
//! - `occlusion`: for every ordered pair with any overlap, the share of the occluded
//!   object's amodal mask that the other covers (both hit, the other nearer the camera);
//! - `supports`: pairs whose convex pieces touch (gap ≤ 2 mm) with a contact normal within
//!   60° of vertical, upper object first;
//! - `edges`: a → b when a lies *directly* over b — a is the next object in front of b on
//!   the ray, nothing between — over at least `min_ratio` (5 %) and `min_pixels` (20 px)
//!   of b's amodal mask, and the two visible masks meet (at least `min_adjacent` = 3
//!   neighbouring pixel pairs). This is the per-view relation of MetaGraspNet (masks that
//!   share a boundary, the parent nearer the camera) with the occlusion measured in 3D:
//!   layering this view shows. An object three layers up reaches b through the layers
//!   between; an overlap hidden under a third object shows once that object is gone (the
//!   execution re-plans after every removal). Cycles broken as in [`crate::plan::graph`];
//! - `queries`: every object with at least `min_visible_px` (30) visible pixels, with its
//!   `occlusion_paths`, `top_objects`, `k_min` and difficulty.
//!
//! **Resuming** ([`generate_or_resume`]): each scene folder ends with `generation.json`, the
//! key of what made it — the program version, the settings, the seed, the scene number and
//! the bytes of every object file of the set ([`run_key`]). A folder whose key matches is
//! kept; one without the file (a write cut short) is generated again; one with another key
//! is an error, so that a changed set, seed or setting never mixes with older scenes.
use crate::error::{Error, Result};
use crate::eval::set::{FNV_OFFSET, fnv1a, read_set};
use crate::math::{M3, V3, exp_so3, log_so3};
use crate::plan::graph::{Edge, Graph, Query};
use crate::plan::render::{Placed, Render, render, write_mask, write_png16};
use crate::plan::scene::{Bin, Camera, SCENE_SCHEMA, Scene, SceneImages, SceneObject, ScenePose, relative_path};
use crate::plan::world::{Model, ModelCache};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;

/// Thresholds of the ground truth (see the module docs).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct GtParams {
    pub min_ratio: f64,
    /// Smallest number of 4-neighbour pixel pairs where the two visible masks meet.
    pub min_adjacent: usize,
    pub min_pixels: usize,
    pub min_visible_px: usize,
    /// Largest gap (m) of a support contact.
    pub support_gap: f64,
    /// Smallest |n_z| of a support contact normal.
    pub support_normal_z: f64,
}

impl Default for GtParams {
    fn default() -> Self {
        GtParams {
            min_ratio: 0.05,
            min_adjacent: 3,
            min_pixels: 20,
            min_visible_px: 30,
            support_gap: 0.002,
            support_normal_z: 0.5,
        }
    }
}

/// Generation settings.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct GenParams {
    pub bin: Bin,
    pub camera: Camera,
    /// Objects per scene, inclusive range.
    pub count: (usize, usize),
    /// Height (m) at which objects enter.
    pub spawn_height: f64,
    /// Objects enter over the central `spawn_spread` share of the bin (each axis); smaller
    /// values pile them higher.
    pub spawn_spread: f64,
    /// Time (s) between two objects.
    pub spawn_interval: f64,
    /// Longest settling time after the last object (s).
    pub max_settle: f64,
    pub dt: f64,
    pub friction: f64,
    pub gt: GtParams,
}

impl Default for GenParams {
    fn default() -> Self {
        GenParams {
            bin: Bin::default(),
            camera: Camera::default(),
            count: (8, 20),
            spawn_height: 0.3,
            spawn_spread: 0.6,
            spawn_interval: 0.25,
            max_settle: 4.0,
            dt: 1.0 / 120.0,
            friction: 0.5,
            gt: GtParams::default(),
        }
    }
}

/// A support contact: `upper` rests on `lower` at `point` (world, m).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Support {
    pub upper: u16,
    pub lower: u16,
    pub point: [f64; 3],
}

/// Occlusion share of one ordered pair.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Occlusion {
    pub occluder: u16,
    pub occluded: u16,
    /// Share of the occluded object's amodal mask the occluder covers (anywhere in front).
    pub ratio: f64,
    pub pixels: usize,
    /// Share where the occluder lies directly over the occluded object (the next object in
    /// front of it on the ray: the edge relation).
    pub direct_ratio: f64,
    /// Share where the camera sees the occluder lying over the occluded object (the occluder
    /// is the visible surface and the occluded object the next one behind it).
    pub front_ratio: f64,
}

/// Per-object image statistics.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObjectStats {
    pub id: u16,
    pub amodal_px: usize,
    pub visible_px: usize,
    /// visible / amodal (0 when not in view at all).
    pub visible_ratio: f64,
}

/// `gt.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GroundTruth {
    pub thresholds: GtParams,
    pub objects: Vec<ObjectStats>,
    pub occlusion: Vec<Occlusion>,
    pub supports: Vec<Support>,
    pub graph: Graph,
    pub queries: Vec<Query>,
}

/// Pixel pairs (4-neighbours) where the visible masks of two objects meet, per unordered
/// pair of object indices (smaller first).
pub fn adjacency(r: &Render) -> std::collections::BTreeMap<(usize, usize), usize> {
    let (w, h) = (r.width as usize, r.height as usize);
    let index: std::collections::BTreeMap<u16, usize> = r.ids.iter().enumerate().map(|(i, &id)| (id, i)).collect();
    let mut out = std::collections::BTreeMap::new();
    let add = |x: usize, y: usize| {
        let (a, b) = (r.instances[x], r.instances[y]);
        if a != b
            && a != 0
            && b != 0
            && let (Some(&i), Some(&j)) = (index.get(&a), index.get(&b))
        {
            *out.entry((i.min(j), i.max(j))).or_insert(0) += 1;
        }
    };
    crate::plan::render::for_each_neighbour_pair(w, h, add);
    out
}

/// The graph the camera's full 3D render implies (the oracle and the ground truth).
pub fn graph_from_render(r: &Render, p: &GtParams) -> Graph {
    let n = r.ids.len();
    let adj = adjacency(r);
    let mut edges = Vec::new();
    for a in 0..n {
        for b in 0..n {
            if a == b || r.direct[a][b] < p.min_pixels.max(1) {
                continue;
            }
            if adj.get(&(a.min(b), a.max(b))).copied().unwrap_or(0) < p.min_adjacent {
                continue;
            }
            let ratio = r.direct_ratio(a, b);
            if ratio >= p.min_ratio {
                let c = r.direct_uv[a][b];
                let k = r.direct[a][b] as f64;
                let px = [(c[0] as f64 / k) as u32, (c[1] as f64 / k) as u32];
                edges.push(Edge::new(r.ids[a], r.ids[b], ratio, Some(px)));
            }
        }
    }
    let mut g = Graph {
        nodes: r.ids.clone(),
        edges,
    };
    g.break_cycles();
    g
}

/// Ground truth of a rendered scene.
pub fn ground_truth(r: &Render, supports: Vec<Support>, p: &GtParams) -> GroundTruth {
    let n = r.ids.len();
    let objects = (0..n)
        .map(|i| ObjectStats {
            id: r.ids[i],
            amodal_px: r.amodal_px[i],
            visible_px: r.visible_px[i],
            visible_ratio: if r.amodal_px[i] > 0 {
                r.visible_px[i] as f64 / r.amodal_px[i] as f64
            } else {
                0.0
            },
        })
        .collect();
    let mut occlusion = Vec::new();
    for a in 0..n {
        for b in 0..n {
            if a != b && r.cover[a][b] > 0 {
                occlusion.push(Occlusion {
                    occluder: r.ids[a],
                    occluded: r.ids[b],
                    ratio: r.cover_ratio(a, b),
                    pixels: r.cover[a][b],
                    direct_ratio: r.direct_ratio(a, b),
                    front_ratio: r.front_ratio(a, b),
                });
            }
        }
    }
    let graph = graph_from_render(r, p);
    let queries = (0..n)
        .filter(|&i| r.visible_px[i] >= p.min_visible_px)
        .map(|i| graph.query(r.ids[i]))
        .collect();
    GroundTruth {
        thresholds: p.clone(),
        objects,
        occlusion,
        supports,
        graph,
        queries,
    }
}

fn pv(v: &V3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// Pose of a rapier body as a [`ScenePose`].
pub fn body_pose(b: &RigidBody) -> ScenePose {
    let p = b.position();
    let w = p.rotation.to_scaled_axis();
    let t = p.translation;
    ScenePose::new(&exp_so3(&V3::new(w.x, w.y, w.z)), &V3::new(t.x, t.y, t.z))
}

/// A rapier pose from a [`ScenePose`].
pub fn rapier_pose(p: &ScenePose) -> Pose {
    Pose::new(pv(&p.t()), pv(&log_so3(&p.r())))
}

/// Insert the bin's boxes as fixed colliders.
pub fn insert_bin(world: &mut PhysicsWorld, bin: &Bin, friction: f64) {
    for (c, h) in bin.boxes() {
        world.insert_collider(
            ColliderBuilder::cuboid(h.x, h.y, h.z)
                .translation(pv(&c))
                .friction(friction),
            None,
        );
    }
}

/// Uniformly random rotation (Shoemake's quaternion method).
pub fn random_rotation(rng: &mut StdRng) -> M3 {
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    ));
    *q.to_rotation_matrix().matrix()
}

/// Run a world until its dynamic bodies rest (linear < 5 mm/s, angular < 0.05 rad/s) or
/// `max_s` seconds passed.
pub fn settle(world: &mut PhysicsWorld, max_s: f64) {
    let steps = (max_s / world.integration_parameters.dt).ceil() as usize;
    for k in 0..steps {
        world.step();
        if k % 30 == 29 {
            let moving = world
                .bodies
                .iter()
                .filter(|(_, b)| b.is_dynamic())
                .any(|(_, b)| b.linvel().length() > 0.005 || b.angvel().length() > 0.05);
            if !moving {
                break;
            }
        }
    }
}

/// Pairs of objects in support contact (upper first), from their convex pieces.
pub fn supports(shapes: &[(u16, &SharedShape, ScenePose)], p: &GtParams) -> Vec<Support> {
    let mut out = Vec::new();
    let pieces = |s: &SharedShape| -> Vec<(Pose, SharedShape)> {
        match s.as_compound() {
            Some(c) => c.shapes().to_vec(),
            None => vec![(Pose::identity(), s.clone())],
        }
    };
    for i in 0..shapes.len() {
        for j in i + 1..shapes.len() {
            let (pi, pj) = (rapier_pose(&shapes[i].2), rapier_pose(&shapes[j].2));
            let (ai, aj) = (shapes[i].1.compute_aabb(&pi), shapes[j].1.compute_aabb(&pj));
            if !ai.loosened(p.support_gap).intersects(&aj) {
                continue;
            }
            let mut best: Option<(f64, Vector, Vector)> = None;
            for (li, si) in pieces(shapes[i].1) {
                for (lj, sj) in pieces(shapes[j].1) {
                    let (wi, wj) = (pi * li, pj * lj);
                    if let Ok(Some(c)) = parry3d_f64::query::contact(&wi, si.as_ref(), &wj, sj.as_ref(), p.support_gap)
                        && c.normal1.z.abs() >= p.support_normal_z
                        && best.as_ref().is_none_or(|b| c.dist < b.0)
                    {
                        best = Some((c.dist, c.normal1, (c.point1 + c.point2) / 2.0));
                    }
                }
            }
            if let Some((_, n, pt)) = best {
                // normal1 points from i toward j: downward means i sits on j
                let (upper, lower) = if n.z < 0.0 {
                    (shapes[i].0, shapes[j].0)
                } else {
                    (shapes[j].0, shapes[i].0)
                };
                out.push(Support {
                    upper,
                    lower,
                    point: [pt.x, pt.y, pt.z],
                });
            }
        }
    }
    out
}

/// One object a scene may hold: the loaded model with its rigid body ([`Model`]).
pub type SceneSource = Arc<Model>;

/// Load the objects of a set file (parts are ignored: scenes use whole objects).
pub fn load_sources(set: &Path, cache: &ModelCache) -> Result<Vec<SceneSource>> {
    read_set(set)?.iter().map(|e| cache.get(&e.path)).collect()
}

/// Object name for a scene: the file stem (folders: the folder name).
pub fn display_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "object".into())
}

/// A generated scene before it is written.
pub struct Generated {
    pub scene: Scene,
    pub render: Render,
    pub gt: GroundTruth,
}

/// Drop `count` objects chosen from `sources` (seeded) and settle them. Returns the
/// objects still in the bin with their poses, in id order.
pub fn drop_objects(sources: &[SceneSource], p: &GenParams, seed: u64) -> Result<Vec<(usize, ScenePose)>> {
    if sources.is_empty() {
        return Err(Error::Scene("no objects to drop".into()));
    }
    let mut rng = StdRng::seed_from_u64(seed);
    let (lo, hi) = p.count;
    let count = if hi > lo { rng.random_range(lo..=hi) } else { lo };
    let mut world = PhysicsWorld::new();
    world.integration_parameters.dt = p.dt;
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    insert_bin(&mut world, &p.bin, p.friction);
    let mut bodies = Vec::new();
    let steps_between = (p.spawn_interval / p.dt).round().max(1.0) as usize;
    for _ in 0..count {
        let k = rng.random_range(0..sources.len());
        let s = &sources[k];
        let r = random_rotation(&mut rng);
        // object centre over a random point of the bin, shrunk by a margin
        let c = (s.object.bbox.0 + s.object.bbox.1) / 2.0;
        let (mx, my) = (
            (p.bin.inner[0] * p.spawn_spread / 2.0).max(1e-6),
            (p.bin.inner[1] * p.spawn_spread / 2.0).max(1e-6),
        );
        let target = V3::new(rng.random_range(-mx..mx), rng.random_range(-my..my), p.spawn_height);
        let t = target - r * c;
        let pose = ScenePose::new(&r, &t);
        let (h, _) = world.insert(
            RigidBodyBuilder::dynamic().pose(rapier_pose(&pose)).ccd_enabled(true),
            ColliderBuilder::new(s.body.shape.clone())
                .mass(s.body.mass)
                .friction(p.friction),
        );
        bodies.push((k, h));
        for _ in 0..steps_between {
            world.step();
        }
    }
    settle(&mut world, p.max_settle);
    let (hx, hy) = (p.bin.inner[0] / 2.0 + 0.005, p.bin.inner[1] / 2.0 + 0.005);
    let mut out = Vec::new();
    for (k, h) in bodies {
        let pose = body_pose(&world.bodies[h]);
        let com = world.bodies[h].center_of_mass();
        let inside = com.x.abs() < hx && com.y.abs() < hy && com.z > -0.01 && com.z < p.bin.height + 0.3;
        if inside && pose.translation.iter().all(|x| x.is_finite()) {
            out.push((k, pose));
        }
    }
    Ok(out)
}

/// Build the scene record, render it, compute the ground truth.
pub fn assemble(
    sources: &[SceneSource],
    placed: &[(usize, ScenePose)],
    p: &GenParams,
    out_dir: &Path,
) -> Result<Generated> {
    // the folder must exist for the object paths to be written relative to it
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let objects: Vec<SceneObject> = placed
        .iter()
        .enumerate()
        .map(|(i, (k, pose))| SceneObject {
            id: i as u16 + 1,
            name: display_name(&sources[*k].path),
            path: relative_path(out_dir, &sources[*k].path),
            pose: *pose,
        })
        .collect();
    let scene = Scene {
        schema: SCENE_SCHEMA.into(),
        bin: p.bin.clone(),
        camera: p.camera.clone(),
        objects,
        images: SceneImages::default(),
    };
    let pl: Vec<Placed> = placed
        .iter()
        .enumerate()
        .map(|(i, (k, pose))| Placed {
            id: i as u16 + 1,
            object: &sources[*k].object,
            pose: *pose,
        })
        .collect();
    let r = render(&p.camera, &p.bin, &pl);
    let shapes: Vec<(u16, &SharedShape, ScenePose)> = placed
        .iter()
        .enumerate()
        .map(|(i, (k, pose))| (i as u16 + 1, &sources[*k].body.shape, *pose))
        .collect();
    let sup = supports(&shapes, &p.gt);
    let gt = ground_truth(&r, sup, &p.gt);
    Ok(Generated { scene, render: r, gt })
}

/// Write a scene folder: `scene.json`, `depth.png`, `instances.png`, `amodal/<id>.png`,
/// `gt.json` (each file written atomically).
pub fn write_scene(dir: &Path, g: &Generated) -> Result<()> {
    std::fs::create_dir_all(dir.join(&g.scene.images.amodal)).map_err(|e| Error::io(dir, e))?;
    let (w, h) = (g.render.width, g.render.height);
    write_png16(&dir.join(&g.scene.images.depth), w, h, &g.render.depth_mm)?;
    write_png16(&dir.join(&g.scene.images.instances), w, h, &g.render.instances)?;
    for (i, id) in g.render.ids.iter().enumerate() {
        write_mask(
            &dir.join(&g.scene.images.amodal).join(format!("{id}.png")),
            w,
            h,
            &g.render.amodal[i],
        )?;
    }
    let js = |v: std::result::Result<String, serde_json::Error>| v.map_err(|e| Error::Scene(format!("json: {e}")));
    crate::output::write_atomic(
        &dir.join("gt.json"),
        js(serde_json::to_string_pretty(&g.gt))?.as_bytes(),
    )?;
    crate::output::write_atomic(
        &dir.join("scene.json"),
        js(serde_json::to_string_pretty(&g.scene))?.as_bytes(),
    )?;
    Ok(())
}

/// The file that records how a scene folder was made (written last).
pub const GENERATION_FILE: &str = "generation.json";

/// `generation.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GenerationRecord {
    /// [`scene_key`] in hex.
    pub key: String,
    pub seed: u64,
    /// The scene number (folder name).
    pub scene: u64,
    /// Program version that wrote it.
    pub version: String,
}

/// The key of a generation run: FNV-1a of the program version, `p` and `seed` as JSON, then
/// the names and bytes of every file of every object of the set file
/// ([`crate::eval::set::SetEntry::content_hash`]).
pub fn run_key(set: &Path, p: &GenParams, seed: u64) -> Result<u64> {
    let text =
        serde_json::to_string(&(env!("CARGO_PKG_VERSION"), p, seed)).map_err(|e| Error::Scene(format!("json: {e}")))?;
    let mut h = fnv1a(FNV_OFFSET, text.as_bytes());
    for e in read_set(set)? {
        h = e.content_hash(h);
    }
    Ok(h)
}

/// The key of scene `id` of a run ([`run_key`]).
pub fn scene_key(run: u64, id: u64) -> String {
    format!("{:016x}", fnv1a(run, &id.to_le_bytes()))
}

/// Scene `id` of a run in `dir`: read back when `dir/generation.json` carries the same key,
/// otherwise dropped (seed [`crate::math::candidate_seed`]`(seed, id)`), rendered and
/// written, `generation.json` last. A folder made with another key is an
/// [`Error::Config`] naming it.
pub fn generate_or_resume(
    sources: &[SceneSource],
    p: &GenParams,
    run: u64,
    seed: u64,
    id: u64,
    dir: &Path,
) -> Result<GroundTruth> {
    let key = scene_key(run, id);
    let rec_path = dir.join(GENERATION_FILE);
    if rec_path.is_file() {
        let text = std::fs::read_to_string(&rec_path).map_err(|e| Error::io(&rec_path, e))?;
        let rec: GenerationRecord = serde_json::from_str(&text)
            .map_err(|e| Error::malformed("scene generation record", &rec_path, e.to_string()))?;
        if rec.key != key {
            return Err(Error::Config(format!(
                "{}: this scene was generated with other settings, seed, objects or program version \
                 (key {}, this run {key}); use another --out or remove the folder",
                dir.display(),
                rec.key
            )));
        }
        return read_gt(dir);
    }
    let placed = drop_objects(sources, p, crate::math::candidate_seed(seed, id as usize))?;
    let g = assemble(sources, &placed, p, dir)?;
    write_scene(dir, &g)?;
    let rec = GenerationRecord {
        key,
        seed,
        scene: id,
        version: env!("CARGO_PKG_VERSION").into(),
    };
    let text = serde_json::to_string_pretty(&rec).map_err(|e| Error::Scene(format!("json: {e}")))?;
    crate::output::write_atomic(&rec_path, text.as_bytes())?;
    Ok(g.gt)
}

/// Read `gt.json` of a scene folder.
pub fn read_gt(dir: &Path) -> Result<GroundTruth> {
    let f = dir.join("gt.json");
    let text = std::fs::read_to_string(&f).map_err(|e| Error::io(&f, e))?;
    serde_json::from_str(&text).map_err(|e| Error::malformed("ground truth", &f, e.to_string()))
}
