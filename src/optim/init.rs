//! Initialization (after DexGraspNet): points on the target part's convex hull inflated
//! outward by `init.hull_inflation`, sampled by area; the palm centre is placed at a
//! stand-off `U[standoff]` along the hull normal, the palmar direction facing the hull
//! within a cone of half-angle `init.cone` around the inward normal, with a uniform random
//! roll; joints from a normal around the open pose with σ = `joint_sigma` × range,
//! truncated at ±2σ and clamped to the limits.
//!
//! Elongated parts (handles, bars): with probability `init.axis_align`, the roll is instead
//! chosen so that the hand's knuckle axis (index → pinky root, orthogonal to the palmar
//! direction) lies along the part's principal axis projected on the plane ⊥ the approach,
//! ± `init.axis_jitter` (normal σ, rad), either way round — the fingers then curl around the
//! bar, as in a power or hook grasp. Principal axis: the leading eigenvector of the covariance
//! of the part's surface samples, used when its eigenvalue is ≥ `init.axis_min_ratio` × the
//! second one.
use crate::config::InitParams;
use crate::error::{Error, Result};
use crate::hand::{Finger, HandModel, HandPose};
use crate::math::{V3, axis_angle};
use crate::object::Object;
use crate::object::parts::PartRequest;
use nalgebra::Rotation3;
use parry3d_f64::transformation::try_convex_hull;
use rand::RngExt;
use rand::rngs::StdRng;
use rand_distr::{Distribution, Normal};

/// Area-weighted triangles of the inflated hull.
#[derive(Debug, Clone)]
pub struct HullSampler {
    tris: Vec<[V3; 3]>,
    normals: Vec<V3>,
    cdf: Vec<f64>,
    /// Unit principal axis of the part's samples with the ratio of its eigenvalue to the
    /// second one (object frame).
    axis: Option<(V3, f64)>,
}

/// Leading eigenvector of the covariance of `pts` and the ratio λ₁ / λ₂ (∞ when λ₂ = 0);
/// `None` for fewer than 3 points or an eigen-decomposition that does not converge within
/// [`crate::object::cloud::EIGEN_MAX_SWEEPS`] sweeps.
pub fn principal_axis(pts: &[V3]) -> Option<(V3, f64)> {
    use crate::object::cloud::{EIGEN_MAX_SWEEPS, scatter};
    if pts.len() < 3 {
        return None;
    }
    let cov = scatter(pts.iter().copied()) / pts.len() as f64;
    let e = nalgebra::SymmetricEigen::try_new(cov, f64::EPSILON, EIGEN_MAX_SWEEPS)?;
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| e.eigenvalues[b].total_cmp(&e.eigenvalues[a]).then(a.cmp(&b)));
    let (l1, l2) = (e.eigenvalues[idx[0]], e.eigenvalues[idx[1]].max(0.0));
    let mut v: V3 = e.eigenvectors.column(idx[0]).into_owned();
    // a fixed sign, so the axis does not depend on the eigen solver's
    if v[v.iamax()] < 0.0 {
        v = -v;
    }
    let ratio = if l2 > 0.0 { l1 / l2 } else { f64::INFINITY };
    Some((v.normalize(), ratio))
}

