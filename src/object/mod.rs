//! Objects: loading (mesh, part folder, labelled point cloud), validation, exact signed
//! distance, sampled grids, parts and part requests, procedural objects.
//!
//! Inputs accepted by [`Object::load`]:
//! - a mesh file (`.obj`, `.stl`, `.ply` with faces). Optional sidecar `<stem>.parts.json`
//!   labels faces by regions: `{"default": "body", "regions": [{"part": "handle",
//!   "min": [x,y,z], "max": [x,y,z]}]}` (a face takes the first region containing its
//!   centroid, object frame, metres). Without a sidecar the single part is `object`.
//! - a folder of part meshes: one closed mesh per part, file stem = part name; the object
//!   is their union (signed distance = min over parts).
//! - a point cloud: `.ply` without faces (x, y, z, optional nx, ny, nz, optional integer
//!   `label`) or `.npy` (N×3, or N×4 with the label last); sidecar `<stem>.parts.json`
//!   `{"labels": {"0": "body", "1": "handle"}}` names the labels. A camera sidecar
//!   `<stem>.camera.json` (the camera pose format of [`depth`]; `objects render --cloud`
//!   writes one) says the cloud is one view from that camera: its normals are turned toward
//!   the camera and its unseen side is modelled ([`unseen`]).
pub mod cloud;
pub mod depth;
pub mod grid;
pub mod io;
pub mod kdtree;
pub mod mesh;
pub mod parts;
pub mod pcd;
pub mod procedural;
pub mod sample;
pub mod unseen;

use crate::error::{Error, Result};
use crate::math::V3;
use cloud::CloudField;
pub use mesh::Closest;
use mesh::MeshComponent;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// One welded mesh component: vertices, faces, part id per face.
pub type Component = (Vec<V3>, Vec<[u32; 3]>, Vec<usize>);

/// Smallest and largest accepted bounding-box diagonal (m).
pub const MIN_SIZE_M: f64 = 0.005;
/// See [`MIN_SIZE_M`].
pub const MAX_SIZE_M: f64 = 1.5;
/// Number of dense surface samples kept per object.
pub const DENSE_SAMPLES: usize = 20_000;

/// Geometry behind an object.
#[derive(Clone)]
pub enum Geometry {
    /// Triangle meshes; `patches[p]` holds the triangles of part `p` (for unsigned distance).
    Mesh {
        components: Vec<MeshComponent>,
        patches: Vec<Option<MeshComponent>>,
    },
    /// A labelled point cloud.
    Cloud(CloudField),
}

/// A loaded, validated object in its own frame (metres).
#[derive(Clone)]
pub struct Object {
    pub name: String,
    pub source: PathBuf,
    /// Part names, index = part id.
    pub parts: Vec<String>,
    pub geometry: Geometry,
    /// True when every mesh component is closed and consistently oriented (clouds: false).
    pub watertight: bool,
    /// Non-fatal problems found while loading.
    pub warnings: Vec<String>,
    /// Point clouds: isolated samples dropped at loading ([`cloud::isolated_points`]).
    pub outliers_removed: usize,
    /// Dense surface samples: point, outward normal, part.
    pub samples: Vec<(V3, V3, usize)>,
    pub bbox: (V3, V3),
    /// Area-weighted surface centroid (m, object frame; Q1's torque origin in `eval`).
    pub center: V3,
    /// Centre of mass of the solid at uniform density (m, object frame): the torque origin of
    /// the energy's force terms, the load check and the squeeze, and the point the hold test
    /// pushes ([`mesh::solid_mass_properties`]; open meshes whose integrals fail: the bounding
    /// box's centre). Point clouds have no solid: the mean of their points.
    pub mass_center: V3,
    /// Enclosed volume in m³ (meshes that are watertight; `None` otherwise).
    pub volume: Option<f64>,
    /// One-view clouds whose camera is known (a depth image, a camera sidecar): the unseen-side
    /// model and what it added ([`unseen::mirror_completion`]). `None` for meshes and clouds
    /// without a camera.
    pub unseen: Option<unseen::Completion>,
}

/// A sidecar of an object file: `<stem>.<kind>.json` beside it ([`PARTS_SIDECAR`],
/// [`CAMERA_SIDECAR`]).
pub fn sidecar_path(path: &Path, kind: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    path.with_file_name(format!("{stem}.{kind}.json"))
}

