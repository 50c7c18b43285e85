//! Robot hands from MuJoCo's MJCF: bodies, hinge joints and collision geoms read into a
//! kinematic [`Tree`](super::tree::Tree), which [`super::tree`] turns into a [`HandModel`]
//! (folding rest rotations, holding the arm above the palm, shapes, digits: see there).
//!
//! ## What is read
//! - `<include file>` anywhere (relative to the main file's folder, else the including file's),
//!   `<compiler angle eulerseq meshdir assetdir autolimits>` (MuJoCo's defaults: degrees,
//!   `xyz`, auto limits), `<default>` classes with `class` / `childclass` inheritance,
//!   `<asset><mesh name file scale>`.
//! - The hand is the top-level `<worldbody>` body whose subtree has the most hinge joints; its
//!   own placement in the world is dropped (the hand frame is that body's frame).
//! - A body's frame: `pos` and one of `quat` (w x y z), `axisangle`, `euler` (with `eulerseq`:
//!   lower case rotates with the frame, upper case about fixed axes), `xyaxes`, `zaxis`.
//! - `hinge` joints with `axis`, `pos` (a pivot off the body origin is exact: the body is
//!   `T(pos, R) · T(p) Rot(axis, q) T(−p)`), `range`, `limited` (unlimited: ±π); several joints
//!   in one body compose in order. A `free` joint (a floating base) is ignored; `slide` and
//!   `ball` joints are errors naming the joint. `<equality><joint joint1 joint2 polycoef>`
//!   couples joint1 to joint2 (`q₁ = c₀ + c₁ q₂`; [`Mimic`](super::model::Mimic)).
//!   Fixed tendons (Shadow's J1–J0 tendon) act on actuation, not kinematics: the joints stay
//!   independent DoFs, as DexGraspNet's Shadow has them.
//! - Collision geoms: those with `contype` or `conaffinity` non-zero; `sphere`, `capsule`,
//!   `cylinder` (`size` or `fromto`), `box`, `ellipsoid` (as a box of its radii), `mesh` (the
//!   asset's file and scale, placed by the geom's `pos` / orientation, which is where MuJoCo puts
//!   it). Geoms no larger than 1 mm (half size) are markers and skipped; a size ≤ 0 is an error.
use super::model::{HandModel, MAX_LINK_SIZE, MIN_LINK_RADIUS};
use super::tree::{Collision, Geom, Tree, TreeJoint, numbers, vec3};
use crate::error::{Error, Result};
use crate::math::{M3, V3, exp_so3, rotation_between};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

fn bad(path: &Path, m: impl Into<String>) -> Error {
    Error::malformed("MJCF hand", path, m)
}

/// An XML element with includes expanded.
#[derive(Debug, Clone)]
struct El {
    tag: String,
    attrs: Vec<(String, String)>,
    children: Vec<El>,
}

impl El {
    fn attr(&self, k: &str) -> Option<&str> {
        self.attrs.iter().find(|(a, _)| a == k).map(|(_, v)| v.as_str())
    }
    fn kids<'a>(&'a self, tag: &'a str) -> impl Iterator<Item = &'a El> + 'a {
        self.children.iter().filter(move |c| c.tag == tag)
    }
}

/// Read an MJCF file into elements, `<include>` spliced in place (at most 16 deep).
fn read_el(main: &Path, file: &Path, depth: usize) -> Result<El> {
    if depth > 16 {
        return Err(bad(
            main,
            format!("includes nest deeper than 16 at '{}'", file.display()),
        ));
    }
    let text = std::fs::read_to_string(file).map_err(|e| Error::io(file, e))?;
    let doc = roxmltree::Document::parse(&text).map_err(|e| bad(file, format!("XML: {e}")))?;
    let root = doc.root_element();
    if !root.has_tag_name("mujoco") {
        return Err(bad(file, "the root element is not <mujoco>"));
    }
    convert(main, file, root, depth)
}

