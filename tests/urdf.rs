//! Robot hands from URDF: the imported hand's forward kinematics equal URDF's own composition
//! `T_child = T_parent · T_origin(xyz, rpy) · Rot(axis, q)` (computed here with 4 × 4 matrices,
//! independently of the importer's folding of rest rotations) at random joint vectors; digits
//! and palm side are found; bad files are errors naming the element, from the library and as
//! exit 2 from `hand check`; `grasp` works with the hand.
use dexgrasp::hand::{Finger, HandModel, HandPose};
use dexgrasp::math::{M3, V3, exp_so3};
use nalgebra::Matrix4;
use rand::{RngExt, SeedableRng, rngs::StdRng};

mod common;

fn tmp(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("dexgrasp_urdf_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn rpy(r: [f64; 3]) -> M3 {
    exp_so3(&(V3::z() * r[2])) * exp_so3(&(V3::y() * r[1])) * exp_so3(&(V3::x() * r[0]))
}

fn iso(r: M3, t: V3) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&t);
    m
}

/// URDF's own forward kinematics: each link's world transform for joint values `q` (by name).
fn urdf_fk(q: &dyn Fn(&str) -> f64) -> std::collections::HashMap<&'static str, Matrix4<f64>> {
    let mut t = std::collections::HashMap::new();
    t.insert("base", Matrix4::identity());
    for (n, kind, p, c, xyz, r, axis, _) in common::TEST_URDF_JOINTS {
        let a = V3::from(axis).normalize();
        let angle = if kind == "fixed" { 0.0 } else { q(n) };
        let m = t[p] * iso(rpy(r), V3::from(xyz)) * iso(exp_so3(&(a * angle)), V3::zeros());
        t.insert(c, m);
    }
    t
}

#[test]
fn urdf_kinematics_equal_urdfs_own() {
    let d = tmp("fk");
    let hand = HandModel::load_urdf(&common::write_test_urdf(&d)).unwrap();
    let moving: Vec<_> = common::TEST_URDF_JOINTS.iter().filter(|j| j.1 != "fixed").collect();
    assert_eq!(hand.ndof(), moving.len());
    // document order, one DoF per moving joint, named as the joint; continuous: ±π
    let names: Vec<&str> = hand.dofs.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names, moving.iter().map(|j| j.0).collect::<Vec<_>>());
    let f2d = hand.dofs.iter().find(|d| d.name == "f2_dist").unwrap();
    assert_eq!((f2d.lo, f2d.hi), (-std::f64::consts::PI, std::f64::consts::PI));
    let rest = urdf_fk(&|_| 0.0);
    let mut rng = StdRng::seed_from_u64(5);
    for _ in 0..20 {
        let joints: Vec<f64> = hand.dofs.iter().map(|d| rng.random_range(d.lo..d.hi)).collect();
        let pose = HandPose {
            translation: V3::from_fn(|_, _| rng.random_range(-0.1..0.1)),
            rotation: exp_so3(&V3::from_fn(|_, _| rng.random_range(-2.0..2.0))),
            joints: joints.clone(),
        };
        let fk = hand.fk(&pose);
        let q = |n: &str| joints[hand.dofs.iter().position(|d| d.name == n).unwrap()];
        let t = urdf_fk(&q);
        let world = iso(pose.rotation, pose.translation);
        for (n, _, _, c, ..) in moving.iter().copied() {
            let k = hand.joints.iter().position(|j| j.name == *n).unwrap();
            let m = world * t[c];
            let pos = V3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
            // our frames keep the rest orientation: R_ours = R_urdf(q) · R_urdf(0)ᵀ
            let r: M3 = m.fixed_view::<3, 3>(0, 0).into_owned() * rest[c].fixed_view::<3, 3>(0, 0).transpose();
            assert!((fk.pos[k] - pos).norm() < 1e-12, "{n}: {:?} vs {pos:?}", fk.pos[k]);
            assert!((fk.rot[k] - r).norm() < 1e-12, "{n} rotation");
        }
    }
    // digits: the thumb by its base, the fingers by name order of their line; palm side where
    // flexion moves the fingertips
    let digit = |j: &str| {
        hand.links
            .iter()
            .find(|l| hand.joints[l.joint].name == j)
            .unwrap()
            .finger
    };
    assert_eq!(digit("th_base"), Finger::Thumb);
    assert!(matches!(
        (digit("f1_flex"), digit("f2_flex")),
        (Finger::Index, Finger::Middle) | (Finger::Middle, Finger::Index)
    ));
    assert_eq!(digit("base"), Finger::Palm);
    let (_, palmar) = hand.palm_frame();
    let k = hand.dofs.iter().position(|d| d.name == "f1_flex").unwrap();
    let tip = |q: f64| {
        let mut j = vec![0.0; hand.ndof()];
        j[k] = q;
        let fk = hand.fk(&HandPose {
            translation: V3::zeros(),
            rotation: M3::identity(),
            joints: j,
        });
        let l = hand
            .links
            .iter()
            .find(|l| l.finger == digit("f1_flex") && l.tip.is_some())
            .unwrap();
        fk.point(l.joint, &l.tip.unwrap())
    };
    assert!((tip(0.5) - tip(0.0)).dot(&palmar) > 0.0);
    for f in [Finger::Thumb, Finger::Index, Finger::Middle] {
        assert!(!hand.candidates_of(f).is_empty(), "{f:?}");
    }
    assert!(hand.candidates_of(Finger::Ring).is_empty());
}