/// The parts sidecar's kind: `<stem>.parts.json` names a mesh's regions or a cloud's labels.
pub const PARTS_SIDECAR: &str = "parts";
/// The camera sidecar's kind: `<stem>.camera.json` makes a cloud one view from that camera.
pub const CAMERA_SIDECAR: &str = "camera";

// a misspelt key (`regons`) must not silently leave the whole mesh one part
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Region {
    part: String,
    min: [f64; 3],
    max: [f64; 3],
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PartsSidecar {
    default: Option<String>,
    #[serde(default)]
    regions: Vec<Region>,
    #[serde(default)]
    labels: std::collections::BTreeMap<String, String>,
}

fn sidecar(path: &Path) -> Result<Option<PartsSidecar>> {
    let side = sidecar_path(path, PARTS_SIDECAR);
    if !side.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&side).map_err(|e| Error::io(&side, e))?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| Error::malformed("parts sidecar", &side, e.to_string()))
}

/// The part names a mesh's or cloud's `<stem>.parts.json` sidecar defines (the default
/// part, the regions' parts, the labels' names), `None` without a sidecar; an error names a
/// malformed one (unknown keys included).
pub fn read_parts_sidecar(path: &Path) -> Result<Option<Vec<String>>> {
    Ok(sidecar(path)?.map(|s| {
        let mut names: Vec<String> = s.default.into_iter().collect();
        names.extend(s.regions.into_iter().map(|r| r.part));
        names.extend(s.labels.into_values());
        names
    }))
}

fn check_finite(pts: &[V3], path: &Path) -> Result<()> {
    if let Some(i) = pts.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(Error::Geometry(format!(
            "{}: coordinate {} is NaN or infinite",
            path.display(),
            i
        )));
    }
    Ok(())
}

/// Keep `v[i]` where `keep[i]` (same length).
fn retain_mask<T>(v: &mut Vec<T>, keep: &[bool]) {
    let mut it = keep.iter();
    v.retain(|_| *it.next().unwrap_or(&true));
}

fn check_size(pts: &[V3]) -> Result<(V3, V3)> {
    let lo = pts.iter().fold(V3::repeat(f64::INFINITY), |a, b| a.inf(b));
    let hi = pts.iter().fold(V3::repeat(f64::NEG_INFINITY), |a, b| a.sup(b));
    let size = (hi - lo).norm();
    if !(MIN_SIZE_M..=MAX_SIZE_M).contains(&size) {
        // a power of ten that brings the diagonal to about 0.05–0.5 m
        let k = (0.2 / size.max(1e-12)).log10().round();
        return Err(Error::Scale {
            size_m: size,
            min_m: MIN_SIZE_M,
            max_m: MAX_SIZE_M,
            suggest: 10f64.powf(k),
        });
    }
    Ok((lo, hi))
}

/// Fewest points a cloud may have (after isolated points are removed): fewer cannot carry
/// normals, distances and a hand's contacts.
pub const MIN_CLOUD_POINTS: usize = 100;

/// A cloud whose points all lie on one line (spread across the line below 10⁻³ of the spread
/// along it: the square root of the covariance's middle over its largest eigenvalue) has no
/// surface to grasp.
fn check_not_collinear(pts: &[V3], path: &Path) -> Result<()> {
    let cov = cloud::scatter(pts.iter().copied());
    let ev = nalgebra::SymmetricEigen::try_new(cov, f64::EPSILON, cloud::EIGEN_MAX_SWEEPS)
        .map(|e| {
            let mut v: Vec<f64> = e.eigenvalues.iter().map(|x| x.max(0.0)).collect();
            v.sort_by(f64::total_cmp);
            v
        })
        .unwrap_or_else(|| vec![0.0; 3]);
    if ev[2] <= 0.0 || (ev[1] / ev[2]).sqrt() < 1e-3 {
        return Err(Error::Geometry(format!(
            "{}: all {} points lie on one line (or one point); a cloud needs a surface",
            path.display(),
            pts.len()
        )));
    }
    Ok(())
}

