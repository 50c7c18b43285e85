//! The user's MANO file: the pickle and npz readers, linear blend skinning against an
//! independent numpy implementation (tests/py/mano_lbs.py) to 1e-9 m on random shapes and
//! poses (full and PCA pose, flat or mean hand, right and left), and the grasping hand made
//! from it: its kinematics is MANO's skeleton, its exported `mano` parameters pose MANO to
//! this hand's joints, its flexion curls toward the palm on either side.
//! Files are synthetic (scripts/synthetic_mano.py): MANO itself is licensed.
use dexgrasp::hand::{HandModel, HandPose, ManoInput, ManoModel, Side};
use dexgrasp::math::{V3, exp_so3};
use rand::{RngExt, SeedableRng, rngs::StdRng};
use rand_distr::{Distribution, StandardNormal};
use serde_json::json;
use std::path::Path;

mod common;

fn normal(rng: &mut StdRng, n: usize, s: f64) -> Vec<f64> {
    (0..n)
        .map(|_| s * <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng))
        .collect()
}

fn reference(file: &Path, cases: &[ManoInput]) -> Vec<(Vec<V3>, Vec<V3>)> {
    let d = file.parent().unwrap();
    let spec = json!({
        "file": file,
        "cases": cases.iter().map(|c| json!({
            "betas": c.betas, "global_orient": c.global_orient, "hand_pose": c.hand_pose,
            "use_pca": c.use_pca, "flat_hand_mean": c.flat_hand_mean, "transl": c.transl,
        })).collect::<Vec<_>>(),
    });
    let tag = file.file_stem().unwrap().to_string_lossy();
    let (inp, out) = (d.join(format!("cases_{tag}.json")), d.join(format!("ref_{tag}.json")));
    std::fs::write(&inp, spec.to_string()).unwrap();
    let o = std::process::Command::new("python3")
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/py/mano_lbs.py"))
        .arg(&inp)
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let pts = |v: &serde_json::Value| -> Vec<V3> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|p| V3::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), p[2].as_f64().unwrap()))
            .collect()
    };
    r["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (pts(&c["joints"]), pts(&c["vertices"])))
        .collect()
}

fn max_dist(a: &[V3], b: &[V3]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max)
}

