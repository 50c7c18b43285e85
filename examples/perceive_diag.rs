//! Development aid: perception evidence per instance pair against the ground truth of a
//! folder of scenes, as CSV on stdout (used to tune `PerceiveParams` on development scenes).
//! `cargo run --release --example perceive_diag -- SCENES_DIR`
use dexgrasp::plan::bench::scene_dirs;
use dexgrasp::plan::generate::read_gt;
use dexgrasp::plan::models::ModelCache;
use dexgrasp::plan::perceive::{Observation, PerceiveParams, perceive};
use dexgrasp::plan::scene::Scene;
use dexgrasp::plan::world::{SceneState, read_observation};
use std::collections::BTreeMap;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).ok_or("usage: perceive_diag SCENES_DIR")?;
    let cache = ModelCache::default();
    let p = PerceiveParams {
        min_votes: 1,
        dominance: 0.0,
        min_ratio: 0.0,
        step_mm: std::env::var("STEP").ok().and_then(|s| s.parse().ok()).unwrap_or(4.0),
        ..PerceiveParams::default()
    };
    println!(
        "scene,front,back,votes,step,reverse,hull_px,ratio,visible_b,expected_b,gt_direct,gt_edge,a_min,a_mid,b_min,b_mid,z_a,z_b"
    );
    for d in scene_dirs(std::path::Path::new(&dir))? {
        let (scene, sdir) = Scene::read(&d)?;
        let gt = read_gt(&d)?;
        let (depth, inst) = read_observation(&scene, &sdir)?;
        let state = SceneState::load(scene, &sdir, &cache)?;
        let areas: BTreeMap<u16, f64> = state.objects.iter().map(|o| (o.id, o.model.prior_area())).collect();
        let obs = Observation {
            camera: &state.scene.camera,
            depth_mm: &depth,
            instances: &inst,
        };
        let per = perceive(&obs, &|id| areas.get(&id).copied(), &p)?;
        let name = d.file_name().unwrap().to_string_lossy().to_string();
        let direct: BTreeMap<(u16, u16), f64> = gt
            .occlusion
            .iter()
            .map(|o| ((o.occluder, o.occluded), o.direct_ratio))
            .collect();
        let mut seen = std::collections::BTreeSet::new();
        for e in &per.pairs {
            let rev = per
                .pairs
                .iter()
                .find(|x| x.front == e.back && x.back == e.front)
                .map_or(0, |x| x.votes);
            let ib = per.instances.iter().find(|i| i.id == e.back).unwrap();
            let is = gt.graph.edge(e.front, e.back).is_some();
            seen.insert((e.front, e.back));
            let dims = |id: u16| {
                let o = state.get(id).unwrap();
                let mut e: Vec<f64> = (o.model.object.bbox.1 - o.model.object.bbox.0)
                    .iter()
                    .copied()
                    .collect();
                e.sort_by(f64::total_cmp);
                e
            };
            let (da, db) = (dims(e.front), dims(e.back));
            let za = per.instances.iter().find(|i| i.id == e.front).unwrap().depth_m;
            println!(
                "{name},{},{},{},{:.1},{rev},{},{:.4},{},{:.1},{:.4},{},{:.4},{:.4},{:.4},{:.4},{za:.4},{:.4}",
                e.front,
                e.back,
                e.votes,
                e.step_mm,
                e.hull_hidden_px,
                e.ratio,
                ib.visible_px,
                ib.expected_px,
                direct.get(&(e.front, e.back)).copied().unwrap_or(0.0),
                u8::from(is),
                da[0],
                da[1],
                db[0],
                db[1],
                ib.depth_m
            );
        }
        for e in &gt.graph.edges {
            if !seen.contains(&(e.occluder, e.occluded)) {
                println!(
                    "{name},{},{},0,0,0,0,0,0,0,{:.4},1,0,0,0,0,0,0",
                    e.occluder, e.occluded, e.ratio
                );
            }
        }
    }
    Ok(())
}
