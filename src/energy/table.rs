//! Table plane `E_table = Σ_s relu(r_s − (n·c_s − h))` (m) for the plane `n·x = h`
//! (`energy.table`, object frame): hand spheres reaching below the table. Zero without a
//! table or when the hand is above it. Gradient `∂E/∂c_s = −n`.
use super::{EnergyModel, Sink};
use crate::math::V3;

pub fn eval(m: &EnergyModel, centres: &[V3], mut sink: Sink) -> f64 {
    let Some([nx, ny, nz, h]) = m.config.energy.table else {
        return 0.0;
    };
    let n = V3::new(nx, ny, nz).normalize();
    let mut e = 0.0;
    for (s, c) in m.hand.spheres.iter().zip(centres) {
        let p = s.radius - (n.dot(c) - h);
        if p > 0.0 {
            e += p;
            if let Some((acc, w)) = sink.as_mut() {
                acc.add_point(s.joint, c, &(n * -*w));
            }
        }
    }
    e
}
