//! Evaluation metrics on analytic cases, and the bench's resume behaviour.
use dexgrasp::eval::evaluate::{EvalParams, Evaluator};
use dexgrasp::hand::{HandModel, HandPose};
use dexgrasp::math::{M3, V3};
use dexgrasp::object::parts::resolve;
use dexgrasp::object::{Object, procedural};
use dexgrasp::sim::hold::StagePoses;
use std::path::Path;

/// A 10 cm cube object centred at the origin.
fn cube() -> Object {
    let m = procedural::cuboid(V3::zeros(), V3::repeat(0.05));
    Object::from_part_meshes("cube", Path::new("cube"), [("object", &m)]).unwrap()
}

/// A one-link "hand": the palm is a rounded box with the given half extents and radius.
fn block_hand(half: [f64; 3], radius: f64) -> HandModel {
    let json = format!(
        r#"{{"name": "block", "joints": [{{"name": "wrist", "parent": null, "origin": [0,0,0], "dofs": []}}],
        "links": [{{"joint": "wrist", "finger": "palm", "palmar": [0,-1,0], "tip": null,
          "shape": {{"rounded_box": {{"center": [0,0,0], "half_extents": [{}, {}, {}], "radius": {radius}}}}}}}],
        "contact_rule": {{"axial_fractions": [0.5], "angles_deg": [0.0], "palm_grid": [1, 1]}},
        "sphere_rule": {{"self_radius_factor": 0.85, "palm_grid": [2, 2]}}}}"#,
        half[0], half[1], half[2]
    );
    HandModel::from_json_str(&json).unwrap()
}

fn params() -> EvalParams {
    EvalParams {
        physics: false,
        ..EvalParams::default()
    }
}

fn pose_at(x: f64) -> HandPose {
    HandPose {
        translation: V3::new(x, 0.0, 0.0),
        rotation: M3::identity(),
        joints: vec![],
    }
}

#[test]
fn sphere_sunk_3mm_has_3mm_depth() {
    let obj = cube();
    let r = 0.01;
    let hand = block_hand([0.0, 0.0, 0.0], r); // a ball of radius 1 cm
    let req = resolve(&obj, &[], &[], None).unwrap();
    let ev = Evaluator::new(&hand, &obj, req, params());
    // centre 7 mm outside the +x face: the ball reaches 3 mm inside
    let e = ev.grasp(&StagePoses::unstaged(&pose_at(0.05 + r - 0.003)));
    assert!(
        (e.penetration_depth_mm - 3.0).abs() < 0.05,
        "{}",
        e.penetration_depth_mm
    );
    assert!(e.in_contact);
    // 2 cm away: no contact, no depth
    let e = ev.grasp(&StagePoses::unstaged(&pose_at(0.05 + r + 0.02)));
    assert_eq!(e.penetration_depth_mm, 0.0);
    assert!(!e.in_contact);
}

#[test]
fn box_overlap_volume_within_one_voxel() {
    let obj = cube();
    // a 4 × 4 × 4 cm block (tiny rounding) sunk 1 cm into the +x face: exactly 16 cm³,
    // with faces on voxel boundaries
    let hand = block_hand([0.02, 0.02, 0.02], 1e-5);
    let req = resolve(&obj, &[], &[], None).unwrap();
    let ev = Evaluator::new(&hand, &obj, req, params());
    let e = ev.grasp(&StagePoses::unstaged(&pose_at(0.05 + 0.02 - 0.010)));
    assert!(
        (e.intersection_volume_cm3 - 16.0).abs() < 0.125,
        "{}",
        e.intersection_volume_cm3
    );
    // sunk 1.2 cm (19.2 cm³): within one voxel layer over the 16 cm² overlap face (8 cm³)
    let e = ev.grasp(&StagePoses::unstaged(&pose_at(0.05 + 0.02 - 0.012)));
    assert!(
        (e.intersection_volume_cm3 - 19.2).abs() <= 16.0 * 0.5,
        "{}",
        e.intersection_volume_cm3
    );
    // outside: zero
    assert_eq!(
        ev.grasp(&StagePoses::unstaged(&pose_at(0.2))).intersection_volume_cm3,
        0.0
    );
}

