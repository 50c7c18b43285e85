//! Force closure (DexGraspNet): `E_fc = ‖nᵀG‖² = ‖Σᵢ nᵢ‖² + ‖Σᵢ rᵢ × nᵢ‖²`, the squared
//! net wrench of unit normal forces at the selected contacts, with `nᵢ = ∇S(xᵢ)/|∇S(xᵢ)|`
//! the object's outward normal (gradient of the signed-distance grid S) and
//! `rᵢ = xᵢ − c` (m) from the object's centre of mass `c`
//! ([`crate::object::Object::mass_center`]). Units: force part dimensionless, torque part m².
//! Zero when the unit normal forces balance (e.g. two antipodal contacts on a sphere).
//!
//! Gradient, with `F = Σ nᵢ`, `T = Σ rᵢ × nᵢ`, `Pᵢ = (I − nᵢnᵢᵀ) Hᵢ / |∇S|` (H: Hessian of S):
//! `∂E/∂xᵢ = 2 Pᵢᵀ (F + T × rᵢ) + 2 nᵢ × T`.
use super::{EnergyModel, Sink};
use crate::hand::Fk;
use crate::math::{M3, V3};

pub fn eval(m: &EnergyModel, fk: &Fk, contacts: &[usize], mut sink: Sink) -> f64 {
    let k = contacts.len();
    let mut xs = Vec::with_capacity(k);
    let mut ns = Vec::with_capacity(k);
    let mut ps: Vec<M3> = Vec::with_capacity(k);
    let mut f = V3::zeros();
    let mut t = V3::zeros();
    for &c in contacts {
        let cc = &m.hand.contacts[c];
        let x = fk.point(cc.joint, &cc.point);
        let (n, pn) = m.normal_and_jacobian(&x);
        let r = x - m.center;
        f += n;
        t += r.cross(&n);
        xs.push((cc.joint, x, r));
        ns.push(n);
        ps.push(pn);
    }
    if let Some((acc, w)) = sink.as_mut() {
        for i in 0..k {
            let (j, x, r) = xs[i];
            let g = ps[i].transpose() * (f + t.cross(&r)) * 2.0 + ns[i].cross(&t) * 2.0;
            acc.add_point(j, &x, &(g * *w));
        }
    }
    f.norm_squared() + t.norm_squared()
}
