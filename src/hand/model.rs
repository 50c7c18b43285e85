//! Hand model data: a kinematic tree as a flat arena of joints (parents before
//! children), degrees of freedom, link shapes, contact candidates and spheres.
use crate::error::{Error, Result};
use crate::math::{V3, axis_angle};
use serde::Deserialize;
use std::path::Path;

/// The embedded default hand (`hand_models/dexhand.json`).
pub const DEFAULT_HAND_JSON: &str = include_str!("../../hand_models/dexhand.json");

/// Which digit a link belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Finger {
    Palm,
    Thumb,
    Index,
    Middle,
    Ring,
    Pinky,
}

impl Finger {
    /// All digits that are fingers (not the palm), thumb first.
    pub const DIGITS: [Finger; 5] = [
        Finger::Thumb,
        Finger::Index,
        Finger::Middle,
        Finger::Ring,
        Finger::Pinky,
    ];
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Finger::Palm => "palm",
            Finger::Thumb => "thumb",
            Finger::Index => "index",
            Finger::Middle => "middle",
            Finger::Ring => "ring",
            Finger::Pinky => "pinky",
        }
    }
}

/// One revolute degree of freedom. A joint's rotation is the product of its DoF
/// rotations in order: `R_joint = exp(θ₀ a₀) exp(θ₁ a₁) …`, axes in the joint's
/// rest frame (which is the canonical frame's orientation: rest rotations are identity).
#[derive(Debug, Clone)]
pub struct Dof {
    pub name: String,
    pub joint: usize,
    /// Unit axis in the joint's local frame.
    pub axis: V3,
    /// Lower limit (rad).
    pub lo: f64,
    /// Upper limit (rad).
    pub hi: f64,
    /// Angle of the canonical open pose used by initialization (rad).
    pub open: f64,
    /// A coupled DoF: its angle follows another's (see [`Mimic`]).
    pub mimic: Option<Mimic>,
}

/// A DoF driven by another, as URDF's `<mimic>` and MJCF's `<equality><joint>` couple joints:
/// `θ = multiplier · θ_source + offset` (rad). It stays a coordinate of the joint vector (so
/// every file and energy sees all joints), and the optimizer works on the coupled subspace:
/// [`HandModel::clamp`] sets it from its source, [`HandModel::fold_coupled`] moves its gradient
/// onto the source (`∂E/∂θ_s += multiplier · ∂E/∂θ`, the chain rule of the coupling). The
/// source's limits are narrowed at load so that the coupled angle stays within its own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index of the source DoF (itself not coupled).
    pub source: usize,
    pub multiplier: f64,
    pub offset: f64,
}

/// A joint of the kinematic tree.
#[derive(Debug, Clone)]
pub struct Joint {
    pub name: String,
    /// Parent index; `None` only for the wrist (index 0).
    pub parent: Option<usize>,
    /// Joint position in the parent's frame at rest (m).
    pub origin: V3,
    /// Range of this joint's DoFs in [`HandModel::dofs`].
    pub dofs: std::ops::Range<usize>,
}

/// Link geometry, in the frame of the joint that moves it.
#[derive(Debug, Clone)]
pub enum Shape {
    /// Segment a–b swept by a ball of `radius` (m).
    Capsule { a: V3, b: V3, radius: f64 },
    /// Box of half extents `half` around `center`, swept by a ball of `radius` (m).
    RoundedBox { center: V3, half: V3, radius: f64 },
}

/// A rigid link: one shape attached to one joint.
#[derive(Debug, Clone)]
pub struct Link {
    pub joint: usize,
    pub finger: Finger,
    pub shape: Shape,
    /// Palmar (gripping-side) direction in the joint frame.
    pub palmar: V3,
    /// Fingertip point (distal links only), joint frame.
    pub tip: Option<V3>,
}

/// A point on the palmar surface that the optimizer may choose as a contact.
#[derive(Debug, Clone)]
pub struct ContactCandidate {
    pub link: usize,
    pub joint: usize,
    pub finger: Finger,
    /// Point on the link surface, joint frame (m).
    pub point: V3,
    /// Outward surface normal, joint frame.
    pub normal: V3,
}

