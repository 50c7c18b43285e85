//! Contact forces in linearized friction cones (the lower level of BODex's bilevel problem).
//!
//! Contact `i` at `xᵢ` (object frame, m) with object outward normal `nᵢ` may push with
//! `fᵢ = Σₖ λᵢₖ gᵢₖ`, `λᵢₖ ≥ 0`, over the 8 edges of the friction pyramid
//! `gᵢₖ = −nᵢ + μ (cos φₖ t₁ + sin φₖ t₂)`, `φₖ = 2πk/8` (so `λᵢ = Σₖ λᵢₖ` is the normal
//! force, N). The net wrench on the object is `w = Σᵢ [fᵢ; (xᵢ − c) × fᵢ / L]` (torque over the
//! length scale `L`, so both blocks are in N). [`internal_forces`] solves
//!
//! `min_{λ ≥ 0} ‖W λ − w_target‖² + Σᵢ (λᵢ − F_n)²`
//!
//! by Lawson–Hanson non-negative least squares ([`nnls`]): forces that press every contact with
//! about `F_n` and cancel each other (`w_target = 0`: an internal squeeze that friction can lean
//! on in any direction), or balance a wanted load. The *relative residual*
//! `‖W λ − w_target‖ / (Σᵢ λᵢ + ‖w_target‖)` is 0 when the contacts can hold each other in their
//! cones and 1 when they cannot at all (all pressing one way).
use crate::math::V3;
use nalgebra::{DMatrix, DVector};

/// Edges of the linearized friction cone.
pub const CONE_EDGES: usize = 8;

/// Lawson–Hanson active-set NNLS: `argmin_{x ≥ 0} ‖A x − b‖` ([`nnls_normal`] on `AᵀA`, `Aᵀb`).
pub fn nnls(a: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    let g = a.tr_mul(a);
    let h = a.tr_mul(b);
    DVector::from_vec(nnls_normal(g.as_slice(), h.as_slice(), nnls_tol(a.norm(), b.norm())))
}

/// The optimality tolerance of [`nnls`] for `‖A‖_F` and `‖b‖`: `1e-10 (1 + ‖A‖_F ‖b‖)`.
pub fn nnls_tol(a_norm: f64, b_norm: f64) -> f64 {
    1e-10 * (1.0 + a_norm * b_norm)
}

