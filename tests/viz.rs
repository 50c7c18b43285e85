//! rerun output read back with rerun's own tool (`rerun rrd print`, from the rerun-sdk
//! Python package at the crate's version; `.ci/run` installs it). Without the tool the test
//! says so and passes, unless `DEXGRASP_REQUIRE_RERUN=1` (set by CI).
#![cfg(feature = "viz")]
use std::process::Command;

fn rerun_tool() -> Option<()> {
    let ok = Command::new("rerun")
        .args(["rrd", "print", "--help"])
        .output()
        .ok()?
        .status
        .success();
    ok.then_some(())
}

/// True when the tool is there; otherwise says the test is skipped (a failure under CI).
fn rerun_or_skip() -> bool {
    if rerun_tool().is_some() {
        return true;
    }
    assert!(
        std::env::var("DEXGRASP_REQUIRE_RERUN").is_err(),
        "the `rerun` tool (pip install rerun-sdk==0.36.3) is required"
    );
    eprintln!("skipped: `rerun` tool not found (pip install rerun-sdk==0.36.3)");
    false
}

#[test]
fn grasp_rrd_has_object_hands_and_contacts() {
    if !rerun_or_skip() {
        return;
    }
    let d = std::env::temp_dir().join(format!("dexgrasp_viz_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let rrd = d.join("g.rrd");
    let out = d.join("g.json");
    let o = Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(["grasp", "--num", "3", "--seed", "2", "--trace", "1", "--out"])
        .arg(&out)
        .arg("--rerun")
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let p = Command::new("rerun")
        .args(["rrd", "print", "-vv"])
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(p.status.success(), "{}", String::from_utf8_lossy(&p.stderr));
    let text = String::from_utf8_lossy(&p.stdout).to_string() + &String::from_utf8_lossy(&p.stderr);
    for needle in [
        "/object/parts/handle",
        "/object/parts/body",
        "/grasp/hand",
        "/grasp/contacts",
        "/grasp/normals",
        "/grasp/energy",
        "Mesh3D",
        "Points3D",
        "Arrows3D",
    ] {
        assert!(
            text.contains(needle),
            "'{needle}' missing from rerun rrd print:\n{}",
            &text[..text.len().min(3000)]
        );
    }
    // the optimizer trace of candidate 0
    assert!(
        text.contains("/trace/0/total") && text.contains("/trace/0/hand"),
        "trace missing"
    );
    let g: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(g["grasps"].as_array().unwrap().len(), 3);
    // view re-logs a saved file
    let rrd2 = d.join("v.rrd");
    let o = Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .arg("view")
        .arg(&out)
        .arg("--rerun")
        .arg(&rrd2)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let p = Command::new("rerun")
        .args(["rrd", "verify"])
        .arg(&rrd2)
        .output()
        .unwrap();
    assert!(p.status.success(), "{}", String::from_utf8_lossy(&p.stderr));
}

#[test]
fn plan_rrd_has_scene_images_and_grasps() {
    if !rerun_or_skip() {
        return;
    }
    let d = std::env::temp_dir().join(format!("dexgrasp_vizplan_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let set = d.join("set.txt");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::write(
        &set,
        ["bottle_00", "flashlight_00", "mug_00"]
            .iter()
            .map(|o| format!("{}\n", root.join("objects/procedural").join(o).display()))
            .collect::<String>(),
    )
    .unwrap();
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    };
    let scenes = d.join("scenes");
    run(&[
        "scene",
        "generate",
        "--set",
        set.to_str().unwrap(),
        "--num-scenes",
        "1",
        "--count",
        "4",
        "--out",
        scenes.to_str().unwrap(),
    ]);
    let rrd = d.join("p.rrd");
    run(&[
        "plan",
        "--scene",
        scenes.join("00000").to_str().unwrap(),
        "--target",
        "1",
        "--out",
        d.join("plan.json").to_str().unwrap(),
        "--rerun",
        rrd.to_str().unwrap(),
    ]);
    let p = Command::new("rerun")
        .args(["rrd", "print", "-vv"])
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(p.status.success(), "{}", String::from_utf8_lossy(&p.stderr));
    let text = String::from_utf8_lossy(&p.stdout).to_string() + &String::from_utf8_lossy(&p.stderr);
    for needle in [
        "/scene/bin",
        "/scene/objects/1",
        "/scene/camera/depth",
        "/scene/camera/instances",
        "/plan/summary",
        "DepthImage",
        "SegmentationImage",
        "Pinhole",
    ] {
        assert!(text.contains(needle), "'{needle}' missing from rerun rrd print");
    }
    let v = Command::new("rerun")
        .args(["rrd", "verify"])
        .arg(&rrd)
        .output()
        .unwrap();
    assert!(v.status.success(), "{}", String::from_utf8_lossy(&v.stderr));
    let _ = std::fs::remove_dir_all(&d);
}
