//! Every energy term's gradient against central finite differences at random poses.
use dexgrasp::config::{Config, Weights};
use dexgrasp::energy::{EnergyModel, Terms};
use dexgrasp::hand::{GradAcc, HandModel};
use dexgrasp::math::{M3, V3, exp_so3};
use dexgrasp::object::parts;
use dexgrasp::object::procedural::demo_object;
use dexgrasp::optim::init::{ContactSlots, HullSampler, initial_pose};
use rand::{RngExt, SeedableRng, rngs::StdRng};
use std::sync::OnceLock;

mod common;

fn zero_weights() -> Weights {
    Weights {
        fc: 0.0,
        cone: 0.0,
        rank: 0.0,
        dis: 0.0,
        pen: 0.0,
        hpen: 0.0,
        spen: 0.0,
        joints: 0.0,
        part: 0.0,
        table: 0.0,
    }
}

struct Fixture {
    base: EnergyModel,
    hull: HullSampler,
}

fn make_fixture(hand: HandModel) -> Fixture {
    let obj = demo_object().unwrap();
    let req = parts::resolve(&obj, &["handle".into()], &[], None).unwrap();
    let mut cfg = Config::default();
    cfg.energy.table = Some([0.0, 0.0, 1.0, 0.02]);
    cfg.energy.rank_eps = 0.05; // large, so the rank term is active at test poses
    let base = EnergyModel::new(hand, &obj, &req, cfg).unwrap();
    let hull = HullSampler::new(&obj, &req, 0.0).unwrap();
    Fixture { base, hull }
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| make_fixture(HandModel::default_hand()))
}

/// Check one term (selected by `pick`) at `n` random poses; returns how many had it active.
fn check_term(set: fn(&mut Weights), pick: fn(&Terms) -> f64, seed: u64) -> usize {
    check_term_on(fixture(), set, pick, seed)
}

fn check_term_on(f: &Fixture, set: fn(&mut Weights), pick: fn(&Terms) -> f64, seed: u64) -> usize {
    let mut m = f.base.clone();
    let mut w = zero_weights();
    set(&mut w);
    m.config.weights = w;
    let slots = ContactSlots::new(&m.hand);
    let mut rng = StdRng::seed_from_u64(seed);
    let mut ip = m.config.init.clone();
    ip.standoff = [-0.035, 0.0];
    ip.joint_sigma = 0.35;
    let mut active = 0;
    for _ in 0..12 {
        let pose = initial_pose(&m.hand, &f.hull, &ip, &mut rng);
        let contacts = slots.initial(&mut rng, 3);
        let r_ref: M3 = pose.rotation;
        let mut q = pose.to_params();
        // a non-zero rotation parameter exercises the left Jacobian
        for x in &mut q[3..6] {
            *x = rng.random_range(-0.3..0.3);
        }
        // keep joints off the exact bounds (a kink), push some beyond them
        for (k, d) in m.hand.dofs.iter().enumerate() {
            q[6 + k] = q[6 + k].clamp(d.lo + 1e-3, d.hi - 1e-3);
        }
        for x in &mut q[6..] {
            if rng.random::<f64>() < 0.2 {
                *x += rng.random_range(-0.3..0.3);
            }
        }
        let mut g = vec![0.0; q.len()];
        let mut acc = GradAcc::new(&m.hand);
        let t = m.evaluate(&q, &r_ref, &contacts, Some((&mut g, &mut acc)));
        let e0 = t.total(&m.config.weights);
        assert!((pick(&t) - e0).abs() < 1e-12, "weights isolate the term");
        if e0 > 0.0 {
            active += 1;
        }
        let energy = |q: &[f64]| m.evaluate(q, &r_ref, &contacts, None).total(&m.config.weights);
        for (i, &gi) in g.iter().enumerate() {
            if let Err((fd, h)) = common::matches_central_difference(energy, &q, i, gi, e0) {
                panic!("param {i}: finite difference {fd} (h {h}) vs analytic {gi}");
            }
        }
    }
    active
}

