//! The course of the articulated hold test for one grasp of a grasps.json and one push
//! direction (0…5 = +x −x +y −y +z −z):
//!   cargo run --release --example hold_debug -- GRASPS.json OBJECT RANK [DIR]
//! `HOLD_JSON='{"length_unit":0.05}'` overrides settings (`HoldParams`).
use dexgrasp::hand::HandModel;
use dexgrasp::object::Object;
use dexgrasp::sim::hold::{HoldObject, HoldParams, trace_direction};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 4 {
        return Err("usage: hold_debug GRASPS.json OBJECT RANK [DIR]".into());
    }
    let file: dexgrasp::output::GraspFile = serde_json::from_str(&std::fs::read_to_string(&a[1])?)?;
    let obj = Object::load(std::path::Path::new(&a[2]), 1.0)?;
    let rank: usize = a[3].parse()?;
    let dir: usize = a.get(4).map(|s| s.parse()).transpose()?.unwrap_or(0).min(5);
    let hand = HandModel::default_hand();
    let g = file.grasps.get(rank).ok_or("no grasp of that rank")?;
    let st = g.stage_poses(&hand);
    let p: HoldParams = match std::env::var("HOLD_JSON") {
        Ok(j) => serde_json::from_str(&j)?,
        Err(_) => HoldParams::default(),
    };
    let sim = HoldObject::new(&obj, &p)?;
    let t = std::time::Instant::now();
    for r in trace_direction(&sim, &hand, &st, dexgrasp::math::SIGNED_AXES[dir], &p)? {
        println!(
            "{:4}  object {:8.4} {:8.4} {:8.4}  rot {:6.2}°  max|q - q*| {:.4}  contact pairs {:2}  force {:6.2} N",
            r.step,
            r.object.x,
            r.object.y,
            r.object.z,
            r.rotation_deg,
            r.max_joint_error,
            r.contact_pairs,
            r.contact_force
        );
    }
    println!("{:.2} s", t.elapsed().as_secs_f64());
    Ok(())
}
