//! Synthesis with physics in the driver's loop.
//!
//! - The **settle check** ([`synthesize_settled`], the default of `grasp` and `bench`): every
//!   candidate that passes the load check is driven through its approach and squeeze in the
//!   hold test's world ([`crate::sim::hold::settle`], 1/16 of a full test); it keeps
//!   `metrics.holds` only if the object moved at most `validity.max_settle_mm` and turned at
//!   most `validity.max_settle_deg`, and then (`validity.hold_check`, on by default) only if
//!   the whole hold test holds ([`crate::sim::hold::hold_test`], `metrics.hold_test`). A
//!   point cloud is simulated as the surface reconstructed from its signed distance (the zero
//!   level set on a grid `validity.cloud_surface_refine` times finer than the energy's, closed
//!   by surface nets: [`cloud_surface`], [`crate::object::grid::Grid::surface_nets`],
//!   [`HoldObject::from_surface`]); its hold
//!   test's verdict is only as good as that surface (eighteenth session, YCB development
//!   clouds, MuJoCo on the meshes: 61 of 125 held with the load check alone, 104 of 128 with
//!   the reconstructed surface in the loop).
//! - The **hold test as the acceptance test** ([`synthesize_validated`], `grasp --validate`,
//!   `dataset generate`): every valid candidate gets its stages and is put through
//!   [`crate::sim::hold::hold_test`] inside the driver's loop, which runs until `num` hold.
use crate::energy::EnergyModel;
use crate::error::Result;
use crate::object::Object;
use crate::object::parts::PartRequest;
use crate::optim::{GraspResult, Options, Screened, Synthesis, synthesize_with};
use crate::sim::hold::{HoldObject, HoldParams, HoldResult, hold_test, settle_then_hold_test};
use std::collections::BTreeMap;
use std::sync::Mutex;

/// A validated synthesis: the holding grasps and every candidate's hold result.
#[derive(Debug, Clone)]
pub struct Validated {
    pub synthesis: Synthesis,
    /// Hold result per tested candidate index.
    pub results: BTreeMap<usize, HoldResult>,
}

/// The settle check of candidates against `sim` as the driver's screen
/// ([`crate::optim::Screen`]): displacement and rotation at the end of the squeeze; with
/// `validity.hold_check`, a candidate that settled within `validity.max_settle_mm` /
/// `max_settle_deg` is then put through the whole hold test ([`hold_test`] against `obj`,
/// the object the grasps were made for; a test rapier refuses counts as not held).
pub fn settle_screen<'a>(
    m: &'a EnergyModel,
    obj: &'a Object,
    sim: &'a HoldObject,
    hold: &'a HoldParams,
) -> impl Fn(&GraspResult) -> Option<Screened> + Sync + 'a {
    move |g| {
        let st = super::bench::stage_poses(g);
        let v = &m.config.validity;
        let (s, test) = settle_then_hold_test(sim, obj, &m.hand, &st, hold, |s| {
            v.hold_check && v.settled(s.displacement_m * 1e3, s.rotation_deg)
        })
        .ok()?;
        let test = test.map(|r| r.ok());
        Some(Screened {
            settle_m: s.displacement_m,
            settle_deg: s.rotation_deg,
            held: test.as_ref().map(|r| r.as_ref().is_some_and(|r| r.held)),
            directions_held: test.map(|r| r.map_or(0, |r| r.directions_held() as u8)),
        })
    }
}

/// The hold test's body of `obj` for the settle check, when `validity.settle_check` is on:
/// its meshes, or for a point cloud the surface reconstructed from `m`'s distance grid
/// (module docs).
pub fn settle_object(m: &EnergyModel, obj: &Object, hold: &HoldParams) -> Option<HoldObject> {
    if !m.config.validity.settle_check {
        return None;
    }
    match &obj.geometry {
        crate::object::Geometry::Mesh { .. } => HoldObject::new(obj, hold).ok(),
        // a cloud: the zero level set of its signed distance on a grid
        // `validity.cloud_surface_refine` times finer than the energy's, closed by surface nets
        crate::object::Geometry::Cloud(_) => {
            let (v, f) = cloud_surface(m, obj);
            HoldObject::from_surface(&v, f, &obj.bbox, hold).ok()
        }
    }
}

/// The surface a point cloud is simulated as: surface nets of `obj`'s signed distance sampled
/// on the box of `m`'s distance grid at its spacing / `validity.cloud_surface_refine` (the grid
/// itself at 1). Vertices in the object frame (m), outward triangles.
pub fn cloud_surface(m: &EnergyModel, obj: &Object) -> (Vec<crate::math::V3>, Vec<[u32; 3]>) {
    let k = m.config.validity.cloud_surface_refine.max(1);
    if k == 1 {
        return m.sdf.surface_nets();
    }
    let g = &m.sdf;
    let cells = crate::math::V3::new(
        g.dims[0].saturating_sub(1) as f64,
        g.dims[1].saturating_sub(1) as f64,
        g.dims[2].saturating_sub(1) as f64,
    );
    crate::object::grid::Grid::build(g.origin, g.origin + cells * g.spacing, g.spacing / k as f64, |p| {
        obj.sdf(p)
    })
    .surface_nets()
}

