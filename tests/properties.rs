//! Properties at random inputs (proptest, fixed seed: the same cases on every run): forward
//! kinematics is frame-covariant, the point Jacobian matches finite differences, the energy
//! is finite with a gradient that matches finite differences on several objects, and a
//! pose survives the grasps.json encoding bit for bit.
use dexgrasp::config::Config;
use dexgrasp::energy::EnergyModel;
use dexgrasp::hand::{GradAcc, HandModel, HandPose};
use dexgrasp::math::{M3, V3, exp_so3};
use dexgrasp::object::{Object, parts};
use dexgrasp::optim::init::{ContactSlots, HullSampler, initial_pose};
use proptest::prelude::*;
use proptest::test_runner::{Config as PtConfig, RngSeed};
use rand::{SeedableRng, rngs::StdRng};
use std::sync::OnceLock;

mod common;

fn config(cases: u32) -> PtConfig {
    PtConfig {
        cases,
        rng_seed: RngSeed::Fixed(20261218),
        failure_persistence: None,
        ..PtConfig::default()
    }
}

fn hand() -> &'static HandModel {
    static H: OnceLock<HandModel> = OnceLock::new();
    H.get_or_init(HandModel::default_hand)
}

/// A pose from raw numbers: wrist rotation vector (|ω| ≤ π), translation, joint angles
/// mapped into the limits.
fn pose_of(w: [f64; 3], t: [f64; 3], u: &[f64]) -> HandPose {
    let h = hand();
    HandPose {
        translation: V3::from(t),
        rotation: exp_so3(&V3::from(w)),
        joints: h.dofs.iter().zip(u).map(|(d, u)| d.lo + (d.hi - d.lo) * u).collect(),
    }
}

fn unit_list() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.0..1.0f64, hand().ndof())
}

proptest! {
    #![proptest_config(config(64))]

    /// FK of a pose whose wrist is moved by (R, t) is the FK of the unmoved pose, moved.
    #[test]
    fn forward_kinematics_is_frame_covariant(
        w in prop::array::uniform3(-1.8..1.8f64),
        t in prop::array::uniform3(-0.3..0.3f64),
        a in prop::array::uniform3(-1.8..1.8f64),
        s in prop::array::uniform3(-0.3..0.3f64),
        u in unit_list(),
    ) {
        let h = hand();
        let base = pose_of(w, t, &u);
        let (r, d) = (exp_so3(&V3::from(a)), V3::from(s));
        let moved = HandPose { translation: r * base.translation + d, rotation: r * base.rotation, joints: base.joints.clone() };
        let (f0, f1) = (h.fk(&base), h.fk(&moved));
        for j in 0..h.joints.len() {
            prop_assert!((f1.pos[j] - (r * f0.pos[j] + d)).norm() < 1e-12);
            prop_assert!((f1.rot[j] - r * f0.rot[j]).norm() < 1e-12);
        }
    }

    /// Every column of `point_jacobian` (translation, rotation vector through the left
    /// Jacobian, each joint) matches central differences of FK.
    #[test]
    fn point_jacobian_matches_finite_differences(
        w in prop::array::uniform3(-1.5..1.5f64),
        t in prop::array::uniform3(-0.2..0.2f64),
        local in prop::array::uniform3(-0.02..0.02f64),
        joint in 0usize..16,
        u in unit_list(),
    ) {
        let h = hand();
        let j = joint % h.joints.len();
        let r_ref = M3::identity();
        let q = pose_of(w, t, &u).to_params();
        let q = [&[t[0], t[1], t[2], w[0], w[1], w[2]], &q[6..]].concat();
        let fk = h.fk_params(&q, &r_ref);
        let x = fk.point(j, &V3::from(local));
        let jac = h.point_jacobian(&fk, j, &x);
        let step = 1e-6;
        for k in 0..q.len() {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[k] += step;
            qm[k] -= step;
            let fd = (h.fk_params(&qp, &r_ref).point(j, &V3::from(local)) - h.fk_params(&qm, &r_ref).point(j, &V3::from(local))) / (2.0 * step);
            for r in 0..3 {
                prop_assert!((fd[r] - jac[(r, k)]).abs() < 1e-7, "joint {j} column {k} row {r}: {} vs {}", fd[r], jac[(r, k)]);
            }
        }
    }

    /// A pose written as grasps.json writes it (rotation as rows) reads back bit for bit.
    #[test]
    fn a_pose_survives_its_json(
        w in prop::array::uniform3(-3.1..3.1f64),
        t in prop::array::uniform3(-1.0..1.0f64),
        u in unit_list(),
    ) {
        let p = pose_of(w, t, &u);
        let back: HandPose = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
        prop_assert_eq!(back, p);
    }
}

struct Scene {
    model: EnergyModel,
    hull: HullSampler,
}

/// Development objects of three categories (whole-object requests).
fn scenes() -> &'static Vec<Scene> {
    static S: OnceLock<Vec<Scene>> = OnceLock::new();
    S.get_or_init(|| {
        ["mug_00", "hammer_00", "saucepan_00"]
            .iter()
            .map(|n| {
                let obj = Object::load(
                    &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                        .join("objects/procedural")
                        .join(n),
                    1.0,
                )
                .unwrap();
                let req = parts::resolve(&obj, &[], &[], None).unwrap();
                let model = EnergyModel::new(hand().clone(), &obj, &req, Config::default()).unwrap();
                let hull = HullSampler::new(&obj, &req, 0.0).unwrap();
                Scene { model, hull }
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(config(12))]

    /// The total energy (default weights) at a random start on a random object is finite,
    /// and its gradient matches central differences (a kink inside one step size is allowed
    /// to miss at that size, as in tests/energy_gradients.rs).
    #[test]
    fn energy_is_finite_and_its_gradient_matches(object in 0usize..3, seed in any::<u64>()) {
        let s = &scenes()[object];
        let m = &s.model;
        let mut rng = StdRng::seed_from_u64(seed);
        let pose = initial_pose(&m.hand, &s.hull, &m.config.init, &mut rng);
        let contacts = ContactSlots::new(&m.hand).initial(&mut rng, 3);
        let mut q = pose.to_params();
        for (k, d) in m.hand.dofs.iter().enumerate() {
            q[6 + k] = q[6 + k].clamp(d.lo + 1e-3, d.hi - 1e-3);
        }
        let mut g = vec![0.0; q.len()];
        let mut acc = GradAcc::new(&m.hand);
        let t = m.evaluate(&q, &pose.rotation, &contacts, Some((&mut g, &mut acc)));
        let e0 = t.total(&m.config.weights);
        prop_assert!(e0.is_finite() && t.values().iter().all(|v| v.is_finite()), "terms {t:?}");
        prop_assert!(g.iter().all(|x| x.is_finite()));
        let energy = |q: &[f64]| m.evaluate(q, &pose.rotation, &contacts, None).total(&m.config.weights);
        for (i, &gi) in g.iter().enumerate() {
            let r = common::matches_central_difference(energy, &q, i, gi, e0);
            prop_assert!(r.is_ok(), "object {object}, parameter {i}: finite difference {r:?} (value, step) vs analytic {gi}");
        }
    }
}
