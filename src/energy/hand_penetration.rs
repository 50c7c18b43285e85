//! Hand-into-object penetration `E_hpen = Σ_s relu(r_s − S(c_s))` (m): for each hand
//! sphere `s` (centre `c_s` on a link axis or the palm core, radius `r_s` equal to the
//! link's surface), how far the link surface around it reaches inside the object (S: the
//! object's signed-distance grid). Zero when every sphere is outside the object.
//! Gradient: `∂E/∂c_s = −∇S(c_s)` for active spheres. With scene obstacles
//! ([`EnergyModel::set_obstacles`]) each sphere also adds `relu(r_s − S_obs(c_s))`, the same
//! for the solids around the object (gradient `−∇S_obs(c_s)`).
use super::{EnergyModel, Sink};
use crate::math::V3;

pub fn eval(m: &EnergyModel, centres: &[V3], mut sink: Sink) -> f64 {
    let mut e = 0.0;
    for (s, c) in m.hand.spheres.iter().zip(centres) {
        // spheres the grid's block bound shows to be clear contribute nothing
        for grid in std::iter::once(&m.sdf).chain(&m.obstacles) {
            let Some((d, g)) = grid.eval_below(c, s.radius) else {
                continue;
            };
            let p = s.radius - d;
            if p > 0.0 {
                e += p;
                if let Some((acc, w)) = sink.as_mut() {
                    acc.add_point(s.joint, c, &(g * -*w));
                }
            }
        }
    }
    e
}
