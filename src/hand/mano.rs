//! MANO parameter export.
//!
//! Layout (manopth / smplx `MANO` layer, right hand, `flat_hand_mean=True`,
//! `use_pca=False`):
//! - `global_orient` (3): axis-angle of the wrist rotation, canonical frame → object frame.
//! - `hand_pose` (45): 15 × axis-angle, one per joint in MANO order
//!   (index1–3, middle1–3, pinky1–3, ring1–3, thumb1–3), each the joint's rotation
//!   relative to its parent, expressed in the canonical axes (rest rotations are identity).
//! - `betas` (10): zeros (mean shape; our open hand is not a fitted MANO shape).
//! - `transl` (3): MANO poses vertices as `v' = R (v − J₀) + J₀ + transl`, with `J₀` the
//!   rest wrist joint of the MANO model for the chosen betas. Our wrist sits at the
//!   canonical origin, so we export `transl = wrist_position`; with the real MANO model
//!   use `transl = wrist_position − J₀(betas)` (also exported as `wrist_position`).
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
        ManoParams {
            global_orient: [go.x, go.y, go.z],
            hand_pose,
            betas: [0.0; 10],
            transl: t,
            wrist_position: t,
        }
    }
}
