//! Removal planning: from an obstruction graph to an ordered list of objects to take out,
//! each with a grasp that fits the scene.
//!
//! **Scene-aware grasps** ([`GraspLibrary::scene_grasps`]): for an object the planner may
//! pick, `library_grasps` (the target: `target_grasps`) grasps are synthesized in its
//! frame (whole object) with the bin floor as the table plane and the bin walls and the
//! neighbours within reach as obstacles of the penetration terms (their surface points and
//! their solids, by distance grids), by the same
//! synthesis as `dexgrasp grasp` (the settle check, [`crate::eval::validate::synthesize_settled`]);
//! each is run through the articulated hold test of the field's protocol
//! ([`crate::sim::hold::hold_test`], the object alone, μ 0.6, 1 N along ±x ±y ±z); a grasp's
//! quality is `hold (0/1) + 1/(1 + energy)`. A grasp is usable when, moved to the world by
//! the object's pose, none of the hand's collision spheres penetrates the bin or an object
//! still in the bin by more than `collision_tol` (exact signed distance). When no usable
//! grasp of the target holds, another batch of `target_grasps` with its own seed
//! ([`round_seed`]) is synthesized, up to `target_rounds` batches in all.
//!
//! **Order**: let S be the target's ancestors (everything that must go before it). While S
//! is not empty, the candidates are the members of S that nothing left in S obstructs; each
//! scores `w_severity · s + w_grasp · q`, s the largest occlusion ratio it imposes on an
//! object still in S ∪ {target}, q ∈ [0, 1] half the quality of its best usable grasp;
//! candidates without a usable grasp are passed over (the plan is "blocked" when all are).
//! The best is removed (also from the collision check of later steps) and the loop repeats;
//! the last step is the target itself.
use crate::config::Config;
use crate::energy::EnergyModel;
use crate::error::Result;
use crate::hand::{HandModel, HandPose};
use crate::math::V3;
use crate::object::Object;
use crate::object::grid::Grid;
use crate::object::parts;
use crate::plan::graph::{Difficulty, Edge, Graph, Severity};
use crate::plan::scene::{Bin, ScenePose};
use crate::sim::hold::{HoldObject, HoldParams, hold_test};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};

/// Planner weights and tolerances.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct PlanParams {
    pub w_severity: f64,
    pub w_grasp: f64,
    /// Largest accepted penetration of a hand sphere into the bin or a neighbour (m).
    pub collision_tol: f64,
    /// Grasps synthesized per obstructor and scene state.
    pub library_grasps: usize,
    /// Grasps synthesized for the target (it must also pass the hold test, so more are tried).
    pub target_grasps: usize,
    /// Batches of `target_grasps` at most: a further batch (its own seed, [`round_seed`]) is
    /// synthesized while no usable grasp of the earlier ones held. 1: a single batch.
    pub target_rounds: usize,
    pub seed: u64,
}

impl Default for PlanParams {
    fn default() -> Self {
        PlanParams {
            w_severity: 1.0,
            w_grasp: 0.5,
            collision_tol: 0.003,
            library_grasps: 16,
            target_grasps: 32,
            target_rounds: 3,
            seed: 1,
        }
    }
}

/// A synthesized grasp (object frame).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct LibGrasp {
    pub pose: HandPose,
    pub energy: f64,
    pub hold: bool,
    pub quality: f64,
}

/// Scene-aware grasp synthesis for the planner (hand, optimizer settings, planner settings).
pub struct GraspLibrary {
    hand: HandModel,
    config: Config,
    params: PlanParams,
}

impl GraspLibrary {
    pub fn new(hand: HandModel, config: Config, params: PlanParams) -> GraspLibrary {
        GraspLibrary { hand, config, params }
    }

    pub fn hand(&self) -> &HandModel {
        &self.hand
    }
}

