//! Quick per-grasp validity checks from exact distances (not the grids): penetration both
//! ways, contacts per link, digits in contact, share of contacts on the target part. (The
//! field's evaluation metrics are [`crate::eval::metrics`].)
use crate::config::ValidityParams;
use crate::hand::{Finger, Fk, HandModel};
use crate::math::V3;
use crate::object::Object;
use crate::object::grid::Grid;
use crate::object::parts::PartRequest;
use serde::{Deserialize, Serialize};

/// One contact: the link's hand-surface point nearest the object, when within the contact distance.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Hand surface point, object frame (m).
    pub point: [f64; 3],
    /// Object outward normal at the closest object point.
    pub normal: [f64; 3],
    /// Link index in the hand model and its joint name.
    pub link: usize,
    pub joint: String,
    pub finger: Finger,
    /// Object part name at the closest object point.
    pub part: String,
    /// Signed distance of the hand point to the object (mm; negative = inside).
    pub distance_mm: f64,
}

/// Metrics of one grasp.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct QuickMetrics {
    /// max(hand_in_object_mm, object_in_hand_mm).
    pub max_penetration_mm: f64,
    /// Deepest hand surface sample inside the object (mm, ≥ 0).
    pub hand_in_object_mm: f64,
    /// Deepest object surface sample inside the hand (mm, ≥ 0).
    pub object_in_hand_mm: f64,
    /// Digits (thumb and fingers, not the palm) with a contact.
    pub fingers_in_contact: usize,
    pub contact_count: usize,
    /// Share of contacts whose object part is a target part (1 for whole-object requests).
    pub target_share: f64,
    /// Any contact on an avoided part.
    pub touches_avoided: bool,
    /// All joints within limits (always true for returned grasps).
    pub joints_in_limits: bool,
    /// Largest relative residual of the hold test's six loads over these contacts
    /// ([`crate::optim::stages::load_residual`]); 1 until computed.
    pub load_residual: f64,
    /// Passes the validity thresholds.
    pub valid: bool,
    /// Valid and predicted to hold (set by the driver; false until then):
    /// `load_residual ≤ validity.max_load_residual`, or where the settle check ran
    /// `≤ max_load_residual_settled` and settled within `max_settle_mm` / `max_settle_deg`.
    pub holds: bool,
    /// The object's displacement at the end of the squeeze, before any load (mm), when the
    /// settle check ran ([`crate::optim::Screen`]; candidates that passed the load check).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_mm: Option<f64>,
    /// The object's rotation at the end of the squeeze (degrees), with `settle_mm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_deg: Option<f64>,
    /// Outcome of the whole articulated hold test (`sim::hold::hold_test`), when it ran in
    /// the loop (`validity.hold_check`: candidates that passed the load and settle checks).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold_test: Option<bool>,
    /// With `hold_test`: the push directions (+x, −x, +y, −y, +z, −z, in that order) the
    /// object held before the first failure, 0–6
    /// ([`crate::sim::hold::HoldResult::directions_held`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold_directions: Option<u8>,
    /// With a scene (a table plane or obstacles, [`crate::energy::EnergyModel::set_obstacles`]):
    /// the deepest hand sphere below the table or inside an obstacle (mm, ≥ 0, by the
    /// obstacle grid); valid grasps have at most `validity.max_scene_penetration_mm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene_penetration_mm: Option<f64>,
}

/// Precomputed hand surface samples per link (joint frame) for metrics.
#[derive(Debug, Clone)]
pub struct MetricContext {
    pub link_points: Vec<Vec<crate::math::V3>>,
    obj_points: Vec<V3>,
}

impl MetricContext {
    /// Sample every link's closed mesh (vertices, subdivision 3).
    pub fn new(hand: &HandModel, obj: &Object) -> MetricContext {
        let link_points = (0..hand.links.len())
            .map(|l| hand.link_mesh_local(l, 3).vertices)
            .collect();
        MetricContext {
            link_points,
            obj_points: obj.samples.iter().map(|s| s.0).collect(),
        }
    }
}

/// Each link's surface sample nearest the object, when within `within` (m) of it: (link index,
/// the sample in the object frame, its exact closest object point). Samples farther than 1 cm
/// by the grid `sdf` are skipped (so links farther than that are never reported).
pub fn link_contacts(
    hand: &HandModel,
    fk: &Fk,
    obj: &Object,
    sdf: &Grid,
    ctx: &MetricContext,
    within: f64,
) -> Vec<(usize, V3, crate::object::Closest)> {
    let mut out = Vec::new();
    for (li, pts) in ctx.link_points.iter().enumerate() {
        let link = &hand.links[li];
        let mut best: Option<(V3, crate::object::Closest)> = None;
        for p in pts {
            let x = fk.point(link.joint, p);
            if sdf.eval(&x).0 > 0.01 {
                continue;
            }
            let c = obj.closest(&x);
            if best.as_ref().is_none_or(|b| c.distance < b.1.distance) {
                best = Some((x, c));
            }
        }
        if let Some((x, c)) = best
            && c.distance <= within
        {
            out.push((li, x, c));
        }
    }
    out
}

