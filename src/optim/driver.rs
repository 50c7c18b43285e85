//! The batch driver: candidates in parallel (rayon), each from its own seeded RNG, so the
//! result for a seed does not depend on the thread count.
//!
//! Candidates run in rounds (first `num`, then the missing count divided by the yield so
//! far, × 1.2) until `num` valid grasps predicted to hold exist (`metrics.holds`) or
//! `validity.max_candidates_factor × num` candidates were tried
//! (`validity.max_candidates_factor_hold_check × num` where the settle screen runs the hold
//! test, [`candidate_budget`]). Predicted to hold: the
//! grasp's contacts balance each of the hold test's loads in their friction cones with a
//! relative residual ≤ `validity.max_load_residual` ([`super::stages::load_residual`]) or,
//! when the caller gives a settle check ([`Options::screen`], [`Screen`]), ≤
//! `validity.max_load_residual_settled` and the approach and squeeze leave the object in
//! place (and, with `validity.hold_check`, the whole hold test holds). Valid grasps are
//! sorted holding first, then those that settled but failed the hold test, then those that
//! passed the load check only (they failed the settle check), then the rest; within each
//! group, for a part request, those with `validity.preferred_target_share` of their contacts
//! on the part first; then by energy (ties by candidate index); the best `num` are returned
//! — a request with too few holding grasps is filled with valid ones that are not predicted
//! to hold. (Development objects, MuJoCo: of the
//! spatula's fill, those failing only the settle check held 3 of 4, those failing the load
//! check 0 of 7.)
//!
//! Where few starts hold (the hull starts' holding yield below `reseed.max_yield`), a share
//! `reseed.share` of every later round starts from a perturbed copy of a grasp that holds
//! or of one that settled and held at least [`FILL_MIN_DIRECTIONS`] push directions (those
//! that hold first) with a short schedule: a *child* ([`crate::config::ReseedParams`], [`Start::Child`],
//! `GraspResult::parent`). Children pass the same checks; among the grasps of one group of
//! the order above, hull starts come first.
use super::anneal::{TraceStep, anneal};
use super::init::{ContactSlots, HullSampler, initial_pose};
use super::polish::polish;
use crate::energy::{EnergyModel, Terms};
use crate::error::{Error, Result};
use crate::hand::HandPose;
use crate::learn::Proposer;
use crate::object::Object;
use crate::object::parts::PartRequest;
use crate::validity::{Contact, MetricContext, QuickMetrics, quick_metrics};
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
    /// The candidate this one started from, for a child of a holding grasp
    /// ([`crate::config::ReseedParams`]); `None` for a hull or proposer start.
    pub parent: Option<usize>,
}

/// Outcome of a synthesis run.
#[derive(Debug, Clone)]
pub struct Synthesis {
    pub grasps: Vec<GraspResult>,
    pub tried: usize,
    pub valid: usize,
    /// Valid candidates predicted to hold (`metrics.holds`: the load check and, where it ran,
    /// the settle check), or accepted by the acceptance test when one ran.
    pub holding: usize,
    /// Candidates that were children of holding grasps ([`crate::config::ReseedParams`]),
    /// and how many of them hold (counted in `holding` too).
    pub children: usize,
    pub children_holding: usize,
    /// Why candidates failed (a candidate can fail several checks).
    pub rejections: Rejections,
    /// Optimizer traces of the first `trace_first` candidates, valid or not.
    pub traces: Vec<(usize, Vec<TraceStep>)>,
    /// The settle check ran ([`Options::screen`]) and predicted `metrics.holds`.
    pub settle_checked: bool,
}

/// Counts of failed validity checks over all candidates.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Rejections {
    pub penetration: usize,
    pub too_few_fingers: usize,
    pub off_target: usize,
    pub touches_avoided: usize,
    /// Contacts that cannot hold the hold test's loads (`validity.max_load_residual`, or
    /// `max_load_residual_settled` under a settle check).
    pub weak_hold: usize,
    /// Passed the load check, but the squeeze moved the object too far
    /// (`validity.max_settle_mm` / `max_settle_deg`, [`Screen`]).
    #[serde(default)]
    pub unsettled: usize,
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

pub use crate::math::candidate_seed;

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
    run_candidate_from(
        m,
        obj,
        req,
        Start::Hull(hull),
        slots,
        mctx,
        seed,
        i,
        with_trace,
        &m.config.anneal,
    )
}

