//! Dataset generation for the learned proposers (`dexgrasp dataset generate`): holding grasps
//! (all three stages) with the part-labelled cloud the models see, over random object
//! rotations and scales as DexGraspNet does.
//!
//! ## Units
//! A set file's objects × `variants`: unit `u` is object `u / variants`, variant
//! `v = u % variants`, with its own seeded draw (SplitMix of the seed and `u`) of a rotation
//! `R` (uniform on SO(3), [`crate::math::uniform_rotation`]) and a scale `s ~ U[0.8, 1.2]`.
//! The object is loaded at scale `s`, the request is the `v`-th of [`requests`], the driver
//! runs with the articulated hold test as acceptance test
//! ([`crate::eval::validate::synthesize_validated`]) until `ceil(per_object / variants)`
//! grasps hold (or the candidate budget is spent), and the holding grasps and the cloud
//! are written rotated by `R` ([`crate::learn::data`] documents the file). Beside the
//! complete cloud a unit holds, by default, the object as one depth camera sees it
//! ([`ViewParams`], [`unit_view`]): the same holding grasps (found on the whole object) with
//! the input a user's one-view cloud gives the models.
//!
//! ## Shards, resuming, manifest
//! `--shard K/N` takes the units with `u % N == K − 1`. Each unit is written atomically as
//! `units/uNNNNN.safetensors` and carries its resume key ([`unit_key`]: the program
//! version, every setting but the shard, the synthesis config, the hand and the bytes of
//! the object's files); a restarted run reuses the units whose file reads back with the same
//! key, so a killed run loses at most the units in flight, and a unit made with another key
//! is an error naming it (a changed setting never mixes with older units). Each shard
//! writes `manifest.json` (one shard) or `manifest.K-of-N.json`: the settings, and per unit
//! its object, request, rotation, scale and counts — nothing of the run's timing, so a
//! dataset generated in shards (on a cluster, `experiments/ray/`) and then completed by a
//! one-shard run over the collected units has the very bytes of a one-process run.
//!
//! ## Held out
//! [`HeldOut`] lists the objects of the held-out set files (every `*_test.txt` beside the
//! set file, plus any given); generation refuses a set that names one of them (by
//! canonical path, also through a cloud's `gt=` mesh).
use crate::config::Config;
use crate::energy::EnergyModel;
use crate::error::{Error, Result};
use crate::eval::set::{FNV_OFFSET, SetEntry, check_shard, fnv1a, in_shard, read_set};
use crate::hand::HandModel;
use crate::learn::data::{Cloud, StagedGrasp, Unit, object_cloud, rotate_cloud, rotate_pose};
use crate::math::candidate_seed;
use crate::math::uniform_rotation;
use crate::object::Object;
use crate::object::parts::{PartRequest, resolve};
use crate::optim::Options;
use crate::sim::hold::{HoldObject, HoldParams};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Manifest format tag.
pub const MANIFEST_FORMAT: &str = "dexgrasp.dataset.manifest/1";

/// Settings of a generation run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GenerateParams {
    /// Holding grasps wanted per object (over all its variants).
    pub per_object: usize,
    /// Rotations / scales (and requests) per object.
    pub variants: usize,
    /// Cloud points per unit.
    pub points: usize,
    pub seed: u64,
    /// Scale range `[lo, hi]` (uniform).
    pub scale: [f64; 2],
    /// This shard, `(k, n)` with 1 ≤ k ≤ n.
    pub shard: (usize, usize),
    /// Candidate budget per unit, × the grasps asked (replaces
    /// `validity.max_candidates_factor`: the hold test rejects most candidates).
    pub candidates_factor: usize,
    /// The hold test the grasps must pass.
    pub hold: HoldParams,
    /// One-view clouds beside the complete one ([`ViewParams`]); `None` (and in manifests
    /// written before views existed): complete clouds only.
    #[serde(default)]
    pub views: Option<ViewParams>,
}

