//! The versioned `grasps.json` schema and atomic file writing.
//!
//! Schema `dexgrasp.grasps/1` (all poses and points in the object frame, metres, radians):
//! ```text
//! { schema, dexgrasp_version, object {name, source, parts, watertight, kind},
//!   hand {name, dof_names}, request {target, avoid, prompt, reading}, seed, num_requested,
//!   candidates_tried, config {…every weight and schedule…},
//!   grasps: [ { rank, candidate, energy, energy_terms {fc, rank, dis, pen, hpen, spen,
//!               joints, part, table}, wrist {translation, rotation (3×3 row-major),
//!               axis_angle}, joints {name: rad}, mano {global_orient, hand_pose, betas,
//!               transl, wrist_position}, contacts [{point, normal, link, finger, part,
//!               distance_mm}], metrics {max_penetration_mm, hand_in_object_mm,
//!               object_in_hand_mm, fingers_in_contact, contact_count, target_share,
//!               touches_avoided, valid} } ],
//!   timing { total_s, grid_s, optimize_s, grasps_per_second } }
//! ```
//! Everything except `timing` is byte-identical for the same inputs and seed.
use crate::error::Result;
use std::path::Path;

/// Current schema identifier.
pub const SCHEMA: &str = "dexgrasp.grasps/1";

/// Write bytes atomically: a temporary file in the same folder, then rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    crate::hand::mesh::write_atomic_impl(path, bytes)
}

use crate::config::Config;
use crate::energy::{EnergyModel, Terms};
use crate::hand::HandModel;
use crate::hand::mano::ManoParams;
use crate::metrics::{Contact, QuickMetrics};
use crate::object::Object;
use crate::object::parts::PartRequest;
use crate::optim::{GraspResult, Synthesis};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Object description in the output.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ObjectRecord {
    pub name: String,
    pub source: String,
    pub kind: String,
    pub parts: Vec<String>,
    pub watertight: bool,
    pub bbox_min: [f64; 3],
    pub bbox_max: [f64; 3],
    pub grid_spacing_m: f64,
}

/// Hand description in the output.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct HandRecord {
    pub name: String,
    pub dof_names: Vec<String>,
}

/// Wrist pose: canonical hand frame → object frame.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct WristRecord {
    /// Wrist joint position (m).
    pub translation: [f64; 3],
    /// Rotation matrix, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Same rotation as axis-angle (rad).
    pub axis_angle: [f64; 3],
}

/// One grasp.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GraspRecord {
    pub rank: usize,
    pub candidate: usize,
    pub energy: f64,
    pub energy_terms: Terms,
    pub wrist: WristRecord,
    pub joints: BTreeMap<String, f64>,
    pub mano: ManoParams,
    pub selected_contacts: Vec<usize>,
    pub contacts: Vec<Contact>,
    pub metrics: QuickMetrics,
}

/// Wall-clock figures (the only part that varies between identical runs).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Timing {
    pub total_s: f64,
    pub load_s: f64,
    pub grid_s: f64,
    pub optimize_s: f64,
    pub grasps_per_second: f64,
    pub threads: usize,
}

/// The whole `grasps.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GraspFile {
    pub schema: String,
    pub dexgrasp_version: String,
    pub object: ObjectRecord,
    pub hand: HandRecord,
    pub request: PartRequest,
    pub seed: u64,
    pub num_requested: usize,
    pub candidates_tried: usize,
    pub candidates_valid: usize,
    pub rejections: crate::optim::driver::Rejections,
    pub config: Config,
    pub grasps: Vec<GraspRecord>,
    pub timing: Timing,
}

fn arr(v: &crate::math::V3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Convert one result to its record.
pub fn grasp_record(hand: &HandModel, rank: usize, g: &GraspResult) -> GraspRecord {
    let r = &g.pose.rotation;
    GraspRecord {
        rank,
        candidate: g.candidate,
        energy: g.energy,
        energy_terms: g.terms,
        wrist: WristRecord {
            translation: arr(&g.pose.translation),
            rotation: [0, 1, 2].map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]]),
            axis_angle: arr(&crate::math::log_so3(r)),
        },
        joints: hand
            .dofs
            .iter()
            .zip(&g.pose.joints)
            .map(|(d, v)| (d.name.clone(), *v))
            .collect(),
        mano: hand.mano_params(&g.pose),
        selected_contacts: g.selected.clone(),
        contacts: g.contacts.clone(),
        metrics: g.metrics.clone(),
    }
}

/// Assemble the output file.
pub fn grasp_file(
    obj: &Object,
    model: &EnergyModel,
    req: &PartRequest,
    seed: u64,
    num: usize,
    syn: &Synthesis,
    timing: Timing,
) -> GraspFile {
    GraspFile {
        schema: SCHEMA.into(),
        dexgrasp_version: env!("CARGO_PKG_VERSION").into(),
        object: ObjectRecord {
            name: obj.name.clone(),
            source: obj.source.display().to_string(),
            kind: if obj.is_cloud() {
                "point_cloud".into()
            } else {
                "mesh".into()
            },
            parts: obj.parts.clone(),
            watertight: obj.watertight,
            bbox_min: arr(&obj.bbox.0),
            bbox_max: arr(&obj.bbox.1),
            grid_spacing_m: model.sdf.spacing,
        },
        hand: HandRecord {
            name: model.hand.name.clone(),
            dof_names: model.hand.dofs.iter().map(|d| d.name.clone()).collect(),
        },
        request: req.clone(),
        seed,
        num_requested: num,
        candidates_tried: syn.tried,
        candidates_valid: syn.valid,
        rejections: syn.rejections.clone(),
        config: model.config.clone(),
        grasps: syn
            .grasps
            .iter()
            .enumerate()
            .map(|(i, g)| grasp_record(&model.hand, i, g))
            .collect(),
        timing,
    }
}

impl GraspRecord {
    /// The pose back from its record.
    pub fn pose(&self, hand: &HandModel) -> crate::hand::HandPose {
        let r = self.wrist.rotation;
        crate::hand::HandPose {
            translation: crate::math::V3::new(
                self.wrist.translation[0],
                self.wrist.translation[1],
                self.wrist.translation[2],
            ),
            rotation: crate::math::M3::new(
                r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
            ),
            joints: hand
                .dofs
                .iter()
                .map(|d| self.joints.get(&d.name).copied().unwrap_or(d.open))
                .collect(),
        }
    }
}
