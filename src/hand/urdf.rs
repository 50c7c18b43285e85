//! Robot hands from URDF: links, joints and collision geometry read into a kinematic
//! [`Tree`](super::tree::Tree), which [`super::tree`] turns into a [`HandModel`] (folding rest
//! rotations, the arm above the palm, shapes, digits: see there).
//!
//! URDF composes `T_child = T_parent · T_origin(xyz, rpy) · Rot(axis, q)`, `rpy` as
//! `Rz(yaw) Ry(pitch) Rx(roll)`. `fixed` joints merge the child into the parent; `continuous`
//! joints get limits ±π; `<mimic joint multiplier offset>` couples a joint to another
//! ([`Mimic`](super::model::Mimic)); `prismatic`, `floating` and `planar` joints are errors
//! naming the joint (not supported yet). Collision elements: `box`, `cylinder`, `sphere`, `capsule`,
//! `mesh` (STL / OBJ / PLY, `scale` honoured, `package://` paths found by the package's folder
//! name above the URDF). A URDF with no collision element at all (a CAD export, as ghand's LEAP
//! hand) uses its visual elements instead, their meshes pooled per moving joint.
use super::model::{HandModel, MAX_LINK_SIZE, MIN_LINK_RADIUS};
use super::tree::{Collision, Geom, Tree, TreeJoint, vec3};
use crate::error::{Error, Result};
use crate::math::{M3, V3};
use std::path::{Path, PathBuf};

fn bad(path: &Path, m: impl Into<String>) -> Error {
    Error::malformed("URDF hand", path, m)
}

fn rpy(r: V3) -> M3 {
    let (sr, cr) = r.x.sin_cos();
    let (sp, cp) = r.y.sin_cos();
    let (sy, cy) = r.z.sin_cos();
    let rx = M3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    let ry = M3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rz = M3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    rz * ry * rx
}

fn origin(n: roxmltree::Node, what: &str) -> std::result::Result<(M3, V3), String> {
    match n.children().find(|c| c.has_tag_name("origin")) {
        None => Ok((M3::identity(), V3::zeros())),
        Some(o) => Ok((
            rpy(vec3(o.attribute("rpy"), V3::zeros(), &format!("{what} origin rpy"))?),
            vec3(o.attribute("xyz"), V3::zeros(), &format!("{what} origin xyz"))?,
        )),
    }
}

fn num(n: roxmltree::Node, attr: &str, what: &str) -> std::result::Result<f64, String> {
    let s = n.attribute(attr).ok_or(format!("{what}: no '{attr}'"))?;
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or(format!("{what}: {attr} '{s}' is not a finite number"))
}

/// Find a mesh file named in a URDF: relative to the URDF's folder, `file://` absolute, or
/// `package://PKG/rest` under the nearest folder named PKG above the URDF.
fn resolve_mesh(urdf: &Path, file: &str) -> Option<PathBuf> {
    let dir = urdf.parent().unwrap_or(Path::new("."));
    if let Some(rest) = file.strip_prefix("package://") {
        let (pkg, rel) = rest.split_once('/')?;
        let mut d = Some(dir);
        while let Some(x) = d {
            if x.file_name().is_some_and(|n| n == pkg) {
                let p = x.join(rel);
                return p.exists().then_some(p);
            }
            let p = x.join(pkg).join(rel);
            if p.exists() {
                return Some(p);
            }
            d = x.parent();
        }
        return None;
    }
    let p = match file.strip_prefix("file://") {
        Some(abs) => PathBuf::from(abs),
        None => dir.join(file),
    };
    p.exists().then_some(p)
}

