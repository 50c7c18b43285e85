//! Where a grasp's penetration is: per link, the deepest object sample inside it, and each
//! hand sphere's `r − S(c)` on the distance grid and exactly:
//!   cargo run --release --example pen_debug -- GRASPS.json OBJECT RANK
use dexgrasp::config::Config;
use dexgrasp::energy::EnergyModel;
use dexgrasp::hand::HandModel;
use dexgrasp::hand::geometry::link_sdf;
use dexgrasp::object::Object;
use dexgrasp::object::parts::resolve;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 4 {
        return Err("usage: pen_debug GRASPS.json OBJECT RANK".into());
    }
    let file: dexgrasp::output::GraspFile = serde_json::from_str(&std::fs::read_to_string(&a[1])?)?;
    let obj = Object::load(std::path::Path::new(&a[2]), 1.0)?;
    let g = file.grasps.get(a[3].parse::<usize>()?).ok_or("no grasp of that rank")?;
    let hand = HandModel::default_hand();
    let m = EnergyModel::new(hand.clone(), &obj, &resolve(&obj, &[], &[], None)?, Config::default())?;
    let pose = g.pose(&hand);
    let fk = hand.fk(&pose);
    for (li, link) in hand.links.iter().enumerate() {
        let mut deepest = 0.0f64;
        for s in &obj.samples {
            deepest = deepest.max(-link_sdf(&fk, link, &s.0).0);
        }
        if deepest > 0.0 {
            println!("link {li:2} ({:?}): object {:.2} mm inside", link.finger, deepest * 1e3);
        }
    }
    for (si, s) in hand.spheres.iter().enumerate() {
        let c = fk.pos[s.joint] + fk.rot[s.joint] * s.center;
        let grid = m.sdf.eval(&c).0;
        let exact = obj.sdf(&c);
        if s.radius - exact > 0.0 || s.radius - grid > 0.0 {
            println!(
                "sphere {si:3} link {:2}: r {:.1} mm, grid r-S {:.2} mm, exact r-S {:.2} mm",
                s.link,
                s.radius * 1e3,
                (s.radius - grid) * 1e3,
                (s.radius - exact) * 1e3
            );
        }
    }
    Ok(())
}