#[test]
fn lbs_matches_numpy_reference() {
    let Some(dir) = common::synthetic_mano_dir() else {
        return;
    };
    let mut rng = StdRng::seed_from_u64(7);
    for (file, side) in [
        ("MANO_RIGHT.pkl", Side::Right),
        ("MANO_LEFT.pkl", Side::Left),
        ("MANO_RIGHT_p5.pkl", Side::Right),
        ("MANO_RIGHT.npz", Side::Right),
    ] {
        let path = dir.join(file);
        let m = ManoModel::load(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(
            (m.n_vertices(), m.faces.len(), m.n_betas, m.n_components),
            (778, 1538, 10, 45),
            "{file}"
        );
        assert_eq!(m.side, side, "{file}");
        let cases: Vec<ManoInput> = (0..8)
            .map(|k| {
                let use_pca = k % 2 == 1;
                ManoInput {
                    betas: normal(&mut rng, 10, 1.0),
                    global_orient: normal(&mut rng, 3, 1.0).try_into().unwrap(),
                    hand_pose: if use_pca {
                        normal(&mut rng, 12, 1.0)
                    } else {
                        normal(&mut rng, 45, 0.5)
                    },
                    use_pca,
                    flat_hand_mean: k % 4 < 2,
                    transl: normal(&mut rng, 3, 0.1).try_into().unwrap(),
                }
            })
            .collect();
        let refs = reference(&path, &cases);
        for (c, (rj, rv)) in cases.iter().zip(&refs) {
            let out = m.forward(c).unwrap();
            let (dj, dv) = (max_dist(&out.joints, rj), max_dist(&out.vertices, rv));
            assert!(
                dj < 1e-9 && dv < 1e-9,
                "{file}: joints {dj:e} m, vertices {dv:e} m ({c:?})"
            );
        }
    }
    // the side geometry alone decides agrees with the names
    let r = ManoModel::load(&dir.join("MANO_RIGHT.npz")).unwrap();
    let renamed = dir.join("hand_model.npz");
    std::fs::copy(dir.join("MANO_RIGHT.npz"), &renamed).unwrap();
    assert_eq!(ManoModel::load(&renamed).unwrap().side, r.side);
}

/// The hand made from the file: its forward kinematics is MANO's skeleton for the exported
/// parameters (through the numpy reference), on both sides and with a non-zero shape.
#[test]
fn mano_hand_kinematics_is_manos() {
    let Some(dir) = common::synthetic_mano_dir() else {
        return;
    };
    let mut rng = StdRng::seed_from_u64(3);
    for file in ["MANO_RIGHT.pkl", "MANO_LEFT.pkl"] {
        let path = dir.join(file);
        let betas = normal(&mut rng, 10, 1.0);
        let hand = HandModel::load_mano(&path, &betas).unwrap();
        assert_eq!(hand.ndof(), HandModel::default_hand().ndof());
        let mut poses = Vec::new();
        let mut cases = Vec::new();
        for _ in 0..6 {
            let pose = HandPose {
                translation: V3::from_fn(|_, _| rng.random_range(-0.2..0.2)),
                rotation: exp_so3(&V3::from_fn(|_, _| rng.random_range(-2.0..2.0))),
                joints: hand.dofs.iter().map(|d| rng.random_range(d.lo..d.hi)).collect(),
            };
            let p = hand.mano_params(&pose);
            assert_eq!(&p.betas[..], &betas[..]);
            cases.push(ManoInput {
                betas: p.betas.to_vec(),
                global_orient: p.global_orient,
                hand_pose: p.hand_pose.clone(),
                use_pca: false,
                flat_hand_mean: true,
                transl: p.transl,
            });
            poses.push(pose);
        }
        let refs = reference(&path, &cases);
        for (pose, (rj, _)) in poses.iter().zip(&refs) {
            let fk = hand.fk(pose);
            let d = max_dist(&fk.pos, rj);
            assert!(d < 1e-9, "{file}: our joints vs MANO's {d:e} m");
        }
        // positive flexion moves each fingertip toward the palm side
        let rest = HandPose {
            translation: V3::zeros(),
            rotation: dexgrasp::math::M3::identity(),
            joints: vec![0.0; hand.ndof()],
        };
        let (_, palmar) = hand.palm_frame();
        for (k, d) in hand.dofs.iter().enumerate() {
            if !d.name.ends_with("_flex") || d.name.starts_with("thumb") {
                continue;
            }
            let mut bent = rest.clone();
            bent.joints[k] = 0.5;
            let tip = |p: &HandPose| {
                let fk = hand.fk(p);
                let l = hand
                    .links
                    .iter()
                    .rev()
                    .find(|l| l.tip.is_some() && hand.dofs[k].name.starts_with(l.finger.name()))
                    .unwrap();
                fk.point(l.joint, &l.tip.unwrap())
            };
            let moved = tip(&bent) - tip(&rest);
            assert!(
                moved.dot(&palmar) > 0.3 * moved.norm(),
                "{file}: {} moves the tip {moved:?}, palm {palmar:?}",
                d.name
            );
        }
    }
}

/// Bad files: a clear error naming the file and the array, never a panic.
#[test]
fn bad_mano_files_are_errors() {
    let d = std::env::temp_dir().join(format!("dexgrasp_badmano_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let cases: [(&str, &[u8], &str); 3] = [
        ("junk.pkl", b"\x80\x04junk", "pickle byte"),
        ("list.pkl", b"\x80\x02]q\x00.", "not a dict"),
        ("empty.pkl", b"\x80\x02}q\x00.", "no array 'v_template'"),
    ];
    for (name, bytes, needle) in cases {
        let p = d.join(name);
        std::fs::write(&p, bytes).unwrap();
        let e = ManoModel::load(&p).unwrap_err().to_string();
        assert!(e.contains(needle) && e.contains(name), "{e}");
    }
    let Some(dir) = common::synthetic_mano_dir() else {
        return;
    };
    // a truncated archive
    let b = std::fs::read(dir.join("MANO_RIGHT.npz")).unwrap();
    let p = d.join("cut.npz");
    std::fs::write(&p, &b[..b.len() / 2]).unwrap();
    let e = ManoModel::load(&p).unwrap_err().to_string();
    assert!(e.contains("cut.npz"), "{e}");
    // too many betas
    assert!(
        HandModel::load_mano(&dir.join("MANO_RIGHT.npz"), &[0.0; 11])
            .unwrap_err()
            .to_string()
            .contains("betas")
    );
}

fn read_ply_vertices(p: &Path) -> Vec<V3> {
    let text = std::fs::read_to_string(p).unwrap();
    let n: usize = text
        .lines()
        .find_map(|l| l.strip_prefix("element vertex "))
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    let body = text.split("end_header\n").nth(1).unwrap();
    body.lines()
        .take(n)
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            V3::new(v[0], v[1], v[2])
        })
        .collect()
}

