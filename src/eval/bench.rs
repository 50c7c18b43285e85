//! `dexgrasp bench`: synthesis on every object of a set, with per-object results written
//! as soon as each object finishes (`DIR/objects/<k>.json`), so a killed run resumes
//! without redoing finished objects (a result is reused only for the same object, part,
//! grasp count, seed, settings, hand, program version and object file contents). Then `summary.json`, `per_object.csv`, `report.md` and
//! PNG plots. Every returned grasp is evaluated with [`super::evaluate`] (physics included).
//!
//! Figures (all from exact distances, see [`crate::validity`]):
//! - over returned grasps: median and mean of max penetration (either direction, mm),
//!   share with ≥ 3 digits in contact, share with ≥ 80 % of contacts on the target part,
//!   share with both, joints always within limits;
//! - over all candidates tried: the share that passed the validity thresholds (yield);
//! - speed: returned grasps / (grid build + optimization time), pooled over objects.
use super::evaluate::{EvalParams, EvalSummary, Evaluator, GraspEval};
use super::set::{FNV_OFFSET, SetEntry, check_shard, fnv1a, in_shard, read_set};
use crate::config::Config;
use crate::energy::EnergyModel;
use crate::error::{Error, Result};
use crate::hand::HandModel;
use crate::object::{Object, parts};
use crate::output::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

/// Per-object result.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ObjectResult {
    /// Hash of (num, seed, config, evaluation settings, proposer, hand, program version, the
    /// object's file contents): a cached result is reused only under the same key.
    #[serde(default)]
    pub key: String,
    pub index: usize,
    pub name: String,
    pub part: Option<String>,
    pub kind: String,
    pub grasps: usize,
    pub tried: usize,
    pub valid: usize,
    pub time_s: f64,
    /// Per returned grasp: max penetration (mm), digits in contact, target share.
    pub max_penetration_mm: Vec<f64>,
    pub fingers: Vec<usize>,
    pub target_share: Vec<f64>,
    pub joints_in_limits: bool,
    /// The field's metrics and physics of the returned grasps (module docs).
    pub eval: Option<EvalSummary>,
    pub grasp_evals: Vec<GraspEval>,
    /// Returned grasp poses (object frame), for viewing.
    #[serde(default)]
    pub poses: Vec<crate::hand::HandPose>,
    /// The object's centre (mean of its surface samples, object frame, m): the origin the
    /// pooled diversity puts each object's grasps at (absent in results of older versions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[f64; 3]>,
    /// Why physics was not run, if it was not.
    pub sim_note: Option<String>,
    pub error: Option<String>,
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// A synthesized grasp's three stages (the grasp alone when it has none).
pub fn stage_poses(g: &crate::optim::GraspResult) -> crate::sim::hold::StagePoses {
    match &g.stages {
        Some(s) => crate::sim::hold::StagePoses {
            pregrasp: s.pregrasp.clone(),
            grasp: g.pose.clone(),
            squeeze: s.squeeze.clone(),
        },
        None => crate::sim::hold::StagePoses::unstaged(&g.pose),
    }
}

/// Where a bench's candidates start: the hull initialization (`proposer: None`) or a
/// proposer, and how long each is annealed.
#[derive(Clone, Copy, Default)]
pub struct Initializer<'a> {
    pub proposer: Option<&'a dyn crate::learn::Proposer>,
    /// See [`crate::optim::Options::refine_steps`].
    pub refine_steps: Option<usize>,
}

impl Initializer<'_> {
    /// `hull`, or the proposer's name.
    pub fn name(&self) -> String {
        self.proposer.map(|p| p.name()).unwrap_or_else(|| "hull".into())
    }
}

