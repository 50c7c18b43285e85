//! Part segmentation of unlabelled point clouds (`dexgrasp segment`, `train --model
//! segmenter`): a PointNet segmentation network (Qi et al. 2017, §4.2) on the same
//! per-point encoder as the proposers ([`PointNet`]), predicting one of [`PART_CLASSES`] per
//! point.
//!
//! ## Frame
//! A cloud is first put in its **canonical frame** ([`canonical_frame`]): centred on its
//! centroid and rotated onto its principal axes (largest variance first), each of the first
//! two axes signed so that the third moment of the points along it is ≥ 0, the third their
//! cross product. Features per point are the proposers' seven
//! ([`super::net::cloud_features`]'s layout) with the position in that frame / 0.1 m and the
//! normal and request channels zero: estimated normals of one-view clouds are unreliable
//! and an unlabelled cloud has no request yet.
//!
//! ## Network
//! Per-point features `h = [64-wide layer, 128-wide layer]` of the encoder and its
//! max-pooled `feature`-long code `g`, concatenated per point `[h₁₂₈, g]` → MLP `hidden →
//! hidden/2 → C` logits; trained with the per-point cross-entropy.
//!
//! ## Training clouds ([`training_cloud`])
//! Per draw: an object of the (development) set, a uniform random rotation, a scale
//! `U[0.8, 1.2]`; with probability `partial_share` a one-view partial cloud (the surface
//! samples whose normal faces a view direction by more than 0.05 and whose ray toward the
//! camera leaves the mesh free: an orthographic view, as [`crate::object::sample_cloud`]
//! renders one; one of [`VIEWS_PER_OBJECT`] uniform random directions drawn once per object),
//! else the whole surface; `points` samples
//! drawn uniformly (with replacement when fewer are visible) and Gaussian noise of
//! `noise_mm` on each coordinate. Labels: the sample's part name's index in
//! [`PART_CLASSES`]; objects with a part outside the vocabulary are not used.
//!
//! ## Inference ([`Segmenter::predict`])
//! The cloud is put in its canonical frame once, computed on all its points; then it is
//! split into `⌈N / points⌉` interleaved subsets of a seeded permutation (each a uniform
//! subsample of about `points` points, as in training), each is segmented on its own in that
//! frame, and every point gets its subset's softmax; confidence = the largest class
//! probability. (Each subset in its own canonical frame, as before the twenty-seventh
//! session, flipped whole subsets where the axes' signs are ambiguous: 63 % of the YCB
//! knife's points right, against 98 % now.)
use super::data::parse_safetensors;
use super::net::{POINT_FEATURES, PointNet, checkpoint_config, fill_variables, mlp, write_checkpoint};
use crate::error::{Error, Result};
use crate::math::{M3, V3};
use crate::object::{Geometry, Object};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use tch::nn::{self, Module, OptimizerConfig};
use tch::{Device, Kind, Tensor};

/// The part names the segmenter predicts (the parts of the categories we know: procedural
/// mugs, hammers, knives, bottles, spray bottles, saucepans, screwdrivers, flashlights, and
/// the labelled YCB tools).
pub const PART_CLASSES: [&str; 6] = ["body", "handle", "head", "blade", "cap", "shaft"];

const FORMAT: &str = "dexgrasp.segmenter/1";

/// Partial views per training object ([`random_views`]), drawn once before training.
pub const VIEWS_PER_OBJECT: usize = 48;

/// Training settings (recorded in the checkpoint and the log).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SegmentParams {
    /// Points per cloud (training and each inference subset).
    pub points: usize,
    /// Optimizer steps, each on `batch` fresh clouds.
    pub steps: usize,
    pub batch: usize,
    /// Adam learning rate.
    pub lr: f64,
    pub seed: u64,
    /// Share of one-view partial clouds among the training clouds.
    pub partial_share: f64,
    /// Gaussian noise on each coordinate of a training cloud (mm).
    pub noise_mm: f64,
    /// Encoder code size and head width.
    pub feature: i64,
    pub hidden: i64,
    pub torch_threads: i32,
}

impl Default for SegmentParams {
    fn default() -> Self {
        SegmentParams {
            points: 1024,
            steps: 1500,
            batch: 16,
            lr: 1e-3,
            seed: 1,
            partial_share: 0.5,
            noise_mm: 1.0,
            feature: 256,
            hidden: 256,
            torch_threads: 2,
        }
    }
}