impl Object {
    /// A point-cloud object from a depth image ([`depth`]: OpenCV pinhole back-projection,
    /// normals facing the camera), coordinates multiplied by `scale`; named after the depth
    /// file, one part `object`. Then the same checks and outlier removal as a cloud file, and
    /// the unseen side modelled as `unseen` says (the camera is always known here).
    pub fn from_depth(input: &depth::DepthInput, scale: f64, unseen: unseen::Unseen) -> Result<Object> {
        if !(scale.is_finite() && scale > 0.0) {
            return Err(Error::Config(format!("scale must be a positive number, got {scale}")));
        }
        let (raw, camera) = depth::depth_cloud(input)?;
        let name = input
            .depth
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "object".into());
        Self::load_cloud(&input.depth, raw, scale, name, Some((camera * scale, unseen)), None)
    }

    /// A labelled one-view cloud from memory, as a cloud file with a camera sidecar loads
    /// (the same checks, outlier removal and unseen-side model `unseen`): `points` (object
    /// frame, m) seen from a camera at `camera`, `labels[i]` an index into `part_names` (the
    /// parts are the names that label a point, in `part_names`' order), normals PCA-estimated
    /// and turned toward the camera ([`depth::camera_facing_normals`], as a depth image's).
    /// `source` is recorded as the object's file; nothing is read from it.
    pub fn from_view(
        source: &Path,
        name: &str,
        points: Vec<V3>,
        labels: &[usize],
        part_names: &[String],
        camera: V3,
        unseen: unseen::Unseen,
    ) -> Result<Object> {
        if labels.len() != points.len() || labels.iter().any(|&l| l >= part_names.len()) {
            return Err(Error::Config(format!(
                "{}: a view needs one label per point, each naming one of {} parts",
                source.display(),
                part_names.len()
            )));
        }
        let normals = depth::camera_facing_normals(&points, &camera);
        let raw = io::RawCloud {
            points,
            normals: Some(normals),
            labels: Some(labels.iter().map(|&l| l as i64).collect()),
            non_finite_dropped: 0,
        };
        Self::load_cloud(source, raw, 1.0, name.into(), Some((camera, unseen)), Some(part_names))
    }

    /// Load an object from a mesh file, a part folder or a point cloud, multiplying all
    /// coordinates by `scale`. See the module docs for formats. A cloud with a camera sidecar
    /// is completed by the default unseen-side model ([`unseen::Unseen::Mirror`]).
    pub fn load(path: &Path, scale: f64) -> Result<Object> {
        Self::load_with(path, scale, unseen::Unseen::default())
    }

    /// [`Object::load`] with the unseen-side model for one-view clouds named.
    pub fn load_with(path: &Path, scale: f64, unseen: unseen::Unseen) -> Result<Object> {
        if !(scale.is_finite() && scale > 0.0) {
            return Err(Error::Config(format!("scale must be a positive number, got {scale}")));
        }
        let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "object".into());
        if meta.is_dir() {
            return Self::load_part_folder(path, scale, name);
        }
        let raw = match io::read_object(path)? {
            io::RawObject::Cloud(c) => {
                let side = sidecar_path(path, CAMERA_SIDECAR);
                let view = match side.exists() {
                    true => Some((depth::read_camera_pose(&side)?.1 * scale, unseen)),
                    false => None,
                };
                return Self::load_cloud(path, c, scale, name, view, None);
            }
            io::RawObject::Mesh(m) => m,
        };
        let verts: Vec<V3> = raw.vertices.iter().map(|v| v * scale).collect();
        check_finite(&verts, path)?;
        let side = sidecar(path)?;
        let (v, f) = mesh::weld(&verts, &raw.faces);
        if f.len() < 4 {
            return Err(Error::Geometry(format!(
                "{}: mesh has fewer than 4 valid triangles",
                path.display()
            )));
        }
        let (mut parts, default) = match &side {
            Some(s) => {
                let mut names: Vec<String> = Vec::new();
                let d = s.default.clone().unwrap_or_else(|| "body".into());
                names.push(d.clone());
                for r in &s.regions {
                    if !names.contains(&r.part) {
                        names.push(r.part.clone());
                    }
                }
                (names, 0usize)
            }
            None => (vec!["object".to_string()], 0),
        };
        let face_part: Vec<usize> = f
            .iter()
            .map(|t| {
                let c = (v[t[0] as usize] + v[t[1] as usize] + v[t[2] as usize]) / 3.0;
                side.as_ref()
                    .and_then(|s| {
                        s.regions
                            .iter()
                            .find(|r| (0..3).all(|k| c[k] >= r.min[k] * scale && c[k] <= r.max[k] * scale))
                    })
                    .and_then(|r| parts.iter().position(|p| p == &r.part))
                    .unwrap_or(default)
            })
            .collect();
        // drop parts that no face received
        let used: Vec<bool> = (0..parts.len()).map(|p| face_part.contains(&p)).collect();
        let mut warnings = Vec::new();
        if used.iter().any(|u| !u) {
            let unused: Vec<_> = parts
                .iter()
                .zip(&used)
                .filter(|(_, u)| !**u)
                .map(|(p, _)| p.clone())
                .collect();
            warnings.push(format!("parts {unused:?} label no triangle and are dropped"));
            let remap: Vec<usize> = used
                .iter()
                .scan(0usize, |n, &u| {
                    let r = *n;
                    if u {
                        *n += 1;
                    }
                    Some(r)
                })
                .collect();
            parts = parts
                .into_iter()
                .zip(&used)
                .filter(|(_, u)| **u)
                .map(|(p, _)| p)
                .collect();
            let fp: Vec<usize> = face_part.iter().map(|&p| remap[p]).collect();
            return Self::from_components(name, path, parts, vec![(v, f, fp)], warnings);
        }
        Self::from_components(name, path, parts, vec![(v, f, face_part)], warnings)
    }

    fn load_part_folder(dir: &Path, scale: f64, name: String) -> Result<Object> {
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|e| Error::io(dir, e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.extension()
                    .map(|e| matches!(e.to_string_lossy().to_lowercase().as_str(), "obj" | "stl" | "ply"))
                    .unwrap_or(false)
            })
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(Error::Unsupported {
                path: dir.into(),
                msg: "folder holds no part meshes (.obj, .stl, .ply)".into(),
            });
        }
        let mut comps = Vec::new();
        let mut parts = Vec::new();
        for (pi, f) in files.iter().enumerate() {
            let raw = io::read_mesh(f)?;
            let verts: Vec<V3> = raw.vertices.iter().map(|v| v * scale).collect();
            check_finite(&verts, f)?;
            let (v, fc) = mesh::weld(&verts, &raw.faces);
            if fc.len() < 4 {
                return Err(Error::Geometry(format!(
                    "{}: part mesh has fewer than 4 valid triangles",
                    f.display()
                )));
            }
            parts.push(
                f.file_stem()
                    .map(|s| s.to_string_lossy().to_string())
                    .unwrap_or_default(),
            );
            let n = fc.len();
            comps.push((v, fc, vec![pi; n]));
        }
        Self::from_components(name, dir, parts, comps, vec![])
    }

    /// Build an object from in-memory part meshes (metres, object frame), one part per mesh
    /// in the given order: each mesh is welded ([`mesh::weld`]) and its faces labelled with
    /// its part.
    pub fn from_part_meshes<'a>(
        name: &str,
        source: &Path,
        parts: impl IntoIterator<Item = (&'a str, &'a io::RawMesh)>,
    ) -> Result<Object> {
        let mut names = Vec::new();
        let mut comps = Vec::new();
        for (i, (part, m)) in parts.into_iter().enumerate() {
            let (v, f) = mesh::weld(&m.vertices, &m.faces);
            let n = f.len();
            names.push(part.to_string());
            comps.push((v, f, vec![i; n]));
        }
        Self::from_components(name.to_string(), source, names, comps, vec![])
    }

    /// Build an object from welded mesh components `(vertices, faces, face_part)`.
    pub fn from_components(
        name: String,
        source: &Path,
        parts: Vec<String>,
        comps: Vec<Component>,
        mut warnings: Vec<String>,
    ) -> Result<Object> {
        let all: Vec<V3> = comps.iter().flat_map(|c| c.0.iter().copied()).collect();
        let bbox = check_size(&all)?;
        let mut components = Vec::new();
        let mut watertight = true;
        let mut volume = 0.0;
        let mut samples = Vec::new();
        let mut patch_tris: Vec<(Vec<V3>, Vec<[u32; 3]>)> = vec![(vec![], vec![]); parts.len()];
        let total_area: f64 = comps
            .iter()
            .map(|(v, f, _)| {
                f.iter()
                    .map(|t| {
                        0.5 * (v[t[1] as usize] - v[t[0] as usize])
                            .cross(&(v[t[2] as usize] - v[t[0] as usize]))
                            .norm()
                    })
                    .sum::<f64>()
            })
            .sum();
        for (ci, (v, mut f, fp)) in comps.into_iter().enumerate() {
            let closed = mesh::is_watertight(&f);
            if closed {
                let vol = mesh::signed_volume(&v, &f);
                if vol < 0.0 {
                    warnings.push(format!("component {ci}: faces wound inward; flipped"));
                    f.iter_mut().for_each(|t| t.swap(1, 2));
                }
                volume += vol.abs();
            } else {
                watertight = false;
            }
            for (t, &p) in f.iter().zip(&fp) {
                let (pv, pf) = &mut patch_tris[p];
                let o = pv.len() as u32;
                pv.extend([v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]]);
                pf.push([o, o + 1, o + 2]);
            }
            let area: f64 = f
                .iter()
                .map(|t| {
                    0.5 * (v[t[1] as usize] - v[t[0] as usize])
                        .cross(&(v[t[2] as usize] - v[t[0] as usize]))
                        .norm()
                })
                .sum();
            let n = ((DENSE_SAMPLES as f64) * area / total_area).round() as usize;
            for (p, nrm, fi) in sample::sample_surface(&v, &f, n.max(1), 1000 + ci as u64) {
                samples.push((p, nrm, fp[fi]));
            }
            let comp = MeshComponent::new(&v, f, fp, closed)
                .ok_or_else(|| Error::Geometry(format!("{}: mesh component {ci} is degenerate", source.display())))?;
            if closed && !comp.oriented {
                watertight = false;
            }
            components.push(comp);
        }
        if !watertight {
            warnings.push(
                "mesh is not watertight: inside/outside comes from the closest triangle's normal \
                 (a local test); penetration figures near holes are approximate"
                    .into(),
            );
        }
        let patches = patch_tris
            .into_iter()
            .map(|(v, f)| {
                if f.is_empty() {
                    None
                } else {
                    MeshComponent::new(&v, f.clone(), vec![0; f.len()], false)
                }
            })
            .collect();
        let center = samples.iter().map(|s| s.0).sum::<V3>() / samples.len().max(1) as f64;
        let mass_center = mesh::from_p(mesh::solid_mass_properties(&components, &bbox).local_com);
        Ok(Object {
            name,
            source: source.into(),
            parts,
            geometry: Geometry::Mesh { components, patches },
            watertight,
            warnings,
            outliers_removed: 0,
            samples,
            bbox,
            center,
            mass_center,
            volume: watertight.then_some(volume),
            unseen: None,
        })
    }

    /// A cloud object; `view`: the camera position (object frame, scaled) of a one-view cloud
    /// and its unseen-side model.
    fn load_cloud(
        path: &Path,
        raw: io::RawCloud,
        scale: f64,
        name: String,
        view: Option<(V3, unseen::Unseen)>,
        names: Option<&[String]>,
    ) -> Result<Object> {
        if raw.points.is_empty() {
            return Err(Error::Geometry(format!("{}: point cloud is empty", path.display())));
        }
        if raw.points.len() < MIN_CLOUD_POINTS {
            return Err(Error::Geometry(format!(
                "{}: point cloud has {} points; at least {MIN_CLOUD_POINTS} are needed",
                path.display(),
                raw.points.len()
            )));
        }
        let mut raw = raw;
        let mut pts: Vec<V3> = raw.points.iter().map(|p| p * scale).collect();
        check_finite(&pts, path)?;
        if let Some(n) = &raw.normals {
            check_finite(n, path)?;
        }
        check_not_collinear(&pts, path)?;
        let mut warnings = Vec::new();
        if raw.non_finite_dropped > 0 {
            warnings.push(format!(
                "dropped {} point(s) without a finite position (pixels without a measurement)",
                raw.non_finite_dropped
            ));
        }
        // isolated samples (a depth camera's stray points) go before anything is estimated
        let (isolated, radius) = cloud::isolated_points(&pts);
        if !isolated.is_empty() {
            let mut keep = vec![true; pts.len()];
            isolated.iter().for_each(|&i| keep[i] = false);
            retain_mask(&mut pts, &keep);
            if let Some(n) = raw.normals.as_mut() {
                retain_mask(n, &keep);
            }
            if let Some(l) = raw.labels.as_mut() {
                retain_mask(l, &keep);
            }
            warnings.push(format!(
                "removed {} isolated point(s) (fewer than {} neighbours within {:.1} mm, far sparser than their surroundings, or off the local surface)",
                isolated.len(),
                cloud::OUTLIER_NEIGHBOURS,
                radius * 1e3
            ));
            if pts.len() < MIN_CLOUD_POINTS {
                return Err(Error::Geometry(format!(
                    "{}: point cloud has {} points after removing isolated ones; at least {MIN_CLOUD_POINTS} are needed",
                    path.display(),
                    pts.len()
                )));
            }
        }
        check_size(&pts)?;
        // part names: the caller's, else the cloud's sidecar
        let side = match names {
            Some(_) => None,
            None => sidecar(path)?,
        };
        let mut parts: Vec<String> = Vec::new();
        let labels: Vec<usize> = match &raw.labels {
            None => {
                parts.push("object".into());
                vec![0; pts.len()]
            }
            Some(l) => {
                let mut uniq: Vec<i64> = l.clone();
                uniq.sort();
                uniq.dedup();
                for u in &uniq {
                    let named = names.and_then(|n| usize::try_from(*u).ok().and_then(|u| n.get(u)).cloned());
                    let nm = named
                        .or_else(|| side.as_ref().and_then(|s| s.labels.get(&u.to_string()).cloned()))
                        .unwrap_or_else(|| format!("part{u}"));
                    parts.push(nm);
                }
                l.iter().map(|x| uniq.binary_search(x).unwrap_or(0)).collect()
            }
        };
        let (mut pts, mut labels, mut normals) = (pts, labels, raw.normals);
        let mut completion = None;
        let mut view_solid = None;
        let one_view = view.is_some();
        if let Some((camera, model)) = view {
            // one view from a known camera: normals face it (ray parity has no closed surface)
            let mut n = match normals.take() {
                // supplied normals are turned toward the camera where they face away
                Some(n) => n
                    .into_iter()
                    .zip(&pts)
                    .map(|(ni, p)| if ni.dot(&(camera - p)) < 0.0 { -ni } else { ni })
                    .collect(),
                None => depth::camera_facing_normals(&pts, &camera),
            };
            if model == unseen::Unseen::Mirror {
                let (q, qn, ql, rec, solid) = unseen::mirror_completion(&pts, &n, &labels, &camera);
                view_solid = solid;
                warnings.push(format!(
                    "one view from a camera at ({:.3}, {:.3}, {:.3}) m: the unseen side reflected through the estimated centre ({} points added to {})",
                    camera.x, camera.y, camera.z, rec.added, rec.observed
                ));
                pts.extend(q);
                n.extend(qn);
                labels.extend(ql);
                completion = Some(rec);
            } else {
                completion = Some(unseen::Completion::open(camera, pts.len()));
            }
            normals = Some(n);
        }
        let bbox = check_size(&pts)?;
        let mut field = CloudField::new(pts, normals, labels, parts.len());
        field.view = view_solid.map(Box::new);
        if !one_view {
            // a cloud without a camera is taken as complete (a one-view cloud encloses
            // nothing: its unseen side is the camera model's)
            field.enclose();
        }
        let samples = (0..field.points.len())
            .map(|i| (field.points[i], field.normals[i], field.labels[i]))
            .collect::<Vec<_>>();
        let center = field.points.iter().sum::<V3>() / field.points.len() as f64;
        Ok(Object {
            name,
            source: path.into(),
            parts,
            geometry: Geometry::Cloud(field),
            watertight: false,
            warnings,
            outliers_removed: isolated.len(),
            samples,
            bbox,
            center,
            mass_center: center,
            volume: None,
            unseen: completion,
        })
    }

    /// A point cloud with new part labels: `labels[i]` (an index into `names`) for its `i`-th
    /// point (in [`Object::samples`]' order); the parts become the names that label at least
    /// one point, in `names`' order. Points, normals and everything else (a completed view's
    /// solid included) are kept.
    pub fn relabel_cloud(&self, labels: &[usize], names: &[String]) -> Result<Object> {
        let Geometry::Cloud(field) = &self.geometry else {
            return Err(Error::Config(format!(
                "{}: only a point cloud can be relabelled",
                self.source.display()
            )));
        };
        if labels.len() != field.points.len() || labels.iter().any(|&l| l >= names.len()) {
            return Err(Error::Config(format!(
                "{}: {} labels for {} points over {} names",
                self.source.display(),
                labels.len(),
                field.points.len(),
                names.len()
            )));
        }
        let mut used = vec![false; names.len()];
        labels.iter().for_each(|&l| used[l] = true);
        let index: Vec<usize> = used
            .iter()
            .scan(0, |k, &u| {
                let i = *k;
                *k += u as usize;
                Some(i)
            })
            .collect();
        let parts: Vec<String> = names
            .iter()
            .zip(&used)
            .filter(|(_, u)| **u)
            .map(|(n, _)| n.clone())
            .collect();
        let new_labels: Vec<usize> = labels.iter().map(|&l| index[l]).collect();
        // the geometry stays (a completed view's solid, a complete cloud's fill and thin sheets)
        let f = field.with_labels(new_labels, parts.len());
        let samples = (0..f.points.len())
            .map(|i| (f.points[i], f.normals[i], f.labels[i]))
            .collect();
        Ok(Object {
            parts,
            geometry: Geometry::Cloud(f),
            samples,
            ..self.clone()
        })
    }

    /// Exact signed distance (m, negative inside), closest point, normal and part.
    pub fn closest(&self, p: &V3) -> Closest {
        match &self.geometry {
            Geometry::Mesh { components, .. } => {
                let mut best: Option<Closest> = None;
                for c in components {
                    let q = c.closest(p);
                    if best.is_none_or(|b| q.distance < b.distance) {
                        best = Some(q);
                    }
                }
                best.unwrap_or(Closest {
                    distance: f64::INFINITY,
                    point: *p,
                    normal: V3::z(),
                    part: 0,
                })
            }
            Geometry::Cloud(c) => c.closest(p),
        }
    }

    /// Signed distance only.
    pub fn sdf(&self, p: &V3) -> f64 {
        self.closest(p).distance
    }

    /// Unsigned distance (m) from `p` to the surface of the parts with `mask[part] == true`.
    pub fn part_distance(&self, p: &V3, mask: &[bool]) -> f64 {
        let mut best = f64::INFINITY;
        match &self.geometry {
            Geometry::Mesh { patches, .. } => {
                for (i, pm) in patches.iter().enumerate() {
                    if let (true, Some(m)) = (mask.get(i).copied().unwrap_or(false), pm) {
                        best = best.min(m.unsigned(p).0);
                    }
                }
            }
            Geometry::Cloud(c) => {
                for (i, (t, _)) in c.part_trees.iter().enumerate() {
                    if mask.get(i).copied().unwrap_or(false) && !t.is_empty() {
                        best = best.min(t.nearest(p).1.sqrt());
                    }
                }
            }
        }
        best
    }

    /// Signed distance of the whole object and, in `out[p]`, the unsigned distance to each
    /// part's surface, from one pass where possible (part folders reuse the per-part query).
    pub fn distances(&self, p: &V3, out: &mut [f64]) -> f64 {
        match &self.geometry {
            Geometry::Mesh { components, patches } => {
                let one_part_each = components.len() == self.parts.len()
                    && components
                        .iter()
                        .enumerate()
                        .all(|(i, c)| c.face_part.iter().all(|&f| f == i));
                if one_part_each {
                    let mut best = f64::INFINITY;
                    for (i, c) in components.iter().enumerate() {
                        let q = c.closest(p);
                        out[i] = q.distance.abs();
                        best = best.min(q.distance);
                    }
                    best
                } else {
                    for (i, pm) in patches.iter().enumerate() {
                        out[i] = pm.as_ref().map(|m| m.unsigned(p).0).unwrap_or(f64::INFINITY);
                    }
                    self.sdf(p)
                }
            }
            Geometry::Cloud(c) => {
                for (i, (t, _)) in c.part_trees.iter().enumerate() {
                    out[i] = if t.is_empty() {
                        f64::INFINITY
                    } else {
                        t.nearest(p).1.sqrt()
                    };
                }
                c.closest(p).distance
            }
        }
    }

    /// Part id by name.
    pub fn part_index(&self, name: &str) -> Result<usize> {
        self.parts
            .iter()
            .position(|p| p == name)
            .ok_or_else(|| Error::UnknownPart {
                name: name.into(),
                known: self.parts.join(", "),
            })
    }

    /// True for point clouds.
    pub fn is_cloud(&self) -> bool {
        matches!(self.geometry, Geometry::Cloud(_))
    }

    /// Human-readable summary (size, parts, watertightness).
    pub fn info(&self) -> String {
        let ext = self.bbox.1 - self.bbox.0;
        let mut counts = vec![0usize; self.parts.len()];
        self.samples.iter().for_each(|s| counts[s.2] += 1);
        let total = self.samples.len().max(1) as f64;
        let parts: Vec<String> = self
            .parts
            .iter()
            .zip(&counts)
            .map(|(p, c)| format!("{p} ({:.0}% of surface)", 100.0 * *c as f64 / total))
            .collect();
        let mut s = format!(
            "object: {}\nsource: {}\nkind: {}\nsize: {:.1} x {:.1} x {:.1} mm (diagonal {:.1} mm)\nparts: {}\nwatertight: {}\n",
            self.name,
            self.source.display(),
            if self.is_cloud() { "point cloud" } else { "mesh" },
            ext.x * 1e3,
            ext.y * 1e3,
            ext.z * 1e3,
            ext.norm() * 1e3,
            parts.join(", "),
            if self.watertight { "yes" } else { "no" },
        );
        if let Some(v) = self.volume {
            s.push_str(&format!("volume: {:.1} cm3\n", v * 1e6));
        }
        for w in &self.warnings {
            s.push_str(&format!("warning: {w}\n"));
        }
        s
    }
}