#[allow(clippy::too_many_arguments)]
fn run_one(
    e: &SetEntry,
    index: usize,
    num: usize,
    seed: u64,
    cfg: &Config,
    eval: &EvalParams,
    hand: &HandModel,
    init: &Initializer,
) -> ObjectResult {
    let t0 = Instant::now();
    let res = (|| -> Result<ObjectResult> {
        let obj = Object::load(&e.path, 1.0)?;
        let part: Vec<String> = e.part.iter().cloned().collect();
        let req = parts::resolve(&obj, &part, &[], None)?;
        let model = EnergyModel::new(hand.clone(), &obj, &req, cfg.clone())?;
        let o = crate::optim::Options {
            proposer: init.proposer,
            refine_steps: init.refine_steps,
            ..crate::optim::Options::new(num, seed)
        };
        let mut syn = crate::eval::validate::synthesize_settled(&model, &obj, &req, &o, &|_, _| {})?;
        let time_s = t0.elapsed().as_secs_f64();
        // metrics (and physics) against the ground-truth mesh when given
        let gobj = match &e.gt {
            Some(gt) => Some(Object::load(gt, 1.0)?),
            None => None,
        };
        let eobj = gobj.as_ref().unwrap_or(&obj);
        let ereq = parts::resolve(eobj, &part, &[], None)?;
        let ev = Evaluator::new(hand, eobj, ereq, eval.clone());
        if gobj.is_some() {
            for g in &mut syn.grasps {
                (g.metrics, g.contacts) = ev.quick_metrics(&g.pose, &cfg.validity);
            }
        }
        let poses: Vec<_> = syn.grasps.iter().map(|g| g.pose.clone()).collect();
        let staged: Vec<_> = syn.grasps.iter().map(stage_poses).collect();
        let (grasp_evals, summary) = ev.all(&staged);
        Ok(ObjectResult {
            key: String::new(),
            index,
            name: e.name.clone(),
            part: e.part.clone(),
            kind: if obj.is_cloud() {
                "point_cloud".into()
            } else {
                "mesh".into()
            },
            grasps: syn.grasps.len(),
            tried: syn.tried,
            valid: syn.valid,
            time_s,
            max_penetration_mm: syn.grasps.iter().map(|g| g.metrics.max_penetration_mm).collect(),
            fingers: syn.grasps.iter().map(|g| g.metrics.fingers_in_contact).collect(),
            target_share: syn.grasps.iter().map(|g| g.metrics.target_share).collect(),
            joints_in_limits: syn.grasps.iter().all(|g| g.metrics.joints_in_limits),
            eval: (!poses.is_empty()).then_some(summary.clone()),
            grasp_evals,
            poses,
            center: Some([obj.center.x, obj.center.y, obj.center.z]),
            sim_note: ev.sim_note.clone(),
            error: None,
        })
    })();
    res.unwrap_or_else(|err| ObjectResult {
        key: String::new(),
        index,
        name: e.name.clone(),
        part: e.part.clone(),
        kind: String::new(),
        grasps: 0,
        tried: 0,
        valid: 0,
        time_s: t0.elapsed().as_secs_f64(),
        max_penetration_mm: vec![],
        fingers: vec![],
        target_share: vec![],
        joints_in_limits: true,
        eval: None,
        grasp_evals: vec![],
        poses: vec![],
        center: None,
        sim_note: None,
        error: Some(err.to_string()),
    })
}

/// The resume key of one set entry: the run's key and the bytes of every file the object is
/// read from ([`SetEntry::content_hash`]), so that a changed object is synthesized again.
fn entry_key(run: u64, e: &SetEntry) -> String {
    format!("{:016x}", e.content_hash(run))
}

/// The per-object part of [`bench()`] for one shard `(k, n)` (the set's entries with index
/// `% n == k − 1`): each object's result is synthesized (or read back under the same key)
/// and written to `out/objects/<index>.json`; no summary. Shards run anywhere (a cluster:
/// `experiments/ray/`) and collected into one folder leave [`bench()`] there only the
/// summary to write, the same as one process's. `progress(done, total, name)`.
#[allow(clippy::too_many_arguments)]
pub fn bench_objects(
    set: &Path,
    out: &Path,
    shard: (usize, usize),
    num: usize,
    seed: u64,
    cfg: &Config,
    eval: &EvalParams,
    hand: &HandModel,
    init: &Initializer,
    progress: &dyn Fn(usize, usize, &str),
) -> Result<Vec<ObjectResult>> {
    if num == 0 {
        return Err(Error::Config("--num must be at least 1".into()));
    }
    check_shard(shard)?;
    let entries = read_set(set)?;
    let key = {
        // the settings' JSON, the proposer, the hand (every number of the model) and the
        // program's version; each object adds its files' bytes (`entry_key`)
        let text = serde_json::to_string(&(num, seed, cfg, eval)).unwrap_or_default();
        let text = match (init.proposer, init.refine_steps) {
            (None, None) => text,
            _ => format!("{text}|{}|{:?}", init.name(), init.refine_steps),
        };
        let text = format!("{text}|{hand:?}|{}", env!("CARGO_PKG_VERSION"));
        fnv1a(FNV_OFFSET, text.as_bytes())
    };
    let dir = out.join("objects");
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let mut results = Vec::new();
    let mine: Vec<(usize, &SetEntry)> = entries
        .iter()
        .enumerate()
        .filter(|(k, _)| in_shard(*k, shard))
        .collect();
    for (done, &(k, e)) in mine.iter().enumerate() {
        let f = dir.join(format!("{k:04}.json"));
        let ek = entry_key(key, e);
        let cached = std::fs::read_to_string(&f)
            .ok()
            .and_then(|t| serde_json::from_str::<ObjectResult>(&t).ok())
            .filter(|r| r.name == e.name && r.part == e.part && r.key == ek);
        let r = match cached {
            Some(r) => r,
            None => {
                let mut r = run_one(e, k, num, seed, cfg, eval, hand, init);
                r.key = ek;
                write_atomic(&f, serde_json::to_string_pretty(&r).unwrap_or_default().as_bytes())?;
                r
            }
        };
        progress(done + 1, mine.len(), &e.name);
        results.push(r);
    }
    Ok(results)
}

