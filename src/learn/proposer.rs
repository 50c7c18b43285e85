//! The learned proposers: a checkpoint ([`super::net`]) answering [`super::Proposer`].
//!
//! For a request, the object's cloud ([`super::data::object_cloud`]: `points` farthest-point
//! samples with the request's channel, object frame) is encoded once (batch of one) and its
//! code shared by every candidate; candidate `i` starts
//! from its own noise (a Gaussian vector drawn from a `StdRng` seeded by
//! `candidate_seed(seed ⊕ 0x5EED_1EA2, i)`); candidates are decoded in aligned batches of
//! [`CHUNK`] (candidates `64c … 64c + 63`, whatever range was asked) with libtorch on one
//! intra-op thread — so a candidate's proposal is the same bytes for any thread count and
//! however the driver's rounds split the candidates.
//! Poses come back in the object frame; joints are clamped to their limits.
//!
//! Bundled checkpoints (trained by `experiments/train/`) are embedded in the binary
//! ([`bundled`]).
use super::data::object_cloud;
use super::net::{Loaded, ModelKind, batch_clouds, cloud_features, load_checkpoint};
use super::{GraspCoding, Proposer};
use crate::error::{Error, Result};
use crate::hand::{HandModel, HandPose};
use crate::math::candidate_seed;
use crate::object::Object;
use crate::object::parts::PartRequest;
use rand::SeedableRng;
use rand::rngs::StdRng;
use rand_distr::{Distribution, StandardNormal};
use std::path::Path;
use std::sync::Mutex;
use tch::{Device, Tensor};

/// Candidates decoded per batch (see [`LearnedProposer::propose`]'s source).
pub const CHUNK: usize = 64;

/// A loaded model as a proposer.
pub struct LearnedProposer {
    // libtorch modules are not Sync in tch's types; calls are serialized (one batch each)
    inner: Mutex<Loaded>,
    pub kind: ModelKind,
    pub source: String,
    pub config: super::net::ModelConfig,
}

impl LearnedProposer {
    /// From checkpoint bytes (`path` names them in errors).
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<LearnedProposer> {
        let (loaded, _) = load_checkpoint(bytes, path, Device::Cpu)?;
        Ok(LearnedProposer {
            kind: loaded.config.kind,
            config: loaded.config.clone(),
            inner: Mutex::new(loaded),
            source: path.display().to_string(),
        })
    }
    /// From a checkpoint file.
    pub fn load(path: &Path) -> Result<LearnedProposer> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Self::from_bytes(&bytes, path)
    }
    /// Check the model was trained for this hand.
    pub fn check_hand(&self, hand: &HandModel) -> Result<()> {
        let dofs: Vec<String> = hand.dofs.iter().map(|d| d.name.clone()).collect();
        if dofs != self.config.dofs {
            return Err(Error::Config(format!(
                "model {} was trained for hand '{}' ({} DoFs), not '{}' ({} DoFs)",
                self.source,
                self.config.hand,
                self.config.dofs.len(),
                hand.name,
                dofs.len()
            )));
        }
        Ok(())
    }
}

impl Proposer for LearnedProposer {
    fn name(&self) -> String {
        self.kind.name().into()
    }
    fn propose(
        &self,
        hand: &HandModel,
        obj: &Object,
        req: &PartRequest,
        seed: u64,
        first: usize,
        n: usize,
    ) -> Result<Vec<HandPose>> {
        self.check_hand(hand)?;
        if n == 0 {
            return Ok(vec![]);
        }
        let inner = self.inner.lock().unwrap_or_else(|e| e.into_inner());
        let cfg = &inner.config;
        let cloud = object_cloud(obj, req, cfg.points);
        let p = cloud.points.len();
        let (feat, frame) = cloud_features(&cloud, cfg.canonical);
        let dim = inner.model.noise_dim(cfg) as usize;
        // whole aligned chunks of CHUNK candidates: a candidate's row is always computed in the
        // same batch (GEMM results depend on the batch shape in the last bits)
        let (c0, c1) = (first / CHUNK, (first + n - 1) / CHUNK);
        let threads = tch::get_num_threads();
        tch::set_num_threads(1);
        let mut flat: Vec<f32> = Vec::with_capacity((c1 - c0 + 1) * CHUNK * cfg.grasp_dim() as usize);
        // the cloud is the same for every candidate: encoded once (batch 1), its code repeated
        let code = tch::no_grad(|| inner.model.encode(&batch_clouds(&[feat], p, Device::Cpu)));
        let code = code.expand([CHUNK as i64, -1], false).contiguous();
        for c in c0..=c1 {
            let mut noise = Vec::with_capacity(CHUNK * dim);
            for i in c * CHUNK..(c + 1) * CHUNK {
                let mut rng = StdRng::seed_from_u64(candidate_seed(seed ^ 0x5EED_1EA2, i));
                noise.extend((0..dim).map(|_| -> f32 { StandardNormal.sample(&mut rng) }));
            }
            let out = tch::no_grad(|| {
                let z = Tensor::from_slice(&noise).view([CHUNK as i64, dim as i64]);
                inner.model.sample_from(&code, &z)
            });
            match Vec::<f32>::try_from(out.view([-1])) {
                Ok(v) => flat.extend(v),
                Err(e) => {
                    tch::set_num_threads(threads);
                    return Err(Error::Config(format!("model output: {e}")));
                }
            }
        }
        tch::set_num_threads(threads);
        let skip = first - c0 * CHUNK;
        let coding: GraspCoding = cfg.coding();
        let g = cfg.grasp_dim() as usize;
        Ok(flat
            .chunks_exact(g)
            .skip(skip)
            .take(n)
            .map(|v| coding.decode(v, &frame))
            .collect())
    }
}

/// The checkpoints built into the binary (`models/*.safetensors`), by kind; `None` when this
/// build bundles none of that kind.
pub fn bundled(kind: ModelKind) -> Option<&'static [u8]> {
    match kind {
        ModelKind::Cvae => BUNDLED_CVAE,
        ModelKind::Diffusion => BUNDLED_DIFFUSION,
    }
}

const BUNDLED_CVAE: Option<&[u8]> = Some(include_bytes!("../../models/cvae.safetensors"));
const BUNDLED_DIFFUSION: Option<&[u8]> = Some(include_bytes!("../../models/diffusion.safetensors"));