fn convert(main: &Path, file: &Path, n: roxmltree::Node, depth: usize) -> Result<El> {
    let mut children = Vec::new();
    for c in n.children().filter(|c| c.is_element()) {
        if c.has_tag_name("include") {
            let f = c
                .attribute("file")
                .ok_or_else(|| bad(file, "<include> without a file"))?;
            let main_dir = main.parent().unwrap_or(Path::new("."));
            let here = file.parent().unwrap_or(Path::new("."));
            let p = [main_dir.join(f), here.join(f)]
                .into_iter()
                .find(|p| p.exists())
                .ok_or_else(|| bad(file, format!("<include file='{f}'>: file not found")))?;
            let inc = read_el(main, &p, depth + 1)?;
            children.extend(inc.children);
        } else {
            children.push(convert(main, file, c, depth)?);
        }
    }
    Ok(El {
        tag: n.tag_name().name().to_string(),
        attrs: n
            .attributes()
            .map(|a| (a.name().to_string(), a.value().to_string()))
            .collect(),
        children,
    })
}

/// `<default>` classes: per class its parent and its element attributes by tag.
struct Defaults {
    parent: HashMap<String, Option<String>>,
    attrs: HashMap<(String, String), Vec<(String, String)>>,
}

impl Defaults {
    fn collect(&mut self, d: &El, parent: Option<&str>, path: &Path) -> Result<()> {
        let class = d.attr("class").unwrap_or("main").to_string();
        if class != "main" && self.parent.contains_key(&class) {
            return Err(bad(path, format!("default class '{class}' is defined twice")));
        }
        self.parent
            .entry(class.clone())
            .or_insert(parent.map(str::to_string).filter(|p| *p != class));
        for c in &d.children {
            if c.tag == "default" {
                self.collect(c, Some(&class), path)?;
            } else {
                self.attrs
                    .entry((class.clone(), c.tag.clone()))
                    .or_default()
                    .extend(c.attrs.iter().cloned());
            }
        }
        Ok(())
    }

    /// Attribute `k` of element `e` (tag `e.tag`) in class context `class`: its own, else the
    /// class chain's up to `main`.
    fn get<'a>(&'a self, e: &'a El, class: &str, k: &str) -> Option<&'a str> {
        if let Some(v) = e.attr(k) {
            return Some(v);
        }
        let mut c = Some(e.attr("class").unwrap_or(class).to_string());
        let mut guard = 0;
        while let Some(cl) = c {
            if let Some(a) = self.attrs.get(&(cl.clone(), e.tag.clone())) {
                // the last definition wins within one class
                if let Some((_, v)) = a.iter().rev().find(|(n, _)| n == k) {
                    return Some(v);
                }
            }
            guard += 1;
            c = if guard > 64 {
                None
            } else {
                self.parent
                    .get(&cl)
                    .cloned()
                    .flatten()
                    .or_else(|| (cl != "main").then(|| "main".to_string()))
            };
        }
        None
    }
}

struct Compiler {
    degrees: bool,
    eulerseq: Vec<(usize, bool)>,
    meshdir: PathBuf,
    autolimits: bool,
}

