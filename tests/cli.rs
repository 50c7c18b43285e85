//! The `dexgrasp` binary end to end: main job, bad input, determinism.
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dexgrasp_cli_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// Run and expect failure with a message; no output file left behind, no panic.
fn expect_error(args: &[&str], out: &Path, needle: &str) {
    let o = bin().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "args {args:?}: stderr {err}");
    assert!(err.contains(needle), "args {args:?}: expected '{needle}' in: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(!out.exists(), "output file left behind for {args:?}");
    // no temp files either
    if let Some(dir) = out.parent() {
        for e in std::fs::read_dir(dir).unwrap() {
            let n = e.unwrap().file_name().to_string_lossy().to_string();
            assert!(!n.contains(".tmp"), "temp file {n} left behind");
        }
    }
}

/// `grasp --config` with this JSON (plus `extra` arguments) fails with `needle`, as
/// [`expect_error`]; the config file is written beside `out`.
fn expect_config_error(json: &str, extra: &[&str], out: &Path, needle: &str) {
    let cfg = out.with_file_name("config.json");
    std::fs::write(&cfg, json).unwrap();
    let mut args = vec![
        "grasp",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    expect_error(&args, out, needle);
}

fn strip_timing(json: &str) -> String {
    let mut v: serde_json::Value = serde_json::from_str(json).unwrap();
    v.as_object_mut().unwrap().remove("timing");
    v.to_string()
}

#[test]
fn demo_grasp_writes_valid_output_and_meshes() {
    let d = tmp("demo");
    let out = d.join("g.json");
    let meshes = d.join("m");
    let o = bin()
        .args(["grasp", "--num", "6", "--seed", "3", "--out"])
        .arg(&out)
        .arg("--export-meshes")
        .arg(&meshes)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["schema"], "dexgrasp.grasps/3");
    let g = v["grasps"].as_array().unwrap();
    assert_eq!(g.len(), 6);
    assert_eq!(v["request"]["target"][0], "handle");
    for (i, x) in g.iter().enumerate() {
        assert_eq!(x["mano"]["hand_pose"].as_array().unwrap().len(), 45);
        assert!(x["metrics"]["valid"].as_bool().unwrap());
        assert!(x["metrics"]["fingers_in_contact"].as_u64().unwrap() >= 3);
        assert!(x["metrics"]["max_penetration_mm"].as_f64().unwrap() <= 5.0);
        assert!(meshes.join(format!("grasp_{i:03}.ply")).exists());
        assert!(meshes.join(format!("grasp_{i:03}_pregrasp.ply")).exists());
        assert!(meshes.join(format!("grasp_{i:03}_squeeze.ply")).exists());
        // three stages in the grasp's own layout; the squeeze keeps the wrist
        for st in ["pregrasp", "squeeze"] {
            assert_eq!(x[st]["joints"].as_object().unwrap().len(), 21, "{st}");
            assert_eq!(x[st]["wrist"]["rotation"].as_array().unwrap().len(), 3, "{st}");
        }
        assert_eq!(x["squeeze"]["wrist"]["translation"], x["wrist"]["translation"]);
        assert_eq!(
            x["contact_forces"].as_array().unwrap().len(),
            x["contacts"].as_array().unwrap().len()
        );
        // the pregrasp stands off: its wrist is away from the grasp's
        let t = |k: &str| -> Vec<f64> {
            let w = if k.is_empty() { &x["wrist"] } else { &x[k]["wrist"] };
            w["translation"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        };
        let (a, b) = (t(""), t("pregrasp"));
        let back = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        assert!(back <= 0.045 + 1e-9, "{back}");
        // a mesh: the load and settle checks and the hold test predict holding; those grasps
        // first, then those that settled but failed the hold test after two or more push
        // directions (most first), then those that failed the settle check only, then the
        // settled ones that failed sooner, then the rest; in each group, for a part request,
        // those with `preferred_target_share` on the part first, then hull starts before
        // children of holding grasps (`parent`), then by energy
        let tier = |x: &serde_json::Value| -> (u8, bool, bool, std::cmp::Reverse<u64>, f64) {
            let val = &v["config"]["validity"];
            assert!(val["hold_check"].as_bool().unwrap(), "the hold check is the default");
            let max_lr = val["max_load_residual_settled"].as_f64().unwrap();
            let lr = x["metrics"]["load_residual"].as_f64().unwrap();
            let hold_test = x["metrics"].get("hold_test").map(|h| h.as_bool().unwrap());
            let settled = match (x["metrics"].get("settle_mm"), x["metrics"].get("settle_deg")) {
                (Some(d), Some(a)) => {
                    assert!(lr <= max_lr);
                    d.as_f64().unwrap() <= val["max_settle_mm"].as_f64().unwrap()
                        && a.as_f64().unwrap() <= val["max_settle_deg"].as_f64().unwrap()
                }
                // the settle check runs on the grasps that pass the load check
                _ => {
                    assert!(lr > max_lr);
                    false
                }
            };
            // the hold test runs on exactly the settled ones
            assert_eq!(hold_test.is_some(), settled);
            let holds = x["metrics"]["holds"].as_bool().unwrap();
            assert_eq!(holds, lr <= max_lr && settled && hold_test == Some(true));
            let dirs = x["metrics"].get("hold_directions").map_or(0, |d| d.as_u64().unwrap());
            let tier = match (holds, settled, lr <= max_lr) {
                (true, _, _) => 0,
                (false, true, _) if dirs >= dexgrasp::optim::driver::FILL_MIN_DIRECTIONS as u64 => 1,
                (false, false, true) => 2,
                (false, true, _) => 3,
                _ => 4,
            };
            let child = x.get("parent").is_some();
            let req = &v["request"];
            let partial = ["target", "avoid"]
                .iter()
                .any(|k| !req[k].as_array().unwrap().is_empty());
            let share = x["metrics"]["target_share"].as_f64().unwrap();
            let off = partial && share < val["preferred_target_share"].as_f64().unwrap();
            (tier, off, child, std::cmp::Reverse(dirs), x["energy"].as_f64().unwrap())
        };
        if i > 0 {
            let (prev, cur) = (tier(&g[i - 1]), tier(x));
            assert!(prev <= cur, "out of order: {prev:?} before {cur:?}");
        }
    }
    let ply = std::fs::read_to_string(meshes.join("grasp_000.ply")).unwrap();
    assert!(ply.starts_with("ply\nformat ascii 1.0"));
}

#[test]
fn validate_keeps_grasps_that_hold_and_eval_agrees() {
    let d = tmp("validate");
    let out = d.join("g.json");
    // a development object whose grasps often hold (the demo mug's handle rarely does)
    let can = repo("objects/ycb/010_potted_meat_can.stl");
    let o = bin()
        .arg("grasp")
        .arg(&can)
        .args(["--num", "2", "--seed", "1", "--validate", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("held the articulated hold test"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let g = v["grasps"].as_array().unwrap();
    let val = &v["validation"];
    // candidates are tested a batch at a time, so more than `num` may hold; the best `num` are written
    let held = val["held"].as_u64().unwrap() as usize;
    assert_eq!(g.len(), held.min(2));
    assert!(val["tested"].as_u64().unwrap() >= val["held"].as_u64().unwrap());
    for x in g {
        assert_eq!(x["hold"]["held"], true);
    }
    // eval runs the same test on the stages read back from the file: all of them hold
    let e = d.join("g.eval.json");
    let o = bin()
        .arg("eval")
        .arg(&out)
        .arg("--object")
        .arg(&can)
        .arg("--out")
        .arg(&e)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ev: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&e).unwrap()).unwrap();
    assert_eq!(ev["eval_summary"]["sim_success_rate"].as_f64().unwrap(), 1.0);
    for (x, y) in g.iter().zip(ev["grasps"].as_array().unwrap()) {
        assert_eq!(x["hold"], y["eval"]["hold"]);
    }
    // a bad hold setting in an eval config is a clear error
    let cfg = d.join("bad_eval.json");
    std::fs::write(&cfg, r#"{"hold": {"dt": 0}}"#).unwrap();
    let o = bin()
        .arg("eval")
        .arg(&out)
        .arg("--object")
        .arg(&can)
        .arg("--config")
        .arg(&cfg)
        .arg("--out")
        .arg(d.join("x.json"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("hold.dt"));
}

#[test]
fn same_seed_same_output_whatever_the_thread_count() {
    let d = tmp("det");
    let mut outs = Vec::new();
    for (k, threads) in ["1", "2", "2"].iter().enumerate() {
        let out = d.join(format!("g{k}.json"));
        let o = bin()
            .args(["--threads", threads, "grasp", "--num", "4", "--seed", "11", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outs.push(strip_timing(&std::fs::read_to_string(&out).unwrap()));
    }
    assert_eq!(outs[0], outs[1], "1 vs 2 threads");
    assert_eq!(outs[1], outs[2], "repeat");
    // a different seed gives a different result
    let out = d.join("other.json");
    let o = bin()
        .args(["grasp", "--num", "4", "--seed", "12", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success());
    assert_ne!(strip_timing(&std::fs::read_to_string(&out).unwrap()), outs[0]);
}

/// Numbers that make no geometry: a table plane without a normal, a scale that is not a
/// positive number (or one for the embedded demo, which is in metres), a rank threshold of 0.
#[test]
fn meaningless_numbers_fail_cleanly() {
    let d = tmp("numbers");
    let out = d.join("g.json");
    let o = out.to_str().unwrap();
    let cup = repo("objects/procedural/mug_00");
    let cup = cup.to_str().unwrap();
    expect_error(&["grasp", "--table", "0,0,0,0", "--out", o], &out, "must not be zero");
    expect_error(
        &["grasp", cup, "--scale", "nan", "--out", o],
        &out,
        "scale must be a positive number",
    );
    expect_error(
        &["grasp", cup, "--scale=-1", "--out", o],
        &out,
        "scale must be a positive number",
    );
    expect_error(&["grasp", "--scale", "0.5", "--out", o], &out, "needs an object file");
    expect_config_error(r#"{"energy": {"rank_eps": 0}}"#, &[], &out, "rank_eps");
    expect_config_error(r#"{"energy": {"table": [0, 0, 0, 0.1]}}"#, &[], &out, "unit normal");
    // a weight that overflows the energy: no candidate can be scored, so none is valid (it
    // used to be written with `"energy": null`, which `eval` and `view` cannot read)
    expect_config_error(r#"{"weights": {"fc": 1e308}}"#, &["--num", "1"], &out, "no valid grasp");
}

/// `eval` without `--object` scores the grasps against the object their file names, and
/// refuses one that does not match it (moved, changed, rescaled) or another hand's file.
#[test]
fn eval_uses_the_object_and_hand_the_file_names() {
    let d = tmp("evalsrc");
    let g = d.join("g.json");
    let o = bin()
        .args(["grasp", "--num", "1", "--seed", "2", "--out"])
        .arg(&g)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let e = d.join("g.eval.json");
    let eval = |file: &Path| {
        bin()
            .arg("eval")
            .arg(file)
            .arg("--no-physics")
            .arg("--out")
            .arg(&e)
            .output()
            .unwrap()
    };
    let o = eval(&g);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&e).unwrap()).unwrap();
    assert_eq!(v["eval_object"], "<embedded demo mug>");
    std::fs::remove_file(&e).unwrap();
    let edit = |name: &str, f: &dyn Fn(&mut serde_json::Value)| {
        let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&g).unwrap()).unwrap();
        f(&mut v);
        let p = d.join(name);
        std::fs::write(&p, v.to_string()).unwrap();
        p
    };
    // the file names a mesh: that one is loaded (here the wrong one for these grasps)
    let other = repo("objects/procedural/mug_00");
    let moved = edit("moved.json", &|v| {
        v["object"]["source"] = other.to_str().unwrap().into()
    });
    let o = eval(&moved);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("not the one these grasps were made for"), "{err}");
    assert!(!e.exists());
    let gone = edit("gone.json", &|v| v["object"]["source"] = "/nonexistent/mug.stl".into());
    let o = eval(&gone);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is not found; pass --object"));
    let hand = edit("hand.json", &|v| v["hand"]["name"] = "another-hand".into());
    let o = eval(&hand);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("made with the hand 'another-hand'"));
    assert!(!e.exists());
}

#[test]
fn bad_inputs_fail_cleanly() {
    let d = tmp("bad");
    let out = d.join("g.json");
    let o = out.to_str().unwrap();
    // unreadable
    expect_error(&["grasp", "/nonexistent/x.obj", "--out", o], &out, "cannot access");
    // malformed OBJ
    let bad = d.join("bad.obj");
    std::fs::write(&bad, "v 0 0 zero\nf 1 2 3\n").unwrap();
    expect_error(&["grasp", bad.to_str().unwrap(), "--out", o], &out, "malformed OBJ");
    // NaN coordinates
    let nan = d.join("nan.obj");
    std::fs::write(
        &nan,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 NaN\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n",
    )
    .unwrap();
    expect_error(&["grasp", nan.to_str().unwrap(), "--out", o], &out, "NaN");
    // millimetres
    let mm = d.join("mm.obj");
    std::fs::write(
        &mm,
        "v 0 0 0\nv 80 0 0\nv 0 80 0\nv 0 0 80\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .unwrap();
    expect_error(&["grasp", mm.to_str().unwrap(), "--out", o], &out, "--scale 0.001");
    // empty cloud
    let empty = d.join("empty.ply");
    std::fs::write(
        &empty,
        "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
    )
    .unwrap();
    expect_error(&["grasp", empty.to_str().unwrap(), "--out", o], &out, "empty");
    // what libFuzzer found (fuzz/regressions/ply/): a second vertex element made the vertex
    // count exceed the columns (an index panic); a property twice doubled a column
    let two = d.join("two_vertex_elements.ply");
    std::fs::write(
        &two,
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n\
         element vertex 2\nend_header\n0 0 0\n",
    )
    .unwrap();
    expect_error(
        &["grasp", two.to_str().unwrap(), "--out", o],
        &out,
        "more than one vertex element",
    );
    let twice = d.join("property_twice.ply");
    std::fs::write(
        &twice,
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nproperty float y\n\
         property float z\nend_header\n0 0 0 0\n",
    )
    .unwrap();
    expect_error(
        &["grasp", twice.to_str().unwrap(), "--out", o],
        &out,
        "property 'x' twice",
    );
    // too few points (an XYZ file), all points on one line (a PCD), a truncated binary PCD
    let few = d.join("few.xyz");
    let mut text = String::new();
    for i in 0..99 {
        text += &format!("{} {} {}\n", (i % 10) as f64 * 0.01, (i / 10) as f64 * 0.01, 0.0);
    }
    std::fs::write(&few, text).unwrap();
    expect_error(&["grasp", few.to_str().unwrap(), "--out", o], &out, "at least 100");
    let line = d.join("line.pcd");
    let mut text =
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 200\nHEIGHT 1\nPOINTS 200\nDATA ascii\n"
            .to_string();
    for i in 0..200 {
        let t = i as f64 * 0.0005;
        text += &format!("{} {} {}\n", t, 2.0 * t, -t);
    }
    std::fs::write(&line, text).unwrap();
    expect_error(&["grasp", line.to_str().unwrap(), "--out", o], &out, "one line");
    let short = d.join("short.pcd");
    std::fs::write(
        &short,
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 500\nHEIGHT 1\nPOINTS 500\nDATA binary\n\0\0\0\0",
    )
    .unwrap();
    expect_error(&["grasp", short.to_str().unwrap(), "--out", o], &out, "need 6000 bytes");
    // depth images: a size that disagrees with the intrinsics, an empty mask, all-zero depth
    let png16 = |path: &Path, w: u32, h: u32, v: u16| {
        dexgrasp::plan::render::write_png16(path, w, h, &vec![v; (w * h) as usize]).unwrap();
    };
    let (depth, zero, mask) = (d.join("depth.png"), d.join("zero.png"), d.join("mask.png"));
    png16(&depth, 32, 24, 500);
    png16(&zero, 32, 24, 0);
    png16(&mask, 32, 24, 3);
    let k = d.join("k.json");
    std::fs::write(
        &k,
        r#"{"width": 32, "height": 24, "fx": 30, "fy": 30, "cx": 15.5, "cy": 11.5}"#,
    )
    .unwrap();
    let k_wrong = d.join("k_wrong.json");
    std::fs::write(
        &k_wrong,
        r#"{"width": 64, "height": 48, "fx": 30, "fy": 30, "cx": 32, "cy": 24}"#,
    )
    .unwrap();
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let depth_err = |extra: &[String], needle: &str| {
        let mut args = vec!["grasp".to_string(), "--out".into(), o.into()];
        args.extend_from_slice(extra);
        let refs: Vec<&str> = args.iter().map(|x| x.as_str()).collect();
        expect_error(&refs, &out, needle);
    };
    depth_err(
        &["--depth".into(), s(&depth), "--intrinsics".into(), s(&k_wrong)],
        "64 × 48",
    );
    depth_err(
        &[
            "--depth".into(),
            s(&depth),
            "--intrinsics".into(),
            s(&k),
            "--mask".into(),
            s(&mask),
            "--mask-id".into(),
            "4".into(),
        ],
        "selects nothing",
    );
    depth_err(&["--depth".into(), s(&zero), "--intrinsics".into(), s(&k)], "all zero");
    depth_err(&["--depth".into(), s(&depth)], "needs --intrinsics");
    // a capture with an impossible setting writes nothing
    let view = d.join("view");
    let apple = repo("objects/ycb/013_apple.stl");
    expect_error(
        &[
            "objects",
            "render",
            apple.to_str().unwrap(),
            "--out",
            view.to_str().unwrap(),
            "--dropout",
            "2",
        ],
        &view,
        "dropout shares",
    );
    // unsupported extension
    let txt = d.join("x.txt");
    std::fs::write(&txt, "hello").unwrap();
    expect_error(&["grasp", txt.to_str().unwrap(), "--out", o], &out, "unsupported");
    // unknown part lists the known ones
    let mug = repo("objects/procedural/mug_00");
    expect_error(
        &["grasp", mug.to_str().unwrap(), "--part", "spout", "--out", o],
        &out,
        "body, handle",
    );
    // zero grasps
    expect_error(&["grasp", "--num", "0", "--out", o], &out, "at least 1");
    // a grasps file of another schema version is named as such
    let old = d.join("old.json");
    std::fs::write(&old, r#"{"schema": "dexgrasp.grasps/2", "grasps": []}"#).unwrap();
    let eout = d.join("old.eval.json");
    expect_error(
        &["eval", old.to_str().unwrap(), "--out", eout.to_str().unwrap()],
        &eout,
        "schema 'dexgrasp.grasps/2'",
    );
    // a misspelt key in a grasps file is refused, not ignored (the fuzz seed is a real file)
    let mut g: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo("fuzz/corpus/grasps/demo.json")).unwrap()).unwrap();
    g["grasps"][0]["metrics"]["max_penetraton_mm"] = serde_json::json!(0.1);
    let typo = d.join("typo.json");
    std::fs::write(&typo, g.to_string()).unwrap();
    let tout = d.join("typo.eval.json");
    expect_error(
        &["eval", typo.to_str().unwrap(), "--out", tout.to_str().unwrap()],
        &tout,
        "unknown field `max_penetraton_mm`",
    );
    // ambiguous prompt
    expect_error(
        &[
            "grasp",
            mug.to_str().unwrap(),
            "--prompt",
            "grasp the handle and the body",
            "--out",
            o,
        ],
        &out,
        "several parts",
    );
    // prompt naming a part the object lacks
    expect_error(
        &[
            "grasp",
            mug.to_str().unwrap(),
            "--prompt",
            "hold it by the blade",
            "--out",
            o,
        ],
        &out,
        "no part 'blade'",
    );
    // bad config
    expect_config_error("{\"weights\": {\"nope\": 1}}", &[], &out, "malformed config");
}

#[test]
fn scale_flag_accepts_millimetre_meshes() {
    let d = tmp("scale");
    let mm = d.join("box.obj");
    // an 80 mm tetrahedron-ish box in millimetres
    std::fs::write(
        &mm,
        "v -30 -30 -30\nv 30 -30 -30\nv 30 30 -30\nv -30 30 -30\nv -30 -30 30\nv 30 -30 30\nv 30 30 30\nv -30 30 30\n\
         f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n",
    )
    .unwrap();
    let o = bin()
        .args(["objects", "info", mm.to_str().unwrap(), "--scale", "0.001"])
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success());
    assert!(s.contains("60.0 x 60.0 x 60.0 mm"), "{s}");
    assert!(s.contains("watertight: yes"));
}

#[test]
fn non_watertight_mesh_warns_and_still_works() {
    let d = tmp("open");
    // a box with one face missing
    let f = d.join("open.obj");
    std::fs::write(
        &f,
        "v -0.03 -0.03 -0.03\nv 0.03 -0.03 -0.03\nv 0.03 0.03 -0.03\nv -0.03 0.03 -0.03\nv -0.03 -0.03 0.03\nv 0.03 -0.03 0.03\nv 0.03 0.03 0.03\nv -0.03 0.03 0.03\n\
         f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n",
    )
    .unwrap();
    let o = bin().args(["objects", "info", f.to_str().unwrap()]).output().unwrap();
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success());
    assert!(s.contains("watertight: no") && s.contains("warning"), "{s}");
}

#[test]
fn labelled_point_cloud_grasp() {
    let d = tmp("cloud");
    let out = d.join("g.json");
    let cloud = repo("objects/clouds/mug_04.ply");
    let o = bin()
        .args([
            "grasp",
            cloud.to_str().unwrap(),
            "--prompt",
            "grasp the mug by its handle",
            "--num",
            "4",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["object"]["kind"], "point_cloud");
    assert_eq!(v["request"]["target"][0], "handle");
    assert!(!v["grasps"].as_array().unwrap().is_empty());
    // the settle check and the hold test run against the surface reconstructed from the
    // cloud: on every grasp that passes the load check, and holding needs both
    let val = &v["config"]["validity"];
    let max_lr = val["max_load_residual_settled"].as_f64().unwrap();
    for g in v["grasps"].as_array().unwrap() {
        let m = &g["metrics"];
        let lr = m["load_residual"].as_f64().unwrap();
        assert_eq!(m.get("settle_mm").is_some(), lr <= max_lr, "{m}");
        if m["holds"].as_bool().unwrap() {
            assert_eq!(m["hold_test"].as_bool(), Some(true), "{m}");
            assert!(m["settle_mm"].as_f64().unwrap() <= val["max_settle_mm"].as_f64().unwrap());
        }
    }
    // a one-view partial cloud does not crash
    let out2 = d.join("g2.json");
    let view = repo("objects/clouds/mug_04_view.ply");
    let o = bin()
        .args(["grasp", view.to_str().unwrap(), "--num", "2", "--out"])
        .arg(&out2)
        .output()
        .unwrap();
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
}

#[test]
fn objects_info_lists_parts() {
    let o = bin()
        .args(["objects", "info"])
        .arg(repo("objects/ycb/032_knife.stl"))
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success());
    assert!(s.contains("handle") && s.contains("blade"), "{s}");
}

/// Run a command to completion within `limit`; kill it and fail the test otherwise.
fn run_within(cmd: &mut Command, limit: std::time::Duration) -> std::process::Output {
    let mut child = cmd
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("command did not finish within {limit:?}: {cmd:?}");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// `grasp CLOUD --part handle --num N --seed 1 --out OUT`, within `limit`.
fn grasp_handle(cloud: &Path, num: usize, out: &Path, limit: std::time::Duration) -> std::process::Output {
    grasp_handle_with(cloud, num, out, limit, &[])
}

/// `grasp_handle` with more arguments after the request.
fn grasp_handle_with(
    cloud: &Path,
    num: usize,
    out: &Path,
    limit: std::time::Duration,
    extra: &[&std::ffi::OsStr],
) -> std::process::Output {
    run_within(
        bin()
            .arg("grasp")
            .arg(cloud)
            .args(["--part", "handle", "--num", &num.to_string(), "--seed", "1"])
            .args(extra)
            .arg("--out")
            .arg(out),
        limit,
    )
}

#[test]
fn stray_point_cloud_completes() {
    // 210 points of a one-view mug cloud and one stray point 7 mm above its rim: normal
    // estimation used to spin forever on it (the stray point's own ray march never advanced)
    let d = tmp("stray");
    let cloud = repo("tests/data/normals_hang.ply");
    let limit = std::time::Duration::from_secs(5);
    let o = run_within(bin().args(["objects", "info"]).arg(&cloud), limit);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = d.join("g.json");
    let o = grasp_handle(&cloud, 2, &out, limit);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    // completion: grasps, or a clear error without output
    match o.status.code() {
        Some(0) => {
            let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
            assert_eq!(v["object"]["kind"], "point_cloud");
        }
        Some(2) => assert!(!out.exists(), "output left behind: {err}"),
        c => panic!("exit {c:?}: {err}"),
    }
}

#[test]
fn cloud_with_uniform_outliers_still_delivers() {
    // the demo cloud (8000 labelled points of a mug) plus 2 % points uniform in its bounding
    // box grown by 2 cm: isolated ones are dropped (and counted) before normals are estimated
    let d = tmp("outliers");
    let text = std::fs::read_to_string(repo("objects/clouds/mug_04.ply")).unwrap();
    let body: Vec<&str> = text.split("end_header\n").nth(1).unwrap().lines().collect();
    let pts: Vec<[f64; 3]> = body
        .iter()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().take(3).map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &pts {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k] - 0.02);
            hi[k] = hi[k].max(p[k] + 0.02);
        }
    }
    let extra = pts.len() / 50;
    let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut uniform = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut lines: Vec<String> = body.iter().map(|l| l.to_string()).collect();
    for _ in 0..extra {
        let p: Vec<f64> = (0..3).map(|k| lo[k] + (hi[k] - lo[k]) * uniform()).collect();
        lines.push(format!("{:.6} {:.6} {:.6} 0", p[0], p[1], p[2]));
    }
    let cloud = d.join("mug_outliers.ply");
    let header = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty int label\nend_header\n",
        lines.len()
    );
    std::fs::write(&cloud, header + &lines.join("\n") + "\n").unwrap();
    std::fs::copy(
        repo("objects/clouds/mug_04.parts.json"),
        d.join("mug_outliers.parts.json"),
    )
    .unwrap();
    let out = d.join("g.json");
    let o = grasp_handle(&cloud, 8, &out, std::time::Duration::from_secs(120));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("isolated point"), "no outlier report: {err}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let removed = v["object"]["outliers_removed"].as_u64().unwrap() as usize;
    // most of the 160 uniform points lie far from the surface; none of the real ones is lost
    // beyond a handful
    assert!(
        removed >= extra / 2 && removed <= extra + 40,
        "removed {removed} of {extra}"
    );
    assert!(!v["grasps"].as_array().unwrap().is_empty(), "no grasps delivered");
}

