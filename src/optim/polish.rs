//! Quasi-Newton polish of the continuous variables `q = [t, ω, θ]` with contacts fixed:
//! argmin's L-BFGS with More–Thuente line search on `Vec<f64>` parameters (argmin-math's
//! `vec` backend; see STACK notes). Joint angles are clamped to their limits afterwards and
//! the polish is kept only if it lowers the energy.
//!
//! Bound: argmin runs its inner More–Thuente search with no iteration cap, so the cost
//! function itself counts evaluations (value or gradient) and stops the run with an error
//! after [`EVALS_PER_ITERATION`] × `polish.iterations` + [`EVALS_EXTRA`] of them, or at the
//! first NaN energy; the best parameters found so far are then discarded and the unpolished
//! pose is kept.
use crate::energy::{EnergyModel, Terms};
use crate::hand::GradAcc;
use crate::math::M3;
use argmin::core::{CostFunction, Error as ArgminError, Executor, Gradient, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Evaluation budget per L-BFGS iteration (More–Thuente typically needs 1–3).
pub const EVALS_PER_ITERATION: usize = 50;
/// Evaluations allowed on top of the per-iteration budget.
pub const EVALS_EXTRA: usize = 100;

struct Problem<'a> {
    m: &'a EnergyModel,
    r_ref: M3,
    contacts: &'a [usize],
    evals: AtomicUsize,
    budget: usize,
}

impl Problem<'_> {
    fn count(&self) -> Result<(), ArgminError> {
        if self.evals.fetch_add(1, Ordering::Relaxed) >= self.budget {
            return Err(ArgminError::msg("polish: evaluation budget spent"));
        }
        Ok(())
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, q: &Vec<f64>) -> Result<f64, ArgminError> {
        self.count()?;
        // coupled DoFs follow their sources: the cost is E(couple(q))
        let mut q = q.clone();
        self.m.hand.couple(&mut q[6..]);
        let t = self.m.evaluate(&q, &self.r_ref, self.contacts, None);
        let e = t.total(&self.m.config.weights);
        if e.is_nan() {
            return Err(ArgminError::msg("polish: NaN energy"));
        }
        Ok(e)
    }
}

impl Gradient for Problem<'_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, q: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        self.count()?;
        let mut g = vec![0.0; q.len()];
        let mut acc = GradAcc::new(&self.m.hand);
        let mut q = q.clone();
        self.m.hand.couple(&mut q[6..]);
        self.m
            .evaluate(&q, &self.r_ref, self.contacts, Some((&mut g, &mut acc)));
        self.m.hand.fold_coupled(&mut g[6..]);
        Ok(g)
    }
}

/// Polish; returns the (possibly unchanged) parameters, energy and terms.
pub fn polish(m: &EnergyModel, q: &[f64], r_ref: &M3, contacts: &[usize], e0: f64) -> (Vec<f64>, f64, Terms) {
    let p = &m.config.polish;
    let base_terms = m.evaluate(q, r_ref, contacts, None);
    if p.iterations == 0 {
        return (q.to_vec(), e0, base_terms);
    }
    let problem = Problem {
        m,
        r_ref: *r_ref,
        contacts,
        evals: AtomicUsize::new(0),
        budget: EVALS_PER_ITERATION * p.iterations as usize + EVALS_EXTRA,
    };
    let solver = LBFGS::new(MoreThuenteLineSearch::new(), p.memory);
    let res = Executor::new(problem, solver)
        .configure(|s| s.param(q.to_vec()).max_iters(p.iterations))
        .run();
    let best = match res {
        Ok(r) => r.state().get_best_param().cloned(),
        Err(_) => None,
    };
    if let Some(mut qb) = best {
        m.hand.clamp(&mut qb[6..]);
        if qb.iter().all(|x| x.is_finite()) {
            let t = m.evaluate(&qb, r_ref, contacts, None);
            let e = t.total(&m.config.weights);
            if e < e0 {
                return (qb, e, t);
            }
        }
    }
    (q.to_vec(), e0, base_terms)
}