/// The driver with the settle check (module docs) as its screen where it applies (`o.screen`
/// is replaced); otherwise [`synthesize_with`] as it is.
pub fn synthesize_settled(
    m: &EnergyModel,
    obj: &Object,
    req: &PartRequest,
    o: &Options,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Synthesis> {
    let sim = settle_object(m, obj, &HoldParams::default());
    synthesize_settled_on(m, obj, req, sim.as_ref(), o, progress)
}

/// [`synthesize_settled`] with the object's hold-test body already built (`sim`, under
/// [`HoldParams::default`]); `None` or `validity.settle_check` off: no settle check.
pub fn synthesize_settled_on(
    m: &EnergyModel,
    obj: &Object,
    req: &PartRequest,
    sim: Option<&HoldObject>,
    o: &Options,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Synthesis> {
    let hold = HoldParams::default();
    let Some(sim) = sim.filter(|_| m.config.validity.settle_check) else {
        return synthesize_with(m, obj, req, &Options { screen: None, ..*o }, progress);
    };
    let screen = settle_screen(m, obj, sim, &hold);
    synthesize_with(
        m,
        obj,
        req,
        &Options {
            screen: Some(&screen),
            ..*o
        },
        progress,
    )
}

/// Run the driver (`o.accept` is replaced, no settle check) accepting only candidates that hold against
/// `vobj` (the object itself, or the ground-truth mesh of a cloud) under `hold`.
#[allow(clippy::too_many_arguments)]
pub fn synthesize_validated(
    m: &EnergyModel,
    obj: &Object,
    req: &PartRequest,
    vobj: &Object,
    sim: &HoldObject,
    hold: &HoldParams,
    o: &Options,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Validated> {
    let held = Mutex::new(BTreeMap::new());
    let test = |g: &GraspResult| -> bool {
        let st = super::bench::stage_poses(g);
        match hold_test(sim, vobj, &m.hand, &st, hold) {
            Ok(r) => {
                let ok = r.held;
                held.lock().unwrap_or_else(|e| e.into_inner()).insert(g.candidate, r);
                ok
            }
            // rapier refused the hand's joints: the grasp is not accepted
            Err(_) => false,
        }
    };
    // the hold test decides; a settle check would only repeat its first 200 steps
    let opts = Options {
        accept: Some(&test),
        screen: None,
        ..*o
    };
    let synthesis = synthesize_with(m, obj, req, &opts, progress)?;
    let results = held.into_inner().unwrap_or_else(|e| e.into_inner());
    Ok(Validated { synthesis, results })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::hand::HandModel;
    use crate::math::V3;

    /// A cloud of a rod 8 mm thick (a handle) under a 3 mm distance grid: the simulated
    /// surface from a grid twice as fine is closed and lies nearer the rod than the distance
    /// grid's own zero level set, which rounds the rod off.
    #[test]
    fn a_finer_surface_grid_follows_a_thin_rod() {
        let (r, half) = (0.004, 0.04);
        let mut pts = Vec::new();
        let mut nrm = Vec::new();
        // a capsule along x sampled about every millimetre: cylinder rings, then the two caps
        for i in 0..=80 {
            let x = -half + 2.0 * half * i as f64 / 80.0;
            for k in 0..25 {
                let a = std::f64::consts::TAU * (k as f64 + 0.5 * (i % 2) as f64) / 25.0;
                let n = V3::new(0.0, a.cos(), a.sin());
                pts.push(V3::new(x, 0.0, 0.0) + n * r);
                nrm.push(n);
            }
        }
        for (s, c) in [(-1.0, -half), (1.0, half)] {
            for j in 1..6 {
                let t = std::f64::consts::FRAC_PI_2 * j as f64 / 6.0;
                for k in 0..25 {
                    let a = std::f64::consts::TAU * k as f64 / 25.0;
                    let n = V3::new(s * t.sin(), t.cos() * a.cos(), t.cos() * a.sin());
                    pts.push(V3::new(c, 0.0, 0.0) + n * r);
                    nrm.push(n);
                }
            }
            pts.push(V3::new(c + s * r, 0.0, 0.0));
            nrm.push(V3::new(s, 0.0, 0.0));
        }
        let dir = std::env::temp_dir().join(format!("dexgrasp-rod-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("rod.ply");
        crate::object::write_labelled_cloud(&["rod".into()], &f, &pts, Some(&nrm), &vec![0; pts.len()]).unwrap();
        let obj = Object::load(&f, 1.0).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        let rod = |p: &V3| (p - V3::new(p.x.clamp(-half, half), 0.0, 0.0)).norm() - r;
        let mut cfg = Config::default();
        cfg.energy.grid_min_spacing = 0.003;
        cfg.energy.grid_max_spacing = 0.003;
        let req = crate::object::parts::resolve(&obj, &[], &[], None).unwrap();
        let mut median = Vec::new();
        for k in [1, 2] {
            cfg.validity.cloud_surface_refine = k;
            let m = EnergyModel::new(HandModel::default_hand(), &obj, &req, cfg.clone()).unwrap();
            let (v, t) = cloud_surface(&m, &obj);
            let mut edges = std::collections::HashMap::new();
            for f in &t {
                for e in 0..3 {
                    *edges.entry((f[e], f[(e + 1) % 3])).or_insert(0) += 1;
                }
            }
            assert!(
                edges
                    .iter()
                    .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1)),
                "refine {k}: the net is not closed"
            );
            let mut d: Vec<f64> = v.iter().map(|p| rod(p).abs()).collect();
            d.sort_by(f64::total_cmp);
            median.push(d[d.len() / 2]);
        }
        assert!(median[1] < 0.7 * median[0], "median |distance| to the rod: {median:?}");
    }
}
