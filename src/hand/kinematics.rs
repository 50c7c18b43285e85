//! Forward kinematics, point Jacobians, and reverse-mode gradient accumulation.
//!
//! ## Parameters
//! A grasp's continuous variables are `q = [t (3), ω (3), θ (ndof)]`:
//! - `t`: wrist joint position in the object frame (m);
//! - `ω`: axis-angle update of the wrist rotation, `R = exp([ω]ₓ) R_ref` (rad), where
//!   `R_ref` is a reference rotation re-centred by the optimizer (a local update, so the
//!   parameterization has no singularity near the current pose);
//! - `θ`: joint angles (rad), in [`HandModel::dofs`] order.
//!
//! ## Gradients
//! A point `x` rigidly attached to joint `j` moves, for a unit change of DoF `k`
//! (an ancestor of `j` or `j` itself) with world axis `a_k` through joint origin `o_k`, by
//! `∂x/∂θ_k = a_k × (x − o_k)`; for the wrist, `∂x/∂t = I` and
//! `∂x/∂ω = −[x − t]ₓ J_l(ω)` (left Jacobian of SO(3)).
//! Energies report `g = ∂E/∂x` per attached point to a [`GradAcc`], which keeps per joint
//! the force `F = Σ g` and moment `M = Σ x × g`; then
//! `∂E/∂θ_k = a_k · (M_sub − o_k × F_sub)` with sums over the subtree of `k`'s joint.
//! This is exact and costs O(points + DoFs · depth).
use super::model::HandModel;
use crate::math::{M3, V3, exp_so3, left_jacobian, skew};
use nalgebra::DMatrix;

/// A hand pose in the object frame. Serialized as `{translation: [3], rotation: [[3] × 3]
/// (rows, as grasps.json's `wrist.rotation`), joints: [rad]}`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HandPose {
    /// Wrist joint position, object frame (m).
    pub translation: V3,
    /// Wrist rotation: canonical hand frame → object frame.
    #[serde(with = "rows")]
    pub rotation: M3,
    /// Joint angles (rad), [`HandModel::dofs`] order.
    pub joints: Vec<f64>,
}

/// A 3 × 3 matrix as its three rows (nalgebra's own serde writes a flat column-major array,
/// which read as rows is the transpose).
mod rows {
    use crate::math::M3;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(m: &M3, s: S) -> Result<S::Ok, S::Error> {
        let rows: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
        rows.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<M3, D::Error> {
        let r = <[[f64; 3]; 3]>::deserialize(d)?;
        Ok(M3::from_fn(|i, j| r[i][j]))
    }
}

impl HandPose {
    /// Pose from the parameter vector `q = [t, ω, θ]` and reference rotation.
    pub fn from_params(q: &[f64], r_ref: &M3) -> HandPose {
        let w = V3::new(q[3], q[4], q[5]);
        HandPose {
            translation: V3::new(q[0], q[1], q[2]),
            rotation: exp_so3(&w) * r_ref,
            joints: q[6..].to_vec(),
        }
    }
    /// Parameter vector with `ω = 0` (so `R_ref` must be `self.rotation`).
    pub fn to_params(&self) -> Vec<f64> {
        let mut q = vec![
            self.translation.x,
            self.translation.y,
            self.translation.z,
            0.0,
            0.0,
            0.0,
        ];
        q.extend_from_slice(&self.joints);
        q
    }
}

/// Forward kinematics result: world (object-frame) pose of every joint frame.
#[derive(Debug, Clone)]
pub struct Fk {
    /// Joint frame rotation, per joint.
    pub rot: Vec<M3>,
    /// Joint frame origin, per joint (m).
    pub pos: Vec<V3>,
    /// World axis of each DoF.
    pub dof_axis: Vec<V3>,
    /// Wrist rotation-parameter Jacobian `J_l(ω)` (identity when ω = 0).
    pub jl: M3,
}

impl Fk {
    /// World position of a point given in joint `j`'s frame.
    #[inline]
    pub fn point(&self, j: usize, local: &V3) -> V3 {
        self.pos[j] + self.rot[j] * local
    }
    /// World direction of a vector given in joint `j`'s frame.
    #[inline]
    pub fn dir(&self, j: usize, local: &V3) -> V3 {
        self.rot[j] * local
    }
}

impl HandModel {
    /// Forward kinematics from parameters `q = [t, ω, θ]` and reference rotation.
    pub fn fk_params(&self, q: &[f64], r_ref: &M3) -> Fk {
        let w = V3::new(q[3], q[4], q[5]);
        let mut fk = self.fk_with(V3::new(q[0], q[1], q[2]), exp_so3(&w) * r_ref, &q[6..]);
        fk.jl = left_jacobian(&w);
        fk
    }