impl SegmentParams {
    pub fn validate(&self) -> Result<()> {
        if self.steps == 0 || self.batch == 0 || self.points < 16 || self.torch_threads < 1 {
            return Err(Error::Config(
                "segmenter: steps, batch ≥ 1, points ≥ 16, torch_threads ≥ 1".into(),
            ));
        }
        let ok = self.lr.is_finite()
            && self.lr > 0.0
            && (0.0..=1.0).contains(&self.partial_share)
            && self.noise_mm.is_finite()
            && self.noise_mm >= 0.0
            && self.feature > 0
            && self.hidden >= 2;
        if !ok {
            return Err(Error::Config(
                "segmenter: lr > 0, partial_share in [0, 1], noise_mm ≥ 0, feature ≥ 1, hidden ≥ 2".into(),
            ));
        }
        Ok(())
    }
}

/// Architecture of a checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmenterConfig {
    pub classes: Vec<String>,
    pub points: usize,
    pub feature: i64,
    pub hidden: i64,
}

pub use super::canonical_frame;

/// Per-point features `[P, 7]` in the canonical frame (module docs).
pub fn features(points: &[V3]) -> Vec<f32> {
    features_in(points, &canonical_frame(points))
}

/// Per-point features `[P, 7]` in a given frame `(c, R)`: `Rᵀ (p − c) / 0.1 m`, normal and
/// request channels zero.
pub fn features_in(points: &[V3], frame: &(V3, M3)) -> Vec<f32> {
    let (c, r) = *frame;
    let rt = r.transpose();
    let mut out = Vec::with_capacity(points.len() * POINT_FEATURES as usize);
    for p in points {
        let q = rt * (p - c) / super::TRANSLATION_SCALE;
        out.extend_from_slice(&[q.x as f32, q.y as f32, q.z as f32, 0.0, 0.0, 0.0, 0.0]);
    }
    out
}

/// Class index (into [`PART_CLASSES`]) of each of `obj`'s parts; `None` when a part is not in
/// the vocabulary or the object has fewer than two parts (nothing to segment) or no surface
/// samples.
pub fn part_classes(obj: &Object) -> Option<Vec<i64>> {
    if obj.parts.len() < 2 || obj.samples.is_empty() {
        return None;
    }
    obj.parts
        .iter()
        .map(|p| PART_CLASSES.iter().position(|c| c == p).map(|i| i as i64))
        .collect()
}

/// Surface samples of a mesh object visible from direction `v` (unit, object → camera;
/// module docs).
pub fn visible_samples(obj: &Object, v: &V3) -> Vec<usize> {
    use parry3d_f64::math::Vector as PV;
    use parry3d_f64::query::{Ray, RayCast};
    let Geometry::Mesh { components, .. } = &obj.geometry else {
        return (0..obj.samples.len())
            .filter(|&i| obj.samples[i].1.dot(v) > 0.05)
            .collect();
    };
    (0..obj.samples.len())
        .filter(|&i| {
            let (p, n, _) = obj.samples[i];
            if n.dot(v) <= 0.05 {
                return false;
            }
            let o = p + v * 2e-4;
            let ray = Ray::new(PV::new(o.x, o.y, o.z), PV::new(v.x, v.y, v.z));
            !components
                .iter()
                .any(|c| c.mesh.cast_local_ray(&ray, 10.0, true).is_some())
        })
        .collect()
}

/// Visible samples of `obj` from `n` seeded uniform random directions (the partial views
/// training draws from; views with fewer than 16 samples are dropped).
pub fn random_views(obj: &Object, n: usize, seed: u64) -> Vec<Vec<usize>> {
    use rayon::prelude::*;
    (0..n)
        .into_par_iter()
        .map(|k| {
            let mut rng = StdRng::seed_from_u64(crate::math::candidate_seed(seed, k));
            let v = crate::math::uniform_rotation(&mut rng).column(2).into_owned();
            visible_samples(obj, &v)
        })
        .filter(|v| v.len() >= 16)
        .collect()
}