#[test]
fn physics_runs_and_a_free_object_falls() {
    let obj = cube();
    let hand = block_hand([0.0, 0.0, 0.0], 0.005);
    let req = resolve(&obj, &[], &[], None).unwrap();
    let ev = Evaluator::new(&hand, &obj, req, EvalParams::default());
    assert!(ev.sim_note.is_none());
    // the ball far away: nothing holds the cube
    let e = ev.grasp(&StagePoses::unstaged(&pose_at(0.3)));
    let s = e.sim.unwrap();
    assert!(!s.hold_success);
    assert!(s.displacement_cm > 5.0, "{}", s.displacement_cm);
    // deterministic: the same pose (touching the cube) simulates identically twice
    let a = ev
        .grasp(&StagePoses::unstaged(&pose_at(0.05 + 0.005 - 0.0005)))
        .sim
        .unwrap();
    let b = ev
        .grasp(&StagePoses::unstaged(&pose_at(0.05 + 0.005 - 0.0005)))
        .sim
        .unwrap();
    assert_eq!(a, b);
}

#[test]
fn bench_resumes_without_redoing_objects() {
    let d = std::env::temp_dir().join(format!("dexgrasp_bench_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    // copies of two procedural objects, so that one can be changed
    for o in ["mug_01", "bottle_01"] {
        std::fs::create_dir_all(d.join(o)).unwrap();
        for f in std::fs::read_dir(repo.join("objects/procedural").join(o)).unwrap() {
            let f = f.unwrap().path();
            std::fs::copy(&f, d.join(o).join(f.file_name().unwrap())).unwrap();
        }
    }
    let set = d.join("set.txt");
    std::fs::write(&set, "mug_01 handle\nbottle_01 body\n").unwrap();
    let out = d.join("run");
    let cfg = dexgrasp::config::Config::default();
    let run_with = |hand: &HandModel| {
        dexgrasp::eval::bench::bench(
            &set,
            &out,
            2,
            1,
            &cfg,
            &params(),
            hand,
            &Default::default(),
            &|_, _, _| {},
        )
        .unwrap()
    };
    let hand = HandModel::default_hand();
    let run = || run_with(&hand);
    let s1 = run();
    assert_eq!(s1.objects, 2);
    for f in [
        "summary.json",
        "per_object.csv",
        "report.md",
        "penetration_hist.png",
        "per_object_success.png",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // mark the cached result of object 0; a rerun must reuse it (not recompute)
    let f0 = out.join("objects/0000.json");
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&f0).unwrap()).unwrap();
    v["time_s"] = serde_json::json!(123.0);
    std::fs::write(&f0, v.to_string()).unwrap();
    std::fs::remove_file(out.join("objects/0001.json")).unwrap(); // as if killed before object 1
    let s2 = run();
    let r0: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&f0).unwrap()).unwrap();
    assert_eq!(r0["time_s"], 123.0);
    assert!(out.join("objects/0001.json").exists());
    assert_eq!(s1.grasps, s2.grasps);
    // a changed object file is synthesized again (it used to reuse the stale result)
    let body = d.join("mug_01/body.obj");
    let text = std::fs::read_to_string(&body).unwrap();
    std::fs::write(&body, format!("# edited\n{text}")).unwrap();
    run();
    let r0: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&f0).unwrap()).unwrap();
    assert_ne!(r0["time_s"], 123.0, "a changed mesh reused its stale result");
    // so is every object under another hand
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&f0).unwrap()).unwrap();
    v["time_s"] = serde_json::json!(123.0);
    std::fs::write(&f0, v.to_string()).unwrap();
    let mut other: serde_json::Value = serde_json::from_str(dexgrasp::hand::model::DEFAULT_HAND_JSON).unwrap();
    other["links"][1]["shape"]["capsule"]["radius"] = 0.0095.into();
    run_with(&HandModel::from_json_str(&other.to_string()).unwrap());
    let r0: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&f0).unwrap()).unwrap();
    assert_ne!(r0["time_s"], 123.0, "another hand reused the default hand's result");
    let _ = std::fs::remove_dir_all(&d);
}