/// HALO diversity ([`super::metrics::diversity`], `k` clusters, seed 0) of every returned
/// grasp of a set at once: each object's grasps are moved so that its centre
/// ([`ObjectResult::center`]) is the origin — as the field's objects are centred before
/// their grasps are pooled — and all are clustered together. Results without a centre (older
/// versions) are left out; `None` when none has one or no grasp was returned.
pub fn pooled_diversity(hand: &HandModel, results: &[ObjectResult], k: usize) -> Option<super::metrics::Diversity> {
    let poses: Vec<crate::hand::HandPose> = results
        .iter()
        .filter_map(|r| r.center.map(|c| (r, crate::math::V3::from(c))))
        .flat_map(|(r, c)| {
            r.poses.iter().map(move |p| crate::hand::HandPose {
                translation: p.translation - c,
                ..p.clone()
            })
        })
        .collect();
    (!poses.is_empty()).then(|| super::metrics::diversity(hand, &poses, k, 0))
}

/// Run (or resume) a bench; returns the summary. `progress(done, total, name)`.
#[allow(clippy::too_many_arguments)]
pub fn bench(
    set: &Path,
    out: &Path,
    num: usize,
    seed: u64,
    cfg: &Config,
    eval: &EvalParams,
    hand: &HandModel,
    init: &Initializer,
    progress: &dyn Fn(usize, usize, &str),
) -> Result<Summary> {
    let results = bench_objects(set, out, (1, 1), num, seed, cfg, eval, hand, init, progress)?;
    let mut summary = summarize_results(set, &results, num, seed, cfg, eval);
    summary.diversity_entropy_pooled = pooled_diversity(hand, &results, eval.clusters).map(|d| d.entropy);
    summary.proposer = Some(init.name());
    summary.anneal_iterations = Some(init.refine_steps.unwrap_or(cfg.anneal.iterations));
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&summary).unwrap_or_default().as_bytes(),
    )?;
    write_atomic(&out.join("per_object.csv"), per_object_csv(&results).as_bytes())?;
    write_atomic(&out.join("report.md"), report_md(&summary).as_bytes())?;
    super::plots::write_plots(out, &results, num)?;
    Ok(summary)
}

