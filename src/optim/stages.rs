//! Pregrasp → grasp → squeeze, as BODex and Dexonomy return them and DexGraspBench tests them.
//!
//! - **grasp**: the optimized pose (contacts touching).
//! - **squeeze**: the position-controller target that presses. With the contacts of the grasp
//!   (each link within the contact distance: hand point `xᵢ`, object outward normal `nᵢ`,
//!   signed gap `dᵢ`), contact forces `fᵢ` come from the friction-cone problem of
//!   [`crate::energy::contact_forces::internal_forces`] (μ = [`StageParams::mu`], normal force
//!   [`StageParams::normal_force`] per contact, zero net wrench). Then
//!   `θ_squeeze = clamp(θ + Δθ_close + K⁻¹ Σᵢ Jᵢᵀ fᵢ)`, with `Jᵢ = ∂xᵢ/∂θ` (3 × ndof) and
//!   `K = kp·I` the actuator gain of the exported hand ([`crate::hand::export::ExportParams`]),
//!   and `Δθ_close` the damped least-squares joint motion that closes the remaining gaps
//!   (`nᵢᵀ Jᵢ Δθ = −max(dᵢ, 0)` on top of the force motion, damping 0.01 m; a DoF the step
//!   would push past its limit is fixed at the limit and the rest solved again): a
//!   position-controlled hand tracking the squeeze reaches the surface and then presses with
//!   `fᵢ`. The wrist does not move.
//! - **pregrasp**: the wrist backed off along the palm normal by `b` and the joints opened
//!   toward the canonical open pose by a fraction `α`: the first (b, α) of
//!   [`StageParams::backoff_m`] × [`StageParams::open_fraction`] (largest first) whose hand
//!   keeps [`StageParams::clearance_m`] from the object (exact distance at every hand sphere),
//!   else the one with the least penetration.
pub use crate::config::StageParams;
use crate::energy::contact_forces::{ContactForces, internal_forces};
use crate::hand::{HandModel, HandPose};
use crate::math::V3;
use crate::metrics::Contact;
use crate::object::Object;

/// The three stages of one grasp and the forces behind the squeeze.
#[derive(Debug, Clone, PartialEq)]
pub struct Stages {
    pub pregrasp: HandPose,
    pub squeeze: HandPose,
    /// Smallest signed distance of the pregrasp hand to the object (m; negative = penetrating).
    pub pregrasp_clearance: f64,
    /// Force of the hand on the object at each of the grasp's contacts (N, object frame).
    pub forces: Vec<V3>,
    /// Relative wrench residual of the force problem (0: the contacts hold each other).
    pub force_residual: f64,
}

/// Smallest signed distance (m) from the hand's spheres to the object's surface.
pub fn hand_clearance(hand: &HandModel, pose: &HandPose, obj: &Object) -> f64 {
    let fk = hand.fk(pose);
    hand.spheres
        .iter()
        .map(|s| obj.closest(&fk.point(s.joint, &s.center)).distance - s.radius)
        .fold(f64::INFINITY, f64::min)
}