/// Rotation from the orientation attributes of `e` (identity when none is given).
fn orientation(e: &El, defs: &Defaults, class: &str, cc: &Compiler, what: &str) -> std::result::Result<M3, String> {
    let unit = if cc.degrees { std::f64::consts::PI / 180.0 } else { 1.0 };
    let get = |k: &str| defs.get(e, class, k);
    if let Some(q) = get("quat") {
        let v = numbers(q, &format!("{what} quat"))?;
        if v.len() != 4 {
            return Err(format!("{what}: quat '{q}' is not four numbers"));
        }
        let uq = nalgebra::Quaternion::new(v[0], v[1], v[2], v[3]);
        if uq.norm() < 1e-12 {
            return Err(format!("{what}: quat '{q}' is zero"));
        }
        return Ok(nalgebra::UnitQuaternion::from_quaternion(uq)
            .to_rotation_matrix()
            .into_inner());
    }
    if let Some(a) = get("axisangle") {
        let v = numbers(a, &format!("{what} axisangle"))?;
        let ax = V3::new(
            v.first().copied().unwrap_or(0.0),
            v.get(1).copied().unwrap_or(0.0),
            v.get(2).copied().unwrap_or(0.0),
        );
        if v.len() != 4 || ax.norm() < 1e-12 {
            return Err(format!("{what}: axisangle '{a}' is not a non-zero axis and an angle"));
        }
        return Ok(exp_so3(&(ax.normalize() * v[3] * unit)));
    }
    if let Some(s) = get("euler") {
        let v = vec3(Some(s), V3::zeros(), &format!("{what} euler"))?;
        let mut r = M3::identity();
        for (i, &(ax, intrinsic)) in cc.eulerseq.iter().enumerate() {
            let rot = exp_so3(&(V3::ith(ax, 1.0) * v[i] * unit));
            r = if intrinsic { r * rot } else { rot * r };
        }
        return Ok(r);
    }
    if let Some(s) = get("xyaxes") {
        let v = numbers(s, &format!("{what} xyaxes"))?;
        if v.len() != 6 {
            return Err(format!("{what}: xyaxes '{s}' is not six numbers"));
        }
        let x = V3::new(v[0], v[1], v[2]);
        let y = V3::new(v[3], v[4], v[5]);
        let x = x.try_normalize(1e-12).ok_or(format!("{what}: xyaxes x is zero"))?;
        let y = (y - x * x.dot(&y))
            .try_normalize(1e-12)
            .ok_or(format!("{what}: xyaxes y is parallel to x"))?;
        return Ok(M3::from_columns(&[x, y, x.cross(&y)]));
    }
    if let Some(s) = get("zaxis") {
        let z = vec3(Some(s), V3::z(), &format!("{what} zaxis"))?
            .try_normalize(1e-12)
            .ok_or(format!("{what}: zaxis is zero"))?;
        return Ok(rotation_between(&V3::z(), &z));
    }
    Ok(M3::identity())
}

impl HandModel {
    /// A robot hand from an MJCF file (see the module docs).
    pub fn load_mjcf(path: &Path) -> Result<HandModel> {
        let root = read_el(path, path, 0)?;
        let tree = mjcf_tree(&root, path)?;
        super::tree::build(&tree, path, "MJCF hand")
    }
}

