//! Robot hands from MJCF: the imported hand's forward kinematics equal MuJoCo's own compiled
//! model (`tests/py/mjcf_fk.py`, MuJoCo's Python bindings) at random joint vectors — hinge
//! anchors and axes, body rotations, collision geom centres and axes — through includes,
//! default classes, every orientation form, degrees, pivots off the body origin, two joints in
//! one body and the arm held above the palm; bad files are errors naming the element; `grasp`
//! works with the hand. Without MuJoCo's Python bindings the comparison says it skipped,
//! unless `DEXGRASP_REQUIRE_MUJOCO=1` (set by `.ci/run`).
use dexgrasp::hand::{Finger, HandModel, HandPose, Shape};
use dexgrasp::math::{M3, V3};
use rand::{RngExt, SeedableRng, rngs::StdRng};
use std::process::Command;

mod common;

fn tmp(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("dexgrasp_mjcf_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn v3(v: &serde_json::Value) -> V3 {
    V3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap())
}

fn m3(v: &serde_json::Value) -> M3 {
    M3::from_fn(|i, j| v[i][j].as_f64().unwrap())
}

/// Compare `hand` (read from `model`) with MuJoCo's own kinematics of the file at the all-zero
/// and 20 random joint vectors: every DoF's anchor (relative to `root_joint`'s, which the hand
/// holds as its root) and axis, every body's rotation (through the last joint in it), and every
/// primitive collision geom of the hand (not in `skip_bodies`, larger than 1 mm) as one of our
/// shapes with its centre, axis and radius. Returns how many geoms were matched per vector, or
/// `None` when MuJoCo's Python bindings are missing (and not required).
fn compare_with_mujoco(
    hand: &HandModel,
    model: &std::path::Path,
    top: &str,
    root_joint: &str,
    skip_bodies: &[&str],
    dir: &std::path::Path,
) -> Option<usize> {
    if !common::python_imports_or_skip("mujoco", "DEXGRASP_REQUIRE_MUJOCO", "mujoco==4.1.0") {
        return None;
    }
    let mut rng = StdRng::seed_from_u64(8);
    let mut configs: Vec<Vec<f64>> = vec![vec![0.0; hand.ndof()]];
    for _ in 0..20 {
        configs.push(hand.dofs.iter().map(|x| rng.random_range(x.lo..x.hi)).collect());
    }
    std::fs::create_dir_all(dir).unwrap();
    let cfg_path = dir.join("configs.json");
    common::write_joint_configs(hand, &configs, &cfg_path);
    let o = Command::new("python3")
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/py/mjcf_fk.py"))
        .arg(model)
        .arg(top)
        .arg(&cfg_path)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mj: Vec<serde_json::Value> = serde_json::from_slice(&o.stdout).unwrap();
    let rest = &mj[0];
    // the body each DoF's joint moves last in (its rotation is that body's)
    let mut last_in_body: std::collections::BTreeMap<String, String> = Default::default();
    for x in &hand.dofs {
        // our DoFs are in the file's order, so the last one seen in a body is its last joint
        let b = rest["joints"][x.name.as_str()]["body"].as_str().unwrap();
        last_in_body.insert(b.to_string(), x.name.clone());
    }
    let mut matched = 0;
    for (c, m) in configs.iter().zip(&mj) {
        let fk = hand.fk(&HandPose {
            translation: V3::zeros(),
            rotation: M3::identity(),
            joints: c.clone(),
        });
        let origin = v3(&m["joints"][root_joint]["anchor"]);
        for (i, dof) in hand.dofs.iter().enumerate() {
            let k = dof.joint;
            let mjj = &m["joints"][dof.name.as_str()];
            assert!(
                (fk.pos[k] - (v3(&mjj["anchor"]) - origin)).norm() < 1e-9,
                "{}: anchor {:?} vs MuJoCo {:?}",
                dof.name,
                fk.pos[k],
                v3(&mjj["anchor"]) - origin
            );
            assert!((fk.dof_axis[i] - v3(&mjj["axis"])).norm() < 1e-9, "{} axis", dof.name);
        }
        for (b, j) in &last_in_body {
            let k = hand.joints.iter().position(|x| &x.name == j).unwrap();
            let r = m3(&m["bodies"][b.as_str()]) * m3(&rest["bodies"][b.as_str()]).transpose();
            assert!((fk.rot[k] - r).norm() < 1e-9, "{b}: rotation");
        }
        // each primitive collision geom of the hand is one of our shapes: centre, axis, radius
        matched = 0;
        for (g, mg) in m["geoms"].as_object().unwrap() {
            let size: Vec<f64> = mg["size"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let ty = mg["type"].as_i64().unwrap();
            // sphere 2, capsule 3, cylinder 5, box 6 (not planes, ellipsoids, meshes)
            if skip_bodies.contains(&mg["body"].as_str().unwrap())
                || ![2, 3, 5, 6].contains(&ty)
                || size
                    .iter()
                    .take(if ty == 6 { 3 } else { 1 })
                    .fold(0.0f64, |a, &x| a.max(x))
                    <= 1e-3
            {
                continue;
            }
            let (center, z) = (v3(&mg["center"]) - origin, v3(&mg["z"]));
            let hit = hand.links.iter().any(|l| match &l.shape {
                Shape::Capsule { a, b, radius } => {
                    let (pa, pb) = (fk.point(l.joint, a), fk.point(l.joint, b));
                    ((pa + pb) / 2.0 - center).norm() < 1e-9
                        && (ty == 2 || ty == 6 || (pb - pa).normalize().cross(&z).norm() < 1e-9)
                        && (ty == 6 || (radius - size[0]).abs() < 1e-12)
                }
                Shape::RoundedBox { center: bc, .. } => (fk.point(l.joint, bc) - center).norm() < 1e-9,
            });
            assert!(hit, "geom {g}: no shape of ours at {center:?}");
            matched += 1;
        }
    }
    Some(matched)
}

/// `hand export --format mjcf` of the hand in `model`, loaded by MuJoCo (every moving body has
/// mass, also a knuckle between two joints without a shape); false when MuJoCo is missing.
fn export_loads_in_mujoco(model: &std::path::Path, dir: &std::path::Path) -> bool {
    let o = Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(["hand", "export", "--format", "mjcf", "--out"])
        .arg(dir.join("export"))
        .arg("--hand")
        .arg(model)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let xml = String::from_utf8_lossy(&o.stdout).trim().to_string();
    if !common::python_imports_or_skip("mujoco", "DEXGRASP_REQUIRE_MUJOCO", "mujoco==4.1.0") {
        return false;
    }
    let o = Command::new("python3")
        .args([
            "-c",
            "import mujoco, sys; m = mujoco.MjModel.from_xml_path(sys.argv[1]); print(m.nu)",
        ])
        .arg(&xml)
        .output()
        .unwrap();
    assert!(o.status.success(), "{xml}: {}", String::from_utf8_lossy(&o.stderr));
    true
}

#[test]
fn mjcf_kinematics_equal_mujocos_own() {
    let d = tmp("fk");
    let path = common::write_test_mjcf(&d);
    let hand = HandModel::load_mjcf(&path).unwrap();
    // the wrist above the palm is held; DoFs in document order, limits in radians
    let names: Vec<&str> = hand.dofs.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "f1_abd", "f1_flex", "f1_dist", "f2_flex", "f2_dist", "th_rot", "th_flex", "th_dist"
        ]
    );
    let lim = |n: &str| {
        let x = hand.dofs.iter().find(|x| x.name == n).unwrap();
        (x.lo, x.hi)
    };
    let deg = std::f64::consts::PI / 180.0;
    assert!((lim("f1_abd").0 + 20.0 * deg).abs() < 1e-12 && (lim("f1_abd").1 - 20.0 * deg).abs() < 1e-12);
    assert_eq!(lim("f2_dist"), (-std::f64::consts::PI, std::f64::consts::PI));
    assert!((lim("th_dist").1 - 80.0 * deg).abs() < 1e-12, "from the default class");
    // eight shapes: the visual box, the 1 mm marker, the arm and the world's are not the hand's
    assert_eq!(
        hand.links.len(),
        8,
        "{:?}",
        hand.links.iter().map(|l| &l.shape).collect::<Vec<_>>()
    );
    let digit = |j: &str| {
        hand.links
            .iter()
            .find(|l| hand.joints[l.joint].name == j)
            .unwrap()
            .finger
    };
    assert_eq!(digit("th_flex"), Finger::Thumb);
    assert_eq!(digit("f1_flex"), Finger::Index, "the finger nearer the thumb");
    assert_eq!(digit("f2_flex"), Finger::Middle);
    assert!(hand.frame.contains("wrist_flex held at 0"), "{}", hand.frame);
    if let Some(n) = compare_with_mujoco(&hand, &path, "mount", "wrist_flex", &["mount", "marker", "world"], &d) {
        assert_eq!(n, 6, "palm_box, f1_prox, f2_prox, f2_pad, th_prox, th_tip");
    }
    export_loads_in_mujoco(&path, &d);
}

