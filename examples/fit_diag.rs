//! Development aid: model-based perception's pose fits against the true poses of a folder of
//! scenes, as CSV on stdout: per visible instance its visible pixels, the IoU of its fitted
//! and true amodal masks, the translation error and the fit's residual (used to tune
//! `FitParams` on development scenes).
//! `cargo run --release --example fit_diag -- SCENES_DIR`
use dexgrasp::plan::bench::scene_dirs;
use dexgrasp::plan::fit::{View, score_pose};
use dexgrasp::plan::models::ModelCache;
use dexgrasp::plan::render::{Placed, render};
use dexgrasp::plan::scene::Scene;
use dexgrasp::plan::world::{PlannerConfig, SceneState, fitted_graph, read_observation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).ok_or("usage: fit_diag SCENES_DIR")?;
    let cache = ModelCache::default();
    // FIT='{"yaw_starts": 12}' overrides pose-fit settings
    let mut cfg = PlannerConfig::default();
    if let Ok(j) = std::env::var("FIT") {
        cfg.fit = serde_json::from_str(&j)?;
    }
    let t0 = std::time::Instant::now();
    println!(
        "scene,id,name,visible_px,amodal_px,iou,dt_mm,residual_mm,violations,points,true_cost,fit_cost,true_viol,true_res_mm"
    );
    for d in scene_dirs(std::path::Path::new(&dir))? {
        let (scene, sdir) = Scene::read(&d)?;
        let (depth, inst) = read_observation(&scene, &sdir)?;
        let state = SceneState::load(scene, &sdir, &cache)?;
        let truth = state.render();
        let (graph, fitted) = fitted_graph(&state, &depth, &inst, &cfg)?;
        let gt = dexgrasp::plan::generate::read_gt(&d)?;
        let iou_of = |id: u16| -> f64 {
            let Some(k) = fitted.iter().position(|f| f.id == id) else {
                return -1.0;
            };
            let i = truth.ids.iter().position(|&x| x == id).unwrap();
            let f = &fitted[k];
            let pl = [Placed {
                id,
                object: &state.get(id).unwrap().model.object,
                pose: f.pose,
            }];
            let one = render(&state.scene.camera, &state.scene.bin, &pl);
            let (a, b) = (&truth.amodal[i], &one.amodal[0]);
            let inter = a.iter().zip(b).filter(|(x, y)| **x && **y).count();
            let uni = a.iter().zip(b).filter(|(x, y)| **x || **y).count();
            inter as f64 / uni.max(1) as f64
        };
        for e in &gt.graph.edges {
            if graph.edge(e.occluder, e.occluded).is_none() {
                let q = graph.edge(e.occluded, e.occluder).is_some();
                eprintln!(
                    "FN {} {}->{} ratio {:.3} reversed {q} iou {:.2} {:.2}",
                    d.display(),
                    e.occluder,
                    e.occluded,
                    e.ratio,
                    iou_of(e.occluder),
                    iou_of(e.occluded)
                );
            }
        }
        for e in &graph.edges {
            if gt.graph.edge(e.occluder, e.occluded).is_none() {
                let gr = gt
                    .occlusion
                    .iter()
                    .find(|o| o.occluder == e.occluder && o.occluded == e.occluded)
                    .map_or(0.0, |o| o.direct_ratio);
                eprintln!(
                    "FP {} {}->{} ratio {:.3} gt_direct {:.3} iou {:.2} {:.2}",
                    d.display(),
                    e.occluder,
                    e.occluded,
                    e.ratio,
                    gr,
                    iou_of(e.occluder),
                    iou_of(e.occluded)
                );
            }
        }
        let placed: Vec<Placed> = fitted
            .iter()
            .map(|f| Placed {
                id: f.id,
                object: &state.get(f.id).unwrap().model.object,
                pose: f.pose,
            })
            .collect();
        let fr = render(&state.scene.camera, &state.scene.bin, &placed);
        let name = d.file_name().unwrap().to_string_lossy().to_string();
        for (k, f) in fitted.iter().enumerate() {
            let i = truth.ids.iter().position(|&x| x == f.id).unwrap();
            let (a, b) = (&truth.amodal[i], &fr.amodal[k]);
            let inter = a.iter().zip(b).filter(|(x, y)| **x && **y).count();
            let uni = a.iter().zip(b).filter(|(x, y)| **x || **y).count();
            let o = state.get(f.id).unwrap();
            let c = (o.model.object.bbox.0 + o.model.object.bbox.1) / 2.0;
            let dt = (o.pose.apply(&c) - f.pose.apply(&c)).norm();
            let view = View {
                camera: &state.scene.camera,
                bin: &state.scene.bin,
                depth_mm: &depth,
                instances: &inst,
            };
            let fm = o.model.fit_model();
            let (tc, tv, tr) = score_pose(&view, f.id, fm, &o.pose, &cfg.fit).unwrap();
            let (fc, _, _) = score_pose(&view, f.id, fm, &f.pose, &cfg.fit).unwrap();
            println!(
                "{name},{},{},{},{},{:.3},{:.1},{:.2},{},{},{:.3e},{:.3e},{},{:.2}",
                f.id,
                o.name,
                truth.visible_px[i],
                truth.amodal_px[i],
                inter as f64 / uni.max(1) as f64,
                dt * 1e3,
                f.median_residual * 1e3,
                f.free_violations,
                f.points,
                tc,
                fc,
                tv,
                tr * 1e3
            );
        }
    }
    eprintln!("{:.1} s", t0.elapsed().as_secs_f64());
    Ok(())
}
