//! Friction-cone load residual (BODex's lower-level QP as an energy term): can the selected
//! contacts, pushing inside their linearized friction cones, hold the hold test's loads?
//!
//! Contact `i` at `xᵢ` (object frame, m) with object outward normal `nᵢ = ∇S/|∇S|` (distance
//! grid S) pushes with `fᵢ = sᵢ Σₖ λᵢₖ gᵢₖ`, `λ ≥ 0`, over the [`CONE_EDGES`] edges
//! `gᵢₖ = −nᵢ + μ (cos φₖ t₁ᵢ + sin φₖ t₂ᵢ)` of the friction pyramid (`t₁ᵢ, t₂ᵢ` from
//! [`tangents`], μ = `energy.cone_mu`). `sᵢ = relu(−hᵢ·nᵢ)` with `hᵢ` the hand surface's
//! outward normal at the contact: a contact whose link surface does not face the object
//! pushes with nothing. For each load `w_d` of the hold test — a force of `energy.cone_load`
//! N along ±x, ±y, ±z at the torque origin `c` — the contacts must cancel it:
//!
//! `E_d = min_{λ ≥ 0} ‖W λ + w_d‖² + ρ ‖Sλ‖²`, `E_cone = (1/6) Σ_d E_d` (N²),
//!
//! with `W` the 6 × 8k wrench matrix (columns `sᵢ [gᵢₖ; (xᵢ − c) × gᵢₖ / L]`, torque over the
//! length `L` (m) of [`EnergyModel::torque_length`], so every row is in N), `(Sλ)ᵢ = Σₖ λᵢₖ`
//! the normal forces and ρ = `energy.cone_rho` the price of pressing. Solved exactly by
//! Lawson–Hanson NNLS on the normal equations ([`super::contact_forces::nnls_normal`]; one
//! Gram matrix `WᵀW + ρ SᵀS` for the six loads, built from W's six rows, and the residual
//! summed over the non-zero forces only). About 0 when the contacts hold every load with
//! moderate forces; `cone_load²` for a load no force in the cones can resist.
//!
//! Gradient (envelope theorem: λ* is optimal and its constraints do not depend on the pose,
//! so `dE_d/dx = ∂E_d/∂x` at fixed λ*), with the residual `e = W λ* + w_d = [e_f; e_τ]`,
//! `rᵢ = xᵢ − c` and for each column (i, k) with `λ = λᵢₖ`:
//! `∂E/∂gᵢₖ = 2 λ sᵢ (e_f + e_τ × rᵢ / L)`, `∂E/∂rᵢ += 2 λ sᵢ gᵢₖ × e_τ / L`,
//! `∂E/∂sᵢ += 2 λ (e_f·gᵢₖ + e_τ·(rᵢ × gᵢₖ) / L)`; then through
//! `∂gᵢₖ/∂nᵢ` (tangents included), `∂nᵢ/∂xᵢ = (I − nᵢnᵢᵀ) H/|∇S|` (H: Hessian of S),
//! `∂sᵢ/∂nᵢ = −hᵢ`, `∂sᵢ/∂hᵢ = −nᵢ` (hᵢ turns with its link). The gradient is exact where the
//! active set of λ* does not change; it is checked against finite differences.
pub use super::contact_forces::{CONE_EDGES, nnls, tangents};
use super::contact_forces::{nnls_normal, nnls_tol};
use super::{EnergyModel, Sink};
use crate::hand::Fk;
use crate::math::{M3, V3};

/// The six loads: unit forces along ±x, ±y, ±z (scaled by `energy.cone_load`).
pub const LOAD_DIRECTIONS: [[f64; 3]; 6] = crate::math::SIGNED_AXES;

/// Pull back `v = ∂E/∂g` through `g = −n + μ (cos φ t₁ + sin φ t₂)` to `∂E/∂n`
/// (`t₁ = u/|u|`, `u = n × a`, `t₂ = n × t₁`, a the fixed helper axis of [`tangents`]).
fn pull_back_normal(n: &V3, t1: &V3, mu: f64, (cos, sin): (f64, f64), v: &V3) -> V3 {
    let a = if n.x.abs() < 0.9 { V3::x() } else { V3::y() };
    let un = n.cross(&a).norm();
    // J_t1ᵀ w = a × ((I − t₁t₁ᵀ) w) / |u|
    let jt1 = |w: &V3| a.cross(&(w - t1 * t1.dot(w))) / un;
    // J_t2ᵀ w = t₁ × w + J_t1ᵀ (w × n)
    let jt2 = |w: &V3| t1.cross(w) + jt1(&w.cross(n));
    -v + (jt1(v) * cos + jt2(v) * sin) * mu
}

