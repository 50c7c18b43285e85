//! How well the unseen-side model (`object::unseen`) guesses the hidden surface of one-view
//! clouds, against their ground-truth meshes: per set entry with `gt=`, the partners' distance
//! to the mesh surface (median and 90th percentile, mm), and the mesh's coverage (share of its
//! dense surface samples within 5 mm of a cloud point) by the view alone and completed.
//!   cargo run --release --example unseen_check -- experiments/sets/ycb_partial_test.txt
use dexgrasp::object::Object;
use dexgrasp::object::kdtree::KdTree;
use dexgrasp::object::unseen::Unseen;

fn pct(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn coverage(gt: &Object, cloud: &Object) -> f64 {
    let pts: Vec<_> = cloud.samples.iter().map(|s| s.0).collect();
    let tree = KdTree::new(&pts);
    let near = gt
        .samples
        .iter()
        .filter(|s| tree.nearest(&s.0).1.sqrt() < 0.005)
        .count();
    near as f64 / gt.samples.len() as f64
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    let set = a.get(1).ok_or("usage: unseen_check SET")?;
    let entries = dexgrasp::eval::set::read_set(std::path::Path::new(set))?;
    println!(
        "| object | observed | added | partners' distance to the mesh, median / 90 % (mm) | mesh covered, view / completed |"
    );
    println!("|---|---|---|---|---|");
    let (mut cov_open, mut cov_mirror, mut all_d) = (0.0, 0.0, Vec::new());
    let mut n = 0;
    for e in &entries {
        let Some(gt) = &e.gt else { continue };
        let gt = Object::load(gt, 1.0)?;
        let open = Object::load_with(&e.path, 1.0, Unseen::Open)?;
        let full = Object::load_with(&e.path, 1.0, Unseen::Mirror)?;
        let rec = full.unseen.clone().ok_or("no camera sidecar beside the cloud")?;
        let mut d: Vec<f64> = full.samples[rec.observed..]
            .iter()
            .map(|s| gt.sdf(&s.0).abs() * 1e3)
            .collect();
        all_d.extend(d.iter().copied());
        let (co, cm) = (coverage(&gt, &open), coverage(&gt, &full));
        cov_open += co;
        cov_mirror += cm;
        n += 1;
        println!(
            "| {} | {} | {} | {:.1} / {:.1} | {:.1} % / {:.1} % |",
            e.name,
            rec.observed,
            rec.added,
            pct(&mut d.clone(), 0.5),
            pct(&mut d, 0.9),
            co * 100.0,
            cm * 100.0
        );
    }
    let m = n.max(1) as f64;
    println!(
        "| all | | {} | {:.1} / {:.1} | {:.1} % / {:.1} % |",
        all_d.len(),
        pct(&mut all_d.clone(), 0.5),
        pct(&mut all_d, 0.9),
        cov_open / m * 100.0,
        cov_mirror / m * 100.0
    );
    Ok(())
}