/// One training cloud of `obj` (module docs): points and their class labels. Partial clouds
/// take one of `views` ([`random_views`]); with none, or for a complete cloud, the whole
/// surface.
pub fn training_cloud(
    obj: &Object,
    classes: &[i64],
    views: &[Vec<usize>],
    p: &SegmentParams,
    rng: &mut StdRng,
) -> (Vec<V3>, Vec<i64>) {
    let r = crate::math::uniform_rotation(rng);
    let s: f64 = rng.random_range(0.8..1.2);
    let all: Vec<usize>;
    let pool: &[usize] = if rng.random::<f64>() < p.partial_share && !views.is_empty() {
        &views[rng.random_range(0..views.len())]
    } else {
        all = (0..obj.samples.len()).collect();
        &all
    };
    let noise = Normal::new(0.0, p.noise_mm * 1e-3).unwrap_or(Normal::new(0.0, 0.0).expect("zero σ"));
    let mut pts = Vec::with_capacity(p.points);
    let mut lab = Vec::with_capacity(p.points);
    for _ in 0..p.points {
        let i = pool[rng.random_range(0..pool.len())];
        let (q, _, part) = obj.samples[i];
        let e = V3::new(noise.sample(rng), noise.sample(rng), noise.sample(rng));
        pts.push(r * (q * s) + e);
        lab.push(classes[part]);
    }
    (pts, lab)
}

/// The segmentation network.
pub struct Net {
    enc: PointNet,
    head: nn::Sequential,
}

impl Net {
    fn new(root: &nn::Path, c: &SegmenterConfig) -> Net {
        Net {
            enc: PointNet::new(root / "encoder", c.feature),
            head: mlp(
                root / "head",
                &[128 + c.feature, c.hidden, c.hidden / 2, c.classes.len() as i64],
            ),
        }
    }
    /// Logits `[B, P, C]` for features `[B, P, 7]`.
    pub fn forward(&self, x: &Tensor) -> Tensor {
        let (local, global) = self.enc.forward_points(x);
        let p = x.size()[1];
        let g = global.unsqueeze(1).expand([-1, p, -1], false);
        self.head.forward(&Tensor::cat(&[local, g], 2))
    }
}

/// A trained segmenter.
pub struct Segmenter {
    pub config: SegmenterConfig,
    net: Net,
    vs: nn::VarStore,
}

/// One logged stretch of training.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentLogEntry {
    pub step: usize,
    /// Mean cross-entropy and per-point accuracy over the stretch's batches.
    pub loss: f64,
    pub accuracy: f64,
}

/// The training log.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentLog {
    pub params: SegmentParams,
    pub objects: Vec<String>,
    pub log: Vec<SegmentLogEntry>,
    pub wall_s: f64,
}

/// Train on `objects` (each with [`part_classes`]); deterministic for a seed and thread count
/// on CPU. `progress(step)` after each step.
pub fn train_segmenter(
    objects: &[(Object, Vec<i64>)],
    p: &SegmentParams,
    progress: &dyn Fn(usize),
) -> Result<(Segmenter, SegmentLog)> {
    p.validate()?;
    if objects.is_empty() {
        return Err(Error::Config(
            "segmenter: no training object with labelled parts in the vocabulary".into(),
        ));
    }
    let t0 = std::time::Instant::now();
    tch::set_num_threads(p.torch_threads);
    tch::manual_seed(p.seed as i64);
    let config = SegmenterConfig {
        classes: PART_CLASSES.iter().map(|s| s.to_string()).collect(),
        points: p.points,
        feature: p.feature,
        hidden: p.hidden,
    };
    let vs = nn::VarStore::new(Device::Cpu);
    let net = Net::new(&vs.root(), &config);
    let mut opt = nn::Adam::default()
        .build(&vs, p.lr)
        .map_err(|e| Error::Config(format!("optimizer: {e}")))?;
    let mut rng = StdRng::seed_from_u64(p.seed);
    let mut log = SegmentLog {
        params: p.clone(),
        objects: objects.iter().map(|(o, _)| o.name.clone()).collect(),
        log: Vec::new(),
        wall_s: 0.0,
    };
    let views: Vec<Vec<Vec<usize>>> = objects
        .iter()
        .enumerate()
        .map(|(i, (o, _))| random_views(o, VIEWS_PER_OBJECT, crate::math::candidate_seed(p.seed, i)))
        .collect();
    let (mut sum_loss, mut sum_acc, mut n) = (0.0, 0.0, 0usize);
    for step in 0..p.steps {
        let mut feats = Vec::with_capacity(p.batch * p.points * 7);
        let mut labels = Vec::with_capacity(p.batch * p.points);
        for _ in 0..p.batch {
            let k = rng.random_range(0..objects.len());
            let (obj, classes) = &objects[k];
            let (pts, lab) = training_cloud(obj, classes, &views[k], p, &mut rng);
            feats.extend(features(&pts));
            labels.extend(lab);
        }
        let x = Tensor::from_slice(&feats).view([p.batch as i64, p.points as i64, POINT_FEATURES]);
        let y = Tensor::from_slice(&labels);
        let logits = net.forward(&x).view([-1, config.classes.len() as i64]);
        let loss = logits.cross_entropy_for_logits(&y);
        opt.backward_step(&loss);
        let acc = logits
            .argmax(1, false)
            .eq_tensor(&y)
            .to_kind(Kind::Float)
            .mean(Kind::Float);
        sum_loss += loss.double_value(&[]);
        sum_acc += acc.double_value(&[]);
        n += 1;
        if (step + 1) % 50 == 0 || step + 1 == p.steps {
            log.log.push(SegmentLogEntry {
                step: step + 1,
                loss: sum_loss / n as f64,
                accuracy: sum_acc / n as f64,
            });
            (sum_loss, sum_acc, n) = (0.0, 0.0, 0);
        }
        progress(step + 1);
    }
    log.wall_s = t0.elapsed().as_secs_f64();
    Ok((Segmenter { config, net, vs }, log))
}

