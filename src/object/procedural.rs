//! Procedural part-labelled objects (`dexgrasp objects generate`).
//!
//! Eight categories, each a union of closed part meshes written as one OBJ per part
//! (file stem = part name) into `<out>/<category>_<k>/`, plus `meta.json` with the sampled
//! parameters. Instance `k` of a category uses the RNG seed `seed · 1000 + category · 100 + k`,
//! so any instance can be regenerated alone. Frames: upright objects (mug, bottle, spray
//! bottle, saucepan) stand on z = 0 with z up; long tools (hammer, knife, screwdriver,
//! flashlight) lie along +x from x = 0. Units: metres.
use super::io::{RawMesh, write_obj};
use crate::error::{Error, Result};
use crate::math::V3;
use rand::{RngExt, SeedableRng, rngs::StdRng};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

/// The categories, in generation order.
pub const CATEGORIES: [&str; 8] = [
    "mug",
    "hammer",
    "knife",
    "bottle",
    "spray_bottle",
    "saucepan",
    "screwdriver",
    "flashlight",
];

const SEG: usize = 40;

fn orient_outward(m: &mut RawMesh) {
    if super::mesh::signed_volume(&m.vertices, &m.faces) < 0.0 {
        m.faces.iter_mut().for_each(|f| f.swap(1, 2));
    }
}

/// Surface of revolution about +z of a profile `(r, z)` whose first and last points lie on
/// the axis (`r = 0`): a closed mesh.
pub fn revolve(profile: &[(f64, f64)], seg: usize) -> RawMesh {
    let mut m = RawMesh::default();
    let n = profile.len();
    let mut ring_ids: Vec<Vec<u32>> = Vec::new();
    for (i, &(r, z)) in profile.iter().enumerate() {
        if i == 0 || i == n - 1 {
            m.vertices.push(V3::new(0.0, 0.0, z));
            ring_ids.push(vec![(m.vertices.len() - 1) as u32; seg]);
        } else {
            let mut ids = Vec::with_capacity(seg);
            for s in 0..seg {
                let a = 2.0 * PI * s as f64 / seg as f64;
                m.vertices.push(V3::new(r * a.cos(), r * a.sin(), z));
                ids.push((m.vertices.len() - 1) as u32);
            }
            ring_ids.push(ids);
        }
    }
    for i in 0..n - 1 {
        for s in 0..seg {
            let s1 = (s + 1) % seg;
            let (a, b, c, d) = (ring_ids[i][s], ring_ids[i][s1], ring_ids[i + 1][s1], ring_ids[i + 1][s]);
            if a != b {
                m.faces.push([a, b, c]);
            }
            if c != d {
                m.faces.push([a, c, d]);
            }
        }
    }
    orient_outward(&mut m);
    m
}

/// Open-topped cup standing on z = 0: outer radius `r`, height `h`, wall thickness `wall`,
/// inner floor at height `floor` (a closed surface of revolution).
pub fn hollow_cup(r: f64, h: f64, wall: f64, floor: f64) -> RawMesh {
    revolve(
        &[
            (0.0, 0.0),
            (r, 0.0),
            (r, h),
            (r - wall, h),
            (r - wall, floor),
            (0.0, floor),
        ],
        SEG,
    )
}

/// Closed cylinder (revolve) from `a` to `b` with radius `r`.
pub fn cylinder(a: V3, b: V3, r: f64) -> RawMesh {
    let len = (b - a).norm();
    let mut m = revolve(&[(0.0, 0.0), (r, 0.0), (r, len), (0.0, len)], SEG);
    place_z(&mut m, a, (b - a) / len);
    m
}

fn place_z(m: &mut RawMesh, origin: V3, dir: V3) {
    let rot = nalgebra::Rotation3::rotation_between(&V3::z(), &dir)
        .unwrap_or_else(|| nalgebra::Rotation3::from_axis_angle(&V3::x_axis(), PI));
    m.vertices.iter_mut().for_each(|v| *v = origin + rot * *v);
}

/// Axis-aligned closed box.
pub fn cuboid(center: V3, half: V3) -> RawMesh {
    let mut m = RawMesh::default();
    for k in 0..8 {
        let s = V3::new(
            if k & 1 == 0 { -1.0 } else { 1.0 },
            if k & 2 == 0 { -1.0 } else { 1.0 },
            if k & 4 == 0 { -1.0 } else { 1.0 },
        );
        m.vertices.push(center + half.component_mul(&s));
    }
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    for q in quads {
        m.faces.push([q[0], q[1], q[2]]);
        m.faces.push([q[0], q[2], q[3]]);
    }
    orient_outward(&mut m);
    m
}

