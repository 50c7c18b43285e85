//! Synthesis with physics in the driver's loop.
//!
//! - The **settle check** ([`synthesize_settled`], the default of `grasp` and `bench`): every
//!   candidate that passes the load check is driven through its approach and squeeze in the
//!   hold test's world ([`crate::sim::hold::settle`], 1/16 of a full test); it keeps
//!   `metrics.holds` only if the object moved at most `validity.max_settle_mm` and turned at
//!   most `validity.max_settle_deg`, and then (`validity.hold_check`, on by default) only if
//!   the whole hold test holds ([`crate::sim::hold::hold_test`], `metrics.hold_test`). A
//!   point cloud is simulated as the surface reconstructed from its distance grid (the zero
//!   level set of the energy's signed-distance grid, closed by surface nets:
//!   [`crate::object::grid::Grid::surface_nets`], [`HoldObject::from_surface`]); its hold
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
        // a cloud: the zero level set of its distance grid, closed by surface nets
        crate::object::Geometry::Cloud(_) => {
            let (v, f) = m.sdf.surface_nets();
            HoldObject::from_surface(&v, f, &obj.bbox, hold).ok()
        }
    }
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