#[test]
fn gradient_force_closure() {
    assert!(check_term(|w| w.fc = 1.0, |t| t.fc, 1) > 5);
}
#[test]
fn gradient_friction_cone() {
    assert!(check_term(|w| w.cone = 1.0, |t| t.cone, 12) > 5);
}
#[test]
fn gradient_rank() {
    assert!(check_term(|w| w.rank = 1.0, |t| t.rank, 2) > 3);
}
#[test]
fn gradient_contact_distance() {
    assert!(check_term(|w| w.dis = 1.0, |t| t.dis, 3) > 5);
}
#[test]
fn gradient_object_into_hand() {
    assert!(check_term(|w| w.pen = 1.0, |t| t.pen, 4) > 3);
}
#[test]
fn gradient_hand_into_object() {
    assert!(check_term(|w| w.hpen = 1.0, |t| t.hpen, 5) > 3);
}
#[test]
fn gradient_self_penetration() {
    assert!(check_term(|w| w.spen = 1.0, |t| t.spen, 6) > 3);
}
#[test]
fn gradient_joint_limits() {
    assert!(check_term(|w| w.joints = 1.0, |t| t.joints, 7) > 3);
}
#[test]
fn gradient_part() {
    assert!(check_term(|w| w.part = 1.0, |t| t.part, 8) > 3);
}
#[test]
fn gradient_table() {
    assert!(check_term(|w| w.table = 1.0, |t| t.table, 9) > 2);
}
/// The hand-into-object term with scene obstacles (`EnergyModel::set_obstacles`): a solid
/// ball beside the object and a slab under it; the obstacles' part is active at several of
/// the test poses.
#[test]
fn gradient_hand_into_obstacles() {
    let base = fixture();
    let obj = demo_object().unwrap();
    let (lo, hi) = obj.bbox;
    let ball = V3::new(hi.x + 0.01, 0.5 * (lo.y + hi.y), 0.5 * (lo.z + hi.z));
    let mut m = base.base.clone();
    m.set_obstacles(0.12, 0.005, |p| ((p - ball).norm() - 0.03).min(p.z - (lo.z - 0.005)));
    let f = Fixture {
        base: m,
        hull: HullSampler::new(&obj, &parts::resolve(&obj, &["handle".into()], &[], None).unwrap(), 0.0).unwrap(),
    };
    assert!(check_term_on(&f, |w| w.hpen = 1.0, |t| t.hpen, 15) > 3);
    // poses where the obstacles add to the term
    let mut rng = StdRng::seed_from_u64(15);
    let mut ip = f.base.config.init.clone();
    ip.standoff = [-0.035, 0.0];
    let slots = ContactSlots::new(&f.base.hand);
    let mut adds = 0;
    for _ in 0..12 {
        let pose = initial_pose(&f.base.hand, &f.hull, &ip, &mut rng);
        let contacts = slots.initial(&mut rng, 3);
        let q = pose.to_params();
        let hpen = |m: &EnergyModel| m.evaluate(&q, &pose.rotation, &contacts, None).hpen;
        adds += usize::from(hpen(&f.base) > hpen(&base.base) + 1e-9);
    }
    assert!(adds >= 3, "the obstacles add to the term at {adds} of 12 poses");
}

