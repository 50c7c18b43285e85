//! Joint limits `E_joints = Σₖ relu(θₖ − hiₖ) + relu(loₖ − θₖ)` (rad). Zero inside the
//! limits. Gradient `±1` per violated bound.
use super::{EnergyModel, Sink};

pub fn eval(m: &EnergyModel, theta: &[f64], mut sink: Sink) -> f64 {
    let mut e = 0.0;
    for (k, d) in m.hand.dofs.iter().enumerate() {
        let t = theta[k];
        let g = if t > d.hi {
            e += t - d.hi;
            1.0
        } else if t < d.lo {
            e += d.lo - t;
            -1.0
        } else {
            0.0
        };
        if let Some((acc, w)) = sink.as_mut() {
            acc.dtheta[k] += g * *w;
        }
    }
    e
}
