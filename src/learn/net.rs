//! Shared pieces of the models: the PointNet encoder of the part-labelled cloud, MLPs, the
//! model settings, batched tensors of clouds and grasps, the differentiable decoding of a
//! grasp vector, and checkpoints (our safetensors with the settings in the metadata).
//!
//! ## Cloud features (per point, 7 numbers)
//! `[(p − c) / 0.1 m (3), n (3), channel (1)]`, `c` the cloud centroid, `n` the outward
//! normal, channel +1 requested / −1 avoided / 0 other ([`super::data::Cloud`]).
//!
//! ## Encoder (PointNet, Qi et al. 2017)
//! Shared per-point layers 7 → 64 → 128 → `feature` (ReLU between), max-pooled over the
//! points: a `feature`-long code of the cloud and request.
use super::data::Cloud;
use super::{CloudFrame, GraspCoding};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use tch::nn;
use tch::{Device, Kind, Tensor};

/// Per-point input features.
pub const POINT_FEATURES: i64 = 7;

/// Which model a checkpoint holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    Cvae,
    Diffusion,
}

impl ModelKind {
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Cvae => "cvae",
            ModelKind::Diffusion => "diffusion",
        }
    }
}

/// Architecture and coding of a model (stored in its checkpoint).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    pub kind: ModelKind,
    /// Cloud points the model is fed.
    pub points: usize,
    /// Encoder output size.
    pub feature: i64,
    /// Hidden width of the MLPs.
    pub hidden: i64,
    /// CVAE latent size.
    pub latent: i64,
    /// Diffusion: training steps T and DDIM sampling steps.
    pub diffusion_steps: usize,
    pub sampling_steps: usize,
    /// DoF names, limits (the grasp vector's joint coding).
    pub dofs: Vec<String>,
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
    pub hand: String,
    /// Clouds and grasps in the cloud's canonical frame ([`super::CloudFrame`]); false in
    /// checkpoints from before it (centred frame).
    #[serde(default)]
    pub canonical: bool,
}

impl ModelConfig {
    pub fn grasp_dim(&self) -> i64 {
        9 + self.dofs.len() as i64
    }
    pub fn coding(&self) -> GraspCoding {
        GraspCoding {
            lo: self.lo.clone(),
            hi: self.hi.clone(),
        }
    }
}

/// PointNet encoder.
#[derive(Debug)]
pub struct PointNet {
    l1: nn::Linear,
    l2: nn::Linear,
    l3: nn::Linear,
}

impl PointNet {
    pub fn new(vs: nn::Path, feature: i64) -> PointNet {
        PointNet {
            l1: nn::linear(&vs / "l1", POINT_FEATURES, 64, Default::default()),
            l2: nn::linear(&vs / "l2", 64, 128, Default::default()),
            l3: nn::linear(&vs / "l3", 128, feature, Default::default()),
        }
    }
    /// Per-point features of the second layer `[B, P, 128]` and the code `[B, feature]`
    /// (the segmenter's inputs, [`super::segment`]).
    pub fn forward_points(&self, x: &Tensor) -> (Tensor, Tensor) {
        let h = x.apply(&self.l1).relu().apply(&self.l2).relu();
        let g = h.apply(&self.l3).amax([1].as_slice(), false);
        (h, g)
    }
    /// `[B, P, 7]` → `[B, feature]`.
    pub fn forward(&self, x: &Tensor) -> Tensor {
        let h = x.apply(&self.l1).relu().apply(&self.l2).relu().apply(&self.l3);
        h.amax([1].as_slice(), false)
    }
}

/// An MLP `dims[0] → … → dims[last]`, ReLU between layers (not after the last).
pub fn mlp(vs: nn::Path, dims: &[i64]) -> nn::Sequential {
    let mut s = nn::seq();
    for i in 0..dims.len() - 1 {
        s = s.add(nn::linear(
            &vs / format!("l{i}"),
            dims[i],
            dims[i + 1],
            Default::default(),
        ));
        if i + 2 < dims.len() {
            s = s.add_fn(|x| x.relu());
        }
    }
    s
}

