//! Training of the CVAE and the diffusion model on dataset units (`dexgrasp train`).
//!
//! ## Batches
//! Each epoch visits every grasp (the `grasp` stage) once in a seeded random order, in
//! batches of `batch`. Each sample is augmented with a fresh uniform random rotation of its
//! cloud and grasp (on top of the unit's own), and its cloud is a random `points`-subset of
//! the unit's points — of its one-view cloud ([`super::data::Unit::view`]) instead, with
//! probability `view_share`, when the unit has one (the same grasps: they were found on the
//! whole object, and the model learns to propose them from what one camera sees); the
//! penetration and contact losses then measure against that view. The cloud and the grasp
//! are coded in that subset's model frame
//! ([`super::CloudFrame`]: its principal axes when `canonical`; [`super::GraspCoding`]).
//! All randomness (order, view draws, rotations, subsets, latent and diffusion
//! noise, timesteps) comes from one `StdRng` seeded with `seed`; weights are initialized
//! after `tch::manual_seed(seed)`; libtorch runs on `torch_threads` intra-op threads. So a
//! seed and a thread setting give the same checkpoint bytes on CPU — as long as nothing else in
//! the process changes libtorch's (process-global) thread count meanwhile, as a concurrent
//! `LearnedProposer::propose` (its `crate::learn::Proposer` impl) does.
//!
//! ## Losses (per batch means; lengths in cm)
//! - keypoints: `Σ_k ‖x̂_k − x_k‖²` over the joint origins and fingertips ([`super::fk`]);
//! - params: `‖x̂ − x‖²` on the grasp vector (weight `w_param`);
//! - penetration: `max(0, r_s − (y_s − q)·n_q)` for every penetration sphere `s` (centre
//!   `y_s`, radius `r_s`) with `q`, `n_q` the nearest cloud point and its normal (`w_pen`);
//! - contact: `max(0, d_tip − 0.5 cm)` with `d_tip` a fingertip's distance to the cloud
//!   (`w_contact`);
//! - CVAE: `+ β · KL`; diffusion: the noise loss `‖ε − ε̂‖²` plus `w_geometry` × the
//!   geometric terms above on the implied clean sample `x̂₀`.
//!
//! ## Sample check
//! The losses judge reconstructions (the CVAE decodes the posterior's `z`) or denoising steps,
//! not the samples the proposer draws. Every `eval_every` epochs and after the last, the log
//! records [`SampleLog`]: how near noise-to-grasp samples on a fixed set of dataset clouds
//! come to that cloud's dataset grasps, how spread they are, and their penetration and
//! contact losses ([`check_samples`] measures a checkpoint the same way).
use super::cvae::Cvae;
use super::data::{Cloud, Unit};
use super::fk::TchFk;
use super::net::{Loaded, Model, ModelConfig, ModelKind, batch_clouds, cloud_features, decode_tensor};
use super::{CloudFrame, GraspCoding};
use crate::error::{Error, Result};
use crate::hand::{HandModel, HandPose};
use crate::learn::data::{rotate_cloud, rotate_pose};
use crate::math::{M3, uniform_rotation};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use tch::nn::{self, OptimizerConfig};
use tch::{Device, Kind, Tensor};

