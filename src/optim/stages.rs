//! Pregrasp → grasp → squeeze, as BODex and Dexonomy return them and DexGraspBench tests them.
//!
//! - **grasp**: the optimized pose after [`touch`]: the selected contact points brought onto
//!   the surface by joint motion (the optimizer's contact term leaves gaps of millimetres,
//!   and in a hold test the first digit to arrive knocks the free object away).
//! - **squeeze**: the position-controller target that presses. With the contacts of the grasp
//!   (each link within the contact distance: hand point `xᵢ`, object outward normal `nᵢ`,
//!   signed gap `dᵢ`), contact forces `fᵢ` come from the friction-cone problem of
//!   [`crate::energy::contact_forces::internal_forces`] (μ = [`StageParams::mu`], normal force
//!   [`StageParams::normal_force`] per contact, zero net wrench). Then
//!   `θ_squeeze = clamp(θ + Δθ_close + K⁻¹ Σᵢ Jᵢᵀ fᵢ)`, with `Jᵢ = ∂xᵢ/∂θ` (3 × ndof) and
//!   `K = kp·I` the actuator gain of the exported hand ([`crate::hand::export::ExportParams`]),
//!   and `Δθ_close` the damped least-squares joint motion that closes the remaining gaps
//!   (`nᵢᵀ Jᵢ Δθ = −max(dᵢ, 0)` on top of the force motion, [`limited_dls`]): a
//!   position-controlled hand tracking the squeeze reaches the surface and then presses with
//!   `fᵢ`. The wrist does not move.
//! - **pregrasp**: the joints opened — the digit contacts retreating along their normals by
//!   each of [`StageParams::retreat_m`], or toward the canonical open pose by each of
//!   [`StageParams::open_fraction`] — and the wrist backed off along the palm normal by each of
//!   [`StageParams::backoff_m`] in turn: the first setting whose straight approach to the grasp
//!   (wrist and joints interpolated linearly, as the hold test moves them) keeps
//!   [`StageParams::clearance_m`] × the remaining fraction of the way from the object
//!   ([`approach_margin`], exact distances at every hand sphere), else the one with the
//!   largest margin.
//! - [`load_residual`]: whether the grasp's contacts can balance each of the hold test's loads
//!   in their friction cones; the driver returns grasps that pass it first.
pub use crate::config::StageParams;
use crate::energy::contact_forces::{ContactForces, internal_forces};
use crate::hand::{HandModel, HandPose};
use crate::math::V3;
use crate::object::Object;
use crate::validity::Contact;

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

pub use crate::validity::hand_clearance;