#[test]
fn bad_urdf_files_are_errors() {
    let d = tmp("bad");
    let good = std::fs::read_to_string(common::write_test_urdf(&d)).unwrap();
    let cases: [(&str, &str, &str, &[&str]); 8] = [
        (
            "<parent link=\"f1a\"/>",
            "<parent link=\"nowhere\"/>",
            "nowhere",
            &["f1_flex", "not defined"],
        ),
        (
            "<axis xyz=\"0 1 0\"/><limit lower=\"-0.1\" upper=\"1.6\"",
            "<axis xyz=\"0 0 0\"/><limit lower=\"-0.1\" upper=\"1.6\"",
            "",
            &["axis has zero length"],
        ),
        (
            "<sphere radius=\"0.009\"/></geometry></collision></link>\n  <link name=\"f1b\"",
            "<sphere radius=\"0\"/></geometry></collision></link>\n  <link name=\"f1b\"",
            "",
            &["f1a", "sphere radius"],
        ),
        (
            "meshes/phalanx.obj",
            "meshes/missing.obj",
            "",
            &["f1c", "missing.obj", "not found"],
        ),
        (
            "</robot>",
            "<link name=\"x1\"/><link name=\"x2\"/><joint name=\"ja\" type=\"fixed\"><parent link=\"x1\"/><child link=\"x2\"/></joint><joint name=\"jb\" type=\"fixed\"><parent link=\"x2\"/><child link=\"x1\"/></joint></robot>",
            "",
            &["cycle"],
        ),
        (
            "name=\"f2_dist\" type=\"continuous\"",
            "name=\"f2_dist\" type=\"prismatic\"",
            "",
            &["f2_dist", "prismatic"],
        ),
        (
            "<child link=\"f2b\"/>",
            "<child link=\"f2b\"/><mimic joint=\"f2_flex\"/>",
            "",
            &["f2_dist", "mimic"],
        ),
        (
            "<cylinder radius=\"0.01\" length=\"0.04\"/>",
            "<cylinder radius=\"0.0\" length=\"0.04\"/>",
            "",
            &["th1", "cylinder radius"],
        ),
    ];
    for (i, (from, to, _, needles)) in cases.iter().enumerate() {
        assert!(good.contains(from), "case {i}: '{from}' not in the file");
        let text = good.replacen(from, to, 1);
        let p = d.join(format!("bad_{i}.urdf"));
        std::fs::write(&p, &text).unwrap();
        let e = HandModel::load_urdf(&p).unwrap_err().to_string();
        for n in needles.iter() {
            assert!(
                e.contains(n) && e.contains(&format!("bad_{i}.urdf")),
                "case {i}: '{n}' not in: {e}"
            );
        }
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
            .args(["hand", "check"])
            .arg(&p)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "case {i}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(needles[0]), "case {i}");
    }
    // not XML at all, and not a robot
    for (name, text) in [("junk.urdf", "<robot"), ("norobot.urdf", "<hand/>")] {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        assert!(HandModel::load_urdf(&p).unwrap_err().to_string().contains(name));
    }
}

/// `grasp` and `hand check` with the URDF hand.
#[test]
fn grasp_with_a_urdf_hand() {
    let d = tmp("grasp");
    let urdf = common::write_test_urdf(&d);
    let out = d.join("g.json");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(["grasp", "--num", "2", "--seed", "1", "--hand"])
        .arg(&urdf)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["hand"]["name"], "tri_hand");
    let g = v["grasps"].as_array().unwrap();
    assert!(!g.is_empty());
    for x in g {
        assert_eq!(x["joints"].as_object().unwrap().len(), 7);
        assert!(x["metrics"]["max_penetration_mm"].as_f64().unwrap() <= 5.0);
    }
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(["hand", "check"])
        .arg(&urdf)
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("hand 'tri_hand'") && text.contains("f1_dist"), "{text}");
}
