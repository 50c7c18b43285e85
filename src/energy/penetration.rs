//! Object-into-hand penetration `E_pen = Σ_y Σ_l relu(−d_l(y))` (m): for each object
//! surface point `y` (farthest point sampling, `energy.object_points`) and each hand link
//! `l`, the depth of `y` inside the link's analytic shape (capsule or rounded box).
//! Zero when no object point is inside the hand. Gradient: a link moving with velocity
//! `v` changes `d_l(y)` by `−n·v(y)` (n = outward link normal at y), so `y` is recorded as
//! a point of link `l` with `∂E/∂x = n`.
use super::{EnergyModel, Sink};
use crate::hand::Fk;
use crate::hand::geometry::{link_aabb, link_sdf};
use crate::math::V3;

pub fn eval(m: &EnergyModel, fk: &Fk, mut sink: Sink) -> f64 {
    let mut e = 0.0;
    for link in &m.hand.links {
        let (lo, hi) = link_aabb(fk, link, 0.0);
        m.buckets.for_each_in(&lo, &hi, |i| {
            let y = m.points[i];
            if y.x < lo.x || y.y < lo.y || y.z < lo.z || y.x > hi.x || y.y > hi.y || y.z > hi.z {
                return;
            }
            let (d, n): (f64, V3) = link_sdf(fk, link, &y);
            if d < 0.0 {
                e -= d;
                if let Some((acc, w)) = sink.as_mut() {
                    acc.add_point(link.joint, &y, &(n * *w));
                }
            }
        });
    }
    e
}