impl HullSampler {
    /// Hull of the target parts' surface samples.
    pub fn new(obj: &Object, req: &PartRequest, inflation: f64) -> Result<HullSampler> {
        let mask = req.target_mask(obj);
        let pts: Vec<V3> = obj.samples.iter().filter(|s| mask[s.2]).map(|s| s.0).collect();
        let axis = principal_axis(&pts);
        let step = (pts.len() / 3000).max(1);
        let sub: Vec<parry3d_f64::math::Vector> = pts
            .iter()
            .step_by(step)
            .map(|p| parry3d_f64::math::Vector::new(p.x, p.y, p.z))
            .collect();
        if sub.len() < 4 {
            return Err(Error::Geometry(
                "target part has too few surface points for a hull".into(),
            ));
        }
        let (v, f) = try_convex_hull(&sub).map_err(|e| Error::Geometry(format!("convex hull failed: {e:?}")))?;
        let v: Vec<V3> = v.iter().map(|p| V3::new(p.x, p.y, p.z)).collect();
        let c = v.iter().sum::<V3>() / v.len() as f64;
        let mut tris = Vec::new();
        let mut normals = Vec::new();
        let mut cdf = Vec::new();
        let mut acc = 0.0;
        for t in f {
            let (a, b, cc) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
            let cr = (b - a).cross(&(cc - a));
            let area = 0.5 * cr.norm();
            if area < 1e-12 {
                continue;
            }
            let mut n = cr.normalize();
            if n.dot(&((a + b + cc) / 3.0 - c)) < 0.0 {
                n = -n;
            }
            acc += area;
            tris.push([a + n * inflation, b + n * inflation, cc + n * inflation]);
            normals.push(n);
            cdf.push(acc);
        }
        if tris.is_empty() {
            return Err(Error::Geometry("target part is flat or degenerate (empty hull)".into()));
        }
        Ok(HullSampler {
            tris,
            normals,
            cdf,
            axis,
        })
    }

    /// The part's principal axis and its eigenvalue ratio λ₁ / λ₂ (module docs).
    pub fn axis(&self) -> Option<(V3, f64)> {
        self.axis
    }

    /// A point on the inflated hull and its outward normal.
    pub fn sample(&self, rng: &mut StdRng) -> (V3, V3) {
        let total = self.cdf[self.cdf.len() - 1];
        let r = rng.random::<f64>() * total;
        let i = self.cdf.partition_point(|&x| x < r).min(self.tris.len() - 1);
        let [a, b, c] = self.tris[i];
        let (mut s, mut t): (f64, f64) = (rng.random(), rng.random());
        if s + t > 1.0 {
            s = 1.0 - s;
            t = 1.0 - t;
        }
        (a + (b - a) * s + (c - a) * t, self.normals[i])
    }
}

/// Random unit vector within `cone` radians of `n`.
fn jitter_dir(n: &V3, cone: f64, rng: &mut StdRng) -> V3 {
    let cos_max = cone.cos();
    let z = rng.random_range(cos_max..=1.0);
    let phi = rng.random_range(0.0..std::f64::consts::TAU);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let local = V3::new(r * phi.cos(), r * phi.sin(), z);
    let rot = Rotation3::rotation_between(&V3::z(), n)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&V3::x_axis(), std::f64::consts::PI));
    rot * local
}

/// Initial pose (object frame).
pub fn initial_pose(hand: &HandModel, hull: &HullSampler, p: &InitParams, rng: &mut StdRng) -> HandPose {
    let (pt, n) = hull.sample(rng);
    let d = jitter_dir(&n, p.cone, rng);
    let (palm_c, palmar) = hand.palm_frame();
    // palmar direction → −d, then roll about d
    let r0 = Rotation3::rotation_between(&palmar, &(-d))
        .unwrap_or_else(|| Rotation3::from_axis_angle(&V3::x_axis(), std::f64::consts::PI));
    let mut roll = rng.random_range(0.0..std::f64::consts::TAU);
    if p.axis_align > 0.0
        && let Some((axis, ratio)) = hull.axis
        && ratio >= p.axis_min_ratio
        && rng.random::<f64>() < p.axis_align
    {
        // the roll about d that takes the knuckle axis onto the part axis projected ⊥ d
        let a = axis - d * axis.dot(&d);
        let k = r0 * hand.knuckle_axis();
        let k = k - d * k.dot(&d);
        if a.norm() > 0.3 && k.norm() > 1e-6 {
            let (a, k) = (a.normalize(), k.normalize());
            let base = k.cross(&a).dot(&d).atan2(k.dot(&a));
            let jitter = Normal::new(0.0, p.axis_jitter.max(0.0))
                .map(|n| n.sample(rng))
                .unwrap_or(0.0);
            let flip = if rng.random::<bool>() {
                std::f64::consts::PI
            } else {
                0.0
            };
            roll = base + flip + jitter;
        }
    }
    let r = axis_angle(&d, roll) * r0.matrix();
    let stand = rng.random_range(p.standoff[0]..=p.standoff[1]);
    let palm_world = pt + d * stand;
    let t = palm_world - r * palm_c;
    let normal = Normal::new(0.0, 1.0).unwrap_or_else(|_| unreachable!());
    let mut joints: Vec<f64> = hand
        .dofs
        .iter()
        .map(|dof| {
            let sigma = p.joint_sigma * (dof.hi - dof.lo);
            // truncated at ±2σ by rejection (accepts 95 %); after 64 rejections in a row
            // (probability 0.05⁶⁴) the last draw is clamped, so the loop is bounded
            let mut z: f64 = normal.sample(rng);
            for _ in 0..64 {
                if z.abs() <= 2.0 {
                    break;
                }
                z = normal.sample(rng);
            }
            let z = z.clamp(-2.0, 2.0);
            (dof.open + sigma * z).clamp(dof.lo, dof.hi)
        })
        .collect();
    hand.couple(&mut joints);
    HandPose {
        translation: t,
        rotation: r,
        joints,
    }
}