/// A convex polygon in the x–y plane extruded over z ∈ [−t/2, t/2].
pub fn prism(poly: &[(f64, f64)], t: f64) -> RawMesh {
    let mut m = RawMesh::default();
    let n = poly.len() as u32;
    for &z in &[-t / 2.0, t / 2.0] {
        for &(x, y) in poly {
            m.vertices.push(V3::new(x, y, z));
        }
    }
    for i in 1..n - 1 {
        m.faces.push([0, i + 1, i]);
        m.faces.push([n, n + i, n + i + 1]);
    }
    for i in 0..n {
        let j = (i + 1) % n;
        m.faces.push([i, j, n + j]);
        m.faces.push([i, n + j, n + i]);
    }
    orient_outward(&mut m);
    m
}

/// A tube of radius `r` along a polyline, with flat caps.
pub fn tube(path: &[V3], r: f64, seg: usize) -> RawMesh {
    let mut m = RawMesh::default();
    let n = path.len();
    let mut prev_u: Option<V3> = None;
    for i in 0..n {
        let t = if i == 0 {
            path[1] - path[0]
        } else if i == n - 1 {
            path[n - 1] - path[n - 2]
        } else {
            path[i + 1] - path[i - 1]
        }
        .normalize();
        // parallel transport of the frame
        let u = match prev_u {
            None => {
                let a = if t.x.abs() < 0.9 { V3::x() } else { V3::y() };
                t.cross(&a).normalize()
            }
            Some(pu) => (pu - t * t.dot(&pu)).normalize(),
        };
        prev_u = Some(u);
        let w = t.cross(&u);
        for s in 0..seg {
            let a = 2.0 * PI * s as f64 / seg as f64;
            m.vertices.push(path[i] + (u * a.cos() + w * a.sin()) * r);
        }
    }
    let seg32 = seg as u32;
    for i in 0..n as u32 - 1 {
        for s in 0..seg32 {
            let s1 = (s + 1) % seg32;
            let (a, b, c, d) = (i * seg32 + s, i * seg32 + s1, (i + 1) * seg32 + s1, (i + 1) * seg32 + s);
            m.faces.push([a, b, c]);
            m.faces.push([a, c, d]);
        }
    }
    for (i, ring) in [(0usize, 0u32), (n - 1, (n as u32 - 1) * seg32)] {
        m.vertices.push(path[i]);
        let c = (m.vertices.len() - 1) as u32;
        for s in 0..seg32 {
            let s1 = (s + 1) % seg32;
            m.faces.push([c, ring + s1, ring + s]);
        }
    }
    // caps may be wound either way relative to the sides: make them consistent
    fix_caps(&mut m, seg32, path);
    orient_outward(&mut m);
    m
}

fn fix_caps(m: &mut RawMesh, seg: u32, path: &[V3]) {
    // Sides are outward for the transported frame; the first cap must face −t at the start,
    // the last cap +t at the end.
    let n = path.len();
    let t_start = path[1] - path[0];
    let t_end = path[n - 1] - path[n - 2];
    let nf = m.faces.len();
    let caps_start = nf - 2 * seg as usize;
    for (k, f) in m.faces[caps_start..].iter_mut().enumerate() {
        let (a, b, c) = (
            m.vertices[f[0] as usize],
            m.vertices[f[1] as usize],
            m.vertices[f[2] as usize],
        );
        let nrm = (b - a).cross(&(c - a));
        let want = if k < seg as usize { -t_start } else { t_end };
        if nrm.dot(&want) < 0.0 {
            f.swap(1, 2);
        }
    }
}

fn u(rng: &mut StdRng, lo: f64, hi: f64) -> f64 {
    rng.random_range(lo..hi)
}