/// A ball on a link used for hand-into-object penetration, table and self-penetration.
#[derive(Debug, Clone)]
pub struct Sphere {
    pub link: usize,
    pub joint: usize,
    pub finger: Finger,
    /// Centre, joint frame (m).
    pub center: V3,
    /// Radius equal to the link's local surface (m).
    pub radius: f64,
    /// Smaller radius used for self-penetration (m), so touching neighbours are allowed.
    pub self_radius: f64,
    /// Phalanx index along the finger (0 proximal … 2 distal; 0 for the palm).
    pub phalanx: usize,
    /// Used by the self-penetration term (capsule start, middle and end spheres only).
    pub for_self: bool,
}

/// A complete hand model. Joints are ordered parents-first; for MANO hands the
/// order is MANO's: wrist, index1–3, middle1–3, pinky1–3, ring1–3, thumb1–3.
#[derive(Debug, Clone)]
pub struct HandModel {
    pub name: String,
    pub joints: Vec<Joint>,
    pub dofs: Vec<Dof>,
    pub links: Vec<Link>,
    pub contacts: Vec<ContactCandidate>,
    pub spheres: Vec<Sphere>,
    /// Pairs of sphere indices checked for self-penetration (different digits).
    pub self_pairs: Vec<(usize, usize)>,
    /// Spheres (middle/distal phalanges) checked against the palm.
    pub palm_checks: Vec<usize>,
    /// Index of the palm link.
    pub palm_link: usize,
    /// The MANO model and shape this hand was made from ([`HandModel::from_mano`]): its
    /// exported `mano` parameters then carry these betas and MANO's rest wrist.
    pub mano: Option<std::sync::Arc<super::mano_model::ManoHand>>,
    /// What the hand frame is (the hand file's `frame`; for a robot hand read from URDF or
    /// MJCF, which link it is and which joints above the palm are held).
    pub frame: String,
    /// Whether joints 1–15 are MANO's 15 in MANO's order, so that [`HandModel::mano_params`]
    /// means something: hand JSON files with 16 joints (the open hand), MANO-made hands; not
    /// robot hands read from URDF or MJCF.
    pub mano_layout: bool,
}

