//! `dexgrasp hand export`: the MJCF and URDF load in MuJoCo's Python bindings and yourdfpy,
//! and their forward kinematics equals ours at 20 random poses (tests/py/export_check.py).
//! Without those Python packages the test says it skipped, unless `DEXGRASP_REQUIRE_MUJOCO=1`
//! (set by `.ci/run`, which installs the pinned versions).
use dexgrasp::hand::{HandModel, HandPose, Shape};
use dexgrasp::math::{M3, V3};
use rand::{RngExt, SeedableRng, rngs::StdRng};
use std::path::Path;
use std::process::Command;

mod common;

const PY_PACKAGES: &str = "mujoco==4.1.0 yourdfpy==0.0.60";

fn python_tools() -> bool {
    common::python_imports_or_skip("mujoco, yourdfpy", "DEXGRASP_REQUIRE_MUJOCO", PY_PACKAGES)
}

fn export(format: &str, dir: &Path) -> std::path::PathBuf {
    let o = Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(["hand", "export", "--format", format, "--out"])
        .arg(dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let p = std::path::PathBuf::from(String::from_utf8_lossy(&o.stdout).trim());
    assert!(p.exists(), "{p:?}");
    p
}

fn rows(m: &M3) -> Vec<Vec<f64>> {
    (0..3).map(|r| (0..3).map(|c| m[(r, c)]).collect()).collect()
}

#[test]
fn exported_hand_loads_and_matches_our_kinematics() {
    let d = std::env::temp_dir().join(format!("dexgrasp_export_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let mj = export("mjcf", &d);
    let ur = export("urdf", &d);
    assert_eq!(mj.extension().unwrap(), "xml");
    assert_eq!(ur.extension().unwrap(), "urdf");
    if !python_tools() {
        return;
    }
    let hand = HandModel::default_hand();
    let mut rng = StdRng::seed_from_u64(20);
    let poses: Vec<serde_json::Value> = (0..20)
        .map(|_| {
            let joints: Vec<f64> = hand.dofs.iter().map(|dof| rng.random_range(dof.lo..=dof.hi)).collect();
            let pose = HandPose {
                translation: V3::zeros(),
                rotation: M3::identity(),
                joints: joints.clone(),
            };
            let fk = hand.fk(&pose);
            let frames: serde_json::Map<String, serde_json::Value> = hand
                .joints
                .iter()
                .enumerate()
                .map(|(j, jt)| {
                    (
                        jt.name.clone(),
                        serde_json::json!({"pos": [fk.pos[j].x, fk.pos[j].y, fk.pos[j].z], "rot": rows(&fk.rot[j])}),
                    )
                })
                .collect();
            let capsules: serde_json::Map<String, serde_json::Value> = hand
                .links
                .iter()
                .enumerate()
                .filter_map(|(li, l)| match &l.shape {
                    Shape::Capsule { a, b, radius } => {
                        let (pa, pb) = (fk.point(l.joint, a), fk.point(l.joint, b));
                        Some((
                            format!("link{li}"),
                            serde_json::json!([[pa.x, pa.y, pa.z], [pb.x, pb.y, pb.z], radius]),
                        ))
                    }
                    _ => None,
                })
                .collect();
            let names: serde_json::Map<String, serde_json::Value> = hand
                .dofs
                .iter()
                .zip(&joints)
                .map(|(dof, q)| (dof.name.clone(), serde_json::json!(q)))
                .collect();
            serde_json::json!({"joints": names, "frames": frames, "capsules": capsules})
        })
        .collect();
    let pj = d.join("poses.json");
    std::fs::write(&pj, serde_json::to_string(&poses).unwrap()).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/py/export_check.py");
    let o = Command::new("python3")
        .arg(script)
        .arg(&mj)
        .arg(&ur)
        .arg(&pj)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    eprintln!("{r}");
    assert_eq!(r["poses"], 20);
    for k in ["mjcf_pos_err", "urdf_pos_err", "mjcf_capsule_err"] {
        assert!(r[k].as_f64().unwrap() < 1e-6, "{k}: {r}");
    }
    for k in ["mjcf_rot_err", "urdf_rot_err"] {
        assert!(r[k].as_f64().unwrap() < 1e-6, "{k}: {r}");
    }
    // the root hangs directly under the world body; one hinge and one actuator per DoF
    assert_eq!(r["mjcf_root_parent"], 0);
    assert_eq!(r["mjcf_njnt"].as_u64().unwrap() as usize, hand.ndof());
    assert_eq!(r["mjcf_nu"].as_u64().unwrap() as usize, hand.ndof());
    let mut names: Vec<String> = hand.dofs.iter().map(|d| d.name.clone()).collect();
    names.sort();
    let js = |k: &str| -> Vec<String> {
        r[k].as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(js("mjcf_joint_names"), names);
    assert_eq!(js("mjcf_actuator_joints"), names);
    assert_eq!(js("urdf_actuated"), names);
    assert_eq!(
        r["mjcf_kp"],
        serde_json::json!([dexgrasp::hand::export::ExportParams::default().kp])
    );
    let mass = r["mjcf_total_mass"].as_f64().unwrap();
    assert!(mass > 0.1 && mass < 2.0, "hand mass {mass} kg");
}