/// The real Shadow hand (gymnasium-robotics' MJCF, fetched by `scripts/fetch_hands.sh`, which
/// `.ci/run` runs): MuJoCo's kinematics, the wrist held, five digits in order.
#[test]
fn shadow_hand_equals_mujocos_own() {
    let Some(dir) = common::robot_hands_dir() else { return };
    let path = dir.join("shadow/hand/shadow_hand.xml");
    let hand = HandModel::load_mjcf(&path).unwrap();
    assert_eq!(hand.ndof(), 22, "24 joints less the two wrist joints");
    assert!(
        hand.frame.contains("robot0:WRJ1, robot0:WRJ0 held at 0"),
        "{}",
        hand.frame
    );
    let digit = |j: &str| {
        hand.links
            .iter()
            .find(|l| hand.joints[l.joint].name == j)
            .unwrap()
            .finger
    };
    for (j, f) in [
        ("robot0:THJ3", Finger::Thumb),
        ("robot0:FFJ2", Finger::Index),
        ("robot0:MFJ2", Finger::Middle),
        ("robot0:RFJ2", Finger::Ring),
        ("robot0:LFJ2", Finger::Pinky),
    ] {
        assert_eq!(digit(j), f, "{j}");
    }
    let d = tmp("shadow");
    if let Some(n) = compare_with_mujoco(
        &hand,
        &path,
        "robot0:hand mount",
        "robot0:WRJ0",
        &["robot0:hand mount", "robot0:forearm", "robot0:wrist"],
        &d,
    ) {
        assert_eq!(
            n,
            2 + 3 * 4 + 1 + 3,
            "two palm boxes, 3 phalanges × 4 fingers, the metacarpal, 3 thumb"
        );
    }
    export_loads_in_mujoco(&path, &d);
}