/// Where a candidate starts.
#[derive(Clone, Copy)]
pub enum Start<'a> {
    /// A random pose from the hull initialization ([`initial_pose`]) and random contacts.
    Hull(&'a HullSampler),
    /// A proposed pose; contacts: each digit's candidate nearest the object
    /// ([`ContactSlots::nearest`]).
    Pose(&'a HandPose),
    /// A child of a holding grasp (the parent's final pose and selected contacts): the pose
    /// perturbed as [`crate::config::ReseedParams`] says, the parent's contacts.
    Child(&'a GraspResult),
}

/// How far the hand at `pose` reaches below the table plane and into the scene obstacles, in
/// all and at the deepest sphere: `(Σ_s (a_s + b_s), max_s max(a_s, b_s))` with
/// `a_s = relu(r_s − (n·c_s − h))` (below the table) and `b_s = relu(r_s − S_obs(c_s))` (inside
/// an obstacle) (m; the bin floor is both, so the depth takes the larger, not the sum); `None`
/// without a scene.
pub fn scene_reach(m: &EnergyModel, pose: &HandPose) -> Option<(f64, f64)> {
    // the table as (unit normal, offset)
    let table = m
        .config
        .energy
        .table
        .map(|[nx, ny, nz, h]| (crate::math::V3::new(nx, ny, nz).normalize(), h));
    if table.is_none() && m.obstacles.is_none() {
        return None;
    }
    let fk = m.hand.fk(pose);
    let (mut sum, mut worst) = (0.0, 0.0f64);
    for s in &m.hand.spheres {
        let c = fk.point(s.joint, &s.center);
        let a = table.map_or(0.0, |(n, h)| (s.radius - (n.dot(&c) - h)).max(0.0));
        let b = m.obstacles.as_ref().map_or(0.0, |g| (s.radius - g.eval(&c).0).max(0.0));
        sum += a;
        sum += b;
        worst = worst.max(a).max(b);
    }
    Some((sum, worst))
}

/// A hull start ([`initial_pose`]); with a table or scene obstacles redrawn up to
/// `init.scene_tries` times until [`scene_reach`] is 0, else the draw reaching least in all.
/// Without a scene it is the first draw (the same random stream as before scenes existed).
fn scene_start(m: &EnergyModel, hull: &HullSampler, rng: &mut StdRng) -> HandPose {
    let reach = |p: &HandPose| scene_reach(m, p).map_or(0.0, |r| r.0);
    let first = initial_pose(&m.hand, hull, &m.config.init, rng);
    let mut best = (reach(&first), first);
    for _ in 1..m.config.init.scene_tries.max(1) {
        if best.0 <= 0.0 {
            break;
        }
        let p = initial_pose(&m.hand, hull, &m.config.init, rng);
        let e = reach(&p);
        if e < best.0 {
            best = (e, p);
        }
    }
    best.1
}

/// Optimize one candidate from `start` with annealing schedule `schedule`.
#[allow(clippy::too_many_arguments)]
pub fn run_candidate_from(
    m: &EnergyModel,
    obj: &Object,
    req: &PartRequest,
    start: Start,
    slots: &ContactSlots,
    mctx: &MetricContext,
    seed: u64,
    i: usize,
    with_trace: bool,
    schedule: &crate::config::AnnealParams,
) -> GraspResult {
    let mut rng = StdRng::seed_from_u64(candidate_seed(seed, i));
    let (pose0, sel0, parent) = match start {
        Start::Hull(hull) => {
            let pose0 = scene_start(m, hull, &mut rng);
            let sel0 = slots.initial(&mut rng, m.config.init.finger_contacts);
            (pose0, sel0, None)
        }
        Start::Pose(p) => {
            let mut p = p.clone();
            m.hand.clamp(&mut p.joints);
            if m.config.init.proposal_clearance > 0.0 {
                p = clear_start(m, &p, m.config.init.proposal_clearance);
            }
            let sel0 = slots.nearest(&m.hand, &m.hand.fk(&p), &m.sdf, m.config.init.finger_contacts);
            (p, sel0, None)
        }
        Start::Child(p) => (perturb(m, &p.pose, &mut rng), p.selected.clone(), Some(p.candidate)),
    };
    let mut trace = with_trace.then(Vec::new);
    let a = anneal(m, slots, &pose0, sel0, schedule, &mut rng, trace.as_mut());
    // a zero-length schedule returns the start as it is (raw proposals): no polish, no touch
    let raw = schedule.iterations == 0;
    let (mut q, mut energy, mut terms) = if raw {
        (a.q.clone(), a.energy, a.terms)
    } else {
        polish(m, &a.q, &a.r_ref, &a.contacts, a.energy)
    };
    let st = &m.config.stages;
    let v = &m.config.validity;
    let measure = |p: &HandPose| {
        let mut r = quick_metrics(&m.hand, &m.hand.fk(p), &p.joints, obj, &m.sdf, req, mctx, v);
        if let Some((_, d)) = scene_reach(m, p) {
            r.0.scene_penetration_mm = Some(d * 1e3);
            r.0.valid &= d * 1e3 <= v.max_scene_penetration_mm;
        }
        r
    };
    let mut pose = HandPose::from_params(&q, &a.r_ref);
    let mut measured = None;
    if st.touch_iterations > 0 && !raw {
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
        // keep the touch unless it pushes the hand too deep where it was not (thin walls)
        let mt = measure(&touched);
        let d = mt.0.max_penetration_mm;
        let before = (d > v.max_penetration_mm).then(|| measure(&pose));
        if before.as_ref().is_none_or(|b| d <= b.0.max_penetration_mm) {
            q[6..].copy_from_slice(&touched.joints);
            terms = m.evaluate(&q, &a.r_ref, &a.contacts, None);
            energy = terms.total(&m.config.weights);
            pose = touched;
            measured = Some(mt);
        } else {
            measured = before;
        }
    }
    let (mut metrics, contacts) = measured.unwrap_or_else(|| measure(&pose));
    metrics.load_residual = super::stages::load_residual(&contacts, &m.center, m.torque_length, st);
    // a state the energy cannot score (an overflowing weight, a non-finite pose) is never
    // valid: its numbers cannot be trusted, nor written (JSON has no NaN or infinity)
    let finite = energy.is_finite()
        && terms.values().iter().all(|t| t.is_finite())
        && q.iter().all(|x| x.is_finite())
        && metrics.load_residual.is_finite();
    metrics.valid &= finite;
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
        parent,
    }
}

/// Steps [`clear_start`] takes at most.
pub const CLEAR_MAX_STEPS: usize = 12;
/// The farthest [`clear_start`] moves a hand in all (m).
pub const CLEAR_MAX_SHIFT: f64 = 0.06;

/// A proposed start moved out of the object, the hand rigidly translated. A hand sphere
/// `s` (centre `c_s`, radius `r_s`) reaches `δ_s = r_s − S(c_s)` into the object (`S`: the
/// object's signed-distance grid; `F = Σ_s max(0, δ_s)` is the `hpen` term). While the
/// deepest `δ_s` exceeds `tol` (m), the hand moves along `−∇F = Σ_{δ_s > 0} ∇S(c_s)`
/// (normalized) by the deepest depth, halved up to four times until `F` falls; it stops when
/// no step lowers `F`, after [`CLEAR_MAX_STEPS`] steps or [`CLEAR_MAX_SHIFT`] in all. The
/// joints and rotation stay, and `F` never rises (fingers wrapped around a part can keep it
/// above `tol`). A learned proposal often lies a centimetre inside the object, farther than
/// a short refinement's small steps reach; the touch stage closes the fingers onto the
/// surface again afterwards.
pub fn clear_start(m: &EnergyModel, pose: &HandPose, tol: f64) -> HandPose {
    use crate::math::V3;
    let fk = m.hand.fk(pose);
    let centres: Vec<V3> = m.hand.spheres.iter().map(|s| fk.point(s.joint, &s.center)).collect();
    // (F, deepest δ, −∇F) at a shift
    let probe = |shift: &V3| -> (f64, f64, V3) {
        let (mut f, mut deepest, mut push) = (0.0, 0.0f64, V3::zeros());
        for (s, c) in m.hand.spheres.iter().zip(&centres) {
            let (d, g) = m.sdf.eval(&(c + shift));
            let depth = s.radius - d;
            if depth > 0.0 {
                f += depth;
                deepest = deepest.max(depth);
                push += g;
            }
        }
        (f, deepest, push)
    };
    let mut shift = V3::zeros();
    let (mut f, mut deepest, mut push) = probe(&shift);
    for _ in 0..CLEAR_MAX_STEPS {
        let n = push.norm();
        if deepest <= tol || n < 1e-12 {
            break;
        }
        let mut step = deepest;
        let mut moved = false;
        for _ in 0..5 {
            let mut next = shift + push / n * step;
            if next.norm() > CLEAR_MAX_SHIFT {
                next *= CLEAR_MAX_SHIFT / next.norm();
            }
            let p = probe(&next);
            if p.0 < f {
                (shift, moved) = (next, true);
                (f, deepest, push) = p;
                break;
            }
            step *= 0.5;
        }
        if !moved {
            break;
        }
    }
    HandPose {
        translation: pose.translation + shift,
        ..pose.clone()
    }
}

/// A child's start: `pose` perturbed by [`crate::config::ReseedParams`]' σ_t, σ_r, σ_q
/// (object frame; the rotation's perturbation applied on the left), joints clamped.
fn perturb(m: &EnergyModel, pose: &HandPose, rng: &mut StdRng) -> HandPose {
    let r = &m.config.reseed;
    let mut g = || -> f64 { rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut *rng) };
    let mut p = pose.clone();
    p.translation += crate::math::V3::new(g(), g(), g()) * r.translation_m;
    let w = crate::math::V3::new(g(), g(), g()) * r.rotation_deg.to_radians();
    p.rotation = crate::math::orthonormalize(&(crate::math::exp_so3(&w) * p.rotation));
    for q in &mut p.joints {
        *q += r.joint_rad * g();
    }
    m.hand.clamp(&mut p.joints);
    p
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

/// Everything a synthesis run can be asked besides the model, object and request.
#[derive(Clone, Copy)]
pub struct Options<'a> {
    /// Grasps wanted.
    pub num: usize,
    pub seed: u64,
    /// Record the optimizer trace of the first `trace_first` candidates.
    pub trace_first: usize,
    /// Acceptance test ([`synthesize_accepting`]).
    pub accept: Option<Accept<'a>>,
    /// Initial poses from this proposer instead of the hull initialization.
    pub proposer: Option<&'a dyn Proposer>,
    /// Anneal only this many iterations: the last `k` of the configured schedule
    /// ([`crate::config::AnnealParams::tail`]; refinement of proposals). `None`: the whole.
    /// `Some(0)`: raw starts — exactly `num` candidates, no annealing, polish or touch, all
    /// returned whether valid or not (in the usual order), for evaluating a proposer alone.
    pub refine_steps: Option<usize>,
    /// Settle check ([`Screen`]) of the candidates that pass the load check.
    pub screen: Option<Screen<'a>>,
}

