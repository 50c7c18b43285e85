//! Grasp-matrix rank term (after Liu et al. 2021): with `G` stacking `Aᵢ = [I₃; [rᵢ]ₓ]`
//! (6×3 per contact, `rᵢ = xᵢ − c` in m) and `M = Σᵢ Aᵢ Aᵢᵀ = G Gᵀ` (6×6),
//! `E_rank = Σⱼ (relu(ε − λⱼ(M)) / ε)²` (dimensionless), ε = `energy.rank_eps`.
//! Zero when every eigenvalue of `G Gᵀ` is at least ε, i.e. the contacts span all wrench
//! directions; it keeps the contacts from collapsing onto one point or line.
//! Gradient (simple eigenvalues, eigenvector `v = [v_f; v_τ]`):
//! `∂λ/∂rᵢ = 2 (v_f + v_τ × rᵢ) × v_τ`.
//! Bound: the 6×6 eigen-decomposition runs at most [`EIGEN_MAX_SWEEPS`] QR sweeps
//! (`SymmetricEigen::try_new`); one that does not converge (non-finite contact positions)
//! makes the term infinite, so the optimizer rejects that state.
use super::{EnergyModel, Sink};
use crate::hand::Fk;
use crate::math::{V3, skew};
use nalgebra::{Matrix6, SymmetricEigen};

/// Iteration cap of the eigen-decomposition (finite 6×6 matrices converge in far fewer).
pub const EIGEN_MAX_SWEEPS: usize = 200;

pub fn eval(m: &EnergyModel, fk: &Fk, contacts: &[usize], mut sink: Sink) -> f64 {
    let eps = m.config.energy.rank_eps;
    let mut mat = Matrix6::<f64>::zeros();
    let mut pts = Vec::with_capacity(contacts.len());
    for &c in contacts {
        let cc = &m.hand.contacts[c];
        let x = fk.point(cc.joint, &cc.point);
        let r = x - m.center;
        let s = skew(&r);
        let mut a = nalgebra::Matrix6x3::<f64>::zeros();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&nalgebra::Matrix3::identity());
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
        mat += a * a.transpose();
        pts.push((cc.joint, x, r));
    }
    let Some(eig) = SymmetricEigen::try_new(mat, f64::EPSILON, EIGEN_MAX_SWEEPS) else {
        return f64::INFINITY;
    };
    let mut e = 0.0;
    for j in 0..6 {
        let lam = eig.eigenvalues[j];
        if lam >= eps {
            continue;
        }
        let s = (eps - lam) / eps;
        e += s * s;
        if let Some((acc, w)) = sink.as_mut() {
            let v = eig.eigenvectors.column(j);
            let vf = V3::new(v[0], v[1], v[2]);
            let vt = V3::new(v[3], v[4], v[5]);
            for (jt, x, r) in &pts {
                let dl = (vf + vt.cross(r)).cross(&vt) * 2.0;
                // dE/dλ = −2 s / ε
                acc.add_point(*jt, x, &(dl * (-2.0 * s / eps * *w)));
            }
        }
    }
    e
}
