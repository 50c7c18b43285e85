//! Export a [`HandModel`] to MuJoCo (MJCF) and URDF, so that grasps can be replayed in the
//! tools the field uses.
//!
//! Both files describe the hand in its **canonical frame** (the frame of `grasps.json`'s
//! `wrist`: a grasp's wrist pose maps it into the object frame), metres, radians, kg:
//! - one body / link per hand joint, named as the joint (`wrist`, `index1`, …); the root
//!   (`wrist`) has no joint of its own: attach it to the world (or to a free joint welded to
//!   a mocap body, as DexGraspBench does) where the hand is used;
//! - one hinge (MJCF) / revolute (URDF) joint per DoF, **named as the DoF in `grasps.json`**,
//!   axis in the joint's rest frame, limits as range. A joint with several DoFs gets them in
//!   model order (`R = exp(θ₀a₀) exp(θ₁a₁) …`): MJCF puts the hinges in one body, in order;
//!   URDF chains them through massless links `<joint>__<dof>` at the same origin;
//! - collision geometry equal to ours: a capsule link is an MJCF capsule (`fromto`, radius) or
//!   a URDF cylinder plus two spheres; the palm's rounded box (half extents h, radius r) is a
//!   box of half extents h + r (it differs from ours only near edges and corners, by at
//!   most r(√3 − 1));
//! - masses and inertias from the shapes at [`ExportParams::density`] (capsule = cylinder +
//!   two hemispheres; box solid), combined per body about its centre of mass; a moving body
//!   without a shape gets [`JOINT_BODY_MASS`];
//! - MJCF only: one `<position>` actuator per DoF (`joint=` the DoF, gain
//!   [`ExportParams::kp`] N·m/rad, torque limit ±[`ExportParams::force_limit`] N·m, control
//!   range = the DoF's limits), joint damping [`ExportParams::damping`] and armature
//!   [`ExportParams::armature`], and the contact
//!   settings of DexGraspBench's hold test on every hand geom (condim 4, friction 0.6 /
//!   0.02, solimp 0.5 0.99 1e-4, solref 0.005 1). Hand geoms do not collide with each other
//!   (contype 2, conaffinity 1; other geoms keep MuJoCo's default 1 / 1 and do collide with
//!   the hand): neighbouring proximal capsules touch at rest, which our self-penetration term
//!   allows, and left colliding they jam the fingers (seen: the squeeze then never reached
//!   the object).
//!
//! The actuator gain is the `K` of the squeeze stage (`squeeze = grasp + K⁻¹ Jᵀ f`), so a
//! position-controlled hand that tracks the squeeze target presses with the contact forces `f`.
use super::model::{HandModel, Shape};
use crate::error::Result;
use crate::math::{M3, V3};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Physical parameters written into the exported files.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExportParams {
    /// Position-actuator stiffness per DoF (N·m/rad). DexGraspBench's main branch uses 5 for
    /// the Shadow hand; ours is a hand of similar size.
    pub kp: f64,
    /// Actuator torque limit (N·m).
    pub force_limit: f64,
    /// Joint damping (N·m·s/rad); about critical for `kp` and `armature`.
    pub damping: f64,
    /// Joint armature (rotor inertia, kg·m²). The phalanges weigh grams (inertia ~1e-7 kg·m²):
    /// without it a position servo of gain kp would oscillate at √(kp/I) ≈ 7000 rad/s, far
    /// beyond what MuJoCo's 4 ms step of the hold test resolves; with it √(kp/armature) ≈ 32 rad/s.
    pub armature: f64,
    /// Density of the link solids (kg/m³).
    pub density: f64,
}

impl Default for ExportParams {
    fn default() -> Self {
        ExportParams {
            kp: 5.0,
            force_limit: 3.0,
            damping: 0.3,
            armature: 0.005,
            density: 1000.0,
        }
    }
}