/// Generate one instance: part name → mesh, plus the sampled parameters.
pub fn generate(category: &str, rng: &mut StdRng) -> Result<(BTreeMap<String, RawMesh>, BTreeMap<String, f64>)> {
    let mut parts = BTreeMap::new();
    let mut p = BTreeMap::new();
    let put = |p: &mut BTreeMap<String, f64>, k: &str, v: f64| {
        p.insert(k.to_string(), v);
        v
    };
    match category {
        "mug" => {
            let r = put(&mut p, "radius", u(rng, 0.037, 0.045));
            let h = put(&mut p, "height", u(rng, 0.085, 0.105));
            let wall = put(&mut p, "wall", u(rng, 0.005, 0.0065));
            let tr = put(&mut p, "handle_tube_radius", u(rng, 0.0055, 0.007));
            let a = put(&mut p, "handle_arc_radius", u(rng, 0.026, 0.032));
            let zc = put(&mut p, "handle_height", h * u(rng, 0.5, 0.58));
            parts.insert("body".into(), hollow_cup(r, h, wall, 0.007));
            let cx = r + 0.002;
            let mut path = vec![V3::new(r - 0.004, 0.0, zc - a)];
            for k in 0..=16 {
                let phi = -PI / 2.0 + PI * k as f64 / 16.0;
                path.push(V3::new(cx + 0.006 + a * phi.cos(), 0.0, zc + a * phi.sin()));
            }
            path.push(V3::new(r - 0.004, 0.0, zc + a));
            parts.insert("handle".into(), tube(&path, tr, 16));
        }
        "hammer" => {
            let len = put(&mut p, "handle_length", u(rng, 0.25, 0.3));
            let hr = put(&mut p, "handle_radius", u(rng, 0.012, 0.016));
            let hl = put(&mut p, "head_length", u(rng, 0.1, 0.13));
            let hs = put(&mut p, "head_section", u(rng, 0.022, 0.028));
            parts.insert(
                "handle".into(),
                cylinder(V3::zeros(), V3::new(len - hs * 0.5, 0.0, 0.0), hr),
            );
            parts.insert(
                "head".into(),
                cuboid(
                    V3::new(len - hs * 0.5, hl * 0.15, 0.0),
                    V3::new(hs * 0.5, hl * 0.5, hs * 0.5),
                ),
            );
        }
        "knife" => {
            let hl = put(&mut p, "handle_length", u(rng, 0.1, 0.12));
            let hw = put(&mut p, "handle_width", u(rng, 0.02, 0.026));
            let ht = put(&mut p, "handle_thickness", u(rng, 0.014, 0.018));
            let bl = put(&mut p, "blade_length", u(rng, 0.11, 0.15));
            let bh = put(&mut p, "blade_height", u(rng, 0.02, 0.028));
            let bt = put(&mut p, "blade_thickness", u(rng, 0.003, 0.004));
            parts.insert(
                "handle".into(),
                cuboid(V3::new(hl * 0.5, 0.0, 0.0), V3::new(hl * 0.5, hw * 0.5, ht * 0.5)),
            );
            let x0 = hl - 0.01;
            parts.insert(
                "blade".into(),
                prism(
                    &[
                        (x0, -bh * 0.5),
                        (x0 + bl * 0.8, -bh * 0.5),
                        (x0 + bl, bh * 0.3),
                        (x0 + bl * 0.9, bh * 0.5),
                        (x0, bh * 0.5),
                    ],
                    bt,
                ),
            );
        }
        "bottle" => {
            let r = put(&mut p, "radius", u(rng, 0.03, 0.037));
            let h = put(&mut p, "height", u(rng, 0.17, 0.21));
            let nr = put(&mut p, "neck_radius", u(rng, 0.011, 0.014));
            parts.insert(
                "body".into(),
                revolve(
                    &[
                        (0.0, 0.0),
                        (r, 0.0),
                        (r, 0.62 * h),
                        (nr, 0.82 * h),
                        (nr, 0.92 * h),
                        (0.0, 0.92 * h),
                    ],
                    SEG,
                ),
            );
            parts.insert(
                "cap".into(),
                cylinder(V3::new(0.0, 0.0, 0.86 * h), V3::new(0.0, 0.0, h), nr + 0.0025),
            );
        }
        "spray_bottle" => {
            let r = put(&mut p, "radius", u(rng, 0.034, 0.042));
            let h = put(&mut p, "height", u(rng, 0.15, 0.19));
            let hh = put(&mut p, "head_height", u(rng, 0.045, 0.06));
            parts.insert(
                "body".into(),
                revolve(&[(0.0, 0.0), (r, 0.0), (r, 0.8 * h), (0.015, h), (0.0, h)], SEG),
            );
            let mut head = cuboid(
                V3::new(0.008, 0.0, h + hh * 0.5 - 0.006),
                V3::new(0.028, 0.016, hh * 0.5),
            );
            let nozzle = cylinder(
                V3::new(0.03, 0.0, h + hh * 0.7),
                V3::new(0.05, 0.0, h + hh * 0.7),
                0.007,
            );
            // one part, two closed shells
            let off = head.vertices.len() as u32;
            head.vertices.extend(nozzle.vertices);
            head.faces
                .extend(nozzle.faces.iter().map(|f| [f[0] + off, f[1] + off, f[2] + off]));
            parts.insert("head".into(), head);
        }
        "saucepan" => {
            let r = put(&mut p, "radius", u(rng, 0.07, 0.085));
            let h = put(&mut p, "height", u(rng, 0.065, 0.085));
            let wall = put(&mut p, "wall", u(rng, 0.004, 0.005));
            let hl = put(&mut p, "handle_length", u(rng, 0.15, 0.19));
            let hr = put(&mut p, "handle_radius", u(rng, 0.01, 0.013));
            parts.insert("body".into(), hollow_cup(r, h, wall, 0.005));
            let z = 0.8 * h;
            parts.insert(
                "handle".into(),
                cylinder(V3::new(r - wall * 0.5, 0.0, z), V3::new(r + hl, 0.0, z + 0.2 * hl), hr),
            );
        }
        "screwdriver" => {
            let hl = put(&mut p, "handle_length", u(rng, 0.09, 0.11));
            let hr = put(&mut p, "handle_radius", u(rng, 0.014, 0.017));
            let sl = put(&mut p, "shaft_length", u(rng, 0.08, 0.12));
            let sr = put(&mut p, "shaft_radius", u(rng, 0.003, 0.0035));
            parts.insert("handle".into(), cylinder(V3::zeros(), V3::new(hl, 0.0, 0.0), hr));
            parts.insert(
                "shaft".into(),
                cylinder(V3::new(hl - 0.01, 0.0, 0.0), V3::new(hl + sl, 0.0, 0.0), sr),
            );
        }
        "flashlight" => {
            let bl = put(&mut p, "body_length", u(rng, 0.12, 0.16));
            let br = put(&mut p, "body_radius", u(rng, 0.014, 0.017));
            let hr = put(&mut p, "head_radius", u(rng, 0.023, 0.028));
            let hl = put(&mut p, "head_length", u(rng, 0.035, 0.045));
            parts.insert("body".into(), cylinder(V3::zeros(), V3::new(bl, 0.0, 0.0), br));
            let mut head = revolve(&[(0.0, 0.0), (br, 0.0), (hr, hl * 0.7), (hr, hl), (0.0, hl)], SEG);
            place_z(&mut head, V3::new(bl - 0.01, 0.0, 0.0), V3::x());
            parts.insert("head".into(), head);
        }
        other => {
            return Err(Error::Config(format!(
                "unknown category '{other}'; known: {}",
                CATEGORIES.join(", ")
            )));
        }
    }
    Ok((parts, p))
}

