//! Criterion benchmarks of planning on one 20-object development scene (generated in the
//! setup from `experiments/sets/scenes_dev.txt` with the recipe's settings, but 25 cm bin
//! walls so that all 20 stay in the bin; the first seed that keeps 20): the graph from the
//! images without models (model-free) and with pose fitting of the models (model-based,
//! the models' distance grids built before timing) and the pose fit alone, a whole model-free plan without grasp
//! synthesis (graph, paths, order), the oracle's graph (a ray-cast render of the 3D
//! scene), and the scene's render alone, ray-cast and rasterized. `FIT='{"anchors": 2}'`
//! times the model-based graph with other pose-fit settings (`FitParams` as JSON).
use criterion::{Criterion, criterion_group, criterion_main};
use dexgrasp::plan::fit::{View, fit_scene};
use dexgrasp::plan::generate::{GenParams, assemble, drop_objects, load_sources, write_scene};
use dexgrasp::plan::models::ModelCache;
use dexgrasp::plan::render::{render, render_raster};
use dexgrasp::plan::scene::Scene;
use dexgrasp::plan::world::{Mode, PlannerConfig, SceneState, infer_graph, instance_ids, plan_scene, read_observation};
use std::hint::black_box;
use std::path::Path;

fn benches(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cache = ModelCache::default();
    let sources = load_sources(&root.join("experiments/sets/scenes_dev.txt"), &cache).unwrap();
    let mut p = GenParams {
        count: (20, 20),
        spawn_spread: 0.05,
        spawn_interval: 0.5,
        ..GenParams::default()
    };
    p.bin.height = 0.25;
    let dir = std::env::temp_dir().join(format!("dexgrasp_bench_plan_{}", std::process::id()));
    let placed = (1..=10)
        .map(|seed| drop_objects(&sources, &p, seed).unwrap())
        .find(|v| v.len() == 20)
        .expect("no seed in 1..=10 keeps 20 objects in the bin");
    let g = assemble(&sources, &placed, &p, &dir).unwrap();
    write_scene(&dir, &g).unwrap();
    let target = g.gt.queries.iter().max_by_key(|q| q.k_min).map(|q| q.target).unwrap();
    let (scene, sdir) = Scene::read(&dir).unwrap();
    let (depth, inst) = read_observation(&scene, &sdir).unwrap();
    let models = ModelCache::default();
    let state = SceneState::load(scene, &sdir, &models).unwrap();
    let mut cfg = PlannerConfig::default();
    if let Ok(j) = std::env::var("FIT") {
        cfg.fit = serde_json::from_str(&j).unwrap();
    }
    eprintln!("scene: {} objects in the bin, target {target}", state.objects.len());
    let mut group = c.benchmark_group("plan_20_objects");
    group.sample_size(30);
    group.bench_function("model_free_graph", |b| {
        b.iter(|| black_box(infer_graph(&state, Some((&depth, &inst)), Mode::ModelFree, &cfg).unwrap()))
    });
    group.bench_function("plan_without_grasps", |b| {
        b.iter(|| {
            black_box(
                plan_scene(
                    &state,
                    Some((&depth, &inst)),
                    target,
                    Mode::ModelFree,
                    None,
                    &cfg,
                    false,
                )
                .unwrap(),
            )
        })
    });
    group.sample_size(10);
    for o in &state.objects {
        o.model.fit_model();
    }
    group.bench_function("model_based_graph", |b| {
        b.iter(|| black_box(infer_graph(&state, Some((&depth, &inst)), Mode::Perception, &cfg).unwrap()))
    });
    // the pose fit alone (what the model-based graph adds before its render and graph)
    let view = View {
        camera: &state.scene.camera,
        bin: &state.scene.bin,
        depth_mm: &depth,
        instances: &inst,
    };
    let seen = instance_ids(&inst);
    let fit_model = |id: u16| state.get(id).map(|o| o.model.fit_model());
    group.bench_function("pose_fit", |b| {
        b.iter(|| black_box(fit_scene(&view, &seen, &fit_model, &cfg.fit).unwrap()))
    });
    group.bench_function("oracle_graph_render", |b| {
        b.iter(|| black_box(infer_graph(&state, None, Mode::Oracle, &cfg).unwrap()))
    });
    // the scene's render alone, ray-cast (ground truth, oracle) and rasterized (the fitted
    // scene of model-based perception)
    let placed = state.placed();
    let (cam, bin) = (&state.scene.camera, &state.scene.bin);
    group.bench_function("render_ray_cast", |b| b.iter(|| black_box(render(cam, bin, &placed))));
    group.bench_function("render_raster", |b| {
        b.iter(|| black_box(render_raster(cam, bin, &placed)))
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group! {
    name = plan;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(plan);
