//! The surface the settle check and the hold test use for a point cloud
//! (`eval::validate::cloud_surface`: surface nets of its signed distance) against a
//! ground-truth mesh: enclosed volume, and the net's vertices' distance to the mesh (median,
//! 90 %):
//!   cargo run --release --example surface_check -- CLOUD MESH [open|mirror] [OUT.ply]
//! OUT.ply: the reconstructed surface. `REFINE=K`: `validity.cloud_surface_refine` (default
//! 1). `SAMPLES_OUT=FILE`: the cloud's samples as text lines `x y z nx ny nz partner` (partner
//! 1 for points the completion added).
use dexgrasp::config::Config;
use dexgrasp::energy::EnergyModel;
use dexgrasp::hand::HandModel;
use dexgrasp::object::Object;
use dexgrasp::object::parts::resolve;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 3 {
        return Err("usage: surface_check CLOUD MESH [open|mirror] [OUT.ply]".into());
    }
    let unseen = a.get(3).map(|s| s.parse()).transpose()?.unwrap_or_default();
    let obj = Object::load_with(std::path::Path::new(&a[1]), 1.0, unseen)?;
    let gt = Object::load(std::path::Path::new(&a[2]), 1.0)?;
    let mut cfg = Config::default();
    if let Some(k) = std::env::var("REFINE").ok().and_then(|v| v.parse().ok()) {
        cfg.validity.cloud_surface_refine = k;
    }
    let m = EnergyModel::new(HandModel::default_hand(), &obj, &resolve(&obj, &[], &[], None)?, cfg)?;
    let (v, f) = dexgrasp::eval::validate::cloud_surface(&m, &obj);
    let mut vol = 0.0;
    for t in &f {
        let (p, q, r) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
        vol += p.dot(&q.cross(&r)) / 6.0;
    }
    let mut d: Vec<f64> = v.iter().map(|p| gt.sdf(p) * 1e3).collect();
    let inside = d.iter().filter(|x| **x < -3.0).count();
    let mut ad: Vec<f64> = d.iter().map(|x| x.abs()).collect();
    ad.sort_by(f64::total_cmp);
    d.sort_by(f64::total_cmp);
    println!(
        "{}: {} vertices, {} faces, volume {:.1} cm³ (mesh {:.1}), |distance| median {:.1} mm, 90 % {:.1} mm, {} vertices > 3 mm inside the mesh",
        a[1],
        v.len(),
        f.len(),
        vol * 1e6,
        gt.volume.unwrap_or(f64::NAN) * 1e6,
        ad[ad.len() / 2],
        ad[ad.len() * 9 / 10],
        inside
    );
    if let Ok(dump) = std::env::var("SAMPLES_OUT") {
        let obs = obj.unseen.as_ref().map(|u| u.observed).unwrap_or(obj.samples.len());
        let s: String = obj
            .samples
            .iter()
            .enumerate()
            .map(|(i, (p, n, _))| format!("{} {} {} {} {} {} {}\n", p.x, p.y, p.z, n.x, n.y, n.z, (i >= obs) as u8))
            .collect();
        std::fs::write(dump, s)?;
    }
    if let Some(out) = a.get(4) {
        let mut s = format!(
            "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
            v.len(),
            f.len()
        );
        for p in &v {
            s += &format!("{} {} {}\n", p.x, p.y, p.z);
        }
        for t in &f {
            s += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
        }
        std::fs::write(out, s)?;
    }
    Ok(())
}