/// Compute the metrics of a posed hand. `sdf` (the optimizer's grid) only pre-filters which
/// hand points get an exact query (those within 1 cm by the grid).
#[allow(clippy::too_many_arguments)]
pub fn quick_metrics(
    hand: &HandModel,
    fk: &Fk,
    theta: &[f64],
    obj: &Object,
    sdf: &Grid,
    req: &PartRequest,
    ctx: &MetricContext,
    v: &ValidityParams,
) -> (QuickMetrics, Vec<Contact>) {
    let mut hand_in = 0.0f64;
    let mut contacts = Vec::new();
    let tmask = req.target_mask(obj);
    let amask = req.avoid_mask(obj);
    let cd = v.contact_mm * 1e-3;
    for (li, x, c) in link_contacts(hand, fk, obj, sdf, ctx, f64::INFINITY) {
        hand_in = hand_in.max(-c.distance);
        if c.distance <= cd {
            let link = &hand.links[li];
            contacts.push(Contact {
                point: [x.x, x.y, x.z],
                normal: [c.normal.x, c.normal.y, c.normal.z],
                link: li,
                joint: hand.joints[link.joint].name.clone(),
                finger: link.finger,
                part: obj.parts[c.part].clone(),
                distance_mm: c.distance * 1e3,
            });
        }
    }
    // object samples inside the hand
    let mut obj_in = 0.0f64;
    for link in &hand.links {
        let (lo, hi) = crate::hand::geometry::link_aabb(fk, link, 0.0);
        for y in &ctx.obj_points {
            if y.x < lo.x || y.y < lo.y || y.z < lo.z || y.x > hi.x || y.y > hi.y || y.z > hi.z {
                continue;
            }
            let (d, _) = crate::hand::geometry::link_sdf(fk, link, y);
            obj_in = obj_in.max(-d);
        }
    }
    let mut digits: Vec<Finger> = contacts
        .iter()
        .map(|c| c.finger)
        .filter(|f| *f != Finger::Palm)
        .collect();
    digits.sort_by_key(|f| *f as u8);
    digits.dedup();
    let on_target = contacts
        .iter()
        .filter(|c| obj.part_index(&c.part).map(|i| tmask[i]).unwrap_or(false))
        .count();
    let touches_avoided = contacts
        .iter()
        .any(|c| obj.part_index(&c.part).map(|i| amask[i]).unwrap_or(false));
    let target_share = if contacts.is_empty() {
        0.0
    } else {
        on_target as f64 / contacts.len() as f64
    };
    let joints_in_limits = hand
        .dofs
        .iter()
        .zip(theta)
        .all(|(d, t)| *t >= d.lo - 1e-12 && *t <= d.hi + 1e-12);
    let max_pen = hand_in.max(obj_in) * 1e3;
    let partial = tmask.iter().any(|t| !t);
    let valid = max_pen <= v.max_penetration_mm
        && digits.len() >= v.min_fingers
        && joints_in_limits
        && !touches_avoided
        && (!partial || target_share >= v.min_target_share);
    (
        QuickMetrics {
            max_penetration_mm: max_pen,
            hand_in_object_mm: hand_in * 1e3,
            object_in_hand_mm: obj_in * 1e3,
            fingers_in_contact: digits.len(),
            contact_count: contacts.len(),
            target_share,
            touches_avoided,
            joints_in_limits,
            load_residual: 1.0,
            valid,
            holds: false,
            settle_mm: None,
            settle_deg: None,
            hold_test: None,
            hold_directions: None,
            scene_penetration_mm: None,
        },
        contacts,
    )
}

/// Smallest signed distance (m) from the hand's spheres to the object's surface (negative:
/// the hand penetrates), from the object's exact distance.
pub fn hand_clearance(hand: &HandModel, pose: &crate::hand::HandPose, obj: &Object) -> f64 {
    let fk = hand.fk(pose);
    hand.spheres
        .iter()
        .map(|s| obj.closest(&fk.point(s.joint, &s.center)).distance - s.radius)
        .fold(f64::INFINITY, f64::min)
}