/// Pooled summary (module docs).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    pub set: String,
    pub objects: usize,
    pub objects_failed: usize,
    pub grasps: usize,
    /// Returned grasps / requested grasps (objects × num).
    pub delivered: f64,
    /// Objects for which no grasp passed the validity thresholds.
    pub objects_without_grasps: usize,
    pub candidates_tried: usize,
    pub candidate_yield: f64,
    pub penetration_mm_median: f64,
    pub penetration_mm_mean: f64,
    pub share_3_fingers: f64,
    pub share_target_80: f64,
    pub share_3_fingers_and_target_80: f64,
    pub joints_always_in_limits: bool,
    /// Hold-test success over grasps with physics (None when none had physics).
    /// Articulated hold test ([`crate::sim::hold`]): share held at 5 cm / 15°.
    pub sim_success_rate: Option<f64>,
    /// The same at 2 cm.
    pub sim_success_rate_2cm: Option<f64>,
    /// Rigid legacy hold test ([`crate::sim::rigid`], static hand, gravity).
    pub rigid_success_rate: Option<f64>,
    /// GraspTTA simulation displacement of the rigid legacy test (cm).
    pub sim_displacement_cm_mean: Option<f64>,
    /// Hand-into-object depth (mm), mean over grasps.
    pub penetration_depth_mm_mean: f64,
    pub intersection_volume_cm3_mean: f64,
    pub contact_ratio: f64,
    /// Share of contacts on the requested part, mean over grasps of part requests.
    pub part_accuracy: Option<f64>,
    pub q1_mean: f64,
    /// HALO entropy (20 clusters), mean over objects.
    pub diversity_entropy: f64,
    /// HALO entropy of all returned grasps of the set pooled, each object's grasps with the
    /// object's centre at the origin ([`pooled_diversity`]); `None` in summaries of older
    /// versions or when no result records its centre.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diversity_entropy_pooled: Option<f64>,
    pub diversity_mean_cluster_size: f64,
    pub joint_std_rad: f64,
    pub grasps_per_second: f64,
    /// Who gave the starts (`hull`, `cvae`, `diffusion`) and the annealing iterations per
    /// candidate (absent in summaries of older versions).
    #[serde(default)]
    pub proposer: Option<String>,
    #[serde(default)]
    pub anneal_iterations: Option<usize>,
    pub num_per_object: usize,
    pub seed: u64,
    pub config: Config,
    pub eval_params: EvalParams,
}

fn summarize_results(
    set: &Path,
    results: &[ObjectResult],
    num: usize,
    seed: u64,
    cfg: &Config,
    eval: &EvalParams,
) -> Summary {
    let mut pen: Vec<f64> = results
        .iter()
        .flat_map(|r| r.max_penetration_mm.iter().copied())
        .collect();
    let n = pen.len();
    let nf = n.max(1) as f64;
    let fingers: Vec<usize> = results.iter().flat_map(|r| r.fingers.iter().copied()).collect();
    let share: Vec<f64> = results.iter().flat_map(|r| r.target_share.iter().copied()).collect();
    let both = fingers
        .iter()
        .zip(&share)
        .filter(|(f, s)| **f >= 3 && **s >= 0.8)
        .count();
    let tried: usize = results.iter().map(|r| r.tried).sum();
    let valid: usize = results.iter().map(|r| r.valid).sum();
    let time: f64 = results.iter().map(|r| r.time_s).sum();
    let ge: Vec<&GraspEval> = results.iter().flat_map(|r| r.grasp_evals.iter()).collect();
    let gn = ge.len().max(1) as f64;
    let sims: Vec<_> = ge.iter().filter_map(|g| g.sim.as_ref()).collect();
    let holds: Vec<_> = ge.iter().filter_map(|g| g.hold.as_ref()).collect();
    let part_evals: Vec<f64> = results
        .iter()
        .filter(|r| r.part.is_some())
        .flat_map(|r| r.grasp_evals.iter().map(|g| g.part_accuracy))
        .collect();
    let evals: Vec<&EvalSummary> = results.iter().filter_map(|r| r.eval.as_ref()).collect();
    let en = evals.len().max(1) as f64;
    Summary {
        set: set.display().to_string(),
        objects: results.len(),
        objects_failed: results.iter().filter(|r| r.error.is_some()).count(),
        grasps: n,
        delivered: n as f64 / (results.len() * num).max(1) as f64,
        objects_without_grasps: results.iter().filter(|r| r.grasps == 0).count(),
        candidates_tried: tried,
        candidate_yield: valid as f64 / tried.max(1) as f64,
        penetration_mm_mean: pen.iter().sum::<f64>() / nf,
        penetration_mm_median: median(&mut pen),
        share_3_fingers: fingers.iter().filter(|f| **f >= 3).count() as f64 / nf,
        share_target_80: share.iter().filter(|s| **s >= 0.8).count() as f64 / nf,
        share_3_fingers_and_target_80: both as f64 / nf,
        joints_always_in_limits: results.iter().all(|r| r.joints_in_limits),
        sim_success_rate: (!holds.is_empty())
            .then(|| holds.iter().filter(|s| s.held).count() as f64 / holds.len() as f64),
        sim_success_rate_2cm: (!holds.is_empty())
            .then(|| holds.iter().filter(|s| s.held_strict).count() as f64 / holds.len() as f64),
        rigid_success_rate: (!sims.is_empty())
            .then(|| sims.iter().filter(|s| s.hold_success).count() as f64 / sims.len() as f64),
        sim_displacement_cm_mean: (!sims.is_empty())
            .then(|| sims.iter().map(|s| s.displacement_cm).sum::<f64>() / sims.len() as f64),
        penetration_depth_mm_mean: ge.iter().map(|g| g.penetration_depth_mm).sum::<f64>() / gn,
        intersection_volume_cm3_mean: ge.iter().map(|g| g.intersection_volume_cm3).sum::<f64>() / gn,
        contact_ratio: ge.iter().filter(|g| g.in_contact).count() as f64 / gn,
        part_accuracy: (!part_evals.is_empty()).then(|| part_evals.iter().sum::<f64>() / part_evals.len() as f64),
        q1_mean: ge.iter().map(|g| g.q1).sum::<f64>() / gn,
        diversity_entropy: evals.iter().map(|e| e.diversity.entropy).sum::<f64>() / en,
        diversity_entropy_pooled: None,
        diversity_mean_cluster_size: evals.iter().map(|e| e.diversity.mean_cluster_size).sum::<f64>() / en,
        joint_std_rad: evals.iter().map(|e| e.diversity.joint_std_rad).sum::<f64>() / en,
        grasps_per_second: n as f64 / time.max(1e-9),
        proposer: None,
        anneal_iterations: None,
        num_per_object: num,
        seed,
        config: cfg.clone(),
        eval_params: eval.clone(),
    }
}

