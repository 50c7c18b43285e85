//! The field's evaluation metrics (`../shared/ANCHORS.md` §3), per grasp and aggregated.
//!
//! - **Penetration depth** (mm): deepest hand surface sample inside the object (exact
//!   distance), and the deepest object surface sample inside the hand.
//! - **Intersection volume** (cm³): the object voxelized at `pitch` (0.5 cm); voxel centres
//!   inside the object and inside the hand, × pitch³.
//! - **Contact**: a grasp is in contact if any hand point is inside or within 5 mm of the
//!   object; the contact ratio is the share of grasps in contact. Digits in contact as in
//!   [`crate::validity`].
//! - **Part accuracy**: share of contacts on the requested part; share of grasps touching an
//!   avoided part.
//! - **Q1 (ε-metric)**: contacts are the links within 5 mm; each gets an 8-edge linearized
//!   friction cone (μ = `q1_friction`, 0.5) around the inward normal; primitive wrenches
//!   `[f; (c − o) × f / ρ]` (o: object centroid, ρ: half the bounding-box diagonal, so torque
//!   is in force units). Q1 is the radius of the largest origin-centred ball inside their
//!   convex hull, `min_u max_k u·w_k` over unit directions u; we estimate it over 4096 fixed
//!   directions on S⁵ (an upper bound that converges to Q1) and report 0 when some direction
//!   has a negative support (no force closure).
//! - **Force-closure residual**: `‖Σ nᵢ‖² + ‖Σ (cᵢ − o) × nᵢ‖²` over the same contacts
//!   (DexGraspNet's E_fc at the final contacts, m² for the torque part).
//! - **Diversity**: hand keypoints (16 joints + 5 fingertips, object frame, cm) of a set of
//!   grasps, K-means with 20 clusters (k-means++ seeded, 100 iterations), entropy of the
//!   cluster histogram (max ln 20 ≈ 3.0) and mean cluster size (HALO protocol); and the mean
//!   over DoFs of the joint-angle standard deviation (rad, DexGraspNet).
use crate::hand::{Fk, HandModel, HandPose};
use crate::math::V3;
use crate::object::Object;
use crate::validity::Contact;
use rand::{RngExt, SeedableRng, rngs::StdRng};
use serde::{Deserialize, Serialize};

/// Voxel centres inside an object, for intersection volume.
#[derive(Debug, Clone)]
pub struct Voxels {
    pub pitch: f64,
    pub centres: Vec<V3>,
}

impl Voxels {
    /// Voxelize at `pitch` (m): centres on a grid over the bounding box with negative
    /// signed distance.
    pub fn new(obj: &Object, pitch: f64) -> Voxels {
        let (lo, hi) = obj.bbox;
        let n = [0, 1, 2].map(|k| ((hi[k] - lo[k]) / pitch).ceil() as usize + 1);
        let mut centres = Vec::new();
        for i in 0..n[0] {
            for j in 0..n[1] {
                for k in 0..n[2] {
                    let c = lo + V3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * pitch;
                    if obj.sdf(&c) < 0.0 {
                        centres.push(c);
                    }
                }
            }
        }
        Voxels { pitch, centres }
    }
    /// Object volume estimate (m³).
    pub fn volume(&self) -> f64 {
        self.centres.len() as f64 * self.pitch.powi(3)
    }
}

/// Intersection volume (cm³) of a posed hand with the voxelized object.
pub fn intersection_volume_cm3(hand: &HandModel, fk: &Fk, vox: &Voxels) -> f64 {
    let boxes: Vec<(V3, V3)> = hand
        .links
        .iter()
        .map(|l| crate::hand::geometry::link_aabb(fk, l, 0.0))
        .collect();
    let inside = vox
        .centres
        .iter()
        .filter(|c| {
            hand.links.iter().zip(&boxes).any(|(l, (lo, hi))| {
                c.x >= lo.x
                    && c.y >= lo.y
                    && c.z >= lo.z
                    && c.x <= hi.x
                    && c.y <= hi.y
                    && c.z <= hi.z
                    && crate::hand::geometry::link_sdf(fk, l, c).0 < 0.0
            })
        })
        .count();
    inside as f64 * vox.pitch.powi(3) * 1e6
}

