//! Initialization (after DexGraspNet): points on the target part's convex hull inflated
//! outward by `init.hull_inflation`, sampled by area; the palm centre is placed at a
//! stand-off `U[standoff]` along the hull normal, the palmar direction facing the hull
//! within a cone of half-angle `init.cone` around the inward normal, with a uniform random
//! roll; joints from a normal around the open pose with σ = `joint_sigma` × range,
//! truncated at ±2σ and clamped to the limits.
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
}

impl HullSampler {
    /// Hull of the target parts' surface samples.
    pub fn new(obj: &Object, req: &PartRequest, inflation: f64) -> Result<HullSampler> {
        let mask = req.target_mask(obj);
        let pts: Vec<V3> = obj.samples.iter().filter(|s| mask[s.2]).map(|s| s.0).collect();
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
        Ok(HullSampler { tris, normals, cdf })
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
    let roll = rng.random_range(0.0..std::f64::consts::TAU);
    let r = axis_angle(&d, roll) * r0.matrix();
    let stand = rng.random_range(p.standoff[0]..=p.standoff[1]);
    let palm_world = pt + d * stand;
    let t = palm_world - r * palm_c;
    let normal = Normal::new(0.0, 1.0).unwrap_or_else(|_| unreachable!());
    let joints = hand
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
    HandPose {
        translation: t,
        rotation: r,
        joints,
    }
}

/// Contact slots: slot 0 on the thumb, the others on different fingers.
#[derive(Debug, Clone)]
pub struct ContactSlots {
    pub by_finger: Vec<(Finger, Vec<usize>)>,
}

impl ContactSlots {
    pub fn new(hand: &HandModel) -> ContactSlots {
        ContactSlots {
            by_finger: Finger::DIGITS.iter().map(|&f| (f, hand.candidates_of(f))).collect(),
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
