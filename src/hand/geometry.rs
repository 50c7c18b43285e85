//! Analytic signed distance of hand links (capsules and rounded boxes).
use super::kinematics::Fk;
use super::model::{HandModel, Link, Shape};
use crate::math::V3;

/// Signed distance (m, negative inside) from a point in the link's joint frame to the
/// link surface, and its gradient (unit outward normal) in that frame.
///
/// Capsule: `d = |p − s(p)| − r` with `s(p)` the closest segment point.
/// Rounded box: `d = |max(|q| − h, 0)| + min(maxᵢ(|qᵢ| − hᵢ), 0) − r`, `q = p − c`.
pub fn shape_sdf_local(shape: &Shape, p: &V3) -> (f64, V3) {
    match shape {
        Shape::Capsule { a, b, radius } => {
            let ab = b - a;
            let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
            let s = a + ab * t;
            let d = p - s;
            let n = d.norm();
            let g = if n > 1e-12 { d / n } else { V3::y() };
            (n - radius, g)
        }
        Shape::RoundedBox { center, half, radius } => {
            let q = p - center;
            let qa = q.abs() - half;
            let outside = qa.map(|x| x.max(0.0));
            let on = outside.norm();
            if on > 0.0 {
                let g = V3::new(
                    outside.x * q.x.signum(),
                    outside.y * q.y.signum(),
                    outside.z * q.z.signum(),
                ) / on;
                (on - radius, g)
            } else {
                let i = qa.imax();
                let mut g = V3::zeros();
                g[i] = q[i].signum();
                (qa[i] - radius, g)
            }
        }
    }
}

/// Signed distance from a world point to a posed link, with world gradient.
#[inline]
pub fn link_sdf(fk: &Fk, link: &Link, p: &V3) -> (f64, V3) {
    let r = &fk.rot[link.joint];
    let local = r.transpose() * (p - fk.pos[link.joint]);
    let (d, g) = shape_sdf_local(&link.shape, &local);
    (d, r * g)
}

/// Axis-aligned world bounds (min, max) of a posed link, grown by `margin` (m).
pub fn link_aabb(fk: &Fk, link: &Link, margin: f64) -> (V3, V3) {
    match &link.shape {
        Shape::Capsule { a, b, radius } => {
            let pa = fk.point(link.joint, a);
            let pb = fk.point(link.joint, b);
            let m = radius + margin;
            (pa.inf(&pb).add_scalar(-m), pa.sup(&pb).add_scalar(m))
        }
        Shape::RoundedBox { center, half, radius } => {
            let r = &fk.rot[link.joint];
            let c = fk.point(link.joint, center);
            let ext = r.abs() * half;
            let m = radius + margin;
            (c - ext.add_scalar(m), c + ext.add_scalar(m))
        }
    }
}

impl HandModel {
    /// Signed distance of a world point to the whole hand (min over links), the link
    /// index and the world gradient.
    pub fn sdf(&self, fk: &Fk, p: &V3) -> (f64, usize, V3) {
        let mut best = (f64::INFINITY, 0, V3::zeros());
        for (i, l) in self.links.iter().enumerate() {
            let (d, g) = link_sdf(fk, l, p);
            if d < best.0 {
                best = (d, i, g);
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn capsule_and_box_distances() {
        let cap = Shape::Capsule {
            a: V3::zeros(),
            b: V3::new(1.0, 0.0, 0.0),
            radius: 0.1,
        };
        let (d, g) = shape_sdf_local(&cap, &V3::new(0.5, 0.3, 0.0));
        assert!((d - 0.2).abs() < 1e-12 && (g - V3::y()).norm() < 1e-12);
        let (d, _) = shape_sdf_local(&cap, &V3::new(0.5, 0.05, 0.0));
        assert!((d + 0.05).abs() < 1e-12);
        let rb = Shape::RoundedBox {
            center: V3::zeros(),
            half: V3::new(1.0, 0.5, 0.2),
            radius: 0.1,
        };
        let (d, g) = shape_sdf_local(&rb, &V3::new(0.0, 0.0, 0.5));
        assert!((d - 0.2).abs() < 1e-12 && (g - V3::z()).norm() < 1e-12);
        let (d, _) = shape_sdf_local(&rb, &V3::new(0.0, 0.0, 0.1));
        assert!((d + 0.2).abs() < 1e-12);
        let (d, _) = shape_sdf_local(&rb, &V3::new(1.3, 0.9, 0.0));
        assert!((d - 0.4).abs() < 1e-12);
    }
}
