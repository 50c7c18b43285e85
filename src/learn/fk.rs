//! Batched, differentiable forward kinematics of a [`HandModel`] in tch (f32), for losses in
//! hand-keypoint space. Same recursion as [`HandModel::fk`]: for joint `j` with parent `p`,
//! `R_j = R_p · Π_k exp([a_k]ₓ θ_k)` over its DoFs, `x_j = x_p + R_p o_j`; the wrist uses the
//! grasp's `R`, `t`. Rotations about a fixed unit axis `a` by Rodrigues:
//! `exp([a]ₓ θ) = I + sin θ K + (1 − cos θ) K²`, `K = [a]ₓ`.
use crate::hand::HandModel;
use crate::math::V3;
use tch::{Device, Kind, Tensor};

/// Points attached to joints (joint index, point in the joint frame): joint origins,
/// fingertips, then the penetration spheres' centres (with their radii).
#[derive(Debug, Clone)]
pub struct Keypoints {
    /// (joint, local point) of every keypoint.
    pub points: Vec<(usize, V3)>,
    /// How many of `points` are joint origins (the first ones).
    pub joints: usize,
    /// How many of `points` are joint origins and fingertips (the rest are sphere centres).
    pub skeleton: usize,
    /// Radius of each sphere keypoint (m), in order after the skeleton.
    pub radii: Vec<f64>,
}

impl Keypoints {
    pub fn new(hand: &HandModel) -> Keypoints {
        let mut points: Vec<(usize, V3)> = (0..hand.joints.len()).map(|j| (j, V3::zeros())).collect();
        points.extend(hand.links.iter().filter_map(|l| l.tip.map(|t| (l.joint, t))));
        let skeleton = points.len();
        let mut radii = Vec::new();
        for s in &hand.spheres {
            points.push((s.joint, s.center));
            radii.push(s.radius);
        }
        Keypoints {
            points,
            joints: hand.joints.len(),
            skeleton,
            radii,
        }
    }
}

fn skew(a: &V3) -> [f32; 9] {
    [
        0.0,
        -a.z as f32,
        a.y as f32,
        a.z as f32,
        0.0,
        -a.x as f32,
        -a.y as f32,
        a.x as f32,
        0.0,
    ]
}

/// The hand's constants as tensors.
pub struct TchFk {
    parents: Vec<Option<usize>>,
    origins: Vec<Tensor>,
    dof_ranges: Vec<std::ops::Range<usize>>,
    k: Vec<Tensor>,
    k2: Vec<Tensor>,
    kp_joint: Vec<usize>,
    kp_local: Vec<Tensor>,
    pub keypoints: Keypoints,
}

impl TchFk {
    pub fn new(hand: &HandModel, device: Device) -> TchFk {
        let t3 = |v: &V3| Tensor::from_slice(&[v.x as f32, v.y as f32, v.z as f32]).to_device(device);
        let k: Vec<Tensor> = hand
            .dofs
            .iter()
            .map(|d| {
                Tensor::from_slice(&skew(&d.axis.normalize()))
                    .view([3, 3])
                    .to_device(device)
            })
            .collect();
        let k2 = k.iter().map(|m| m.matmul(m)).collect();
        let keypoints = Keypoints::new(hand);
        TchFk {
            parents: hand.joints.iter().map(|j| j.parent).collect(),
            origins: hand.joints.iter().map(|j| t3(&j.origin)).collect(),
            dof_ranges: hand.joints.iter().map(|j| j.dofs.clone()).collect(),
            k,
            k2,
            kp_joint: keypoints.points.iter().map(|p| p.0).collect(),
            kp_local: keypoints.points.iter().map(|p| t3(&p.1)).collect(),
            keypoints,
        }
    }

    /// Keypoints `[B, K, 3]` for wrist rotations `r [B, 3, 3]`, translations `t [B, 3]` and
    /// joint angles `theta [B, D]` (radians).
    pub fn keypoints(&self, r: &Tensor, t: &Tensor, theta: &Tensor) -> Tensor {
        let b = r.size()[0];
        let eye = Tensor::eye(3, (Kind::Float, r.device())).unsqueeze(0);
        let mut rot: Vec<Tensor> = Vec::with_capacity(self.parents.len());
        let mut pos: Vec<Tensor> = Vec::with_capacity(self.parents.len());
        for (j, parent) in self.parents.iter().enumerate() {
            let (mut rj, pj) = match parent {
                None => (
                    r.shallow_clone(),
                    t + r.matmul(&self.origins[j].view([1, 3, 1])).squeeze_dim(-1),
                ),
                Some(p) => {
                    let rp = &rot[*p];
                    (
                        rp.shallow_clone(),
                        &pos[*p] + rp.matmul(&self.origins[j].view([1, 3, 1])).squeeze_dim(-1),
                    )
                }
            };
            for k in self.dof_ranges[j].clone() {
                let th = theta.narrow(1, k as i64, 1).view([b, 1, 1]);
                let e = &eye + th.sin() * self.k[k].unsqueeze(0) + (1.0 - th.cos()) * self.k2[k].unsqueeze(0);
                rj = rj.matmul(&e);
            }
            rot.push(rj);
            pos.push(pj);
        }
        let pts: Vec<Tensor> = self
            .kp_joint
            .iter()
            .zip(&self.kp_local)
            .map(|(&j, l)| &pos[j] + rot[j].matmul(&l.view([1, 3, 1])).squeeze_dim(-1))
            .collect();
        Tensor::stack(&pts, 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::HandPose;

    #[test]
    fn tch_fk_matches_ours() {
        let hand = HandModel::default_hand();
        let fk = TchFk::new(&hand, Device::Cpu);
        let mut joints = hand.open_pose();
        for (k, q) in joints.iter_mut().enumerate() {
            let d = &hand.dofs[k];
            *q = d.lo + (d.hi - d.lo) * (0.2 + 0.6 * ((k * 7 % 11) as f64 / 11.0));
        }
        let pose = HandPose {
            translation: V3::new(0.05, -0.02, 0.1),
            rotation: crate::math::exp_so3(&V3::new(0.4, 1.1, -0.7)),
            joints,
        };
        let r: Vec<f32> = (0..9).map(|i| pose.rotation[(i / 3, i % 3)] as f32).collect();
        let t: Vec<f32> = pose.translation.iter().map(|&x| x as f32).collect();
        let th: Vec<f32> = pose.joints.iter().map(|&x| x as f32).collect();
        let out = fk.keypoints(
            &Tensor::from_slice(&r).view([1, 3, 3]),
            &Tensor::from_slice(&t).view([1, 3]),
            &Tensor::from_slice(&th).view([1, -1]),
        );
        let ours = hand.fk(&pose);
        let n = fk.keypoints.points.len();
        let got: Vec<f32> = Vec::<f32>::try_from(out.view([-1])).unwrap();
        for (i, (j, l)) in fk.keypoints.points.iter().enumerate() {
            let x = ours.point(*j, l);
            for a in 0..3 {
                assert!((got[3 * i + a] as f64 - x[a]).abs() < 1e-5, "keypoint {i} of {n}");
            }
        }
    }
}