/// Training settings (all recorded in the checkpoint and the log).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainParams {
    pub model: ModelKind,
    pub epochs: usize,
    pub batch: usize,
    /// Adam learning rate.
    pub lr: f64,
    pub seed: u64,
    /// Cloud points per sample.
    pub points: usize,
    pub torch_threads: i32,
    /// Random rotation per sample.
    pub augment_rotation: bool,
    /// Clouds and grasps in the cloud's canonical frame ([`super::CloudFrame`]).
    pub canonical: bool,
    pub feature: i64,
    pub hidden: i64,
    pub latent: i64,
    pub diffusion_steps: usize,
    pub sampling_steps: usize,
    /// CVAE: weight of the KL term. 1 (the plain VAE bound): on the development dataset's
    /// sample check (20 epochs, `experiments/train/README.md`) 0.01 / 0.1 / 1 gave samples
    /// 11.2 / 8.5 / 6.7 cm from the nearest dataset grasp — at 0.01 the posterior strays far
    /// from the prior (KL ≈ 140) and prior draws decode off the data.
    pub beta_kl: f64,
    pub w_param: f64,
    pub w_pen: f64,
    pub w_contact: f64,
    /// Diffusion: weight of the geometric losses on `x̂₀` (default 0: at large t the implied
    /// `x̂₀` is mostly noise and these terms swamped the noise loss — with 0.01 it stalled at
    /// 1.16 over 150 epochs on the development dataset, barely below the 1.0 of predicting 0).
    pub w_geometry: f64,
    /// Sample quality ([`SampleLog`]) is measured every `eval_every` epochs and after the
    /// last (0: only after the last).
    pub eval_every: usize,
    /// Clouds (dataset units) of the sample-quality check, `eval_samples` samples each.
    pub eval_clouds: usize,
    pub eval_samples: usize,
    /// Share of the samples of a unit with a one-view cloud ([`Unit::view`]) that see that
    /// view instead of the complete cloud (drawn per sample; units without a view always give
    /// the complete one, and no draw is made for them).
    pub view_share: f64,
}

impl Default for TrainParams {
    fn default() -> Self {
        TrainParams {
            model: ModelKind::Cvae,
            epochs: 100,
            batch: 64,
            lr: 1e-3,
            seed: 1,
            points: 512,
            torch_threads: 2,
            augment_rotation: true,
            canonical: true,
            feature: 256,
            hidden: 256,
            latent: 64,
            diffusion_steps: 100,
            sampling_steps: 10,
            beta_kl: 1.0,
            w_param: 1.0,
            w_pen: 1.0,
            w_contact: 0.1,
            w_geometry: 0.0,
            eval_every: 10,
            eval_clouds: 16,
            eval_samples: 8,
            view_share: 0.5,
        }
    }
}

impl TrainParams {
    pub fn validate(&self) -> Result<()> {
        if self.epochs == 0 || self.batch == 0 || self.points < 16 || self.torch_threads < 1 {
            return Err(Error::Config(
                "epochs, batch ≥ 1, points ≥ 16, torch_threads ≥ 1".into(),
            ));
        }
        if !(0.0..=1.0).contains(&self.view_share) {
            return Err(Error::Config(format!(
                "view_share {} must be in [0, 1]",
                self.view_share
            )));
        }
        if !(self.lr.is_finite() && self.lr > 0.0) {
            return Err(Error::Config(format!("learning rate {} must be positive", self.lr)));
        }
        if self.diffusion_steps < 2 || self.sampling_steps == 0 || self.sampling_steps > self.diffusion_steps {
            return Err(Error::Config(
                "need diffusion_steps ≥ 2 and 1 ≤ sampling_steps ≤ diffusion_steps".into(),
            ));
        }
        Ok(())
    }
}

/// Grasps and their clouds, loaded from dataset folders.
#[derive(Debug, Clone)]
pub struct TrainData {
    pub clouds: Vec<Cloud>,
    /// Each cloud's unit's one-view cloud, if it has one.
    pub views: Vec<Option<Cloud>>,
    /// (cloud index, grasp pose in that cloud's frame).
    pub grasps: Vec<(usize, HandPose)>,
    pub dofs: Vec<String>,
    /// Objects the data came from (the units' `object` metadata).
    pub objects: Vec<String>,
    pub units: usize,
}

impl TrainData {
    /// Every unit of the dataset folders (`DIR/units/*.safetensors`).
    pub fn load(dirs: &[PathBuf]) -> Result<TrainData> {
        let mut d = TrainData {
            clouds: vec![],
            views: vec![],
            grasps: vec![],
            dofs: vec![],
            objects: vec![],
            units: 0,
        };
        for dir in dirs {
            for f in super::data::unit_files(dir)? {
                let u = Unit::read(&f)?;
                if d.dofs.is_empty() {
                    d.dofs = u.dofs.clone();
                } else if d.dofs != u.dofs {
                    return Err(Error::malformed(
                        "dataset unit",
                        &f,
                        "its DoFs differ from the other units'",
                    ));
                }
                if u.grasps.is_empty() {
                    continue;
                }
                let ci = d.clouds.len();
                d.grasps.extend(u.grasps.iter().map(|g| (ci, g.grasp.clone())));
                d.clouds.push(u.cloud);
                d.views.push(u.view);
                let o = u.metadata.get("object").cloned().unwrap_or_default();
                if !d.objects.contains(&o) {
                    d.objects.push(o);
                }
                d.units += 1;
            }
        }
        if d.grasps.is_empty() {
            return Err(Error::Config(format!("no grasps in the dataset folders {dirs:?}")));
        }
        Ok(d)
    }
}