/// Mass (kg), centre of mass and inertia tensor about the centre of mass (kg·m²) of one shape,
/// in its joint frame.
pub fn shape_inertia(shape: &Shape, density: f64) -> (f64, V3, M3) {
    use std::f64::consts::PI;
    match shape {
        Shape::Capsule { a, b, radius: r } => {
            let axis = b - a;
            let h = axis.norm();
            let mc = density * PI * r * r * h;
            let ms = density * 4.0 / 3.0 * PI * r * r * r;
            let ia = mc * r * r / 2.0 + ms * 2.0 * r * r / 5.0;
            let it = mc * (h * h / 12.0 + r * r / 4.0) + ms * (2.0 * r * r / 5.0 + h * h / 4.0 + 3.0 * h * r / 8.0);
            let u = if h > 0.0 { axis / h } else { V3::x() };
            // it·I + (ia − it)·u uᵀ
            let inertia = M3::identity() * it + u * u.transpose() * (ia - it);
            (mc + ms, (a + b) * 0.5, inertia)
        }
        Shape::RoundedBox { center, half, radius } => {
            let e = half.add_scalar(*radius);
            let m = density * 8.0 * e.x * e.y * e.z;
            let d = M3::from_diagonal(&V3::new(
                e.y * e.y + e.z * e.z,
                e.x * e.x + e.z * e.z,
                e.x * e.x + e.y * e.y,
            )) * (m / 3.0);
            (m, *center, d)
        }
    }
}

/// Mass (kg) given to a moving body that has no shape ([`body_inertia`]).
pub const JOINT_BODY_MASS: f64 = 1e-3;
/// Its rotational inertia about each axis (kg·m²): a 1 g ball of 5 mm radius.
pub const JOINT_BODY_INERTIA: f64 = 1e-8;

/// Mass, centre of mass and inertia about it of everything attached to joint `j`
/// (parallel-axis sum over its links); a moving joint without links gets [`JOINT_BODY_MASS`]
/// at its origin. `None` for a fixed joint without links.
pub fn body_inertia(hand: &HandModel, j: usize, density: f64) -> Option<(f64, V3, M3)> {
    let parts: Vec<(f64, V3, M3)> = hand
        .links
        .iter()
        .filter(|l| l.joint == j)
        .map(|l| shape_inertia(&l.shape, density))
        .collect();
    if parts.is_empty() {
        // a joint body without a shape (a knuckle between two joints, as Shadow's): a small
        // point mass, since a simulator needs mass on every moving body
        return (!hand.joints[j].dofs.is_empty())
            .then(|| (JOINT_BODY_MASS, V3::zeros(), M3::identity() * JOINT_BODY_INERTIA));
    }
    let m: f64 = parts.iter().map(|p| p.0).sum();
    let c = parts.iter().map(|p| p.1 * p.0).sum::<V3>() / m;
    let i = parts.iter().fold(M3::zeros(), |acc, (mi, ci, ii)| {
        let d = ci - c;
        acc + ii + (M3::identity() * d.norm_squared() - d * d.transpose()) * *mi
    });
    Some((m, c, i))
}