impl GraspLibrary {
    /// Scene-aware grasps of `me`: synthesized in its frame with the bin floor as the table
    /// plane, the surface points of the bin walls and of `others` within reach added to
    /// the object-into-hand penetration term ([`EnergyModel::add_obstacle_points`]) and their
    /// solids (the neighbours' distance grids, the bin's boxes) to the hand-into-object term
    /// ([`EnergyModel::set_obstacles`]); each is hold-tested; best quality first. Not cached
    /// (the scene changes). `round` picks the batch's seed ([`round_seed`] of the planner's).
    pub fn scene_grasps(
        &self,
        me: &WorldObject,
        others: &[&WorldObject],
        bin: &Bin,
        num: usize,
        round: usize,
    ) -> Result<Vec<LibGrasp>> {
        let obj = me.object;
        let (lo, hi) = obj.bbox;
        let reach = 0.12;
        let (blo, bhi) = (lo.add_scalar(-reach), hi.add_scalar(reach));
        let near = |p: &V3| (0..3).all(|k| p[k] >= blo[k] && p[k] <= bhi[k]);
        let mut pts = Vec::new();
        for o in others {
            let step = (o.object.samples.len() / 600).max(1);
            for s in o.object.samples.iter().step_by(step) {
                let q = me.pose.inverse_apply(&o.pose.apply(&s.0));
                if near(&q) {
                    pts.push(q);
                }
            }
        }
        // bin: floor and inner wall faces on a 1 cm grid (world frame)
        let (hx, hy, h) = (bin.inner[0] / 2.0, bin.inner[1] / 2.0, bin.height);
        let grid = |a: f64, b: f64| {
            let n = ((b - a) / 0.01).ceil().max(1.0) as usize;
            (0..=n).map(move |i| a + (b - a) * i as f64 / n as f64)
        };
        let mut bin_w = Vec::new();
        for x in grid(-hx, hx) {
            for y in grid(-hy, hy) {
                bin_w.push(V3::new(x, y, 0.0));
            }
            for z in grid(0.0, h) {
                bin_w.push(V3::new(x, hy, z));
                bin_w.push(V3::new(x, -hy, z));
            }
        }
        for y in grid(-hy, hy) {
            for z in grid(0.0, h) {
                bin_w.push(V3::new(hx, y, z));
                bin_w.push(V3::new(-hx, y, z));
            }
        }
        pts.extend(bin_w.iter().map(|p| me.pose.inverse_apply(p)).filter(|q| near(q)));
        // the bin floor as the table plane: world z > 0  ⇔  (Rᵀ e_z)·x > −t_z
        let n = me.pose.r().transpose() * V3::z();
        let mut config = self.config.clone();
        config.energy.table = Some([n.x, n.y, n.z, -me.pose.t().z]);
        let req = parts::resolve(obj, &[], &[], None)?;
        let mut model = EnergyModel::new(self.hand.clone(), obj, &req, config)?;
        model.add_obstacle_points(&pts);
        // and the solids themselves: the neighbours' distance grids and the bin's boxes
        let solids: Vec<(&WorldObject, (V3, f64))> = others.iter().map(|o| (*o, o.bounding_sphere())).collect();
        model.set_obstacles(reach, OBSTACLE_SPACING, |x| {
            let w = me.pose.apply(x);
            let mut d = bin.sdf(&w);
            for (o, (c, r)) in &solids {
                // the bounding sphere's distance bounds the object's from below
                if (w - c).norm() - r < d {
                    d = d.min(o.sdf.eval(&o.pose.inverse_apply(&w)).0);
                }
            }
            d
        });
        let opts = crate::optim::Options::new(num, round_seed(self.params.seed, round));
        let syn = crate::eval::validate::synthesize_settled_on(&model, obj, &req, Some(me.hold), &opts, &|_, _| {})?;
        Ok(self.hold_test(&syn, obj, me.hold))
    }