/// How a unit's one-view cloud is made: the object (at the unit's scale, in its file's frame,
/// +z up) is rendered by the planner's ray caster ([`crate::plan::render::capture`]) from a
/// camera `distance` m from its bounding-box centre at a uniform azimuth and an elevation
/// uniform in `elevation_deg`, looking at the centre, with a depth camera's faults
/// ([`crate::plan::render::degrade`]); the view is then loaded as `grasp` loads a cloud with
/// a camera ([`Object::from_view`]: outliers removed, normals facing the camera, the unseen
/// side modelled), each point labelled with the part of the nearest mesh surface, and
/// sampled and rotated as the complete cloud is. A view in which a requested or avoided part
/// labels fewer than `min_part_points` observed points is drawn again, up to `tries` times;
/// after that the unit has no view. Defaults: the held-out one-view benchmark's camera and
/// faults (`experiments/sets/make_partial.sh`: 0.45 m, 320 × 240 px, f = 300 px, σ 1 mm,
/// 2 % flying pixels, 1 % dropped returns), elevations 15–60°.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewParams {
    /// Camera distance from the bounding-box centre (m).
    pub distance: f64,
    /// Elevation range above the xy plane (degrees).
    pub elevation_deg: [f64; 2],
    pub width: u32,
    pub height: u32,
    /// Focal length (pixels).
    pub focal: f64,
    /// Depth noise σ (mm), flying-pixel and dropped-return shares.
    pub noise_mm: f64,
    pub outliers: f64,
    pub dropout: f64,
    /// Camera draws per unit before it goes without a view.
    pub tries: usize,
    /// Observed points each requested and avoided part needs in a view.
    pub min_part_points: usize,
}

impl Default for ViewParams {
    fn default() -> Self {
        ViewParams {
            distance: 0.45,
            elevation_deg: [15.0, 60.0],
            width: 320,
            height: 240,
            focal: 300.0,
            noise_mm: 1.0,
            outliers: 0.02,
            dropout: 0.01,
            tries: 8,
            min_part_points: 20,
        }
    }
}

impl ViewParams {
    /// The capture of one draw: these settings at azimuth `azimuth_deg`, elevation
    /// `elevation_deg` and fault seed `seed`, no files.
    pub fn capture_params(
        &self,
        azimuth_deg: f64,
        elevation_deg: f64,
        seed: u64,
    ) -> crate::plan::render::CaptureParams {
        crate::plan::render::CaptureParams {
            distance: self.distance,
            azimuth_deg,
            elevation_deg,
            width: self.width,
            height: self.height,
            focal: self.focal,
            noise_mm: self.noise_mm,
            outliers: self.outliers,
            dropout: self.dropout,
            seed,
            cloud: false,
        }
    }
}

/// The camera of a unit's view (unit metadata `view`, JSON; object frame before the unit's
/// rotation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewRecord {
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    pub distance: f64,
    /// The draw that was kept (0-based).
    pub draw: usize,
    /// Points observed (after outlier removal) and added by the unseen-side model.
    pub observed: usize,
    pub added: usize,
}

impl Default for GenerateParams {
    fn default() -> Self {
        GenerateParams {
            per_object: 16,
            variants: 4,
            points: 1024,
            seed: 1,
            scale: [0.8, 1.2],
            shard: (1, 1),
            candidates_factor: 12,
            hold: HoldParams::default(),
            views: Some(ViewParams::default()),
        }
    }
}