pub fn eval(m: &EnergyModel, fk: &Fk, contacts: &[usize], mut sink: Sink) -> f64 {
    let p = &m.config.energy;
    let (mu, rho, load, len) = (p.cone_mu, p.cone_rho, p.cone_load, m.torque_length);
    let nc = contacts.len();
    if nc == 0 {
        return load * load;
    }
    struct C {
        joint: usize,
        x: V3,
        r: V3,
        n: V3,
        t1: V3,
        t2: V3,
        h: V3,
        s: f64,
        pn: M3,
    }
    let mut cs = Vec::with_capacity(nc);
    for &c in contacts {
        let cc = &m.hand.contacts[c];
        let x = fk.point(cc.joint, &cc.point);
        let (n, pn) = m.normal_and_jacobian(&x);
        let (t1, t2) = tangents(&n);
        let h = fk.rot[cc.joint] * cc.normal;
        let s = (-h.dot(&n)).max(0.0);
        cs.push(C {
            joint: cc.joint,
            x,
            r: x - m.center,
            n,
            t1,
            t2,
            h,
            s,
            pn,
        });
    }
    let cols = nc * CONE_EDGES;
    // (cos φₖ, sin φₖ) of the pyramid's edges
    let trig: [(f64, f64); CONE_EDGES] = std::array::from_fn(|k| {
        let phi = std::f64::consts::TAU * k as f64 / CONE_EDGES as f64;
        (phi.cos(), phi.sin())
    });
    // the columns of W (force; torque / L), each scaled by its contact's sᵢ
    let mut wc: Vec<[f64; 6]> = Vec::with_capacity(cols);
    let mut gens = Vec::with_capacity(cols);
    for c in &cs {
        for &(cos, sin) in &trig {
            let g = -c.n + (c.t1 * cos + c.t2 * sin) * mu;
            let tq = c.r.cross(&g) / len;
            wc.push([c.s * g.x, c.s * g.y, c.s * g.z, c.s * tq.x, c.s * tq.y, c.s * tq.z]);
            gens.push((g, (cos, sin)));
        }
    }
    // one Gram matrix `WᵀW + ρ SᵀS` for the six loads (SᵀS: 1 between columns of one contact)
    let mut gram = vec![0.0; cols * cols];
    for i in 0..cols {
        for j in 0..=i {
            let mut v: f64 = (0..6).map(|r| wc[i][r] * wc[j][r]).sum();
            if i / CONE_EDGES == j / CONE_EDGES {
                v += rho;
            }
            gram[i * cols + j] = v;
            gram[j * cols + i] = v;
        }
    }
    // ‖[W; √ρ S]‖_F for the tolerance
    let a_norm = (wc.iter().flatten().map(|v| v * v).sum::<f64>() + rho * cols as f64).sqrt();
    let tol = nnls_tol(a_norm, load);
    let mut total = 0.0;
    // per contact: ∂E/∂n, ∂E/∂r, ∂E/∂s
    let mut dn = vec![V3::zeros(); nc];
    let mut dr = vec![V3::zeros(); nc];
    let mut ds = vec![0.0; nc];
    let mut h = vec![0.0; cols];
    for dir in LOAD_DIRECTIONS {
        // the load w_d = load·dir (force rows only); h = Wᵀ(−w_d)
        for (hj, col) in h.iter_mut().zip(&wc) {
            *hj = -load * (0..3).map(|d| col[d] * dir[d]).sum::<f64>();
        }
        let lam = nnls_normal(&gram, &h, tol);
        // residual e = W λ + w_d and the pressing part ρ Σᵢ (Σₖ λᵢₖ)²
        let mut e = [0.0; 6];
        for d in 0..3 {
            e[d] = load * dir[d];
        }
        let mut press = 0.0;
        for (i, li) in lam.chunks(CONE_EDGES).enumerate() {
            let mut sum = 0.0;
            for (k, &l) in li.iter().enumerate() {
                if l != 0.0 {
                    let col = &wc[i * CONE_EDGES + k];
                    for r in 0..6 {
                        e[r] += col[r] * l;
                    }
                    sum += l;
                }
            }
            press += sum * sum;
        }
        total += e.iter().map(|v| v * v).sum::<f64>() + rho * press;
        if sink.is_none() {
            continue;
        }
        let ef = V3::new(e[0], e[1], e[2]);
        let et = V3::new(e[3], e[4], e[5]);
        for (i, c) in cs.iter().enumerate() {
            for k in 0..CONE_EDGES {
                let l = lam[i * CONE_EDGES + k];
                if l == 0.0 {
                    continue;
                }
                let (g, trig_k) = gens[i * CONE_EDGES + k];
                let dg = (ef + et.cross(&c.r) / len) * (2.0 * l * c.s);
                dn[i] += pull_back_normal(&c.n, &c.t1, mu, trig_k, &dg);
                dr[i] += g.cross(&et) * (2.0 * l * c.s / len);
                ds[i] += 2.0 * l * (ef.dot(&g) + et.dot(&c.r.cross(&g)) / len);
            }
        }
    }
    let scale = 1.0 / LOAD_DIRECTIONS.len() as f64;
    if let Some((acc, w)) = sink.as_mut() {
        for (i, c) in cs.iter().enumerate() {
            let mut gn = dn[i];
            let mut gh = V3::zeros();
            if c.s > 0.0 {
                gn -= c.h * ds[i];
                gh = -c.n * ds[i];
            }
            let gx = dr[i] + c.pn.transpose() * gn;
            acc.add_point(c.joint, &c.x, &(gx * (*w * scale)));
            acc.add_dir(c.joint, &c.h, &(gh * (*w * scale)));
        }
    }
    total * scale
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::hand::HandModel;
    use crate::object::{parts, procedural::demo_object};
    use crate::optim::init::{HullSampler, initial_pose};
    use nalgebra::{DMatrix, DVector};
    use rand::{SeedableRng, rngs::StdRng};

    /// The structured Gram matrix and residual give the value of the problem written out as
    /// one dense NNLS per load: `‖[W; √ρ S] λ − [−w_d; 0]‖²` by [`nnls`].
    #[test]
    fn the_term_equals_the_dense_problem_solved_per_load() {
        let obj = demo_object().unwrap();
        let req = parts::resolve(&obj, &["handle".into()], &[], None).unwrap();
        let m = EnergyModel::new(HandModel::default_hand(), &obj, &req, Config::default()).unwrap();
        let hull = HullSampler::new(&obj, &req, 0.0).unwrap();
        let mut ip = m.config.init.clone();
        ip.standoff = [-0.02, 0.0];
        let mut rng = StdRng::seed_from_u64(3);
        let p = &m.config.energy;
        let (mu, rho, load, len) = (p.cone_mu, p.cone_rho, p.cone_load, m.torque_length);
        let nh = m.hand.contacts.len();
        let mut pressing = 0;
        for trial in 0..8 {
            let pose = initial_pose(&m.hand, &hull, &ip, &mut rng);
            let fk = m.hand.fk_params(&pose.to_params(), &pose.rotation);
            let contacts: Vec<usize> = (0..4 + trial % 2).map(|k| (k * nh / 5 + trial) % nh).collect();
            let nc = contacts.len();
            let cols = nc * CONE_EDGES;
            let mut a = DMatrix::zeros(6 + nc, cols);
            for (i, &c) in contacts.iter().enumerate() {
                let cc = &m.hand.contacts[c];
                let x = fk.point(cc.joint, &cc.point);
                let (n, _) = m.normal_and_jacobian(&x);
                let (t1, t2) = tangents(&n);
                let s = (-(fk.rot[cc.joint] * cc.normal).dot(&n)).max(0.0);
                for k in 0..CONE_EDGES {
                    let phi = std::f64::consts::TAU * k as f64 / CONE_EDGES as f64;
                    let g = -n + (t1 * phi.cos() + t2 * phi.sin()) * mu;
                    let tq = (x - m.center).cross(&g) / len;
                    for d in 0..3 {
                        a[(d, i * CONE_EDGES + k)] = s * g[d];
                        a[(3 + d, i * CONE_EDGES + k)] = s * tq[d];
                    }
                    a[(6 + i, i * CONE_EDGES + k)] = rho.sqrt();
                }
            }
            let mut want = 0.0;
            for dir in LOAD_DIRECTIONS {
                let mut b = DVector::zeros(6 + nc);
                for d in 0..3 {
                    b[d] = -dir[d] * load;
                }
                let lam = nnls(&a, &b);
                pressing += lam.iter().any(|&l| l > 0.0) as usize;
                want += (&a * &lam - &b).norm_squared() / 6.0;
            }
            let got = eval(&m, &fk, &contacts, None);
            assert!(
                (got - want).abs() <= 1e-9 * want.max(1e-3),
                "trial {trial}: {got} vs {want}"
            );
        }
        assert!(pressing > 10, "{pressing} loads met by pressing contacts");
    }
}