    /// The articulated hold test of each grasp's stages against the object alone.
    fn hold_test(&self, syn: &crate::optim::Synthesis, obj: &Object, sim: &HoldObject) -> Vec<LibGrasp> {
        let p = HoldParams::default();
        let mut out: Vec<LibGrasp> = syn
            .grasps
            .par_iter()
            .map(|g| {
                let st = crate::eval::bench::stage_poses(g);
                // rapier refusing the hand's joints counts as not holding; the synthesis's own
                // run of the same test (validity.hold_check) is reused where it ran
                let hold = g
                    .metrics
                    .hold_test
                    .unwrap_or_else(|| hold_test(sim, obj, &self.hand, &st, &p).is_ok_and(|r| r.held));
                LibGrasp {
                    pose: g.pose.clone(),
                    energy: g.energy,
                    hold,
                    quality: grasp_quality(hold, g.energy),
                }
            })
            .collect();
        out.sort_by(|a, b| b.quality.total_cmp(&a.quality));
        out
    }
}

/// A library grasp's quality: `hold (0/1) + 1/(1 + max(energy, 0))`, so every holding grasp
/// ranks above every other.
pub fn grasp_quality(hold: bool, energy: f64) -> f64 {
    f64::from(u8::from(hold)) + 1.0 / (1.0 + energy.max(0.0))
}

/// Seed of batch `round` of an object's scene-aware grasps: `seed` itself for the first
/// (round 0), else [`crate::math::candidate_seed`]`(seed, round)`.
pub fn round_seed(seed: u64, round: usize) -> u64 {
    if round == 0 {
        seed
    } else {
        crate::math::candidate_seed(seed, round)
    }
}

/// Spacing (m) of the scene-aware synthesis's obstacle grid ([`EnergyModel::set_obstacles`]).
pub const OBSTACLE_SPACING: f64 = 0.005;

/// An object in the planner's world: id, model, pose.
pub struct WorldObject<'a> {
    pub id: u16,
    pub object: &'a Object,
    /// Its body in the articulated hold test.
    pub hold: &'a HoldObject,
    /// Its signed-distance grid (object frame; the pose fit's, [`crate::plan::fit::FitModel`]),
    /// the obstacle it is for other objects' scene-aware grasps.
    pub sdf: &'a Grid,
    pub pose: ScenePose,
}

impl WorldObject<'_> {
    /// A sphere holding the object (world frame): its bounding box's centre and half diagonal.
    pub fn bounding_sphere(&self) -> (V3, f64) {
        let (lo, hi) = self.object.bbox;
        (self.pose.apply(&((lo + hi) / 2.0)), (hi - lo).norm() / 2.0)
    }
}

/// A grasp in the world frame.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct WorldGrasp {
    /// Index in the object's library (the target's: in its batches merged best quality
    /// first, [`best_over_rounds`]).
    pub library_index: usize,
    /// Wrist translation (m) and rotation (row-major), world frame.
    pub wrist: ScenePose,
    /// Joint angles (rad), the hand model's DoF order.
    pub joints: Vec<f64>,
    pub quality: f64,
    /// Passed the hold test in the library.
    pub hold: bool,
    /// Deepest penetration of a hand sphere into the bin or a neighbour (mm, ≥ 0).
    pub clearance_violation_mm: f64,
}

/// Hand pose of a library grasp moved to the world by the object's pose.
pub fn to_world(g: &HandPose, pose: &ScenePose) -> HandPose {
    HandPose {
        translation: pose.apply(&g.translation),
        rotation: pose.r() * g.rotation,
        joints: g.joints.clone(),
    }
}

/// Deepest penetration (m, ≥ 0) of the hand's spheres into the bin or any object of
/// `others` (world frame).
pub fn scene_penetration(hand: &HandModel, pose_w: &HandPose, bin: &Bin, others: &[&WorldObject]) -> f64 {
    let fk = hand.fk(pose_w);
    let bounds: Vec<(V3, f64)> = others.iter().map(|o| o.bounding_sphere()).collect();
    let mut worst = 0.0f64;
    for s in &hand.spheres {
        let c = fk.point(s.joint, &s.center);
        worst = worst.max(s.radius - bin.sdf(&c));
        for (o, (bc, br)) in others.iter().zip(&bounds) {
            if (c - bc).norm() > br + s.radius {
                continue;
            }
            let d = o.object.sdf(&o.pose.inverse_apply(&c));
            worst = worst.max(s.radius - d);
        }
    }
    worst.max(0.0)
}

