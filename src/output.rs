//! The versioned `grasps.json` schema and atomic file writing.
//!
//! Schema `dexgrasp.grasps/3` (all poses and points in the object frame, metres, radians;
//! version 2 added `pregrasp`, `squeeze`, `contact_forces`, `force_residual` and
//! `pregrasp_clearance_mm` per grasp, [`crate::optim::stages`]; version 3 the energy term
//! `cone`, `load_residual` and `holds` in each grasp's metrics, `load_residual` per grasp
//! and `candidates_holding`; `candidates_children`, `candidates_children_holding` and
//! `parent` per grasp, absent unless the grasp is a child of a holding one,
//! [`crate::config::ReseedParams`], read as 0 / absent from older files):
//! ```text
//! { schema, dexgrasp_version, object {name, source, parts, watertight, kind},
//!   hand {name, dof_names}, request {target, avoid, prompt, reading}, seed, num_requested,
//!   candidates_tried, candidates_valid, candidates_holding, candidates_children,
//!   candidates_children_holding, rejections,
//!   config {…every weight and schedule…},
//!   grasps: [ { rank, candidate, parent?, energy, energy_terms {fc, cone, rank, dis, pen, hpen, spen,
//!               joints, part, table}, wrist {translation, rotation (3×3 row-major),
//!               axis_angle}, joints {name: rad}, mano? {global_orient, hand_pose, betas,
//!               transl, wrist_position} (MANO-layout hands only), contacts [{point, normal, link, finger, part,
//!               distance_mm}], metrics {max_penetration_mm, hand_in_object_mm,
//!               object_in_hand_mm, fingers_in_contact, contact_count, target_share,
//!               touches_avoided, joints_in_limits, load_residual, valid, holds,
//!               settle_mm?, settle_deg?, hold_test?,
//!               hold_directions?},
//!               pregrasp {wrist {translation, rotation}, joints {name: rad}},
//!               squeeze {wrist {translation, rotation}, joints {name: rad}},
//!               contact_forces [[fx, fy, fz] N, one per contact], force_residual,
//!               load_residual, pregrasp_clearance_mm, hold? } ],
//!   validation? { object, tested, held, held_2cm, params },
//!   timing { total_s, grid_s, optimize_s, grasps_per_second } }
//! ```
//! `hold` (per grasp, [`crate::sim::hold::HoldResult`]) and `validation` are written only by
//! `grasp --validate`, which keeps the grasps that held the articulated hold test; readers of
//! version 3 without them take them as absent.
//! Everything except `timing` is byte-identical for the same inputs and seed.

/// Current schema identifier.
pub const SCHEMA: &str = "dexgrasp.grasps/3";

pub use crate::atomic::write_atomic;
use crate::error::{Error, Result};
use std::path::Path;

use crate::config::Config;
use crate::energy::{EnergyModel, Terms};
use crate::hand::HandModel;
use crate::hand::mano::ManoParams;
use crate::object::Object;
use crate::object::parts::PartRequest;
use crate::optim::{GraspResult, Synthesis};
use crate::validity::{Contact, QuickMetrics};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Object description in the output.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObjectRecord {
    pub name: String,
    pub source: String,
    pub kind: String,
    pub parts: Vec<String>,
    pub watertight: bool,
    pub bbox_min: [f64; 3],
    pub bbox_max: [f64; 3],
    pub grid_spacing_m: f64,
    /// Point clouds: isolated samples dropped at loading (stray depth points).
    #[serde(default)]
    pub outliers_removed: usize,
    /// An unlabelled cloud whose parts the segmenter predicted (`learn::segment`): which
    /// checkpoint, and per predicted part its points and mean confidence.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub predicted_parts: Option<PredictedParts>,
    /// A one-view cloud with a known camera: how its unseen side was modelled
    /// ([`crate::object::unseen`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unseen: Option<UnseenRecord>,
}

/// The unseen-side model of a one-view cloud (object frame, metres).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct UnseenRecord {
    /// `mirror` or `open` ([`crate::object::unseen::Unseen`]).
    pub model: String,
    pub camera: [f64; 3],
    /// Points observed (after outlier removal) and points added behind them.
    pub observed: usize,
    pub added: usize,
    /// Silhouette points the mid-plane was fitted to.
    pub silhouette: usize,
    /// The centre the view was reflected through (mirror only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre: Option<[f64; 3]>,
    /// The mid-plane `n · p = offset`, `n` toward the camera (mirror only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane_normal: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane_offset_m: Option<f64>,
}