/// 4096 fixed unit directions in R⁶ (normalized Gaussian samples, seed 0).
fn directions() -> &'static [[f64; 6]] {
    static D: std::sync::OnceLock<Vec<[f64; 6]>> = std::sync::OnceLock::new();
    D.get_or_init(|| {
        let mut rng = StdRng::seed_from_u64(0);
        let normal = rand_distr::StandardNormal;
        (0..4096)
            .map(|_| {
                let mut v = [0.0; 6];
                for x in &mut v {
                    *x = rand_distr::Distribution::<f64>::sample(&normal, &mut rng);
                }
                let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                v.map(|x| x / n)
            })
            .collect()
    })
}

/// Q1 estimate and force-closure residual from contacts (see module docs).
pub fn q1_and_residual(contacts: &[Contact], center: &V3, rho: f64, mu: f64) -> (f64, f64) {
    let mut wrenches: Vec<[f64; 6]> = Vec::new();
    let mut fsum = V3::zeros();
    let mut tsum = V3::zeros();
    for c in contacts {
        let p = V3::new(c.point[0], c.point[1], c.point[2]);
        let n_out = V3::new(c.normal[0], c.normal[1], c.normal[2]);
        let n = -n_out; // force pushes into the object
        let r = p - center;
        fsum += n_out;
        tsum += r.cross(&n_out);
        let a = if n.x.abs() < 0.9 { V3::x() } else { V3::y() };
        let t1 = n.cross(&a).normalize();
        let t2 = n.cross(&t1);
        for k in 0..8 {
            let th = std::f64::consts::TAU * k as f64 / 8.0;
            let f = n + (t1 * th.cos() + t2 * th.sin()) * mu;
            let tau = r.cross(&f) / rho;
            wrenches.push([f.x, f.y, f.z, tau.x, tau.y, tau.z]);
        }
    }
    let residual = fsum.norm_squared() + tsum.norm_squared();
    if wrenches.is_empty() {
        return (0.0, residual);
    }
    let mut q = f64::INFINITY;
    for u in directions() {
        let s = wrenches
            .iter()
            .map(|w| (0..6).map(|i| u[i] * w[i]).sum::<f64>())
            .fold(f64::NEG_INFINITY, f64::max);
        q = q.min(s);
    }
    (q.max(0.0), residual)
}

/// Hand keypoints (16 joints + 5 fingertips), object frame (m).
pub fn keypoints(hand: &HandModel, fk: &Fk) -> Vec<V3> {
    let mut k: Vec<V3> = fk.pos.clone();
    for l in &hand.links {
        if let Some(t) = l.tip {
            k.push(fk.point(l.joint, &t));
        }
    }
    k
}

/// Diversity figures of a set of grasps.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct Diversity {
    pub entropy: f64,
    pub mean_cluster_size: f64,
    pub joint_std_rad: f64,
    pub clusters: usize,
}

/// Diversity (module docs). Fewer grasps than clusters: clusters = number of grasps.
pub fn diversity(hand: &HandModel, poses: &[HandPose], k: usize, seed: u64) -> Diversity {
    if poses.is_empty() {
        return Diversity::default();
    }
    let pts: Vec<Vec<f64>> = poses
        .iter()
        .map(|p| {
            let fk = hand.fk(p);
            keypoints(hand, &fk)
                .iter()
                .flat_map(|v| [v.x * 100.0, v.y * 100.0, v.z * 100.0])
                .collect()
        })
        .collect();
    let k = k.min(pts.len()).max(1);
    let assign = kmeans(&pts, k, 100, seed);
    let mut counts = vec![0usize; k];
    assign.iter().for_each(|&a| counts[a] += 1);
    let n = pts.len() as f64;
    let entropy = -counts
        .iter()
        .filter(|&&c| c > 0)
        .map(|&c| {
            let p = c as f64 / n;
            p * p.ln()
        })
        .sum::<f64>();
    let nonempty = counts.iter().filter(|&&c| c > 0).count();
    let ndof = hand.ndof();
    let joint_std_rad = (0..ndof)
        .map(|d| {
            let m = poses.iter().map(|p| p.joints[d]).sum::<f64>() / n;
            (poses.iter().map(|p| (p.joints[d] - m).powi(2)).sum::<f64>() / n).sqrt()
        })
        .sum::<f64>()
        / ndof as f64;
    Diversity {
        entropy,
        mean_cluster_size: n / nonempty.max(1) as f64,
        joint_std_rad,
        clusters: k,
    }
}