/// Lawson–Hanson active-set NNLS on the normal equations: `argmin_{x ≥ 0} ‖A x − b‖` given
/// only the Gram matrix `G = AᵀA` (n × n, either storage order: it is symmetric) and `h = Aᵀb`,
/// so that several right-hand sides share one `G` (the cone term's six loads). Each outer step
/// frees the variable of largest gradient `w = h − G x` above `tol` ([`nnls_tol`]); the
/// passive sub-problem `G_PP s = h_P` is solved by Cholesky with a 1e-12 ridge (the factor
/// grows by one row, O(p²), as a variable enters, and is rebuilt when one leaves), and a step
/// that would make a passive variable negative stops where the first one reaches zero.
///
/// Bounded: at most `3·n` outer iterations (one variable enters the passive set each) and
/// `n` inner ones (one leaves at least each).
pub fn nnls_normal(g: &[f64], h: &[f64], tol: f64) -> Vec<f64> {
    let n = h.len();
    debug_assert_eq!(g.len(), n * n);
    let mut x = vec![0.0; n];
    let mut s = vec![0.0; n];
    let mut passive = vec![false; n];
    // the passive set in the order its variables entered, and the Cholesky factor L of
    // G_PP + 1e-12 I in that order (row-major, row stride n); `ok`: the factorization held
    let mut idx: Vec<usize> = Vec::with_capacity(n);
    let mut l = vec![0.0; n * n];
    let mut y = vec![0.0; n];
    let mut ok = true;
    // append row `i` (variable idx[i]) to L, rows 0..i given
    let add_row = |idx: &[usize], l: &mut [f64], i: usize| -> bool {
        let gi = &g[idx[i] * n..(idx[i] + 1) * n];
        for j in 0..=i {
            let mut sum = gi[idx[j]];
            for k in 0..j {
                sum -= l[i * n + k] * l[j * n + k];
            }
            if i == j {
                sum += 1e-12;
                if sum <= 0.0 || !sum.is_finite() {
                    return false;
                }
                l[i * n + i] = sum.sqrt();
            } else {
                l[i * n + j] = sum / l[j * n + j];
            }
        }
        true
    };
    // s = the passive sub-problem's solution (zero outside the passive set; all zero when
    // the factorization failed)
    let solve = |idx: &[usize], l: &[f64], ok: bool, y: &mut [f64], s: &mut [f64]| {
        s.iter_mut().for_each(|v| *v = 0.0);
        if !ok {
            return;
        }
        let p = idx.len();
        for i in 0..p {
            let mut v = h[idx[i]];
            for k in 0..i {
                v -= l[i * n + k] * y[k];
            }
            y[i] = v / l[i * n + i];
        }
        for i in (0..p).rev() {
            let mut v = y[i];
            for k in i + 1..p {
                v -= l[k * n + i] * y[k];
            }
            y[i] = v / l[i * n + i];
        }
        for (k, &j) in idx.iter().enumerate() {
            s[j] = y[k];
        }
    };
    let mut support: Vec<usize> = Vec::with_capacity(n);
    for _ in 0..3 * n {
        // w = h − G x over the (few) non-zero entries of x
        support.clear();
        support.extend((0..n).filter(|&k| x[k] != 0.0));
        let mut best: Option<(usize, f64)> = None;
        for j in 0..n {
            if passive[j] {
                continue;
            }
            let row = &g[j * n..(j + 1) * n];
            let w = h[j] - support.iter().map(|&k| row[k] * x[k]).sum::<f64>();
            // the largest gradient; ties to the lowest index
            if w > tol && best.is_none_or(|(_, b)| w > b) {
                best = Some((j, w));
            }
        }
        let Some((j, _)) = best else {
            break;
        };
        passive[j] = true;
        idx.push(j);
        ok = ok && add_row(&idx, &mut l, idx.len() - 1);
        for _ in 0..n {
            solve(&idx, &l, ok, &mut y, &mut s);
            if (0..n).all(|k| !passive[k] || s[k] > 0.0) {
                x.copy_from_slice(&s);
                break;
            }
            // step from x toward s until the first passive variable reaches zero
            let alpha = (0..n)
                .filter(|&k| passive[k] && s[k] <= 0.0)
                .map(|k| x[k] / (x[k] - s[k]))
                .fold(1.0f64, f64::min);
            for k in 0..n {
                x[k] += (s[k] - x[k]) * alpha;
                if passive[k] && x[k] <= 1e-14 {
                    passive[k] = false;
                    x[k] = 0.0;
                }
            }
            // the variables that left: factor the rest again, in their order
            let before = idx.len();
            idx.retain(|&k| passive[k]);
            if idx.len() != before {
                ok = (0..idx.len()).all(|i| add_row(&idx, &mut l, i));
            }
        }
    }
    x
}

/// Two unit tangents orthogonal to the unit normal `n`.
pub fn tangents(n: &V3) -> (V3, V3) {
    let a = if n.x.abs() < 0.9 { V3::x() } else { V3::y() };
    let t1 = n.cross(&a).normalize();
    (t1, n.cross(&t1))
}

/// Result of the contact-force problem.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactForces {
    /// Force of the hand on the object at each contact (N, object frame).
    pub forces: Vec<V3>,
    /// `‖W λ − w_target‖ / (Σᵢ λᵢ + ‖w_target‖)` (module docs); 1 without contacts.
    pub residual: f64,
}

