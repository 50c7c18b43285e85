//! Development aid: grid search of perception thresholds on development scenes, scored with
//! the UNOBench metrics. `cargo run --release --example perceive_tune -- SCENES_DIR`
//! (`AREA=x` sets `area_scale`; `ORACLE_PAIRS=1` keeps exactly the boundary pairs that are
//! true edges: the ceiling of boundary-based perception).
use dexgrasp::plan::bench::scene_dirs;
use dexgrasp::plan::generate::read_gt;
use dexgrasp::plan::graph::{Edge, Graph};
use dexgrasp::plan::models::ModelCache;
use dexgrasp::plan::perceive::{Observation, PerceiveParams, Perception, perceive};
use dexgrasp::plan::scene::Scene;
use dexgrasp::plan::unobench::{GtRecord, PredRecord, evaluate, model_output};
use dexgrasp::plan::world::{SceneState, read_observation};
use std::collections::BTreeMap;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).ok_or("usage: perceive_tune SCENES_DIR")?;
    let cache = ModelCache::default();
    let mut data: Vec<(u64, Perception, Vec<GtRecord>)> = Vec::new();
    for (i, d) in scene_dirs(std::path::Path::new(&dir))?.iter().enumerate() {
        let (scene, sdir) = Scene::read(d)?;
        let gt = read_gt(d)?;
        let (depth, inst) = read_observation(&scene, &sdir)?;
        let state = SceneState::load(scene, &sdir, &cache)?;
        let areas: BTreeMap<u16, f64> = state.objects.iter().map(|o| (o.id, o.model.prior_area())).collect();
        let obs = Observation {
            camera: &state.scene.camera,
            depth_mm: &depth,
            instances: &inst,
        };
        let scale: f64 = std::env::var("AREA").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
        let p = PerceiveParams {
            min_votes: 1,
            dominance: 0.0,
            min_ratio: 0.0,
            area_scale: scale,
            ..PerceiveParams::default()
        };
        let per = perceive(&obs, &|id| areas.get(&id).copied(), &p)?;
        let gts = gt
            .queries
            .iter()
            .map(|q| GtRecord {
                image_id: i as u64,
                query_object: q.target,
                occlusion_paths: q.paths.clone(),
                top_objects: q.top_objects.clone(),
                new_difficulty: q.difficulty.name().into(),
            })
            .collect();
        let mut per = per;
        if std::env::var("ORACLE_PAIRS").is_ok() {
            // ceiling: keep exactly the boundary pairs that are true edges
            per.pairs.retain(|e| gt.graph.edge(e.front, e.back).is_some());
        }
        data.push((i as u64, per, gts));
    }
    println!("min_votes,dominance,min_ratio,overall,noocc,easy,medium,hard,hard_ned");
    for mv in [1usize, 3, 6, 10, 20] {
        for dom in [1.0, 2.0, 4.0] {
            for mr in [0.0, 0.03, 0.05, 0.08, 0.12, 0.16, 0.2, 0.25] {
                let mut gts = Vec::new();
                let mut preds = Vec::new();
                for (id, per, g) in &data {
                    let votes: BTreeMap<(u16, u16), usize> =
                        per.pairs.iter().map(|e| ((e.front, e.back), e.votes)).collect();
                    let edges: Vec<Edge> = per
                        .pairs
                        .iter()
                        .filter(|e| {
                            let rev = votes.get(&(e.back, e.front)).copied().unwrap_or(0);
                            e.votes >= mv && e.votes as f64 > dom * rev as f64 && e.ratio >= mr
                        })
                        .map(|e| Edge::new(e.front, e.back, e.ratio, None))
                        .collect();
                    let mut gr = Graph {
                        nodes: per.instances.iter().map(|i| i.id).collect(),
                        edges,
                    };
                    gr.break_cycles();
                    for r in g {
                        let q = gr.query(r.query_object);
                        preds.push(PredRecord {
                            image_id: *id,
                            query_object: r.query_object,
                            model_output: model_output(&q.paths, &q.top_objects),
                        });
                    }
                    gts.extend(g.iter().cloned());
                }
                let rep = evaluate(&gts, &preds);
                let l = |n: &str| rep.levels.get(n).map_or(0.0, |x| x.sr_f1 * 100.0);
                println!(
                    "{mv},{dom},{mr},{:.1},{:.1},{:.1},{:.1},{:.1},{:.3}",
                    rep.overall * 100.0,
                    l("No-Occ"),
                    l("Easy"),
                    l("Medium"),
                    l("Hard"),
                    rep.levels.get("Hard").map_or(0.0, |x| x.mp_ned)
                );
            }
        }
    }
    Ok(())
}