impl GenerateParams {
    pub fn validate(&self) -> Result<()> {
        check_shard(self.shard)?;
        if self.per_object == 0 || self.variants == 0 || self.points < 16 || self.candidates_factor == 0 {
            return Err(Error::Config(
                "per_object, variants and candidates_factor must be ≥ 1 and points ≥ 16".into(),
            ));
        }
        let [lo, hi] = self.scale;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
            return Err(Error::Config(format!("scale range [{lo}, {hi}] is not 0 < lo ≤ hi")));
        }
        if let Some(v) = &self.views {
            let [lo, hi] = v.elevation_deg;
            let ok = lo.is_finite()
                && hi.is_finite()
                && (-90.0..=90.0).contains(&lo)
                && (-90.0..=90.0).contains(&hi)
                && lo <= hi
                && v.tries >= 1;
            if !ok {
                return Err(Error::Config(format!(
                    "views: the elevation range [{lo}, {hi}]° must lie within [−90, 90] with lo ≤ hi, tries ≥ 1"
                )));
            }
            // the camera and its faults: the capture's own check
            v.capture_params(0.0, lo, 0)
                .validate()
                .map_err(|e| Error::Config(format!("views: {e}")))?;
        }
        self.hold.validate()
    }
    /// Holding grasps asked of each unit.
    pub fn per_unit(&self) -> usize {
        self.per_object.div_ceil(self.variants)
    }
}

/// One unit's draw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitSpec {
    pub index: usize,
    /// The object as written in the set file.
    pub object: String,
    pub variant: usize,
    /// Rotation object → unit frame, row-major.
    pub rotation: [[f64; 3]; 3],
    pub scale: f64,
    pub target: Vec<String>,
    pub avoid: Vec<String>,
}

/// The requests `(target, avoid)` an object's variants cycle through: each part as target
/// (a one-part object: the whole object), then each part avoided — the form a prompt like
/// "hand me the mug" takes (target empty, avoid the handle).
pub fn requests(parts: &[String]) -> Vec<(Vec<String>, Vec<String>)> {
    if parts.len() <= 1 {
        return vec![(vec![], vec![])];
    }
    let mut out: Vec<(Vec<String>, Vec<String>)> = parts.iter().map(|p| (vec![p.clone()], vec![])).collect();
    out.extend(parts.iter().map(|p| (vec![], vec![p.clone()])));
    out
}

/// The draw of unit `index` (object `entry`, whose part list is `parts`).
pub fn unit_spec(entry: &SetEntry, parts: &[String], index: usize, p: &GenerateParams) -> UnitSpec {
    let mut rng = StdRng::seed_from_u64(candidate_seed(p.seed ^ 0x0DA7_A5E7, index));
    let r = uniform_rotation(&mut rng);
    let scale = rng.random_range(p.scale[0]..=p.scale[1]);
    let variant = index % p.variants;
    let reqs = requests(parts);
    let (target, avoid) = reqs[variant % reqs.len()].clone();
    UnitSpec {
        index,
        object: entry.name.clone(),
        variant,
        rotation: [
            [r[(0, 0)], r[(0, 1)], r[(0, 2)]],
            [r[(1, 0)], r[(1, 1)], r[(1, 2)]],
            [r[(2, 0)], r[(2, 1)], r[(2, 2)]],
        ],
        scale,
        target,
        avoid,
    }
}

/// Objects of held-out set files, by canonical path.
#[derive(Debug, Clone, Default)]
pub struct HeldOut {
    paths: BTreeSet<PathBuf>,
    /// The set files read.
    pub files: Vec<PathBuf>,
}

fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

impl HeldOut {
    /// Read held-out set files.
    pub fn from_files(files: &[PathBuf]) -> Result<HeldOut> {
        let mut h = HeldOut::default();
        for f in files {
            for e in read_set(f)? {
                h.paths.insert(canonical(&e.path));
                if let Some(g) = &e.gt {
                    h.paths.insert(canonical(g));
                }
            }
            h.files.push(f.clone());
        }
        Ok(h)
    }
    /// Every `*_test.txt` in `dir`.
    pub fn beside(dir: &Path) -> Result<HeldOut> {
        HeldOut::from_files(&Self::test_sets_in(dir)?)
    }
    /// The `*_test.txt` files of `dir`, sorted.
    pub fn test_sets_in(dir: &Path) -> Result<Vec<PathBuf>> {
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|e| Error::io(dir, e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.ends_with("_test.txt"))
            })
            .collect();
        files.sort();
        Ok(files)
    }
    /// Whether a set entry is (or is measured against) a held-out object.
    pub fn contains(&self, e: &SetEntry) -> bool {
        self.paths.contains(&canonical(&e.path)) || e.gt.as_ref().is_some_and(|g| self.paths.contains(&canonical(g)))
    }
    /// Error naming the first held-out entry of `set`, if any.
    pub fn check(&self, set: &[SetEntry], set_path: &Path) -> Result<()> {
        match set.iter().find(|e| self.contains(e)) {
            Some(e) => Err(Error::Config(format!(
                "{}: '{}' is a held-out test object (listed in {}); it never enters a dataset",
                set_path.display(),
                e.name,
                self.files
                    .iter()
                    .map(|f| f.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))),
            None => Ok(()),
        }
    }
}