    /// Forward kinematics of a pose.
    pub fn fk(&self, pose: &HandPose) -> Fk {
        self.fk_with(pose.translation, pose.rotation, &pose.joints)
    }

    fn fk_with(&self, t: V3, r: M3, theta: &[f64]) -> Fk {
        let n = self.joints.len();
        let mut rot = Vec::with_capacity(n);
        let mut pos = Vec::with_capacity(n);
        let mut dof_axis = vec![V3::zeros(); self.dofs.len()];
        for j in &self.joints {
            let (mut rj, pj) = match j.parent {
                None => (r, t + r * j.origin),
                Some(p) => {
                    let rp: M3 = rot[p];
                    (rp, pos[p] + rp * j.origin)
                }
            };
            for k in j.dofs.clone() {
                let a = rj * self.dofs[k].axis;
                dof_axis[k] = a;
                rj *= exp_so3(&(self.dofs[k].axis * theta[k]));
            }
            rot.push(rj);
            pos.push(pj);
        }
        Fk {
            rot,
            pos,
            dof_axis,
            jl: M3::identity(),
        }
    }

    /// Exact Jacobian `∂x/∂q` (3 × (6 + ndof)) of a world point `x` rigidly attached to joint `j`.
    pub fn point_jacobian(&self, fk: &Fk, j: usize, x: &V3) -> DMatrix<f64> {
        let mut jac = DMatrix::zeros(3, 6 + self.ndof());
        for r in 0..3 {
            jac[(r, r)] = 1.0;
        }
        let t = fk.pos[0] - fk.rot[0] * self.joints[0].origin;
        let jw = -skew(&(x - t)) * fk.jl;
        jac.view_mut((0, 3), (3, 3)).copy_from(&jw);
        let mut cur = Some(j);
        while let Some(c) = cur {
            for k in self.joints[c].dofs.clone() {
                let col = fk.dof_axis[k].cross(&(x - fk.pos[c]));
                jac.view_mut((0, 6 + k), (3, 1)).copy_from(&col);
            }
            cur = self.joints[c].parent;
        }
        jac
    }
}

/// Reverse-mode accumulator of `∂E/∂x` for points attached to joints, plus direct
/// `∂E/∂θ` terms; [`GradAcc::finish`] turns it into `∂E/∂q`.
#[derive(Debug, Clone)]
pub struct GradAcc {
    force: Vec<V3>,
    moment: Vec<V3>,
    /// Direct derivatives w.r.t. joint angles.
    pub dtheta: Vec<f64>,
}

impl GradAcc {
    /// Empty accumulator for a hand.
    pub fn new(hand: &HandModel) -> Self {
        GradAcc {
            force: vec![V3::zeros(); hand.joints.len()],
            moment: vec![V3::zeros(); hand.joints.len()],
            dtheta: vec![0.0; hand.ndof()],
        }
    }
    /// Reset to zero.
    pub fn clear(&mut self) {
        self.force.iter_mut().for_each(|f| *f = V3::zeros());
        self.moment.iter_mut().for_each(|f| *f = V3::zeros());
        self.dtheta.iter_mut().for_each(|f| *f = 0.0);
    }
    /// Record `∂E/∂x = g` for world point `x` attached to joint `j`.
    #[inline]
    pub fn add_point(&mut self, j: usize, x: &V3, g: &V3) {
        self.force[j] += g;
        self.moment[j] += x.cross(g);
    }
    /// Record `∂E/∂d = g` for a world direction `d` attached to joint `j` (rotates only).
    #[inline]
    pub fn add_dir(&mut self, j: usize, d: &V3, g: &V3) {
        self.moment[j] += d.cross(g);
    }
    /// Gradient `∂E/∂q` (length 6 + ndof), consuming the subtree sums.
    pub fn finish(&mut self, hand: &HandModel, fk: &Fk, out: &mut [f64]) {
        let n = hand.joints.len();
        for j in (1..n).rev() {
            if let Some(p) = hand.joints[j].parent {
                let (f, m) = (self.force[j], self.moment[j]);
                self.force[p] += f;
                self.moment[p] += m;
            }
        }
        for (j, joint) in hand.joints.iter().enumerate() {
            for k in joint.dofs.clone() {
                let a = fk.dof_axis[k];
                out[6 + k] = a.dot(&(self.moment[j] - fk.pos[j].cross(&self.force[j]))) + self.dtheta[k];
            }
        }
        let t = fk.pos[0] - fk.rot[0] * hand.joints[0].origin;
        let f = self.force[0];
        let tau = self.moment[0] - t.cross(&f);
        let gw = fk.jl.transpose() * tau;
        out[..3].copy_from_slice(f.as_slice());
        out[3..6].copy_from_slice(gw.as_slice());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng, rngs::StdRng};

