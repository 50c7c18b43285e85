//! Learned grasp proposers: the dataset format ([`data`]), the grasp vector the models
//! predict ([`GraspCoding`]), the [`Proposer`] interface the optimizer asks for initial poses,
//! and (feature `learn`, tch + libtorch) the models: a PointNet encoder of the part-labelled
//! cloud, a CVAE ([`cvae`]) and a DDPM/DDIM diffusion model ([`diffusion`]), their training
//! ([`train`]) and the batched proposer ([`proposer`]).
//!
//! This module knows hands and clouds, not the optimizer or the simulator: the dataset is
//! made by [`crate::dataset`], proposals are refined by [`crate::optim`].
//!
//! ## The model frame ([`CloudFrame`])
//! A model sees a cloud and codes a grasp in the **model frame**: coordinates
//! `q = Fᵀ (p − c)` with `c` the cloud's centroid and `F` either the identity (centred
//! frame: checkpoints trained before the canonical frame) or the cloud's principal axes
//! ([`canonical_frame`], `ModelConfig::canonical`): then a turned copy of a cloud gives the
//! model the same input (up to the sign and order ambiguities of near-symmetric clouds), and
//! the model need not learn rotation equivariance from a small dataset.
//!
//! ## The grasp vector (`9 + D` numbers, [`GraspCoding`])
//! In the model frame: `[t' / 0.1 m (3), R'[:,0] (3), R'[:,1] (3), u (D)]` with
//! `t' = Fᵀ (t − c)` the wrist joint position, `R' = Fᵀ R` the wrist rotation (`R`: canonical
//! hand frame → input frame; the 6-D continuous representation of Zhou et al. 2019, decoded
//! by Gram–Schmidt) and `u_k = 2 (θ_k − lo_k) / (hi_k − lo_k) − 1 ∈ [−1, 1]` the joint angles
//! scaled by their limits.
pub mod data;

#[cfg(feature = "learn")]
pub mod cvae;
#[cfg(feature = "learn")]
pub mod diffusion;
#[cfg(feature = "learn")]
pub mod fk;
#[cfg(feature = "learn")]
pub mod net;
#[cfg(feature = "learn")]
pub mod proposer;
#[cfg(feature = "learn")]
pub mod segment;
#[cfg(feature = "learn")]
pub mod train;

use crate::error::Result;
use crate::hand::{HandModel, HandPose};
use crate::math::{M3, V3};
use crate::object::Object;
use crate::object::parts::PartRequest;

/// Translation scale of the grasp vector (m per unit).
pub const TRANSLATION_SCALE: f64 = 0.1;

/// Who gives the optimizer its initial poses.
pub trait Proposer: Sync {
    /// Name written into outputs (`hull`, `cvae`, `diffusion`).
    fn name(&self) -> String;
    /// Initial poses (object frame) for candidates `first .. first + n`. Candidate `i`'s
    /// proposal depends only on `(seed, i)`, the object and the request (never on `n`).
    fn propose(
        &self,
        hand: &HandModel,
        obj: &Object,
        req: &PartRequest,
        seed: u64,
        first: usize,
        n: usize,
    ) -> Result<Vec<HandPose>>;
}

/// The model frame of a cloud (module docs): model coordinates are `Fᵀ (p − origin)` with
/// `F = rotation` (columns: the frame's axes in the input frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CloudFrame {
    pub origin: V3,
    pub rotation: M3,
}

impl CloudFrame {
    /// The canonical frame of `points` when `canonical`, else the centred one (identity axes).
    pub fn of(points: &[V3], canonical: bool) -> CloudFrame {
        let (origin, rotation) = match canonical {
            true => canonical_frame(points),
            false => (centroid(points), M3::identity()),
        };
        CloudFrame { origin, rotation }
    }
    /// A point into the model frame.
    pub fn point_in(&self, p: &V3) -> V3 {
        self.rotation.transpose() * (p - self.origin)
    }
    /// A direction into the model frame.
    pub fn vector_in(&self, v: &V3) -> V3 {
        self.rotation.transpose() * v
    }
    /// A pose (input frame) into the model frame.
    pub fn pose_in(&self, p: &HandPose) -> HandPose {
        HandPose {
            translation: self.point_in(&p.translation),
            rotation: self.rotation.transpose() * p.rotation,
            joints: p.joints.clone(),
        }
    }
    /// A pose in the model frame back to the input frame.
    pub fn pose_out(&self, p: &HandPose) -> HandPose {
        HandPose {
            translation: self.rotation * p.translation + self.origin,
            rotation: self.rotation * p.rotation,
            joints: p.joints.clone(),
        }
    }
}

