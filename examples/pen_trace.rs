//! The deepest hand sphere in the object (`max_s r_s − S(c_s)`, mm) along the optimizer trace
//! of candidates of a plain run, every 25 iterations, and after polish and touch ("final"):
//!   cargo run --release --example pen_trace -- OBJECT SEED FIRST COUNT
//! `CFG='{"stages":{"touch_iterations":0}}'` overrides settings (`Config`).
use dexgrasp::config::Config;
use dexgrasp::energy::EnergyModel;
use dexgrasp::hand::HandModel;
use dexgrasp::object::Object;
use dexgrasp::object::parts::resolve;
use dexgrasp::optim::driver::run_candidate;
use dexgrasp::optim::init::{ContactSlots, HullSampler};
use dexgrasp::validity::MetricContext;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 5 {
        return Err("usage: pen_trace OBJECT SEED FIRST COUNT".into());
    }
    let obj = Object::load(std::path::Path::new(&a[1]), 1.0)?;
    let seed: u64 = a[2].parse()?;
    let first: usize = a[3].parse()?;
    let count: usize = a[4].parse()?;
    let hand = HandModel::default_hand();
    let req = resolve(&obj, &[], &[], None)?;
    let cfg: Config = match std::env::var("CFG") {
        Ok(j) => serde_json::from_str(&j)?,
        Err(_) => Config::default(),
    };
    let m = EnergyModel::new(hand.clone(), &obj, &req, cfg.clone())?;
    let hull = HullSampler::new(&obj, &req, cfg.init.hull_inflation)?;
    let slots = ContactSlots::new(&hand);
    let mctx = MetricContext::new(&hand, &obj);
    let deepest = |pose: &dexgrasp::hand::HandPose| {
        let fk = hand.fk(pose);
        hand.spheres
            .iter()
            .map(|s| s.radius - m.sdf.eval(&(fk.pos[s.joint] + fk.rot[s.joint] * s.center)).0)
            .fold(f64::MIN, f64::max)
            * 1e3
    };
    for i in first..first + count {
        let r = run_candidate(&m, &obj, &req, &hull, &slots, &mctx, seed, i, true);
        let tr = r.trace.as_ref().ok_or("no trace")?;
        let marks: Vec<String> = tr
            .iter()
            .step_by(25)
            .map(|t| format!("{:.1}", deepest(&t.pose)))
            .collect();
        println!(
            "cand {i}: valid {} obj_in {:.1} final {:.1} | {}",
            r.metrics.valid,
            r.metrics.object_in_hand_mm,
            deepest(&r.pose),
            marks.join(" ")
        );
    }
    Ok(())
}