impl<'a> Options<'a> {
    /// `num` grasps for `seed`, hull initialization, full schedule, no acceptance test.
    pub fn new(num: usize, seed: u64) -> Options<'a> {
        Options {
            num,
            seed,
            trace_first: 0,
            accept: None,
            proposer: None,
            refine_steps: None,
            screen: None,
        }
    }
}

/// A test a finished candidate (valid, with its stages) must pass to count as holding, e.g.
/// the articulated hold test (`grasp --validate`). It must be deterministic per candidate.
pub type Accept<'a> = &'a (dyn Fn(&GraspResult) -> bool + Sync);

/// A physical check cheaper than an acceptance test, run on every candidate that passes the
/// load check (with its stages): the object's motion at the end of the approach and squeeze,
/// before any load (displacement m, rotation degrees; `None` when it could not run), e.g.
/// [`crate::sim::hold::settle`] through `eval::validate::settle_screen`. Such a candidate
/// keeps `metrics.holds` only when the object moved at most `validity.max_settle_mm` and
/// turned at most `validity.max_settle_deg`; the rest count as valid grasps that do not hold
/// (they fill a request that has too few holding ones, after them). The two checks answer
/// different questions: the load check whether the contacts can carry the loads, the settle
/// check whether the squeeze leaves the object where it was (a loose grasp settles too). On
/// the YCB development objects in MuJoCo (128 grasps of the pipeline without it), grasps
/// passing both held 95.2 %, those passing the load check only 45 %; with the settle check
/// alone deciding (an intermediate build), 53.9 % of the returned grasps held
/// (`experiments/README.md`).
///
/// The screen may also run the whole hold test on the candidates that settled
/// (`validity.hold_check`, [`Screened::held`]); `metrics.holds` then needs it to hold too.
pub type Screen<'a> = &'a (dyn Fn(&GraspResult) -> Option<Screened> + Sync);

/// What a [`Screen`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Screened {
    /// The object's displacement at the end of the squeeze (m).
    pub settle_m: f64,
    /// Its rotation then (degrees).
    pub settle_deg: f64,
    /// The whole hold test's outcome, when the screen ran it (only on settled candidates).
    pub held: Option<bool>,
    /// With `held`: how many push directions held before the first failure
    /// ([`crate::sim::hold::HoldResult::directions_held`], 0–6).
    pub directions_held: Option<u8>,
}

/// Settled candidates that failed the articulated hold test after holding at least this many
/// of its push directions fill a request before those that did not settle; those that failed
/// sooner come after them. Chosen on development objects (a sweep of 7, every valid
/// candidate put through MuJoCo: 18 of 25 with 2–5 directions held there, 3 of 20 with 0–1,
/// against 107 of 249 that passed the load check without settling; `experiments/README.md`).
pub const FILL_MIN_DIRECTIONS: usize = 2;

/// The candidate budget per requested grasp: `validity.max_candidates_factor_hold_check`
/// where a settle screen runs with `validity.hold_check` (it rejects more candidates), else
/// `validity.max_candidates_factor`.
pub fn candidate_budget(v: &crate::config::ValidityParams, screened: bool) -> usize {
    if screened && v.hold_check {
        v.max_candidates_factor_hold_check
    } else {
        v.max_candidates_factor
    }
}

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
    let o = Options {
        trace_first,
        accept,
        ..Options::new(num, seed)
    };
    synthesize_with(m, obj, req, &o, progress)
}

