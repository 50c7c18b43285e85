//! Evaluate finished grasps: every metric of [`super::metrics`], the articulated hold test of
//! [`crate::sim::hold`] (`sim_success_rate`) and the rigid legacy tests of [`crate::sim::rigid`],
//! per grasp and summarized.
use super::metrics::{Diversity, Voxels, diversity, intersection_volume_cm3, q1_and_residual};
use crate::config::ValidityParams;
use crate::energy::grid_spacing;
use crate::hand::{HandModel, HandPose};
use crate::object::Object;
use crate::object::grid::Grid;
use crate::object::parts::PartRequest;
use crate::sim::hold::{HoldObject, HoldParams, HoldResult, StagePoses, hold_test};
use crate::sim::rigid::{SimObject, SimParams, SimResult, simulate_grasp};
use crate::validity::{Contact, MetricContext, QuickMetrics, quick_metrics};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Evaluation settings.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct EvalParams {
    /// Voxel pitch for intersection volume (m).
    pub voxel_pitch: f64,
    /// Friction coefficient of the Q1 cones.
    pub q1_friction: f64,
    /// K-means clusters of the diversity figure.
    pub clusters: usize,
    /// Run the physics tests.
    pub physics: bool,
    /// The rigid legacy tests (static hand, gravity, DexGraspNet-style).
    pub sim: SimParams,
    /// The articulated hold test (DexGraspBench protocol): `sim_success_rate`.
    pub hold: HoldParams,
}

impl Default for EvalParams {
    fn default() -> Self {
        EvalParams {
            voxel_pitch: 0.005,
            q1_friction: 0.5,
            clusters: 20,
            physics: true,
            sim: SimParams::default(),
            hold: HoldParams::default(),
        }
    }
}

/// Metrics of one grasp.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GraspEval {
    pub penetration_depth_mm: f64,
    pub object_in_hand_mm: f64,
    pub intersection_volume_cm3: f64,
    pub in_contact: bool,
    pub fingers_in_contact: usize,
    pub part_accuracy: f64,
    pub touches_avoided: bool,
    pub q1: f64,
    pub fc_residual: f64,
    /// Rigid legacy tests (static hand).
    pub sim: Option<SimResult>,
    /// Articulated hold test of the three stages.
    pub hold: Option<HoldResult>,
}

/// Aggregates over the grasps of one evaluation.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct EvalSummary {
    pub grasps: usize,
    /// Share held by the articulated hold test (5 cm / 15°, six pushes).
    pub sim_success_rate: Option<f64>,
    /// The same at 2 cm.
    pub sim_success_rate_2cm: Option<f64>,
    /// Share held by the rigid legacy test ([`crate::sim::rigid`]).
    pub rigid_success_rate: Option<f64>,
    /// GraspTTA simulation displacement of the rigid legacy test (cm).
    pub sim_displacement_cm_mean: Option<f64>,
    pub penetration_depth_mm_mean: f64,
    pub intersection_volume_cm3_mean: f64,
    pub contact_ratio: f64,
    pub part_accuracy: f64,
    pub avoided_touch_rate: f64,
    pub q1_mean: f64,
    pub fc_residual_mean: f64,
    pub diversity: Diversity,
}

/// Precomputed evaluation context of one object.
pub struct Evaluator<'a> {
    pub hand: &'a HandModel,
    pub obj: &'a Object,
    pub req: PartRequest,
    pub params: EvalParams,
    grid: Grid,
    mctx: MetricContext,
    voxels: Voxels,
    sim: Option<SimObject>,
    hold: Option<HoldObject>,
    /// Why physics is unavailable, if it is.
    pub sim_note: Option<String>,
}