/// Every term with the test URDF robot hand and hands made from a (synthetic) MANO file, right
/// and left, shaped.
#[test]
fn gradients_with_other_hands() {
    let urdf_dir = std::env::temp_dir().join(format!("dexgrasp_grad_urdf_{}", std::process::id()));
    let mut hands = vec![(
        "tri_hand.urdf".to_string(),
        HandModel::load_urdf(&common::write_test_urdf(&urdf_dir)).unwrap(),
    )];
    let mjcf_dir = std::env::temp_dir().join(format!("dexgrasp_grad_mjcf_{}", std::process::id()));
    hands.push((
        "hand.xml (MJCF)".to_string(),
        HandModel::load_mjcf(&common::write_test_mjcf(&mjcf_dir)).unwrap(),
    ));
    // the fetched robot hands (scripts/fetch_hands.sh; .ci/run sets DEXGRASP_ROBOT_HANDS)
    if let Some(dir) = common::robot_hands_dir() {
        for f in [
            "allegro/urdf/allegro_right_hand.urdf",
            "leap/urdf/ghand_right.urdf",
            "shadow/hand/shadow_hand.xml",
        ] {
            let p = dir.join(f);
            let hand = if f.ends_with(".xml") {
                HandModel::load_mjcf(&p)
            } else {
                HandModel::load_urdf(&p)
            };
            hands.push((f.to_string(), hand.unwrap()));
        }
    }
    if let Some(dir) = common::synthetic_mano_dir() {
        for (file, betas) in [("MANO_RIGHT.pkl", vec![0.8, -1.2, 0.5]), ("MANO_LEFT.pkl", vec![])] {
            hands.push((file.to_string(), HandModel::load_mano(&dir.join(file), &betas).unwrap()));
        }
    }
    type Term = (&'static str, fn(&mut Weights), fn(&Terms) -> f64);
    let terms: [Term; 10] = [
        ("fc", |w| w.fc = 1.0, |t| t.fc),
        ("cone", |w| w.cone = 1.0, |t| t.cone),
        ("rank", |w| w.rank = 1.0, |t| t.rank),
        ("dis", |w| w.dis = 1.0, |t| t.dis),
        ("pen", |w| w.pen = 1.0, |t| t.pen),
        ("hpen", |w| w.hpen = 1.0, |t| t.hpen),
        ("spen", |w| w.spen = 1.0, |t| t.spen),
        ("joints", |w| w.joints = 1.0, |t| t.joints),
        ("part", |w| w.part = 1.0, |t| t.part),
        ("table", |w| w.table = 1.0, |t| t.table),
    ];
    for (file, hand) in hands {
        let f = make_fixture(hand);
        for (k, (name, set, pick)) in terms.iter().enumerate() {
            let active = check_term_on(&f, *set, *pick, 40 + k as u64);
            // every term is exercised somewhere (the table and self-penetration less often)
            assert!(active >= 1, "{file}: term {name} never active");
        }
    }
}

#[test]
fn gradient_total_default_weights() {
    let f = fixture();
    let m = f.base.clone();
    let slots = ContactSlots::new(&m.hand);
    let mut rng = StdRng::seed_from_u64(11);
    let pose = initial_pose(&m.hand, &f.hull, &m.config.init, &mut rng);
    let c = slots.initial(&mut rng, 3);
    let mut q = pose.to_params();
    for (k, d) in m.hand.dofs.iter().enumerate() {
        q[6 + k] = q[6 + k].clamp(d.lo + 1e-3, d.hi - 1e-3);
    }
    let mut g = vec![0.0; q.len()];
    let mut acc = GradAcc::new(&m.hand);
    m.evaluate(&q, &pose.rotation, &c, Some((&mut g, &mut acc)));
    for i in 0..q.len() {
        let h = 1e-6;
        let mut qp = q.clone();
        qp[i] += h;
        let mut qm = q.clone();
        qm[i] -= h;
        let fd = (m.evaluate(&qp, &pose.rotation, &c, None).total(&m.config.weights)
            - m.evaluate(&qm, &pose.rotation, &c, None).total(&m.config.weights))
            / (2.0 * h);
        assert!((fd - g[i]).abs() <= 1e-4 * fd.abs().max(1.0), "{i}: {fd} vs {}", g[i]);
    }
    let _ = (V3::zeros(), exp_so3(&V3::zeros()));
}

/// A coupled DoF (URDF `<mimic>`: f2_dist = 0.8 f2_flex + 0.1): the optimizer's gradient,
/// [`HandModel::fold_coupled`] of the energy's, is the gradient of `E(couple(q))` — central
/// differences of the coupled energy agree with it in every parameter (zero along the coupled
/// DoF itself), with all terms at their default weights.
#[test]
fn coupled_dof_gradient_is_the_chain_rule() {
    let d = std::env::temp_dir().join(format!("dexgrasp_grad_mimic_{}", std::process::id()));
    let text = std::fs::read_to_string(common::write_test_urdf(&d)).unwrap();
    let coupled = text.replacen(
        "<child link=\"f2b\"/>",
        "<child link=\"f2b\"/><mimic joint=\"f2_flex\" multiplier=\"0.8\" offset=\"0.1\"/>",
        1,
    );
    let p = d.join("mimic.urdf");
    std::fs::write(&p, coupled).unwrap();
    let hand = HandModel::load_urdf(&p).unwrap();
    let k = hand.dofs.iter().position(|x| x.name == "f2_dist").unwrap();
    let src = hand.dofs.iter().position(|x| x.name == "f2_flex").unwrap();
    let mimic = hand.dofs[k].mimic.expect("f2_dist is coupled");
    assert_eq!((mimic.source, mimic.multiplier, mimic.offset), (src, 0.8, 0.1));
    let f = make_fixture(hand);
    let m = &f.base;
    let slots = ContactSlots::new(&m.hand);
    let mut rng = StdRng::seed_from_u64(31);
    let mut ip = m.config.init.clone();
    ip.standoff = [-0.035, 0.0];
    for _ in 0..6 {
        let pose = initial_pose(&m.hand, &f.hull, &ip, &mut rng);
        // the initial pose is coupled already
        assert!((pose.joints[k] - (0.8 * pose.joints[src] + 0.1)).abs() < 1e-12);
        let contacts = slots.initial(&mut rng, 3);
        let r_ref: M3 = pose.rotation;
        let mut q = pose.to_params();
        for (j, dd) in m.hand.dofs.iter().enumerate() {
            q[6 + j] = q[6 + j].clamp(dd.lo + 1e-3, dd.hi - 1e-3);
        }
        m.hand.couple(&mut q[6..]);
        let mut g = vec![0.0; q.len()];
        let mut acc = GradAcc::new(&m.hand);
        let t = m.evaluate(&q, &r_ref, &contacts, Some((&mut g, &mut acc)));
        m.hand.fold_coupled(&mut g[6..]);
        assert_eq!(g[6 + k], 0.0);
        let e0 = t.total(&m.config.weights);
        let energy = |x: &[f64]| {
            let mut x = x.to_vec();
            m.hand.couple(&mut x[6..]);
            m.evaluate(&x, &r_ref, &contacts, None).total(&m.config.weights)
        };
        for (i, &gi) in g.iter().enumerate() {
            if let Err((fd, h)) = common::matches_central_difference(energy, &q, i, gi, e0) {
                panic!("param {i}: finite difference {fd} (h {h}) vs folded analytic {gi}");
            }
        }
    }
}
