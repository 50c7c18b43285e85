//! A point cloud's estimated normals and the sign of its distance against a ground-truth mesh:
//!   cargo run --release --example normals_check -- CLOUD MESH [CLOUD MESH …]
//! Per pair: the share of the cloud's normals on the mesh's outward side (cos > 0 with the
//! mesh normal at the nearest point), the median and 5th percentile of |cos| (direction
//! alone), and at probes off the mesh's dense samples (p ± δ n, δ = 1, 2, 5 mm) the share
//! where the cloud's distance has the mesh's sign, with the probes the cloud calls inside
//! while the mesh says outside ("false inside": a finger there reads as penetrating) and the
//! reverse ("false outside": penetration missed), and the same two shares on a 24³ grid over
//! the box 2 cm around the mesh, at probes farther than 5 mm from it. Clouds are loaded as
//! `grasp` loads them. `NORMALS_CHECK_DUMP=FILE` writes each sample of the last pair with
//! that cosine (`x y z cos`).
use dexgrasp::math::V3;
use dexgrasp::object::Object;
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.len() < 2 || !a.len().is_multiple_of(2) {
        return Err("usage: normals_check CLOUD MESH [CLOUD MESH …]".into());
    }
    for pair in a.chunks(2) {
        let obj = Object::load(Path::new(&pair[0]), 1.0)?;
        let gt = Object::load(Path::new(&pair[1]), 1.0)?;
        let mut cosines: Vec<f64> = obj
            .samples
            .iter()
            .map(|(p, n, _)| n.dot(&gt.closest(p).normal))
            .collect();
        if let Some(path) = std::env::var_os("NORMALS_CHECK_DUMP") {
            // each sample and the cosine of its normal with the mesh's, for a closer look
            let rows: String = obj
                .samples
                .iter()
                .zip(&cosines)
                .map(|((p, _, _), c)| format!("{} {} {} {c}\n", p.x, p.y, p.z))
                .collect();
            std::fs::write(path, rows)?;
        }
        let outward = cosines.iter().filter(|c| **c > 0.0).count() as f64 / cosines.len() as f64;
        for c in cosines.iter_mut() {
            *c = c.abs();
        }
        cosines.sort_by(f64::total_cmp);
        let mut line = format!(
            "{}: normals outward {:.1} %, |cos| median {:.3}, 5 % {:.3}",
            pair[0],
            100.0 * outward,
            cosines[cosines.len() / 2],
            cosines[cosines.len() / 20]
        );
        for delta in [0.001, 0.002, 0.005] {
            let (mut agree, mut false_in, mut false_out, mut total) = (0, 0, 0, 0);
            for (p, n, _) in gt.samples.iter().step_by(4) {
                for s in [-1.0, 1.0] {
                    let q = p + n * (s * delta);
                    let truth = gt.sdf(&q) < 0.0;
                    let cloud = obj.sdf(&q) < 0.0;
                    total += 1;
                    match (truth, cloud) {
                        (t, c) if t == c => agree += 1,
                        (false, true) => false_in += 1,
                        _ => false_out += 1,
                    }
                }
            }
            let pc = |k: usize| 100.0 * k as f64 / total as f64;
            line += &format!(
                "; {:.0} mm: sign {:.1} % (false inside {:.1}, false outside {:.1})",
                delta * 1e3,
                pc(agree),
                pc(false_in),
                pc(false_out)
            );
        }
        // probes off the surface: a grid over the mesh's samples' box grown by 2 cm, those
        // farther than 5 mm from the mesh
        let (lo, hi) = gt.samples.iter().fold(
            (V3::repeat(f64::INFINITY), V3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), s| (lo.inf(&s.0), hi.sup(&s.0)),
        );
        let (lo, hi) = (lo - V3::repeat(0.02), hi + V3::repeat(0.02));
        let (mut far, mut far_in, mut far_out) = (0, 0, 0);
        let m = 24;
        for a in 0..m {
            for b in 0..m {
                for c in 0..m {
                    let f = V3::new(a as f64, b as f64, c as f64).add_scalar(0.5) / m as f64;
                    let q = lo + (hi - lo).component_mul(&f);
                    let d = gt.sdf(&q);
                    if d.abs() < 0.005 {
                        continue;
                    }
                    far += 1;
                    match (d < 0.0, obj.sdf(&q) < 0.0) {
                        (false, true) => far_in += 1,
                        (true, false) => far_out += 1,
                        _ => {}
                    }
                }
            }
        }
        let pc = |k: usize| 100.0 * k as f64 / far.max(1) as f64;
        line += &format!(
            "; beyond 5 mm: false inside {:.1} %, false outside {:.1} % of {far}",
            pc(far_in),
            pc(far_out)
        );
        println!("{line}");
    }
    Ok(())
}