/// One epoch's mean losses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpochLog {
    pub epoch: usize,
    pub total: f64,
    pub keypoints_cm2: f64,
    pub params: f64,
    pub penetration_cm: f64,
    pub contact_cm: f64,
    /// CVAE: KL; diffusion: the noise loss.
    pub kl_or_noise: f64,
    pub wall_s: f64,
    /// Sample quality on the check set, on the epochs it was measured
    /// ([`TrainParams::eval_every`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample: Option<SampleLog>,
}

/// A training run's record.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TrainLog {
    pub params: TrainParams,
    pub grasps: usize,
    pub units: usize,
    pub objects: Vec<String>,
    pub epochs: Vec<EpochLog>,
    pub wall_s: f64,
}

fn subset(rng: &mut StdRng, n: usize, k: usize) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..n).collect();
    let k = k.min(n);
    for i in 0..k {
        let j = rng.random_range(i..n);
        idx.swap(i, j);
    }
    idx.truncate(k);
    idx
}

fn sub_cloud(c: &Cloud, idx: &[usize]) -> Cloud {
    Cloud {
        points: idx.iter().map(|&i| c.points[i]).collect(),
        normals: idx.iter().map(|&i| c.normals[i]).collect(),
        labels: idx.iter().map(|&i| c.labels[i]).collect(),
        channel: idx.iter().map(|&i| c.channel[i]).collect(),
    }
}

/// A sample's cloud: a random `points`-subset of `c` (a smaller cloud padded by repeating
/// points), turned by a fresh uniform random rotation when `augment` (else the identity);
/// returns the cloud and the rotation (apply it to the sample's grasps).
fn sample_cloud(rng: &mut StdRng, c: &Cloud, points: usize, augment: bool) -> (Cloud, M3) {
    let idx = subset(rng, c.points.len(), points);
    let mut cl = sub_cloud(c, &idx);
    let mut r = M3::identity();
    if augment {
        r = uniform_rotation(rng);
        cl = rotate_cloud(&cl, &r);
    }
    while cl.points.len() < points {
        let k = cl.points.len() % c.points.len().max(1);
        cl.points.push(cl.points[k]);
        cl.normals.push(cl.normals[k]);
        cl.labels.push(cl.labels[k]);
        cl.channel.push(cl.channel[k]);
    }
    (cl, r)
}

/// Append a cloud's features, points and normals in its model frame (f32, metres) to a
/// batch; returns the frame (the grasp vector's, [`super::CloudFrame`]).
fn push_cloud(
    cl: &Cloud,
    canonical: bool,
    feats: &mut Vec<Vec<f32>>,
    pts: &mut Vec<f32>,
    nrm: &mut Vec<f32>,
) -> CloudFrame {
    let (f, frame) = cloud_features(cl, canonical);
    for (q, n) in cl.points.iter().zip(&cl.normals) {
        let (q, n) = (frame.point_in(q), frame.vector_in(n));
        pts.extend_from_slice(&[q.x as f32, q.y as f32, q.z as f32]);
        nrm.extend_from_slice(&[n.x as f32, n.y as f32, n.z as f32]);
    }
    feats.push(f);
    frame
}

fn gaussian(rng: &mut StdRng, n: usize) -> Vec<f32> {
    (0..n).map(|_| StandardNormal.sample(rng)).collect()
}

/// The geometric losses of grasp vectors `xh` against targets `x` (see module docs):
/// (keypoints cm², penetration cm, contact cm).
pub struct Geometry<'a> {
    pub fk: &'a TchFk,
    pub lo: Tensor,
    pub hi: Tensor,
    /// Sphere radii `[1, S]` (m).
    pub radii: Tensor,
}

