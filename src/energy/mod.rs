//! Grasp energy: one file per term, each returning its value and adding its exact
//! gradient to a [`GradAcc`].
//!
//! `E = w_fc E_fc + w_cone E_cone + w_rank E_rank + w_dis E_dis + w_pen E_pen +
//! w_hpen E_hpen + w_spen E_spen + w_joints E_joints + w_part E_part + w_table E_table`
//! (weights in [`crate::config::Weights`]). The terms use sampled distance grids
//! ([`crate::object::grid`]) of the object; gradients are exact for those grids and are
//! checked against central finite differences in tests.
pub mod cone;
pub mod contact;
pub mod contact_forces;
pub mod force_closure;
pub mod hand_penetration;
pub mod joints;
pub mod part;
pub mod penetration;
pub mod rank;
pub mod self_penetration;
pub mod table;

use crate::config::Config;
use crate::error::{Error, Result};
use crate::hand::{Fk, GradAcc, HandModel};
use crate::math::{M3, V3};
use crate::object::grid::Grid;
use crate::object::parts::PartRequest;
use crate::object::{Object, sample};
use serde::{Deserialize, Serialize};

/// Unweighted values of every term (units in each term's docs).
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq)]
pub struct Terms {
    pub fc: f64,
    pub cone: f64,
    pub rank: f64,
    pub dis: f64,
    pub pen: f64,
    pub hpen: f64,
    pub spen: f64,
    pub joints: f64,
    pub part: f64,
    pub table: f64,
}

impl Terms {
    /// The terms' names, in the order of [`Terms::values`] and
    /// [`crate::config::Weights::values`] (the one table of term names).
    pub const NAMES: [&'static str; 10] = [
        "fc", "cone", "rank", "dis", "pen", "hpen", "spen", "joints", "part", "table",
    ];

    /// Values in the order of [`Terms::NAMES`].
    pub fn values(&self) -> [f64; 10] {
        [
            self.fc,
            self.cone,
            self.rank,
            self.dis,
            self.pen,
            self.hpen,
            self.spen,
            self.joints,
            self.part,
            self.table,
        ]
    }

    /// Weighted total.
    pub fn total(&self, w: &crate::config::Weights) -> f64 {
        self.values().iter().zip(w.values()).map(|(t, w)| w * t).sum()
    }
}

/// Object points bucketed on a uniform grid for the object-into-hand broadphase.
#[derive(Debug, Clone)]
pub struct Buckets {
    origin: V3,
    cell: f64,
    dims: [usize; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Buckets {
    fn new(pts: &[V3], cell: f64) -> Buckets {
        let lo = pts.iter().fold(V3::repeat(f64::INFINITY), |a, b| a.inf(b));
        let hi = pts.iter().fold(V3::repeat(f64::NEG_INFINITY), |a, b| a.sup(b));
        let dims = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / cell).floor() as usize + 1).max(1));
        let n = dims[0] * dims[1] * dims[2];
        let cell_of = |p: &V3| {
            let c = [0, 1, 2].map(|k| (((p[k] - lo[k]) / cell) as usize).min(dims[k] - 1));
            c[0] + dims[0] * (c[1] + dims[1] * c[2])
        };
        let mut count = vec![0u32; n + 1];
        for p in pts {
            count[cell_of(p) + 1] += 1;
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; pts.len()];
        for (i, p) in pts.iter().enumerate() {
            let c = cell_of(p);
            items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        Buckets {
            origin: lo,
            cell,
            dims,
            start: count,
            items,
        }
    }
    /// Call `f` with each point index in cells overlapping `[lo, hi]`.
    #[inline]
    pub fn for_each_in(&self, lo: &V3, hi: &V3, mut f: impl FnMut(usize)) {
        let mut a = [0usize; 3];
        let mut b = [0usize; 3];
        for k in 0..3 {
            let l = ((lo[k] - self.origin[k]) / self.cell).floor();
            let h = ((hi[k] - self.origin[k]) / self.cell).floor();
            if h < 0.0 || l > (self.dims[k] - 1) as f64 {
                return;
            }
            a[k] = l.max(0.0) as usize;
            b[k] = (h as usize).min(self.dims[k] - 1);
        }
        for z in a[2]..=b[2] {
            for y in a[1]..=b[1] {
                let row = self.dims[0] * (y + self.dims[1] * z);
                let (s, e) = (self.start[row + a[0]] as usize, self.start[row + b[0] + 1] as usize);
                for &i in &self.items[s..e] {
                    f(i as usize);
                }
            }
        }
    }
}