fn mjcf_tree(root: &El, path: &Path) -> Result<Tree> {
    let b = |m: String| bad(path, m);
    // compiler
    let mut degrees = true;
    let mut eulerseq = "xyz".to_string();
    let mut meshdir: Option<String> = None;
    let mut assetdir: Option<String> = None;
    let mut autolimits = true;
    for c in root.kids("compiler") {
        if let Some(a) = c.attr("angle") {
            degrees = match a {
                "degree" => true,
                "radian" => false,
                o => return Err(b(format!("<compiler angle='{o}'>: degree or radian"))),
            };
        }
        if let Some(s) = c.attr("eulerseq") {
            eulerseq = s.to_string();
        }
        if let Some(s) = c.attr("meshdir") {
            meshdir = Some(s.to_string());
        }
        if let Some(s) = c.attr("assetdir") {
            assetdir = Some(s.to_string());
        }
        if let Some(s) = c.attr("autolimits") {
            autolimits = s == "true";
        }
        if c.attr("coordinate").is_some_and(|v| v != "local") {
            return Err(b(
                "<compiler coordinate='global'> is not supported (MuJoCo removed it)".into()
            ));
        }
    }
    let seq: Vec<(usize, bool)> = eulerseq
        .chars()
        .map(|ch| match ch {
            'x' => Some((0, true)),
            'y' => Some((1, true)),
            'z' => Some((2, true)),
            'X' => Some((0, false)),
            'Y' => Some((1, false)),
            'Z' => Some((2, false)),
            _ => None,
        })
        .collect::<Option<Vec<_>>>()
        .filter(|v| v.len() == 3)
        .ok_or_else(|| b(format!("<compiler eulerseq='{eulerseq}'>: three of x y z X Y Z")))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let cc = Compiler {
        degrees,
        eulerseq: seq,
        meshdir: dir.join(meshdir.or(assetdir).unwrap_or_default()),
        autolimits,
    };
    // defaults
    let mut defs = Defaults {
        parent: HashMap::new(),
        attrs: HashMap::new(),
    };
    defs.parent.insert("main".into(), None);
    for d in root.kids("default") {
        defs.collect(d, None, path)?;
    }
    // mesh assets
    let mut meshes: HashMap<String, (PathBuf, V3)> = HashMap::new();
    for a in root.kids("asset") {
        for m in a.kids("mesh") {
            let file = defs
                .get(m, "main", "file")
                .ok_or_else(|| b("an asset <mesh> without a file (inline vertices are not supported)".into()))?;
            let name = m.attr("name").map(str::to_string).unwrap_or_else(|| {
                Path::new(file)
                    .file_stem()
                    .map(|s| s.to_string_lossy().to_string())
                    .unwrap_or_default()
            });
            let scale = vec3(
                defs.get(m, "main", "scale"),
                V3::repeat(1.0),
                &format!("mesh '{name}' scale"),
            )
            .map_err(&b)?;
            meshes.insert(name, (cc.meshdir.join(file), scale));
        }
    }
    let world = root
        .kids("worldbody")
        .next()
        .ok_or_else(|| b("no <worldbody>".into()))?;
    // the hand: the top-level body with the most hinge joints below it
    fn hinges(e: &El, defs: &Defaults, class: &str) -> usize {
        let class = e.attr("childclass").unwrap_or(class);
        e.kids("joint")
            .filter(|j| defs.get(j, class, "type").unwrap_or("hinge") == "hinge")
            .count()
            + e.kids("body").map(|c| hinges(c, defs, class)).sum::<usize>()
    }
    let top = world
        .kids("body")
        .max_by_key(|bd| hinges(bd, &defs, "main"))
        .ok_or_else(|| b("<worldbody> has no body".into()))?;
    if hinges(top, &defs, "main") == 0 {
        return Err(b("no hinge joints in any body".into()));
    }
    let mut tree = Tree {
        name: root.attr("model").map(str::to_string).unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_else(|| "mjcf-hand".into())
        }),
        frame: format!("the MJCF body '{}''s frame", top.attr("name").unwrap_or("(unnamed)")),
        ..Tree::default()
    };
    let mut count = 0usize;
    walk(top, None, "main", &defs, &cc, &meshes, path, &mut tree, &mut count)?;
    // couplings: joint1 = c0 + c1 · joint2 (higher polynomial terms are not supported)
    for e in root.kids("equality") {
        for j in e.kids("joint") {
            let j1 = defs
                .get(j, "main", "joint1")
                .ok_or_else(|| b("<equality><joint> without joint1".into()))?;
            let what = format!("<equality><joint joint1='{j1}'>");
            let j2 = defs.get(j, "main", "joint2").ok_or_else(|| {
                b(format!(
                    "{what}: no joint2 (a joint held at a constant is not supported)"
                ))
            })?;
            let c = numbers(
                defs.get(j, "main", "polycoef").unwrap_or("0 1 0 0 0"),
                &format!("{what} polycoef"),
            )
            .map_err(&b)?;
            if c.len() < 2 || c.iter().skip(2).any(|x| *x != 0.0) {
                return Err(b(format!("{what}: polycoef must be linear (c0 c1 0 0 0)")));
            }
            let tj = tree
                .joints
                .iter_mut()
                .find(|t| t.name == j1 && t.moving)
                .ok_or_else(|| b(format!("{what}: joint1 is not a hinge of the hand")))?;
            tj.mimic = Some((j2.to_string(), c[1], c[0]));
        }
    }
    Ok(tree)
}