/// Cloud features `[P, 7]` (row-major) in the model frame ([`super::CloudFrame`], the
/// canonical one when `canonical`): position / 0.1 m, normal, request channel; and the frame.
pub fn cloud_features(c: &Cloud, canonical: bool) -> (Vec<f32>, CloudFrame) {
    let f = CloudFrame::of(&c.points, canonical);
    let mut out = Vec::with_capacity(c.points.len() * 7);
    for i in 0..c.points.len() {
        let p = f.point_in(&c.points[i]) / super::TRANSLATION_SCALE;
        let n = f.vector_in(&c.normals[i]);
        out.extend_from_slice(&[
            p.x as f32,
            p.y as f32,
            p.z as f32,
            n.x as f32,
            n.y as f32,
            n.z as f32,
            c.channel[i],
        ]);
    }
    (out, f)
}

/// Stack `[P, 7]` feature rows of equal `P` into `[B, P, 7]`.
pub fn batch_clouds(rows: &[Vec<f32>], points: usize, device: Device) -> Tensor {
    let flat: Vec<f32> = rows.iter().flatten().copied().collect();
    Tensor::from_slice(&flat)
        .view([rows.len() as i64, points as i64, POINT_FEATURES])
        .to_device(device)
}

/// Grasp vectors → (R `[B,3,3]`, t `[B,3]` in the cloud frame, metres, θ `[B,D]` radians),
/// differentiably (Gram–Schmidt on the 6-D rotation; joints unclamped).
pub fn decode_tensor(x: &Tensor, lo: &Tensor, hi: &Tensor) -> (Tensor, Tensor, Tensor) {
    let t = x.narrow(1, 0, 3) * super::TRANSLATION_SCALE;
    let a = x.narrow(1, 3, 3);
    let b = x.narrow(1, 6, 3);
    let e1 = &a / (a.norm_scalaropt_dim(2.0, [1].as_slice(), true) + 1e-6);
    let proj = (&e1 * &b).sum_dim_intlist([1].as_slice(), true, Kind::Float);
    let y = &b - &e1 * proj;
    let e2 = &y / (y.norm_scalaropt_dim(2.0, [1].as_slice(), true) + 1e-6);
    let e3 = e1.cross(&e2, 1);
    let r = Tensor::stack(&[e1, e2, e3], 2);
    let u = x.narrow(1, 9, x.size()[1] - 9);
    let theta = lo + (u + 1.0) * 0.5 * (hi - lo);
    (r, t, theta)
}

/// One of the two models.
pub enum Model {
    Cvae(super::cvae::Cvae),
    Diffusion(super::diffusion::Diffusion),
}

impl Model {
    /// Build the model's variables under `root`.
    pub fn new(root: &nn::Path, c: &ModelConfig) -> Model {
        match c.kind {
            ModelKind::Cvae => Model::Cvae(super::cvae::Cvae::new(root, c)),
            ModelKind::Diffusion => Model::Diffusion(super::diffusion::Diffusion::new(root, c)),
        }
    }
    /// Size of the noise a sample starts from (CVAE: latent; diffusion: the grasp vector).
    pub fn noise_dim(&self, c: &ModelConfig) -> i64 {
        match self {
            Model::Cvae(_) => c.latent,
            Model::Diffusion(_) => c.grasp_dim(),
        }
    }
    /// Grasp vectors `[B,G]` for clouds `[B,P,7]` and noise `[B, noise_dim]`.
    pub fn sample(&self, clouds: &Tensor, noise: &Tensor) -> Tensor {
        self.sample_from(&self.encode(clouds), noise)
    }
    /// The cloud code `[B, feature]` of clouds `[B,P,7]`.
    pub fn encode(&self, clouds: &Tensor) -> Tensor {
        match self {
            Model::Cvae(m) => m.enc.forward(clouds),
            Model::Diffusion(m) => m.enc.forward(clouds),
        }
    }
    /// Grasp vectors `[B,G]` for cloud codes `[B, feature]` and noise `[B, noise_dim]`.
    pub fn sample_from(&self, f: &Tensor, noise: &Tensor) -> Tensor {
        match self {
            Model::Cvae(m) => m.sample_from(f, noise),
            Model::Diffusion(m) => m.sample_from(f, noise),
        }
    }
}

/// A model with its variables.
pub struct Loaded {
    pub config: ModelConfig,
    pub model: Model,
    pub vs: nn::VarStore,
}

