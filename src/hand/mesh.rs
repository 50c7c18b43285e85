//! Posed hand triangle meshes (every link a closed surface) and PLY writing.
use super::kinematics::Fk;
use super::model::{HandModel, Shape};
use crate::error::Result;
use crate::math::V3;
use std::collections::HashMap;
use std::path::Path;

/// A triangle mesh (vertices in metres, counter-clockwise outward faces).
#[derive(Debug, Clone, Default)]
pub struct TriMeshData {
    pub vertices: Vec<V3>,
    pub faces: Vec<[u32; 3]>,
}

impl TriMeshData {
    /// Append another mesh.
    pub fn append(&mut self, other: &TriMeshData) {
        let off = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.faces
            .extend(other.faces.iter().map(|f| [f[0] + off, f[1] + off, f[2] + off]));
    }
}

/// Closed mesh of the Minkowski sum of a box (half extents `half`, centred at origin) and
/// a ball of radius `r`: a subdivided cube of half extents `half + r` projected onto the
/// rounded surface. `n` subdivisions per cube face edge. Watertight by construction.
pub fn rounded_box_mesh(half: V3, r: f64, n: usize) -> TriMeshData {
    let ext = half.add_scalar(r);
    let mut index: HashMap<[i64; 3], u32> = HashMap::new();
    let mut mesh = TriMeshData::default();
    let n = n.max(1) as i64;
    // integer lattice coordinates in [-n, n] on the cube surface
    let mut vid = |c: [i64; 3], mesh: &mut TriMeshData| -> u32 {
        *index.entry(c).or_insert_with(|| {
            let u = V3::new(c[0] as f64, c[1] as f64, c[2] as f64) / n as f64;
            let v = ext.component_mul(&u);
            let core = v.zip_map(&half, |x, h| x.clamp(-h, h));
            let d = v - core;
            let p = core + d.normalize() * r;
            mesh.vertices.push(p);
            (mesh.vertices.len() - 1) as u32
        })
    };
    for axis in 0..3 {
        for sign in [-1i64, 1] {
            let (a1, a2) = ((axis + 1) % 3, (axis + 2) % 3);
            for i in -n..n {
                for k in -n..n {
                    let corner = |di: i64, dk: i64| {
                        let mut c = [0i64; 3];
                        c[axis] = sign * n;
                        c[a1] = i + di;
                        c[a2] = k + dk;
                        c
                    };
                    let v00 = vid(corner(0, 0), &mut mesh);
                    let v10 = vid(corner(1, 0), &mut mesh);
                    let v11 = vid(corner(1, 1), &mut mesh);
                    let v01 = vid(corner(0, 1), &mut mesh);
                    // (a1, a2, axis) is right-handed, so (v00, v10, v11) faces +axis
                    if sign > 0 {
                        mesh.faces.push([v00, v10, v11]);
                        mesh.faces.push([v00, v11, v01]);
                    } else {
                        mesh.faces.push([v00, v11, v10]);
                        mesh.faces.push([v00, v01, v11]);
                    }
                }
            }
        }
    }
    mesh
}

impl HandModel {
    /// Closed mesh of one link in its joint frame.
    pub fn link_mesh_local(&self, link: usize, n: usize) -> TriMeshData {
        match &self.links[link].shape {
            Shape::RoundedBox { center, half, radius } => {
                let mut m = rounded_box_mesh(*half, *radius, n);
                m.vertices.iter_mut().for_each(|v| *v += center);
                m
            }
            Shape::Capsule { a, b, radius } => {
                let l = (b - a).norm();
                let mut m = rounded_box_mesh(V3::new(l * 0.5, 0.0, 0.0), *radius, n);
                // rotate +x onto (b − a)
                let dir = (b - a) / l;
                let rot = nalgebra::Rotation3::rotation_between(&V3::x(), &dir)
                    .unwrap_or_else(|| nalgebra::Rotation3::from_axis_angle(&V3::y_axis(), std::f64::consts::PI));
                let mid = (a + b) * 0.5;
                m.vertices.iter_mut().for_each(|v| *v = mid + rot * *v);
                m
            }
        }
    }

    /// Posed hand mesh in the object frame: every link a closed surface.
    pub fn posed_mesh(&self, fk: &Fk, n: usize) -> TriMeshData {
        let mut out = TriMeshData::default();
        for li in 0..self.links.len() {
            let mut m = self.link_mesh_local(li, n);
            let j = self.links[li].joint;
            m.vertices.iter_mut().for_each(|v| *v = fk.point(j, v));
            out.append(&m);
        }
        out
    }
}

/// Write a mesh as ASCII PLY, atomically (temporary file, then rename).
pub fn write_ply(path: &Path, mesh: &TriMeshData) -> Result<()> {
    let mut s = String::new();
    s.push_str("ply\nformat ascii 1.0\ncomment dexgrasp posed hand, object frame, metres\n");
    s.push_str(&format!(
        "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n",
        mesh.vertices.len()
    ));
    s.push_str(&format!(
        "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.faces.len()
    ));
    for v in &mesh.vertices {
        s.push_str(&format!("{:.6} {:.6} {:.6}\n", v.x, v.y, v.z));
    }
    for f in &mesh.faces {
        s.push_str(&format!("3 {} {} {}\n", f[0], f[1], f[2]));
    }
    crate::output::write_atomic(path, s.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn link_meshes_are_closed_and_outward() {
        let hand = HandModel::default_hand();
        for li in 0..hand.links.len() {
            let m = hand.link_mesh_local(li, 3);
            // every edge shared by exactly two faces with opposite direction
            let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
            for f in &m.faces {
                for e in 0..3 {
                    *edges.entry((f[e], f[(e + 1) % 3])).or_default() += 1;
                }
            }
            for (&(a, b), &c) in &edges {
                assert_eq!(c, 1);
                assert_eq!(edges.get(&(b, a)), Some(&1), "link {li} open edge");
            }
            // signed volume positive (outward winding)
            let vol: f64 = m
                .faces
                .iter()
                .map(|f| {
                    let (a, b, c) = (
                        m.vertices[f[0] as usize],
                        m.vertices[f[1] as usize],
                        m.vertices[f[2] as usize],
                    );
                    a.dot(&b.cross(&c)) / 6.0
                })
                .sum();
            assert!(vol > 0.0, "link {li} volume {vol}");
        }
    }
}