/// Predicted labels (indices into `config.classes`) and confidences per point.
#[derive(Debug, Clone)]
pub struct Prediction {
    pub labels: Vec<usize>,
    pub confidence: Vec<f64>,
}

impl Prediction {
    /// The classes predicted for at least `min_share` of the points, most points first:
    /// (class, points, mean confidence).
    pub fn parts(&self, min_share: f64) -> Vec<(usize, usize, f64)> {
        let mut count: BTreeMap<usize, (usize, f64)> = BTreeMap::new();
        for (l, c) in self.labels.iter().zip(&self.confidence) {
            let e = count.entry(*l).or_default();
            e.0 += 1;
            e.1 += c;
        }
        let n = self.labels.len().max(1) as f64;
        let mut out: Vec<(usize, usize, f64)> = count
            .into_iter()
            .filter(|(_, (k, _))| *k as f64 >= min_share * n)
            .map(|(l, (k, s))| (l, k, s / k as f64))
            .collect();
        out.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        out
    }
}

impl Segmenter {
    /// Segment a cloud (module docs); deterministic for `seed`.
    pub fn predict(&self, points: &[V3], seed: u64) -> Result<Prediction> {
        if points.len() < 16 {
            return Err(Error::Geometry(format!(
                "segmenter: {} points, at least 16 are needed",
                points.len()
            )));
        }
        let k = points.len().div_ceil(self.config.points);
        let mut perm: Vec<usize> = (0..points.len()).collect();
        let mut rng = StdRng::seed_from_u64(seed);
        for i in (1..perm.len()).rev() {
            perm.swap(i, rng.random_range(0..=i));
        }
        // one frame for the whole cloud: each subset's own would differ from the others' in
        // the axes' signs where the cloud's third moments are near zero (a knife's blade and
        // handle weigh about the same), flipping the labels of whole subsets
        let frame = canonical_frame(points);
        let mut labels = vec![0usize; points.len()];
        let mut confidence = vec![0.0; points.len()];
        // one libtorch thread: the same labels whatever the machine's core count (GEMM
        // results depend on the thread split in the last bits)
        let threads = tch::get_num_threads();
        tch::set_num_threads(1);
        tch::no_grad(|| {
            for s in 0..k {
                let idx: Vec<usize> = perm.iter().skip(s).step_by(k).copied().collect();
                let pts: Vec<V3> = idx.iter().map(|&i| points[i]).collect();
                let x = Tensor::from_slice(&features_in(&pts, &frame)).view([1, pts.len() as i64, POINT_FEATURES]);
                let prob = self.net.forward(&x).softmax(2, Kind::Float).squeeze_dim(0);
                let (conf, arg) = prob.max_dim(1, false);
                let conf = Vec::<f32>::try_from(conf).unwrap_or_default();
                let arg = Vec::<i64>::try_from(arg).unwrap_or_default();
                for (j, &i) in idx.iter().enumerate() {
                    labels[i] = arg.get(j).copied().unwrap_or(0) as usize;
                    confidence[i] = conf.get(j).copied().unwrap_or(0.0) as f64;
                }
            }
        });
        tch::set_num_threads(threads);
        Ok(Prediction { labels, confidence })
    }

