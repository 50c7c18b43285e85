//! A robot hand from a kinematic tree — links with collision geometry, joints between them —
//! as URDF ([`super::urdf`]) and MJCF ([`super::mjcf`]) describe it; both readers fill a
//! [`Tree`] and [`build`] turns it into a [`HandModel`] whose contact candidates and collision
//! spheres follow the open hand's rules.
//!
//! ## Kinematics
//! A joint composes `T_child = T_parent · T_origin(xyz, R) · Rot(axis, q)`. Our model keeps
//! every joint frame at the identity rotation at rest, so each link's rest rotation `R⁰` (from
//! the root) is folded into the data: a revolute joint's axis becomes `R⁰_child · axis`, its
//! origin `R⁰_parent · xyz` (relative to the moving parent), and geometry given in a link's frame
//! is mapped by `R⁰_link` into its joint's frame. This is exact: the forward kinematics equal the
//! file's for every joint vector. Fixed joints merge the child into the parent.
//!
//! ## The arm above the palm
//! While the root (after merging fixed joints) has exactly one moving child joint — a forearm
//! and wrist joints above the palm, as Shadow's MJCF has — that joint is held at 0 (it must
//! lie within its limits), the root's geometry is dropped and its child becomes the root. The
//! hand's frame is then the file root's orientation at the palm body's origin.
//!
//! ## Geometry
//! One shape per collision element: on the root (palm) a box whose axes stay canonical is a
//! rounded box (corner radius 0.4 × its smallest half extent, at most 1 cm); every other box,
//! cylinder and mesh is the capsule along its longest principal axis — for a box the radius is
//! √(h₁ h₂) of the two other half extents, for a mesh the 90th percentile of the vertices'
//! distance to that axis; a sphere is a short capsule along its digit. Meshes marked `pooled`
//! (visual meshes of a link without collision elements, e.g. a CAD hand of many parts) are
//! pooled per moving joint: one capsule of all their vertices, and on the palm one rounded box
//! of their 2–98 % extents along the canonical axes. These are approximations of the robot's
//! real surfaces: `hand check` prints them.
//!
//! ## Overrides
//! A sidecar `<hand file>.dexgrasp.json` ([`Sidecar`]) may name the digits, set flexion senses
//! and open angles, skip links, and replace the contact and sphere rules.
//!
//! ## Digits
//! Each branch leaving the root is one digit. The thumb is the branch whose name says `thumb`,
//! else the one whose base lies farthest from its nearest other base; the others are index,
//! middle, ring, pinky along the line of their joints' centroids, from the end nearer the
//! thumb's centroid. A joint
//! is a flexion joint when one side of its range is at least twice the other (`hi ≥ 2|lo|`:
//! flexion is positive, `|lo| ≥ 2 max(hi, 0)`: negative); a digit's palmar direction is where
//! its flexion joints move its links at rest (in their flexion sense); the palm's is the mean of
//! the fingers', snapped to a canonical axis for a box palm. DoFs open at 0 clamped to their
//! limits, plus 15 % of the flexion-side limit for flexion joints.
use super::model::{DEFAULT_HAND_JSON, Finger, HandModel, MAX_LINK_SIZE, MIN_LINK_RADIUS};
use crate::error::{Error, Result};
use crate::math::{M3, V3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A collision shape in its link's frame.
#[derive(Debug, Clone)]
pub(crate) enum Geom {
    /// Half extents (m).
    Box(V3),
    /// Along the local z axis, centred; `length` is the full length (m).
    Cylinder {
        radius: f64,
        length: f64,
    },
    Sphere(f64),
    /// A mesh file (already found on disk), scaled per axis.
    Mesh {
        file: PathBuf,
        scale: V3,
    },
}

/// One collision element: `x_link = rot · x_geom + xyz`.
#[derive(Debug, Clone)]
pub(crate) struct Collision {
    pub rot: M3,
    pub xyz: V3,
    pub geom: Geom,
    /// Named in errors ("link 'x' collision", "geom 'g' of body 'b'").
    pub what: String,
    /// A visual mesh standing in for missing collision geometry: pooled per moving joint.
    pub pooled: bool,
}

/// A joint between two links: `T_child = T_parent · T(xyz, rot) · Rot(axis, q)`.
#[derive(Debug, Clone)]
pub(crate) struct TreeJoint {
    pub name: String,
    /// `false`: a fixed joint (axis and limits unused).
    pub moving: bool,
    pub parent: String,
    pub child: String,
    pub rot: M3,
    pub xyz: V3,
    pub axis: V3,
    pub limits: (f64, f64),
    /// Coupled to another joint: `(source joint, multiplier, offset)`, `q = m q_source + c`.
    pub mimic: Option<(String, f64, f64)>,
}

/// A kinematic tree read from a file.
#[derive(Debug, Clone, Default)]
pub(crate) struct Tree {
    pub name: String,
    /// Links in file order with their collision elements.
    pub links: Vec<(String, Vec<Collision>)>,
    /// Joints in file order.
    pub joints: Vec<TreeJoint>,
    /// What the hand frame is, for the hand JSON's `frame`.
    pub frame: String,
}

/// Optional overrides of the rules above, read from `<hand file>.dexgrasp.json` beside the
/// URDF / MJCF (e.g. `allegro_right_hand.urdf.dexgrasp.json`) when it exists; unknown keys are
/// errors. Every joint and link is named as in the hand file.
#[derive(Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Sidecar {
    /// Free text (read, not used).
    #[serde(default, rename = "doc")]
    _doc: Option<String>,
    /// Digit name (`thumb`, `index`, `middle`, `ring`, `pinky`) → any moving joint of its
    /// branch; when given, every branch leaving the palm must be named.
    #[serde(default)]
    digits: std::collections::BTreeMap<String, String>,
    /// Joint → its flexion sense: 1 (positive angles close the hand), −1, or 0 (not flexion).
    #[serde(default)]
    flexion: std::collections::BTreeMap<String, f64>,
    /// Joint → its open angle (rad), within its limits.
    #[serde(default)]
    open: std::collections::BTreeMap<String, f64>,
    /// Links whose geometry is ignored (e.g. a cable guide that is no surface to grasp with).
    #[serde(default)]
    skip_links: Vec<String>,
    /// The hand JSON's `contact_rule` / `sphere_rule` (`src/hand/model.rs`), replacing the open
    /// hand's.
    #[serde(default)]
    contact_rule: Option<serde_json::Value>,
    #[serde(default)]
    sphere_rule: Option<serde_json::Value>,
}