/// Write a labelled point cloud of a mesh object: `points` samples by area (seeded), part
/// ids as `label`, and a `<stem>.parts.json` sidecar. With `view` (unit direction from the
/// object toward the camera), keep only samples whose normal faces the camera and that are
/// not hidden by the object (ray toward the camera is free): a one-view partial cloud.
pub fn sample_cloud(
    obj: &Object,
    out: &Path,
    points: usize,
    view: Option<V3>,
    normals: bool,
    seed: u64,
) -> Result<usize> {
    use rand::{RngExt, SeedableRng, rngs::StdRng};
    if obj.samples.is_empty() {
        return Err(Error::Geometry("object has no surface samples".into()));
    }
    let mut rng = StdRng::seed_from_u64(seed);
    let mut pts = Vec::new();
    let mut nrm = Vec::new();
    let mut lab = Vec::new();
    let mut tries = 0;
    while pts.len() < points && tries < points * 50 {
        tries += 1;
        let s = obj.samples[rng.random_range(0..obj.samples.len())];
        if let Some(v) = view {
            if s.1.dot(&v) <= 0.05 {
                continue;
            }
            // march toward the camera: occluded if any step is inside the object
            let hidden = (1..40).any(|k| obj.sdf(&(s.0 + v * (0.003 + 0.005 * k as f64))) < 0.0);
            if hidden {
                continue;
            }
        }
        pts.push(s.0);
        nrm.push(s.1);
        lab.push(s.2 as i64);
    }
    if pts.is_empty() {
        return Err(Error::Geometry("no surface point is visible from that view".into()));
    }
    write_labelled_cloud(&obj.parts, out, &pts, normals.then_some(&nrm[..]), &lab)?;
    Ok(pts.len())
}

/// Write a labelled cloud as ASCII PLY (x, y, z, optional normals, `label` = index into
/// `parts`) and its `<stem>.parts.json` sidecar naming the labels, both atomically.
pub fn write_labelled_cloud(
    parts: &[String],
    out: &Path,
    pts: &[V3],
    normals: Option<&[V3]>,
    labels: &[i64],
) -> Result<()> {
    match normals {
        Some(n) => io::write_cloud_ply(out, pts, n, labels)?,
        None => io::write_cloud_ply_no_normals(out, pts, labels)?,
    }
    let names: std::collections::BTreeMap<String, String> = parts
        .iter()
        .enumerate()
        .map(|(i, p)| (i.to_string(), p.clone()))
        .collect();
    let side = serde_json::json!({ "labels": names });
    crate::output::write_atomic(
        &sidecar_path(out, PARTS_SIDECAR),
        serde_json::to_string_pretty(&side).unwrap_or_default().as_bytes(),
    )
}
