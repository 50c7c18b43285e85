//! Part term `E_part = Σ_s relu(δ + r_s − D_O(c_s))` (m): every hand sphere keeps at least
//! δ = `energy.part_margin` between its surface and the non-target parts (`D_O`: unsigned
//! distance to the union of non-target parts, which includes avoided parts). Zero when the
//! hand touches only the target part; absent for whole-object requests.
//! Gradient `∂E/∂c_s = −∇D_O(c_s)`.
use super::{EnergyModel, Sink};
use crate::math::V3;

pub fn eval(m: &EnergyModel, centres: &[V3], mut sink: Sink) -> f64 {
    let Some(off) = &m.off else { return 0.0 };
    let delta = m.config.energy.part_margin;
    let mut e = 0.0;
    for (s, c) in m.hand.spheres.iter().zip(centres) {
        let Some((d, g)) = off.eval_below(c, delta + s.radius) else {
            continue;
        };
        let p = delta + s.radius - d;
        if p > 0.0 {
            e += p;
            if let Some((acc, w)) = sink.as_mut() {
                acc.add_point(s.joint, c, &(g * -*w));
            }
        }
    }
    e
}