impl<'a> Evaluator<'a> {
    /// Prepare (grid for the metric pre-filter, voxels, convex decomposition).
    pub fn new(hand: &'a HandModel, obj: &'a Object, req: PartRequest, params: EvalParams) -> Evaluator<'a> {
        let cfg = crate::config::Config::default();
        let m = cfg.energy.grid_margin;
        let grid = Grid::build(
            obj.bbox.0.add_scalar(-m),
            obj.bbox.1.add_scalar(m),
            grid_spacing(obj, &cfg),
            |p| obj.sdf(p),
        );
        let (sim, hold, sim_note) = if params.physics {
            let built = params
                .hold
                .validate()
                .and_then(|_| SimObject::new(obj, &params.sim))
                .and_then(|s| Ok((s, HoldObject::new(obj, &params.hold)?)));
            match built {
                Ok((s, h)) => (Some(s), Some(h), None),
                Err(e) => (None, None, Some(e.to_string())),
            }
        } else {
            (None, None, Some("physics disabled".into()))
        };
        Evaluator {
            hand,
            obj,
            mctx: MetricContext::new(hand, obj),
            voxels: Voxels::new(obj, params.voxel_pitch),
            req,
            params,
            grid,
            sim,
            hold,
            sim_note,
        }
    }

    /// The quick metrics and contacts of a pose against this evaluator's object.
    pub fn quick_metrics(&self, pose: &HandPose, v: &ValidityParams) -> (QuickMetrics, Vec<Contact>) {
        let fk = self.hand.fk(pose);
        quick_metrics(
            self.hand,
            &fk,
            &pose.joints,
            self.obj,
            &self.grid,
            &self.req,
            &self.mctx,
            v,
        )
    }

    /// Evaluate one grasp (metrics at its grasp stage; the hold test runs all three).
    pub fn grasp(&self, st: &StagePoses) -> GraspEval {
        let pose = &st.grasp;
        let fk = self.hand.fk(pose);
        let (qm, contacts) = self.quick_metrics(pose, &ValidityParams::default());
        let rho = 0.5 * (self.obj.bbox.1 - self.obj.bbox.0).norm();
        let (q1, fc_residual) = q1_and_residual(&contacts, &self.obj.center, rho, self.params.q1_friction);
        let sim = self
            .sim
            .as_ref()
            .map(|s| simulate_grasp(s, self.hand, &fk, &contacts, qm.max_penetration_mm, &self.params.sim));
        // the settings were checked in `new`; a test that still cannot run (a hand whose
        // joints rapier refuses) is reported as not run (None), never as a failed hold
        let hold = self
            .hold
            .as_ref()
            .and_then(|h| hold_test(h, self.obj, self.hand, st, &self.params.hold).ok());
        GraspEval {
            penetration_depth_mm: qm.hand_in_object_mm,
            object_in_hand_mm: qm.object_in_hand_mm,
            intersection_volume_cm3: intersection_volume_cm3(self.hand, &fk, &self.voxels),
            in_contact: qm.contact_count > 0,
            fingers_in_contact: qm.fingers_in_contact,
            part_accuracy: qm.target_share,
            touches_avoided: qm.touches_avoided,
            q1,
            fc_residual,
            sim,
            hold,
        }
    }

    /// Evaluate many grasps in parallel (order kept) and summarize.
    pub fn all(&self, grasps: &[StagePoses]) -> (Vec<GraspEval>, EvalSummary) {
        let evals: Vec<GraspEval> = grasps.par_iter().map(|p| self.grasp(p)).collect();
        let poses: Vec<HandPose> = grasps.iter().map(|g| g.grasp.clone()).collect();
        let s = summarize(&evals, diversity(self.hand, &poses, self.params.clusters, 0));
        (evals, s)
    }
}

/// Means over grasps.
pub fn summarize(e: &[GraspEval], diversity: Diversity) -> EvalSummary {
    let n = e.len().max(1) as f64;
    let mean = |f: &dyn Fn(&GraspEval) -> f64| e.iter().map(f).sum::<f64>() / n;
    let sims: Vec<&SimResult> = e.iter().filter_map(|g| g.sim.as_ref()).collect();
    let ns = sims.len();
    let holds: Vec<&HoldResult> = e.iter().filter_map(|g| g.hold.as_ref()).collect();
    let nh = holds.len();
    EvalSummary {
        grasps: e.len(),
        sim_success_rate: (nh > 0).then(|| holds.iter().filter(|s| s.held).count() as f64 / nh as f64),
        sim_success_rate_2cm: (nh > 0).then(|| holds.iter().filter(|s| s.held_strict).count() as f64 / nh as f64),
        rigid_success_rate: (ns > 0).then(|| sims.iter().filter(|s| s.hold_success).count() as f64 / ns as f64),
        sim_displacement_cm_mean: (ns > 0).then(|| sims.iter().map(|s| s.displacement_cm).sum::<f64>() / ns as f64),
        penetration_depth_mm_mean: mean(&|g| g.penetration_depth_mm),
        intersection_volume_cm3_mean: mean(&|g| g.intersection_volume_cm3),
        contact_ratio: mean(&|g| g.in_contact as u8 as f64),
        part_accuracy: mean(&|g| g.part_accuracy),
        avoided_touch_rate: mean(&|g| g.touches_avoided as u8 as f64),
        q1_mean: mean(&|g| g.q1),
        fc_residual_mean: mean(&|g| g.fc_residual),
        diversity,
    }
}