fn f(x: f64) -> String {
    // shortest representation that round-trips (the FK check wants 1e-6 m and better)
    let s = format!("{x}");
    if s == "-0" { "0".into() } else { s }
}
fn v3(v: &V3) -> String {
    format!("{} {} {}", f(v.x), f(v.y), f(v.z))
}
fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The hand as an MJCF document (module docs).
pub fn to_mjcf(hand: &HandModel, p: &ExportParams) -> String {
    let mut s = String::new();
    let name = xml_escape(&hand.name);
    let _ = writeln!(s, "<mujoco model=\"{name}\">");
    let _ = writeln!(
        s,
        "  <!-- written by dexgrasp {}: canonical hand frame, metres, radians; kp = {} N m/rad -->",
        env!("CARGO_PKG_VERSION"),
        f(p.kp)
    );
    s.push_str("  <compiler angle=\"radian\" autolimits=\"true\"/>\n");
    s.push_str("  <default>\n    <default class=\"hand\">\n");
    let _ = writeln!(
        s,
        "      <joint damping=\"{}\" armature=\"{}\"/>",
        f(p.damping),
        f(p.armature)
    );
    s.push_str(
        "      <geom contype=\"2\" conaffinity=\"1\" condim=\"4\" friction=\"0.6 0.02 0.0001\" solimp=\"0.5 0.99 0.0001\" solref=\"0.005 1\" rgba=\"0.45 0.6 0.85 1\"/>\n",
    );
    let _ = writeln!(
        s,
        "      <position kp=\"{}\" forcerange=\"{} {}\"/>",
        f(p.kp),
        f(-p.force_limit),
        f(p.force_limit)
    );
    s.push_str("    </default>\n  </default>\n  <worldbody>\n");
    fn body(hand: &HandModel, p: &ExportParams, j: usize, depth: usize, s: &mut String) {
        let ind = "  ".repeat(depth + 2);
        let jt = &hand.joints[j];
        let _ = writeln!(
            s,
            "{ind}<body name=\"{}\" pos=\"{}\" childclass=\"hand\">",
            xml_escape(&jt.name),
            v3(&jt.origin)
        );
        if let Some((m, c, i)) = body_inertia(hand, j, p.density) {
            let _ = writeln!(
                s,
                "{ind}  <inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{} {} {} {} {} {}\"/>",
                v3(&c),
                f(m),
                f(i[(0, 0)]),
                f(i[(1, 1)]),
                f(i[(2, 2)]),
                f(i[(0, 1)]),
                f(i[(0, 2)]),
                f(i[(1, 2)])
            );
        }
        for k in jt.dofs.clone() {
            let d = &hand.dofs[k];
            let _ = writeln!(
                s,
                "{ind}  <joint name=\"{}\" type=\"hinge\" axis=\"{}\" range=\"{} {}\"/>",
                xml_escape(&d.name),
                v3(&d.axis),
                f(d.lo),
                f(d.hi)
            );
        }
        for (li, l) in hand.links.iter().enumerate().filter(|(_, l)| l.joint == j) {
            match &l.shape {
                Shape::Capsule { a, b, radius } => {
                    let _ = writeln!(
                        s,
                        "{ind}  <geom name=\"link{li}\" type=\"capsule\" fromto=\"{} {}\" size=\"{}\"/>",
                        v3(a),
                        v3(b),
                        f(*radius)
                    );
                }
                Shape::RoundedBox { center, half, radius } => {
                    let _ = writeln!(
                        s,
                        "{ind}  <geom name=\"link{li}\" type=\"box\" pos=\"{}\" size=\"{}\"/>",
                        v3(center),
                        v3(&half.add_scalar(*radius))
                    );
                }
            }
        }
        for c in (0..hand.joints.len()).filter(|&c| hand.joints[c].parent == Some(j)) {
            body(hand, p, c, depth + 1, s);
        }
        let _ = writeln!(s, "{ind}</body>");
    }
    body(hand, p, 0, 0, &mut s);
    s.push_str("  </worldbody>\n  <actuator>\n");
    for d in &hand.dofs {
        let n = xml_escape(&d.name);
        let _ = writeln!(
            s,
            "    <position class=\"hand\" name=\"{n}\" joint=\"{n}\" ctrlrange=\"{} {}\"/>",
            f(d.lo),
            f(d.hi)
        );
    }
    s.push_str("  </actuator>\n");
    // coupled DoFs: θ = m θ_source + c (their actuators' targets follow the same coupling)
    if hand.has_coupled() {
        s.push_str("  <equality>\n");
        for d in &hand.dofs {
            if let Some(m) = d.mimic {
                let _ = writeln!(
                    s,
                    "    <joint joint1=\"{}\" joint2=\"{}\" polycoef=\"{} {} 0 0 0\"/>",
                    xml_escape(&d.name),
                    xml_escape(&hand.dofs[m.source].name),
                    f(m.offset),
                    f(m.multiplier)
                );
            }
        }
        s.push_str("  </equality>\n");
    }
    s.push_str("</mujoco>\n");
    s
}

/// URDF roll-pitch-yaw of a rotation (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
fn rpy(r: &M3) -> V3 {
    let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
    if r[(2, 0)].abs() < 1.0 - 1e-12 {
        V3::new(r[(2, 1)].atan2(r[(2, 2)]), pitch, r[(1, 0)].atan2(r[(0, 0)]))
    } else {
        // gimbal lock: put everything into yaw
        V3::new(0.0, pitch, (-r[(0, 1)]).atan2(r[(1, 1)]))
    }
}

