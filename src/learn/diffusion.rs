//! Part-conditioned diffusion over the grasp vector (DDPM training, DDIM sampling, as
//! DexLearn / DexGraspAnything do), with the same PointNet encoder.
//!
//! - Schedule: `T = diffusion_steps` steps, linear `β_t` from 1e-4 to 0.02 · (1000 / T)
//!   (so `ᾱ_T` ≈ 0 for small T as for DDPM's 1000), `ᾱ_t = Π_{s ≤ t} (1 − β_s)`.
//! - Training: `x_t = √ᾱ_t x₀ + √(1 − ᾱ_t) ε`, `t ~ U{0..T−1}`, loss `‖ε − ε_θ(x_t, t, f)‖²`
//!   (plus the geometric losses on the implied `x̂₀`, [`super::train`]).
//! - `ε_θ`: MLP `[f, x_t, sinusoidal embedding of t (64)] → hidden → hidden → hidden → G`.
//! - Sampling (DDIM, η = 0, deterministic given `x_T`): `sampling_steps` evenly spaced
//!   timesteps from T − 1 to 0; `x̂₀ = (x_t − √(1 − ᾱ_t) ε_θ) / √ᾱ_t` clamped to the grasp
//!   vector's range ([`clamp_x0`]: ±3 for the translation — 30 cm from the centroid — and ±1
//!   for the rotation columns and the scaled joints, which cannot leave it),
//!   `x_{t'} = √ᾱ_{t'} x̂₀ + √(1 − ᾱ_{t'}) ε_θ`.
use super::net::{ModelConfig, PointNet, mlp};
use tch::nn::{self, Module};
use tch::{Kind, Tensor};

/// Time-embedding width.
pub const TIME_EMBEDDING: i64 = 64;

pub struct Diffusion {
    pub enc: PointNet,
    eps: nn::Sequential,
    /// ᾱ_t, t = 0..T−1.
    pub alpha_bar: Vec<f64>,
    pub sampling_steps: usize,
}

/// ᾱ of the linear schedule.
pub fn alpha_bar(t_steps: usize) -> Vec<f64> {
    let t = t_steps.max(1);
    let hi = (0.02 * 1000.0 / t as f64).min(0.5);
    let mut acc = 1.0;
    (0..t)
        .map(|i| {
            let beta = 1e-4 + (hi - 1e-4) * i as f64 / (t - 1).max(1) as f64;
            acc *= 1.0 - beta;
            acc
        })
        .collect()
}

/// `x̂₀` clamped to the grasp vector's range: translation (first 3) to ±3 (×0.1 m), the
/// rest (rotation columns, joints scaled to their limits) to ±1.
pub fn clamp_x0(x: &Tensor) -> Tensor {
    let g = x.size()[1];
    Tensor::cat(
        &[
            x.narrow(1, 0, 3).clamp(-3.0, 3.0),
            x.narrow(1, 3, g - 3).clamp(-1.0, 1.0),
        ],
        1,
    )
}

/// Sinusoidal embedding `[B, 64]` of integer timesteps.
pub fn time_embedding(t: &[usize], device: tch::Device) -> Tensor {
    let half = TIME_EMBEDDING / 2;
    let mut v = Vec::with_capacity(t.len() * TIME_EMBEDDING as usize);
    for &ti in t {
        for k in 0..half {
            let f = (-(10000f64.ln()) * k as f64 / half as f64).exp();
            v.push((ti as f64 * f).sin() as f32);
        }
        for k in 0..half {
            let f = (-(10000f64.ln()) * k as f64 / half as f64).exp();
            v.push((ti as f64 * f).cos() as f32);
        }
    }
    Tensor::from_slice(&v)
        .view([t.len() as i64, TIME_EMBEDDING])
        .to_device(device)
}

impl Diffusion {
    pub fn new(root: &nn::Path, c: &ModelConfig) -> Diffusion {
        let g = c.grasp_dim();
        Diffusion {
            enc: PointNet::new(root / "encoder", c.feature),
            eps: mlp(
                root / "eps",
                &[c.feature + g + TIME_EMBEDDING, c.hidden, c.hidden, c.hidden, g],
            ),
            alpha_bar: alpha_bar(c.diffusion_steps),
            sampling_steps: c.sampling_steps,
        }
    }
    /// Predicted noise for `x_t [B,G]` at steps `t`, cloud code `f [B,F]`.
    pub fn eps(&self, f: &Tensor, xt: &Tensor, t: &[usize]) -> Tensor {
        let e = time_embedding(t, xt.device());
        self.eps.forward(&Tensor::cat(&[f, xt, &e], 1))
    }
    /// `(ε̂, x̂₀)` for a training batch: clean `x0`, noise `noise`, steps `t`.
    pub fn forward_train(&self, clouds: &Tensor, x0: &Tensor, noise: &Tensor, t: &[usize]) -> (Tensor, Tensor) {
        let f = self.enc.forward(clouds);
        let ab: Vec<f32> = t.iter().map(|&i| self.alpha_bar[i] as f32).collect();
        let ab = Tensor::from_slice(&ab).view([-1, 1]).to_device(x0.device());
        let sa = ab.sqrt();
        let sb = (ab.neg() + 1.0).sqrt();
        let xt = &sa * x0 + &sb * noise;
        let e = self.eps(&f, &xt, t);
        // clamped as in sampling: at large t the implied x̂₀ is dominated by noise
        let x0h = clamp_x0(&((&xt - &sb * &e) / &sa));
        (e, x0h)
    }
    /// DDIM sampling from `x_T` (`[B,G]`).
    pub fn sample(&self, clouds: &Tensor, x_t: &Tensor) -> Tensor {
        self.sample_from(&self.enc.forward(clouds), x_t)
    }
    /// DDIM sampling from `x_T` (`[B,G]`) for cloud codes `f [B,F]`.
    pub fn sample_from(&self, f: &Tensor, x_t: &Tensor) -> Tensor {
        let b = x_t.size()[0] as usize;
        let t_max = self.alpha_bar.len() - 1;
        let s = self.sampling_steps.clamp(1, self.alpha_bar.len());
        let steps: Vec<usize> = (0..s)
            .map(|i| if s == 1 { t_max } else { t_max - (t_max * i) / (s - 1) })
            .collect();
        let mut x = x_t.shallow_clone();
        for (k, &t) in steps.iter().enumerate() {
            let e = self.eps(f, &x, &vec![t; b]);
            let ab = self.alpha_bar[t];
            let x0 = clamp_x0(&((&x - e.shallow_clone() * (1.0 - ab).sqrt()) / ab.sqrt()));
            x = match steps.get(k + 1) {
                Some(&tn) => {
                    let abn = self.alpha_bar[tn];
                    x0 * abn.sqrt() + e * (1.0 - abn).sqrt()
                }
                None => x0,
            };
        }
        x.to_kind(Kind::Float)
    }
}
