//! Small rotation helpers on `nalgebra` types (f64).
use nalgebra::{Matrix3, Rotation3, Vector3};

/// 3-vector, metres unless stated.
pub type V3 = Vector3<f64>;
/// 3×3 matrix.
pub type M3 = Matrix3<f64>;

/// The six signed unit axes +x, −x, +y, −y, +z, −z, in that order: the load and gravity
/// directions of the hold tests.
pub const SIGNED_AXES: [[f64; 3]; 6] = [
    [1.0, 0.0, 0.0],
    [-1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, -1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, 0.0, -1.0],
];

/// Skew matrix `[w]ₓ` with `[w]ₓ v = w × v`.
pub fn skew(w: &V3) -> M3 {
    M3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// Rodrigues: `exp([w]ₓ)`, rotation by |w| radians about w/|w|.
pub fn exp_so3(w: &V3) -> M3 {
    *Rotation3::new(*w).matrix()
}

/// Rotation about a unit axis by angle (radians).
pub fn axis_angle(axis: &V3, angle: f64) -> M3 {
    exp_so3(&(axis * angle))
}

/// Logarithm of a rotation matrix: the axis-angle vector `w` (|w| ≤ π) with `exp([w]ₓ) = R`.
pub fn log_so3(r: &M3) -> V3 {
    let rot = Rotation3::from_matrix_unchecked(*r);
    rot.scaled_axis()
}

/// Left Jacobian of SO(3): `exp([w + δ]ₓ) ≈ exp([J_l(w) δ]ₓ) exp([w]ₓ)`.
///
/// `J_l(w) = I + (1 − cos θ)/θ² [w]ₓ + (θ − sin θ)/θ³ [w]ₓ²`, θ = |w|; series near 0.
pub fn left_jacobian(w: &V3) -> M3 {
    let t2 = w.norm_squared();
    let k = skew(w);
    let (a, b) = if t2 < 1e-8 {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let t = t2.sqrt();
        ((1.0 - t.cos()) / t2, (t - t.sin()) / (t2 * t))
    };
    M3::identity() + k * a + k * k * b
}

/// Re-orthonormalize a rotation matrix (Gram–Schmidt on columns); keeps long products exact.
pub fn orthonormalize(r: &M3) -> M3 {
    let x = r.column(0).normalize();
    let y0 = r.column(1);
    let y = (y0 - x * x.dot(&y0)).normalize();
    let z = x.cross(&y);
    M3::from_columns(&[x, y, z])
}

/// A 3 × 3 matrix from row-major arrays (as our JSON formats store rotations).
pub fn from_rows(r: &[[f64; 3]; 3]) -> M3 {
    M3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    )
}

/// The row-major arrays of a 3 × 3 matrix ([`from_rows`]'s inverse).
pub fn to_rows(r: &M3) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]])
}

/// Whether `r` is a rotation read from a file: finite, `‖RᵀR − I‖ < 10⁻⁶` and
/// `|det R − 1| < 10⁻⁶`.
pub fn is_rotation(r: &M3) -> bool {
    r.iter().all(|x| x.is_finite())
        && (r.transpose() * r - M3::identity()).norm() < 1e-6
        && (r.determinant() - 1.0).abs() < 1e-6
}

/// RNG seed of candidate `i` (SplitMix64 of `seed` and `i`).
pub fn candidate_seed(seed: u64, i: usize) -> u64 {
    let mut z = seed
        ^ (i as u64)
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0x632B_E59B_D9B4_E019);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Uniform random rotation: a normalized 4-D Gaussian quaternion (the draw of the dataset
/// units and of training augmentation; `plan::generate::random_rotation` is Shoemake's method).
pub fn uniform_rotation(rng: &mut rand::rngs::StdRng) -> M3 {
    let mut q = [0.0f64; 4];
    for x in &mut q {
        *x = rand_distr::Distribution::sample(&rand_distr::StandardNormal, rng);
    }
    let quat = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
    *quat.to_rotation_matrix().matrix()
}

/// The smallest rotation taking the direction of `a` to that of `b` (both normalized here); a
/// half turn about an axis perpendicular to `a` when they are opposite.
pub fn rotation_between(a: &V3, b: &V3) -> M3 {
    let (a, b) = (a.normalize(), b.normalize());
    let c = a.cross(&b);
    let s = c.norm();
    let d = a.dot(&b);
    if s < 1e-9 {
        if d > 0.0 {
            return M3::identity();
        }
        // half turn about any axis perpendicular to a
        let q = if a.x.abs() < 0.9 { V3::x() } else { V3::y() };
        return axis_angle(&a.cross(&q).normalize(), std::f64::consts::PI);
    }
    axis_angle(&(c / s), s.atan2(d))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn left_jacobian_matches_finite_differences() {
        let w = V3::new(0.3, -1.1, 0.7);
        let jl = left_jacobian(&w);
        let r0 = exp_so3(&w);
        let h = 1e-6;
        for k in 0..3 {
            let mut d = V3::zeros();
            d[k] = h;
            let r1 = exp_so3(&(w + d));
            // r1 r0ᵀ ≈ exp([J_l d]ₓ)
            // vee of the antisymmetric part: accurate for tiny rotations
            let d = r1 * r0.transpose();
            let delta = V3::new(d[(2, 1)] - d[(1, 2)], d[(0, 2)] - d[(2, 0)], d[(1, 0)] - d[(0, 1)]) / (2.0 * h);
            let col = jl.column(k);
            assert!((delta - col).norm() < 1e-5, "{delta} vs {col}");
        }
    }
    #[test]
    fn log_inverts_exp() {
        let w = V3::new(-0.4, 0.2, 2.0);
        assert!((log_so3(&exp_so3(&w)) - w).norm() < 1e-12);
    }
}