impl Sidecar {
    /// The sidecar of hand file `path`, if there is one: its path and contents.
    fn load(path: &Path) -> Result<Option<(PathBuf, Sidecar)>> {
        let mut name = path.as_os_str().to_owned();
        name.push(".dexgrasp.json");
        let p = PathBuf::from(name);
        if !p.exists() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
        let sc: Sidecar =
            serde_json::from_str(&text).map_err(|e| Error::malformed("hand sidecar", &p, e.to_string()))?;
        Ok(Some((p, sc)))
    }
}

/// Parse `s` as three finite numbers (a missing attribute gives `default`).
pub(crate) fn vec3(s: Option<&str>, default: V3, what: &str) -> std::result::Result<V3, String> {
    let Some(s) = s else { return Ok(default) };
    let v = numbers(s, what)?;
    if v.len() != 3 {
        return Err(format!("{what}: '{s}' is not three finite numbers"));
    }
    Ok(V3::new(v[0], v[1], v[2]))
}

/// Whitespace-separated finite numbers.
pub(crate) fn numbers(s: &str, what: &str) -> std::result::Result<Vec<f64>, String> {
    s.split_whitespace()
        .map(|x| {
            x.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{what}: '{x}' is not a finite number"))
        })
        .collect()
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

/// The capsule along the principal axis of `pts`: radius the 90th percentile of their distance
/// to the axis, reaching the extreme points along it.
fn capsule_of_points(pts: &[V3]) -> Out {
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

/// A rounded box from half extents (corner radius 0.4 × the smallest, at most 1 cm).
fn rounded_box(center: V3, half: V3) -> Out {
    let r = (0.4 * half.min()).min(0.01);
    Out::Box {
        center,
        half: half.add_scalar(-r).map(|x| x.max(0.0)),
        radius: r,
    }
}

/// A mesh file's vertices, mapped by `x ↦ center + rot · (scale ⊙ x)`.
fn mesh_points(
    file: &Path,
    scale: V3,
    rot: M3,
    center: V3,
    what: &str,
    bad: &dyn Fn(String) -> Error,
) -> Result<Vec<V3>> {
    let raw = match crate::object::io::read_object(file) {
        Ok(crate::object::io::RawObject::Mesh(m)) => m,
        Ok(_) => {
            return Err(bad(format!(
                "{what}: '{}' is a point cloud, not a mesh",
                file.display()
            )));
        }
        Err(e) => return Err(bad(format!("{what}: {e}"))),
    };
    let pts: Vec<V3> = raw
        .vertices
        .iter()
        .map(|v| center + rot * v.component_mul(&scale))
        .collect();
    if pts.len() < 4 {
        return Err(bad(format!(
            "{what}: mesh '{}' has fewer than 4 vertices",
            file.display()
        )));
    }
    Ok(pts)
}

/// The flexion sense of a joint from its limits: `+1` when `hi ≥ 2|lo|`, `−1` when
/// `|lo| ≥ 2 max(hi, 0)`, else 0 (a side-to-side joint).
pub(crate) fn flexion_sense((lo, hi): (f64, f64)) -> f64 {
    if hi > 0.0 && hi >= 2.0 * lo.abs() {
        1.0
    } else if lo < 0.0 && -lo >= 2.0 * hi.max(0.0) {
        -1.0
    } else {
        0.0
    }
}

/// Build the hand (see the module docs). `kind` names the format in errors ("URDF hand").
pub(crate) fn build(tree: &Tree, path: &Path, kind: &'static str) -> Result<HandModel> {
    let bad = |m: String| Error::malformed(kind, path, m);
    let links = &tree.links;
    let joints = &tree.joints;
    if links.is_empty() {
        return Err(bad("no links".into()));
    }
    let (sc_path, sc) = match Sidecar::load(path)? {
        Some((p, s)) => (Some(p), s),
        None => (None, Sidecar::default()),
    };
    let sc_bad = |m: String| Error::malformed("hand sidecar", sc_path.clone().unwrap_or_default(), m);
    for l in &sc.skip_links {
        if !links.iter().any(|(n, _)| n == l) {
            return Err(sc_bad(format!("skip_links: no link '{l}'")));
        }
    }
    let link_ix = |n: &str| links.iter().position(|(x, _)| x == n);
    for j in joints {
        for (tag, l) in [("parent", &j.parent), ("child", &j.child)] {
            if link_ix(l).is_none() {
                return Err(bad(format!("joint '{}': {tag} link '{l}' is not defined", j.name)));
            }
        }
        if j.parent == j.child {
            return Err(bad(format!(
                "joint '{}': link '{}' is its own parent",
                j.name, j.parent
            )));
        }
    }
    // the tree: one parent joint per link, one root, no cycle
    let mut parent_joint: HashMap<&str, usize> = HashMap::new();
    for (k, j) in joints.iter().enumerate() {
        if let Some(&o) = parent_joint.get(j.child.as_str()) {
            return Err(bad(format!(
                "link '{}' has two parent joints ('{}', '{}')",
                j.child, joints[o].name, j.name
            )));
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
            return Err(bad(format!(
                "no root link: the joints form a cycle (e.g. through joint '{}')",
                joints.first().map(|j| j.name.as_str()).unwrap_or("?")
            )));
        }
        many => {
            // a link with no joint at all, or a cycle elsewhere
            return Err(bad(format!(
                "{} links have no parent joint ({}): one root expected (a cycle, or a link not joined)",
                many.len(),
                many.join(", ")
            )));
        }
    };
    // breadth over the tree from the root, parents first; links never reached sit on a cycle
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
    struct Ours {
        name: String,
        parent: Option<usize>,
        pos: V3,
        axis: V3,
        limits: (f64, f64),
        mimic: Option<(String, f64, f64)>,
    }
    let mut ours = vec![Ours {
        name: root.clone(),
        parent: None,
        pos: V3::zeros(),
        axis: V3::zeros(),
        limits: (0.0, 0.0),
        mimic: None,
    }];
    // joints in file order as soon as their parent link is placed (parents first)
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
            let our = if !j.moving {
                pj
            } else {
                ours.push(Ours {
                    name: j.name.clone(),
                    parent: Some(pj),
                    pos,
                    axis: (rot * j.axis).normalize(),
                    limits: j.limits,
                    mimic: j.mimic.clone(),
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
                return Err(bad(format!("joint '{}': the tree has a cycle", j.name)));
            }
            order.push(j.child.clone());
        }
        if !progress {
            break;
        }
    }
    if let Some(j) = joints.iter().find(|j| !state.contains_key(&j.child)) {
        return Err(bad(format!(
            "joint '{}': link '{}' is on a cycle, not reached from the root '{root}'",
            j.name, j.child
        )));
    }
    // the arm above the palm: while the root has one moving child, hold it at 0 and descend
    // (our joints are parents-first, so the chain is 0, 1, 2, …)
    let mut held: Vec<String> = Vec::new();
    loop {
        let children: Vec<usize> = (1..ours.len()).filter(|&k| ours[k].parent == Some(0)).collect();
        if children.len() != 1 || ours.len() < 3 {
            break;
        }
        let c = children[0];
        let (lo, hi) = ours[c].limits;
        if !(lo..=hi).contains(&0.0) {
            return Err(bad(format!(
                "joint '{}' above the palm (the root's only moving child) is held at 0, outside its limits [{lo}, {hi}]",
                ours[c].name
            )));
        }
        held.push(ours[c].name.clone());
        // drop joint 0: joint c becomes the root; every index shifts down by one
        ours.remove(0);
        for o in ours.iter_mut() {
            o.parent = match o.parent {
                Some(0) | None => None,
                Some(p) => Some(p - 1),
            };
        }
        let mut keep = Vec::new();
        for ln in order {
            let s = state.get_mut(&ln).expect("placed");
            if s.our_joint == 0 {
                continue;
            }
            s.our_joint -= 1;
            keep.push(ln);
        }
        order = keep;
    }
    if ours.len() < 2 {
        return Err(bad("no moving joints".into()));
    }
    let root = ours[0].name.clone();
    let root_pos = ours[0].pos;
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
        return Err(bad(format!(
            "{} branches leave the root '{root}': a hand has 2 to 5 digits",
            bases.len()
        )));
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
    // the others along the line of their joints' centroids (the two farthest apart), from the
    // thumb's end (centroids, not bases: Shadow's little finger starts low on the palm)
    let centroid = |b: usize| {
        let ks: Vec<usize> = (0..ours.len()).filter(|&k| branch[k] == Some(b)).collect();
        ks.iter().map(|&k| ours[k].pos).sum::<V3>() / ks.len() as f64
    };
    let (mut ea, mut eb, mut far) = (bases[0], bases[0], -1.0);
    for &a in &bases {
        for &b in &bases {
            let d = (centroid(a) - centroid(b)).norm();
            if d > far {
                (ea, eb, far) = (a, b, d);
            }
        }
    }
    let u = centroid(eb) - centroid(ea);
    let proj = |x: usize| centroid(x).dot(&u);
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
    if !sc.digits.is_empty() {
        let all: Vec<usize> = std::iter::once(thumb).chain(bases.iter().copied()).collect();
        let mut named: HashMap<usize, Finger> = HashMap::new();
        for (dn, jn) in &sc.digits {
            let f = [
                Finger::Thumb,
                Finger::Index,
                Finger::Middle,
                Finger::Ring,
                Finger::Pinky,
            ]
            .into_iter()
            .find(|f| f.name() == dn)
            .ok_or_else(|| sc_bad(format!("digits: '{dn}' is not thumb, index, middle, ring or pinky")))?;
            let k = ours
                .iter()
                .position(|o| &o.name == jn)
                .filter(|&k| k > 0)
                .ok_or_else(|| sc_bad(format!("digits: '{jn}' is not a moving joint of the hand")))?;
            let b = branch[k].ok_or_else(|| sc_bad(format!("digits: joint '{jn}' is on no digit")))?;
            if named.insert(b, f).is_some() || named.values().filter(|&&x| x == f).count() > 1 {
                return Err(sc_bad(format!("digits: '{dn}' ('{jn}') names a digit or branch twice")));
            }
        }
        if let Some(b) = all.iter().find(|b| !named.contains_key(b)) {
            return Err(sc_bad(format!(
                "digits: the branch from joint '{}' is not named (name every digit, or none)",
                ours[*b].name
            )));
        }
        if !named.values().any(|&f| f == Finger::Thumb) {
            return Err(sc_bad("digits: no thumb".into()));
        }
        digit_of_base = named;
        let t = *digit_of_base
            .iter()
            .find(|(_, f)| **f == Finger::Thumb)
            .map(|(b, _)| b)
            .unwrap_or(&thumb);
        bases = all.into_iter().filter(|&b| b != t).collect();
        bases.sort_by_key(|b| digit_of_base[b] as usize);
    }
    let digit = |k: usize| branch[k].map(|b| digit_of_base[&b]).unwrap_or(Finger::Palm);
    // flexion senses and open angles, the sidecar's first
    for (jn, v) in sc.flexion.iter().chain(sc.open.iter()) {
        if !ours.iter().skip(1).any(|o| &o.name == jn) {
            return Err(sc_bad(format!("'{jn}' is not a moving joint of the hand")));
        }
        if sc.flexion.get(jn) == Some(v) && ![-1.0, 0.0, 1.0].contains(v) {
            return Err(sc_bad(format!("flexion of '{jn}': {v} is not 1, -1 or 0")));
        }
    }
    let sense = |k: usize| {
        sc.flexion
            .get(&ours[k].name)
            .copied()
            .unwrap_or_else(|| flexion_sense(ours[k].limits))
    };
    // shapes per our joint, in its frame; pooled meshes gathered per joint
    let mut shapes: Vec<(usize, Out)> = Vec::new();
    let mut pools: Vec<Vec<V3>> = vec![Vec::new(); ours.len()];
    for ln in &order {
        let st = &state[ln];
        let k = st.our_joint;
        if sc.skip_links.contains(ln) {
            continue;
        }
        let cols = &links[link_ix(ln).unwrap_or(0)].1;
        for c in cols {
            let rot = st.rot * c.rot;
            let center = st.pos + st.rot * c.xyz - ours[k].pos;
            let out = match &c.geom {
                Geom::Box(h) => {
                    let signed_perm = rot.iter().all(|x| x.abs() < 1e-6 || (x.abs() - 1.0).abs() < 1e-6);
                    if k == 0 && signed_perm {
                        rounded_box(center, rot.abs() * h)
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
                    let pts = mesh_points(file, *scale, rot, center, &c.what, &bad)?;
                    if c.pooled {
                        pools[k].extend(pts);
                        continue;
                    }
                    capsule_of_points(&pts)
                }
            };
            shapes.push((k, out));
        }
    }
    for (k, pts) in pools.iter_mut().enumerate() {
        if pts.len() < 4 {
            continue;
        }
        let out = if k == 0 {
            let q = |a: usize, f: f64| {
                let mut v: Vec<f64> = pts.iter().map(|p| p[a]).collect();
                v.sort_by(f64::total_cmp);
                v[((v.len() - 1) as f64 * f) as usize]
            };
            let lo = V3::new(q(0, 0.02), q(1, 0.02), q(2, 0.02));
            let hi = V3::new(q(0, 0.98), q(1, 0.98), q(2, 0.98));
            rounded_box((lo + hi) / 2.0, ((hi - lo) / 2.0).map(|x| x.max(MIN_LINK_RADIUS)))
        } else {
            capsule_of_points(pts)
        };
        shapes.push((k, out));
    }
    if !shapes.iter().any(|(k, _)| *k == 0) {
        return Err(bad(format!("the root '{root}' has no collision geometry (the palm)")));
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
                let sj = sense(j);
                if sj != 0.0 {
                    acc += ours[j].axis.cross(&(world - ours[j].pos)) * sj;
                }
                j = ours[j].parent.unwrap_or(0);
            }
        }
        if acc.norm() < 1e-9 {
            return Err(bad(format!(
                "digit {}: no flexion joint (one side of its range at least twice the other) to tell its palm side",
                f.name()
            )));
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
    let mut raw: serde_json::Value = serde_json::from_str(DEFAULT_HAND_JSON).map_err(|e| Error::Hand(e.to_string()))?;
    let arr = |x: V3| serde_json::json!([x.x, x.y, x.z]);
    let mut jj = Vec::new();
    for (k, o) in ours.iter().enumerate() {
        let dofs = if k == 0 {
            serde_json::json!([])
        } else {
            let (lo, hi) = o.limits;
            let open = match (sc.open.get(&o.name), sense(k)) {
                (Some(&v), _) => {
                    if !(lo..=hi).contains(&v) {
                        return Err(sc_bad(format!("open angle of '{}': {v} outside [{lo}, {hi}]", o.name)));
                    }
                    v
                }
                (None, s) if s > 0.0 => 0.0f64.clamp(lo, hi) + 0.15 * hi,
                (None, s) if s < 0.0 => 0.0f64.clamp(lo, hi) + 0.15 * lo,
                _ => 0.0f64.clamp(lo, hi),
            };
            let mut dof = serde_json::json!({"name": o.name, "axis": arr(o.axis), "limits": [lo, hi], "open": open.clamp(lo, hi)});
            if let Some((src, m, c)) = &o.mimic {
                if !ours.iter().skip(1).any(|x| &x.name == src) {
                    return Err(bad(format!(
                        "joint '{}' mimics '{src}', which is not a moving joint of the hand (fixed, held above the palm, or missing)",
                        o.name
                    )));
                }
                dof["mimic"] = serde_json::json!({"dof": src, "multiplier": m, "offset": c});
            }
            serde_json::json!([dof])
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
        let mut l = serde_json::json!({"joint": ours[*k].name, "finger": f.name(), "shape": shape, "palmar": arr(pal)});
        if let Some(t) = tip {
            l["tip"] = t;
        }
        ll.push((f != Finger::Palm || !matches!(s, Out::Box { .. }), l));
    }
    ll.sort_by_key(|(not_palm_box, _)| *not_palm_box);
    raw["name"] = tree.name.clone().into();
    raw["frame"] = if held.is_empty() {
        tree.frame.clone().into()
    } else {
        format!(
            "{} at the palm '{root}' ({:.4} {:.4} {:.4} m from it), with {} held at 0",
            tree.frame,
            root_pos.x,
            root_pos.y,
            root_pos.z,
            held.join(", ")
        )
        .into()
    };
    raw["licence"] = "the file's own (see its package)".into();
    if let Some(r) = &sc.contact_rule {
        raw["contact_rule"] = r.clone();
    }
    if let Some(r) = &sc.sphere_rule {
        raw["sphere_rule"] = r.clone();
    }
    raw["joints"] = serde_json::Value::Array(jj);
    raw["links"] = serde_json::Value::Array(ll.into_iter().map(|(_, l)| l).collect());
    if let Some(o) = raw.as_object_mut() {
        o.remove("side");
    }
    let mut hand = HandModel::from_json_str(&raw.to_string()).map_err(|e| match (e, &sc_path) {
        // a rule the sidecar replaced may be what is wrong: name both files
        (Error::Hand(m), Some(p)) => bad(format!("{m} (with the sidecar {})", p.display())),
        (Error::Hand(m), None) => bad(m),
        (other, _) => other,
    })?;
    hand.mano_layout = false;
    Ok(hand)
}