/// Margin of the approach from `pre` to `grasp` (wrist translation and joints interpolated
/// linearly, as the hold test moves them): `min_k [c(s_k) − c_req (1 − s_k)]` over
/// `s_k = k / n`, `k = 0 … n − 1`, with `c(s)` the hand's clearance ([`hand_clearance`]) at
/// the interpolated pose (m). Non-negative when the hand keeps `c_req` at the pregrasp and
/// closes in on the object no faster than linearly, touching it only on arrival.
pub fn approach_margin(hand: &HandModel, obj: &Object, pre: &HandPose, grasp: &HandPose, c_req: f64, n: usize) -> f64 {
    let n = n.max(1);
    (0..n)
        .map(|k| {
            let s = k as f64 / n as f64;
            let pose = HandPose {
                translation: pre.translation * (1.0 - s) + grasp.translation * s,
                rotation: grasp.rotation,
                joints: pre
                    .joints
                    .iter()
                    .zip(&grasp.joints)
                    .map(|(a, b)| a * (1.0 - s) + b * s)
                    .collect(),
            };
            hand_clearance(hand, &pose, obj) - c_req * (1.0 - s)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Damped least-squares joint motion on top of a base step: `Δθ = s + Aᵀ (A Aᵀ + λ² I)⁻¹ (b − A s)`
/// (λ = 0.01 m) over the DoFs not at a limit, rows `A` = `nᵢᵀ Jᵢ` (1 × ndof each), `b` the
/// wanted change of each row's distance (m), `s` the base step (rad). A DoF the motion would
/// push past its limit is fixed at the limit and the rest solved again (at most ndof + 1
/// passes, one DoF fixed each). Returns the clamped joints.
pub fn limited_dls(
    hand: &HandModel,
    joints: &[f64],
    rows: &[nalgebra::RowDVector<f64>],
    rhs: &[f64],
    base: &nalgebra::DVector<f64>,
) -> Vec<f64> {
    let nd = hand.ndof();
    let a_full = nalgebra::DMatrix::from_fn(rows.len(), nd, |r, k| rows[r][k]);
    let b_full = nalgebra::DVector::from_column_slice(rhs);
    let mut free = vec![true; nd];
    let mut out = joints.to_vec();
    for _ in 0..=nd {
        let mut step = nalgebra::DVector::<f64>::zeros(nd);
        for k in (0..nd).filter(|&k| free[k]) {
            step[k] = base[k];
        }
        if !rows.is_empty() {
            let mut a = a_full.clone();
            for k in (0..nd).filter(|&k| !free[k]) {
                a.column_mut(k).fill(0.0);
            }
            let b = &b_full - &a * &step;
            let m = &a * a.transpose() + nalgebra::DMatrix::identity(rows.len(), rows.len()) * 1e-4;
            if let Some(ch) = m.cholesky() {
                step += a.transpose() * ch.solve(&b);
            }
        }
        let mut fixed_any = false;
        for (k, d) in hand.dofs.iter().enumerate() {
            let t = joints[k] + step[k];
            if free[k] && (t < d.lo || t > d.hi) {
                free[k] = false;
                fixed_any = true;
            }
            out[k] = t.clamp(d.lo, d.hi);
        }
        if !fixed_any {
            break;
        }
    }
    // a coupled DoF follows its source in every stage
    hand.couple(&mut out);
    out
}

/// Bring the grasp's selected contacts onto the surface: up to `iters` damped least-squares
/// joint steps ([`limited_dls`]) that set the exact signed distance `dᵢ` of every selected
/// contact point ([`crate::hand::ContactCandidate`], the points the force terms act at) to
/// `target_m` (`nᵢᵀ Jᵢ Δθ = target − dᵢ`, `nᵢ` the object's outward normal at the closest
/// object point), and push every digit link that penetrates back to the surface (same row
/// with target 0, at the link's deepest sample, [`crate::validity::link_contacts`]; a
/// selected link then tilts so that neither its contact point nor its deepest point is in),
/// recomputing after each step; then up to [`TOUCH_SETTLE_STEPS`] steps that only push out
/// (selected points deeper than the target, penetrating links). The wrist does not move, so
/// the palm's contacts stay as they are. Each phase stops early once every row is within
/// 0.05 mm. The optimizer's contact term
/// leaves gaps of millimetres: a free object in a hold test is knocked away by the first
/// digit to arrive before the others touch, so the returned grasp touches at once.
#[allow(clippy::too_many_arguments)]
pub fn touch(
    hand: &HandModel,
    obj: &Object,
    sdf: &crate::object::grid::Grid,
    ctx: &crate::validity::MetricContext,
    pose: &HandPose,
    selected: &[usize],
    target_m: f64,
    iters: usize,
) -> HandPose {
    let mut p = pose.clone();
    let nd = hand.ndof();
    // the last few steps only push out: a pull that tilts a phalanx into the surface is undone
    let settle = TOUCH_SETTLE_STEPS.min(iters);
    for it in 0..iters + settle {
        let pull = it < iters;
        let fk = hand.fk(&p);
        let mut rows = Vec::new();
        let mut rhs = Vec::new();
        for &s in selected {
            let cc = &hand.contacts[s];
            if cc.finger == crate::hand::Finger::Palm {
                continue;
            }
            let x = fk.point(cc.joint, &cc.point);
            let c = obj.closest(&x);
            let jac = hand.point_jacobian(&fk, cc.joint, &x);
            let want = target_m - c.distance;
            if !pull && want <= 0.0 {
                continue;
            }
            rows.push(c.normal.transpose() * jac.columns(6, nd));
            rhs.push(want);
        }
        for (li, x, c) in crate::validity::link_contacts(hand, &fk, obj, sdf, ctx, 0.0) {
            let link = &hand.links[li];
            if link.finger == crate::hand::Finger::Palm {
                continue;
            }
            let jac = hand.point_jacobian(&fk, link.joint, &x);
            rows.push(c.normal.transpose() * jac.columns(6, nd));
            rhs.push(-c.distance);
        }
        if rhs.iter().all(|r| r.abs() < 5e-5) {
            if pull {
                continue;
            }
            break;
        }
        p.joints = limited_dls(hand, &p.joints, &rows, &rhs, &nalgebra::DVector::zeros(nd));
    }
    p
}

/// Push-out-only steps at the end of [`touch`].
pub const TOUCH_SETTLE_STEPS: usize = 3;

/// Can the contacts hold the hold test's loads? The largest, over the six loads (`p.load` N
/// along ±x, ±y, ±z at the torque origin `center`), relative residual of
/// [`internal_forces`] balancing it with forces in the contacts' friction cones (μ =
/// `p.mu`, about `p.normal_force` per contact): 0 when every load is held, 1 when one is not
/// at all. Contacts: every link within the contact distance, palm included.
pub fn load_residual(contacts: &[Contact], center: &V3, length: f64, p: &StageParams) -> f64 {
    let v = |a: [f64; 3]| V3::new(a[0], a[1], a[2]);
    let cps: Vec<(V3, V3)> = contacts.iter().map(|c| (v(c.point), v(c.normal))).collect();
    crate::energy::cone::LOAD_DIRECTIONS
        .iter()
        .map(|d| {
            let load = [-d[0] * p.load, -d[1] * p.load, -d[2] * p.load, 0.0, 0.0, 0.0];
            internal_forces(&cps, center, length, p.mu, p.normal_force, &load).residual
        })
        .fold(0.0, f64::max)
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
    let mut gaps = Vec::new();
    for (c, f) in contacts.iter().zip(&forces) {
        let j = hand.links[c.link].joint;
        let jac = hand.point_jacobian(&fk, j, &v(c.point));
        let jt = jac.columns(6, nd);
        tau += jt.transpose() * nalgebra::Vector3::new(f.x, f.y, f.z);
        gaps.push((c.distance_mm * 1e-3).max(0.0));
        rows.push(v(c.normal).transpose() * jt);
    }
    // the force motion s = K⁻¹ Jᵀ f moves each contact by nᵢᵀJᵢ s along its normal (into the
    // object: that is the press); the gap-closing motion comes on top of it, so each row
    // asks for nᵢᵀJᵢ s − gapᵢ (asking for −gapᵢ alone would project the press out again)
    let s = tau.map(|t| t / p.kp);
    for (r, g) in rows.iter().zip(&gaps) {
        rhs.push((r * &s)[0] - g);
    }
    let sq = limited_dls(hand, &grasp.joints, &rows, &rhs, &s);
    let squeeze = HandPose {
        translation: grasp.translation,
        rotation: grasp.rotation,
        joints: sq,
    };
    // pregrasp: open (contacts retreat along their normals, or toward the open pose) and back
    // off along the palm normal, keeping the whole approach clear
    let (_, palmar) = hand.palm_frame();
    let away = -(grasp.rotation * palmar);
    let open = hand.open_pose();
    let mut openings: Vec<Vec<f64>> = Vec::new();
    for &r in &p.retreat_m {
        let fk = hand.fk(grasp);
        let mut rows = Vec::new();
        let mut rhs = Vec::new();
        for c in contacts.iter().filter(|c| c.finger != crate::hand::Finger::Palm) {
            let j = hand.links[c.link].joint;
            let jac = hand.point_jacobian(&fk, j, &v(c.point));
            rows.push(v(c.normal).transpose() * jac.columns(6, nd));
            rhs.push(r);
        }
        openings.push(limited_dls(
            hand,
            &grasp.joints,
            &rows,
            &rhs,
            &nalgebra::DVector::zeros(nd),
        ));
    }
    for &a in &p.open_fraction {
        openings.push(grasp.joints.iter().zip(&open).map(|(g, o)| g + a * (o - g)).collect());
    }
    let mut best: Option<(f64, HandPose)> = None;
    'search: for &b in &p.backoff_m {
        for joints in &openings {
            let pose = HandPose {
                translation: grasp.translation + away * b,
                rotation: grasp.rotation,
                joints: joints.clone(),
            };
            let c = approach_margin(hand, obj, &pose, grasp, p.clearance_m, p.path_samples);
            if c >= 0.0 {
                best = Some((c, pose));
                break 'search;
            }
            if best.as_ref().is_none_or(|(bc, _)| c > *bc) {
                best = Some((c, pose));
            }
        }
    }
    let pregrasp = best.map(|b| b.1).unwrap_or_else(|| grasp.clone());
    let pregrasp_clearance = hand_clearance(hand, &pregrasp, obj);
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

    fn contact(point: [f64; 3], normal: [f64; 3]) -> Contact {
        Contact {
            point,
            normal,
            link: 0,
            joint: "wrist".into(),
            finger: crate::hand::Finger::Index,
            part: "object".into(),
            distance_mm: 0.0,
        }
    }

    #[test]
    fn load_residual_sees_friction_and_one_sided_contacts() {
        let p = StageParams {
            normal_force: 3.0,
            ..StageParams::default()
        };
        let c = V3::zeros();
        // an antipodal pinch: loads along the pinch axis by the normals, across it by friction
        // (2 × μ 0.3 × 3 N = 1.8 N > 1 N)
        let pinch = [
            contact([0.02, 0.0, 0.0], [1.0, 0.0, 0.0]),
            contact([-0.02, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ];
        // (not exactly 0: the forces are pulled toward the wanted normal force, so an axial
        // load, which needs 3.5 N and 2.5 N, leaves a residual of 1/21)
        let r = load_residual(&pinch, &c, 0.05, &p);
        assert!(r < 0.05, "{r}");
        // too little friction for the cross loads at about the wanted normal force
        let weak = StageParams { mu: 0.05, ..p.clone() };
        let rw = load_residual(&pinch, &c, 0.05, &weak);
        assert!(rw > 1.5 * r, "{rw} vs {r}");
        // both contacts on one side cannot hold the load that pushes the object away from them
        let one = [
            contact([0.02, 0.0, 0.0], [1.0, 0.0, 0.0]),
            contact([0.02, 0.01, 0.0], [1.0, 0.0, 0.0]),
        ];
        assert!(load_residual(&one, &c, 0.05, &p) > 0.9);
    }

    /// `num` grasps of the demo mug's handle (seed 5) under `cfg`, with the object, hand and
    /// energy model.
    fn demo_handle_grasps(
        num: usize,
        cfg: crate::config::Config,
    ) -> (Object, HandModel, crate::energy::EnergyModel, crate::optim::Synthesis) {
        let obj = crate::object::procedural::demo_object().unwrap();
        let hand = HandModel::default_hand();
        let req = crate::object::parts::resolve(&obj, &["handle".to_string()], &[], None).unwrap();
        let m = crate::energy::EnergyModel::new(hand.clone(), &obj, &req, cfg).unwrap();
        let syn = crate::optim::synthesize(&m, &obj, &req, num, 5, 0, &|_, _| {}).unwrap();
        (obj, hand, m, syn)
    }

    #[test]
    fn touch_brings_selected_contacts_to_the_surface_without_digging_in() {
        let mut cfg = crate::config::Config::default();
        cfg.stages.touch_iterations = 0;
        let (obj, hand, m, syn) = demo_handle_grasps(3, cfg);
        let ctx = crate::validity::MetricContext::new(&hand, &obj);
        let gap = |pose: &HandPose, sel: &[usize]| -> f64 {
            let fk = hand.fk(pose);
            sel.iter()
                .filter(|&&s| hand.contacts[s].finger != crate::hand::Finger::Palm)
                .map(|&s| {
                    let cc = &hand.contacts[s];
                    (obj.closest(&fk.point(cc.joint, &cc.point)).distance - 0.001).abs()
                })
                .sum()
        };
        let depth = |pose: &HandPose| -> f64 {
            let fk = hand.fk(pose);
            crate::validity::link_contacts(&hand, &fk, &obj, &m.sdf, &ctx, 0.0)
                .iter()
                .filter(|(l, _, _)| hand.links[*l].finger != crate::hand::Finger::Palm)
                .map(|(_, _, c)| -c.distance)
                .fold(0.0, f64::max)
        };
        assert!(!syn.grasps.is_empty());
        let (mut before, mut after) = (0.0, 0.0);
        for g in &syn.grasps {
            let t = touch(&hand, &obj, &m.sdf, &ctx, &g.pose, &g.selected, 0.001, 10);
            assert_eq!(t.translation, g.pose.translation);
            let (g0, g1) = (gap(&g.pose, &g.selected), gap(&t, &g.selected));
            assert!(g1 <= g0 + 1e-4, "selected contacts {g0} m off before, {g1} m after");
            before += g0;
            after += g1;
            assert!(depth(&t) < depth(&g.pose).max(0.0) + 0.002, "touch digs a digit in");
            for (k, d) in hand.dofs.iter().enumerate() {
                assert!(t.joints[k] >= d.lo && t.joints[k] <= d.hi);
            }
        }
        // (not all the way: some selected points are out of the fingers' reach or limits)
        assert!(
            after < 0.75 * before,
            "selected contacts {before} m off in all before, {after} m after"
        );
    }

    #[test]
    fn pregrasp_approach_is_clear_until_arrival() {
        let (obj, hand, _, syn) = demo_handle_grasps(3, crate::config::Config::default());
        let p = StageParams::default();
        let mut margins = Vec::new();
        for g in &syn.grasps {
            let st = g.stages.as_ref().unwrap();
            let margin = approach_margin(&hand, &obj, &st.pregrasp, &g.pose, p.clearance_m, p.path_samples);
            margins.push(margin);
            assert!(
                st.pregrasp_clearance > 0.0,
                "the pregrasp touches: {}",
                st.pregrasp_clearance
            );
            // an approach straight in with the grasp's own joints hits earlier than the chosen one
            let straight = HandPose {
                translation: st.pregrasp.translation,
                ..g.pose.clone()
            };
            assert!(
                margin >= approach_margin(&hand, &obj, &straight, &g.pose, p.clearance_m, p.path_samples) - 1e-12
                    || margin >= 0.0
            );
        }
        // with no clearance asked for, the margin is the smallest clearance along the way: the
        // approach cuts no deeper into the object than the grasp itself does (its palm may)
        for g in &syn.grasps {
            let along = approach_margin(
                &hand,
                &obj,
                &g.stages.as_ref().unwrap().pregrasp,
                &g.pose,
                0.0,
                p.path_samples,
            );
            let at = hand_clearance(&hand, &g.pose, &obj).min(0.0);
            assert!(
                along > at - 0.0005,
                "{along} m along the approach, {at} m at the grasp (margins {margins:?})"
            );
        }
    }

    #[test]
    fn squeeze_presses_into_the_object() {
        // grasps from the optimizer on the demo mug's handle: the squeeze moves the contact
        // points inward on the whole (Σ −nᵢ·Δxᵢ > 0), the wrist stays, the pregrasp is clear
        let (_, hand, _, syn) = demo_handle_grasps(2, crate::config::Config::default());
        assert!(!syn.grasps.is_empty());
        for g in &syn.grasps {
            let st = g.stages.as_ref().unwrap();
            assert_eq!(st.squeeze.translation, g.pose.translation);
            let fk0 = hand.fk(&g.pose);
            let fk1 = hand.fk(&st.squeeze);
            let nd = hand.ndof();
            // the force motion s = K⁻¹ Σ Jᵢᵀ fᵢ and how far it alone moves the contacts inward
            let mut tau = nalgebra::DVector::<f64>::zeros(nd);
            for (c, f) in g.contacts.iter().zip(&st.forces) {
                let x = V3::new(c.point[0], c.point[1], c.point[2]);
                let jac = hand.point_jacobian(&fk0, hand.links[c.link].joint, &x);
                tau += jac.columns(6, nd).transpose() * nalgebra::Vector3::new(f.x, f.y, f.z);
            }
            let s = tau / StageParams::default().kp;
            let (mut inward, mut press) = (0.0, 0.0);
            for c in &g.contacts {
                let j = hand.links[c.link].joint;
                let x = V3::new(c.point[0], c.point[1], c.point[2]);
                let n = V3::new(c.normal[0], c.normal[1], c.normal[2]);
                let local = fk0.rot[j].transpose() * (x - fk0.pos[j]);
                let moved = fk1.point(j, &local) - x;
                inward -= moved.dot(&n);
                let jac = hand.point_jacobian(&fk0, j, &x);
                press -= (n.transpose() * jac.columns(6, nd) * &s)[0];
            }
            assert!(press > 1e-4, "the contact forces press by only {press} m");
            // the gap closing comes on top of the press and must not undo it (it once did: the
            // squeeze then pressed with a tenth of the force and grasps slipped)
            assert!(
                inward > 0.8 * press,
                "squeeze moves the contacts inward by {inward} m, the forces alone by {press} m"
            );
            assert!(
                st.pregrasp_clearance > -0.01,
                "pregrasp penetrates {}",
                st.pregrasp_clearance
            );
        }
    }
}