/// `grasp --hand mano:FILE:betas=…` end to end: each grasp's `mano` block, fed to the numpy
/// reference, gives this hand's joints (to 1e-9 m) and the exported mesh (to the PLY's
/// 1e-6 m print precision); `hand check` reports the MANO side and the mesh fit.
#[test]
fn grasp_with_a_mano_hand() {
    let Some(dir) = common::synthetic_mano_dir() else {
        return;
    };
    let file = dir.join("MANO_RIGHT.pkl");
    let spec = format!("mano:{}:betas=0.5,-0.5", file.display());
    let out = dir.join("mano_grasps.json");
    let meshes = dir.join("mano_meshes");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(["grasp", "--num", "4", "--seed", "1", "--hand", &spec, "--out"])
        .arg(&out)
        .arg("--export-meshes")
        .arg(&meshes)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let hand = HandModel::load_mano(&file, &[0.5, -0.5]).unwrap();
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["hand"]["name"], hand.name.as_str());
    let grasps = v["grasps"].as_array().unwrap();
    assert_eq!(grasps.len(), 4);
    let f = |x: &serde_json::Value| x.as_f64().unwrap();
    let mut cases = Vec::new();
    let mut poses = Vec::new();
    for g in grasps {
        let m = &g["mano"];
        let arr = |k: &str| -> Vec<f64> { m[k].as_array().unwrap().iter().map(f).collect() };
        cases.push(ManoInput {
            betas: arr("betas"),
            global_orient: arr("global_orient").try_into().unwrap(),
            hand_pose: arr("hand_pose"),
            use_pca: false,
            flat_hand_mean: true,
            transl: arr("transl").try_into().unwrap(),
        });
        let w = &g["wrist"];
        let t: Vec<f64> = w["translation"].as_array().unwrap().iter().map(f).collect();
        let r = dexgrasp::math::M3::from_fn(|i, j| f(&w["rotation"][i][j]));
        poses.push(HandPose {
            translation: V3::new(t[0], t[1], t[2]),
            rotation: r,
            joints: hand.dofs.iter().map(|d| f(&g["joints"][&d.name])).collect(),
        });
    }
    let refs = reference(&file, &cases);
    for (i, (pose, (rj, rv))) in poses.iter().zip(&refs).enumerate() {
        let d = max_dist(&hand.fk(pose).pos, rj);
        // the file's rotation and joint angles are printed to 1e-9-ish precision by serde
        assert!(d < 1e-9, "grasp {i}: joints {d:e} m from MANO's");
        let mesh = read_ply_vertices(&meshes.join(format!("grasp_{i:03}.ply")));
        let dv = max_dist(&mesh, rv);
        assert!(dv < 2e-6, "grasp {i}: exported mesh {dv:e} m from MANO's");
    }
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(["hand", "check", &spec])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("MANO: right side, 778 vertices") && text.contains("mesh to shapes"),
        "{text}"
    );
    // a bad spec and a missing file: exit 2 naming the problem
    for (spec, needle) in [
        ("mano:/nonexistent/MANO_RIGHT.pkl", "nonexistent"),
        ("mano:x.pkl:betas=1,zz", "zz"),
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
            .args(["hand", "check", spec])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(needle),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