/// Best usable grasp of `target` among `others` (those still in the bin), if any.
pub fn best_grasp(
    hand: &HandModel,
    lib: &[LibGrasp],
    target: &WorldObject,
    others: &[&WorldObject],
    bin: &Bin,
    tol: f64,
) -> Option<WorldGrasp> {
    lib.iter().enumerate().find_map(|(k, g)| {
        let pw = to_world(&g.pose, &target.pose);
        let pen = scene_penetration(hand, &pw, bin, others);
        (pen <= tol).then(|| WorldGrasp {
            library_index: k,
            wrist: ScenePose::new(&pw.rotation, &pw.translation),
            joints: pw.joints.clone(),
            quality: g.quality,
            hold: g.hold,
            clearance_violation_mm: pen * 1000.0,
        })
    })
}

/// The best usable grasp over at most `rounds` (≥ 1 drawn) batches of an object's library
/// grasps: batch `k` is drawn (`batch(k)`) only while no usable grasp of the earlier ones
/// holds, and `usable` (e.g. [`best_grasp`]) sees the batches so far merged, best quality
/// first (a stable sort, so a single batch is seen as it came). `None` when `batch` fails
/// (the caller keeps the error) or nothing is usable.
pub fn best_over_rounds(
    rounds: usize,
    batch: &mut dyn FnMut(usize) -> Option<Vec<LibGrasp>>,
    usable: &dyn Fn(&[LibGrasp]) -> Option<WorldGrasp>,
) -> Option<WorldGrasp> {
    let mut all: Vec<LibGrasp> = Vec::new();
    let mut best = None;
    for round in 0..rounds.max(1) {
        all.extend(batch(round)?);
        all.sort_by(|a, b| b.quality.total_cmp(&a.quality));
        best = usable(&all);
        if best.as_ref().is_some_and(|g| g.hold) {
            break;
        }
    }
    best
}

named_enum! {
    /// What a removed object is to the plan.
    pub enum Role {
        Obstructor = "obstructor",
        Target = "target",
    }
}

named_enum! {
    /// Planning mode.
    pub enum Mode {
        /// Depth, instance masks, camera and the object models: each visible instance's model
        /// is fitted to its masked depth ([`crate::plan::fit`]) and the fitted scene rendered.
        Perception = "perception",
        /// Depth, instance masks and camera only, no object models beyond a size prior: depth
        /// steps and completion ([`crate::plan::perceive`]).
        ModelFree = "model-free",
        /// The full 3D scene (the ground-truth graph).
        Oracle = "oracle",
    }
}

named_enum! {
    /// How planning ended.
    pub enum Status {
        /// Every step has a usable grasp.
        Ok = "ok",
        /// No usable grasp for any accessible obstructor, or for the target.
        Blocked = "blocked",
        /// The target is not in view (perception mode): nothing else is planned.
        TargetNotVisible = "target not visible",
    }
}

/// `Option<Difficulty>` written as the level's name, or `"unknown"` (target not in view).
mod difficulty_or_unknown {
    use super::Difficulty;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(d: &Option<Difficulty>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(d.map_or("unknown", |d| d.name()))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Difficulty>, D::Error> {
        let name = String::deserialize(d)?;
        if name == "unknown" {
            return Ok(None);
        }
        Difficulty::from_name(&name)
            .map(Some)
            .ok_or_else(|| serde::de::Error::custom(format!("unknown difficulty '{name}'")))
    }
}

/// One step of a plan.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Step {
    pub object: u16,
    pub name: String,
    pub role: Role,
    /// Largest occlusion ratio it imposes on what is left (0 for the target).
    pub ratio: f64,
    pub severity: Severity,
    pub score: f64,
    /// `None` when no grasp of the library fits the scene.
    pub grasp: Option<WorldGrasp>,
}