/// Build the stages of a grasp (module docs). `center` is the torque origin, `length` the
/// torque scale of the force problem (m).
pub fn build(
    hand: &HandModel,
    obj: &Object,
    grasp: &HandPose,
    contacts: &[Contact],
    center: &V3,
    length: f64,
    p: &StageParams,
) -> Stages {
    let v = |a: [f64; 3]| V3::new(a[0], a[1], a[2]);
    let cps: Vec<(V3, V3)> = contacts.iter().map(|c| (v(c.point), v(c.normal))).collect();
    let ContactForces { forces, residual } = internal_forces(&cps, center, length, p.mu, p.normal_force, &[0.0; 6]);
    let fk = hand.fk(grasp);
    let nd = hand.ndof();
    let mut tau = nalgebra::DVector::<f64>::zeros(nd);
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for (c, f) in contacts.iter().zip(&forces) {
        let j = hand.links[c.link].joint;
        let jac = hand.point_jacobian(&fk, j, &v(c.point));
        let jt = jac.columns(6, nd);
        tau += jt.transpose() * nalgebra::Vector3::new(f.x, f.y, f.z);
        let gap = (c.distance_mm * 1e-3).max(0.0);
        rows.push(v(c.normal).transpose() * jt);
        rhs.push(-gap);
    }
    // damped least squares over the DoFs not at a limit: Δθ = Aᵀ (A Aᵀ + λ² I)⁻¹ b; a DoF that
    // the step would push past its limit is fixed there and the rest solved again (at most
    // ndof + 1 passes, one DoF fixed each)
    let a_full = nalgebra::DMatrix::from_fn(rows.len(), nd, |r, k| rows[r][k]);
    let b_full = nalgebra::DVector::from_vec(rhs);
    let mut free = vec![true; nd];
    let mut sq = grasp.joints.clone();
    for _ in 0..=nd {
        let mut step = nalgebra::DVector::<f64>::zeros(nd);
        for k in (0..nd).filter(|&k| free[k]) {
            step[k] = tau[k] / p.kp;
        }
        if !rows.is_empty() {
            let mut a = a_full.clone();
            for k in (0..nd).filter(|&k| !free[k]) {
                a.column_mut(k).fill(0.0);
            }
            // the closing motion comes on top of what the forces already move
            let b = &b_full - &a * &step;
            let m = &a * a.transpose() + nalgebra::DMatrix::identity(rows.len(), rows.len()) * 1e-4;
            if let Some(ch) = m.cholesky() {
                step += a.transpose() * ch.solve(&b);
            }
        }
        let mut fixed_any = false;
        for (k, d) in hand.dofs.iter().enumerate() {
            let t = grasp.joints[k] + step[k];
            if free[k] && (t < d.lo || t > d.hi) {
                free[k] = false;
                fixed_any = true;
            }
            sq[k] = t.clamp(d.lo, d.hi);
        }
        if !fixed_any {
            break;
        }
    }
    let squeeze = HandPose {
        translation: grasp.translation,
        rotation: grasp.rotation,
        joints: sq,
    };
    // pregrasp: back off along the palm normal and open
    let (_, palmar) = hand.palm_frame();
    let away = -(grasp.rotation * palmar);
    let open = hand.open_pose();
    let mut best: Option<(f64, HandPose)> = None;
    'search: for &b in &p.backoff_m {
        for &a in &p.open_fraction {
            let pose = HandPose {
                translation: grasp.translation + away * b,
                rotation: grasp.rotation,
                joints: grasp.joints.iter().zip(&open).map(|(g, o)| g + a * (o - g)).collect(),
            };
            let c = hand_clearance(hand, &pose, obj);
            let better = best.as_ref().is_none_or(|(bc, _)| c > *bc);
            if c >= p.clearance_m {
                best = Some((c, pose));
                break 'search;
            }
            if better {
                best = Some((c, pose));
            }
        }
    }
    let (pregrasp_clearance, pregrasp) = best.unwrap_or_else(|| (hand_clearance(hand, grasp, obj), grasp.clone()));
    Stages {
        pregrasp,
        squeeze,
        pregrasp_clearance,
        forces,
        force_residual: residual,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn squeeze_gain_is_the_exported_hands() {
        assert_eq!(
            StageParams::default().kp,
            crate::hand::export::ExportParams::default().kp
        );
    }

    #[test]
    fn squeeze_presses_into_the_object() {
        // grasps from the optimizer on the demo mug's handle: the squeeze moves the contact
        // points inward on the whole (Σ −nᵢ·Δxᵢ > 0), the wrist stays, the pregrasp is clear
        let obj = crate::object::procedural::demo_object().unwrap();
        let hand = HandModel::default_hand();
        let req = crate::object::parts::resolve(&obj, &["handle".to_string()], &[], None).unwrap();
        let m = crate::energy::EnergyModel::new(hand.clone(), &obj, &req, crate::config::Config::default()).unwrap();
        let syn = crate::optim::synthesize(&m, &obj, &req, 2, 5, 0, &|_, _| {}).unwrap();
        assert!(!syn.grasps.is_empty());
        for g in &syn.grasps {
            let st = g.stages.as_ref().unwrap();
            assert_eq!(st.squeeze.translation, g.pose.translation);
            let fk0 = hand.fk(&g.pose);
            let fk1 = hand.fk(&st.squeeze);
            let mut inward = 0.0;
            for c in &g.contacts {
                let j = hand.links[c.link].joint;
                let x = V3::new(c.point[0], c.point[1], c.point[2]);
                let local = fk0.rot[j].transpose() * (x - fk0.pos[j]);
                let moved = fk1.point(j, &local) - x;
                inward -= moved.dot(&V3::new(c.normal[0], c.normal[1], c.normal[2]));
            }
            assert!(inward > 0.0, "squeeze moves the contacts outward: {inward}");
            assert!(
                st.pregrasp_clearance > -0.01,
                "pregrasp penetrates {}",
                st.pregrasp_clearance
            );
        }
    }
}