/// The driver with all its [`Options`] (proposer, refinement length, acceptance test).
pub fn synthesize_with(
    m: &EnergyModel,
    obj: &Object,
    req: &PartRequest,
    o: &Options,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Synthesis> {
    let (num, seed, trace_first, accept) = (o.num, o.seed, o.trace_first, o.accept);
    if num == 0 {
        return Err(Error::Config("the number of grasps must be at least 1".into()));
    }
    let schedule = match o.refine_steps {
        Some(k) => m.config.anneal.tail(k),
        None => m.config.anneal.clone(),
    };
    let hull = match o.proposer {
        None => Some(HullSampler::new(obj, req, m.config.init.hull_inflation)?),
        Some(_) => None,
    };
    let slots = ContactSlots::new(&m.hand);
    let mctx = MetricContext::new(&m.hand, obj);
    let max = num * candidate_budget(&m.config.validity, o.screen.is_some());
    let mut all: Vec<GraspResult> = Vec::new();
    let done = AtomicUsize::new(0);
    let mut start = 0;
    let mut nvalid = 0;
    let mut nhold = 0;
    // raw proposals (`refine_steps == Some(0)`): exactly `num` candidates, all returned
    let raw = o.refine_steps == Some(0);
    let max = if raw { num } else { max };
    // with a settle check the load check is looser (validity docs)
    let v = &m.config.validity;
    let max_lr = match o.screen {
        Some(_) => v.max_load_residual_settled,
        None => v.max_load_residual,
    };
    let rs = &m.config.reseed;
    let child_schedule = m
        .config
        .anneal
        .tail(rs.refine_iterations.min(m.config.anneal.iterations));
    // children refine with the part term scaled (`reseed.part_weight_factor`)
    let child_model = (rs.part_weight_factor != 1.0).then(|| {
        let mut c = m.clone();
        c.config.weights.part *= rs.part_weight_factor;
        c
    });
    let holding = |g: &GraspResult| match accept {
        Some(_) => g.accepted == Some(true),
        None => g.metrics.holds,
    };
    let settled = |g: &GraspResult| match (g.metrics.settle_mm, g.metrics.settle_deg) {
        (Some(d), Some(a)) => v.settled(d, a),
        _ => false,
    };
    let directions = |g: &GraspResult| g.metrics.hold_directions.map_or(0, usize::from);
    // settled, failed the hold test after `FILL_MIN_DIRECTIONS` or more directions: the
    // first of the fill, and parents after the holding ones
    let near_holding =
        |g: &GraspResult| accept.is_none() && !g.metrics.holds && settled(g) && directions(g) >= FILL_MIN_DIRECTIONS;
    // parents: holding grasps first, then the near-holding ones; in each, those with at
    // least `reseed.min_parent_share` of their contacts on the target first, then most
    // directions held
    let parent_rank = |g: &GraspResult| {
        (
            !holding(g),
            g.metrics.target_share < rs.min_parent_share,
            std::cmp::Reverse(directions(g)),
        )
    };
    while start < max && nhold < num {
        // children (`reseed`) while the hull starts' holding yield is below
        // `reseed.max_yield`: the round's first `share × size` candidates, parents in turn
        let hull_tried = all.iter().filter(|g| g.parent.is_none()).count();
        let hull_held = all.iter().filter(|g| g.parent.is_none() && holding(g)).count();
        let low_yield = (hull_held as f64) < rs.max_yield * hull_tried as f64;
        let mut parents: Vec<&GraspResult> = match raw || rs.share <= 0.0 || !low_yield {
            true => Vec::new(),
            false => all.iter().filter(|g| holding(g) || near_holding(g)).collect(),
        };
        parents.sort_by(|a, b| {
            parent_rank(a)
                .cmp(&parent_rank(b))
                .then(a.energy.total_cmp(&b.energy))
                .then(a.candidate.cmp(&b.candidate))
        });
        // first round: `num`; later rounds: the holding grasps still missing, scaled by the
        // holding yield so far
        let size = if start == 0 {
            num
        } else {
            let y = (nhold as f64 / start as f64).max(0.2);
            (((num - nhold) as f64 / y) * 1.2).ceil() as usize
        };
        // with children, rounds of at most `reseed.round_factor × num`: a parent found late
        // still gets children before the budget is spent
        let size = match (parents.is_empty(), rs.round_factor) {
            (false, f) if f > 0 => size.min(f * num),
            _ => size,
        };
        let end = (start + size.max(1)).min(max);
        let children = match parents.is_empty() {
            true => 0,
            false => ((end - start) as f64 * rs.share).round() as usize,
        };
        // proposals for the round's other candidates only (a proposal depends on its index alone)
        let proposals = match o.proposer {
            Some(p) => p.propose(&m.hand, obj, req, seed, start + children, end - start - children)?,
            None => Vec::new(),
        };
        let round: Vec<GraspResult> = (start..end)
            .into_par_iter()
            .map(|i| {
                let k = i - start;
                let (from, sched) = match &hull {
                    _ if k < children => (Start::Child(parents[k % parents.len()]), &child_schedule),
                    Some(h) => (Start::Hull(h), &schedule),
                    None => (Start::Pose(&proposals[k - children]), &schedule),
                };
                let cm = match (&from, &child_model) {
                    (Start::Child(_), Some(c)) => c,
                    _ => m,
                };
                let mut r = run_candidate_from(cm, obj, req, from, &slots, &mctx, seed, i, i < trace_first, sched);
                if !std::ptr::eq(cm, m) {
                    r.energy = r.terms.total(&m.config.weights);
                }
                if o.screen.is_some() {
                    r.metrics.holds = r.metrics.valid && r.metrics.load_residual <= max_lr;
                }
                let screened = o.screen.filter(|_| r.metrics.holds);
                if r.metrics.valid && (accept.is_some() || screened.is_some()) {
                    r.stages = Some(build_stages(m, obj, &r));
                }
                if let Some(screen) = screened {
                    let s = screen(&r);
                    r.metrics.settle_mm = s.map(|s| s.settle_m * 1e3);
                    r.metrics.settle_deg = s.map(|s| s.settle_deg);
                    r.metrics.hold_test = s.and_then(|s| s.held);
                    r.metrics.hold_directions = s.and_then(|s| s.directions_held);
                    r.metrics.holds =
                        s.is_some_and(|s| v.settled(s.settle_m * 1e3, s.settle_deg) && s.held != Some(false));
                }
                if let (Some(test), true) = (accept, r.metrics.valid) {
                    r.accepted = Some(test(&r));
                }
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                progress(d, max);
                r
            })
            .collect();
        nvalid += round.iter().filter(|g| g.metrics.valid).count();
        nhold += round.iter().filter(|g| holding(g)).count();
        all.extend(round);
        start = end;
    }
    let tried = all.len();
    let traces: Vec<(usize, Vec<TraceStep>)> = all
        .iter_mut()
        .filter_map(|g| g.trace.take().map(|t| (g.candidate, t)))
        .collect();
    let partial = req.is_partial(obj);
    let mut rejections = Rejections::default();
    for g in &all {
        let q = &g.metrics;
        rejections.penetration += (q.max_penetration_mm > v.max_penetration_mm) as usize;
        rejections.too_few_fingers += (q.fingers_in_contact < v.min_fingers) as usize;
        rejections.off_target += (partial && q.target_share < v.min_target_share) as usize;
        rejections.touches_avoided += q.touches_avoided as usize;
        rejections.weak_hold += (q.load_residual > max_lr) as usize;
        // settle-checked and not holding: the check failed
        rejections.unsettled += (q.settle_mm.is_some() && !q.holds) as usize;
    }
    let mut valid: Vec<GraspResult> = all
        .iter()
        .filter(|g| match accept {
            // raw starts are all returned unless an acceptance test decides
            None => (raw && g.energy.is_finite()) || g.metrics.valid,
            Some(_) => g.metrics.valid && g.accepted == Some(true),
        })
        .cloned()
        .collect();
    // predicted to hold first, then (the fill) those that settled and held at least
    // `FILL_MIN_DIRECTIONS` push directions of the hold test before failing it (most held
    // first), those that passed the load check but not the settle check, the settled ones
    // that failed the hold test sooner, then the rest; each group by energy
    let tier = |g: &GraspResult| {
        let dirs = directions(g);
        let group = match (g.metrics.holds, settled(g), g.metrics.load_residual <= max_lr) {
            (true, _, _) => 0,
            (false, true, _) if dirs >= FILL_MIN_DIRECTIONS => 1,
            (false, false, true) => 2,
            (false, true, _) => 3,
            (false, false, false) => 4,
        };
        // within a group: those with `validity.preferred_target_share` of their contacts on
        // the requested part first, then hull and proposer starts before children, then
        // most push directions held
        let off = partial && g.metrics.target_share < v.preferred_target_share;
        (group, off, g.parent.is_some(), std::cmp::Reverse(dirs))
    };
    valid.sort_by(|a, b| {
        tier(a)
            .cmp(&tier(b))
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
        children: all.iter().filter(|g| g.parent.is_some()).count(),
        children_holding: all.iter().filter(|g| g.parent.is_some() && holding(g)).count(),
        rejections,
        traces,
        settle_checked: o.screen.is_some(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::hand::HandModel;
    use std::collections::BTreeMap;
    use std::sync::Mutex;

    /// A cup with 1.2 mm walls, thinner than a finger (and than the distance grid's spacing).
    fn thin_cup() -> Object {
        let m = crate::object::procedural::hollow_cup(0.04, 0.09, 0.0012, 0.002);
        Object::from_part_meshes("thin_cup", std::path::Path::new("<test>"), [("body", &m)]).unwrap()
    }

    /// Clear starts pushed 8 mm into the object are moved out again, by translation alone,
    /// until their deepest hand sphere reaches no more than the tolerance in (most of them),
    /// never deeper in all; a start already clear stays.
    #[test]
    fn clear_start_moves_a_sunken_hand_out_by_translation() {
        let obj = crate::object::procedural::demo_object().unwrap();
        let req = crate::object::parts::resolve(&obj, &[], &[], None).unwrap();
        let m = EnergyModel::new(HandModel::default_hand(), &obj, &req, Config::default()).unwrap();
        let depth = |p: &HandPose| -> f64 {
            let fk = m.hand.fk(p);
            m.hand
                .spheres
                .iter()
                .map(|s| s.radius - m.sdf.eval(&fk.point(s.joint, &s.center)).0)
                .fold(0.0, f64::max)
        };
        // clear hull starts pushed toward the object's centre until they reach 8 mm into it
        // (a learned proposal's typical depth)
        let total = |p: &HandPose| -> f64 {
            let fk = m.hand.fk(p);
            m.hand
                .spheres
                .iter()
                .map(|s| (s.radius - m.sdf.eval(&fk.point(s.joint, &s.center)).0).max(0.0))
                .sum()
        };
        let hull = HullSampler::new(&obj, &req, m.config.init.hull_inflation).unwrap();
        let mut rng = StdRng::seed_from_u64(4);
        let mut cleared = 0;
        let mut tried = 0;
        while tried < 8 {
            let start = initial_pose(&m.hand, &hull, &m.config.init, &mut rng);
            // starts whose fingers already curl into the object are not this test's case
            if depth(&start) > 0.0 {
                continue;
            }
            tried += 1;
            let toward = (obj.center - start.translation).normalize();
            let mut sunk = start.clone();
            while depth(&sunk) < 0.008 {
                sunk.translation += toward * 0.001;
            }
            let out = clear_start(&m, &sunk, 0.002);
            assert!(total(&out) <= total(&sunk));
            cleared += (depth(&out) <= 0.002 + 1e-9) as usize;
            assert_eq!((out.rotation, &out.joints), (sunk.rotation, &sunk.joints));
            assert!((out.translation - sunk.translation).norm() <= CLEAR_MAX_SHIFT + 1e-12);
        }
        assert!(cleared >= 6, "only {cleared} of 8 sunken starts cleared");
        let sunk = HandPose {
            translation: obj.center,
            rotation: crate::math::M3::identity(),
            joints: m.hand.dofs.iter().map(|d| 0.5 * (d.lo + d.hi)).collect(),
        };
        let far = HandPose {
            translation: obj.center + crate::math::V3::new(0.3, 0.0, 0.0),
            ..sunk.clone()
        };
        assert_eq!(clear_start(&m, &far, 0.002), far);
    }

    /// Scene starts: without a scene a start is the first hull draw, random stream included;
    /// with the object on a table many first draws reach below it, and redrawn
    /// starts (`init.scene_tries`) are clear; an obstacle slab beside the object likewise.
    /// `scene_reach`'s deepest sphere is part of its sum.
    #[test]
    fn scene_starts_keep_the_hand_above_the_table_and_out_of_obstacles() {
        use rand::RngExt;
        let obj = crate::object::procedural::demo_object().unwrap();
        let req = crate::object::parts::resolve(&obj, &[], &[], None).unwrap();
        let free = EnergyModel::new(HandModel::default_hand(), &obj, &req, Config::default()).unwrap();
        let hull = HullSampler::new(&obj, &req, free.config.init.hull_inflation).unwrap();
        let (mut a, mut b) = (StdRng::seed_from_u64(7), StdRng::seed_from_u64(7));
        assert_eq!(
            scene_start(&free, &hull, &mut a),
            initial_pose(&free.hand, &hull, &free.config.init, &mut b)
        );
        assert_eq!(a.random::<u64>(), b.random::<u64>());
        let open = HandPose {
            translation: obj.center,
            rotation: crate::math::M3::identity(),
            joints: free.hand.open_pose(),
        };
        assert!(scene_reach(&free, &open).is_none());
        let floor = obj.bbox.0.z;
        let mut c = Config::default();
        c.energy.table = Some([0.0, 0.0, 1.0, floor]);
        let table = EnergyModel::new(HandModel::default_hand(), &obj, &req, c).unwrap();
        let mut slab = free.clone();
        let x0 = obj.bbox.1.x + 0.01;
        slab.set_obstacles(0.12, 0.005, |p| x0 - p.x);
        for m in [&table, &slab] {
            let (mut first_in, mut redrawn_in) = (0, 0);
            for seed in 0..20 {
                let mut rng = StdRng::seed_from_u64(seed);
                let p = initial_pose(&m.hand, &hull, &m.config.init, &mut rng);
                first_in += usize::from(scene_reach(m, &p).unwrap().0 > 0.0);
                let mut rng = StdRng::seed_from_u64(seed);
                let q = scene_start(m, &hull, &mut rng);
                let (sum, worst) = scene_reach(m, &q).unwrap();
                redrawn_in += usize::from(sum > 0.0);
                assert!(
                    worst >= 0.0 && worst <= sum && (worst > 0.0) == (sum > 0.0),
                    "{worst} {sum}"
                );
            }
            assert!(
                first_in >= 5 && redrawn_in <= 1,
                "{first_in} → {redrawn_in} of 20 reach in"
            );
        }
    }

    /// A screen that also runs the hold test (`validity.hold_check`): `metrics.holds` needs
    /// it to hold; of the rest, those that settled and held at least [`FILL_MIN_DIRECTIONS`]
    /// push directions fill the request first (most directions first), then those that did
    /// not settle, then the settled ones that failed sooner.
    #[test]
    fn a_failed_hold_test_is_not_holding_and_the_fill_follows_the_directions_held() {
        let obj = thin_cup();
        let req = crate::object::parts::resolve(&obj, &[], &[], None).unwrap();
        // a budget at which fewer candidates settle than are requested (the fill needs both)
        let mut c = Config::default();
        c.validity.max_candidates_factor_hold_check = 8;
        let m = EnergyModel::new(HandModel::default_hand(), &obj, &req, c).unwrap();
        // every third candidate settles and fails the hold test after 0–5 directions, the
        // others do not settle
        let settles = |c: usize| c.is_multiple_of(3);
        let dirs = |c: usize| ((c / 3) % 6) as u8;
        let seen = Mutex::new(Vec::new());
        let screen = |g: &GraspResult| {
            seen.lock().unwrap().push(g.candidate);
            Some(Screened {
                settle_m: if settles(g.candidate) { 0.0 } else { 1.0 },
                settle_deg: 0.0,
                held: settles(g.candidate).then_some(false),
                directions_held: settles(g.candidate).then(|| dirs(g.candidate)),
            })
        };
        let o = Options {
            screen: Some(&screen),
            ..Options::new(6, 2)
        };
        let syn = synthesize_with(&m, &obj, &req, &o, &|_, _| {}).unwrap();
        assert_eq!(syn.holding, 0);
        // 0: settled, ≥ 2 directions; 1: not settled; 2: settled, fewer
        let group = |c: usize| match (settles(c), dirs(c) as usize >= FILL_MIN_DIRECTIONS) {
            (true, true) => 0,
            (false, _) => 1,
            (true, false) => 2,
        };
        let got: Vec<usize> = syn
            .grasps
            .iter()
            .filter(|g| g.metrics.settle_mm.is_some())
            .map(|g| g.candidate)
            .collect();
        let groups: Vec<usize> = got.iter().map(|&c| group(c)).collect();
        assert!(groups.contains(&0) && groups.contains(&1), "{groups:?}");
        assert!(groups.windows(2).all(|w| w[0] <= w[1]), "fill order: {groups:?}");
        let first: Vec<u8> = got.iter().filter(|&&c| group(c) == 0).map(|&c| dirs(c)).collect();
        assert!(
            first.windows(2).all(|w| w[0] >= w[1]),
            "most directions first: {first:?}"
        );
        // every screened candidate of group 0 is returned before any of the others
        let seen = seen.into_inner().unwrap();
        let g0 = seen.iter().filter(|&&c| group(c) == 0).count();
        assert_eq!(first.len(), g0.min(got.len()), "{groups:?}");
        for g in syn.grasps.iter().filter(|g| g.metrics.settle_mm.is_some()) {
            assert!(!g.metrics.holds);
            assert_eq!(g.metrics.hold_test, settles(g.candidate).then_some(false));
            assert_eq!(
                g.metrics.hold_directions,
                settles(g.candidate).then(|| dirs(g.candidate))
            );
        }
    }

    /// A part request: within each group of the order, those with
    /// `validity.preferred_target_share` of their contacts on the part come first; the
    /// threshold changes the order only, never which candidates run.
    #[test]
    fn holding_grasps_on_the_part_come_first() {
        let obj = crate::object::procedural::demo_object().unwrap();
        let req = crate::object::parts::resolve(&obj, &["handle".to_string()], &[], None).unwrap();
        let hold_all = |_: &GraspResult| {
            Some(Screened {
                settle_m: 0.0,
                settle_deg: 0.0,
                held: None,
                directions_held: None,
            })
        };
        let run = |pref: f64| {
            let mut c = Config::default();
            c.validity.preferred_target_share = pref;
            let m = EnergyModel::new(HandModel::default_hand(), &obj, &req, c).unwrap();
            let o = Options {
                screen: Some(&hold_all),
                ..Options::new(8, 4)
            };
            synthesize_with(&m, &obj, &req, &o, &|_, _| {}).unwrap()
        };
        // threshold 0: no preference; then the median share of the holding grasps returned
        let plain = run(0.0);
        let mut shares: Vec<f64> = plain
            .grasps
            .iter()
            .filter(|g| g.metrics.holds)
            .map(|g| g.metrics.target_share)
            .collect();
        shares.sort_by(f64::total_cmp);
        let pref = shares[shares.len() / 2];
        assert!(shares[0] < pref, "every holding grasp has the same share: {shares:?}");
        let syn = run(pref);
        assert_eq!(syn.tried, plain.tried);
        assert_eq!(syn.holding, plain.holding);
        let off: Vec<bool> = syn
            .grasps
            .iter()
            .filter(|g| g.metrics.holds)
            .map(|g| g.metrics.target_share < pref)
            .collect();
        assert!(off.contains(&true) && off.contains(&false), "{off:?}");
        assert!(off.windows(2).all(|w| !w[0] || w[1]), "on the part first: {off:?}");
        // holding grasps still come before the rest
        let holds: Vec<bool> = syn.grasps.iter().map(|g| g.metrics.holds).collect();
        assert!(holds.windows(2).all(|w| w[0] >= w[1]), "{holds:?}");
    }

    /// After the first round, `reseed.share` of every round starts from a holding grasp
    /// (parents in turn, best energy first) with the short schedule; the rest from the hull.
    /// Without a holding grasp, or with `reseed.share` 0, no child.
    #[test]
    fn children_start_from_holding_grasps_in_later_rounds() {
        let obj = thin_cup();
        let req = crate::object::parts::resolve(&obj, &[], &[], None).unwrap();
        let mut c = Config::default();
        c.validity.max_candidates_factor_hold_check = 4;
        c.reseed.refine_iterations = 7;
        // children whatever the hull's yield (the screen below makes it high)
        c.reseed.max_yield = 1.0;
        let m = EnergyModel::new(HandModel::default_hand(), &obj, &req, c.clone()).unwrap();
        // the first round's candidates that reach the screen hold, no other
        let num = 4;
        let screen = |g: &GraspResult| {
            let hold = g.candidate < num && g.parent.is_none();
            Some(Screened {
                settle_m: if hold { 0.0 } else { 1.0 },
                settle_deg: 0.0,
                held: hold.then_some(true),
                directions_held: hold.then_some(6),
            })
        };
        let o = Options {
            screen: Some(&screen),
            trace_first: usize::MAX,
            ..Options::new(num, 5)
        };
        let syn = synthesize_with(&m, &obj, &req, &o, &|_, _| {}).unwrap();
        let parents: Vec<usize> = syn
            .grasps
            .iter()
            .filter(|g| g.metrics.holds)
            .map(|g| g.candidate)
            .collect();
        assert!(
            !parents.is_empty(),
            "no candidate of the first round reached the screen"
        );
        assert!(parents.len() < num, "the test needs a second round");
        assert_eq!(syn.holding, parents.len());
        let lens: BTreeMap<usize, usize> = syn.traces.iter().map(|(i, t)| (*i, t.len())).collect();
        assert_eq!(syn.tried, num * 4, "the budget is spent");
        // the rounds: `num`, then (num − holding)/max(yield, 0.2) × 1.2 each, at most
        // `reseed.round_factor × num` with children
        let (mut start, mut rounds) = (num, Vec::new());
        while start < syn.tried {
            let y = (parents.len() as f64 / start as f64).max(0.2);
            let size = (((num - parents.len()) as f64 / y) * 1.2).ceil() as usize;
            let size = size.min(c.reseed.round_factor * num);
            let end = (start + size).min(syn.tried);
            rounds.push((start, end));
            start = end;
        }
        let children: Vec<usize> = rounds
            .iter()
            .flat_map(|&(a, b)| a..a + ((b - a) as f64 * c.reseed.share).round() as usize)
            .collect();
        assert!(!children.is_empty());
        assert!(rounds.len() >= 2, "rounds {rounds:?}: the cap did not act");
        for i in 0..syn.tried {
            let child = children.contains(&i);
            let want = if child { 7 } else { c.anneal.iterations };
            assert_eq!(lens[&i], want, "candidate {i}: schedule");
        }
        for g in &syn.grasps {
            assert_eq!(
                g.parent.is_some(),
                children.contains(&g.candidate),
                "candidate {}",
                g.candidate
            );
            if let Some(p) = g.parent {
                assert!(parents.contains(&p), "candidate {}: parent {p}", g.candidate);
            }
        }
        // with no grasp holding, those that settled and held FILL_MIN_DIRECTIONS are parents
        let near = |g: &GraspResult| {
            let first = g.candidate < num && g.parent.is_none();
            Some(Screened {
                settle_m: if first { 0.0 } else { 1.0 },
                settle_deg: 0.0,
                held: first.then_some(false),
                directions_held: first.then_some(FILL_MIN_DIRECTIONS as u8),
            })
        };
        let o = Options {
            screen: Some(&near),
            trace_first: usize::MAX,
            ..Options::new(num, 5)
        };
        let syn = synthesize_with(&m, &obj, &req, &o, &|_, _| {}).unwrap();
        assert_eq!(syn.holding, 0);
        assert!(syn.traces.iter().any(|(_, t)| t.len() == 7), "no child");
        // the near-holding parents come back first, before their children
        let first: Vec<bool> = syn.grasps.iter().map(|g| g.metrics.settle_mm == Some(0.0)).collect();
        assert!(first[0] && first.windows(2).all(|w| w[0] >= w[1]), "{first:?}");
        // no parent, share 0, or a hull yield at `reseed.max_yield`: every candidate from the hull
        let none = |_: &GraspResult| {
            Some(Screened {
                settle_m: 1.0,
                settle_deg: 0.0,
                held: None,
                directions_held: None,
            })
        };
        let with = |f: fn(&mut crate::config::ReseedParams)| {
            let mut c = c.clone();
            f(&mut c.reseed);
            c
        };
        let cases: [(Config, Screen); 3] = [
            (c.clone(), &none),
            (with(|r| r.share = 0.0), &screen),
            (with(|r| r.max_yield = 0.05), &screen),
        ];
        for (cfg, scr) in cases {
            let m = EnergyModel::new(HandModel::default_hand(), &obj, &req, cfg).unwrap();
            let o = Options {
                screen: Some(scr),
                trace_first: usize::MAX,
                ..Options::new(num, 5)
            };
            let syn = synthesize_with(&m, &obj, &req, &o, &|_, _| {}).unwrap();
            assert!(syn.traces.iter().all(|(_, t)| t.len() == c.anneal.iterations));
            assert!(syn.grasps.iter().all(|g| g.parent.is_none()));
        }
    }

    /// The hold check has its own candidate budget; without a screen (clouds) or with the
    /// hold check off the general one applies.
    #[test]
    fn the_hold_check_has_its_own_candidate_budget() {
        let mut v = crate::config::ValidityParams {
            max_candidates_factor: 3,
            max_candidates_factor_hold_check: 5,
            ..Default::default()
        };
        assert!(v.hold_check, "on by default");
        assert_eq!(candidate_budget(&v, true), 5);
        assert_eq!(candidate_budget(&v, false), 3);
        v.hold_check = false;
        assert_eq!(candidate_budget(&v, true), 3);
    }

    /// The screen runs on every candidate that passes the (looser) load check, with its
    /// stages, and decides `metrics.holds` among them; a screen that rejects everything still
    /// returns valid grasps (the fill).
    #[test]
    fn screen_decides_holding_and_rejected_grasps_fill() {
        let obj = thin_cup();
        let req = crate::object::parts::resolve(&obj, &[], &[], None).unwrap();
        let m = EnergyModel::new(HandModel::default_hand(), &obj, &req, Config::default()).unwrap();
        let calls = AtomicUsize::new(0);
        let staged = AtomicUsize::new(0);
        let reject = |g: &GraspResult| {
            calls.fetch_add(1, Ordering::Relaxed);
            staged.fetch_add(g.stages.is_some() as usize, Ordering::Relaxed);
            Some(Screened {
                settle_m: 1.0,
                settle_deg: 90.0,
                held: None,
                directions_held: None,
            })
        };
        let o = Options {
            screen: Some(&reject),
            ..Options::new(3, 2)
        };
        let syn = synthesize_with(&m, &obj, &req, &o, &|_, _| {}).unwrap();
        assert!(syn.settle_checked);
        assert_eq!(syn.holding, 0);
        assert_eq!(
            syn.tried,
            3 * candidate_budget(&m.config.validity, true),
            "the budget is spent"
        );
        let passed_load = syn.rejections.unsettled;
        assert!(passed_load > 0, "no candidate passed the load check");
        assert_eq!(
            calls.load(Ordering::Relaxed),
            passed_load,
            "one settle check per load-check pass"
        );
        assert_eq!(staged.load(Ordering::Relaxed), passed_load, "screened without stages");
        assert!(!syn.grasps.is_empty(), "no fill");
        // the fill: those that failed only the settle check first
        let checked: Vec<bool> = syn.grasps.iter().map(|g| g.metrics.settle_mm.is_some()).collect();
        assert!(checked.windows(2).all(|w| w[0] >= w[1]), "{checked:?}");
        for g in &syn.grasps {
            assert!(!g.metrics.holds && g.metrics.valid);
            if let Some(d) = g.metrics.settle_mm {
                assert_eq!((d, g.metrics.settle_deg), (1000.0, Some(90.0)));
            }
        }
        let accept = |_: &GraspResult| {
            Some(Screened {
                settle_m: 0.0,
                settle_deg: 0.0,
                held: None,
                directions_held: None,
            })
        };
        let o = Options {
            screen: Some(&accept),
            ..Options::new(3, 2)
        };
        let syn2 = synthesize_with(&m, &obj, &req, &o, &|_, _| {}).unwrap();
        let plain = synthesize_with(&m, &obj, &req, &Options::new(3, 2), &|_, _| {}).unwrap();
        assert!(!plain.settle_checked && syn2.holding >= plain.holding);
        // the looser load threshold under a settle check: no more candidates needed
        assert!(syn2.tried <= plain.tried);
        let v = &m.config.validity;
        for g in &syn2.grasps {
            let loaded = g.metrics.load_residual <= v.max_load_residual_settled;
            assert_eq!(g.metrics.holds, loaded);
            assert_eq!(g.metrics.settle_mm.is_some(), loaded);
        }
    }

    /// On a thin wall the touch step used to pull phalanges through the wall (object samples
    /// 5–10 mm inside the hand where the optimizer left ≤ 3 mm). The touched pose is now kept
    /// only when it stays within `validity.max_penetration_mm` (or no deeper than before); the
    /// touch still acts on some candidates.
    #[test]
    fn touch_never_pushes_the_hand_through_a_thin_wall() {
        let obj = thin_cup();
        let req = crate::object::parts::resolve(&obj, &[], &[], None).unwrap();
        let hand = HandModel::default_hand();
        let cfg = Config::default();
        let mut untouched_cfg = cfg.clone();
        untouched_cfg.stages.touch_iterations = 0;
        let m = EnergyModel::new(hand.clone(), &obj, &req, cfg.clone()).unwrap();
        let m0 = EnergyModel::new(hand.clone(), &obj, &req, untouched_cfg).unwrap();
        let hull = HullSampler::new(&obj, &req, cfg.init.hull_inflation).unwrap();
        let slots = ContactSlots::new(&hand);
        let mctx = MetricContext::new(&hand, &obj);
        let mut changed = 0;
        for i in 0..8 {
            let g = run_candidate(&m, &obj, &req, &hull, &slots, &mctx, 3, i, false);
            let g0 = run_candidate(&m0, &obj, &req, &hull, &slots, &mctx, 3, i, false);
            let (d, d0) = (g.metrics.max_penetration_mm, g0.metrics.max_penetration_mm);
            assert!(
                d <= d0.max(cfg.validity.max_penetration_mm) + 1e-9,
                "candidate {i}: {d:.2} mm after the touch, {d0:.2} mm before"
            );
            changed += (g.pose.joints != g0.pose.joints) as usize;
        }
        assert!(changed > 0, "the touch acted on no candidate");
    }
}