    /// A pose's rotation is written as rows, as grasps.json writes it (the bench's per-object
    /// files used to carry nalgebra's column-major array: the transpose when read as rows),
    /// and reads back bit for bit.
    #[test]
    fn a_pose_rotation_is_written_row_major() {
        let r = exp_so3(&V3::new(0.3, -0.5, 0.9));
        let p = HandPose {
            translation: V3::new(0.01, 0.02, 0.03),
            rotation: r,
            joints: vec![0.1, 0.2],
        };
        let v = serde_json::to_value(&p).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                assert_eq!(v["rotation"][i][j].as_f64().unwrap(), r[(i, j)], "({i}, {j})");
            }
        }
        let back: HandPose = serde_json::from_value(v).unwrap();
        assert_eq!(back, p);
    }

    fn random_q(hand: &HandModel, rng: &mut StdRng) -> Vec<f64> {
        let mut q: Vec<f64> = (0..6).map(|_| rng.random_range(-0.5..0.5)).collect();
        for d in &hand.dofs {
            q.push(rng.random_range(d.lo..d.hi));
        }
        q
    }

    #[test]
    fn point_jacobian_matches_finite_differences() {
        let hand = HandModel::default_hand();
        let mut rng = StdRng::seed_from_u64(3);
        let r_ref = exp_so3(&V3::new(0.2, 1.0, -0.3));
        for _ in 0..5 {
            let q = random_q(&hand, &mut rng);
            let fk = hand.fk_params(&q, &r_ref);
            for c in [0usize, 40, 100, hand.contacts.len() - 1] {
                let cc = &hand.contacts[c];
                let x = fk.point(cc.joint, &cc.point);
                let jac = hand.point_jacobian(&fk, cc.joint, &x);
                for i in 0..q.len() {
                    let h = 1e-6;
                    let mut qp = q.clone();
                    qp[i] += h;
                    let mut qm = q.clone();
                    qm[i] -= h;
                    let xp = hand.fk_params(&qp, &r_ref).point(cc.joint, &cc.point);
                    let xm = hand.fk_params(&qm, &r_ref).point(cc.joint, &cc.point);
                    let fd = (xp - xm) / (2.0 * h);
                    let an = V3::new(jac[(0, i)], jac[(1, i)], jac[(2, i)]);
                    assert!((fd - an).norm() < 1e-6, "param {i}: fd {fd} an {an}");
                }
            }
        }
    }

    #[test]
    fn grad_acc_equals_jacobian_transpose() {
        let hand = HandModel::default_hand();
        let mut rng = StdRng::seed_from_u64(5);
        let q = random_q(&hand, &mut rng);
        let r_ref = M3::identity();
        let fk = hand.fk_params(&q, &r_ref);
        let mut acc = GradAcc::new(&hand);
        let mut expect = vec![0.0; q.len()];
        for c in [3usize, 50, 90, 130] {
            let cc = &hand.contacts[c];
            let x = fk.point(cc.joint, &cc.point);
            let g = V3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 0.3);
            acc.add_point(cc.joint, &x, &g);
            let jac = hand.point_jacobian(&fk, cc.joint, &x);
            for i in 0..q.len() {
                expect[i] += jac[(0, i)] * g.x + jac[(1, i)] * g.y + jac[(2, i)] * g.z;
            }
        }
        let mut out = vec![0.0; q.len()];
        acc.finish(&hand, &fk, &mut out);
        for i in 0..q.len() {
            assert!((out[i] - expect[i]).abs() < 1e-10, "{i}: {} vs {}", out[i], expect[i]);
        }
    }

    #[test]
    fn rest_pose_puts_fingertips_ahead_of_palm() {
        let hand = HandModel::default_hand();
        let pose = HandPose {
            translation: V3::zeros(),
            rotation: M3::identity(),
            joints: vec![0.0; hand.ndof()],
        };
        let fk = hand.fk(&pose);
        for l in hand
            .links
            .iter()
            .filter(|l| l.tip.is_some() && l.finger != crate::hand::Finger::Thumb)
        {
            let tip = fk.point(l.joint, &l.tip.unwrap_or_default());
            assert!(tip.x < -0.14 && tip.x > -0.2, "{:?} tip {tip}", l.finger);
        }
    }
}
