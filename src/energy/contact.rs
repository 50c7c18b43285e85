//! Contact distance `E_dis = Σᵢ D_T(xᵢ)` (m): unsigned distance from each selected contact
//! candidate `xᵢ` (a point on the palmar surface of a link) to the target part's surface
//! (`|sdf|` of the whole object when no part is requested). Zero when every selected
//! contact lies on the target surface. Gradient: `∂E/∂xᵢ = ∇D_T(xᵢ)`.
use super::{EnergyModel, Sink};
use crate::hand::Fk;

pub fn eval(m: &EnergyModel, fk: &Fk, contacts: &[usize], mut sink: Sink) -> f64 {
    let mut e = 0.0;
    for &c in contacts {
        let cc = &m.hand.contacts[c];
        let x = fk.point(cc.joint, &cc.point);
        let (d, g) = m.target_distance(&x);
        e += d;
        if let Some((acc, w)) = sink.as_mut() {
            acc.add_point(cc.joint, &x, &(g * *w));
        }
    }
    e
}