/// Centroid and rotation of the canonical frame: canonical coordinates are `Rᵀ (p − c)`;
/// `R`'s columns are the principal axes (largest variance first), each of the first two
/// signed so that the third moment of the points along it is ≥ 0, the third their cross
/// product. Used by the proposers ([`CloudFrame`]) and the part segmenter.
pub fn canonical_frame(points: &[V3]) -> (V3, M3) {
    let c = centroid(points);
    let mut cov = M3::zeros();
    for p in points {
        let d = p - c;
        cov += d * d.transpose();
    }
    let eig = nalgebra::SymmetricEigen::try_new(cov, 1e-12, 100);
    let Some(eig) = eig else {
        return (c, M3::identity());
    };
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut axes: Vec<V3> = order.iter().map(|&i| eig.eigenvectors.column(i).into_owned()).collect();
    for a in axes.iter_mut().take(2) {
        let m3: f64 = points.iter().map(|p| (p - c).dot(a).powi(3)).sum();
        if m3 < 0.0 {
            *a = -*a;
        }
    }
    axes[2] = axes[0].cross(&axes[1]);
    (c, M3::from_columns(&axes))
}

/// Maps hand poses to the models' grasp vectors and back (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct GraspCoding {
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
}

impl GraspCoding {
    pub fn new(hand: &HandModel) -> GraspCoding {
        GraspCoding {
            lo: hand.dofs.iter().map(|d| d.lo).collect(),
            hi: hand.dofs.iter().map(|d| d.hi).collect(),
        }
    }
    /// Length of the vector, `9 + D`.
    pub fn len(&self) -> usize {
        9 + self.lo.len()
    }
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Encode a pose (input frame) in the model frame `f`.
    pub fn encode(&self, p: &HandPose, f: &CloudFrame) -> Vec<f32> {
        let p = f.pose_in(p);
        let t = p.translation / TRANSLATION_SCALE;
        let r = &p.rotation;
        let mut v = vec![t.x as f32, t.y as f32, t.z as f32];
        for col in 0..2 {
            for row in 0..3 {
                v.push(r[(row, col)] as f32);
            }
        }
        for (k, th) in p.joints.iter().enumerate() {
            let span = (self.hi[k] - self.lo[k]).max(1e-9);
            v.push((2.0 * (th - self.lo[k]) / span - 1.0) as f32);
        }
        v
    }
    /// Decode a vector (model frame `fr`) to a pose in the input frame: Gram–Schmidt on the
    /// two columns, joints clamped to their limits. Non-finite entries decode to the
    /// open-ish middle.
    pub fn decode(&self, v: &[f32], fr: &CloudFrame) -> HandPose {
        let f = |i: usize| -> f64 {
            let x = v[i] as f64;
            if x.is_finite() { x } else { 0.0 }
        };
        let t = V3::new(f(0), f(1), f(2)) * TRANSLATION_SCALE;
        let a = V3::new(f(3), f(4), f(5));
        let b = V3::new(f(6), f(7), f(8));
        let x = a.try_normalize(1e-9).unwrap_or_else(V3::x);
        let y0 = b - x * x.dot(&b);
        let y = y0.try_normalize(1e-9).unwrap_or_else(|| {
            let o = if x.x.abs() < 0.9 { V3::x() } else { V3::y() };
            (o - x * x.dot(&o)).normalize()
        });
        let z = x.cross(&y);
        let rotation = M3::from_columns(&[x, y, z]);
        let joints = (0..self.lo.len())
            .map(|k| {
                let u = f(9 + k).clamp(-1.0, 1.0);
                (self.lo[k] + (u + 1.0) * 0.5 * (self.hi[k] - self.lo[k])).clamp(self.lo[k], self.hi[k])
            })
            .collect();
        fr.pose_out(&HandPose {
            translation: t,
            rotation,
            joints,
        })
    }
}

/// Centroid of a cloud's points.
pub fn centroid(points: &[V3]) -> V3 {
    if points.is_empty() {
        return V3::zeros();
    }
    points.iter().sum::<V3>() / points.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coding_round_trip() {
        let hand = HandModel::default_hand();
        let coding = GraspCoding::new(&hand);
        let mut joints = hand.open_pose();
        joints[3] += 0.2;
        let p = HandPose {
            translation: V3::new(0.03, -0.1, 0.2),
            rotation: crate::math::exp_so3(&V3::new(0.3, -1.2, 0.5)),
            joints,
        };
        for f in [
            CloudFrame {
                origin: V3::new(0.01, 0.02, 0.03),
                rotation: M3::identity(),
            },
            CloudFrame {
                origin: V3::new(-0.02, 0.05, 0.01),
                rotation: crate::math::exp_so3(&V3::new(-0.7, 0.4, 2.0)),
            },
        ] {
            let v = coding.encode(&p, &f);
            assert_eq!(v.len(), coding.len());
            let q = coding.decode(&v, &f);
            assert!((q.translation - p.translation).norm() < 1e-6);
            assert!((q.rotation - p.rotation).norm() < 1e-5);
            assert!(q.joints.iter().zip(&p.joints).all(|(a, b)| (a - b).abs() < 1e-5));
        }
    }
}