// hand files reject unknown keys: a misspelt optional key must not be silently ignored
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDof {
    name: String,
    axis: [f64; 3],
    limits: [f64; 2],
    open: f64,
    /// `{"dof": SOURCE, "multiplier": m, "offset": c}`: θ = m θ_SOURCE + c.
    #[serde(default)]
    mimic: Option<RawMimic>,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMimic {
    dof: String,
    multiplier: f64,
    #[serde(default)]
    offset: f64,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    name: String,
    parent: Option<String>,
    origin: [f64; 3],
    dofs: Vec<RawDof>,
}
#[derive(Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
enum RawShape {
    Capsule {
        a: [f64; 3],
        b: [f64; 3],
        radius: f64,
    },
    RoundedBox {
        center: [f64; 3],
        half_extents: [f64; 3],
        radius: f64,
    },
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    joint: String,
    finger: Finger,
    shape: RawShape,
    palmar: [f64; 3],
    tip: Option<[f64; 3]>,
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawContactRule {
    /// Free text describing the rule (read, not used).
    #[serde(default, rename = "doc")]
    _doc: Option<String>,
    axial_fractions: Vec<f64>,
    angles_deg: Vec<f64>,
    palm_grid: [usize; 2],
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSphereRule {
    #[serde(default, rename = "doc")]
    _doc: Option<String>,
    self_radius_factor: f64,
    palm_grid: [usize; 2],
}
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHand {
    name: String,
    /// Descriptive metadata (read, not used): "right", the units, the licence; the frame is
    /// kept for `hand check`.
    #[serde(default, rename = "side")]
    _side: Option<String>,
    #[serde(default, rename = "units")]
    _units: Option<String>,
    #[serde(default)]
    frame: Option<String>,
    #[serde(default, rename = "licence")]
    _licence: Option<String>,
    joints: Vec<RawJoint>,
    links: Vec<RawLink>,
    contact_rule: RawContactRule,
    sphere_rule: RawSphereRule,
}

fn v(a: [f64; 3]) -> V3 {
    V3::new(a[0], a[1], a[2])
}

impl HandModel {
    /// The embedded open hand.
    pub fn default_hand() -> HandModel {
        // The embedded file is tested; failure here is a build defect.
        Self::from_json_str(DEFAULT_HAND_JSON).unwrap_or_else(|e| panic!("embedded hand model is invalid: {e}"))
    }

    /// Load a hand model JSON file (schema of `hand_models/dexhand.json`).
    pub fn load(path: &Path) -> Result<HandModel> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_json_str(&text).map_err(|e| match e {
            Error::Hand(m) => Error::malformed("hand model", path, m),
            other => other,
        })
    }

    /// Parse a hand model from JSON text.
    pub fn from_json_str(text: &str) -> Result<HandModel> {
        let raw: RawHand = serde_json::from_str(text).map_err(|e| Error::Hand(e.to_string()))?;
        let mut joints = Vec::new();
        let mut dofs = Vec::new();
        for (ji, rj) in raw.joints.iter().enumerate() {
            let parent = match &rj.parent {
                None => {
                    if ji != 0 {
                        return Err(Error::Hand(format!(
                            "joint '{}' has no parent but is not first",
                            rj.name
                        )));
                    }
                    None
                }
                Some(p) => {
                    let pi = joints.iter().position(|j: &Joint| &j.name == p).ok_or_else(|| {
                        Error::Hand(format!("joint '{}': parent '{}' must come before it", rj.name, p))
                    })?;
                    Some(pi)
                }
            };
            let start = dofs.len();
            for d in &rj.dofs {
                let axis = v(d.axis);
                if axis.norm() <= 0.5
                    || !axis.norm().is_finite()
                    || d.limits[0] > d.limits[1]
                    || !(d.limits[0] <= d.open && d.open <= d.limits[1])
                {
                    return Err(Error::Hand(format!("dof '{}': bad axis, limits or open angle", d.name)));
                }
                dofs.push(Dof {
                    name: d.name.clone(),
                    joint: ji,
                    axis: axis.normalize(),
                    lo: d.limits[0],
                    hi: d.limits[1],
                    open: d.open,
                    mimic: None,
                });
            }
            joints.push(Joint {
                name: rj.name.clone(),
                parent,
                origin: v(rj.origin),
                dofs: start..dofs.len(),
            });
        }
        if joints.is_empty() {
            return Err(Error::Hand("no joints".into()));
        }
        // couplings: resolve the sources, narrow their limits, follow them at the open pose
        let raw_dofs: Vec<&RawDof> = raw.joints.iter().flat_map(|j| j.dofs.iter()).collect();
        for (k, d) in raw_dofs.iter().enumerate() {
            let Some(m) = &d.mimic else { continue };
            let source = raw_dofs
                .iter()
                .position(|x| x.name == m.dof)
                .ok_or_else(|| Error::Hand(format!("dof '{}': mimics '{}', which is not a DoF", d.name, m.dof)))?;
            if raw_dofs[source].mimic.is_some() || source == k {
                return Err(Error::Hand(format!(
                    "dof '{}': mimics '{}', which is itself coupled",
                    d.name, m.dof
                )));
            }
            if !(m.multiplier.is_finite() && m.multiplier.abs() > 1e-9 && m.offset.is_finite()) {
                return Err(Error::Hand(format!(
                    "dof '{}': mimic multiplier {} / offset {} (finite, multiplier ≠ 0)",
                    d.name, m.multiplier, m.offset
                )));
            }
            // the source's angles whose coupled angle lies within this DoF's limits
            let (a, b) = (
                (dofs[k].lo - m.offset) / m.multiplier,
                (dofs[k].hi - m.offset) / m.multiplier,
            );
            let (lo, hi) = (dofs[source].lo.max(a.min(b)), dofs[source].hi.min(a.max(b)));
            if lo > hi {
                return Err(Error::Hand(format!(
                    "dof '{}': no angle of '{}' keeps it within its limits",
                    d.name, m.dof
                )));
            }
            dofs[source].lo = lo;
            dofs[source].hi = hi;
            dofs[source].open = dofs[source].open.clamp(lo, hi);
            dofs[k].mimic = Some(Mimic {
                source,
                multiplier: m.multiplier,
                offset: m.offset,
            });
        }
        for k in 0..dofs.len() {
            if let Some(m) = dofs[k].mimic {
                dofs[k].open = (m.multiplier * dofs[m.source].open + m.offset).clamp(dofs[k].lo, dofs[k].hi);
            }
        }
        let mut links = Vec::new();
        for rl in &raw.links {
            let joint = joints
                .iter()
                .position(|j| j.name == rl.joint)
                .ok_or_else(|| Error::Hand(format!("link on unknown joint '{}'", rl.joint)))?;
            let shape = match rl.shape {
                RawShape::Capsule { a, b, radius } => Shape::Capsule {
                    a: v(a),
                    b: v(b),
                    radius,
                },
                RawShape::RoundedBox {
                    center,
                    half_extents,
                    radius,
                } => Shape::RoundedBox {
                    center: v(center),
                    half: v(half_extents),
                    radius,
                },
            };
            check_link(&rl.joint, &shape, &v(rl.palmar), rl.tip.map(v))?;
            links.push(Link {
                joint,
                finger: rl.finger,
                shape,
                palmar: v(rl.palmar).normalize(),
                tip: rl.tip.map(v),
            });
        }
        let palm_link = links
            .iter()
            .position(|l| l.finger == Finger::Palm)
            .ok_or_else(|| Error::Hand("no palm link".into()))?;

        // phalanx index = depth below the wrist - 1
        let depth = |mut j: usize| -> usize {
            let mut d = 0;
            while let Some(p) = joints[j].parent {
                d += 1;
                j = p;
            }
            d
        };

        // contact candidates and spheres from the documented rules
        let mut contacts = Vec::new();
        let mut spheres = Vec::new();
        let cr = &raw.contact_rule;
        let sr = &raw.sphere_rule;
        for (li, l) in links.iter().enumerate() {
            match &l.shape {
                Shape::Capsule { a, b, radius } => {
                    let axis = (b - a).normalize();
                    let pal = (l.palmar - axis * axis.dot(&l.palmar)).normalize();
                    for &f in &cr.axial_fractions {
                        let c = a + (b - a) * f;
                        for &ang in &cr.angles_deg {
                            let n = axis_angle(&axis, ang.to_radians()) * pal;
                            contacts.push(ContactCandidate {
                                link: li,
                                joint: l.joint,
                                finger: l.finger,
                                point: c + n * *radius,
                                normal: n,
                            });
                        }
                    }
                    if let Some(t) = l.tip {
                        // the fingertip pad, slightly palmar of the very tip
                        let n = (axis + pal).normalize();
                        contacts.push(ContactCandidate {
                            link: li,
                            joint: l.joint,
                            finger: l.finger,
                            point: b + n * *radius,
                            normal: n,
                        });
                        let _ = t;
                    }
                    let len = (b - a).norm();
                    let n = ((len / (0.5 * radius)).ceil() as usize).max(1);
                    for k in 0..=n {
                        let c = a + (b - a) * (k as f64 / n as f64);
                        spheres.push(Sphere {
                            link: li,
                            joint: l.joint,
                            finger: l.finger,
                            center: c,
                            radius: *radius,
                            self_radius: radius * sr.self_radius_factor,
                            phalanx: depth(l.joint).saturating_sub(1),
                            for_self: k == 0 || k == n / 2 || k == n,
                        });
                    }
                }
                Shape::RoundedBox { center, half, radius } => {
                    // palmar face is the face whose normal is `palmar`
                    let [gx, gz] = cr.palm_grid;
                    let (u_ax, w_ax) = tangent_axes(&l.palmar);
                    let hu = half.dot(&u_ax.abs());
                    let hw = half.dot(&w_ax.abs());
                    let hn = half.dot(&l.palmar.abs());
                    for i in 0..gx {
                        for k in 0..gz {
                            let s = -0.75 + 1.5 * (i as f64 + 0.5) / gx as f64;
                            let t = -0.75 + 1.5 * (k as f64 + 0.5) / gz as f64;
                            let p = center + u_ax * (s * hu) + w_ax * (t * hw) + l.palmar * (hn + radius);
                            contacts.push(ContactCandidate {
                                link: li,
                                joint: l.joint,
                                finger: l.finger,
                                point: p,
                                normal: l.palmar,
                            });
                        }
                    }
                    let [sx, sz] = sr.palm_grid;
                    for side in [-1.0, 1.0] {
                        for i in 0..sx {
                            for k in 0..sz {
                                let s = -1.0 + 2.0 * i as f64 / (sx - 1).max(1) as f64;
                                let t = -1.0 + 2.0 * k as f64 / (sz - 1).max(1) as f64;
                                let c = center + u_ax * (s * hu) + w_ax * (t * hw) + l.palmar * (side * hn);
                                spheres.push(Sphere {
                                    link: li,
                                    joint: l.joint,
                                    finger: l.finger,
                                    center: c,
                                    radius: *radius,
                                    self_radius: radius * sr.self_radius_factor,
                                    phalanx: 0,
                                    for_self: false,
                                });
                            }
                        }
                    }
                }
            }
        }
        let mut self_pairs = Vec::new();
        for i in 0..spheres.len() {
            for j in i + 1..spheres.len() {
                let (a, b) = (&spheres[i], &spheres[j]);
                if !a.for_self || !b.for_self || a.finger == b.finger {
                    continue;
                }
                // MCP regions of neighbouring fingers and the thumb base touch at rest
                if a.phalanx == 0 && b.phalanx == 0 && (a.finger == Finger::Thumb || b.finger == Finger::Thumb) {
                    continue;
                }
                self_pairs.push((i, j));
            }
        }
        let palm_checks = spheres
            .iter()
            .enumerate()
            .filter(|(_, s)| s.for_self && s.finger != Finger::Palm && s.phalanx >= 1)
            .map(|(i, _)| i)
            .collect();
        let mano_layout = joints.len() == 16;
        Ok(HandModel {
            name: raw.name,
            joints,
            dofs,
            links,
            contacts,
            spheres,
            self_pairs,
            palm_checks,
            palm_link,
            mano: None,
            frame: raw.frame.unwrap_or_default(),
            mano_layout,
        })
    }

    /// Number of joint DoFs.
    pub fn ndof(&self) -> usize {
        self.dofs.len()
    }

    /// Canonical open pose (rad per DoF).
    pub fn open_pose(&self) -> Vec<f64> {
        self.dofs.iter().map(|d| d.open).collect()
    }

    /// Clamp joint angles into their limits, and set each coupled DoF from its source
    /// ([`Mimic`]).
    pub fn clamp(&self, q: &mut [f64]) {
        for (x, d) in q.iter_mut().zip(&self.dofs) {
            *x = x.clamp(d.lo, d.hi);
        }
        self.couple(q);
    }

    /// Set each coupled DoF from its source: `θ = m θ_s + c` (limits untouched otherwise).
    pub fn couple(&self, q: &mut [f64]) {
        for (k, d) in self.dofs.iter().enumerate() {
            if let Some(m) = d.mimic {
                q[k] = (m.multiplier * q[m.source] + m.offset).clamp(d.lo, d.hi);
            }
        }
    }

    /// Whether any DoF is coupled.
    pub fn has_coupled(&self) -> bool {
        self.dofs.iter().any(|d| d.mimic.is_some())
    }

    /// Move the gradient of coupled DoFs onto their sources (`g` over the joint angles):
    /// `g_s += m g_k`, `g_k = 0` — the gradient of `E(couple(θ))` at a coupled `θ`.
    pub fn fold_coupled(&self, g: &mut [f64]) {
        for (k, d) in self.dofs.iter().enumerate() {
            if let Some(m) = d.mimic {
                g[m.source] += m.multiplier * g[k];
                g[k] = 0.0;
            }
        }
    }

    /// Contact candidates of one digit.
    pub fn candidates_of(&self, f: Finger) -> Vec<usize> {
        (0..self.contacts.len())
            .filter(|&i| self.contacts[i].finger == f)
            .collect()
    }

    /// The knuckle axis in the canonical hand frame at rest: from the root joint of the index
    /// finger to that of the pinky (the extreme non-thumb fingers present), made orthogonal
    /// to the palm's palmar direction; unit. Falls back to the palm's box axis orthogonal to
    /// the palmar direction when fewer than two fingers have roots.
    pub fn knuckle_axis(&self) -> V3 {
        let (_, palmar) = self.palm_frame();
        // joints come parents first, so a finger's lowest joint index is its root; its
        // position at rest from the kinematics with every DoF at 0
        let rest = self.fk(&crate::hand::HandPose {
            translation: V3::zeros(),
            rotation: crate::math::M3::identity(),
            joints: vec![0.0; self.dofs.len()],
        });
        let root = |f: Finger| -> Option<V3> {
            let j = self.links.iter().filter(|l| l.finger == f).map(|l| l.joint).min()?;
            Some(rest.pos[j])
        };
        let ends = [Finger::Index, Finger::Middle, Finger::Ring, Finger::Pinky]
            .iter()
            .filter_map(|&f| root(f))
            .collect::<Vec<_>>();
        let v = match (ends.first(), ends.last()) {
            (Some(a), Some(b)) if ends.len() >= 2 => b - a,
            _ => tangent_axes(&palmar).0,
        };
        let v = v - palmar * v.dot(&palmar);
        if v.norm() > 1e-9 {
            v.normalize()
        } else {
            tangent_axes(&palmar).0
        }
    }

    /// Palm centre and palmar normal in the canonical frame.
    pub fn palm_frame(&self) -> (V3, V3) {
        let l = &self.links[self.palm_link];
        match &l.shape {
            Shape::RoundedBox { center, .. } => (*center, l.palmar),
            Shape::Capsule { a, b, .. } => ((a + b) * 0.5, l.palmar),
        }
    }
}

/// Two unit axes spanning the plane orthogonal to the (axis-aligned) normal `n`.
fn tangent_axes(n: &V3) -> (V3, V3) {
    let i = n.iamax();
    let u = if i == 0 { V3::y() } else { V3::x() };
    let w = n.cross(&u).normalize();
    let u = w.cross(n).normalize();
    (u, w)
}

/// Largest link radius and capsule length accepted from a hand file (m): a hand, not a crane.
/// With the smallest radius, [`MIN_LINK_RADIUS`], they bound the sphere rule's spheres per link
/// (length over half a radius) to 1000.
pub const MAX_LINK_SIZE: f64 = 0.5;
/// Smallest link radius accepted from a hand file (m).
pub const MIN_LINK_RADIUS: f64 = 1e-3;

/// A link of a hand file that the sampling rules can use: finite coordinates, a capsule
/// radius in [[`MIN_LINK_RADIUS`], [`MAX_LINK_SIZE`]] and axis of non-zero length up to
/// [`MAX_LINK_SIZE`], box half extents and radius in [0, [`MAX_LINK_SIZE`]], a non-zero
/// palmar direction.
fn check_link(joint: &str, shape: &Shape, palmar: &V3, tip: Option<V3>) -> Result<()> {
    let finite = |v: &V3| v.iter().all(|x| x.is_finite());
    let radius_ok = |r: f64| (MIN_LINK_RADIUS..=MAX_LINK_SIZE).contains(&r);
    let problem = match shape {
        Shape::Capsule { a, b, radius } => {
            let len = (b - a).norm();
            if !(finite(a) && finite(b) && radius_ok(*radius)) {
                Some(format!(
                    "capsule radius {radius} m must be {MIN_LINK_RADIUS} to {MAX_LINK_SIZE} m, ends finite"
                ))
            } else if !(len > 1e-6 && len <= MAX_LINK_SIZE) {
                Some(format!(
                    "capsule axis length {len} m must be > 0 and ≤ {MAX_LINK_SIZE} m"
                ))
            } else {
                None
            }
        }
        Shape::RoundedBox { center, half, radius } => {
            // a sharp box (radius 0) is a box: no rule divides by its radius
            let size_ok = |x: &f64| (0.0..=MAX_LINK_SIZE).contains(x);
            if !(finite(center) && finite(half) && half.iter().all(size_ok) && size_ok(radius)) {
                Some(format!(
                    "rounded box: half extents and radius must be 0 to {MAX_LINK_SIZE} m (got radius {radius})"
                ))
            } else {
                None
            }
        }
    };
    let problem = problem.or_else(|| {
        let n = palmar.norm();
        (!(n > 0.5 && n.is_finite())).then(|| format!("palmar direction {palmar:?} must be a finite non-zero vector"))
    });
    let problem = problem.or_else(|| tip.filter(|t| !finite(t)).map(|_| "tip must be finite".to_string()));
    match problem {
        Some(p) => Err(Error::Hand(format!("link on joint '{joint}': {p}"))),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn default_hand_has_mano_tree() {
        let h = HandModel::default_hand();
        let names: Vec<_> = h.joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "wrist", "index1", "index2", "index3", "middle1", "middle2", "middle3", "pinky1", "pinky2", "pinky3",
                "ring1", "ring2", "ring3", "thumb1", "thumb2", "thumb3"
            ]
        );
        assert_eq!(h.ndof(), 21);
        assert!(h.contacts.len() > 120, "{}", h.contacts.len());
        for f in Finger::DIGITS {
            assert!(!h.candidates_of(f).is_empty());
        }
    }
    #[test]
    fn bad_hand_file_is_an_error() {
        assert!(HandModel::from_json_str("{}").is_err());
        assert!(HandModel::from_json_str("not json").is_err());
    }

    /// A zero radius used to make the sphere rule loop toward `usize::MAX` spheres; zero-length
    /// axes and palmar directions, huge links and non-finite numbers are errors naming the link.
    #[test]
    fn degenerate_links_are_errors() {
        let base: serde_json::Value = serde_json::from_str(DEFAULT_HAND_JSON).unwrap();
        type Edit = fn(&mut serde_json::Value);
        let cases: [(&str, Edit); 7] = [
            ("capsule radius", |l| l["shape"]["capsule"]["radius"] = 0.0.into()),
            ("capsule radius", |l| l["shape"]["capsule"]["radius"] = 2.0.into()),
            ("axis length", |l| {
                l["shape"]["capsule"]["b"] = serde_json::json!([0, 0, 0])
            }),
            ("axis length", |l| {
                l["shape"]["capsule"]["b"] = serde_json::json!([-3, 0, 0])
            }),
            ("palmar", |l| l["palmar"] = serde_json::json!([0, 0, 0])),
            ("axis length", |l| {
                l["shape"]["capsule"]["a"] = serde_json::json!([0, 0, 1e300])
            }),
            ("capsule radius", |l| l["shape"]["capsule"]["radius"] = (-0.01).into()),
        ];
        for (needle, f) in cases {
            let mut h = base.clone();
            f(&mut h["links"][1]);
            let text = h.to_string();
            let t0 = std::time::Instant::now();
            match HandModel::from_json_str(&text) {
                Ok(_) => panic!("accepted ({needle})"),
                Err(e) => assert!(
                    e.to_string().contains(needle) && e.to_string().contains("index1"),
                    "{e}"
                ),
            }
            assert!(t0.elapsed().as_secs_f64() < 1.0);
        }
        let mut h = base.clone();
        h["links"][0]["shape"]["rounded_box"]["radius"] = (-0.001).into();
        assert!(HandModel::from_json_str(&h.to_string()).is_err());
        // unknown keys, at any level, are errors naming the key (a misspelt optional key
        // used to be ignored)
        let mut h = base.clone();
        h["tips"] = true.into();
        let e = HandModel::from_json_str(&h.to_string()).unwrap_err().to_string();
        assert!(e.contains("tips"), "{e}");
        for (path, key) in [(1usize, "tip_radius"), (2, "axis_scale")] {
            let mut h = base.clone();
            match path {
                1 => h["links"][1]["tip_radius"] = 0.01.into(),
                _ => h["joints"][1]["dofs"][0]["axis_scale"] = 1.0.into(),
            }
            let e = HandModel::from_json_str(&h.to_string()).unwrap_err().to_string();
            assert!(e.contains(key), "{e}");
        }
    }
}
