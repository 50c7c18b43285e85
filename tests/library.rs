//! Library-level checks: prompts, objects, MANO export, procedural library, distances.
use dexgrasp::hand::{HandModel, HandPose};
use dexgrasp::math::{M3, V3, exp_so3};
use dexgrasp::object::parts::resolve;
use dexgrasp::object::{Object, procedural};
use std::path::Path;

fn repo(p: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

#[test]
fn prompts_map_to_parts() {
    let mug = Object::load(&repo("objects/procedural/mug_00"), 1.0).unwrap();
    let knife = Object::load(&repo("objects/procedural/knife_00"), 1.0).unwrap();
    let hammer = Object::load(&repo("objects/procedural/hammer_00"), 1.0).unwrap();
    let r = resolve(&knife, &[], &[], Some("grasp the knife by its handle")).unwrap();
    assert_eq!(r.target, ["handle"]);
    let r = resolve(&knife, &[], &[], Some("hold the knife by the handle, not the blade")).unwrap();
    assert_eq!(
        (r.target.as_slice(), r.avoid.as_slice()),
        (&["handle".to_string()][..], &["blade".to_string()][..])
    );
    let r = resolve(&mug, &[], &[], Some("hand me the mug")).unwrap();
    assert!(r.target.is_empty());
    assert_eq!(r.avoid, ["handle"]);
    let r = resolve(&hammer, &[], &[], Some("use the hammer")).unwrap();
    assert_eq!(r.target, ["handle"]);
    let r = resolve(&mug, &[], &[], Some("pick up the mug")).unwrap();
    assert!(r.target.is_empty() && r.avoid.is_empty());
    let r = resolve(&knife, &[], &[], Some("grab it by the grip")).unwrap();
    assert_eq!(r.target, ["handle"], "synonym");
    assert!(resolve(&knife, &[], &[], Some("grasp the handle or the blade")).is_err());
    assert!(resolve(&knife, &[], &[], Some("use it and hand it over")).is_err());
    assert!(resolve(&mug, &[], &[], Some("hold the blade")).is_err());
    assert!(resolve(&mug, &["handle".into()], &["handle".into()], None).is_err());
    let e = resolve(&mug, &["spout".into()], &[], None).unwrap_err().to_string();
    assert!(e.contains("body, handle"), "{e}");
}

#[test]
fn mano_export_is_consistent() {
    let hand = HandModel::default_hand();
    let mut pose = HandPose {
        translation: V3::new(0.1, -0.2, 0.05),
        rotation: exp_so3(&V3::new(0.3, -0.5, 1.1)),
        joints: hand.open_pose(),
    };
    let p = hand.mano_params(&pose);
    assert_eq!(p.hand_pose.len(), 45);
    assert!(
        (exp_so3(&V3::new(p.global_orient[0], p.global_orient[1], p.global_orient[2])) - pose.rotation).norm() < 1e-9
    );
    // every joint's axis-angle reproduces its local rotation
    for j in 1..16 {
        let w = V3::new(
            p.hand_pose[3 * (j - 1)],
            p.hand_pose[3 * (j - 1) + 1],
            p.hand_pose[3 * (j - 1) + 2],
        );
        assert!(
            (exp_so3(&w) - hand.joint_local_rotation(j, &pose.joints)).norm() < 1e-9,
            "joint {j}"
        );
    }
    // the flat hand exports zero pose
    pose.joints = vec![0.0; hand.ndof()];
    pose.rotation = M3::identity();
    assert!(hand.mano_params(&pose).hand_pose.iter().all(|x| x.abs() < 1e-12));
}

#[test]
fn part_folder_signed_distance_is_exact_on_a_cylinder() {
    // procedural flashlight body: cylinder radius r along x
    let o = Object::load(&repo("objects/procedural/flashlight_00"), 1.0).unwrap();
    assert!(o.watertight);
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo("objects/procedural/flashlight_00/meta.json")).unwrap())
            .unwrap();
    let r = meta["params_m"]["body_radius"].as_f64().unwrap();
    // a 40-gon prism: find a vertex direction from the mesh itself, then check distances
    // outside along it (to the edge line at radius r) and at the axis (to a face, r cos(π/40))
    let ri = r * (std::f64::consts::PI / 40.0).cos();
    let p_axis = V3::new(0.05, 0.0, 0.0);
    let d_axis = o.sdf(&p_axis);
    assert!((d_axis + ri).abs() < 1e-6, "{d_axis} vs {}", -ri);
    let c = o.closest(&V3::new(0.05, 0.0, r + 0.01));
    assert_eq!(o.parts[c.part], "body");
    let dir = (c.point - p_axis).normalize();
    let d_out = o.sdf(&(p_axis + dir * (r + 0.01)));
    assert!(d_out > 0.0099 && d_out < 0.0101, "{d_out}");
}