/// Write `per_category` instances of every category under `out` (see module docs).
pub fn generate_library(out: &Path, per_category: usize, seed: u64) -> Result<Vec<String>> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut names = Vec::new();
    for (ci, cat) in CATEGORIES.iter().enumerate() {
        for k in 0..per_category {
            let s = seed * 1000 + ci as u64 * 100 + k as u64;
            let mut rng = StdRng::seed_from_u64(s);
            let (parts, params) = generate(cat, &mut rng)?;
            let name = format!("{cat}_{k:02}");
            let dir = out.join(&name);
            std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
            for (pn, m) in &parts {
                write_obj(&dir.join(format!("{pn}.obj")), m)?;
            }
            let meta = serde_json::json!({
                "category": cat, "instance": k, "seed": s, "params_m": params,
                "parts": parts.keys().collect::<Vec<_>>(),
            });
            crate::output::write_atomic(
                &dir.join("meta.json"),
                serde_json::to_string_pretty(&meta).unwrap_or_default().as_bytes(),
            )?;
            names.push(name);
        }
    }
    Ok(names)
}

/// Seed of the embedded demo object.
pub const DEMO_SEED: u64 = 7_000;
/// `Object::source` of the embedded demo object (what grasps files record for it).
pub const DEMO_SOURCE: &str = "<embedded demo mug>";

/// The embedded default object: a procedural mug (parts `body`, `handle`) generated in
/// memory, identical to `objects/procedural/mug_00`.
pub fn demo_object() -> Result<super::Object> {
    let mut rng = StdRng::seed_from_u64(DEMO_SEED);
    let (parts, _) = generate("mug", &mut rng)?;
    super::Object::from_part_meshes(
        "demo_mug",
        Path::new(DEMO_SOURCE),
        parts.iter().map(|(k, m)| (k.as_str(), m)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn every_category_makes_closed_outward_parts() {
        for cat in CATEGORIES {
            let mut rng = StdRng::seed_from_u64(1);
            let (parts, _) = generate(cat, &mut rng).unwrap();
            assert!(parts.len() >= 2, "{cat}");
            for (name, m) in parts {
                let (v, f) = super::super::mesh::weld(&m.vertices, &m.faces);
                assert!(super::super::mesh::is_watertight(&f), "{cat}/{name} not closed");
                assert!(super::super::mesh::signed_volume(&v, &f) > 0.0, "{cat}/{name} inward");
            }
        }
    }
}