impl UnseenRecord {
    /// The record of an object's completion.
    pub fn of(c: &crate::object::unseen::Completion) -> UnseenRecord {
        UnseenRecord {
            model: c.model.name().into(),
            camera: arr(&c.camera),
            observed: c.observed,
            added: c.added,
            silhouette: c.silhouette,
            centre: c.centre.map(|x| arr(&x)),
            plane_normal: c.plane.map(|(n, _)| arr(&n)),
            plane_offset_m: c.plane.map(|(_, o)| o),
        }
    }
}

/// Part labels predicted for an unlabelled cloud.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PredictedParts {
    /// `bundled` or the checkpoint's path.
    pub model: String,
    pub parts: Vec<PredictedPart>,
}

/// One predicted part.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PredictedPart {
    pub name: String,
    pub points: usize,
    /// Mean over its points of the largest class probability.
    pub mean_confidence: f64,
}

/// Hand description in the output.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HandRecord {
    pub name: String,
    pub dof_names: Vec<String>,
}

/// Wrist pose: canonical hand frame → object frame.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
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
#[serde(deny_unknown_fields)]
pub struct GraspRecord {
    pub rank: usize,
    pub candidate: usize,
    /// The holding candidate this grasp started from, when it is a child of one
    /// ([`crate::config::ReseedParams`]); absent for a hull or proposer start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<usize>,
    pub energy: f64,
    pub energy_terms: Terms,
    pub wrist: WristRecord,
    pub joints: BTreeMap<String, f64>,
    /// MANO parameters of the grasp, for hands in MANO's joint layout (the open hand, a MANO
    /// file's); absent for robot hands, whose `joints` drive them directly.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mano: Option<ManoParams>,
    pub selected_contacts: Vec<usize>,
    pub contacts: Vec<Contact>,
    pub metrics: QuickMetrics,
    /// Hand backed off and opened: where a test or a robot starts.
    pub pregrasp: StageRecord,
    /// The position-controller target that presses with `contact_forces`.
    pub squeeze: StageRecord,
    /// Force of the hand on the object at each of `contacts` (N, object frame).
    pub contact_forces: Vec<[f64; 3]>,
    /// Relative net-wrench residual of those forces (0: the contacts balance each other).
    pub force_residual: f64,
    /// Largest relative residual of the six hold-test loads, the same as
    /// `metrics.load_residual` ([`crate::optim::stages::load_residual`]).
    pub load_residual: f64,
    /// Smallest distance of the pregrasp hand to the object (mm; negative = penetrating).
    pub pregrasp_clearance_mm: f64,
    /// The articulated hold test's result, present when `grasp --validate` ran it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold: Option<crate::sim::hold::HoldResult>,
}

/// Wrist pose of a stage: translation (m) and rotation (3×3 row-major, canonical hand frame →
/// object frame), as in [`WristRecord`].
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StageWrist {
    pub translation: [f64; 3],
    pub rotation: [[f64; 3]; 3],
}

/// One stage of a grasp: wrist and joints (rad per DoF name).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StageRecord {
    pub wrist: StageWrist,
    pub joints: BTreeMap<String, f64>,
}

impl StageRecord {
    /// Record of a pose.
    pub fn new(hand: &HandModel, p: &crate::hand::HandPose) -> StageRecord {
        StageRecord {
            wrist: StageWrist {
                translation: arr(&p.translation),
                rotation: crate::math::to_rows(&p.rotation),
            },
            joints: joint_map(hand, &p.joints),
        }
    }
    /// The pose back (DoFs missing from the record take the open pose).
    pub fn pose(&self, hand: &HandModel) -> crate::hand::HandPose {
        pose_from(hand, &self.wrist.translation, &self.wrist.rotation, &self.joints)
    }
}

fn joint_map(hand: &HandModel, q: &[f64]) -> BTreeMap<String, f64> {
    hand.dofs.iter().zip(q).map(|(d, v)| (d.name.clone(), *v)).collect()
}

fn pose_from(
    hand: &HandModel,
    t: &[f64; 3],
    r: &[[f64; 3]; 3],
    joints: &BTreeMap<String, f64>,
) -> crate::hand::HandPose {
    crate::hand::HandPose {
        translation: crate::math::V3::new(t[0], t[1], t[2]),
        rotation: crate::math::from_rows(r),
        joints: hand
            .dofs
            .iter()
            .map(|d| joints.get(&d.name).copied().unwrap_or(d.open))
            .collect(),
    }
}

/// What `grasp --validate` did: the articulated hold test ([`crate::sim::hold`]) of every
/// valid candidate, run in the candidate loop until `num_requested` held (or the candidate
/// budget ran out); only holding grasps are kept in `grasps`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Validation {
    /// The mesh the test ran against.
    pub object: String,
    /// Valid candidates tested.
    pub tested: usize,
    /// Of those, held (the best `num_requested` of them are written).
    pub held: usize,
    /// Held at the strict 2 cm threshold.
    pub held_2cm: usize,
    pub params: crate::sim::hold::HoldParams,
}