/// Contact slots: slot 0 on the thumb, the others on different fingers. Digits without
/// candidates (a four-digit robot hand's pinky) have no slot.
#[derive(Debug, Clone)]
pub struct ContactSlots {
    pub by_finger: Vec<(Finger, Vec<usize>)>,
}

impl ContactSlots {
    pub fn new(hand: &HandModel) -> ContactSlots {
        ContactSlots {
            by_finger: Finger::DIGITS
                .iter()
                .map(|&f| (f, hand.candidates_of(f)))
                .filter(|(_, c)| !c.is_empty())
                .collect(),
        }
    }
    fn finger_of(&self, hand: &HandModel, c: usize) -> Finger {
        hand.contacts[c].finger
    }
    /// Initial selection: the thumb and `fingers` other digits.
    pub fn initial(&self, rng: &mut StdRng, fingers_n: usize) -> Vec<usize> {
        let thumb = &self.by_finger[0].1;
        let mut out = vec![thumb[rng.random_range(0..thumb.len())]];
        let mut fingers: Vec<usize> = (1..self.by_finger.len()).collect();
        for _ in 0..fingers_n.min(fingers.len()) {
            let k = fingers.remove(rng.random_range(0..fingers.len()));
            let c = &self.by_finger[k].1;
            out.push(c[rng.random_range(0..c.len())]);
        }
        out
    }
    /// Selection for a given pose: the thumb's candidate nearest the object surface (|SDF|),
    /// then the `fingers_n` other digits whose nearest candidate is closest, each with that
    /// candidate (ties: lower index).
    pub fn nearest(
        &self,
        hand: &HandModel,
        fk: &crate::hand::Fk,
        sdf: &crate::object::grid::Grid,
        fingers_n: usize,
    ) -> Vec<usize> {
        let best = |cands: &[usize]| -> (f64, usize) {
            cands
                .iter()
                .map(|&c| {
                    let cc = &hand.contacts[c];
                    (sdf.eval(&fk.point(cc.joint, &cc.point)).0.abs(), c)
                })
                .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
                .unwrap_or((f64::INFINITY, cands.first().copied().unwrap_or(0)))
        };
        let mut out = vec![best(&self.by_finger[0].1).1];
        let mut others: Vec<(f64, usize)> = self.by_finger[1..].iter().map(|(_, c)| best(c)).collect();
        others.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        out.extend(others.iter().take(fingers_n).map(|x| x.1));
        out
    }
    /// Resample slot `s` of `sel`: thumb slot within the thumb; a finger slot on any finger
    /// not used by the other slots.
    pub fn resample(&self, hand: &HandModel, sel: &mut [usize], s: usize, rng: &mut StdRng) {
        if s == 0 {
            let thumb = &self.by_finger[0].1;
            sel[0] = thumb[rng.random_range(0..thumb.len())];
            return;
        }
        let used: Vec<Finger> = sel
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != s && *i != 0)
            .map(|(_, &c)| self.finger_of(hand, c))
            .collect();
        let free: Vec<usize> = (1..self.by_finger.len())
            .filter(|&k| !used.contains(&self.by_finger[k].0))
            .collect();
        let k = free[rng.random_range(0..free.len())];
        let c = &self.by_finger[k].1;
        sel[s] = c[rng.random_range(0..c.len())];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use rand::SeedableRng;

