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
            "<child link=\"f2b\"/><mimic joint=\"nowhere\"/>",
            "",
            &["f2_dist", "mimics 'nowhere'"],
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

/// The same robot with every revolute joint's axis and limits reversed (flexion negative, as
/// LEAP's URDF has it) is the same hand: the same shapes, palm side and palmar directions, each
/// DoF's axis and open angle negated.
#[test]
fn reversed_joint_conventions_give_the_same_hand() {
    let d = tmp("reversed");
    let urdf = common::write_test_urdf(&d);
    let text = std::fs::read_to_string(&urdf).unwrap();
    let mut rev = text.clone();
    for (n, kind, _, _, _, _, axis, lim) in common::TEST_URDF_JOINTS {
        if kind != "revolute" {
            continue;
        }
        let from = format!(
            "<axis xyz=\"{} {} {}\"/><limit lower=\"{}\" upper=\"{}\"",
            axis[0], axis[1], axis[2], lim[0], lim[1]
        );
        let to = format!(
            "<axis xyz=\"{} {} {}\"/><limit lower=\"{}\" upper=\"{}\"",
            -axis[0], -axis[1], -axis[2], -lim[1], -lim[0]
        );
        assert!(rev.contains(&from), "{n}");
        rev = rev.replacen(&from, &to, 1);
    }
    let p = d.join("reversed.urdf");
    std::fs::write(&p, rev).unwrap();
    let (a, b) = (HandModel::load_urdf(&urdf).unwrap(), HandModel::load_urdf(&p).unwrap());
    assert_eq!(a.links.len(), b.links.len());
    for (la, lb) in a.links.iter().zip(&b.links) {
        assert_eq!((la.joint, la.finger), (lb.joint, lb.finger));
        assert!((la.palmar - lb.palmar).norm() < 1e-12, "{:?}", la.finger);
        match (&la.shape, &lb.shape) {
            (
                dexgrasp::hand::Shape::Capsule { a: a1, b: b1, .. },
                dexgrasp::hand::Shape::Capsule { a: a2, b: b2, .. },
            ) => {
                assert!((a1 - a2).norm() < 1e-12 && (b1 - b2).norm() < 1e-12)
            }
            (
                dexgrasp::hand::Shape::RoundedBox { center: c1, .. },
                dexgrasp::hand::Shape::RoundedBox { center: c2, .. },
            ) => {
                assert!((c1 - c2).norm() < 1e-12)
            }
            _ => panic!("shape kinds differ"),
        }
    }
    assert!((a.palm_frame().1 - b.palm_frame().1).norm() < 1e-12);
    for (da, db) in a.dofs.iter().zip(&b.dofs) {
        if da.name == "f2_dist" {
            continue; // continuous: ±π either way
        }
        assert!((da.axis + db.axis).norm() < 1e-12, "{}", da.name);
        assert!(
            (da.open + db.open).abs() < 1e-12 && (da.lo + db.hi).abs() < 1e-12,
            "{}",
            da.name
        );
    }
}

/// A URDF without collision elements (a CAD export such as ghand's LEAP) uses its visual
/// meshes, pooled per moving joint: two 30 mm prisms stacked on one link, one of them on a
/// fixed child, become one capsule spanning both.
#[test]
fn visual_meshes_are_pooled_when_there_is_no_collision() {
    let d = tmp("visual");
    let text = std::fs::read_to_string(common::write_test_urdf(&d)).unwrap();
    let mut vis = text
        .replace(
            "<visual><geometry><box size=\"1 1 1\"/></geometry></visual><collision>",
            "<visual>",
        )
        .replace("</collision>", "</visual>");
    assert!(!vis.contains("collision"));
    // a second prism 30 mm further along f1c, on a fixed child link
    vis = vis.replace(
        "</robot>",
        "<link name=\"f1c_more\"><visual><origin xyz=\"0 0 0.03\"/><geometry><mesh filename=\"meshes/phalanx.obj\" scale=\"0.001 0.001 0.001\"/></geometry></visual></link>\n  <joint name=\"f1c_fix\" type=\"fixed\"><parent link=\"f1c\"/><child link=\"f1c_more\"/></joint>\n</robot>",
    );
    let p = d.join("visual.urdf");
    std::fs::write(&p, vis).unwrap();
    let hand = HandModel::load_urdf(&p).unwrap();
    let k = hand.joints.iter().position(|j| j.name == "f1_dist").unwrap();
    let shapes: Vec<_> = hand.links.iter().filter(|l| l.joint == k).collect();
    assert_eq!(shapes.len(), 1, "one pooled shape on f1_dist");
    match shapes[0].shape {
        dexgrasp::hand::Shape::Capsule { a, b, radius } => {
            // the prisms span 60 mm along the link: the capsule's segment does
            let len = (b - a).norm();
            assert!((len - 0.06).abs() < 1e-9, "length {len}");
            assert!((radius - 0.008).abs() < 1e-3, "radius {radius}");
        }
        _ => panic!("a capsule expected"),
    }
}