    /// Write the checkpoint (safetensors, settings in the metadata), atomically.
    pub fn save(&self, path: &Path, extra: &BTreeMap<String, String>) -> Result<()> {
        write_checkpoint(path, FORMAT, &self.config, &self.vs, extra)
    }

    /// Read a checkpoint written by [`Self::save`]; `path` names it in errors.
    pub fn load(bytes: &[u8], path: &Path) -> Result<Segmenter> {
        let (tensors, meta) = parse_safetensors(bytes, path)?;
        let bad = |m: String| Error::malformed("segmenter checkpoint", path, m);
        let config: SegmenterConfig = checkpoint_config(&meta, FORMAT, &bad)?;
        if config.classes.is_empty() || config.points < 16 || config.feature < 1 || config.hidden < 2 {
            return Err(bad("config: classes, points ≥ 16, feature ≥ 1, hidden ≥ 2".into()));
        }
        let vs = nn::VarStore::new(Device::Cpu);
        let net = Net::new(&vs.root(), &config);
        fill_variables(&vs, &tensors, Device::Cpu, &bad)?;
        Ok(Segmenter { config, net, vs })
    }

    /// The checkpoint built into the binary (`models/segmenter.safetensors`).
    pub fn bundled() -> Result<Segmenter> {
        Self::load(BUNDLED, Path::new("<bundled segmenter>"))
    }
}

const BUNDLED: &[u8] = include_bytes!("../../models/segmenter.safetensors");