impl<'a> Geometry<'a> {
    /// For a hand's keypoints and grasp coding.
    pub fn new(fk: &'a TchFk, coding: &GraspCoding) -> Geometry<'a> {
        let row = |v: &[f64]| Tensor::from_slice(&v.iter().map(|&x| x as f32).collect::<Vec<_>>()).view([1, -1]);
        Geometry {
            fk,
            lo: row(&coding.lo),
            hi: row(&coding.hi),
            radii: row(&fk.keypoints.radii),
        }
    }
    /// Skeleton keypoints (joint origins and fingertips, `[B, S, 3]`, m) of grasp vectors.
    pub fn skeleton(&self, x: &Tensor) -> Tensor {
        let (r, t, th) = decode_tensor(x, &self.lo, &self.hi);
        self.fk
            .keypoints(&r, &t, &th)
            .narrow(1, 0, self.fk.keypoints.skeleton as i64)
    }
    /// `points`, `normals`: `[B, P, 3]` in the cloud frame (metres).
    pub fn losses(&self, xh: &Tensor, x: &Tensor, points: &Tensor, normals: &Tensor) -> (Tensor, Tensor, Tensor) {
        let (r, t, th) = decode_tensor(xh, &self.lo, &self.hi);
        let kh = self.fk.keypoints(&r, &t, &th);
        let (r0, t0, th0) = decode_tensor(x, &self.lo, &self.hi);
        let k0 = self.fk.keypoints(&r0, &t0, &th0).detach();
        let s = self.fk.keypoints.skeleton as i64;
        let n = kh.size()[1];
        let kp = ((kh.narrow(1, 0, s) - k0.narrow(1, 0, s)) * 100.0)
            .square()
            .sum_dim_intlist([2].as_slice(), false, Kind::Float)
            .mean(Kind::Float);
        // penetration of the spheres
        let sph = kh.narrow(1, s, n - s);
        let d = Tensor::cdist(&sph, points, 2.0, None::<i64>);
        let nn = d.argmin(2, false); // [B, S]
        let idx = nn.unsqueeze(-1).expand([-1, -1, 3], false);
        let q = points.gather(1, &idx, false);
        let nq = normals.gather(1, &idx, false);
        let signed = ((&sph - q) * nq).sum_dim_intlist([2].as_slice(), false, Kind::Float);
        let pen = ((&self.radii - signed).relu() * 100.0).mean(Kind::Float);
        // fingertips (after the joint origins in the skeleton)
        let nj = self.fk.keypoints.joints as i64;
        let tips = kh.narrow(1, nj, s - nj);
        let dt = Tensor::cdist(&tips, points, 2.0, None::<i64>).amin([2].as_slice(), false);
        let contact = ((dt - 0.005).relu() * 100.0).mean(Kind::Float);
        (kp, pen, contact)
    }
}

/// Quality of the model's own samples — noise to grasp, as the proposer draws them — on a
/// fixed check set: `eval_clouds` dataset clouds, each under one random point subset and
/// rotation, `eval_samples` samples each from fixed noise (all drawn from `seed ⊕`
/// [`EVAL_SEED`], so the training stream is the same with or without the check). A CVAE
/// whose posterior strays far from its prior (a large KL) reconstructs well and samples
/// badly; the training losses do not show it, these figures do. The clouds are training
/// clouds: this measures sampling, not generalization to new objects (`bench` does that).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleLog {
    /// Mean over samples of the RMS distance (cm) of the skeleton keypoints (joint origins
    /// and fingertips) to those of the nearest dataset grasp of the same cloud.
    pub nearest_cm: f64,
    /// Mean RMS keypoint distance (cm) between two samples of the same cloud (0: collapse).
    pub spread_cm: f64,
    /// The samples' penetration and contact losses (as in training, cm).
    pub penetration_cm: f64,
    pub contact_cm: f64,
}

/// Seed offset of the sample-quality check set.
pub const EVAL_SEED: u64 = 0x5A3B_1E0F_0C4E_C4E5;

/// The fixed check set of [`SampleLog`].
struct EvalSet {
    /// `[E, P, 7]` cloud features.
    clouds: Tensor,
    /// `[E·k, P, 3]` points and normals in the model frame, each cloud's repeated `k` times.
    points: Tensor,
    normals: Tensor,
    /// `[E·k, noise_dim]`.
    noise: Tensor,
    /// Per cloud, `[G, S, 3]` skeleton keypoints of its dataset grasps (m).
    truth: Vec<Tensor>,
    k: i64,
}

