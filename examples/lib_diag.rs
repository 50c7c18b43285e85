//! Development aid: library grasps of one scene object and their scene clearance.
//! `cargo run --release --example lib_diag -- SCENE_DIR ID`
use dexgrasp::plan::planner::{GraspLibrary, PlanParams, WorldObject, scene_penetration, to_world};
use dexgrasp::plan::scene::Scene;
use dexgrasp::plan::world::{ModelCache, SceneState};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    let (scene, dir) = Scene::read(std::path::Path::new(&a[1]))?;
    let id: u16 = a[2].parse()?;
    let cache = ModelCache::default();
    let st = SceneState::load(scene, &dir, &cache)?;
    let hand = dexgrasp::hand::HandModel::default_hand();
    let lib = GraspLibrary::new(hand.clone(), Default::default(), PlanParams::default());
    let wo: Vec<WorldObject> = st
        .objects
        .iter()
        .map(|o| WorldObject {
            id: o.id,
            name: o.name.clone(),
            path: o.model.path.clone(),
            object: &o.model.object,
            body: &o.model.body,
            pose: o.pose,
        })
        .collect();
    let others: Vec<&WorldObject> = wo.iter().filter(|o| o.id != id).collect();
    let none: Vec<&WorldObject> = vec![];
    let me = wo.iter().find(|o| o.id == id).ok_or("no such id")?;
    let t = std::time::Instant::now();
    let gs = lib.scene_grasps(me, &others, &st.scene.bin)?;
    eprintln!(
        "scene grasps: {} in {:.2} s, {} hold",
        gs.len(),
        t.elapsed().as_secs_f64(),
        gs.iter().filter(|g| g.hold).count()
    );
    for g in gs.iter() {
        let pw = to_world(&g.pose, &me.pose);
        println!(
            "q {:.2} hold {} pen_all {:.1} mm pen_bin {:.1} mm wrist z {:.3}",
            g.quality,
            g.hold,
            scene_penetration(&hand, &pw, &st.scene.bin, &others) * 1e3,
            scene_penetration(&hand, &pw, &st.scene.bin, &none) * 1e3,
            pw.translation.z
        );
    }
    Ok(())
}