/// The fetched robot hands (`scripts/fetch_hands.sh`, which `.ci/run` runs): Allegro and
/// LEAP (ghand's CAD URDF: no collision elements, flexion negative) load with their digits, and
/// their forward kinematics equal yourdfpy's (`tests/py/urdf_fk.py`) at 20 random joint vectors.
#[test]
fn fetched_robot_hands_equal_yourdfpys_kinematics() {
    let Some(dir) = common::robot_hands_dir() else { return };
    let d = tmp("fetched");
    std::fs::create_dir_all(&d).unwrap();
    for (file, ndof, digits) in [
        ("allegro/urdf/allegro_right_hand.urdf", 16, 4),
        ("leap/urdf/ghand_right.urdf", 16, 4),
    ] {
        let path = dir.join(file);
        let hand = HandModel::load_urdf(&path).unwrap();
        assert_eq!(hand.ndof(), ndof, "{file}");
        let mut fingers: Vec<Finger> = Vec::new();
        for l in &hand.links {
            if l.finger != Finger::Palm && !fingers.contains(&l.finger) {
                fingers.push(l.finger);
            }
        }
        assert_eq!(fingers.len(), digits, "{file}");
        assert!(fingers.contains(&Finger::Thumb), "{file}");
        // flexion closes toward the palm: each digit's tip moves palmward when its flexion DoFs
        // move 0.3 rad from the open pose toward their flexion side
        let (_, palmar) = hand.palm_frame();
        for f in &fingers {
            let tip_link = hand.links.iter().find(|l| l.finger == *f && l.tip.is_some()).unwrap();
            let tip = |joints: Vec<f64>| {
                let fk = hand.fk(&HandPose {
                    translation: V3::zeros(),
                    rotation: M3::identity(),
                    joints,
                });
                fk.point(tip_link.joint, &tip_link.tip.unwrap())
            };
            let open = hand.open_pose();
            let mut closed = open.clone();
            for (i, dof) in hand.dofs.iter().enumerate() {
                let side = if dof.hi >= 2.0 * dof.lo.abs() && dof.hi > 0.0 {
                    1.0
                } else if -dof.lo >= 2.0 * dof.hi.max(0.0) {
                    -1.0
                } else {
                    0.0
                };
                closed[i] = (open[i] + 0.3 * side).clamp(dof.lo, dof.hi);
            }
            assert!(
                (tip(closed) - tip(open)).dot(&palmar) > 0.0,
                "{file}: {f:?} does not close palmward"
            );
        }
        if !common::python_imports_or_skip("yourdfpy", "DEXGRASP_REQUIRE_MUJOCO", "yourdfpy==0.0.60") {
            continue;
        }
        let mut rng = StdRng::seed_from_u64(9);
        let configs: Vec<Vec<f64>> = (0..20)
            .map(|_| hand.dofs.iter().map(|x| rng.random_range(x.lo..x.hi)).collect())
            .collect();
        let cp = d.join("configs.json");
        common::write_joint_configs(&hand, &configs, &cp);
        let o = std::process::Command::new("python3")
            .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/py/urdf_fk.py"))
            .arg(&path)
            .arg(&cp)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let theirs: Vec<serde_json::Value> = serde_json::from_slice(&o.stdout).unwrap();
        for (c, t) in configs.iter().zip(&theirs) {
            let fk = hand.fk(&HandPose {
                translation: V3::zeros(),
                rotation: M3::identity(),
                joints: c.clone(),
            });
            for (i, dof) in hand.dofs.iter().enumerate() {
                let j = &t[dof.name.as_str()];
                let o = V3::new(
                    j["origin"][0].as_f64().unwrap(),
                    j["origin"][1].as_f64().unwrap(),
                    j["origin"][2].as_f64().unwrap(),
                );
                let a = V3::new(
                    j["axis"][0].as_f64().unwrap(),
                    j["axis"][1].as_f64().unwrap(),
                    j["axis"][2].as_f64().unwrap(),
                );
                assert!(
                    (fk.pos[dof.joint] - o).norm() < 1e-9,
                    "{file} {}: {:?} vs {o:?}",
                    dof.name,
                    fk.pos[dof.joint]
                );
                assert!((fk.dof_axis[i] - a).norm() < 1e-9, "{file} {} axis", dof.name);
            }
        }
    }
}

