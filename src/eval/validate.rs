//! Synthesis with the articulated hold test as the acceptance test (`grasp --validate`,
//! `dataset generate`): every valid candidate gets its stages and is put through
//! [`crate::sim::hold::hold_test`] inside the driver's loop, which runs until `num` hold.
use crate::energy::EnergyModel;
use crate::error::Result;
use crate::object::Object;
use crate::object::parts::PartRequest;
use crate::optim::{GraspResult, Options, Synthesis, synthesize_with};
use crate::sim::hold::{HoldObject, HoldParams, HoldResult, hold_test};
use std::collections::BTreeMap;
use std::sync::Mutex;

/// A validated synthesis: the holding grasps and every candidate's hold result.
#[derive(Debug, Clone)]
pub struct Validated {
    pub synthesis: Synthesis,
    /// Hold result per tested candidate index.
    pub results: BTreeMap<usize, HoldResult>,
}

/// Run the driver (`o.accept` is replaced) accepting only candidates that hold against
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
    let opts = Options {
        accept: Some(&test),
        ..*o
    };
    let synthesis = synthesize_with(m, obj, req, &opts, progress)?;
    let results = held.into_inner().unwrap_or_else(|e| e.into_inner());
    Ok(Validated { synthesis, results })
}