impl EvalSet {
    fn new(data: &TrainData, p: &TrainParams, coding: &GraspCoding, geo: &Geometry, noise_dim: i64) -> EvalSet {
        let mut rng = StdRng::seed_from_u64(p.seed ^ EVAL_SEED);
        let picked = subset(&mut rng, data.clouds.len(), p.eval_clouds.max(1));
        let (mut feats, mut pts, mut nrm, mut truth) = (vec![], vec![], vec![], vec![]);
        for &ci in &picked {
            let (cl, r) = sample_cloud(&mut rng, &data.clouds[ci], p.points, true);
            let frame = push_cloud(&cl, p.canonical, &mut feats, &mut pts, &mut nrm);
            let xs: Vec<f32> = data
                .grasps
                .iter()
                .filter(|(c, _)| *c == ci)
                .flat_map(|(_, g)| coding.encode(&rotate_pose(g, &r), &frame))
                .collect();
            let x = Tensor::from_slice(&xs).view([-1, coding.len() as i64]);
            truth.push(tch::no_grad(|| geo.skeleton(&x)));
        }
        let (e, k, np) = (picked.len() as i64, p.eval_samples.max(1) as i64, p.points as i64);
        let rep = |v: &[f32]| {
            Tensor::from_slice(v)
                .view([e, np, 3])
                .repeat_interleave_self_int(k, 0, None)
        };
        EvalSet {
            clouds: batch_clouds(&feats, p.points, Device::Cpu),
            points: rep(&pts),
            normals: rep(&nrm),
            noise: Tensor::from_slice(&gaussian(&mut rng, (e * k * noise_dim) as usize)).view([e * k, noise_dim]),
            truth,
            k,
        }
    }

    fn measure(&self, model: &Model, geo: &Geometry) -> SampleLog {
        tch::no_grad(|| {
            let code = model.encode(&self.clouds).repeat_interleave_self_int(self.k, 0, None);
            let xh = model.sample_from(&code, &self.noise);
            let (_, pen, con) = geo.losses(&xh, &xh, &self.points, &self.normals);
            let kh = geo.skeleton(&xh);
            let rms = |a: &Tensor, b: &Tensor| {
                // [A, S, 3] × [B, S, 3] → [A, B] RMS distances in cm
                (a.unsqueeze(1) - b.unsqueeze(0))
                    .square()
                    .sum_dim_intlist([3].as_slice(), false, Kind::Float)
                    .mean_dim([2].as_slice(), false, Kind::Float)
                    .sqrt()
                    * 100.0
            };
            let (mut near, mut spread) = (0.0, 0.0);
            for (i, t) in self.truth.iter().enumerate() {
                let s = kh.narrow(0, i as i64 * self.k, self.k);
                near += rms(&s, t)
                    .amin([1].as_slice(), false)
                    .mean(Kind::Float)
                    .double_value(&[]);
                if self.k > 1 {
                    let d = rms(&s, &s).sum(Kind::Float).double_value(&[]);
                    spread += d / (self.k * (self.k - 1)) as f64;
                }
            }
            let n = self.truth.len().max(1) as f64;
            SampleLog {
                nearest_cm: near / n,
                spread_cm: spread / n,
                penetration_cm: pen.double_value(&[]),
                contact_cm: con.double_value(&[]),
            }
        })
    }
}

/// The sample check ([`SampleLog`]) of a trained model on `data` with `p`'s check settings
/// (`seed`, `points`, `eval_clouds`, `eval_samples`): the figures its training log's last
/// epoch would show for this data.
pub fn check_samples(loaded: &Loaded, hand: &HandModel, data: &TrainData, p: &TrainParams) -> Result<SampleLog> {
    let dofs: Vec<String> = hand.dofs.iter().map(|d| d.name.clone()).collect();
    if dofs != data.dofs || dofs != loaded.config.dofs {
        return Err(Error::Config(
            "the dataset's, the model's and the hand's DoFs differ".into(),
        ));
    }
    let coding = loaded.config.coding();
    let fk = TchFk::new(hand, Device::Cpu);
    let geo = Geometry::new(&fk, &coding);
    let p = TrainParams {
        points: loaded.config.points,
        canonical: loaded.config.canonical,
        ..p.clone()
    };
    let check = EvalSet::new(data, &p, &coding, &geo, loaded.model.noise_dim(&loaded.config));
    Ok(check.measure(&loaded.model, &geo))
}