/// Intersection over union of each of an object's part classes `parts` (ShapeNet-part's
/// convention: a class absent from both the truth and the prediction — a part hidden from
/// the view — counts 1; points predicted as another class lower their true class's IoU),
/// and their mean.
pub fn iou(truth: &[usize], pred: &[usize], parts: &[usize]) -> (Vec<f64>, f64) {
    let per: Vec<f64> = parts
        .iter()
        .map(|&c| {
            let inter = truth.iter().zip(pred).filter(|(t, p)| **t == c && **p == c).count();
            let union = truth.iter().zip(pred).filter(|(t, p)| **t == c || **p == c).count();
            if union == 0 { 1.0 } else { inter as f64 / union as f64 }
        })
        .collect();
    let mean = if per.is_empty() {
        0.0
    } else {
        per.iter().sum::<f64>() / per.len() as f64
    };
    (per, mean)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_canonical_frame_ignores_rotation_and_translation() {
        // an asymmetric cloud: a box with a bump
        let mut rng = StdRng::seed_from_u64(3);
        let pts: Vec<V3> = (0..500)
            .map(|_| {
                let x: f64 = rng.random_range(-0.05..0.05);
                let y: f64 = rng.random_range(-0.02..0.02);
                let z: f64 = rng.random_range(-0.01..0.01);
                V3::new(
                    x,
                    y + if x > 0.03 { 0.02 } else { 0.0 },
                    z + if y > 0.0 { 0.005 } else { 0.0 },
                )
            })
            .collect();
        let a = features(&pts);
        let r = crate::math::uniform_rotation(&mut rng);
        let moved: Vec<V3> = pts.iter().map(|p| r * p + V3::new(0.3, -0.1, 0.2)).collect();
        let b = features(&moved);
        let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0f32, f32::max);
        assert!(worst < 1e-4, "{worst}");
        let (_, rc) = canonical_frame(&pts);
        assert!((rc.determinant() - 1.0).abs() < 1e-9);
    }

    /// One procedural object per `(category, seed)`, with its parts' classes.
    fn procedural_objects(spec: &[(&str, u64)]) -> Vec<(Object, Vec<i64>)> {
        spec.iter()
            .map(|&(cat, seed)| {
                let mut rng = StdRng::seed_from_u64(seed);
                let (parts, _) = crate::object::procedural::generate(cat, &mut rng).unwrap();
                let o = Object::from_part_meshes(cat, Path::new("<test>"), parts.iter().map(|(k, m)| (k.as_str(), m)))
                    .unwrap();
                let c = part_classes(&o).unwrap();
                (o, c)
            })
            .collect()
    }

    /// A segmenter small enough to train in a test: 60 steps of 8 clouds of 256 points.
    fn small_params() -> SegmentParams {
        SegmentParams {
            points: 256,
            steps: 60,
            batch: 8,
            feature: 64,
            hidden: 64,
            torch_threads: 1,
            ..SegmentParams::default()
        }
    }

    /// A cloud larger than the segmenter's input is labelled subset by subset in the frame of
    /// the whole cloud: a knife's blade and handle weigh about the same, so each subset's own
    /// principal axes would point either way and flip some subsets' labels.
    #[test]
    fn subsets_of_a_large_cloud_share_the_whole_clouds_frame() {
        let objs = procedural_objects(&[("knife", 21), ("hammer", 12)]);
        let p = SegmentParams {
            partial_share: 0.0,
            ..small_params()
        };
        let (seg, _) = train_segmenter(&objs, &p, &|_| {}).unwrap();
        let big = SegmentParams {
            points: 8 * 256,
            ..p.clone()
        };
        let (knife, classes) = &objs[0];
        let mut worst = 1.0f64;
        for seed in 0..4 {
            let mut rng = StdRng::seed_from_u64(40 + seed);
            let (pts, truth) = training_cloud(knife, classes, &[], &big, &mut rng);
            let a = seg.predict(&pts, seed).unwrap();
            let right = truth.iter().zip(&a.labels).filter(|(t, l)| **t as usize == **l).count();
            worst = worst.min(right as f64 / pts.len() as f64);
        }
        assert!(
            worst > 0.85,
            "worst point accuracy over four 8-subset knife clouds {worst:.3}"
        );
    }

    #[test]
    fn iou_of_a_labelling() {
        let (per, mean) = iou(&[0, 0, 1, 1], &[0, 1, 1, 1], &[0, 1]);
        assert_eq!(per, vec![0.5, 2.0 / 3.0]);
        assert!((mean - (0.5 + 2.0 / 3.0) / 2.0).abs() < 1e-12);
        // a class hidden from the view counts 1; a spurious class lowers the true one's
        let (per, _) = iou(&[0, 0, 0, 0], &[0, 0, 0, 2], &[0, 1]);
        assert_eq!(per, vec![0.75, 1.0]);
    }

    /// A short training run on two procedural categories learns their parts well above
    /// chance, the checkpoint round-trips to the same predictions, and training is
    /// deterministic for a seed.
    #[test]
    fn a_short_training_separates_parts_and_round_trips() {
        let objs = procedural_objects(&[("mug", 11), ("hammer", 12)]);
        let p = small_params();
        let (seg, log) = train_segmenter(&objs, &p, &|_| {}).unwrap();
        let last = log.log.last().unwrap();
        assert!(last.accuracy > 0.75, "{:?}", log.log);
        let (seg2, _) = train_segmenter(&objs, &p, &|_| {}).unwrap();
        let mut rng = StdRng::seed_from_u64(5);
        let views = random_views(&objs[0].0, 4, 9);
        assert!(!views.is_empty() && views.iter().all(|v| v.len() < objs[0].0.samples.len()));
        let (pts, truth) = training_cloud(&objs[0].0, &objs[0].1, &views, &p, &mut rng);
        let a = seg.predict(&pts, 1).unwrap();
        assert_eq!(a.labels, seg2.predict(&pts, 1).unwrap().labels, "deterministic");
        let truth: Vec<usize> = truth.iter().map(|&t| t as usize).collect();
        let right = truth.iter().zip(&a.labels).filter(|(t, l)| t == l).count();
        assert!(right as f64 > 0.7 * pts.len() as f64, "{right} of {}", pts.len());
        let dir = std::env::temp_dir().join(format!("dexgrasp-seg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("s.safetensors");
        seg.save(&f, &BTreeMap::new()).unwrap();
        let back = Segmenter::load(&std::fs::read(&f).unwrap(), &f).unwrap();
        assert_eq!(back.predict(&pts, 1).unwrap().labels, a.labels);
        assert!(Segmenter::load(b"not a checkpoint", &f).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
