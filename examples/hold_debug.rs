//! Debug the articulated hold test on one grasp of a grasps.json:
//!   cargo run --release --example hold_debug -- GRASPS.json OBJECT RANK [DIR]
use dexgrasp::hand::HandModel;
use dexgrasp::object::Object;
use dexgrasp::sim::hold::{HoldObject, HoldParams, StagePoses, trace_direction};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&a[1]).unwrap();
    let file: dexgrasp::output::GraspFile = serde_json::from_str(&text).unwrap();
    let obj = Object::load(std::path::Path::new(&a[2]), 1.0).unwrap();
    let rank: usize = a[3].parse().unwrap();
    let dir: usize = a.get(4).map(|s| s.parse().unwrap()).unwrap_or(1);
    let hand = HandModel::default_hand();
    let g = &file.grasps[rank];
    let st = StagePoses {
        pregrasp: g.pregrasp.pose(&hand),
        grasp: g.pose(&hand),
        squeeze: g.squeeze.pose(&hand),
    };
    let p: HoldParams = std::env::var("HOLD_JSON")
        .map(|j| serde_json::from_str(&j).unwrap())
        .unwrap_or_default();
    let h = HoldObject::new(&obj, &p).unwrap();
    println!("mass {}", h.mass());
    let t = std::time::Instant::now();
    trace_direction(&h, &hand, &st, dexgrasp::math::SIGNED_AXES[dir], &p);
    println!("{:.2} s", t.elapsed().as_secs_f64());
}
