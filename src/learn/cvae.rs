//! Part-conditioned CVAE (after GraspTTA's GraspCVAE): the PointNet code `f` of the cloud and
//! request conditions both halves.
//! - Encoder `q(z | x, f)`: MLP `[f, x] → hidden → hidden → (μ, log σ²)`, latent `latent`.
//! - Decoder `p(x | z, f)`: MLP `[f, z] → hidden → hidden → x`.
//!
//! Training (see [`super::train`]): `z = μ + σ ε` (reparameterization, ε from our seeded RNG),
//! loss = keypoint reconstruction + penetration + contact ([`super::train`]) + β·KL with
//! `KL = −½ Σ (1 + log σ² − μ² − σ²)` per sample. Sampling: `z ~ N(0, I)`, decode.
use super::net::{ModelConfig, PointNet, mlp};
use tch::nn::{self, Module};
use tch::{Kind, Tensor};

pub struct Cvae {
    pub enc: PointNet,
    q: nn::Sequential,
    mu: nn::Linear,
    logvar: nn::Linear,
    dec: nn::Sequential,
    pub latent: i64,
}

impl Cvae {
    pub fn new(root: &nn::Path, c: &ModelConfig) -> Cvae {
        let g = c.grasp_dim();
        Cvae {
            enc: PointNet::new(root / "encoder", c.feature),
            q: mlp(root / "q", &[c.feature + g, c.hidden, c.hidden]),
            mu: nn::linear(root / "mu", c.hidden, c.latent, Default::default()),
            logvar: nn::linear(root / "logvar", c.hidden, c.latent, Default::default()),
            dec: mlp(root / "decoder", &[c.feature + c.latent, c.hidden, c.hidden, g]),
            latent: c.latent,
        }
    }
    /// Reconstruction `x̂`, `μ`, `log σ²` for clouds `[B,P,7]`, grasps `[B,G]`, noise `[B,L]`.
    pub fn forward_train(&self, clouds: &Tensor, x: &Tensor, eps: &Tensor) -> (Tensor, Tensor, Tensor) {
        let f = self.enc.forward(clouds);
        let h = self.q.forward(&Tensor::cat(&[&f, x], 1)).relu();
        let mu = h.apply(&self.mu);
        let logvar = h.apply(&self.logvar).clamp(-10.0, 10.0);
        let z = &mu + (&logvar * 0.5).exp() * eps;
        let xh = self.dec.forward(&Tensor::cat(&[&f, &z], 1));
        (xh, mu, logvar)
    }
    /// KL divergence to N(0, I), mean over the batch.
    pub fn kl(mu: &Tensor, logvar: &Tensor) -> Tensor {
        let k = (logvar.exp() + mu.square() - 1.0 - logvar).sum_dim_intlist([1].as_slice(), false, Kind::Float) * 0.5;
        k.mean(Kind::Float)
    }
    /// Grasp vectors for clouds `[B,P,7]` and latents `[B,L]`.
    pub fn sample(&self, clouds: &Tensor, z: &Tensor) -> Tensor {
        self.sample_from(&self.enc.forward(clouds), z)
    }
    /// Grasp vectors for cloud codes `f [B,F]` and latents `[B,L]`.
    pub fn sample_from(&self, f: &Tensor, z: &Tensor) -> Tensor {
        self.dec.forward(&Tensor::cat(&[f, z], 1))
    }
}
