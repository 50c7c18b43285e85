//! Scenes, planning and the plan benchmark end to end through the binary, and bad scene
//! input.
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dexgrasp_plan_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn run_ok(args: &[&str]) -> String {
    let o = bin().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "args {args:?} failed: {err}");
    err
}

fn run_err(args: &[&str], needle: &str) {
    let o = bin().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "args {args:?} should fail");
    assert!(err.contains(needle), "args {args:?}: expected '{needle}' in: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// A set of six small procedural objects.
fn small_set(dir: &Path) -> PathBuf {
    let set = dir.join("set.txt");
    let objs = [
        "bottle_00",
        "bottle_01",
        "flashlight_00",
        "screwdriver_00",
        "mug_00",
        "knife_00",
    ];
    let text: String = objs
        .iter()
        .map(|o| format!("{}\n", repo(&format!("objects/procedural/{o}")).display()))
        .collect();
    std::fs::write(&set, text).unwrap();
    set
}

#[test]
fn generate_plan_and_bench_on_small_scenes() {
    let d = tmp("e2e");
    let set = small_set(&d);
    let scenes = d.join("scenes");
    let s = set.to_str().unwrap();
    let sc = scenes.to_str().unwrap();
    run_ok(&[
        "scene",
        "generate",
        "--set",
        s,
        "--num-scenes",
        "2",
        "--count",
        "8",
        "--seed",
        "3",
        "--out",
        sc,
    ]);
    let s0 = scenes.join("00000");
    for f in ["scene.json", "depth.png", "instances.png", "gt.json"] {
        assert!(s0.join(f).is_file(), "{f} missing");
    }
    let scene = json(&s0.join("scene.json"));
    let ids: Vec<u64> = scene["objects"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["id"].as_u64().unwrap())
        .collect();
    assert!(!ids.is_empty() && ids.len() <= 8);
    for id in &ids {
        assert!(s0.join(format!("amodal/{id}.png")).is_file());
    }
    // ground truth: every query's paths end at the target and start at a top-level object
    let gt = json(&s0.join("gt.json"));
    let queries = gt["queries"].as_array().unwrap();
    assert!(!queries.is_empty());
    for q in queries {
        let t = q["target"].as_u64().unwrap();
        let tops: Vec<u64> = q["top_objects"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap())
            .collect();
        for p in q["paths"].as_array().unwrap() {
            let p: Vec<u64> = p.as_array().unwrap().iter().map(|x| x.as_u64().unwrap()).collect();
            assert_eq!(p.last(), Some(&t));
            assert!(tops.contains(&p[0]), "path {p:?} does not start at a top {tops:?}");
        }
        let k = q["k_min"].as_u64().unwrap();
        let want = ["No-Occ", "Easy", "Medium", "Hard"][k.min(3) as usize];
        assert_eq!(q["difficulty"], want);
    }
    // same seed, same scene
    let again = d.join("again");
    run_ok(&[
        "scene",
        "generate",
        "--set",
        s,
        "--num-scenes",
        "1",
        "--count",
        "8",
        "--seed",
        "3",
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(
        std::fs::read(s0.join("gt.json")).unwrap(),
        std::fs::read(again.join("00000/gt.json")).unwrap()
    );
    // plan for the most obstructed query, perception and oracle
    let q = queries.iter().max_by_key(|q| q["k_min"].as_u64().unwrap()).unwrap();
    let target = q["target"].as_u64().unwrap().to_string();
    let out = d.join("plan.json");
    let o = out.to_str().unwrap();
    let plan_in = |mode: &[&str]| {
        let mut args = vec!["plan", "--scene", s0.to_str().unwrap(), "--target", &target, "--out", o];
        args.extend_from_slice(mode);
        run_ok(&args);
    };
    plan_in(&["--oracle"]);
    let plan = json(&out);
    assert_eq!(plan["schema"], "dexgrasp.plan/1");
    assert_eq!(
        plan["top_objects"], q["top_objects"],
        "oracle top-level set must equal the ground truth"
    );
    let steps = plan["steps"].as_array().unwrap();
    if plan["status"] == "ok" {
        assert_eq!(steps.last().unwrap()["object"].as_u64().unwrap().to_string(), target);
        for st in steps {
            assert!(st["grasp"]["clearance_violation_mm"].as_f64().unwrap() <= 3.0 + 1e-9);
        }
    }
    plan_in(&[]);
    assert_eq!(json(&out)["mode"], "perception");
    plan_in(&["--model-free"]);
    assert_eq!(json(&out)["mode"], "model-free");
    // a grasp synthesis that fails (here: a configuration it refuses) fails the plan; it
    // used to be read as "no grasp" and the plan came back "blocked"
    {
        use dexgrasp::plan::models::ModelCache;
        use dexgrasp::plan::planner::GraspLibrary;
        use dexgrasp::plan::scene::Scene;
        use dexgrasp::plan::world::{Mode, PlannerConfig, SceneState, plan_scene};
        let (scene, dir) = Scene::read(&s0).unwrap();
        let state = SceneState::load(scene, &dir, &ModelCache::default()).unwrap();
        let cfg = PlannerConfig::default();
        let mut bad = dexgrasp::config::Config::default();
        bad.energy.rank_eps = 0.0;
        let lib = GraspLibrary::new(dexgrasp::hand::HandModel::default_hand(), bad, cfg.plan.clone());
        let t: u16 = target.parse().unwrap();
        let err = plan_scene(&state, None, t, Mode::Oracle, Some(&lib), &cfg, true).unwrap_err();
        assert!(err.to_string().contains("rank_eps"), "{err}");
    }
    // model-based perception: the fitted models explain the view and give the ground
    // truth's edges (both scenes together)
    {
        use dexgrasp::plan::generate::read_gt;
        use dexgrasp::plan::models::ModelCache;
        use dexgrasp::plan::scene::Scene;
        use dexgrasp::plan::world::{PlannerConfig, SceneState, fitted_graph, read_observation};
        let cache = ModelCache::default();
        let (mut tp, mut fp, mut fneg) = (0, 0, 0);
        for k in ["00000", "00001"] {
            let dir = scenes.join(k);
            let (scene, sdir) = Scene::read(&dir).unwrap();
            let (depth, inst) = read_observation(&scene, &sdir).unwrap();
            let state = SceneState::load(scene, &sdir, &cache).unwrap();
            let (graph, fitted) = fitted_graph(&state, &depth, &inst, &PlannerConfig::default()).unwrap();
            let truth = state.render();
            for f in &fitted {
                let i = truth.ids.iter().position(|&x| x == f.id).unwrap();
                if truth.visible_px[i] >= 500 {
                    assert!(f.median_residual < 1e-3, "scene {k} object {}: {f:?}", f.id);
                }
            }
            let gt = read_gt(&dir).unwrap();
            tp += graph
                .edges
                .iter()
                .filter(|e| gt.graph.edge(e.occluder, e.occluded).is_some())
                .count();
            fp += graph
                .edges
                .iter()
                .filter(|e| gt.graph.edge(e.occluder, e.occluded).is_none())
                .count();
            fneg += gt
                .graph
                .edges
                .iter()
                .filter(|e| graph.edge(e.occluder, e.occluded).is_none())
                .count();
        }
        let f1 = 2.0 * tp as f64 / (2 * tp + fp + fneg).max(1) as f64;
        assert!(tp > 0 && f1 >= 0.8, "edges: {tp} right, {fp} wrong, {fneg} missed");
    }
    // bench: files UNOBench reads, oracle perfect on every level it has
    let bench = d.join("bench");
    let stdout = bin()
        .args(["plan-bench", "--scenes", sc, "--out", bench.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(stdout.status.success(), "{}", String::from_utf8_lossy(&stdout.stderr));
    let gtf = json(&bench.join("unobench_gt.json"));
    let n = gtf.as_array().unwrap().len();
    assert!(n >= queries.len());
    for k in [
        "image_id",
        "query_object",
        "occlusion_paths",
        "top_objects",
        "new_difficulty",
    ] {
        assert!(gtf[0].get(k).is_some(), "{k} missing from unobench_gt.json");
    }
    let pred = std::fs::read_to_string(bench.join("unobench_pred.jsonl")).unwrap();
    assert_eq!(pred.lines().count(), n);
    let free = std::fs::read_to_string(bench.join("unobench_pred_model_free.jsonl")).unwrap();
    assert_eq!(free.lines().count(), n);
    let first: serde_json::Value = serde_json::from_str(pred.lines().next().unwrap()).unwrap();
    let mo = first["model_output"].as_str().unwrap();
    assert!(
        mo.starts_with("<think>Path1:") && mo.contains("</think><answer>["),
        "{mo}"
    );
    let summary = json(&bench.join("summary.json"));
    for (lvl, v) in summary["oracle"]["levels"].as_object().unwrap() {
        assert!(v["sr_f1"].as_f64().unwrap() > 0.9999, "oracle {lvl}: {v}");
        assert!(v["mp_ned"].as_f64().unwrap() < 1e-9, "oracle {lvl}: {v}");
    }
    assert!(summary["model_free"]["overall"].as_f64().is_some());
    for mode in ["| perception |", "| model-free |", "| oracle |"] {
        assert!(String::from_utf8_lossy(&stdout.stdout).contains(mode), "{mode}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_scene_input_fails_cleanly() {
    let d = tmp("bad");
    let set = small_set(&d);
    let scenes = d.join("scenes");
    run_ok(&[
        "scene",
        "generate",
        "--set",
        set.to_str().unwrap(),
        "--num-scenes",
        "1",
        "--count",
        "6",
        "--seed",
        "5",
        "--out",
        scenes.to_str().unwrap(),
    ]);
    let s0 = scenes.join("00000");
    let s = s0.to_str().unwrap();
    // resuming: the same run keeps the scene; another seed (or set, or settings) in the same
    // folder is refused instead of mixing with it; a folder cut short is generated again
    let generate = |seed: &str| {
        bin()
            .args(["scene", "generate", "--set", set.to_str().unwrap(), "--num-scenes", "1"])
            .args(["--count", "6", "--seed", seed, "--out", scenes.to_str().unwrap()])
            .output()
            .unwrap()
    };
    let gt0 = std::fs::read(s0.join("gt.json")).unwrap();
    let rec0 = std::fs::read(s0.join("generation.json")).unwrap();
    assert!(generate("5").status.success());
    assert_eq!(std::fs::read(s0.join("gt.json")).unwrap(), gt0);
    let o6 = generate("6");
    let err = String::from_utf8_lossy(&o6.stderr);
    assert_eq!(o6.status.code(), Some(2), "{err}");
    assert!(
        err.contains("generated with other settings") && err.contains("00000"),
        "{err}"
    );
    assert_eq!(
        std::fs::read(s0.join("generation.json")).unwrap(),
        rec0,
        "refused run must not write"
    );
    std::fs::remove_file(s0.join("generation.json")).unwrap();
    std::fs::write(s0.join("gt.json"), "{").unwrap();
    assert!(generate("5").status.success());
    assert_eq!(std::fs::read(s0.join("gt.json")).unwrap(), gt0);
    assert_eq!(std::fs::read(s0.join("generation.json")).unwrap(), rec0);
    let out = d.join("plan.json");
    let o = out.to_str().unwrap();
    // a misspelt key in scene.json is refused, not ignored
    let good = std::fs::read_to_string(s0.join("scene.json")).unwrap();
    let mut typo = json(&s0.join("scene.json"));
    typo["objects"][0]["colour"] = serde_json::json!("red");
    std::fs::write(s0.join("scene.json"), typo.to_string()).unwrap();
    run_err(
        &["plan", "--scene", s, "--target", "1", "--out", o],
        "unknown field `colour`",
    );
    let mut typo = json(&s0.join("scene.json"));
    typo["objects"][0].as_object_mut().unwrap().remove("colour");
    typo["camera"]["fov"] = serde_json::json!(60);
    std::fs::write(s0.join("scene.json"), typo.to_string()).unwrap();
    run_err(
        &["plan", "--scene", s, "--target", "1", "--out", o],
        "unknown field `fov`",
    );
    std::fs::write(s0.join("scene.json"), good).unwrap();
    // a misspelt generation setting is refused too
    let cfg = d.join("gen.json");
    std::fs::write(&cfg, r#"{"spawn_hieght": 0.3}"#).unwrap();
    run_err(
        &["scene", "generate", "--set", set.to_str().unwrap(), "--num-scenes", "1"]
            .into_iter()
            .chain([
                "--out",
                d.join("other").to_str().unwrap(),
                "--config",
                cfg.to_str().unwrap(),
            ])
            .collect::<Vec<_>>(),
        "unknown field `spawn_hieght`",
    );
    // missing scene, missing images, unknown target, ambiguous name
    run_err(
        &[
            "plan",
            "--scene",
            d.join("nope").to_str().unwrap(),
            "--target",
            "1",
            "--out",
            o,
        ],
        "cannot access",
    );
    run_err(
        &["plan", "--scene", s, "--target", "99", "--out", o],
        "no object with id 99",
    );
    run_err(
        &["plan", "--scene", s, "--target", "the banana", "--out", o],
        "no object matches",
    );
    let mut scene = json(&s0.join("scene.json"));
    let n = scene["objects"].as_array().unwrap().len();
    for (i, ob) in scene["objects"].as_array_mut().unwrap().iter_mut().enumerate() {
        ob["name"] = serde_json::Value::from(format!("red mug {i}"));
    }
    std::fs::write(s0.join("scene.json"), scene.to_string()).unwrap();
    run_err(
        &["plan", "--scene", s, "--target", "the red mug", "--out", o],
        "ambiguous",
    );
    // ids in the mask that the scene does not list
    let mut fewer = scene.clone();
    fewer["objects"].as_array_mut().unwrap().truncate(n - 1);
    std::fs::write(s0.join("scene.json"), fewer.to_string()).unwrap();
    run_err(&["plan", "--scene", s, "--target", "1", "--out", o], "does not list");
    // empty bin
    let mut empty = scene.clone();
    empty["objects"] = serde_json::json!([]);
    std::fs::write(s0.join("scene.json"), empty.to_string()).unwrap();
    run_err(
        &["plan", "--scene", s, "--target", "1", "--out", o],
        "no object with id 1",
    );
    // NaN pose, broken JSON, missing depth image
    let mut nan = scene.clone();
    nan["objects"][0]["translation"] = serde_json::json!([0.0, "NaN", 0.0]);
    std::fs::write(s0.join("scene.json"), nan.to_string()).unwrap();
    run_err(
        &["plan", "--scene", s, "--target", "1", "--out", o],
        "malformed scene file",
    );
    std::fs::write(s0.join("scene.json"), scene.to_string()).unwrap();
    // a target the camera does not see is reported as such
    let (w, h, mut inst) = dexgrasp::plan::render::read_png16(&s0.join("instances.png")).unwrap();
    let keep = inst.clone();
    for v in inst.iter_mut() {
        if *v == 1 {
            *v = 0;
        }
    }
    dexgrasp::plan::render::write_png16(&s0.join("instances.png"), w, h, &inst).unwrap();
    run_ok(&["plan", "--scene", s, "--target", "1", "--out", o]);
    let p = json(&out);
    assert_eq!(
        (p["target_visible"].as_bool(), p["status"].as_str()),
        (Some(false), Some("target not visible"))
    );
    std::fs::remove_file(&out).unwrap();
    dexgrasp::plan::render::write_png16(&s0.join("instances.png"), w, h, &keep).unwrap();
    // plan-bench's list of queries to execute: a malformed one, and one naming a query these
    // scenes lack, fail with exit 2 before anything is written
    let list = d.join("queries.jsonl");
    let bench = d.join("bench_listed");
    let sc = scenes.to_str().unwrap();
    for (text, needle) in [
        ("{\"image_id\":0,\"query_object\":1,\"why\":1}\n", "unknown key 'why'"),
        ("{\"image_id\":0,\"query_object\":99}\n", "not a query of these scenes"),
    ] {
        std::fs::write(&list, text).unwrap();
        let args = [
            "plan-bench",
            "--scenes",
            sc,
            "--out",
            bench.to_str().unwrap(),
            "--execute-queries",
            list.to_str().unwrap(),
        ];
        run_err(&args, needle);
        assert_eq!(bin().args(args).output().unwrap().status.code(), Some(2), "{text}");
        assert!(
            !bench.join("unobench_gt.json").exists(),
            "{text}: nothing may be written"
        );
    }
    std::fs::remove_file(s0.join("depth.png")).unwrap();
    run_err(&["plan", "--scene", s, "--target", "1", "--out", o], "depth.png");
    assert!(!out.exists(), "no plan may be written on bad input");
    let _ = std::fs::remove_dir_all(&d);
}
