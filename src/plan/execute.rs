//! Closed-loop execution in simulation: look, plan, take out the first object of the plan,
//! let the bin settle (rapier3d), look again, re-plan — until the target is grasped.
//!
//! A removal needs a usable (collision-free) library grasp for the object in the current
//! scene; the object is then lifted out (removed from the world) and the others settle
//! for up to 2 s. The run **succeeds** when the planner reaches the target step and
//! (1) the ground truth of the current scene (3D render) shows no object covering
//! at least `min_ratio` of the target — otherwise the grasp would drag an obstructor along
//! — and (2) the chosen target grasp passed the articulated hold test ([`crate::sim::hold`],
//! DexGraspBench's protocol: μ 0.6, 1 N along ±x ±y ±z, the object alone). It fails when
//! the target leaves the view, no accessible object can be grasped, or `max_steps` removals
//! pass.
use crate::error::Result;
use crate::plan::planner::{GraspLibrary, Role};
use crate::plan::truth::graph_from_render;
use crate::plan::world::{Mode, PlannerConfig, SceneState, plan_scene};
use serde::{Deserialize, Serialize};

/// One action of an execution.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ExecStep {
    pub object: u16,
    pub name: String,
    pub role: Role,
    /// Objects that moved more than 1 cm while the bin settled afterwards.
    pub disturbed: Vec<u16>,
}

/// Outcome of an execution.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Execution {
    pub success: bool,
    /// Why it ended.
    pub outcome: String,
    pub steps: Vec<ExecStep>,
    /// Objects removed before the target.
    pub removals: usize,
}

/// Run the loop. `max_steps` bounds the removals (default in the CLI: the object count).
pub fn execute(
    mut state: SceneState,
    target: u16,
    mode: Mode,
    lib: &GraspLibrary,
    cfg: &PlannerConfig,
    max_steps: usize,
) -> Result<Execution> {
    let mut steps = Vec::new();
    let end = |success: bool, outcome: String, steps: Vec<ExecStep>| {
        let removals = steps.iter().filter(|s: &&ExecStep| s.role == Role::Obstructor).count();
        Ok(Execution {
            success,
            outcome,
            steps,
            removals,
        })
    };
    for _ in 0..=max_steps {
        if state.get(target).is_none() {
            return end(false, "the target fell out of the bin".into(), steps);
        }
        let r = state.render();
        let plan = plan_scene(
            &state,
            Some((&r.depth_mm, &r.instances)),
            target,
            mode,
            Some(lib),
            cfg,
            true,
        )?;
        if !plan.target_visible {
            return end(false, "target not visible".into(), steps);
        }
        let Some(step) = plan.steps.first() else {
            return end(false, "blocked: no accessible obstructor can be grasped".into(), steps);
        };
        let Some(grasp) = &step.grasp else {
            return end(false, format!("blocked: no usable grasp for {}", step.name), steps);
        };
        if step.role == Role::Target {
            let gt = graph_from_render(&r, &cfg.gt);
            let still = gt.occluders(target);
            steps.push(ExecStep {
                object: target,
                name: step.name.clone(),
                role: Role::Target,
                disturbed: vec![],
            });
            if !still.is_empty() {
                return end(false, format!("target still covered by {still:?}"), steps);
            }
            if !grasp.hold {
                return end(false, "target grasp failed the hold test".into(), steps);
            }
            return end(true, "target grasped and held".into(), steps);
        }
        let (id, name) = (step.object, step.name.clone());
        let disturbed = state.remove_and_settle(id, 2.0, &cfg.physics);
        steps.push(ExecStep {
            object: id,
            name,
            role: Role::Obstructor,
            disturbed,
        });
    }
    end(false, format!("gave up after {max_steps} removals"), steps)
}