/// Train a model on `data` for `hand` (whose DoFs must be the data's).
pub fn train(
    data: &TrainData,
    hand: &HandModel,
    p: &TrainParams,
    progress: &dyn Fn(&EpochLog),
) -> Result<(Loaded, TrainLog)> {
    p.validate()?;
    let dofs: Vec<String> = hand.dofs.iter().map(|d| d.name.clone()).collect();
    if dofs != data.dofs {
        return Err(Error::Config(format!(
            "the dataset's DoFs ({}) are not the hand's ({})",
            data.dofs.len(),
            dofs.len()
        )));
    }
    let t0 = std::time::Instant::now();
    tch::set_num_threads(p.torch_threads);
    tch::manual_seed(p.seed as i64);
    let device = Device::Cpu;
    let coding = GraspCoding::new(hand);
    let config = ModelConfig {
        kind: p.model,
        points: p.points,
        feature: p.feature,
        hidden: p.hidden,
        latent: p.latent,
        diffusion_steps: p.diffusion_steps,
        sampling_steps: p.sampling_steps,
        dofs,
        lo: coding.lo.clone(),
        hi: coding.hi.clone(),
        hand: hand.name.clone(),
        canonical: p.canonical,
    };
    let vs = nn::VarStore::new(device);
    let model = Model::new(&vs.root(), &config);
    let mut opt = nn::Adam::default()
        .build(&vs, p.lr)
        .map_err(|e| Error::Config(format!("optimizer: {e}")))?;
    let fk = TchFk::new(hand, device);
    let geo = Geometry::new(&fk, &coding);
    let mut rng = StdRng::seed_from_u64(p.seed);
    let g = config.grasp_dim();
    let mut log = TrainLog {
        params: p.clone(),
        grasps: data.grasps.len(),
        units: data.units,
        objects: data.objects.clone(),
        epochs: vec![],
        wall_s: 0.0,
    };
    let check = EvalSet::new(data, p, &coding, &geo, model.noise_dim(&config));
    for epoch in 0..p.epochs {
        let order = subset(&mut rng, data.grasps.len(), data.grasps.len());
        let mut sums = [0.0f64; 6];
        let mut nb = 0usize;
        for chunk in order.chunks(p.batch) {
            let b = chunk.len();
            let mut feats = Vec::with_capacity(b);
            let mut pts = Vec::with_capacity(b * p.points * 3);
            let mut nrm = Vec::with_capacity(b * p.points * 3);
            let mut xs = Vec::with_capacity(b * g as usize);
            for &gi in chunk {
                let (ci, pose) = &data.grasps[gi];
                let seen = match data.views.get(*ci) {
                    Some(Some(v)) if p.view_share > 0.0 && rng.random_bool(p.view_share) => v,
                    _ => &data.clouds[*ci],
                };
                let (cl, r) = sample_cloud(&mut rng, seen, p.points, p.augment_rotation);
                let frame = push_cloud(&cl, p.canonical, &mut feats, &mut pts, &mut nrm);
                xs.extend(coding.encode(&rotate_pose(pose, &r), &frame));
            }
            let clouds = batch_clouds(&feats, p.points, device);
            let points = Tensor::from_slice(&pts).view([b as i64, p.points as i64, 3]);
            let normals = Tensor::from_slice(&nrm).view([b as i64, p.points as i64, 3]);
            let x = Tensor::from_slice(&xs).view([b as i64, g]);
            let (total, parts) = match &model {
                Model::Cvae(m) => {
                    let eps = Tensor::from_slice(&gaussian(&mut rng, b * config.latent as usize))
                        .view([b as i64, config.latent]);
                    let (xh, mu, logvar) = m.forward_train(&clouds, &x, &eps);
                    let (kp, pen, con) = geo.losses(&xh, &x, &points, &normals);
                    let par = (&xh - &x).square().mean(Kind::Float);
                    let kl = Cvae::kl(&mu, &logvar);
                    let total = &kp + &par * p.w_param + &pen * p.w_pen + &con * p.w_contact + &kl * p.beta_kl;
                    (total, [kp, par, pen, con, kl])
                }
                Model::Diffusion(m) => {
                    let noise = Tensor::from_slice(&gaussian(&mut rng, b * g as usize)).view([b as i64, g]);
                    let ts: Vec<usize> = (0..b).map(|_| rng.random_range(0..config.diffusion_steps)).collect();
                    let (e, x0h) = m.forward_train(&clouds, &x, &noise, &ts);
                    let noise_loss = (&e - &noise).square().mean(Kind::Float);
                    let (kp, pen, con) = geo.losses(&x0h, &x, &points, &normals);
                    let par = (&x0h - &x).square().mean(Kind::Float);
                    let total = &noise_loss + (&kp + &pen * p.w_pen + &con * p.w_contact) * p.w_geometry;
                    (total, [kp, par, pen, con, noise_loss])
                }
            };
            opt.backward_step(&total);
            sums[0] += total.double_value(&[]);
            for (k, t) in parts.iter().enumerate() {
                sums[k + 1] += t.double_value(&[]);
            }
            nb += 1;
        }
        let m = |k: usize| sums[k] / nb.max(1) as f64;
        let mut e = EpochLog {
            epoch,
            total: m(0),
            keypoints_cm2: m(1),
            params: m(2),
            penetration_cm: m(3),
            contact_cm: m(4),
            kl_or_noise: m(5),
            wall_s: t0.elapsed().as_secs_f64(),
            sample: None,
        };
        let last = epoch + 1 == p.epochs;
        if last || (p.eval_every > 0 && (epoch + 1).is_multiple_of(p.eval_every)) {
            e.sample = Some(check.measure(&model, &geo));
        }
        if !e.total.is_finite() {
            return Err(Error::Config(format!(
                "training diverged at epoch {epoch} (loss {})",
                e.total
            )));
        }
        progress(&e);
        log.epochs.push(e);
    }
    log.wall_s = t0.elapsed().as_secs_f64();
    Ok((Loaded { config, model, vs }, log))
}