/// Everything the energy needs about one object and request, precomputed.
#[derive(Clone)]
pub struct EnergyModel {
    pub hand: HandModel,
    pub config: Config,
    /// Signed distance of the whole object.
    pub sdf: Grid,
    /// Unsigned distance to the target parts (`None`: the whole object is the target).
    pub target: Option<Grid>,
    /// Unsigned distance to non-target parts (`None`: no part restriction).
    pub off: Option<Grid>,
    /// Object surface points for object-into-hand penetration (FPS).
    pub points: Vec<V3>,
    pub buckets: Buckets,
    /// Torque origin of force closure, the cone term and the load check: the object's centre of
    /// mass ([`Object::mass_center`], m, object frame), where the hold test's push acts.
    pub center: V3,
    /// Torque scale `L` of the friction-cone term (m): half the object's bounding-box diagonal.
    pub torque_length: f64,
    /// Signed distance to the solids around the object (object frame, m): its neighbours and
    /// the bin, for scene-aware grasps ([`Self::set_obstacles`]); `None` without a scene.
    pub obstacles: Option<Grid>,
}

/// Grid spacing for an object: `clamp(∛(V_box / nodes), min, max)`.
pub fn grid_spacing(obj: &Object, cfg: &Config) -> f64 {
    let e = &cfg.energy;
    let ext = (obj.bbox.1 - obj.bbox.0).add_scalar(2.0 * e.grid_margin);
    (ext.x * ext.y * ext.z / e.grid_nodes as f64)
        .cbrt()
        .clamp(e.grid_min_spacing, e.grid_max_spacing)
}

impl EnergyModel {
    /// Add scene obstacle points (object frame, m) to the object-into-hand penetration term:
    /// neighbours and bin walls near the object then push the hand away like the object's own
    /// surface does (scene collision). The points take part in no other term.
    pub fn add_obstacle_points(&mut self, pts: &[V3]) {
        if pts.is_empty() {
            return;
        }
        self.points.extend_from_slice(pts);
        self.buckets = Buckets::new(&self.points, 0.01);
    }

    /// Scene collision by distance: `f` is the signed distance (object frame, m) of the
    /// solids around the object (neighbours, bin walls), sampled on a grid of `spacing` over
    /// the object's grid box grown by `reach`; hand spheres inside those solids then add to
    /// the hand-into-object term ([`hand_penetration`]: `relu(r_s − S_obs(c_s))`), as hand
    /// spheres inside the object do. Unlike obstacle points, this also sees a link that lies
    /// wholly inside a neighbour.
    pub fn set_obstacles(&mut self, reach: f64, spacing: f64, f: impl Fn(&V3) -> f64 + Sync) {
        let g = &self.sdf;
        let lo = g.origin;
        let hi = lo + V3::new(g.dims[0] as f64, g.dims[1] as f64, g.dims[2] as f64).add_scalar(-1.0) * g.spacing;
        self.obstacles = Some(Grid::build(lo.add_scalar(-reach), hi.add_scalar(reach), spacing, f));
    }

    /// Precompute grids and point sets for `obj` under `req`.
    pub fn new(hand: HandModel, obj: &Object, req: &PartRequest, config: Config) -> Result<EnergyModel> {
        config.validate()?;
        let h = grid_spacing(obj, &config);
        let m = config.energy.grid_margin;
        let lo = obj.bbox.0.add_scalar(-m);
        let hi = obj.bbox.1.add_scalar(m);
        let tmask = req.target_mask(obj);
        if !tmask.iter().any(|&t| t) {
            return Err(Error::Config("the request leaves no target part".into()));
        }
        let partial = tmask.iter().any(|&t| !t);
        let (sdf, target, off) = if partial {
            let np = obj.parts.len();
            let [s, t, o] = Grid::build_multi(lo, hi, h, |p| {
                let mut d = vec![0.0; np];
                let s = obj.distances(p, &mut d);
                let mut t = f64::INFINITY;
                let mut o = f64::INFINITY;
                for (i, di) in d.iter().enumerate() {
                    if tmask[i] { t = t.min(*di) } else { o = o.min(*di) }
                }
                [s, t, o]
            });
            (s, Some(t), Some(o))
        } else {
            (Grid::build(lo, hi, h, |p| obj.sdf(p)), None, None)
        };
        let pts: Vec<V3> = obj.samples.iter().map(|s| s.0).collect();
        let idx = sample::farthest_point_sampling(&pts, config.energy.object_points);
        let points: Vec<V3> = idx.iter().map(|&i| pts[i]).collect();
        let buckets = Buckets::new(&points, 0.01);
        Ok(EnergyModel {
            hand,
            config,
            sdf,
            target,
            off,
            points,
            buckets,
            center: obj.mass_center,
            torque_length: 0.5 * (obj.bbox.1 - obj.bbox.0).norm().max(1e-3),
            obstacles: None,
        })
    }

