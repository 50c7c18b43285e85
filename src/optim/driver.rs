//! The batch driver: candidates in parallel (rayon), each from its own seeded RNG, so the
//! result for a seed does not depend on the thread count.
//!
//! Candidates run in rounds (first `num`, then the missing count divided by the yield so
//! far, × 1.2) until `num` valid grasps that pass the load check exist (`metrics.holds`:
//! the grasp's contacts balance each of the hold test's loads in their friction cones with a
//! relative residual ≤ `validity.max_load_residual`, [`super::stages::load_residual`]) or
//! `validity.max_candidates_factor × num` candidates were tried; valid grasps are sorted
//! holding first, then by energy (ties by candidate index), and the best `num` returned — a
//! request with too few holding grasps is filled with valid ones that do not pass.
use super::anneal::{TraceStep, anneal};
use super::init::{ContactSlots, HullSampler, initial_pose};
use super::polish::polish;
use crate::energy::{EnergyModel, Terms};
use crate::error::{Error, Result};
use crate::hand::HandPose;
use crate::metrics::{Contact, MetricContext, QuickMetrics, quick_metrics};
use crate::object::Object;
use crate::object::parts::PartRequest;
use rand::SeedableRng;
use rand::rngs::StdRng;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One finished candidate.
#[derive(Debug, Clone)]
pub struct GraspResult {
    /// Candidate index (its RNG stream).
    pub candidate: usize,
    /// Final pose, object frame.
    pub pose: HandPose,
    /// Selected contact candidate indices (slot 0 thumb).
    pub selected: Vec<usize>,
    pub energy: f64,
    pub terms: Terms,
    pub metrics: QuickMetrics,
    pub contacts: Vec<Contact>,
    /// Optimizer trace, when requested.
    pub trace: Option<Vec<TraceStep>>,
    /// Pregrasp and squeeze (computed for returned grasps only, or for every valid candidate
    /// under an acceptance test).
    pub stages: Option<super::stages::Stages>,
    /// Outcome of the acceptance test of [`synthesize_accepting`], when one ran.
    pub accepted: Option<bool>,
}

/// Outcome of a synthesis run.
#[derive(Debug, Clone)]
pub struct Synthesis {
    pub grasps: Vec<GraspResult>,
    pub tried: usize,
    pub valid: usize,
    /// Valid candidates that also passed the load check (`metrics.holds`).
    pub holding: usize,
    /// Why candidates failed (a candidate can fail several checks).
    pub rejections: Rejections,
    /// Optimizer traces of the first `trace_first` candidates, valid or not.
    pub traces: Vec<(usize, Vec<TraceStep>)>,
}

/// Counts of failed validity checks over all candidates.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize, PartialEq)]
pub struct Rejections {
    pub penetration: usize,
    pub too_few_fingers: usize,
    pub off_target: usize,
    pub touches_avoided: usize,
    /// Contacts that cannot hold the hold test's loads (`validity.max_load_residual`).
    pub weak_hold: usize,
}

fn build_stages(m: &EnergyModel, obj: &Object, g: &GraspResult) -> super::stages::Stages {
    super::stages::build(
        &m.hand,
        obj,
        &g.pose,
        &g.contacts,
        &m.center,
        m.torque_length,
        &m.config.stages,
    )
}

/// RNG seed of candidate `i` (SplitMix64 of `seed` and `i`).
pub fn candidate_seed(seed: u64, i: usize) -> u64 {
    let mut z = seed
        ^ (i as u64)
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0x632B_E59B_D9B4_E019);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Optimize one candidate.
#[allow(clippy::too_many_arguments)]
pub fn run_candidate(
    m: &EnergyModel,
    obj: &Object,
    req: &PartRequest,
    hull: &HullSampler,
    slots: &ContactSlots,
    mctx: &MetricContext,
    seed: u64,
    i: usize,
    with_trace: bool,
) -> GraspResult {
    let mut rng = StdRng::seed_from_u64(candidate_seed(seed, i));
    let pose0 = initial_pose(&m.hand, hull, &m.config.init, &mut rng);
    let sel0 = slots.initial(&mut rng, m.config.init.finger_contacts);
    let mut trace = with_trace.then(Vec::new);
    let a = anneal(m, slots, &pose0, sel0, &m.config.anneal, &mut rng, trace.as_mut());
    let (mut q, mut energy, mut terms) = polish(m, &a.q, &a.r_ref, &a.contacts, a.energy);
    let st = &m.config.stages;
    if st.touch_iterations > 0 {
        let pose = HandPose::from_params(&q, &a.r_ref);
        let touched = super::stages::touch(
            &m.hand,
            obj,
            &m.sdf,
            mctx,
            &pose,
            &a.contacts,
            st.touch_target_m,
            st.touch_iterations,
        );
        q[6..].copy_from_slice(&touched.joints);
        terms = m.evaluate(&q, &a.r_ref, &a.contacts, None);
        energy = terms.total(&m.config.weights);
    }
    let pose = HandPose::from_params(&q, &a.r_ref);
    let fk = m.hand.fk(&pose);
    let (mut metrics, contacts) = quick_metrics(&m.hand, &fk, &pose.joints, obj, &m.sdf, req, mctx, &m.config.validity);
    metrics.load_residual = super::stages::load_residual(&contacts, &m.center, m.torque_length, st);
    metrics.holds = metrics.valid && metrics.load_residual <= m.config.validity.max_load_residual;
    GraspResult {
        candidate: i,
        pose,
        selected: a.contacts,
        energy,
        terms,
        metrics,
        contacts,
        trace,
        stages: None,
        accepted: None,
    }
}