/// Plot the loss curves of a training log (total and its parts, log scale) as a PNG.
pub fn plot_log(log: &TrainLog, path: &Path) -> Result<()> {
    use plotters::prelude::*;
    crate::eval::plots::font();
    type Series = (&'static str, fn(&EpochLog) -> f64, RGBColor);
    let series: [Series; 5] = [
        ("total", |e| e.total, BLACK),
        ("keypoints (cm²)", |e| e.keypoints_cm2, BLUE),
        ("penetration (cm)", |e| e.penetration_cm, RED),
        ("contact (cm)", |e| e.contact_cm, GREEN),
        ("KL / noise", |e| e.kl_or_noise, MAGENTA),
    ];
    crate::atomic::write_with(path, |tmp| {
        let root = BitMapBackend::new(tmp, (800, 500)).into_drawing_area();
        let err = |e: &dyn std::fmt::Display| Error::Plot(format!("{}: {e}", path.display()));
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let vals: Vec<f64> = log
            .epochs
            .iter()
            .flat_map(|e| series.iter().map(move |s| (s.1)(e)))
            .filter(|v| *v > 0.0 && v.is_finite())
            .collect();
        let lo = vals.iter().copied().fold(f64::INFINITY, f64::min).max(1e-6);
        let hi = vals.iter().copied().fold(0.0, f64::max).max(lo * 10.0);
        let n = log.epochs.len().max(2);
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{} training loss", log.params.model.name()), ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(0usize..n, (lo..hi).log_scale())
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("epoch")
            .y_desc("loss (batch mean)")
            .draw()
            .map_err(|e| err(&e))?;
        for (name, f, color) in series {
            chart
                .draw_series(LineSeries::new(
                    log.epochs.iter().map(|e| (e.epoch, f(e).max(lo))),
                    color.stroke_width(2),
                ))
                .map_err(|e| err(&e))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
        Ok(())
    })
}