/// `dataset generate` keeps only holding grasps, resumes without redoing finished units,
/// writes files Python reads with its standard library alone, refuses held-out objects;
/// `train` writes a checkpoint, log and loss curve; `grasp --proposer FILE` uses it.
#[test]
#[cfg(feature = "learn")]
fn dataset_train_and_propose() {
    let d = tmp("dataset");
    let sets = d.join("sets");
    std::fs::create_dir_all(&sets).unwrap();
    let set = sets.join("dev.txt");
    std::fs::write(
        &set,
        format!("{}\n", repo("objects/ycb/010_potted_meat_can.stl").display()),
    )
    .unwrap();
    // a held-out set beside it: its objects may not enter
    std::fs::write(
        sets.join("mine_test.txt"),
        format!("{}\n", repo("objects/ycb/025_mug.stl").display()),
    )
    .unwrap();
    let data = d.join("data");
    let run = |extra: &[&str]| {
        bin()
            .args([
                "dataset",
                "generate",
                "--per-object",
                "2",
                "--variants",
                "1",
                "--points",
                "256",
                "--seed",
                "1",
            ])
            .arg("--set")
            .arg(&set)
            .arg("--out")
            .arg(&data)
            .args(extra)
            .output()
            .unwrap()
    };
    let generate = |extra: &[&str]| {
        let o = run(extra);
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(o.status.success(), "{err}");
        err
    };
    let err = generate(&[]);
    assert!(err.contains("1 generated now"), "{err}");
    let unit = data.join("units/u00000.safetensors");
    let first = std::fs::read(&unit).unwrap();
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data.join("manifest.json")).unwrap()).unwrap();
    let held = m["units"][0]["grasps"].as_u64().unwrap();
    assert!(held >= 1, "no holding grasp: {m}");
    assert!(m["units"][0]["tested"].as_u64().unwrap() >= held);
    // beside the complete cloud, the object as one depth camera sees it
    assert_eq!(m["total_views"], 1, "{m}");
    assert!(m["units"][0]["view"]["observed"].as_u64().unwrap() > 100, "{m}");
    // resumed: the unit is read back, not generated again
    let err = generate(&[]);
    assert!(err.contains("0 generated now, 1 from an earlier run"), "{err}");
    assert_eq!(std::fs::read(&unit).unwrap(), first);
    // another setting into the same folder: refused before any work, naming the unit,
    // the unit and the manifest untouched
    let manifest = std::fs::read(data.join("manifest.json")).unwrap();
    let o = run(&["--candidates-factor", "13"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("u00000.safetensors") && e.contains("made by another run"),
        "{e}"
    );
    assert_eq!(std::fs::read(&unit).unwrap(), first);
    assert_eq!(std::fs::read(data.join("manifest.json")).unwrap(), manifest);
    // Python reads the unit with json + struct alone (no dexgrasp code, no safetensors package)
    let py = "import json,struct,sys\nb=open(sys.argv[1],'rb').read()\nn=struct.unpack('<Q',b[:8])[0]\n\
              h=json.loads(b[8:8+n])\nt=h['grasp_joints']\ns,e=t['data_offsets']\n\
              v=struct.unpack('<%dd'%((e-s)//8),b[8+n+s:8+n+e])\n\
              print(h['__metadata__']['format'],t['shape'][0],len(v),h['points']['shape'],h['view_points']['shape'])";
    let o = Command::new("python3")
        .arg("-c")
        .arg(py)
        .arg(&unit)
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.starts_with(&format!("dexgrasp.dataset.unit/1 {held} {}", held * 21)),
        "{out}"
    );
    assert!(out.contains("[256, 3] [256, 3]"), "{out}");
    // a held-out object in the set: refused, nothing written
    let bad = sets.join("bad.txt");
    std::fs::write(&bad, format!("{}\n", repo("objects/ycb/025_mug.stl").display())).unwrap();
    let bad_out = d.join("bad_out");
    let o = bin()
        .args(["dataset", "generate", "--set"])
        .arg(&bad)
        .arg("--out")
        .arg(&bad_out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("held-out"), "{err}");
    assert!(!bad_out.exists());
    // train a small CVAE on it
    let cfg = d.join("train.json");
    std::fs::write(&cfg, r#"{"points": 64, "feature": 32, "hidden": 32, "latent": 8}"#).unwrap();
    let ckpt = d.join("cvae.safetensors");
    let o = bin()
        .args(["train", "--model", "cvae", "--epochs", "2", "--seed", "1", "--data"])
        .arg(&data)
        .arg("--config")
        .arg(&cfg)
        .arg("--out")
        .arg(&ckpt)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(ckpt.exists() && d.join("cvae.log.json").exists());
    let png = std::fs::read(d.join("cvae.loss.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // an unknown training key is rejected
    std::fs::write(&cfg, r#"{"pionts": 64}"#).unwrap();
    let o = bin()
        .args(["train", "--model", "cvae", "--data"])
        .arg(&data)
        .arg("--config")
        .arg(&cfg)
        .arg("--out")
        .arg(d.join("x.safetensors"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("pionts"));
    // grasp with it (raw proposals: a model trained for two epochs rarely gives valid
    // grasps; refinement is tested in tests/learn.rs): the output says which proposer ran
    let g = d.join("g.json");
    let o = bin()
        .args([
            "grasp",
            "--num",
            "2",
            "--seed",
            "1",
            "--refine-steps",
            "0",
            "--proposer",
        ])
        .arg(&ckpt)
        .arg("--out")
        .arg(&g)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&g).unwrap()).unwrap();
    assert_eq!(v["proposer"]["name"], "cvae");
    assert_eq!(v["proposer"]["refine_steps"], 0);
    assert_eq!(v["grasps"].as_array().unwrap().len(), 2);
    // a proposer file that is not a checkpoint: exit 2, named
    let junk = d.join("junk.safetensors");
    std::fs::write(&junk, b"not a checkpoint").unwrap();
    expect_error(
        &[
            "grasp",
            "--proposer",
            junk.to_str().unwrap(),
            "--out",
            d.join("j.json").to_str().unwrap(),
        ],
        &d.join("j.json"),
        "junk.safetensors",
    );
}

/// The subcommand paths listed under "Commands:" in `dexgrasp <path> --help`, recursively.
fn subcommands(path: &[String]) -> Vec<Vec<String>> {
    let o = bin().args(path).arg("--help").output().unwrap();
    assert!(o.status.success(), "{path:?} --help failed");
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    let mut out = vec![path.to_vec()];
    let Some(list) = text.split("Commands:").nth(1) else {
        return out;
    };
    for line in list.lines().skip(1).take_while(|l| !l.trim().is_empty()) {
        let name = line.split_whitespace().next().unwrap_or("");
        if !name.is_empty() && name != "help" {
            let mut p = path.to_vec();
            p.push(name.to_string());
            out.extend(subcommands(&p));
        }
    }
    out
}

#[test]
fn every_flag_of_every_command_has_help_text() {
    let all = subcommands(&[]);
    assert!(all.len() >= 12, "{all:?}");
    // `  -x, --flag <VALUE>   help [default: …]`, or the help on the next, deeper line
    let is_help = |t: &str| {
        let t = t.trim();
        !t.is_empty() && !t.starts_with('-') && !t.starts_with("[default") && !t.starts_with("[possible")
    };
    for path in all {
        let o = bin().args(&path).arg("--help").output().unwrap();
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let rest = line.trim_start();
            if !rest.starts_with('-') {
                continue;
            }
            let mut words = rest.split_whitespace().peekable();
            while words.peek().is_some_and(|w| w.starts_with('-') || w.starts_with('<')) {
                words.next();
            }
            let same_line = words.collect::<Vec<_>>().join(" ");
            let next = lines.get(i + 1).copied().unwrap_or("");
            let next_deeper = next.len() - next.trim_start().len() > line.len() - rest.len();
            assert!(
                is_help(&same_line) || (same_line.is_empty() && next_deeper && is_help(next)),
                "dexgrasp {} --help: no help text for '{rest}'",
                path.join(" ")
            );
        }
        // every positional argument too
        if let Some(args) = text.split("Arguments:").nth(1) {
            for line in args.lines().skip(1).take_while(|l| !l.trim().is_empty()) {
                let mut w = line.split_whitespace();
                w.next();
                assert!(
                    is_help(&w.collect::<Vec<_>>().join(" ")),
                    "dexgrasp {} --help: no help text for '{}'",
                    path.join(" "),
                    line.trim()
                );
            }
        }
    }
}

/// Position key of a PLY row (coordinates to 10 µm).
#[cfg(feature = "learn")]
fn point_key(l: &str) -> [i64; 3] {
    let v: Vec<f64> = l.split_whitespace().take(3).map(|x| x.parse().unwrap()).collect();
    [0, 1, 2].map(|k| (v[k] * 1e5).round() as i64)
}

/// An unlabelled copy of a labelled ASCII PLY cloud (the `label` column dropped), and the
/// labels it had by point position.
#[cfg(feature = "learn")]
fn unlabelled_copy(src: &Path, dst: &Path) -> std::collections::HashMap<[i64; 3], i64> {
    let text = std::fs::read_to_string(src).unwrap();
    let (head, body) = text.split_once("end_header\n").unwrap();
    let props: Vec<&str> = head.lines().filter(|l| l.starts_with("property")).collect();
    let col = props.iter().position(|l| l.ends_with(" label")).unwrap();
    let mut out: Vec<String> = head
        .lines()
        .filter(|l| !l.ends_with(" label"))
        .map(String::from)
        .collect();
    out.push("end_header".into());
    let mut labels = std::collections::HashMap::new();
    for l in body.lines().filter(|l| !l.trim().is_empty()) {
        let mut v: Vec<&str> = l.split_whitespace().collect();
        labels.insert(point_key(l), v.remove(col).parse().unwrap());
        out.push(v.join(" "));
    }
    std::fs::write(dst, out.join("\n") + "\n").unwrap();
    labels
}

/// The bundled segmenter labels an unlabelled held-out cloud (procedural mug_04, complete
/// 8k points) mostly right, writes the labelled cloud and its names, and `grasp` on the
/// unlabelled cloud with a part request predicts the parts and says so in its output;
/// a mesh is refused with a clear error.
#[test]
#[cfg(feature = "learn")]
fn segmenter_labels_an_unlabelled_cloud_for_grasp() {
    let d = tmp("segment");
    let src = repo("objects/clouds/mug_04.ply");
    let cloud = d.join("mug.ply");
    let truth = unlabelled_copy(&src, &cloud);
    let names: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo("objects/clouds/mug_04.parts.json")).unwrap()).unwrap();
    let out = d.join("labelled.ply");
    let o = bin()
        .arg("segment")
        .arg(&cloud)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let side: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("labelled.parts.json")).unwrap()).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let body = text.split_once("end_header\n").unwrap().1;
    // every written point is an input point (loading drops a few isolated ones)
    let rows: Vec<&str> = body.lines().collect();
    assert!(
        rows.len() > truth.len() * 99 / 100,
        "{} of {} points",
        rows.len(),
        truth.len()
    );
    let right = rows
        .iter()
        .filter(|l| {
            let k = l.split_whitespace().last().unwrap();
            let t = truth[&point_key(l)];
            names["labels"][t.to_string()] == side["labels"][k]
        })
        .count();
    assert!(
        right as f64 > 0.85 * rows.len() as f64,
        "{right} of {} right",
        rows.len()
    );
    // grasp: the request names a part of an unlabelled cloud. The budget is 64 candidates per
    // grasp (default 16): the procedural mug's thin handle gives 1–4 valid of 32 candidates by
    // seed, and this test is about the predicted labels, not that yield
    let g = d.join("g.json");
    let budget = d.join("budget.json");
    std::fs::write(&budget, r#"{"validity":{"max_candidates_factor_hold_check":64}}"#).unwrap();
    let extra = ["--config".as_ref(), budget.as_os_str()];
    let o = grasp_handle_with(&cloud, 2, &g, std::time::Duration::from_secs(600), &extra);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("part predicted by the segmenter: handle"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&g).unwrap()).unwrap();
    let pp = &v["object"]["predicted_parts"];
    assert_eq!(pp["model"], "bundled");
    let parts: Vec<&str> = pp["parts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert!(parts.contains(&"handle") && parts.contains(&"body"), "{parts:?}");
    assert!(
        v["object"]["parts"]
            .as_array()
            .unwrap()
            .contains(&serde_json::json!("handle"))
    );
    // a mesh is not a cloud
    let bad = d.join("bad.ply");
    expect_error(
        &[
            "segment",
            repo("objects/ycb/025_mug.stl").to_str().unwrap(),
            "--out",
            bad.to_str().unwrap(),
        ],
        &bad,
        "not a point cloud",
    );
}

