//! Self-penetration `E_spen` (m): for sphere pairs on different digits,
//! `relu(rᵢ + rⱼ − |cᵢ − cⱼ|)`, plus for middle and distal finger spheres against the palm,
//! `relu(rᵢ − d_palm(cᵢ))` (radii: `self_radius`, slightly below the link surface so that
//! touching neighbours cost nothing). Zero for the open hand.
//! Gradients: pair `∂/∂cᵢ = −u`, `∂/∂cⱼ = u` (u = unit cᵢ − cⱼ); palm: the sphere gets `−n`,
//! the palm (as a point of the wrist at cᵢ) gets `+n`.
use super::{EnergyModel, Sink};
use crate::hand::Fk;
use crate::hand::geometry::link_sdf;
use crate::math::V3;

pub fn eval(m: &EnergyModel, fk: &Fk, centers: &[V3], mut sink: Sink) -> f64 {
    let h = &m.hand;
    let mut e = 0.0;
    for &(i, j) in &h.self_pairs {
        let (a, b) = (&h.spheres[i], &h.spheres[j]);
        let d = centers[i] - centers[j];
        let r = a.self_radius + b.self_radius;
        let n2 = d.norm_squared();
        if n2 >= r * r {
            continue;
        }
        let n = n2.sqrt().max(1e-12);
        e += r - n;
        if let Some((acc, w)) = sink.as_mut() {
            let u = d / n * *w;
            acc.add_point(a.joint, &centers[i], &(-u));
            acc.add_point(b.joint, &centers[j], &u);
        }
    }
    let palm = &h.links[h.palm_link];
    for &i in &h.palm_checks {
        let s = &h.spheres[i];
        let (d, n) = link_sdf(fk, palm, &centers[i]);
        let p = s.self_radius - d;
        if p > 0.0 {
            e += p;
            if let Some((acc, w)) = sink.as_mut() {
                acc.add_point(s.joint, &centers[i], &(n * -*w));
                acc.add_point(palm.joint, &centers[i], &(n * *w));
            }
        }
    }
    e
}