/// Internal (or load-balancing) contact forces, module docs. `contacts`: (point, outward
/// object normal); `center`: torque origin; `length`: torque scale L (m); `load`: the target
/// wrench `[force N; torque N·m]` the contacts should produce (zero for a pure squeeze).
pub fn internal_forces(
    contacts: &[(V3, V3)],
    center: &V3,
    length: f64,
    mu: f64,
    normal_force: f64,
    load: &[f64; 6],
) -> ContactForces {
    let nc = contacts.len();
    if nc == 0 {
        return ContactForces {
            forces: Vec::new(),
            residual: 1.0,
        };
    }
    let cols = nc * CONE_EDGES;
    let mut a = DMatrix::zeros(6 + nc, cols);
    let mut gens = Vec::with_capacity(cols);
    for (i, (x, n)) in contacts.iter().enumerate() {
        let (t1, t2) = tangents(n);
        let r = x - center;
        for k in 0..CONE_EDGES {
            let phi = std::f64::consts::TAU * k as f64 / CONE_EDGES as f64;
            let g = -n + (t1 * phi.cos() + t2 * phi.sin()) * mu;
            let tq = r.cross(&g) / length;
            let c = i * CONE_EDGES + k;
            for d in 0..3 {
                a[(d, c)] = g[d];
                a[(3 + d, c)] = tq[d];
            }
            a[(6 + i, c)] = 1.0;
            gens.push(g);
        }
    }
    let mut b = DVector::zeros(6 + nc);
    for d in 0..3 {
        b[d] = load[d];
        b[3 + d] = load[3 + d] / length;
    }
    for i in 0..nc {
        b[6 + i] = normal_force;
    }
    let lam = nnls(&a, &b);
    let forces: Vec<V3> = (0..nc)
        .map(|i| {
            (0..CONE_EDGES)
                .map(|k| gens[i * CONE_EDGES + k] * lam[i * CONE_EDGES + k])
                .sum()
        })
        .collect();
    let wrench = a.rows(0, 6) * &lam - b.rows(0, 6);
    let scale = lam.sum() + b.rows(0, 6).norm();
    ContactForces {
        forces,
        residual: if scale > 0.0 {
            (wrench.norm() / scale).min(1.0)
        } else {
            1.0
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn nnls_matches_brute_force_on_small_problems() {
        use rand::{RngExt, SeedableRng, rngs::StdRng};
        let mut rng = StdRng::seed_from_u64(3);
        for _ in 0..30 {
            let a = DMatrix::from_fn(5, 3, |_, _| rng.random_range(-1.0..1.0));
            let b = DVector::from_fn(5, |_, _| rng.random_range(-1.0..1.0));
            let x = nnls(&a, &b);
            assert!(x.iter().all(|v| *v >= 0.0));
            // brute force over the 8 active sets
            let mut best = f64::INFINITY;
            for mask in 0..8u32 {
                let idx: Vec<usize> = (0..3).filter(|j| mask >> j & 1 == 1).collect();
                let ap = a.select_columns(&idx);
                let Some(c) = (ap.transpose() * &ap).cholesky() else {
                    continue;
                };
                let s = c.solve(&(ap.transpose() * &b));
                if s.iter().any(|v| *v < 0.0) {
                    continue;
                }
                best = best.min((&ap * s - &b).norm());
            }
            best = best.min(b.norm());
            assert!(((&a * &x - &b).norm() - best).abs() < 1e-9);
        }
    }
    #[test]
    fn opposed_pinch_balances_and_one_sided_does_not() {
        let c = V3::zeros();
        let pinch = [(V3::new(0.02, 0.0, 0.0), V3::x()), (V3::new(-0.02, 0.0, 0.0), -V3::x())];
        let f = internal_forces(&pinch, &c, 0.05, 0.3, 1.0, &[0.0; 6]);
        assert!(f.residual < 1e-6, "{}", f.residual);
        // each presses inward with 1 N
        assert!((f.forces[0] + V3::x()).norm() < 1e-6 && (f.forces[1] - V3::x()).norm() < 1e-6);
        let one_side = [(V3::new(0.02, 0.0, 0.0), V3::x()), (V3::new(0.02, 0.01, 0.0), V3::x())];
        let g = internal_forces(&one_side, &c, 0.05, 0.3, 1.0, &[0.0; 6]);
        assert!(g.residual > 0.99, "{}", g.residual);
        // a load along +z is carried by friction (1 N normal each, μ 0.3: up to 0.6 N)
        let h = internal_forces(&pinch, &c, 0.05, 0.3, 1.0, &[0.0, 0.0, 0.5, 0.0, 0.0, 0.0]);
        assert!(h.residual < 1e-6, "{}", h.residual);
        assert!((h.forces[0] + h.forces[1] - V3::new(0.0, 0.0, 0.5)).norm() < 1e-6);
    }
}