    #[test]
    fn principal_axis_of_a_bar_is_its_length() {
        let pts: Vec<V3> = (0..200)
            .map(|i| {
                let t = i as f64 / 199.0;
                V3::new(0.01 * (7.0 * t).sin(), -0.1 + 0.2 * t, 0.01 * (11.0 * t).cos())
            })
            .collect();
        let (a, ratio) = principal_axis(&pts).unwrap();
        assert!(a.dot(&V3::y()) > 0.99, "axis {a:?}");
        assert!(ratio > 50.0, "ratio {ratio}");
        assert!(principal_axis(&pts[..2]).is_none());
    }

    #[test]
    fn knuckle_axis_runs_from_index_to_pinky_across_the_palm() {
        let h = HandModel::default_hand();
        let k = h.knuckle_axis();
        let (_, palmar) = h.palm_frame();
        assert!((k.norm() - 1.0).abs() < 1e-12);
        assert!(k.dot(&palmar).abs() < 1e-12);
        let root = |name: &str| h.joints.iter().position(|j| j.name == name).unwrap();
        let (i, p) = (h.joints[root("index1")].origin, h.joints[root("pinky1")].origin);
        assert!(k.dot(&(p - i)) > 0.0);
    }

    /// With `axis_align` 1 every start on an elongated part has its knuckle axis within a few
    /// σ of the part's axis projected ⊥ the approach (where that projection is long enough);
    /// with 0 the roll is uniform, so many starts are far from it.
    #[test]
    fn aligned_starts_put_the_knuckles_along_the_handle() {
        let obj = crate::object::procedural::demo_object().unwrap();
        let req = crate::object::parts::resolve(&obj, &["handle".to_string()], &[], None).unwrap();
        let hand = HandModel::default_hand();
        let mut cfg = Config::default();
        let hull = HullSampler::new(&obj, &req, cfg.init.hull_inflation).unwrap();
        let (axis, ratio) = hull.axis().unwrap();
        assert!(
            ratio >= cfg.init.axis_min_ratio,
            "the mug handle is elongated ({ratio})"
        );
        let misalign = |cfg: &Config| -> Vec<f64> {
            let mut rng = StdRng::seed_from_u64(5);
            (0..64)
                .filter_map(|_| {
                    let pose = initial_pose(&hand, &hull, &cfg.init, &mut rng);
                    let (_, palmar) = hand.palm_frame();
                    let d = -(pose.rotation * palmar);
                    let a = axis - d * axis.dot(&d);
                    (a.norm() > 0.3).then(|| {
                        let k = pose.rotation * hand.knuckle_axis();
                        let c = (k - d * k.dot(&d)).normalize().dot(&a.normalize()).abs();
                        c.clamp(0.0, 1.0).acos().to_degrees()
                    })
                })
                .collect()
        };
        cfg.init.axis_align = 1.0;
        let on = misalign(&cfg);
        cfg.init.axis_align = 0.0;
        let off = misalign(&cfg);
        assert!(on.len() > 20 && off.len() > 20);
        let far = |v: &[f64]| v.iter().filter(|&&x| x > 60.0).count() as f64 / v.len() as f64;
        assert!(far(&on) < 0.05, "aligned: {:.2} beyond 60°", far(&on));
        assert!(far(&off) > 0.2, "uniform: {:.2} beyond 60°", far(&off));
    }
}