/// `plan.json` (schema `dexgrasp.plan/1`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Plan {
    pub schema: String,
    pub mode: Mode,
    pub target: u16,
    pub target_name: String,
    /// False when the target is not in view (perception mode): nothing else is planned.
    pub target_visible: bool,
    pub edges: Vec<Edge>,
    pub paths: Vec<Vec<u16>>,
    pub top_objects: Vec<u16>,
    pub k_min: usize,
    /// `None` (written "unknown") when the target is not in view.
    #[serde(with = "difficulty_or_unknown")]
    pub difficulty: Option<Difficulty>,
    pub steps: Vec<Step>,
    pub status: Status,
    /// Graph inference and ordering (ms), and the scene-aware grasp checks (ms).
    pub timing_ms: BTreeMap<String, f64>,
}

impl Plan {
    /// The difficulty's name, "unknown" when the target is not in view.
    pub fn difficulty_name(&self) -> &'static str {
        self.difficulty.map_or("unknown", |d| d.name())
    }
}

/// Ordered removal for `target` in `graph` (acyclic). `grasps(id, removed)` returns the
/// best usable grasp of object `id` once the objects in `removed` are gone. At most
/// `limit` steps are planned (closed-loop execution needs only the first).
pub fn order_removals(
    graph: &Graph,
    target: u16,
    names: &dyn Fn(u16) -> String,
    grasps: &mut dyn FnMut(u16, &BTreeSet<u16>) -> Option<WorldGrasp>,
    p: &PlanParams,
    limit: usize,
) -> (Vec<Step>, bool) {
    let mut g = graph.clone();
    let mut removed = BTreeSet::new();
    let mut steps = Vec::new();
    let mut blocked = false;
    loop {
        let anc = g.ancestors(target);
        if anc.is_empty() || steps.len() >= limit {
            break;
        }
        let set: BTreeSet<u16> = anc.iter().copied().chain([target]).collect();
        let mut best: Option<(f64, u16, f64, WorldGrasp)> = None;
        for &c in &anc {
            if g.occluders(c).iter().any(|o| set.contains(o)) {
                continue;
            }
            let sev = g
                .edges
                .iter()
                .filter(|e| e.occluder == c && set.contains(&e.occluded))
                .map(|e| e.ratio)
                .fold(0.0, f64::max);
            let Some(gr) = grasps(c, &removed) else { continue };
            let score = p.w_severity * sev + p.w_grasp * gr.quality / 2.0;
            if best.as_ref().is_none_or(|b| score > b.0) {
                best = Some((score, c, sev, gr));
            }
        }
        let Some((score, c, sev, gr)) = best else {
            blocked = true;
            break;
        };
        steps.push(Step {
            object: c,
            name: names(c),
            role: Role::Obstructor,
            ratio: sev,
            severity: Severity::of_ratio(sev),
            score,
            grasp: Some(gr),
        });
        g.remove(c);
        removed.insert(c);
    }
    if !blocked && steps.len() < limit {
        let gr = grasps(target, &removed);
        blocked = gr.is_none();
        steps.push(Step {
            object: target,
            name: names(target),
            role: Role::Target,
            ratio: 0.0,
            severity: Severity::of_ratio(0.0),
            score: gr.as_ref().map_or(0.0, |g| p.w_grasp * g.quality / 2.0),
            grasp: gr,
        });
    }
    (steps, blocked)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wg(q: f64) -> WorldGrasp {
        WorldGrasp {
            library_index: 0,
            wrist: ScenePose::new(&crate::math::M3::identity(), &V3::zeros()),
            joints: vec![],
            quality: q,
            hold: true,
            clearance_violation_mm: 0.0,
        }
    }

    #[test]
    fn target_batches_are_drawn_only_while_no_usable_grasp_holds() {
        // a grasp is usable when its energy is below 5 (a stand-in for the clearance check);
        // quality = hold + 1/(1 + energy), as the library computes it
        let lg = |hold: bool, energy: f64| LibGrasp {
            pose: HandPose {
                translation: V3::zeros(),
                rotation: crate::math::M3::identity(),
                joints: vec![],
            },
            energy,
            hold,
            quality: grasp_quality(hold, energy),
        };
        let usable = |g: &[LibGrasp]| {
            g.iter()
                .enumerate()
                .find(|(_, x)| x.energy < 5.0)
                .map(|(k, x)| WorldGrasp {
                    library_index: k,
                    hold: x.hold,
                    ..wg(x.quality)
                })
        };
        let batches = [
            vec![lg(true, 9.0), lg(false, 1.0), lg(false, 2.0)], // holds only where unusable
            vec![lg(false, 0.5), lg(true, 3.0)],
            vec![lg(true, 0.1)],
        ];
        let run = |rounds: usize| {
            let mut drawn = Vec::new();
            let mut batch = |k: usize| {
                drawn.push(k);
                Some(batches[k].clone())
            };
            let best = best_over_rounds(rounds, &mut batch, &usable);
            (best, drawn)
        };
        // one batch: the best usable one, which does not hold
        let (b, drawn) = run(1);
        let b = b.unwrap();
        assert_eq!(drawn, vec![0]);
        assert!(!b.hold);
        assert_eq!(b.library_index, 1);
        // 0 rounds draws one batch all the same
        assert_eq!(run(0).1, vec![0]);
        // the second batch has a usable holding grasp: the third is never drawn, and in the
        // merged list it comes first (quality 1.25, then the unusable holding one, 1.1)
        let (b, drawn) = run(3);
        let b = b.unwrap();
        assert_eq!(drawn, vec![0, 1]);
        assert!(b.hold);
        assert_eq!(b.library_index, 0);
        assert!((b.quality - (1.0 + 1.0 / 4.0)).abs() < 1e-12);
        // a batch that fails ends the search
        let mut failing = |k: usize| (k == 0).then(|| batches[0].clone());
        assert!(best_over_rounds(3, &mut failing, &usable).is_none());
        // nothing usable at all
        let mut bad = |_: usize| Some(vec![lg(true, 9.0)]);
        assert!(best_over_rounds(2, &mut bad, &usable).is_none());
    }

    #[test]
    fn order_takes_accessible_obstructors_by_severity_and_skips_ungraspable_ones() {
        // 3 → 2 → 1 (target), 4 → 1 heavily, 5 → 1 slightly but 5 has no grasp at first
        let g = Graph {
            nodes: vec![1, 2, 3, 4, 5],
            edges: vec![
                Edge::new(3, 2, 0.3, None),
                Edge::new(2, 1, 0.2, None),
                Edge::new(4, 1, 0.8, None),
                Edge::new(5, 1, 0.05, None),
            ],
        };
        let mut grasps = |id: u16, removed: &BTreeSet<u16>| -> Option<WorldGrasp> {
            // 5 becomes graspable once 4 is gone
            if id == 5 && !removed.contains(&4) {
                None
            } else {
                Some(wg(1.0))
            }
        };
        let (steps, blocked) = order_removals(
            &g,
            1,
            &|i| format!("o{i}"),
            &mut grasps,
            &PlanParams::default(),
            usize::MAX,
        );
        let order: Vec<u16> = steps.iter().map(|s| s.object).collect();
        assert!(!blocked);
        assert_eq!(order, vec![4, 3, 2, 5, 1]);
        assert_eq!(steps[0].severity, Severity::Heavily);
        assert_eq!(steps.last().map(|s| s.role), Some(Role::Target));
        // nothing graspable: blocked, no target step
        let mut none = |_: u16, _: &BTreeSet<u16>| -> Option<WorldGrasp> { None };
        let (steps, blocked) = order_removals(
            &g,
            1,
            &|i| format!("o{i}"),
            &mut none,
            &PlanParams::default(),
            usize::MAX,
        );
        assert!(blocked && steps.is_empty());
    }
}
