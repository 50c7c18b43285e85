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
//! **Ground truth**: [`crate::plan::truth`], written as `gt.json` beside the images.
//!
//! **Resuming** ([`generate_or_resume`]): each scene folder ends with `generation.json`, the
//! key of what made it — the program version, the settings, the seed, the scene number and
//! the bytes of every object file of the set ([`run_key`]). A folder whose key matches is
//! kept; one without the file (a write cut short) is generated again; one with another key
//! is an error, so that a changed set, seed or setting never mixes with older scenes.
use crate::error::{Error, Result};
use crate::eval::set::{FNV_OFFSET, fnv1a, read_set};
use crate::math::V3;
use crate::plan::models::{Model, ModelCache};
use crate::plan::physics::{BinPhysics, body_pose, insert_bin, random_rotation, rapier_pose, settle};
use crate::plan::render::{Placed, Render, SensorNoise, render, write_mask, write_png16};
use crate::plan::scene::{Bin, Camera, SCENE_SCHEMA, Scene, SceneImages, SceneObject, ScenePose, relative_path};
use crate::plan::truth::{GroundTruth, GtParams, ground_truth, supports};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;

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
    /// Time step (s) of the drop ([`BinPhysics::dt`]).
    pub dt: f64,
    /// Friction of every collider ([`BinPhysics::friction`]).
    pub friction: f64,
    pub gt: GtParams,
    /// The sensor-noise variant: the depth image written is degraded like a structured-light
    /// camera's (the ground truth, instance masks and the object poses stay those of the clean
    /// render; the same seed drops the same objects). Left out of the settings' JSON when
    /// absent, so that scenes generated before it existed keep their keys.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensor_noise: Option<SensorNoise>,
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
            dt: BinPhysics::default().dt,
            friction: BinPhysics::default().friction,
            gt: GtParams::default(),
            sensor_noise: None,
        }
    }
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
    let mut g = assemble(sources, &placed, p, dir)?;
    if let Some(n) = &p.sensor_noise {
        let (w, h) = (g.render.width as usize, g.render.height as usize);
        n.apply(
            &mut g.render.depth_mm,
            w,
            h,
            crate::math::candidate_seed(seed ^ NOISE_SEED, id as usize),
        );
    }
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

/// Mixed into a scene's seed for its sensor noise.
const NOISE_SEED: u64 = 0x6e6f_6973_6500;

/// Read `gt.json` of a scene folder.
pub fn read_gt(dir: &Path) -> Result<GroundTruth> {
    let f = dir.join("gt.json");
    let text = std::fs::read_to_string(&f).map_err(|e| Error::io(&f, e))?;
    serde_json::from_str(&text).map_err(|e| Error::malformed("ground truth", &f, e.to_string()))
}