const CHECKPOINT_FORMAT: &str = "dexgrasp.model/1";

/// Save the variables and settings as one safetensors file (F32 tensors; metadata `format`,
/// `config` JSON, plus `extra`), atomically.
pub fn save_checkpoint(
    path: &Path,
    config: &ModelConfig,
    vs: &nn::VarStore,
    extra: &BTreeMap<String, String>,
) -> Result<()> {
    write_checkpoint(path, CHECKPOINT_FORMAT, config, vs, extra)
}

/// Write `vs`'s variables (F32 tensors) with metadata `format`, `config` (JSON) and `extra`
/// as one safetensors file, atomically: the layout of every checkpoint of ours (the
/// proposers', [`save_checkpoint`]; the segmenter's, [`super::segment::Segmenter::save`]).
pub fn write_checkpoint<C: Serialize>(
    path: &Path,
    format: &str,
    config: &C,
    vs: &nn::VarStore,
    extra: &BTreeMap<String, String>,
) -> Result<()> {
    use super::data::{Array, Values};
    let mut t = BTreeMap::new();
    for (name, v) in vs.variables() {
        let shape: Vec<usize> = v.size().iter().map(|&d| d as usize).collect();
        let vals = Vec::<f32>::try_from(v.to_kind(Kind::Float).to_device(Device::Cpu).view([-1]))
            .map_err(|e| Error::Config(format!("tensor {name}: {e}")))?;
        t.insert(name, Array::new(shape, Values::F32(vals)));
    }
    let mut meta = extra.clone();
    meta.insert("format".into(), format.into());
    meta.insert("config".into(), serde_json::to_string(config).unwrap_or_default());
    super::data::write_safetensors(path, &t, &meta)
}

/// The settings of a parsed checkpoint: its metadata's `format` must be `format` and its
/// `config` parse as `C`; `bad` words the error.
pub fn checkpoint_config<C: serde::de::DeserializeOwned>(
    meta: &BTreeMap<String, String>,
    format: &str,
    bad: &dyn Fn(String) -> Error,
) -> Result<C> {
    if meta.get("format").map(String::as_str) != Some(format) {
        return Err(bad(format!("format is {:?}, expected {format}", meta.get("format"))));
    }
    serde_json::from_str(meta.get("config").map(String::as_str).unwrap_or("")).map_err(|e| bad(format!("config: {e}")))
}

/// Fill every variable of `vs` from a checkpoint's `tensors` (each present with its shape,
/// no tensor left over), on `device`; `bad` words the error.
pub fn fill_variables(
    vs: &nn::VarStore,
    tensors: &BTreeMap<String, super::data::Array>,
    device: Device,
    bad: &dyn Fn(String) -> Error,
) -> Result<()> {
    let mut vars = vs.variables();
    if vars.len() != tensors.len() {
        return Err(bad(format!(
            "{} tensors, the model has {} variables",
            tensors.len(),
            vars.len()
        )));
    }
    tch::no_grad(|| -> Result<()> {
        for (name, var) in vars.iter_mut() {
            let a = tensors
                .get(name)
                .ok_or_else(|| bad(format!("variable {name} missing")))?;
            let shape: Vec<i64> = a.shape.iter().map(|&d| d as i64).collect();
            if shape != var.size() {
                return Err(bad(format!("variable {name}: shape {shape:?}, model {:?}", var.size())));
            }
            var.copy_(&Tensor::from_slice(&a.to_f32()).view(shape.as_slice()).to_device(device));
        }
        Ok(())
    })
}

/// Parse a checkpoint: settings, tensors and metadata; `build` makes the model's variables
/// in a fresh store, which are then filled (every variable must be present with its shape).
pub fn load_checkpoint(bytes: &[u8], path: &Path, device: Device) -> Result<(Loaded, BTreeMap<String, String>)> {
    let (tensors, meta) = super::data::parse_safetensors(bytes, path)?;
    let bad = |m: String| Error::malformed("model checkpoint", path, m);
    let config: ModelConfig = checkpoint_config(&meta, CHECKPOINT_FORMAT, &bad)?;
    let vs = nn::VarStore::new(device);
    let model = Model::new(&vs.root(), &config);
    fill_variables(&vs, &tensors, device, &bad)?;
    Ok((Loaded { config, model, vs }, meta))
}
