//! Exact distance queries on triangle meshes through parry3d-f64 (BVH). This is the only
//! place where nalgebra vectors meet parry's glam `DVec3`.
use crate::math::V3;
use parry3d_f64::mass_properties::MassProperties;
use parry3d_f64::math::{Pose, Vector as PV};
use parry3d_f64::query::{PointQuery, PointQueryWithLocation};
use parry3d_f64::shape::{TriMesh, TriMeshFlags};
use std::collections::HashMap;

#[inline]
pub(crate) fn to_p(v: &V3) -> PV {
    PV::new(v.x, v.y, v.z)
}
#[inline]
pub(crate) fn from_p(v: PV) -> V3 {
    V3::new(v.x, v.y, v.z)
}

/// One closed (or, as a fallback, open) triangle mesh with per-face part labels.
#[derive(Clone)]
pub struct MeshComponent {
    pub mesh: TriMesh,
    pub face_part: Vec<usize>,
    pub face_normal: Vec<V3>,
    /// True when parry's pseudo-normal inside test is available (watertight, oriented).
    pub oriented: bool,
}

/// Result of an exact closest-point query.
#[derive(Debug, Clone, Copy)]
pub struct Closest {
    /// Signed distance (m), negative inside.
    pub distance: f64,
    /// Closest surface point.
    pub point: V3,
    /// Outward unit normal at the closest point (direction of increasing distance).
    pub normal: V3,
    /// Part index of the closest surface point.
    pub part: usize,
}

/// Edge-manifold check: every undirected edge used by exactly two faces, once in each direction.
pub fn is_watertight(faces: &[[u32; 3]]) -> bool {
    let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
    for f in faces {
        for e in 0..3 {
            let (a, b) = (f[e], f[(e + 1) % 3]);
            *edges.entry((a, b)).or_default() += 1;
        }
    }
    edges
        .iter()
        .all(|(&(a, b), &c)| c == 1 && edges.get(&(b, a)) == Some(&1))
}

/// Weld vertices that coincide exactly, drop degenerate faces.
pub fn weld(vertices: &[V3], faces: &[[u32; 3]]) -> (Vec<V3>, Vec<[u32; 3]>) {
    let mut map: HashMap<[u64; 3], u32> = HashMap::new();
    let mut remap = Vec::with_capacity(vertices.len());
    let mut out_v = Vec::new();
    for v in vertices {
        let key = [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
        let id = *map.entry(key).or_insert_with(|| {
            out_v.push(*v);
            (out_v.len() - 1) as u32
        });
        remap.push(id);
    }
    let out_f = faces
        .iter()
        .map(|f| [remap[f[0] as usize], remap[f[1] as usize], remap[f[2] as usize]])
        .filter(|f| {
            f[0] != f[1] && f[1] != f[2] && f[0] != f[2] && {
                let (a, b, c) = (out_v[f[0] as usize], out_v[f[1] as usize], out_v[f[2] as usize]);
                (b - a).cross(&(c - a)).norm() > 1e-16
            }
        })
        .collect();
    (out_v, out_f)
}

/// Signed volume (m³) of a closed mesh; positive for outward winding.
pub fn signed_volume(v: &[V3], faces: &[[u32; 3]]) -> f64 {
    faces
        .iter()
        .map(|f| v[f[0] as usize].dot(&v[f[1] as usize].cross(&v[f[2] as usize])) / 6.0)
        .sum()
}

/// Mass properties of the solid bounded by `components` at unit density (1 kg/m³, object
/// frame, metres): parry's surface integrals (divergence theorem) summed over the components.
/// An open mesh can give a non-positive mass or inertia; then the solid box of `bbox` stands in
/// (centred on it). One rule for the torque origin of the energy ([`crate::object::Object::mass_center`])
/// and for the body the hold test pushes (`sim::hold::HoldObject`).
pub fn solid_mass_properties(components: &[MeshComponent], bbox: &(V3, V3)) -> MassProperties {
    let mut mprops = MassProperties::default();
    for c in components {
        mprops += MassProperties::from_trimesh(1.0, c.mesh.vertices(), c.mesh.indices());
    }
    let mass = mprops.mass();
    let inertia = mprops.principal_inertia();
    let sane = !components.is_empty()
        && mass.is_finite()
        && mass > 0.0
        && [inertia.x, inertia.y, inertia.z]
            .iter()
            .all(|x| x.is_finite() && *x > 0.0);
    if sane {
        return mprops;
    }
    let e = (bbox.1 - bbox.0) * 0.5;
    let c = (bbox.0 + bbox.1) * 0.5;
    MassProperties::from_cuboid(1.0, to_p(&e.map(|x| x.max(1e-4)))).transform_by(&Pose::from_translation(to_p(&c)))
}

impl MeshComponent {
    /// Build from welded vertices/faces. `closed` selects parry's ORIENTED pseudo-normals.
    pub fn new(vertices: &[V3], faces: Vec<[u32; 3]>, face_part: Vec<usize>, closed: bool) -> Option<MeshComponent> {
        let face_normal = faces
            .iter()
            .map(|f| {
                let (a, b, c) = (
                    vertices[f[0] as usize],
                    vertices[f[1] as usize],
                    vertices[f[2] as usize],
                );
                (b - a).cross(&(c - a)).normalize()
            })
            .collect();
        let pv: Vec<PV> = vertices.iter().map(to_p).collect();
        let flags = if closed {
            TriMeshFlags::ORIENTED | TriMeshFlags::MERGE_DUPLICATE_VERTICES
        } else {
            TriMeshFlags::empty()
        };
        let mesh = TriMesh::with_flags(pv, faces, flags).ok()?;
        let oriented = closed && mesh.pseudo_normals().is_some();
        Some(MeshComponent {
            mesh,
            face_part,
            face_normal,
            oriented,
        })
    }

    /// Exact closest point with sign. Non-oriented meshes take the sign from the closest
    /// triangle's face normal (a local test that needs no closed surface).
    pub fn closest(&self, p: &V3) -> Closest {
        let (proj, (tri, _loc)) = self.mesh.project_local_point_and_get_location(to_p(p), false);
        let c = from_p(proj.point);
        let tri = tri as usize;
        let d = p - c;
        let dist = d.norm();
        let fnrm = self.face_normal.get(tri).copied().unwrap_or(V3::z());
        let inside = if self.oriented {
            proj.is_inside
        } else {
            d.dot(&fnrm) < 0.0
        };
        let s = if inside { -1.0 } else { 1.0 };
        let normal = if dist > 1e-9 { d * (s / dist) } else { fnrm };
        Closest {
            distance: s * dist,
            point: c,
            normal,
            part: self.face_part.get(tri).copied().unwrap_or(0),
        }
    }

    /// Unsigned distance and closest point.
    pub fn unsigned(&self, p: &V3) -> (f64, V3) {
        let proj = self.mesh.project_local_point(to_p(p), false);
        let c = from_p(proj.point);
        ((p - c).norm(), c)
    }
}
