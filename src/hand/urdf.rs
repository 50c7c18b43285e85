//! Robot hands from URDF: the kinematic tree, joint limits and collision geometry become a
//! [`HandModel`] whose contact candidates and collision spheres follow the open hand's rules.
//!
//! ## Kinematics
//! URDF composes `T_child = T_parent · T_origin(xyz, rpy) · Rot(axis, q)`. Our model keeps every
//! joint frame at the identity rotation at rest, so each URDF link's rest rotation `R⁰` (from the
//! root, `rpy` as `Rz(yaw) Ry(pitch) Rx(roll)`) is folded into the data: a revolute joint's axis
//! becomes `R⁰_child · axis`, its origin `R⁰_parent · xyz` (relative to the moving parent), and
//! geometry given in a link's frame is mapped by `R⁰_link` into its joint's frame. This is exact:
//! the forward kinematics equal URDF's for every joint vector. `fixed` joints merge the child
//! into the parent; `continuous` joints get limits ±π; `prismatic`, `floating`, `planar` and
//! `mimic` joints are errors naming the joint (not supported yet).
//!
//! ## Geometry
//! Collision elements, one shape each (visuals are ignored): on the root (palm) link a `box`
//! whose axes stay canonical is a rounded box (corner radius 0.4 × its smallest half extent);
//! every other box, `cylinder` and `mesh` (STL / OBJ / PLY, `scale` honoured, `package://` paths
//! found by the package's folder name above the URDF) is the capsule along its longest principal
//! axis — for a box the radius is √(h₁ h₂) of the two other half extents, for a mesh the 90th
//! percentile of the vertices' distance to that axis; a `sphere` is a short capsule along its
//! digit. These are approximations of the robot's real surfaces: `hand check` prints them.
//!
//! ## Digits
//! Each branch leaving the root is one digit. The thumb is the branch whose name says `thumb`,
//! else the one whose base lies farthest from its nearest other base; the others are index,
//! middle, ring, pinky along the line of their bases, from the end nearer the thumb. A digit's palmar direction is
//! where its flexion joints (limits with `upper > |lower|`) move its links at rest; the palm's is
//! the mean of the fingers', snapped to a canonical axis for a box palm. DoFs open at 0 clamped to
//! their limits, plus 15 % of the upper limit for flexion joints.
use super::model::{DEFAULT_HAND_JSON, Finger, HandModel, MAX_LINK_SIZE, MIN_LINK_RADIUS};
use crate::error::{Error, Result};
use crate::math::{M3, V3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

fn bad(path: &Path, m: impl Into<String>) -> Error {
    Error::malformed("URDF hand", path, m)
}

#[derive(Debug, Clone)]
enum Geom {
    Box(V3),
    Cylinder { radius: f64, length: f64 },
    Sphere(f64),
    Mesh { file: String, scale: V3 },
}

#[derive(Debug, Clone)]
struct Collision {
    rot: M3,
    xyz: V3,
    geom: Geom,
}

#[derive(Debug, Clone)]
struct UJoint {
    name: String,
    kind: String,
    parent: String,
    child: String,
    rot: M3,
    xyz: V3,
    axis: V3,
    limits: (f64, f64),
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

fn vec3(s: Option<&str>, default: V3, what: &str) -> std::result::Result<V3, String> {
    let Some(s) = s else { return Ok(default) };
    let v: Vec<f64> = s
        .split_whitespace()
        .map(|x| x.parse::<f64>().map_err(|_| format!("{what}: '{x}' is not a number")))
        .collect::<std::result::Result<_, _>>()?;
    if v.len() != 3 || v.iter().any(|x| !x.is_finite()) {
        return Err(format!("{what}: '{s}' is not three finite numbers"));
    }
    Ok(V3::new(v[0], v[1], v[2]))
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

/// One shape in our joint frame, as the hand JSON writes it.
enum Out {
    Capsule { a: V3, b: V3, radius: f64 },
    Box { center: V3, half: V3, radius: f64 },
}

fn capsule_between(c: V3, dir: V3, half_len: f64, radius: f64) -> Out {
    let r = radius.clamp(MIN_LINK_RADIUS, MAX_LINK_SIZE);
    let h = (half_len - r).max(1e-4);
    Out::Capsule {
        a: c - dir * h,
        b: c + dir * h,
        radius: r,
    }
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
        // links and their collision elements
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
            for c in l.children().filter(|c| c.has_tag_name("collision")) {
                let what = format!("link '{ln}' collision");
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
                        Geom::Mesh {
                            file: file.to_string(),
                            scale,
                        }
                    }
                    other => {
                        return Err(bad(
                            path,
                            format!("{what}: geometry <{other}> is not box, cylinder, sphere, capsule or mesh"),
                        ));
                    }
                };
                cols.push(Collision { rot, xyz, geom });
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
            if j.children().any(|c| c.has_tag_name("mimic")) {
                return Err(bad(
                    path,
                    format!("{what}: mimic (coupled) joints are not supported yet"),
                ));
            }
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
            if parent == child {
                return Err(bad(path, format!("{what}: link '{parent}' is its own parent")));
            }
            joints.push(UJoint {
                name: jn,
                kind,
                parent,
                child,
                rot,
                xyz,
                axis,
                limits,
            });
        }
        // the tree: one parent joint per link, one root, no cycle
        let mut parent_joint: HashMap<&str, usize> = HashMap::new();
        for (k, j) in joints.iter().enumerate() {
            if let Some(&o) = parent_joint.get(j.child.as_str()) {
                return Err(bad(
                    path,
                    format!(
                        "link '{}' has two parent joints ('{}', '{}')",
                        j.child, joints[o].name, j.name
                    ),
                ));
            }
            parent_joint.insert(j.child.as_str(), k);
        }
        let roots: Vec<&str> = links
            .iter()
            .map(|(n, _)| n.as_str())
            .filter(|n| !parent_joint.contains_key(n))
            .collect();
        let root = match roots.as_slice() {
            [r] => r.to_string(),
            [] => {
                return Err(bad(
                    path,
                    format!(
                        "no root link: the joints form a cycle (e.g. through joint '{}')",
                        joints[0].name
                    ),
                ));
            }
            many => {
                // a link with no joint at all, or a cycle elsewhere
                return Err(bad(
                    path,
                    format!(
                        "{} links have no parent joint ({}): one root expected (a cycle, or a link not joined)",
                        many.len(),
                        many.join(", ")
                    ),
                ));
            }
        };
        // depth-first from the root, parents first; links never reached sit on a cycle
        struct LinkState {
            rot: M3,
            pos: V3,
            our_joint: usize,
        }
        let mut state: HashMap<String, LinkState> = HashMap::new();
        state.insert(
            root.clone(),
            LinkState {
                rot: M3::identity(),
                pos: V3::zeros(),
                our_joint: 0,
            },
        );
        // our joints: (name, parent, rest position, axis, limits, digit root urdf joint)
        struct Ours {
            name: String,
            parent: Option<usize>,
            pos: V3,
            axis: V3,
            limits: (f64, f64),
        }
        let mut ours = vec![Ours {
            name: root.clone(),
            parent: None,
            pos: V3::zeros(),
            axis: V3::zeros(),
            limits: (0.0, 0.0),
        }];
        // joints in document order as soon as their parent link is placed (parents first)
        let mut order: Vec<String> = vec![root.clone()];
        let mut done = vec![false; joints.len()];
        loop {
            let mut progress = false;
            for (k, j) in joints.iter().enumerate() {
                if done[k] || !state.contains_key(&j.parent) {
                    continue;
                }
                done[k] = true;
                progress = true;
                let (prot, ppos, pj) = {
                    let s = &state[&j.parent];
                    (s.rot, s.pos, s.our_joint)
                };
                let rot = prot * j.rot;
                let pos = ppos + prot * j.xyz;
                let our = if j.kind == "fixed" {
                    pj
                } else {
                    ours.push(Ours {
                        name: j.name.clone(),
                        parent: Some(pj),
                        pos,
                        axis: (rot * j.axis).normalize(),
                        limits: j.limits,
                    });
                    ours.len() - 1
                };
                if state
                    .insert(
                        j.child.clone(),
                        LinkState {
                            rot,
                            pos,
                            our_joint: our,
                        },
                    )
                    .is_some()
                {
                    return Err(bad(path, format!("joint '{}': the tree has a cycle", j.name)));
                }
                order.push(j.child.clone());
            }
            if !progress {
                break;
            }
        }
        if let Some(j) = joints.iter().find(|j| !state.contains_key(&j.child)) {
            return Err(bad(
                path,
                format!(
                    "joint '{}': link '{}' is on a cycle, not reached from the root '{root}'",
                    j.name, j.child
                ),
            ));
        }
        if ours.len() < 2 {
            return Err(bad(path, "no moving joints"));
        }
        // our joints are in depth-first order already (a parent is pushed before its children)
        // digits: the branch each joint belongs to (the first joint below the root)
        let branch: Vec<Option<usize>> = (0..ours.len())
            .map(|mut k| {
                if k == 0 {
                    return None;
                }
                while let Some(p) = ours[k].parent {
                    if p == 0 {
                        return Some(k);
                    }
                    k = p;
                }
                None
            })
            .collect();
        let mut bases: Vec<usize> = (1..ours.len()).filter(|&k| ours[k].parent == Some(0)).collect();
        if bases.len() < 2 || bases.len() > 5 {
            return Err(bad(
                path,
                format!(
                    "{} branches leave the root link '{root}': a hand has 2 to 5 digits",
                    bases.len()
                ),
            ));
        }
        // the thumb: its base lies farthest from its nearest other base (or its name says so)
        let nearest = |b: usize| {
            bases
                .iter()
                .filter(|&&o| o != b)
                .map(|&o| (ours[o].pos - ours[b].pos).norm())
                .fold(f64::INFINITY, f64::min)
        };
        let thumb = bases
            .iter()
            .copied()
            .find(|&b| {
                (b..ours.len())
                    .filter(|&k| branch[k] == Some(b))
                    .any(|k| ours[k].name.to_lowercase().contains("thumb"))
            })
            .unwrap_or_else(|| {
                *bases
                    .iter()
                    .max_by(|&&a, &&b| nearest(a).total_cmp(&nearest(b)))
                    .unwrap_or(&bases[0])
            });
        bases.retain(|&b| b != thumb);
        // the others along their line (the two bases farthest apart), from the thumb's end
        let (mut ea, mut eb, mut far) = (bases[0], bases[0], -1.0);
        for &a in &bases {
            for &b in &bases {
                let d = (ours[a].pos - ours[b].pos).norm();
                if d > far {
                    (ea, eb, far) = (a, b, d);
                }
            }
        }
        let u = ours[eb].pos - ours[ea].pos;
        let proj = |x: usize| ours[x].pos.dot(&u);
        let sign = if (proj(thumb) - proj(ea)).abs() <= (proj(thumb) - proj(eb)).abs() {
            1.0
        } else {
            -1.0
        };
        bases.sort_by(|&a, &b| (sign * proj(a)).total_cmp(&(sign * proj(b))));
        let mut digit_of_base: HashMap<usize, Finger> = HashMap::new();
        digit_of_base.insert(thumb, Finger::Thumb);
        for (i, &b) in bases.iter().enumerate() {
            digit_of_base.insert(b, [Finger::Index, Finger::Middle, Finger::Ring, Finger::Pinky][i]);
        }
        let digit = |k: usize| branch[k].map(|b| digit_of_base[&b]).unwrap_or(Finger::Palm);
        // shapes per our joint, in its frame
        let mut shapes: Vec<(usize, Out)> = Vec::new();
        for ln in &order {
            let st = &state[ln];
            let k = st.our_joint;
            let cols = &links[link_ix(ln).unwrap_or(0)].1;
            for c in cols {
                let rot = st.rot * c.rot;
                let center = st.pos + st.rot * c.xyz - ours[k].pos;
                let what = format!("link '{ln}' collision");
                let out = match &c.geom {
                    Geom::Box(h) => {
                        let signed_perm = rot.iter().all(|x| x.abs() < 1e-6 || (x.abs() - 1.0).abs() < 1e-6);
                        if k == 0 && signed_perm {
                            let half = rot.abs() * h;
                            let r = (0.4 * half.min()).min(0.01);
                            Out::Box {
                                center,
                                half: half.add_scalar(-r).map(|x| x.max(0.0)),
                                radius: r,
                            }
                        } else {
                            let i = h.imax();
                            let others: Vec<f64> = (0..3).filter(|&a| a != i).map(|a| h[a]).collect();
                            capsule_between(center, rot.column(i).into_owned(), h[i], (others[0] * others[1]).sqrt())
                        }
                    }
                    Geom::Cylinder { radius, length } => {
                        capsule_between(center, rot.column(2).into_owned(), length / 2.0, *radius)
                    }
                    Geom::Sphere(r) => {
                        // along the digit: from its joint toward the sphere
                        let d = if center.norm() > 1e-9 {
                            center.normalize()
                        } else {
                            V3::z()
                        };
                        capsule_between(center, d, *r + 1e-4, *r)
                    }
                    Geom::Mesh { file, scale } => {
                        let mp = resolve_mesh(path, file)
                            .ok_or_else(|| bad(path, format!("{what}: mesh '{file}' not found")))?;
                        let raw = match crate::object::io::read_object(&mp) {
                            Ok(crate::object::io::RawObject::Mesh(m)) => m,
                            Ok(_) => {
                                return Err(bad(
                                    path,
                                    format!("{what}: '{}' is a point cloud, not a mesh", mp.display()),
                                ));
                            }
                            Err(e) => return Err(bad(path, format!("{what}: {e}"))),
                        };
                        let pts: Vec<V3> = raw
                            .vertices
                            .iter()
                            .map(|v| center + rot * v.component_mul(scale))
                            .collect();
                        if pts.len() < 4 {
                            return Err(bad(
                                path,
                                format!("{what}: mesh '{}' has fewer than 4 vertices", mp.display()),
                            ));
                        }
                        let mean = pts.iter().sum::<V3>() / pts.len() as f64;
                        let cov = pts
                            .iter()
                            .fold(M3::zeros(), |a, p| a + (p - mean) * (p - mean).transpose());
                        let eig = cov.symmetric_eigen();
                        let dir = eig.eigenvectors.column(eig.eigenvalues.imax()).into_owned().normalize();
                        let s: Vec<f64> = pts.iter().map(|p| (p - mean).dot(&dir)).collect();
                        let (lo, hi) = s
                            .iter()
                            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
                        let mut d: Vec<f64> = pts
                            .iter()
                            .zip(&s)
                            .map(|(p, si)| (p - mean - dir * *si).norm())
                            .collect();
                        d.sort_by(f64::total_cmp);
                        let r = d[(d.len() - 1) * 9 / 10];
                        capsule_between(mean + dir * ((lo + hi) / 2.0), dir, (hi - lo) / 2.0 + r, r)
                    }
                };
                shapes.push((k, out));
            }
        }
        if !shapes.iter().any(|(k, _)| *k == 0) {
            return Err(bad(
                path,
                format!("the root link '{root}' has no collision geometry (the palm)"),
            ));
        }
        // palmar direction per digit: where its flexion joints move its shapes at rest
        let digits: Vec<Finger> = std::iter::once(Finger::Thumb)
            .chain(bases.iter().map(|&b| digit_of_base[&b]))
            .collect();
        let mut palmar: HashMap<Finger, V3> = HashMap::new();
        for &f in &digits {
            let mut acc = V3::zeros();
            for (k, s) in &shapes {
                if digit(*k) != f {
                    continue;
                }
                let c = match s {
                    Out::Capsule { a, b, .. } => (a + b) * 0.5,
                    Out::Box { center, .. } => *center,
                };
                let world = ours[*k].pos + c;
                // every flexion joint from this shape's joint up to the digit's base
                let mut j = *k;
                while j != 0 {
                    let (lo, hi) = ours[j].limits;
                    if hi > lo.abs() {
                        acc += ours[j].axis.cross(&(world - ours[j].pos));
                    }
                    j = ours[j].parent.unwrap_or(0);
                }
            }
            if acc.norm() < 1e-9 {
                return Err(bad(
                    path,
                    format!(
                        "digit {}: no flexion joint (upper limit > |lower|) to tell its palm side",
                        f.name()
                    ),
                ));
            }
            palmar.insert(f, acc.normalize());
        }
        let fingers: Vec<V3> = digits
            .iter()
            .filter(|&&f| f != Finger::Thumb)
            .map(|f| palmar[f])
            .collect();
        let palm_dir = (fingers.iter().sum::<V3>()).normalize();
        // the hand JSON, then the shared builder (validation, contact and sphere rules)
        let mut raw: serde_json::Value =
            serde_json::from_str(DEFAULT_HAND_JSON).map_err(|e| Error::Hand(e.to_string()))?;
        let arr = |x: V3| serde_json::json!([x.x, x.y, x.z]);
        let mut jj = Vec::new();
        for (k, o) in ours.iter().enumerate() {
            let dofs = if k == 0 {
                serde_json::json!([])
            } else {
                let (lo, hi) = o.limits;
                let flex = hi > lo.abs();
                let open = 0.0f64.clamp(lo, hi) + if flex { 0.15 * hi } else { 0.0 };
                serde_json::json!([{"name": o.name, "axis": arr(o.axis), "limits": [lo, hi], "open": open.clamp(lo, hi)}])
            };
            let origin = match o.parent {
                None => V3::zeros(),
                Some(p) => o.pos - ours[p].pos,
            };
            jj.push(serde_json::json!({
                "name": o.name,
                "parent": o.parent.map(|p| ours[p].name.clone()),
                "origin": arr(origin),
                "dofs": dofs,
            }));
        }
        // the tip: the farthest point of each digit's last shape from the digit's base
        let mut tip_shape: HashMap<Finger, (usize, f64, V3)> = HashMap::new();
        for (i, (k, s)) in shapes.iter().enumerate() {
            let f = digit(*k);
            if f == Finger::Palm {
                continue;
            }
            if let Out::Capsule { a, b, radius } = s {
                let base = ours[branch[*k].unwrap_or(*k)].pos;
                let (pa, pb) = (ours[*k].pos + a, ours[*k].pos + b);
                let (end, other) = if (pb - base).norm() >= (pa - base).norm() {
                    (pb, pa)
                } else {
                    (pa, pb)
                };
                let dir = (end - other)
                    .try_normalize(1e-12)
                    .unwrap_or_else(|| (end - base).normalize());
                let tip = end + dir * *radius;
                let reach = (tip - base).norm();
                if tip_shape.get(&f).is_none_or(|t| reach > t.1) {
                    tip_shape.insert(f, (i, reach, tip - ours[*k].pos));
                }
            }
        }
        let mut ll = Vec::new();
        for (i, (k, s)) in shapes.iter().enumerate() {
            let f = digit(*k);
            let (shape, pal) = match s {
                Out::Capsule { a, b, radius } => {
                    let p = if f == Finger::Palm { palm_dir } else { palmar[&f] };
                    let d = (b - a).normalize();
                    let pp = p - d * d.dot(&p);
                    let pp = if pp.norm() > 1e-6 { pp.normalize() } else { p };
                    (
                        serde_json::json!({"capsule": {"a": arr(*a), "b": arr(*b), "radius": radius}}),
                        pp,
                    )
                }
                Out::Box { center, half, radius } => {
                    let ax = palm_dir.iamax();
                    let mut p = V3::zeros();
                    p[ax] = palm_dir[ax].signum();
                    (
                        serde_json::json!({"rounded_box": {"center": arr(*center), "half_extents": arr(*half), "radius": radius}}),
                        p,
                    )
                }
            };
            let tip = tip_shape.get(&f).filter(|t| t.0 == i).map(|t| arr(t.2));
            // the palm link first: the model's palm frame is its first palm link
            let mut l =
                serde_json::json!({"joint": ours[*k].name, "finger": f.name(), "shape": shape, "palmar": arr(pal)});
            if let Some(t) = tip {
                l["tip"] = t;
            }
            ll.push((f != Finger::Palm || !matches!(s, Out::Box { .. }), l));
        }
        ll.sort_by_key(|(not_palm_box, _)| *not_palm_box);
        raw["name"] = name.into();
        raw["frame"] = "the URDF root link's frame".into();
        raw["licence"] = "the URDF's own (see its package)".into();
        raw["joints"] = serde_json::Value::Array(jj);
        raw["links"] = serde_json::Value::Array(ll.into_iter().map(|(_, l)| l).collect());
        if let Some(o) = raw.as_object_mut() {
            o.remove("side");
        }
        HandModel::from_json_str(&raw.to_string()).map_err(|e| match e {
            Error::Hand(m) => bad(path, m),
            other => other,
        })
    }
}