/// A one-view cloud with its camera sidecar (`objects render --cloud`): `grasp` completes its
/// unseen side and records how (`object.unseen`), `--unseen open` leaves it and says so, and
/// `eval` reloads either as it was made (the bounding box check passes); a bad model name is
/// a clear error.
#[test]
fn a_one_view_cloud_records_its_unseen_side_model() {
    let d = tmp("unseen");
    let view = d.join("view");
    let apple = Path::new(env!("CARGO_MANIFEST_DIR")).join("objects/ycb/013_apple.stl");
    let o = bin()
        .args(["objects", "render"])
        .arg(&apple)
        .arg("--out")
        .arg(&view)
        .args(["--noise-mm", "1", "--cloud"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cloud = view.join("view.ply");
    let cfg = d.join("quick.json");
    std::fs::write(&cfg, r#"{"anneal": {"iterations": 60}}"#).unwrap();
    for (model, flag) in [("mirror", None), ("open", Some("open"))] {
        let out = d.join(format!("{model}.json"));
        let mut c = bin();
        c.arg("grasp")
            .arg(&cloud)
            .args(["--num", "1", "--seed", "1", "--config"])
            .arg(&cfg);
        if let Some(f) = flag {
            c.args(["--unseen", f]);
        }
        let o = c.arg("--out").arg(&out).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let g: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        let u = &g["object"]["unseen"];
        assert_eq!(u["model"], model, "{u}");
        let added = u["added"].as_u64().unwrap();
        assert_eq!(added > 0, model == "mirror", "{u}");
        if model == "mirror" {
            assert!(String::from_utf8_lossy(&o.stderr).contains("unseen side"));
        }
        let e = d.join(format!("{model}.eval.json"));
        let o = bin().arg("eval").arg(&out).arg("--out").arg(&e).output().unwrap();
        assert!(o.status.success(), "{model}: {}", String::from_utf8_lossy(&o.stderr));
    }
    let out = d.join("bad.json");
    expect_error(
        &[
            "grasp",
            cloud.to_str().unwrap(),
            "--unseen",
            "guess",
            "--out",
            out.to_str().unwrap(),
        ],
        &out,
        "mirror, open",
    );
}
