//! Development aid: why an execution finds no usable grasp. For a test scene and target, the
//! accessible obstructors of the first plan step (ground-truth graph) and, for each, its
//! scene-aware library grasps' deepest hand-sphere penetration into the bin or a neighbour
//! (mm; usable when ≤ `collision_tol`), which sphere and where, and the hold test's verdict.
//! `cargo run --release --example exec_debug -- SCENE_DIR TARGET_ID`
use dexgrasp::hand::HandModel;
use dexgrasp::plan::models::ModelCache;
use dexgrasp::plan::planner::{GraspLibrary, WorldObject, scene_penetration, to_world};
use dexgrasp::plan::scene::Scene;
use dexgrasp::plan::truth::graph_from_render;
use dexgrasp::plan::world::{PlannerConfig, SceneState};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    let (dir, target): (&str, u16) = (&a[1], a[2].parse()?);
    let cache = ModelCache::default();
    let (scene, sdir) = Scene::read(std::path::Path::new(dir))?;
    let state = SceneState::load(scene, &sdir, &cache)?;
    let cfg = PlannerConfig::default();
    let r = state.render();
    let g = graph_from_render(&r, &cfg.gt);
    let anc = g.ancestors(target);
    let set: Vec<u16> = anc.iter().copied().chain([target]).collect();
    let top: Vec<u16> = anc
        .iter()
        .copied()
        .filter(|c| !g.occluders(*c).iter().any(|o| set.contains(o)))
        .collect();
    println!("target {target}: ancestors {anc:?}, accessible {top:?}");
    let hand = HandModel::default_hand();
    let lib = GraspLibrary::new(hand.clone(), dexgrasp::config::Config::default(), cfg.plan.clone());
    let wobjs = state.world_objects();
    for c in top.iter().copied().chain([target]) {
        let me = wobjs.iter().find(|o| o.id == c).unwrap();
        let others: Vec<&WorldObject> = wobjs.iter().filter(|o| o.id != c).collect();
        let t = std::time::Instant::now();
        let num = if c == target {
            cfg.plan.target_grasps
        } else {
            cfg.plan.library_grasps
        };
        let grasps = lib.scene_grasps(me, &others, &state.scene.bin, num, 0)?;
        let name = &state.get(c).unwrap().name;
        let mut pens: Vec<String> = Vec::new();
        for gr in &grasps {
            let pw = to_world(&gr.pose, &me.pose);
            let pen = scene_penetration(&hand, &pw, &state.scene.bin, &others);
            // which: the bin alone, or a neighbour
            let bin_only = scene_penetration(&hand, &pw, &state.scene.bin, &[]);
            let who = if pen <= cfg.plan.collision_tol {
                String::new()
            } else if bin_only >= pen - 1e-9 {
                let fk = hand.fk(&pw);
                let (k, sp) = hand
                    .spheres
                    .iter()
                    .enumerate()
                    .max_by(|a, b| {
                        let d = |s: &dexgrasp::hand::model::Sphere| {
                            s.radius - state.scene.bin.sdf(&fk.point(s.joint, &s.center))
                        };
                        d(a.1).total_cmp(&d(b.1))
                    })
                    .unwrap();
                let x = fk.point(sp.joint, &sp.center);
                format!("[bin s{k} r{:.1} at {:.3},{:.3},{:.3}]", sp.radius * 1e3, x.x, x.y, x.z)
            } else {
                // the neighbour the deepest sphere is in
                let fk = hand.fk(&pw);
                let mut worst = (0.0, 0u16);
                for sp in &hand.spheres {
                    let x = fk.point(sp.joint, &sp.center);
                    for o in &others {
                        let d = sp.radius - o.object.sdf(&o.pose.inverse_apply(&x));
                        if d > worst.0 {
                            worst = (d, o.id);
                        }
                    }
                }
                format!("[obj{}]", worst.1)
            };
            pens.push(format!("{:.1}{}{who}", pen * 1e3, if gr.hold { "H" } else { "" }));
        }
        println!(
            "{c} {name}: {} grasps in {:.1} s: {}",
            grasps.len(),
            t.elapsed().as_secs_f64(),
            pens.join(" ")
        );
    }
    Ok(())
}