fn per_object_csv(results: &[ObjectResult]) -> String {
    let mut csv = String::from(
        "object,part,kind,grasps,tried,valid,time_s,penetration_mm_median,share_3_fingers,target_share_mean,\
         hold_success,hold_success_2cm,rigid_hold_success,displacement_cm_mean,intersection_volume_cm3_mean,q1_mean,entropy,error\n",
    );
    for r in results {
        let mut p = r.max_penetration_mm.clone();
        let g = r.grasps.max(1) as f64;
        let opt = |v: Option<f64>| v.map(|x| format!("{x:.3}")).unwrap_or_default();
        let e = r.eval.as_ref();
        csv.push_str(&format!(
            "{},{},{},{},{},{},{:.3},{:.3},{:.3},{:.3},{},{},{},{},{},{},{},{}\n",
            r.name,
            r.part.clone().unwrap_or_else(|| "-".into()),
            r.kind,
            r.grasps,
            r.tried,
            r.valid,
            r.time_s,
            median(&mut p),
            r.fingers.iter().filter(|f| **f >= 3).count() as f64 / g,
            r.target_share.iter().sum::<f64>() / g,
            opt(e.and_then(|e| e.sim_success_rate)),
            opt(e.and_then(|e| e.sim_success_rate_2cm)),
            opt(e.and_then(|e| e.rigid_success_rate)),
            opt(e.and_then(|e| e.sim_displacement_cm_mean)),
            opt(e.map(|e| e.intersection_volume_cm3_mean)),
            opt(e.map(|e| e.q1_mean)),
            opt(e.map(|e| e.diversity.entropy)),
            r.error.clone().unwrap_or_default().replace(',', ";")
        ));
    }
    csv
}