/// A rotation taking +z to the unit vector `u`.
fn z_to(u: &V3) -> M3 {
    nalgebra::Rotation3::rotation_between(&V3::z(), u)
        .map(|r| *r.matrix())
        .unwrap_or_else(|| M3::from_diagonal(&V3::new(1.0, -1.0, -1.0)))
}

/// The hand as a URDF document (module docs).
pub fn to_urdf(hand: &HandModel, p: &ExportParams) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<!-- written by dexgrasp {}: canonical hand frame, metres, radians -->",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(s, "<robot name=\"{}\">", xml_escape(&hand.name));
    let geom = |s: &mut String, tag: &str, xyz: &V3, r: &M3, shape: &str| {
        let _ = writeln!(
            s,
            "    <{tag}><origin xyz=\"{}\" rpy=\"{}\"/><geometry>{shape}</geometry></{tag}>",
            v3(xyz),
            v3(&rpy(r))
        );
    };
    for (j, jt) in hand.joints.iter().enumerate() {
        let _ = writeln!(s, "  <link name=\"{}\">", xml_escape(&jt.name));
        if let Some((m, c, i)) = body_inertia(hand, j, p.density) {
            let _ = writeln!(
                s,
                "    <inertial><origin xyz=\"{}\" rpy=\"0 0 0\"/><mass value=\"{}\"/><inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial>",
                v3(&c),
                f(m),
                f(i[(0, 0)]),
                f(i[(0, 1)]),
                f(i[(0, 2)]),
                f(i[(1, 1)]),
                f(i[(1, 2)]),
                f(i[(2, 2)])
            );
        }
        for l in hand.links.iter().filter(|l| l.joint == j) {
            for tag in ["visual", "collision"] {
                match &l.shape {
                    Shape::Capsule { a, b, radius } => {
                        let ab = b - a;
                        let rot = z_to(&ab.try_normalize(1e-12).unwrap_or(V3::z()));
                        let cyl = format!("<cylinder radius=\"{}\" length=\"{}\"/>", f(*radius), f(ab.norm()));
                        geom(&mut s, tag, &((a + b) * 0.5), &rot, &cyl);
                        let sph = format!("<sphere radius=\"{}\"/>", f(*radius));
                        geom(&mut s, tag, a, &M3::identity(), &sph);
                        geom(&mut s, tag, b, &M3::identity(), &sph);
                    }
                    Shape::RoundedBox { center, half, radius } => {
                        let e = half.add_scalar(*radius) * 2.0;
                        geom(
                            &mut s,
                            tag,
                            center,
                            &M3::identity(),
                            &format!("<box size=\"{}\"/>", v3(&e)),
                        );
                    }
                }
            }
        }
        s.push_str("  </link>\n");
        // massless links between the DoFs of a multi-DoF joint
        let dofs: Vec<usize> = jt.dofs.clone().collect();
        for &k in dofs.iter().take(dofs.len().saturating_sub(1)) {
            let _ = writeln!(
                s,
                "  <link name=\"{}__{}\"/>",
                xml_escape(&jt.name),
                xml_escape(&hand.dofs[k].name)
            );
        }
    }
    for jt in &hand.joints {
        let Some(parent) = jt.parent else { continue };
        let dofs: Vec<usize> = jt.dofs.clone().collect();
        let mut from = xml_escape(&hand.joints[parent].name);
        if dofs.is_empty() {
            let _ = writeln!(
                s,
                "  <joint name=\"{}_fixed\" type=\"fixed\"><parent link=\"{from}\"/><child link=\"{}\"/><origin xyz=\"{}\" rpy=\"0 0 0\"/></joint>",
                xml_escape(&jt.name),
                xml_escape(&jt.name),
                v3(&jt.origin)
            );
            continue;
        }
        for (n, &k) in dofs.iter().enumerate() {
            let d = &hand.dofs[k];
            let to = if n + 1 == dofs.len() {
                xml_escape(&jt.name)
            } else {
                format!("{}__{}", xml_escape(&jt.name), xml_escape(&d.name))
            };
            let origin = if n == 0 { jt.origin } else { V3::zeros() };
            let mimic = d
                .mimic
                .map(|m| {
                    format!(
                        "<mimic joint=\"{}\" multiplier=\"{}\" offset=\"{}\"/>",
                        xml_escape(&hand.dofs[m.source].name),
                        f(m.multiplier),
                        f(m.offset)
                    )
                })
                .unwrap_or_default();
            let _ = writeln!(
                s,
                "  <joint name=\"{}\" type=\"revolute\"><parent link=\"{from}\"/><child link=\"{to}\"/><origin xyz=\"{}\" rpy=\"0 0 0\"/><axis xyz=\"{}\"/><limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"10\"/><dynamics damping=\"{}\"/>{mimic}</joint>",
                xml_escape(&d.name),
                v3(&origin),
                v3(&d.axis),
                f(d.lo),
                f(d.hi),
                f(p.force_limit),
                f(p.damping)
            );
            from = to;
        }
    }
    s.push_str("</robot>\n");
    s
}

