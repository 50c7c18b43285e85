//! Annealing (DexGraspNet recipe): RMSProp-scaled gradient steps, each contact slot
//! resampled with probability `switch_probability`, Metropolis acceptance at temperature
//! `T₀ · decay^⌊t/period⌋`. The wrist rotation is re-centred after every accepted step
//! (`R_ref ← exp([ω]ₓ) R_ref`, ω ← 0), a local update without singularities.
use super::init::ContactSlots;
use crate::config::AnnealParams;
use crate::energy::{EnergyModel, Terms};
use crate::hand::{GradAcc, HandPose};
use crate::math::{M3, V3, exp_so3, orthonormalize};
use rand::RngExt;
use rand::rngs::StdRng;

/// One recorded optimizer step (for traces).
#[derive(Debug, Clone)]
pub struct TraceStep {
    pub iter: usize,
    pub energy: f64,
    pub terms: Terms,
    pub accepted: bool,
    /// The current (accepted) pose after this step, object frame.
    pub pose: HandPose,
}

/// State after annealing.
#[derive(Debug, Clone)]
pub struct Annealed {
    pub q: Vec<f64>,
    pub r_ref: M3,
    pub contacts: Vec<usize>,
    pub energy: f64,
    pub terms: Terms,
    pub accepted: usize,
}

/// Run the annealing from an initial pose and contact selection.
pub fn anneal(
    m: &EnergyModel,
    slots: &ContactSlots,
    init: &HandPose,
    contacts: Vec<usize>,
    p: &AnnealParams,
    rng: &mut StdRng,
    mut trace: Option<&mut Vec<TraceStep>>,
) -> Annealed {
    let hand = &m.hand;
    let w = &m.config.weights;
    let n = 6 + hand.ndof();
    let mut r_ref = init.rotation;
    let mut q = init.to_params();
    let mut sel = contacts;
    let mut acc = GradAcc::new(hand);
    let mut g = vec![0.0; n];
    let mut terms = m.evaluate(&q, &r_ref, &sel, Some((&mut g, &mut acc)));
    hand.fold_coupled(&mut g[6..]);
    let mut e = terms.total(w);
    let mut ema = vec![0.0; n];
    let mut best = Annealed {
        q: q.clone(),
        r_ref,
        contacts: sel.clone(),
        energy: e,
        terms,
        accepted: 0,
    };
    let mut qn = vec![0.0; n];
    let mut gn = vec![0.0; n];
    let mut accepted = 0;
    for t in 0..p.iterations {
        let s = p.step_size * p.step_decay.powi((t / p.step_period.max(1)) as i32);
        for k in 0..n {
            ema[k] = p.rmsprop_mu * g[k] * g[k] + (1.0 - p.rmsprop_mu) * ema[k];
            let scale = if k < 3 {
                1.0
            } else if k < 6 {
                p.rotation_scale
            } else {
                p.joint_scale
            };
            qn[k] = q[k] - s * scale * g[k] / (ema[k].sqrt() + 1e-6);
        }
        hand.clamp(&mut qn[6..]);
        let mut seln = sel.clone();
        for slot in 0..seln.len() {
            if rng.random::<f64>() < p.switch_probability {
                slots.resample(hand, &mut seln, slot, rng);
            }
        }
        let tn = m.evaluate(&qn, &r_ref, &seln, Some((&mut gn, &mut acc)));
        hand.fold_coupled(&mut gn[6..]);
        let en = tn.total(w);
        let temp = p.temperature * p.temp_decay.powi((t / p.temp_period.max(1)) as i32);
        let u: f64 = rng.random();
        let ok = en < e || u < ((e - en) / temp).exp();
        if ok {
            accepted += 1;
            // re-centre the rotation
            let wv = V3::new(qn[3], qn[4], qn[5]);
            r_ref = orthonormalize(&(exp_so3(&wv) * r_ref));
            qn[3] = 0.0;
            qn[4] = 0.0;
            qn[5] = 0.0;
            std::mem::swap(&mut q, &mut qn);
            std::mem::swap(&mut g, &mut gn);
            sel = seln;
            e = en;
            terms = tn;
            if e < best.energy {
                best = Annealed {
                    q: q.clone(),
                    r_ref,
                    contacts: sel.clone(),
                    energy: e,
                    terms,
                    accepted,
                };
            }
        }
        if let Some(tr) = trace.as_mut() {
            tr.push(TraceStep {
                iter: t,
                energy: e,
                terms,
                accepted: ok,
                pose: HandPose::from_params(&q, &r_ref),
            });
        }
    }
    best.accepted = accepted;
    best
}