/// One unit's record in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitRecord {
    pub file: String,
    pub spec: UnitSpec,
    /// Holding grasps written.
    pub grasps: usize,
    pub tried: usize,
    pub valid: usize,
    /// Candidates put through the hold test.
    pub tested: usize,
    /// The unit's one-view camera (absent: no view).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<ViewRecord>,
}

/// A shard's manifest.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub format: String,
    pub set: String,
    pub params: GenerateParams,
    pub config: Config,
    pub hand: String,
    pub dofs: Vec<String>,
    pub held_out_sets: Vec<String>,
    pub units: Vec<UnitRecord>,
    /// Units that failed (object could not be loaded, no hull…), with the reason.
    pub failed: Vec<(usize, String)>,
    pub total_grasps: usize,
    /// Units with a one-view cloud.
    #[serde(default)]
    pub total_views: usize,
}

/// What [`generate`] did: the manifest it wrote, and this run's share of it.
#[derive(Debug, Clone)]
pub struct Generated {
    pub manifest: Manifest,
    /// Units synthesized and written by this run (the manifest's other units were read back
    /// from an earlier one).
    pub generated_now: usize,
    /// Wall time of this run (s).
    pub wall_s: f64,
}

/// Metadata key of a unit's resume key.
pub const UNIT_KEY: &str = "key";
/// Metadata key of a unit's view camera ([`ViewRecord`], JSON).
pub const VIEW_KEY: &str = "view";

/// The resume key of the units of a run: FNV-1a of the program version, the settings with
/// the shard left out (every shard of a run shares it), the synthesis config and the hand
/// (every number of the model); [`unit_key`] adds the object's files.
pub fn run_key(p: &GenerateParams, config: &Config, hand: &HandModel) -> u64 {
    let p = GenerateParams {
        shard: (1, 1),
        ..p.clone()
    };
    let text = serde_json::to_string(&(env!("CARGO_PKG_VERSION"), &p, config)).unwrap_or_default();
    let h = fnv1a(FNV_OFFSET, text.as_bytes());
    fnv1a(h, format!("{hand:?}").as_bytes())
}

/// The resume key of unit `index` (hex) of an object whose key is `object`: [`run_key`]
/// continued by the bytes of every file the object is read from
/// ([`SetEntry::content_hash`]`(run)`), then the unit index.
pub fn unit_key(object: u64, index: usize) -> String {
    format!("{:016x}", fnv1a(object, &(index as u64).to_le_bytes()))
}

