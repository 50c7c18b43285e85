//! The CLI's rerun glue; without the `viz` feature every rerun flag is an error.
#![allow(dead_code)]
use anyhow::{Result, bail};
use dexgrasp::hand::{HandModel, HandPose};
use dexgrasp::object::Object;
use dexgrasp::optim::anneal::TraceStep;
use dexgrasp::output::GraspRecord;
use std::path::Path;

#[cfg(feature = "viz")]
pub type Viz = dexgrasp::viz::Viz;
#[cfg(not(feature = "viz"))]
pub struct Viz;

/// Open a recording when `--rerun` or `--spawn` asks for one.
pub fn open(file: Option<&Path>, spawn: bool) -> Result<Option<Viz>> {
    if file.is_none() && !spawn {
        return Ok(None);
    }
    #[cfg(feature = "viz")]
    {
        if let Some(f) = file {
            if spawn {
                bail!("give either --rerun FILE or --spawn, not both");
            }
            return Ok(Some(Viz::to_file(f)?));
        }
        Ok(Some(Viz::spawn()?))
    }
    #[cfg(not(feature = "viz"))]
    bail!("this dexgrasp was built without the `viz` feature (rerun); rebuild with default features")
}

/// The object alone.
pub fn log_object(v: &Viz, obj: &Object) -> Result<()> {
    #[cfg(feature = "viz")]
    v.log_object(obj)?;
    let _ = (v, obj);
    Ok(())
}

/// Grasps and traces of a `grasp` run (the object was logged first).
pub fn log_result(
    v: &Viz,
    hand: &HandModel,
    obj: &Object,
    records: &[GraspRecord],
    traces: &[(usize, Vec<TraceStep>)],
) -> Result<()> {
    #[cfg(feature = "viz")]
    {
        v.log_grasps(hand, obj, records)?;
        for (c, t) in traces {
            v.log_trace(hand, *c, t)?;
        }
        v.flush()?;
    }
    let _ = (v, hand, obj, records, traces);
    Ok(())
}

/// A hand at its open pose: shapes, contact candidates, collision spheres (`hand check`).
pub fn log_hand(v: &Viz, hand: &HandModel) -> Result<()> {
    #[cfg(feature = "viz")]
    {
        v.log_hand(hand)?;
        v.flush()?;
    }
    let _ = (v, hand);
    Ok(())
}

/// Object and grasps of a saved grasps file.
pub fn log_file(v: &Viz, hand: &HandModel, obj: &Object, records: &[GraspRecord]) -> Result<()> {
    log_object(v, obj)?;
    log_result(v, hand, obj, records, &[])
}

/// One bench object under `bench/<k>/`.
pub fn log_bench_object(v: &mut Viz, k: usize, hand: &HandModel, obj: &Object, poses: &[HandPose]) -> Result<()> {
    #[cfg(feature = "viz")]
    {
        v.prefix = format!("bench/{k:04}/");
        v.log_object(obj)?;
        v.log_poses(hand, poses)?;
        v.flush()?;
    }
    let _ = (v, k, hand, obj, poses);
    Ok(())
}

/// A plan on its scene.
pub fn log_plan(
    v: &Viz,
    hand: &HandModel,
    state: &dexgrasp::plan::world::SceneState,
    depth: &[u16],
    instances: &[u16],
    plan: &dexgrasp::plan::planner::Plan,
) -> Result<()> {
    #[cfg(feature = "viz")]
    {
        v.log_plan(hand, state, depth, instances, plan)?;
        v.flush()?;
    }
    let _ = (v, hand, state, depth, instances, plan);
    Ok(())
}