/// Wall-clock figures (the only part that varies between identical runs).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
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
#[serde(deny_unknown_fields)]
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
    /// Valid candidates predicted to hold (`metrics.holds`: the load check, and the settle
    /// check on meshes; `grasp --validate`: the candidates that held).
    pub candidates_holding: usize,
    /// Candidates started from a holding grasp ([`crate::config::ReseedParams`]) and how
    /// many of those hold (absent in files of older versions: 0).
    #[serde(default)]
    pub candidates_children: usize,
    #[serde(default)]
    pub candidates_children_holding: usize,
    pub rejections: crate::optim::driver::Rejections,
    pub config: Config,
    pub grasps: Vec<GraspRecord>,
    /// Present when `grasp --validate` hold-tested the grasps: only holding ones are listed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<Validation>,
    /// Who gave the optimizer its initial poses (absent in files of older versions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub proposer: Option<ProposerRecord>,
    pub timing: Timing,
}

impl GraspFile {
    /// Read a `grasps.json`: its text and the parsed file. A file of another schema gets
    /// that said before the field-by-field parse (unknown keys are rejected).
    pub fn read(path: &Path) -> Result<(String, GraspFile)> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        if let Ok(v) = serde_json::from_str::<serde_json::Value>(&text)
            && let Some(sch) = v.get("schema").and_then(|s| s.as_str())
            && sch != SCHEMA
        {
            return Err(Error::malformed(
                "grasps file",
                path,
                format!("schema '{sch}', this dexgrasp reads '{SCHEMA}' (regenerate the file with `dexgrasp grasp`)"),
            ));
        }
        let file = serde_json::from_str(&text).map_err(|e| Error::malformed("grasps file", path, e.to_string()))?;
        Ok((text, file))
    }
}

/// The proposer of a run: `hull` (the geometric initialization) or a learned model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProposerRecord {
    /// `hull`, `cvae` or `diffusion`.
    pub name: String,
    /// The checkpoint (`bundled:<kind>` for the one built in).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// Annealing iterations per candidate (the tail of the schedule) when shortened.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refine_steps: Option<usize>,
}

fn arr(v: &crate::math::V3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Convert one result to its record.
pub fn grasp_record(hand: &HandModel, rank: usize, g: &GraspResult) -> GraspRecord {
    let r = &g.pose.rotation;
    let st = g.stages.as_ref();
    GraspRecord {
        rank,
        candidate: g.candidate,
        parent: g.parent,
        energy: g.energy,
        energy_terms: g.terms,
        wrist: WristRecord {
            translation: arr(&g.pose.translation),
            rotation: crate::math::to_rows(r),
            axis_angle: arr(&crate::math::log_so3(r)),
        },
        joints: joint_map(hand, &g.pose.joints),
        mano: hand.mano_layout.then(|| hand.mano_params(&g.pose)),
        selected_contacts: g.selected.clone(),
        contacts: g.contacts.clone(),
        metrics: g.metrics.clone(),
        pregrasp: StageRecord::new(hand, st.map_or(&g.pose, |s| &s.pregrasp)),
        squeeze: StageRecord::new(hand, st.map_or(&g.pose, |s| &s.squeeze)),
        contact_forces: st.map_or_else(Vec::new, |s| s.forces.iter().map(arr).collect()),
        force_residual: st.map_or(1.0, |s| s.force_residual),
        load_residual: g.metrics.load_residual,
        pregrasp_clearance_mm: st.map_or(0.0, |s| s.pregrasp_clearance * 1e3),
        hold: None,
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
            outliers_removed: obj.outliers_removed,
            predicted_parts: None,
            unseen: obj.unseen.as_ref().map(UnseenRecord::of),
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
        candidates_holding: syn.holding,
        candidates_children: syn.children,
        candidates_children_holding: syn.children_holding,
        rejections: syn.rejections.clone(),
        config: model.config.clone(),
        grasps: syn
            .grasps
            .iter()
            .enumerate()
            .map(|(i, g)| grasp_record(&model.hand, i, g))
            .collect(),
        validation: None,
        proposer: None,
        timing,
    }
}

impl GraspRecord {
    /// The pose back from its record.
    pub fn pose(&self, hand: &HandModel) -> crate::hand::HandPose {
        pose_from(hand, &self.wrist.translation, &self.wrist.rotation, &self.joints)
    }

    /// The three stages back, as the hold test runs them.
    pub fn stage_poses(&self, hand: &HandModel) -> crate::sim::hold::StagePoses {
        crate::sim::hold::StagePoses {
            pregrasp: self.pregrasp.pose(hand),
            grasp: self.pose(hand),
            squeeze: self.squeeze.pose(hand),
        }
    }
}