/// Unit `spec.index`'s one-view cloud of `obj` ([`ViewParams`]; object frame, `points`
/// farthest-point samples as [`object_cloud`] takes them, labels indexing `obj.parts`) and
/// its camera; `None` when no draw shows every requested and avoided part. Seeded by `seed`
/// and the unit index alone.
pub fn unit_view(
    obj: &Object,
    spec: &UnitSpec,
    v: &ViewParams,
    seed: u64,
    points: usize,
) -> Result<Option<(Cloud, ViewRecord)>> {
    use crate::plan::render::capture;
    let mut rng = StdRng::seed_from_u64(candidate_seed(seed ^ 0x0716_3E5E, spec.index));
    let needed = spec
        .target
        .iter()
        .chain(&spec.avoid)
        .map(|n| obj.part_index(n))
        .collect::<Result<Vec<usize>>>()?;
    for draw in 0..v.tries {
        let azimuth_deg = rng.random_range(0.0..360.0);
        let elevation_deg = rng.random_range(v.elevation_deg[0]..=v.elevation_deg[1]);
        let cp = v.capture_params(azimuth_deg, elevation_deg, rng.random());
        // out of view: the next draw
        let Ok(cap) = capture(obj, &cp) else { continue };
        let (pts, camera) = cap.points();
        let labels: Vec<usize> = pts.iter().map(|q| obj.closest(q).part).collect();
        let shown = |k: usize| labels.iter().filter(|&&l| l == k).count() >= v.min_part_points;
        if !needed.iter().all(|&k| shown(k)) {
            continue;
        }
        // too few points or a degenerate view: the next draw
        let Ok(view) = Object::from_view(
            &obj.source,
            &obj.name,
            pts,
            &labels,
            &obj.parts,
            camera,
            crate::object::unseen::Unseen::Mirror,
        ) else {
            continue;
        };
        let Ok(vreq) = resolve(&view, &spec.target, &spec.avoid, None) else {
            continue;
        };
        let mut cloud = object_cloud(&view, &vreq, points);
        // the view's parts are the object's that it shows: back to the object's indices
        let map: Vec<usize> = view
            .parts
            .iter()
            .map(|n| obj.parts.iter().position(|m| m == n).unwrap_or(0))
            .collect();
        cloud.labels.iter_mut().for_each(|l| *l = map[*l]);
        let (observed, added) = view.unseen.as_ref().map_or((0, 0), |c| (c.observed, c.added));
        let rec = ViewRecord {
            azimuth_deg,
            elevation_deg,
            distance: v.distance,
            draw,
            observed,
            added,
        };
        return Ok(Some((cloud, rec)));
    }
    Ok(None)
}

/// Synthesize one unit (returns the unit and its counts `(tried, valid, tested)`).
pub fn generate_unit(
    entry: &SetEntry,
    spec: &UnitSpec,
    hand: &HandModel,
    config: &Config,
    p: &GenerateParams,
) -> Result<(Unit, usize, usize, usize)> {
    let obj = Object::load(&entry.path, spec.scale)?;
    let req: PartRequest = resolve(&obj, &spec.target, &spec.avoid, None)?;
    let mut config = config.clone();
    config.validity.max_candidates_factor = p.candidates_factor;
    let model = EnergyModel::new(hand.clone(), &obj, &req, config)?;
    let sim = HoldObject::new(&obj, &p.hold)?;
    let o = Options::new(p.per_unit(), candidate_seed(p.seed, spec.index));
    let v = crate::eval::validate::synthesize_validated(&model, &obj, &req, &obj, &sim, &p.hold, &o, &|_, _| {})?;
    let r = crate::math::from_rows(&spec.rotation);
    let cloud = rotate_cloud(&object_cloud(&obj, &req, p.points), &r);
    let view = match &p.views {
        Some(vp) => unit_view(&obj, spec, vp, p.seed, p.points)?,
        None => None,
    };
    let grasps = v
        .synthesis
        .grasps
        .iter()
        .map(|g| {
            let st = crate::eval::bench::stage_poses(g);
            StagedGrasp {
                grasp: rotate_pose(&st.grasp, &r),
                pregrasp: rotate_pose(&st.pregrasp, &r),
                squeeze: rotate_pose(&st.squeeze, &r),
            }
        })
        .collect::<Vec<_>>();
    let mut metadata = BTreeMap::new();
    metadata.insert("object".into(), entry.name.clone());
    metadata.insert("source".into(), obj.source.display().to_string());
    metadata.insert("parts".into(), js(&obj.parts));
    metadata.insert("target".into(), js(&spec.target));
    metadata.insert("avoid".into(), js(&spec.avoid));
    metadata.insert("scale".into(), format!("{}", spec.scale));
    metadata.insert("rotation".into(), js(&spec.rotation));
    metadata.insert("hand".into(), hand.name.clone());
    metadata.insert("unit".into(), spec.index.to_string());
    metadata.insert("seed".into(), p.seed.to_string());
    metadata.insert("tried".into(), v.synthesis.tried.to_string());
    metadata.insert("valid".into(), v.synthesis.valid.to_string());
    metadata.insert("held".into(), grasps.len().to_string());
    if let Some((_, rec)) = &view {
        metadata.insert(VIEW_KEY.into(), js(rec));
    }
    let unit = Unit {
        cloud,
        view: view.map(|(c, _)| rotate_cloud(&c, &r)),
        grasps,
        dofs: hand.dofs.iter().map(|d| d.name.clone()).collect(),
        metadata,
    };
    Ok((unit, v.synthesis.tried, v.synthesis.valid, v.results.len()))
}

