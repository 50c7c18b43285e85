//! The object's motion at the end of the squeeze ([`dexgrasp::sim::hold::settle`]) for every
//! grasp of a grasps.json, one line per grasp: `rank displacement_mm rotation_deg`.
//!   cargo run --release --example settle_split -- GRASPS.json OBJECT
use dexgrasp::hand::HandModel;
use dexgrasp::object::Object;
use dexgrasp::sim::hold::{HoldObject, HoldParams, settle};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 3 {
        return Err("usage: settle_split GRASPS.json OBJECT".into());
    }
    let file: dexgrasp::output::GraspFile = serde_json::from_str(&std::fs::read_to_string(&a[1])?)?;
    let obj = Object::load(std::path::Path::new(&a[2]), 1.0)?;
    let hand = HandModel::default_hand();
    let p = HoldParams::default();
    let sim = HoldObject::new(&obj, &p)?;
    for (rank, g) in file.grasps.iter().enumerate() {
        let s = settle(&sim, &hand, &g.stage_poses(&hand), &p)?;
        println!("{rank} {:.3} {:.3}", s.displacement_m * 1e3, s.rotation_deg);
    }
    Ok(())
}