#[test]
fn demo_object_equals_library_mug() {
    let demo = procedural::demo_object().unwrap();
    let lib = Object::load(&repo("objects/procedural/mug_00"), 1.0).unwrap();
    assert_eq!(demo.parts, lib.parts);
    for p in [
        V3::new(0.06, 0.0, 0.05),
        V3::new(0.0, 0.0, 0.05),
        V3::new(0.08, 0.01, 0.04),
    ] {
        assert!((demo.sdf(&p) - lib.sdf(&p)).abs() < 1e-5);
    }
}

#[test]
fn procedural_generation_is_seeded() {
    let d = std::env::temp_dir().join(format!("dexgrasp_gen_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    procedural::generate_library(&d, 1, 7).unwrap();
    for cat in procedural::CATEGORIES {
        for part in std::fs::read_dir(d.join(format!("{cat}_00"))).unwrap() {
            let p = part.unwrap().path();
            let committed = repo("objects/procedural")
                .join(format!("{cat}_00"))
                .join(p.file_name().unwrap());
            assert_eq!(
                std::fs::read(&p).unwrap(),
                std::fs::read(&committed).unwrap(),
                "{}",
                p.display()
            );
        }
    }
}

#[test]
fn cloud_normals_are_consistently_outward() {
    let o = Object::load(&repo("objects/clouds/mug_04.ply"), 1.0).unwrap();
    assert!(o.is_cloud());
    assert_eq!(o.parts, ["body", "handle"]);
    let mesh = Object::load(&repo("objects/procedural/mug_04"), 1.0).unwrap();
    // moving along an estimated normal leaves the object at most points
    let total = o.samples.len();
    let agree = o
        .samples
        .iter()
        .filter(|s| mesh.sdf(&(s.0 + s.1 * 0.0015)) > mesh.sdf(&(s.0 - s.1 * 0.0015)))
        .count();
    assert!(agree as f64 > 0.95 * total as f64, "{agree}/{total}");
    // cloud sdf sign outside/inside the body wall
    assert!(o.sdf(&V3::new(0.0, 0.0, -0.01)) > 0.0);
}

/// The dataset's objects are development objects only: no entry of the dataset set file (nor
/// of any development set file) is (or is measured against) an object of a held-out set, and
/// generation refuses a set that names one.
#[test]
fn dataset_set_holds_no_held_out_object() {
    use dexgrasp::dataset::HeldOut;
    use dexgrasp::eval::set::read_set;
    let sets = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/sets");
    let held = HeldOut::beside(&sets).unwrap();
    assert!(held.files.len() >= 4, "held-out set files found: {:?}", held.files);
    let dev = sets.join("dataset_dev.txt");
    let entries = read_set(&dev).unwrap();
    assert!(entries.len() >= 40);
    held.check(&entries, &dev).unwrap();
    // every development set file (defaults and thresholds are tuned on them) likewise
    let mut devs = 0;
    for f in std::fs::read_dir(&sets).unwrap() {
        let f = f.unwrap().path();
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        if name.ends_with(".txt") && name.contains("_dev") {
            held.check(&read_set(&f).unwrap(), &f).unwrap();
            devs += 1;
        }
    }
    assert!(devs >= 5, "development set files found: {devs}");
    // every held-out set's objects are caught, clouds through their gt= mesh too
    for f in &held.files {
        for e in read_set(f).unwrap() {
            assert!(held.contains(&e), "{} of {}", e.name, f.display());
        }
    }
    let dir = std::env::temp_dir().join(format!("dexgrasp-heldout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("mixed.txt");
    let mug = sets.join("../../objects/ycb/025_mug.stl");
    std::fs::write(&bad, format!("{}\n", mug.display())).unwrap();
    let err = held.check(&read_set(&bad).unwrap(), &bad).unwrap_err().to_string();
    assert!(err.contains("held-out"), "{err}");
    let hand = dexgrasp::hand::HandModel::default_hand();
    let r = dexgrasp::dataset::generate(
        &bad,
        &dir.join("out"),
        &hand,
        &dexgrasp::config::Config::default(),
        &dexgrasp::dataset::GenerateParams::default(),
        &held,
        &|_, _| {},
    );
    assert!(r.is_err());
    assert!(!dir.join("out").join("units").exists() || std::fs::read_dir(dir.join("out/units")).unwrap().count() == 0);
}

#[test]
fn a_cloud_reads_the_same_from_ply_pcd_and_xyz() {
    // the committed labelled mug cloud, rewritten as a binary PCD (f64 x y z, i32 label, one
    // NaN pixel as an organized cloud has) and as XYZ (no labels): the same points, parts and
    // labels come back
    let src = repo("objects/clouds/mug_04.ply");
    let raw = dexgrasp::object::io::read_cloud(&src).unwrap();
    let labels = raw.labels.clone().unwrap();
    let d = std::env::temp_dir().join(format!("dexgrasp_pcd_lib_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let n = raw.points.len() + 1;
    let mut pcd = format!(
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z label\nSIZE 8 8 8 4\nTYPE F F F I\nCOUNT 1 1 1 1\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA binary\n"
    )
    .into_bytes();
    let mut xyz = String::new();
    for (p, l) in raw
        .points
        .iter()
        .zip(&labels)
        .chain([(&V3::new(f64::NAN, 0.0, 0.0), &0i64)])
    {
        for c in p.iter() {
            pcd.extend_from_slice(&c.to_le_bytes());
        }
        pcd.extend_from_slice(&(*l as i32).to_le_bytes());
        if p.x.is_finite() {
            xyz += &format!("{:e} {:e} {:e}\n", p.x, p.y, p.z);
        }
    }
    std::fs::write(d.join("mug_04.pcd"), pcd).unwrap();
    std::fs::write(d.join("mug_04.xyz"), xyz).unwrap();
    std::fs::copy(repo("objects/clouds/mug_04.parts.json"), d.join("mug_04.parts.json")).unwrap();
    let a = Object::load(&src, 1.0).unwrap();
    let b = Object::load(&d.join("mug_04.pcd"), 1.0).unwrap();
    assert_eq!(a.parts, b.parts);
    assert_eq!(a.samples.len(), b.samples.len());
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!(x.0, y.0);
        assert_eq!(x.2, y.2);
    }
    assert!(
        b.warnings.iter().any(|w| w.contains("dropped 1 point")),
        "{:?}",
        b.warnings
    );
    let c = Object::load(&d.join("mug_04.xyz"), 1.0).unwrap();
    assert_eq!(c.samples.len(), a.samples.len());
    assert!(c.samples.iter().zip(&a.samples).all(|(x, y)| x.0 == y.0));
}

#[test]
fn a_rendered_depth_view_lands_on_the_mesh() {
    // render a development object from one view, write it as a camera would (OpenCV
    // intrinsics, camera pose), read it back as a cloud: the points lie on the mesh
    use dexgrasp::object::depth::{CameraPose, DepthInput, Intrinsics};
    use dexgrasp::plan::render;
    let obj = Object::load(&repo("objects/ycb/013_apple.stl"), 1.0).unwrap();
    let base = dexgrasp::plan::scene::Camera {
        width: 160,
        height: 120,
        fx: 150.0,
        fy: 150.0,
        cx: 80.0,
        cy: 60.0,
        ..Default::default()
    };
    let cam = render::look_at_camera(&obj, 0.45, 0.3, 0.5, &base);
    let depth = render::render_object(&cam, &obj);
    let d = std::env::temp_dir().join(format!("dexgrasp_view_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    render::write_png16(&d.join("depth.png"), 160, 120, &depth).unwrap();
    let quantiles = |half_pixel: f64| {
        let k = Intrinsics {
            width: 160,
            height: 120,
            fx: 150.0,
            fy: 150.0,
            cx: 80.0 - half_pixel,
            cy: 60.0 - half_pixel,
            depth_scale: 0.001,
        };
        std::fs::write(d.join("k.json"), serde_json::to_string(&k).unwrap()).unwrap();
        let pose = CameraPose {
            translation: cam.position,
            rotation: cam.rotation,
        };
        std::fs::write(d.join("pose.json"), serde_json::to_string(&pose).unwrap()).unwrap();
        let input = DepthInput {
            depth: d.join("depth.png"),
            intrinsics: d.join("k.json"),
            camera_pose: Some(d.join("pose.json")),
            ..DepthInput::default()
        };
        let (cloud, at) = dexgrasp::object::depth::depth_cloud(&input).unwrap();
        assert!((at - V3::from(cam.position)).norm() < 1e-12);
        assert!(cloud.points.len() > 500, "{} points", cloud.points.len());
        let mut e: Vec<f64> = cloud.points.iter().map(|p| obj.sdf(p).abs()).collect();
        e.sort_by(f64::total_cmp);
        (e[e.len() / 2], e[e.len() * 95 / 100])
    };
    let (median, p95) = quantiles(0.5);
    assert!(median < 4e-4 && p95 < 1e-3, "median {median} m, p95 {p95} m");
    // the renderer's pixel-centre convention taken for OpenCV's (half a pixel off) lands off
    let (_, p95_off) = quantiles(0.0);
    eprintln!("distance to the mesh: median {median} m, p95 {p95} m; half a pixel off: p95 {p95_off} m");
    assert!(p95_off > 2.0 * p95, "{p95_off} vs {p95}");
}

/// A one-view cloud with its camera sidecar (`objects render --cloud`) is completed behind its
/// visible surface (object::unseen): the partners lie near the hidden half of the mesh, the
/// mesh is covered far better than by the view alone; `open` leaves the view as it is, and a
/// malformed sidecar is an error naming it.
#[test]
fn a_one_view_cloud_is_completed_behind_what_the_camera_saw() {
    use dexgrasp::object::kdtree::KdTree;
    use dexgrasp::object::unseen::Unseen;
    let apple = Object::load(&repo("objects/ycb/013_apple.stl"), 1.0).unwrap();
    let d = std::env::temp_dir().join(format!("dexgrasp_unseen_{}", std::process::id()));
    let p = dexgrasp::plan::render::CaptureParams {
        distance: 0.45,
        azimuth_deg: 30.0,
        elevation_deg: 30.0,
        width: 320,
        height: 240,
        focal: 300.0,
        noise_mm: 1.0,
        outliers: 0.02,
        dropout: 0.01,
        seed: 1,
        cloud: true,
    };
    dexgrasp::plan::render::write_capture(&apple, &p, &d).unwrap();
    let view = d.join("view.ply");
    assert!(d.join("view.camera.json").exists());
    let open = Object::load_with(&view, 1.0, Unseen::Open).unwrap();
    let full = Object::load(&view, 1.0).unwrap();
    let (ro, rf) = (open.unseen.clone().unwrap(), full.unseen.clone().unwrap());
    assert_eq!((ro.model, ro.added, open.samples.len()), (Unseen::Open, 0, ro.observed));
    assert_eq!(rf.model, Unseen::Mirror);
    assert_eq!(rf.observed, ro.observed);
    assert!(rf.added > rf.observed / 2, "{rf:?}");
    assert_eq!(full.samples.len(), rf.observed + rf.added);
    // the partners are behind the view (farther from the camera than the apple's centre on
    // average) and near the mesh
    let c = apple.mass_center;
    let behind = full.samples[rf.observed..]
        .iter()
        .filter(|s| (s.0 - rf.camera).norm() > (c - rf.camera).norm())
        .count();
    assert!(behind > rf.added * 3 / 4, "{behind} of {} behind the centre", rf.added);
    let mut e: Vec<f64> = full.samples[rf.observed..]
        .iter()
        .map(|s| apple.sdf(&s.0).abs())
        .collect();
    e.sort_by(f64::total_cmp);
    assert!(e[e.len() / 2] < 0.01, "partners' median distance {} m", e[e.len() / 2]);
    let covered = |o: &Object| {
        let pts: Vec<V3> = o.samples.iter().map(|s| s.0).collect();
        let t = KdTree::new(&pts);
        apple
            .samples
            .iter()
            .filter(|s| t.nearest(&s.0).1.sqrt() < 0.005)
            .count() as f64
            / apple.samples.len() as f64
    };
    let (co, cf) = (covered(&open), covered(&full));
    eprintln!(
        "apple view: {rf:?}, partners' median {} m, covered {co} → {cf}",
        e[e.len() / 2]
    );
    assert!(co < 0.65 && cf > co + 0.08, "covered {co} → {cf}");
    // partners face away from the camera (reflected through the centre, a point near the
    // silhouette may face sideways)
    let away = full.samples[rf.observed..]
        .iter()
        .filter(|s| s.1.dot(&(s.0 - rf.camera)) > 0.0)
        .count();
    assert!(away * 100 >= rf.added * 95, "{away} of {} face away", rf.added);
    // relabelled (as the segmenter does), the distance field is the same
    let relabelled = full
        .relabel_cloud(&vec![0; full.samples.len()], &["body".to_string()])
        .unwrap();
    let dexgrasp::object::Geometry::Cloud(field) = &relabelled.geometry else {
        panic!("a cloud")
    };
    assert!(field.view.is_some(), "relabelling dropped the view's solid");
    for s in full.samples.iter().step_by(97) {
        let q = s.0 - s.1 * 0.012;
        // (the normals are normalized again: the last bit may move)
        assert!((relabelled.sdf(&q) - full.sdf(&q)).abs() < 1e-12);
    }
    // a sidecar with an unknown key: an error naming it
    std::fs::write(
        d.join("view.camera.json"),
        r#"{"translation": [0, 0, 1], "rotation": [[1,0,0],[0,1,0],[0,0,1]], "fov": 3}"#,
    )
    .unwrap();
    let err = Object::load(&view, 1.0)
        .err()
        .expect("a malformed camera sidecar loads")
        .to_string();
    assert!(err.contains("view.camera.json") && err.contains("fov"), "{err}");
    std::fs::remove_dir_all(&d).ok();
}

/// A parts sidecar with a misspelt key is an error naming it (it used to be ignored, and the
/// whole mesh became its default part).
#[test]
fn a_misspelt_sidecar_key_is_an_error() {
    let d = std::env::temp_dir().join(format!("dexgrasp_sidecar_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let mesh = d.join("tet.obj");
    std::fs::write(
        &mesh,
        "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .unwrap();
    let side = d.join("tet.parts.json");
    let region = r#"{"part": "tip", "min": [0.01, -1, -1], "max": [1, 1, 1]}"#;
    std::fs::write(&side, format!(r#"{{"default": "body", "regions": [{region}]}}"#)).unwrap();
    let ok = Object::load(&mesh, 1.0).unwrap();
    assert_eq!(ok.parts.len(), 2, "{:?}", ok.parts);
    std::fs::write(&side, format!(r#"{{"default": "body", "regons": [{region}]}}"#)).unwrap();
    let Err(e) = Object::load(&mesh, 1.0) else {
        panic!("a misspelt key was accepted");
    };
    let e = e.to_string();
    assert!(e.contains("regons") && e.contains("tet.parts.json"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}