/// Export format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Mjcf,
    Urdf,
}

impl Format {
    /// File extension (without the dot).
    pub fn extension(self) -> &'static str {
        match self {
            Format::Mjcf => "xml",
            Format::Urdf => "urdf",
        }
    }
}

/// Write `DIR/<hand name>.xml` or `.urdf` (atomically); returns the path.
pub fn export(hand: &HandModel, format: Format, p: &ExportParams, dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| crate::error::Error::io(dir, e))?;
    let text = match format {
        Format::Mjcf => to_mjcf(hand, p),
        Format::Urdf => to_urdf(hand, p),
    };
    let stem: String = hand
        .name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let path = dir.join(format!("{stem}.{}", format.extension()));
    crate::atomic::write_atomic(&path, text.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn capsule_inertia_matches_a_long_rod_and_a_ball() {
        // a very long thin capsule → a rod: I_t ≈ m h² / 12
        let rod = Shape::Capsule {
            a: V3::zeros(),
            b: V3::new(1.0, 0.0, 0.0),
            radius: 1e-3,
        };
        let (m, c, i) = shape_inertia(&rod, 1000.0);
        assert!((c - V3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
        assert!((i[(1, 1)] / (m / 12.0) - 1.0).abs() < 1e-2, "{}", i[(1, 1)]);
        assert!(i[(0, 0)] < 1e-3 * i[(1, 1)]);
        // zero length → a ball: 2/5 m r²
        let ball = Shape::Capsule {
            a: V3::zeros(),
            b: V3::zeros(),
            radius: 0.01,
        };
        let (m, _, i) = shape_inertia(&ball, 1000.0);
        assert!((m - 1000.0 * 4.0 / 3.0 * std::f64::consts::PI * 1e-6).abs() < 1e-12);
        for k in 0..3 {
            assert!((i[(k, k)] - 0.4 * m * 1e-4).abs() < 1e-15);
        }
    }
    #[test]
    fn rpy_round_trip() {
        for (r, p, y) in [(0.3, -0.4, 1.2), (-2.0, 0.1, -0.7), (0.0, 0.0, 0.0)] {
            let m = *(nalgebra::Rotation3::from_euler_angles(r, p, y)).matrix();
            let e = rpy(&m);
            let back = *(nalgebra::Rotation3::from_euler_angles(e.x, e.y, e.z)).matrix();
            assert!((back - m).norm() < 1e-12);
        }
        let u = V3::new(0.2, -0.5, 0.3).normalize();
        assert!((z_to(&u) * V3::z() - u).norm() < 1e-12);
        assert!((z_to(&-V3::z()) * V3::z() + V3::z()).norm() < 1e-12);
    }
    #[test]
    fn documents_name_every_dof_once() {
        let h = HandModel::default_hand();
        let p = ExportParams::default();
        let mj = to_mjcf(&h, &p);
        let ur = to_urdf(&h, &p);
        for d in &h.dofs {
            assert_eq!(mj.matches(&format!("<joint name=\"{}\"", d.name)).count(), 1);
            assert_eq!(mj.matches(&format!("joint=\"{}\"", d.name)).count(), 1);
            assert_eq!(ur.matches(&format!("<joint name=\"{}\"", d.name)).count(), 1);
        }
        assert_eq!(mj.matches("<body ").count(), h.joints.len());
    }
}