impl HandModel {
    /// A robot hand from a URDF file (see the module docs).
    pub fn load_urdf(path: &Path) -> Result<HandModel> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_urdf_str(&text, path)
    }

    /// Parse URDF text; `path` names the file in errors and locates meshes.
    pub fn from_urdf_str(text: &str, path: &Path) -> Result<HandModel> {
        let doc = roxmltree::Document::parse(text).map_err(|e| bad(path, format!("XML: {e}")))?;
        let robot = doc.root_element();
        if !robot.has_tag_name("robot") {
            return Err(bad(path, "the root element is not <robot>"));
        }
        let name = robot.attribute("name").unwrap_or("urdf-hand").to_string();
        // links and their collision elements (the visual ones when the file has none)
        let use_visuals = !robot
            .children()
            .filter(|c| c.has_tag_name("link"))
            .any(|l| l.children().any(|c| c.has_tag_name("collision")));
        let element = if use_visuals { "visual" } else { "collision" };
        let mut links: Vec<(String, Vec<Collision>)> = Vec::new();
        for l in robot.children().filter(|c| c.has_tag_name("link")) {
            let ln = l
                .attribute("name")
                .ok_or_else(|| bad(path, "a <link> without a name"))?
                .to_string();
            if links.iter().any(|(n, _)| *n == ln) {
                return Err(bad(path, format!("link '{ln}' is defined twice")));
            }
            let mut cols = Vec::new();
            for c in l.children().filter(|c| c.has_tag_name(element)) {
                let what = format!("link '{ln}' {element}");
                let (rot, xyz) = origin(c, &what).map_err(|m| bad(path, m))?;
                let g = c
                    .children()
                    .find(|x| x.has_tag_name("geometry"))
                    .and_then(|g| g.children().find(|x| x.is_element()))
                    .ok_or_else(|| bad(path, format!("{what}: no geometry")))?;
                let geom = match g.tag_name().name() {
                    "box" => {
                        let s = vec3(g.attribute("size"), V3::zeros(), &format!("{what} box size"))
                            .map_err(|m| bad(path, m))?;
                        if s.min() <= 0.0 || s.max() > 2.0 * MAX_LINK_SIZE {
                            return Err(bad(path, format!("{what}: box size {s:?} must be > 0 and ≤ 1 m")));
                        }
                        Geom::Box(s * 0.5)
                    }
                    "cylinder" => {
                        let radius = num(g, "radius", &what).map_err(|m| bad(path, m))?;
                        let length = num(g, "length", &what).map_err(|m| bad(path, m))?;
                        if !((MIN_LINK_RADIUS..=MAX_LINK_SIZE).contains(&radius)
                            && length > 0.0
                            && length <= 2.0 * MAX_LINK_SIZE)
                        {
                            return Err(bad(
                                path,
                                format!(
                                    "{what}: cylinder radius {radius} m, length {length} m out of range (radius ≥ {MIN_LINK_RADIUS} m)"
                                ),
                            ));
                        }
                        Geom::Cylinder { radius, length }
                    }
                    "sphere" => {
                        let r = num(g, "radius", &what).map_err(|m| bad(path, m))?;
                        if !(MIN_LINK_RADIUS..=MAX_LINK_SIZE).contains(&r) {
                            return Err(bad(
                                path,
                                format!("{what}: sphere radius {r} m must be {MIN_LINK_RADIUS} to {MAX_LINK_SIZE} m"),
                            ));
                        }
                        Geom::Sphere(r)
                    }
                    "capsule" => {
                        let radius = num(g, "radius", &what).map_err(|m| bad(path, m))?;
                        let length = num(g, "length", &what).map_err(|m| bad(path, m))?;
                        if !((MIN_LINK_RADIUS..=MAX_LINK_SIZE).contains(&radius)
                            && (0.0..=2.0 * MAX_LINK_SIZE).contains(&length))
                        {
                            return Err(bad(
                                path,
                                format!("{what}: capsule radius {radius} m, length {length} m out of range"),
                            ));
                        }
                        Geom::Cylinder {
                            radius,
                            length: length + 2.0 * radius,
                        }
                    }
                    "mesh" => {
                        let file = g
                            .attribute("filename")
                            .ok_or_else(|| bad(path, format!("{what}: mesh without a filename")))?;
                        let scale = vec3(g.attribute("scale"), V3::repeat(1.0), &format!("{what} mesh scale"))
                            .map_err(|m| bad(path, m))?;
                        let found = resolve_mesh(path, file)
                            .ok_or_else(|| bad(path, format!("{what}: mesh '{file}' not found")))?;
                        Geom::Mesh { file: found, scale }
                    }
                    other => {
                        return Err(bad(
                            path,
                            format!("{what}: geometry <{other}> is not box, cylinder, sphere, capsule or mesh"),
                        ));
                    }
                };
                let pooled = use_visuals && matches!(geom, Geom::Mesh { .. });
                cols.push(Collision {
                    rot,
                    xyz,
                    geom,
                    what,
                    pooled,
                });
            }
            links.push((ln, cols));
        }
        if links.is_empty() {
            return Err(bad(path, "no links"));
        }
        let link_ix = |n: &str| links.iter().position(|(x, _)| x == n);
        let mut joints = Vec::new();
        for j in robot.children().filter(|c| c.has_tag_name("joint")) {
            let jn = j
                .attribute("name")
                .ok_or_else(|| bad(path, "a <joint> without a name"))?
                .to_string();
            let what = format!("joint '{jn}'");
            let kind = j
                .attribute("type")
                .ok_or_else(|| bad(path, format!("{what}: no type")))?
                .to_string();
            let link_of = |tag: &str| -> Result<String> {
                let l = j
                    .children()
                    .find(|c| c.has_tag_name(tag))
                    .and_then(|c| c.attribute("link"))
                    .ok_or_else(|| bad(path, format!("{what}: no {tag} link")))?;
                if link_ix(l).is_none() {
                    return Err(bad(path, format!("{what}: {tag} link '{l}' is not defined")));
                }
                Ok(l.to_string())
            };
            let parent = link_of("parent")?;
            let child = link_of("child")?;
            let (rot, xyz) = origin(j, &what).map_err(|m| bad(path, m))?;
            let mimic = match j.children().find(|c| c.has_tag_name("mimic")) {
                None => None,
                Some(m) => {
                    let src = m
                        .attribute("joint")
                        .ok_or_else(|| bad(path, format!("{what}: <mimic> without a joint")))?;
                    let opt = |a: &str, d: f64| -> Result<f64> {
                        match m.attribute(a) {
                            None => Ok(d),
                            Some(_) => num(m, a, &format!("{what} mimic")).map_err(|e| bad(path, e)),
                        }
                    };
                    Some((src.to_string(), opt("multiplier", 1.0)?, opt("offset", 0.0)?))
                }
            };
            let axis = vec3(
                j.children()
                    .find(|c| c.has_tag_name("axis"))
                    .and_then(|a| a.attribute("xyz")),
                V3::x(),
                &format!("{what} axis"),
            )
            .map_err(|m| bad(path, m))?;
            let limits = match kind.as_str() {
                "fixed" => (0.0, 0.0),
                "continuous" => (-std::f64::consts::PI, std::f64::consts::PI),
                "revolute" => {
                    let l = j
                        .children()
                        .find(|c| c.has_tag_name("limit"))
                        .ok_or_else(|| bad(path, format!("{what}: revolute without <limit>")))?;
                    let lo = num(l, "lower", &what).map_err(|m| bad(path, m))?;
                    let hi = num(l, "upper", &what).map_err(|m| bad(path, m))?;
                    if lo > hi {
                        return Err(bad(path, format!("{what}: lower limit {lo} above upper {hi}")));
                    }
                    (lo, hi)
                }
                other => {
                    return Err(bad(
                        path,
                        format!("{what}: type '{other}' is not supported (revolute, continuous, fixed)"),
                    ));
                }
            };
            if kind != "fixed" && (axis.norm().is_nan() || axis.norm() <= 1e-9) {
                return Err(bad(path, format!("{what}: axis has zero length")));
            }
            joints.push(TreeJoint {
                name: jn,
                moving: kind != "fixed",
                parent,
                child,
                rot,
                xyz,
                axis,
                limits,
                mimic,
            });
        }
        let tree = Tree {
            name,
            links,
            joints,
            frame: "the URDF root link's frame".into(),
        };
        super::tree::build(&tree, path, "URDF hand")
    }
}