fn report_md(s: &Summary) -> String {
    let pct = |v: Option<f64>| v.map(|x| format!("{:.1}%", 100.0 * x)).unwrap_or_else(|| "n/a".into());
    let num = |v: Option<f64>| v.map(|x| format!("{x:.2}")).unwrap_or_else(|| "n/a".into());
    format!(
        "# dexgrasp bench: {}\n\n{} objects ({} failed, {} without any valid grasp), {} grasps ({} per object \
         requested, {:.1}% delivered), seed {}; starts: {}, {} annealing iterations per candidate.\n\n\
         | figure | value |\n|---|---|\n\
         | median max penetration (mm) | {:.2} |\n| mean max penetration (mm) | {:.2} |\n\
         | grasps with ≥ 3 digits in contact | {:.1}% |\n| grasps with ≥ 80% contacts on target | {:.1}% |\n\
         | both | {:.1}% |\n| joints always within limits | {} |\n\
         | candidate yield (valid / tried) | {:.1}% ({} tried) |\n\
         | grasps per second (grid + optimization) | {:.1} |\n\
         | hold success, articulated (DexGraspBench protocol, μ = {}) | {} |\n\
         | hold success at 2 cm | {} |\n\
         | rigid legacy hold test (static hand, μ = {}) | {} |\n| simulation displacement (cm, legacy) | {} |\n\
         | penetration depth (mm, mean) | {:.2} |\n| intersection volume (cm³, mean) | {:.3} |\n\
         | contact ratio | {:.1}% |\n| part accuracy | {} |\n| Q1 (μ = {}) | {:.3} |\n\
         | diversity entropy (20 clusters, max 3.0), mean over objects | {:.2} |\n\
         | diversity entropy, the set's grasps pooled | {} |\n| mean cluster size | {:.2} |\n\
         | joint-angle std (rad) | {:.3} |\n",
        s.set,
        s.objects,
        s.objects_failed,
        s.objects_without_grasps,
        s.grasps,
        s.num_per_object,
        100.0 * s.delivered,
        s.seed,
        s.proposer.as_deref().unwrap_or("hull"),
        s.anneal_iterations.map(|n| n.to_string()).unwrap_or_else(|| "?".into()),
        s.penetration_mm_median,
        s.penetration_mm_mean,
        100.0 * s.share_3_fingers,
        100.0 * s.share_target_80,
        100.0 * s.share_3_fingers_and_target_80,
        s.joints_always_in_limits,
        100.0 * s.candidate_yield,
        s.candidates_tried,
        s.grasps_per_second,
        s.eval_params.hold.friction,
        pct(s.sim_success_rate),
        pct(s.sim_success_rate_2cm),
        s.eval_params.sim.friction,
        pct(s.rigid_success_rate),
        num(s.sim_displacement_cm_mean),
        s.penetration_depth_mm_mean,
        s.intersection_volume_cm3_mean,
        100.0 * s.contact_ratio,
        pct(s.part_accuracy),
        s.eval_params.q1_friction,
        s.q1_mean,
        s.diversity_entropy,
        num(s.diversity_entropy_pooled),
        s.diversity_mean_cluster_size,
        s.joint_std_rad,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::HandPose;
    use crate::math::{M3, V3};

    fn result(poses: Vec<HandPose>, center: Option<V3>) -> ObjectResult {
        ObjectResult {
            key: String::new(),
            index: 0,
            name: "o".into(),
            part: None,
            kind: "mesh".into(),
            grasps: poses.len(),
            tried: poses.len(),
            valid: poses.len(),
            time_s: 1.0,
            max_penetration_mm: vec![],
            fingers: vec![],
            target_share: vec![],
            joints_in_limits: true,
            eval: None,
            grasp_evals: vec![],
            poses,
            center: center.map(|c| [c.x, c.y, c.z]),
            sim_note: None,
            error: None,
        }
    }

    /// Pooled diversity puts each object's grasps at its centre: two objects with the same
    /// three grasps about their centres, 1 m apart, pool into three clusters of two (entropy
    /// ln 3); taken where they lie, they split by object instead. A result without a centre is
    /// left out.
    #[test]
    fn pooled_diversity_centres_each_object() {
        let hand = HandModel::default_hand();
        let mid: Vec<f64> = hand.dofs.iter().map(|d| 0.5 * (d.lo + d.hi)).collect();
        let pose = |x: f64, z: f64| HandPose {
            translation: V3::new(x, 0.0, z),
            rotation: M3::identity(),
            joints: mid.clone(),
        };
        let grasps = |dx: f64| vec![pose(dx, 0.0), pose(dx + 0.1, 0.0), pose(dx, 0.1)];
        let at = |c: f64| Some(V3::new(c, 0.0, 0.0));
        let centred = [result(grasps(0.0), at(0.0)), result(grasps(1.0), at(1.0))];
        let d = pooled_diversity(&hand, &centred, 3).unwrap();
        assert!((d.entropy - 3f64.ln()).abs() < 1e-9, "{}", d.entropy);
        assert!((d.mean_cluster_size - 2.0).abs() < 1e-12);
        let apart = [result(grasps(0.0), at(0.0)), result(grasps(1.0), at(0.0))];
        let e = pooled_diversity(&hand, &apart, 3).unwrap().entropy;
        assert!(e < 3f64.ln() - 0.05, "{e}");
        let one = [result(grasps(0.0), at(0.0)), result(grasps(1.0), None)];
        assert!((pooled_diversity(&hand, &one, 3).unwrap().entropy - 3f64.ln()).abs() < 1e-9);
        assert!(pooled_diversity(&hand, &[result(grasps(0.0), None)], 3).is_none());
    }
}
