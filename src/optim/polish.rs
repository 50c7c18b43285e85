//! Quasi-Newton polish of the continuous variables `q = [t, ω, θ]` with contacts fixed:
//! argmin's L-BFGS with More–Thuente line search on `Vec<f64>` parameters (argmin-math's
//! `vec` backend; see STACK notes). Joint angles are clamped to their limits afterwards and
//! the polish is kept only if it lowers the energy.
use crate::energy::{EnergyModel, Terms};
use crate::hand::GradAcc;
use crate::math::M3;
use argmin::core::{CostFunction, Error as ArgminError, Executor, Gradient, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;

struct Problem<'a> {
    m: &'a EnergyModel,
    r_ref: M3,
    contacts: &'a [usize],
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, q: &Vec<f64>) -> Result<f64, ArgminError> {
        let t = self.m.evaluate(q, &self.r_ref, self.contacts, None);
        Ok(t.total(&self.m.config.weights))
    }
}

impl Gradient for Problem<'_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, q: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        let mut g = vec![0.0; q.len()];
        let mut acc = GradAcc::new(&self.m.hand);
        self.m.evaluate(q, &self.r_ref, self.contacts, Some((&mut g, &mut acc)));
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
