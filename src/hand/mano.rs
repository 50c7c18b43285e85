//! MANO parameter export.
//!
//! Layout (manopth / smplx `MANO` layer, right hand, `flat_hand_mean=True`,
//! `use_pca=False`):
//! - `global_orient` (3): axis-angle of the wrist rotation, canonical frame → object frame.
//! - `hand_pose` (45): 15 × axis-angle, one per joint in MANO order
//!   (index1–3, middle1–3, pinky1–3, ring1–3, thumb1–3), each the joint's rotation
//!   relative to its parent, expressed in the canonical axes (rest rotations are identity).
//! - `betas` (10): zeros for the open hand (not a fitted MANO shape); for a hand made from
//!   the user's MANO file ([`HandModel::from_mano`]) the betas it was made with.
//! - `transl` (3): MANO poses vertices as `v' = R (v − J₀) + J₀ + transl`, with `J₀` the
//!   rest wrist joint of the MANO model for the chosen betas. For a MANO-made hand we
//!   export `transl = wrist_position − J₀(betas)`, so smplx's MANO layer with these
//!   parameters (`flat_hand_mean=True`, `use_pca=False`) poses exactly this hand. The open
//!   hand's wrist sits at the canonical origin and it has no `J₀`: `transl = wrist_position`
//!   (with the real MANO model use `wrist_position − J₀(betas)`).
use super::kinematics::HandPose;
use super::model::HandModel;
use crate::math::{M3, log_so3};
use serde::{Deserialize, Serialize};

/// MANO parameters of one grasp.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ManoParams {
    pub global_orient: [f64; 3],
    pub hand_pose: Vec<f64>,
    pub betas: [f64; 10],
    pub transl: [f64; 3],
    /// Wrist joint position in the object frame (m).
    pub wrist_position: [f64; 3],
}

impl HandModel {
    /// Rotation of joint `j` relative to its parent (product of its DoF rotations).
    pub fn joint_local_rotation(&self, j: usize, theta: &[f64]) -> M3 {
        let mut r = M3::identity();
        for k in self.joints[j].dofs.clone() {
            r *= crate::math::axis_angle(&self.dofs[k].axis, theta[k]);
        }
        r
    }

    /// MANO parameters of a pose (see module docs for the convention).
    pub fn mano_params(&self, pose: &HandPose) -> ManoParams {
        let go = log_so3(&pose.rotation);
        let mut hand_pose = Vec::with_capacity(45);
        for j in 1..self.joints.len().min(16) {
            let w = log_so3(&self.joint_local_rotation(j, &pose.joints));
            hand_pose.extend_from_slice(w.as_slice());
        }
        hand_pose.resize(45, 0.0);
        let t = [pose.translation.x, pose.translation.y, pose.translation.z];
        let (betas, transl) = match &self.mano {
            Some(m) => {
                let mut b = [0.0; 10];
                b.iter_mut().zip(&m.betas).for_each(|(o, x)| *o = *x);
                let tr = pose.translation - m.rest_joints[0];
                (b, [tr.x, tr.y, tr.z])
            }
            None => ([0.0; 10], t),
        };
        ManoParams {
            global_orient: [go.x, go.y, go.z],
            hand_pose,
            betas,
            transl,
            wrist_position: t,
        }
    }
}