/// JSON of a value (for string metadata).
fn js<T: Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_default()
}

/// The manifest file name of a shard.
pub fn manifest_name(shard: (usize, usize)) -> String {
    if shard.1 == 1 {
        "manifest.json".into()
    } else {
        format!("manifest.{}-of-{}.json", shard.0, shard.1)
    }
}

/// Generate (or resume) a shard of a dataset into `out`. Units run in parallel (rayon);
/// each unit's content depends only on the seed and its index. `held_out` must not
/// intersect the set. A unit file of another run (another [`unit_key`]) is an
/// [`Error::Config`] naming it, found before anything is synthesized. `progress(done,
/// total)` after each unit.
pub fn generate(
    set_path: &Path,
    out: &Path,
    hand: &HandModel,
    config: &Config,
    p: &GenerateParams,
    held_out: &HeldOut,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Generated> {
    use rayon::prelude::*;
    p.validate()?;
    let t0 = std::time::Instant::now();
    let set = read_set(set_path)?;
    held_out.check(&set, set_path)?;
    let units_dir = out.join("units");
    let total = set.len() * p.variants;
    let mine: Vec<usize> = (0..total).filter(|&u| in_shard(u, p.shard)).collect();
    let run = run_key(p, config, hand);
    let object_keys: Vec<u64> = set.par_iter().map(|e| e.content_hash(run)).collect();
    let key_of = |u: usize| unit_key(object_keys[u / p.variants], u);
    // units of an earlier run: reused when their key matches; another key is refused
    // before any work (a unit that does not read back is generated again)
    // (only the key and the counts are kept, so memory does not grow with the units done)
    let count = |m: &BTreeMap<String, String>, k: &str| m.get(k).and_then(|v| v.parse().ok()).unwrap_or(0);
    let view_of = |m: &BTreeMap<String, String>| -> Option<ViewRecord> {
        m.get(VIEW_KEY).and_then(|v| serde_json::from_str(v).ok())
    };
    // (unit, its key, its counts: grasps, tried, valid, tested, its view)
    type Earlier = (usize, Option<String>, [usize; 4], Option<ViewRecord>);
    let earlier: Vec<Earlier> = mine
        .par_iter()
        .filter_map(|&u| {
            let prev = Unit::read(&units_dir.join(unit_file(u))).ok()?;
            let m = &prev.metadata;
            let counts = [
                prev.grasps.len(),
                count(m, "tried"),
                count(m, "valid"),
                count(m, "tested"),
            ];
            Some((u, m.get(UNIT_KEY).cloned(), counts, view_of(m)))
        })
        .collect();
    let mut reuse: BTreeMap<usize, ([usize; 4], Option<ViewRecord>)> = BTreeMap::new();
    for (u, have, counts, view) in earlier {
        let want = key_of(u);
        if have.as_deref() != Some(want.as_str()) {
            return Err(Error::Config(format!(
                "{}: made by another run (key {}, this run {want}: another version, setting, hand or object file); use another --out",
                units_dir.join(unit_file(u)).display(),
                have.as_deref().unwrap_or("none"),
            )));
        }
        reuse.insert(u, (counts, view));
    }
    std::fs::create_dir_all(&units_dir).map_err(|e| Error::io(&units_dir, e))?;
    // the part list decides each unit's request: read once per object (unscaled)
    let parts: Vec<std::result::Result<Vec<String>, String>> = set
        .par_iter()
        .map(|e| Object::load(&e.path, 1.0).map(|o| o.parts).map_err(|e| e.to_string()))
        .collect();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<(usize, bool, std::result::Result<UnitRecord, String>)> = mine
        .par_iter()
        .map(|&u| {
            let entry = &set[u / p.variants];
            let file = unit_file(u);
            let path = units_dir.join(&file);
            let mut now = false;
            let r = (|| -> std::result::Result<UnitRecord, String> {
                let spec = unit_spec(entry, parts[u / p.variants].as_ref()?, u, p);
                if let Some(([grasps, tried, valid, tested], view)) = reuse.get(&u) {
                    return Ok(UnitRecord {
                        file: format!("units/{file}"),
                        spec,
                        grasps: *grasps,
                        tried: *tried,
                        valid: *valid,
                        tested: *tested,
                        view: view.clone(),
                    });
                }
                now = true;
                let (mut unit, tried, valid, tested) =
                    generate_unit(entry, &spec, hand, config, p).map_err(|e| e.to_string())?;
                unit.metadata.insert("tested".into(), tested.to_string());
                unit.metadata.insert(UNIT_KEY.into(), key_of(u));
                unit.write(&path).map_err(|e| e.to_string())?;
                Ok(UnitRecord {
                    file: format!("units/{file}"),
                    spec,
                    grasps: unit.grasps.len(),
                    tried,
                    valid,
                    tested,
                    view: view_of(&unit.metadata),
                })
            })();
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(d, mine.len());
            (u, now, r)
        })
        .collect();
    let mut units = Vec::new();
    let mut failed = Vec::new();
    let mut generated_now = 0;
    for (u, now, r) in results {
        generated_now += (now && r.is_ok()) as usize;
        match r {
            Ok(rec) => units.push(rec),
            Err(e) => failed.push((u, e)),
        }
    }
    let manifest = Manifest {
        format: MANIFEST_FORMAT.into(),
        set: set_path.display().to_string(),
        params: p.clone(),
        config: config.clone(),
        hand: hand.name.clone(),
        dofs: hand.dofs.iter().map(|d| d.name.clone()).collect(),
        held_out_sets: held_out.files.iter().map(|f| f.display().to_string()).collect(),
        total_grasps: units.iter().map(|u| u.grasps).sum(),
        total_views: units.iter().filter(|u| u.view.is_some()).count(),
        units,
        failed,
    };
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| Error::Config(e.to_string()))?;
    crate::output::write_atomic(&out.join(manifest_name(p.shard)), text.as_bytes())?;
    Ok(Generated {
        manifest,
        generated_now,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

/// The file name of unit `u` in `units/`.
pub fn unit_file(u: usize) -> String {
    format!("u{u:05}.safetensors")
}

pub use crate::learn::data::unit_files;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn requests_cycle_parts_then_avoid_the_others() {
        let r = requests(&["body".into(), "handle".into()]);
        assert_eq!(r.len(), 4);
        assert_eq!(r[1], (vec!["handle".to_string()], vec![]));
        assert_eq!(r[2], (vec![], vec!["body".to_string()]));
        assert_eq!(requests(&["object".into()]), vec![(vec![], vec![])]);
    }

    fn mug_spec(target: &[&str], avoid: &[&str], index: usize) -> UnitSpec {
        UnitSpec {
            index,
            object: "demo_mug".into(),
            variant: 0,
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            scale: 1.0,
            target: target.iter().map(|s| s.to_string()).collect(),
            avoid: avoid.iter().map(|s| s.to_string()).collect(),
        }
    }

    /// A unit's one-view cloud: seen from one side (its observed points on the mesh, on the
    /// camera's side), completed behind, the requested handle in view and in the channel,
    /// labels in the object's part list; the same bytes for the same seed and unit, another
    /// camera for another unit.
    #[test]
    fn a_units_view_shows_the_requested_part_from_one_side() {
        let obj = crate::object::procedural::demo_object().unwrap();
        let v = ViewParams::default();
        let spec = mug_spec(&["handle"], &[], 3);
        let (cloud, rec) = unit_view(&obj, &spec, &v, 1, 512).unwrap().expect("a view");
        assert_eq!(cloud.points.len(), 512);
        assert!(rec.observed > 500 && rec.added > 0, "{rec:?}");
        assert!((v.elevation_deg[0]..=v.elevation_deg[1]).contains(&rec.elevation_deg));
        let handle = obj.part_index("handle").unwrap();
        let on_handle = cloud.labels.iter().filter(|&&l| l == handle).count();
        assert!(on_handle > 0, "no handle point in the view");
        for (l, c) in cloud.labels.iter().zip(&cloud.channel) {
            assert!(*l < obj.parts.len());
            assert_eq!(*c, if *l == handle { 1.0 } else { 0.0 });
        }
        // the camera's side: most of the cloud's points facing it lie on the mesh (σ 1 mm,
        // flying pixels); the completion lies behind, so not every point does
        let c = (obj.bbox.0 + obj.bbox.1) / 2.0;
        let (az, el) = (rec.azimuth_deg.to_radians(), rec.elevation_deg.to_radians());
        let dir = crate::math::V3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        let front: Vec<f64> = cloud
            .points
            .iter()
            .filter(|p| (*p - c).dot(&dir) > 0.01)
            .map(|p| obj.sdf(p).abs())
            .collect();
        assert!(front.len() > 50);
        let near = front.iter().filter(|&&d| d < 3e-3).count() as f64 / front.len() as f64;
        assert!(
            near > 0.9,
            "only {near:.2} of the camera side's points within 3 mm of the mesh"
        );
        // a complete cloud has points on every side; the view's differ from it
        let full = object_cloud(&obj, &resolve(&obj, &spec.target, &[], None).unwrap(), 512);
        assert_ne!(full.points, cloud.points);
        // deterministic per seed and unit
        let again = unit_view(&obj, &spec, &v, 1, 512).unwrap().unwrap();
        assert_eq!(again.0, cloud);
        assert_eq!(again.1, rec);
        let other = unit_view(&obj, &mug_spec(&["handle"], &[], 4), &v, 1, 512)
            .unwrap()
            .unwrap();
        assert_ne!(other.1.azimuth_deg, rec.azimuth_deg);
    }

    /// No view when no draw can show the request's parts (here: at least more points than
    /// the image has pixels), and an unknown part is an error.
    #[test]
    fn a_view_that_cannot_show_the_part_is_left_out() {
        let obj = crate::object::procedural::demo_object().unwrap();
        let v = ViewParams {
            min_part_points: 320 * 240 + 1,
            tries: 3,
            ..ViewParams::default()
        };
        assert!(
            unit_view(&obj, &mug_spec(&[], &["handle"], 0), &v, 1, 256)
                .unwrap()
                .is_none()
        );
        assert!(unit_view(&obj, &mug_spec(&["spout"], &[], 0), &v, 1, 256).is_err());
        let bad = GenerateParams {
            views: Some(ViewParams {
                elevation_deg: [70.0, 20.0],
                ..ViewParams::default()
            }),
            ..GenerateParams::default()
        };
        assert!(bad.validate().is_err());
        let noisy = GenerateParams {
            views: Some(ViewParams {
                noise_mm: -1.0,
                ..ViewParams::default()
            }),
            ..GenerateParams::default()
        };
        assert!(noisy.validate().is_err());
        assert!(GenerateParams::default().validate().is_ok());
    }

    #[test]
    fn random_rotations_are_rotations() {
        let mut rng = StdRng::seed_from_u64(3);
        for _ in 0..20 {
            let r = uniform_rotation(&mut rng);
            assert!((r.transpose() * r - crate::math::M3::identity()).norm() < 1e-12);
            assert!((r.determinant() - 1.0).abs() < 1e-12);
        }
    }
}