/// Add body `e` (and its subtree) to the tree. `parent`: the parent body's link and the pivot
/// offset of its last joint (its link frame's origin in the body frame); `None` for the hand's
/// top body, whose placement is dropped.
#[allow(clippy::too_many_arguments)]
fn walk(
    e: &El,
    parent: Option<(&str, V3)>,
    class: &str,
    defs: &Defaults,
    cc: &Compiler,
    meshes: &HashMap<String, (PathBuf, V3)>,
    path: &Path,
    tree: &mut Tree,
    count: &mut usize,
) -> Result<()> {
    let b = |m: String| bad(path, m);
    *count += 1;
    if *count > 10_000 {
        return Err(b("more than 10000 bodies".into()));
    }
    let class = e.attr("childclass").unwrap_or(class).to_string();
    let name = e
        .attr("name")
        .map(str::to_string)
        .unwrap_or_else(|| format!("body{count}"));
    let what = format!("body '{name}'");
    if e.kids("frame").next().is_some() {
        return Err(b(format!("{what}: <frame> elements are not supported")));
    }
    let (rot, pos) = if parent.is_some() {
        (
            orientation(e, defs, &class, cc, &what).map_err(&b)?,
            vec3(e.attr("pos"), V3::zeros(), &format!("{what} pos")).map_err(&b)?,
        )
    } else {
        (M3::identity(), V3::zeros())
    };
    // the body's hinge joints, in order
    let mut hinge: Vec<(String, V3, V3, (f64, f64))> = Vec::new();
    for j in e.children.iter().filter(|c| c.tag == "joint" || c.tag == "freejoint") {
        let jn = j
            .attr("name")
            .map(str::to_string)
            .unwrap_or_else(|| format!("{name}_joint{}", hinge.len()));
        let jw = format!("joint '{jn}'");
        let ty = if j.tag == "freejoint" {
            "free"
        } else {
            defs.get(j, &class, "type").unwrap_or("hinge")
        };
        match ty {
            "free" => {
                if parent.is_some() {
                    return Err(b(format!("{jw}: a free joint below the hand's top body")));
                }
                continue;
            }
            "hinge" => {}
            o => {
                return Err(b(format!(
                    "{jw}: type '{o}' is not supported (hinge, or free on the top body)"
                )));
            }
        }
        let axis = vec3(defs.get(j, &class, "axis"), V3::z(), &format!("{jw} axis")).map_err(&b)?;
        if axis.norm() <= 1e-9 {
            return Err(b(format!("{jw}: axis has zero length")));
        }
        let jpos = vec3(defs.get(j, &class, "pos"), V3::zeros(), &format!("{jw} pos")).map_err(&b)?;
        let range = defs.get(j, &class, "range");
        let limited = match defs.get(j, &class, "limited").unwrap_or("auto") {
            "true" => true,
            "false" => false,
            _ => cc.autolimits && range.is_some(),
        };
        let limits = if limited {
            let r = range.ok_or_else(|| b(format!("{jw}: limited without a range")))?;
            let v = numbers(r, &format!("{jw} range")).map_err(&b)?;
            if v.len() != 2 || v[0] > v[1] {
                return Err(b(format!("{jw}: range '{r}' is not two numbers, lower first")));
            }
            let u = if cc.degrees { std::f64::consts::PI / 180.0 } else { 1.0 };
            (v[0] * u, v[1] * u)
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        };
        hinge.push((jn, axis, jpos, limits));
    }
    // links: the parent's, then one per hinge (the last is the body's own link)
    let (parent_link, parent_off) = match parent {
        Some((l, o)) => (Some(l.to_string()), o),
        None => (None, V3::zeros()),
    };
    let mut prev = parent_link.clone();
    let mut prev_pivot = V3::zeros();
    let mut off = V3::zeros();
    if prev.is_none() && !hinge.is_empty() {
        // hinges on the top body: a world link above it
        tree.links.push(("world".into(), Vec::new()));
        prev = Some("world".into());
    }
    let nh = hinge.len();
    for (i, (jn, axis, jpos, limits)) in hinge.into_iter().enumerate() {
        let link = if i + 1 == nh {
            name.clone()
        } else {
            format!("{name}#{jn}")
        };
        let (xyz, r) = if i == 0 {
            (pos - parent_off + rot * jpos, rot)
        } else {
            (jpos - prev_pivot, M3::identity())
        };
        if i + 1 != nh {
            tree.links.push((link.clone(), Vec::new()));
        }
        tree.joints.push(TreeJoint {
            name: jn,
            moving: true,
            parent: prev.clone().unwrap_or_default(),
            child: link.clone(),
            rot: r,
            xyz,
            axis: axis.normalize(),
            limits,
            mimic: None,
        });
        prev_pivot = jpos;
        off = jpos;
        prev = Some(link);
    }
    if nh == 0
        && let Some(pl) = &parent_link
    {
        tree.joints.push(TreeJoint {
            name: format!("{name}#fixed"),
            moving: false,
            parent: pl.clone(),
            child: name.clone(),
            rot,
            xyz: pos - parent_off,
            axis: V3::z(),
            limits: (0.0, 0.0),
            mimic: None,
        });
    }
    // collision geoms in the body's link frame (origin at the last pivot)
    let mut cols = Vec::new();
    for (gi, g) in e.kids("geom").enumerate() {
        let gn = g.attr("name").map(str::to_string).unwrap_or_else(|| format!("#{gi}"));
        let gw = format!("geom '{gn}' of {what}");
        let flag = |k: &str| -> std::result::Result<i64, String> {
            let s = defs.get(g, &class, k).unwrap_or("1");
            s.trim()
                .parse::<i64>()
                .map_err(|_| format!("{gw}: {k} '{s}' is not an integer"))
        };
        if flag("contype").map_err(&b)? == 0 && flag("conaffinity").map_err(&b)? == 0 {
            continue;
        }
        let ty = defs.get(g, &class, "type").unwrap_or("sphere");
        let size = match defs.get(g, &class, "size") {
            Some(s) => numbers(s, &format!("{gw} size")).map_err(&b)?,
            None => Vec::new(),
        };
        let mut grot = orientation(g, defs, &class, cc, &gw).map_err(&b)?;
        let mut gpos = vec3(defs.get(g, &class, "pos"), V3::zeros(), &format!("{gw} pos")).map_err(&b)?;
        let mut half_from_to = None;
        if let Some(ft) = defs.get(g, &class, "fromto") {
            let v = numbers(ft, &format!("{gw} fromto")).map_err(&b)?;
            if v.len() != 6 {
                return Err(b(format!("{gw}: fromto '{ft}' is not six numbers")));
            }
            let (p0, p1) = (V3::new(v[0], v[1], v[2]), V3::new(v[3], v[4], v[5]));
            let d = p1 - p0;
            if d.norm() < 1e-12 {
                return Err(b(format!("{gw}: fromto has zero length")));
            }
            gpos = (p0 + p1) / 2.0;
            grot = rotation_between(&V3::z(), &d);
            half_from_to = Some(d.norm() / 2.0);
        }
        let s = |i: usize| -> Result<f64> {
            let v = size
                .get(i)
                .copied()
                .ok_or_else(|| b(format!("{gw}: size needs {} numbers", i + 1)))?;
            if v <= 0.0 {
                return Err(b(format!("{gw}: size {v} must be > 0 (a zero radius)")));
            }
            if v > MAX_LINK_SIZE {
                return Err(b(format!("{gw}: size {v} m is larger than {MAX_LINK_SIZE} m")));
            }
            Ok(v)
        };
        let geom = match ty {
            "sphere" => Geom::Sphere(s(0)?),
            "capsule" | "cylinder" => {
                let r = s(0)?;
                let h = match half_from_to {
                    Some(h) => h,
                    None => s(1)?,
                };
                Geom::Cylinder {
                    radius: r,
                    length: 2.0 * h + if ty == "capsule" { 2.0 * r } else { 0.0 },
                }
            }
            "box" | "ellipsoid" => {
                let h = match half_from_to {
                    Some(h) => V3::new(s(0)?, s(0)?, h),
                    None => V3::new(s(0)?, s(1)?, s(2)?),
                };
                Geom::Box(h)
            }
            "mesh" => {
                let m = defs
                    .get(g, &class, "mesh")
                    .ok_or_else(|| b(format!("{gw}: type mesh without a mesh")))?;
                let (file, scale) = meshes
                    .get(m)
                    .ok_or_else(|| b(format!("{gw}: mesh asset '{m}' is not defined")))?;
                if !file.exists() {
                    return Err(b(format!("{gw}: mesh '{}' not found", file.display())));
                }
                Geom::Mesh {
                    file: file.clone(),
                    scale: *scale,
                }
            }
            o => {
                return Err(b(format!(
                    "{gw}: type '{o}' is not sphere, capsule, cylinder, box, ellipsoid or mesh"
                )));
            }
        };
        let largest = match &geom {
            Geom::Sphere(r) => *r,
            Geom::Cylinder { radius, length } => radius.max(length / 2.0),
            Geom::Box(h) => h.max(),
            Geom::Mesh { .. } => f64::INFINITY,
        };
        if largest <= MIN_LINK_RADIUS {
            continue;
        }
        cols.push(Collision {
            rot: grot,
            xyz: gpos - off,
            geom,
            what: gw,
            pooled: false,
        });
    }
    tree.links.push((name.clone(), cols));
    for c in e.kids("body") {
        walk(c, Some((&name, off)), &class, defs, cc, meshes, path, tree, count)?;
    }
    Ok(())
}