    /// Object outward normal at `x` from the distance grid, `n = ∇S/|∇S|`, and its Jacobian
    /// `∂n/∂x = (I − nnᵀ) H/|∇S|` (H: Hessian of S), as the force terms use them.
    #[inline]
    pub fn normal_and_jacobian(&self, x: &V3) -> (V3, M3) {
        let (_, g, h) = self.sdf.eval_hessian(x);
        let gn = g.norm().max(1e-9);
        let n = g / gn;
        (n, (M3::identity() - n * n.transpose()) * h / gn)
    }

    /// Distance to the target (value, gradient): the target grid, or `|sdf|`.
    #[inline]
    pub fn target_distance(&self, p: &V3) -> (f64, V3) {
        match &self.target {
            Some(g) => g.eval(p),
            None => {
                let (d, g) = self.sdf.eval(p);
                if d < 0.0 { (-d, -g) } else { (d, g) }
            }
        }
    }

    /// Evaluate all terms at `q = [t, ω, θ]` (see [`crate::hand::kinematics`]) with the
    /// selected contact candidates. When `grad` is given it receives `∂E/∂q` of the
    /// weighted total.
    pub fn evaluate(
        &self,
        q: &[f64],
        r_ref: &M3,
        contacts: &[usize],
        grad: Option<(&mut [f64], &mut GradAcc)>,
    ) -> Terms {
        let fk = self.hand.fk_params(q, r_ref);
        self.evaluate_fk(&fk, &q[6..], contacts, grad)
    }

    /// As [`Self::evaluate`], from a finished forward kinematics.
    pub fn evaluate_fk(
        &self,
        fk: &Fk,
        theta: &[f64],
        contacts: &[usize],
        grad: Option<(&mut [f64], &mut GradAcc)>,
    ) -> Terms {
        let w = &self.config.weights;
        // sphere centres, shared by the hand-into-object, self, part and table terms
        let c: Vec<V3> = self.hand.spheres.iter().map(|s| fk.point(s.joint, &s.center)).collect();
        match grad {
            None => Terms {
                fc: force_closure::eval(self, fk, contacts, None),
                cone: if w.cone > 0.0 {
                    cone::eval(self, fk, contacts, None)
                } else {
                    0.0
                },
                rank: rank::eval(self, fk, contacts, None),
                dis: contact::eval(self, fk, contacts, None),
                pen: penetration::eval(self, fk, None),
                hpen: hand_penetration::eval(self, &c, None),
                spen: self_penetration::eval(self, fk, &c, None),
                joints: joints::eval(self, theta, None),
                part: part::eval(self, &c, None),
                table: table::eval(self, &c, None),
            },
            Some((out, acc)) => {
                acc.clear();
                let t = Terms {
                    fc: force_closure::eval(self, fk, contacts, Some((acc, w.fc))),
                    cone: if w.cone > 0.0 {
                        cone::eval(self, fk, contacts, Some((acc, w.cone)))
                    } else {
                        0.0
                    },
                    rank: rank::eval(self, fk, contacts, Some((acc, w.rank))),
                    dis: contact::eval(self, fk, contacts, Some((acc, w.dis))),
                    pen: penetration::eval(self, fk, Some((acc, w.pen))),
                    hpen: hand_penetration::eval(self, &c, Some((acc, w.hpen))),
                    spen: self_penetration::eval(self, fk, &c, Some((acc, w.spen))),
                    joints: joints::eval(self, theta, Some((acc, w.joints))),
                    part: part::eval(self, &c, Some((acc, w.part))),
                    table: table::eval(self, &c, Some((acc, w.table))),
                };
                acc.finish(&self.hand, fk, out);
                t
            }
        }
    }
}

/// Gradient sink of one term: the accumulator and the term's weight.
pub type Sink<'a> = Option<(&'a mut GradAcc, f64)>;