/// Lloyd's K-means with k-means++ seeding; returns assignments. Deterministic for a seed.
pub fn kmeans(pts: &[Vec<f64>], k: usize, iters: usize, seed: u64) -> Vec<usize> {
    let d2 = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut centres: Vec<Vec<f64>> = vec![pts[rng.random_range(0..pts.len())].clone()];
    while centres.len() < k {
        let w: Vec<f64> = pts
            .iter()
            .map(|p| centres.iter().map(|c| d2(p, c)).fold(f64::INFINITY, f64::min))
            .collect();
        let total: f64 = w.iter().sum();
        let next = if total <= 0.0 {
            rng.random_range(0..pts.len())
        } else {
            let mut r = rng.random::<f64>() * total;
            let mut idx = pts.len() - 1;
            for (i, wi) in w.iter().enumerate() {
                if r < *wi {
                    idx = i;
                    break;
                }
                r -= wi;
            }
            idx
        };
        centres.push(pts[next].clone());
    }
    let mut assign = vec![0usize; pts.len()];
    for _ in 0..iters {
        let mut changed = false;
        for (i, p) in pts.iter().enumerate() {
            let best = (0..k)
                .min_by(|&a, &b| d2(p, &centres[a]).total_cmp(&d2(p, &centres[b])))
                .unwrap_or(0);
            if best != assign[i] {
                assign[i] = best;
                changed = true;
            }
        }
        for (c, centre) in centres.iter_mut().enumerate() {
            let members: Vec<&Vec<f64>> = pts
                .iter()
                .zip(&assign)
                .filter(|(_, a)| **a == c)
                .map(|(p, _)| p)
                .collect();
            if members.is_empty() {
                continue;
            }
            for (d, x) in centre.iter_mut().enumerate() {
                *x = members.iter().map(|m| m[d]).sum::<f64>() / members.len() as f64;
            }
        }
        if !changed {
            break;
        }
    }
    assign
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn q1_of_antipodal_box_contacts() {
        // six contacts at the face centres of a cube: force closure with friction
        let c = |p: [f64; 3], n: [f64; 3]| Contact {
            point: p,
            normal: n,
            link: 0,
            joint: String::new(),
            finger: crate::hand::Finger::Index,
            part: String::new(),
            distance_mm: 0.0,
        };
        let h = 0.02;
        let six = vec![
            c([h, 0.0, 0.0], [1.0, 0.0, 0.0]),
            c([-h, 0.0, 0.0], [-1.0, 0.0, 0.0]),
            c([0.0, h, 0.0], [0.0, 1.0, 0.0]),
            c([0.0, -h, 0.0], [0.0, -1.0, 0.0]),
            c([0.0, 0.0, h], [0.0, 0.0, 1.0]),
            c([0.0, 0.0, -h], [0.0, 0.0, -1.0]),
        ];
        let (q, res) = q1_and_residual(&six, &V3::zeros(), 0.035, 0.5);
        assert!(q > 0.05, "{q}");
        assert!(res < 1e-12);
        // one contact alone: no force closure
        let (q1, res1) = q1_and_residual(&six[..1], &V3::zeros(), 0.035, 0.5);
        assert_eq!(q1, 0.0);
        assert!((res1 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn kmeans_separates_blobs() {
        let mut pts = Vec::new();
        for i in 0..30 {
            let o = if i < 15 { 0.0 } else { 10.0 };
            pts.push(vec![o + (i % 5) as f64 * 0.01, o]);
        }
        let a = kmeans(&pts, 2, 50, 1);
        assert!(a[..15].iter().all(|&x| x == a[0]) && a[15..].iter().all(|&x| x == a[15]) && a[0] != a[15]);
    }
}