/// Synthesize `num` grasps (see module docs). `progress` is called with (done, planned).
pub fn synthesize(
    m: &EnergyModel,
    obj: &Object,
    req: &PartRequest,
    num: usize,
    seed: u64,
    trace_first: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Synthesis> {
    synthesize_accepting(m, obj, req, num, seed, trace_first, progress, None)
}

/// A test a finished candidate (valid, with its stages) must pass to count as holding, e.g.
/// the articulated hold test (`grasp --validate`). It must be deterministic per candidate.
pub type Accept<'a> = &'a (dyn Fn(&GraspResult) -> bool + Sync);

/// [`synthesize`] with an acceptance test: when given, every valid candidate gets its stages
/// in the loop and is tested; the loop then runs until `num` candidates pass it (or the
/// candidate budget is spent), `Synthesis::holding` counts the accepted ones and only they
/// are returned (`GraspResult::accepted`), in the usual order (load check, then energy).
#[allow(clippy::too_many_arguments)]
pub fn synthesize_accepting(
    m: &EnergyModel,
    obj: &Object,
    req: &PartRequest,
    num: usize,
    seed: u64,
    trace_first: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
    accept: Option<Accept>,
) -> Result<Synthesis> {
    if num == 0 {
        return Err(Error::Config("the number of grasps must be at least 1".into()));
    }
    let hull = HullSampler::new(obj, req, m.config.init.hull_inflation)?;
    let slots = ContactSlots::new(&m.hand);
    let mctx = MetricContext::new(&m.hand, obj);
    let max = num * m.config.validity.max_candidates_factor;
    let mut all: Vec<GraspResult> = Vec::new();
    let done = AtomicUsize::new(0);
    let mut start = 0;
    let mut nvalid = 0;
    let mut nhold = 0;
    while start < max && nhold < num {
        // first round: `num`; later rounds: the holding grasps still missing, scaled by the
        // holding yield so far
        let size = if start == 0 {
            num
        } else {
            let y = (nhold as f64 / start as f64).max(0.2);
            (((num - nhold) as f64 / y) * 1.2).ceil() as usize
        };
        let end = (start + size.max(1)).min(max);
        let round: Vec<GraspResult> = (start..end)
            .into_par_iter()
            .map(|i| {
                let mut r = run_candidate(m, obj, req, &hull, &slots, &mctx, seed, i, i < trace_first);
                if let (Some(test), true) = (accept, r.metrics.valid) {
                    r.stages = Some(build_stages(m, obj, &r));
                    r.accepted = Some(test(&r));
                }
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                progress(d, max);
                r
            })
            .collect();
        nvalid += round.iter().filter(|g| g.metrics.valid).count();
        nhold += round
            .iter()
            .filter(|g| match accept {
                Some(_) => g.accepted == Some(true),
                None => g.metrics.holds,
            })
            .count();
        all.extend(round);
        start = end;
    }
    let tried = all.len();
    let traces: Vec<(usize, Vec<TraceStep>)> = all
        .iter_mut()
        .filter_map(|g| g.trace.take().map(|t| (g.candidate, t)))
        .collect();
    let v = &m.config.validity;
    let partial = req.is_partial(obj);
    let mut rejections = Rejections::default();
    for g in &all {
        let q = &g.metrics;
        rejections.penetration += (q.max_penetration_mm > v.max_penetration_mm) as usize;
        rejections.too_few_fingers += (q.fingers_in_contact < v.min_fingers) as usize;
        rejections.off_target += (partial && q.target_share < v.min_target_share) as usize;
        rejections.touches_avoided += q.touches_avoided as usize;
        rejections.weak_hold += (q.load_residual > v.max_load_residual) as usize;
    }
    let mut valid: Vec<GraspResult> = all
        .iter()
        .filter(|g| g.metrics.valid && (accept.is_none() || g.accepted == Some(true)))
        .cloned()
        .collect();
    // predicted to hold first, then by energy
    valid.sort_by(|a, b| {
        b.metrics
            .holds
            .cmp(&a.metrics.holds)
            .then(a.energy.total_cmp(&b.energy))
            .then(a.candidate.cmp(&b.candidate))
    });
    valid.truncate(num);
    valid.par_iter_mut().filter(|g| g.stages.is_none()).for_each(|g| {
        g.stages = Some(build_stages(m, obj, g));
    });
    Ok(Synthesis {
        grasps: valid,
        tried,
        valid: nvalid,
        holding: nhold,
        rejections,
        traces,
    })
}