#[test]
fn bad_mjcf_files_are_errors() {
    let d = tmp("bad");
    let good = std::fs::read_to_string(common::write_test_mjcf(&d)).unwrap();
    let cases: [(&str, &str, &str); 9] = [
        (r#"file="defaults.xml""#, r#"file="nothere.xml""#, "nothere.xml"),
        (r#"size="0.009 0.02" pos"#, r#"size="0 0.02" pos"#, "f1_prox"),
        (r#"file="phalanx.obj""#, r#"file="nope.obj""#, "f1_tip"),
        (r#"mesh="tipmesh""#, r#"mesh="nomesh""#, "nomesh"),
        (
            r#"name="f1_abd" axis="0 1 0""#,
            r#"name="f1_abd" axis="0 0 0""#,
            "f1_abd",
        ),
        (
            r#"name="f2_flex" axis"#,
            r#"name="f2_flex" type="slide" axis"#,
            "f2_flex",
        ),
        (
            "</worldbody>",
            r#"</worldbody><equality><joint joint1="f1_dist" joint2="f1_flex" polycoef="0 1 0.5 0 0"/></equality>"#,
            "f1_dist",
        ),
        (r#"range="-30 30""#, r#"range="10 30""#, "wrist_flex"),
        (r#"axisangle="0 0 1 10""#, r#"axisangle="0 0 1""#, "f1_dist"),
    ];
    for (i, (from, to, names)) in cases.iter().enumerate() {
        assert!(good.contains(from), "case {i}: '{from}' not in the test file");
        let p = d.join(format!("bad_{i}.xml"));
        std::fs::write(&p, good.replacen(from, to, 1)).unwrap();
        let e = match HandModel::load_mjcf(&p) {
            Ok(_) => panic!("case {i} ('{to}'): loaded"),
            Err(e) => e.to_string(),
        };
        assert!(
            e.contains(names) && e.contains(&format!("bad_{i}.xml")),
            "case {i}: {e}"
        );
    }
    // from the command line: exit 2, the message names the file
    let o = Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(["hand", "check"])
        .arg(d.join("bad_1.xml"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad_1.xml"));
    for (name, text) in [("junk.xml", "<mujoco"), ("nomujoco.xml", "<robot/>")] {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        assert!(HandModel::load_mjcf(&p).unwrap_err().to_string().contains(name));
    }
}

/// `grasp` and `hand check` with the MJCF hand.
#[test]
fn grasp_with_an_mjcf_hand() {
    let d = tmp("grasp");
    let path = common::write_test_mjcf(&d);
    let v = common::grasp_with_hand(&path, 3, &d.join("g.json"));
    assert_eq!(v["hand"]["name"], "test_mjcf_hand");
    let g = v["grasps"].as_array().unwrap();
    assert!(!g.is_empty());
    for x in g {
        assert_eq!(x["joints"].as_object().unwrap().len(), 8);
        assert!(x["metrics"]["max_penetration_mm"].as_f64().unwrap() <= 5.0);
    }
    let o = Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(["hand", "check"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("hand 'test_mjcf_hand'") && text.contains("wrist_flex"),
        "{text}"
    );
}