/// Coupled joints (URDF `<mimic>`): every stage of every grasp keeps the coupling, the limits
/// of the source are narrowed to keep the coupled joint in its own, a robot hand's grasps carry
/// no MANO block, and the exported MJCF (an `<equality><joint>`) and URDF (`<mimic>`) say so;
/// MuJoCo loads the MJCF with its one equality.
#[test]
fn grasp_with_coupled_joints() {
    let d = tmp("mimic");
    let text = std::fs::read_to_string(common::write_test_urdf(&d)).unwrap();
    // f1_dist = 0.5 f1_flex + 0.2 (f1_dist's limits [0, 1.5] leave f1_flex its own [-0.1, 1.6])
    let from = "<child link=\"f1c\"/>";
    assert!(text.contains(from));
    let p = d.join("mimic.urdf");
    std::fs::write(
        &p,
        text.replacen(
            from,
            "<child link=\"f1c\"/><mimic joint=\"f1_flex\" multiplier=\"0.5\" offset=\"0.2\"/>",
            1,
        ),
    )
    .unwrap();
    let v = common::grasp_with_hand(&p, 1, &d.join("g.json"));
    let g = v["grasps"].as_array().unwrap();
    assert!(!g.is_empty());
    for x in g {
        assert!(x.get("mano").is_none(), "a robot hand's grasp has no MANO block");
        for stage in [&x["joints"], &x["pregrasp"]["joints"], &x["squeeze"]["joints"]] {
            let (a, b) = (stage["f1_dist"].as_f64().unwrap(), stage["f1_flex"].as_f64().unwrap());
            assert!((a - (0.5 * b + 0.2)).abs() < 1e-9, "f1_dist {a} vs f1_flex {b}");
        }
    }
    let export = |format: &str| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
            .args(["hand", "export", "--format", format, "--out"])
            .arg(d.join("export"))
            .arg("--hand")
            .arg(&p)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::path::PathBuf::from(String::from_utf8_lossy(&o.stdout).trim())
    };
    let mj = export("mjcf");
    let mj_text = std::fs::read_to_string(&mj).unwrap();
    assert!(
        mj_text.contains(r#"<joint joint1="f1_dist" joint2="f1_flex" polycoef="0.2 0.5 0 0 0"/>"#),
        "{mj_text}"
    );
    let ur_text = std::fs::read_to_string(export("urdf")).unwrap();
    assert!(ur_text.contains(r#"<mimic joint="f1_flex" multiplier="0.5" offset="0.2"/>"#));
    if common::python_imports_or_skip("mujoco", "DEXGRASP_REQUIRE_MUJOCO", "mujoco==4.1.0") {
        let o = std::process::Command::new("python3")
            .args([
                "-c",
                "import mujoco, sys; m = mujoco.MjModel.from_xml_path(sys.argv[1]); print(m.neq)",
            ])
            .arg(&mj)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "1");
    }
}

/// A sidecar `<file>.dexgrasp.json` overrides the rules: digits named (index and middle
/// swapped), a flexion sense and an open angle set, a link skipped, the contact rule replaced;
/// a bad sidecar is an error naming it.
#[test]
fn a_sidecar_overrides_the_rules() {
    let d = tmp("sidecar");
    let urdf = common::write_test_urdf(&d);
    let plain = HandModel::load_urdf(&urdf).unwrap();
    let digit = |h: &HandModel, j: &str| h.links.iter().find(|l| h.joints[l.joint].name == j).unwrap().finger;
    let side = d.join("tri_hand.urdf.dexgrasp.json");
    let write = |v: serde_json::Value| std::fs::write(&side, v.to_string()).unwrap();
    let plain_f1 = digit(&plain, "f1_flex");
    let other = if plain_f1 == Finger::Index {
        Finger::Middle
    } else {
        Finger::Index
    };
    write(serde_json::json!({
        "doc": "swap the two fingers",
        "digits": {"thumb": "th_flex", other.name(): "f1_dist", plain_f1.name(): "f2_flex"},
        "flexion": {"f1_abd": 0},
        "open": {"f1_flex": 0.5},
        "skip_links": ["th2_tip"],
        "contact_rule": {"axial_fractions": [0.5], "angles_deg": [0.0], "palm_grid": [2, 2]}
    }));
    let h = HandModel::load_urdf(&urdf).unwrap();
    assert_eq!(digit(&h, "f1_flex"), other);
    assert_eq!(digit(&h, "f2_flex"), plain_f1);
    assert_eq!(digit(&h, "th_base"), Finger::Thumb);
    assert_eq!(h.dofs.iter().find(|x| x.name == "f1_flex").unwrap().open, 0.5);
    assert_eq!(h.links.len() + 1, plain.links.len(), "th2_tip's sphere skipped");
    assert!(h.contacts.len() < plain.contacts.len());
    // errors name the sidecar and the key
    for (v, needle) in [
        (serde_json::json!({"digit": {}}), "unknown field"),
        (serde_json::json!({"open": {"nowhere": 0.1}}), "nowhere"),
        (serde_json::json!({"open": {"f1_flex": 9.0}}), "outside"),
        (serde_json::json!({"flexion": {"f1_flex": 2}}), "not 1, -1 or 0"),
        (serde_json::json!({"skip_links": ["ghost"]}), "ghost"),
        (serde_json::json!({"digits": {"thumb": "th_flex"}}), "not named"),
        (
            serde_json::json!({"digits": {"thumb": "th_flex", "index": "f1_flex", "middle": "f1_dist"}}),
            "twice",
        ),
    ] {
        write(v);
        let e = HandModel::load_urdf(&urdf).unwrap_err().to_string();
        assert!(
            e.contains(needle) && e.contains("tri_hand.urdf.dexgrasp.json"),
            "{needle}: {e}"
        );
    }
}

/// `grasp` and `hand check` with the URDF hand.
#[test]
fn grasp_with_a_urdf_hand() {
    let d = tmp("grasp");
    let urdf = common::write_test_urdf(&d);
    let v = common::grasp_with_hand(&urdf, 1, &d.join("g.json"));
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
