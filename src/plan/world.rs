//! A scene in memory: its objects loaded (model, rigid body, hull area) at their poses,
//! planning on it ([`plan_scene`]) and changing it (remove an object, let the rest settle).
use crate::error::{Error, Result};
use crate::plan::fit::{FitParams, FittedPose, View, fit_scene};
use crate::plan::graph::Graph;
use crate::plan::models::{Model, ModelCache};
use crate::plan::perceive::{Observation, PerceiveParams, check_images, perceive};
use crate::plan::physics::{BinPhysics, body_pose, insert_bin, rapier_pose, settle};
use crate::plan::planner::{
    GraspLibrary, LibGrasp, Plan, PlanParams, Status, WorldObject, best_grasp, best_over_rounds, order_removals,
};
use crate::plan::render::{Placed, Render, read_png16, render, render_raster};
use crate::plan::scene::{Scene, ScenePose};
use crate::plan::truth::{GtParams, graph_from_render};
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Schema tag of `plan.json`.
pub const PLAN_SCHEMA: &str = "dexgrasp.plan/1";

/// One object of a [`SceneState`].
#[derive(Clone)]
pub struct StateObject {
    pub id: u16,
    pub name: String,
    pub model: Arc<Model>,
    pub pose: ScenePose,
}

/// A scene with loaded objects; poses change as objects are removed and the rest settle.
#[derive(Clone)]
pub struct SceneState {
    pub scene: Scene,
    pub objects: Vec<StateObject>,
    /// Library grasps from earlier plans on this state, by (object, grasps asked, batch), with the
    /// object's pose then ([`plan_scene`] reuses them while the object has not moved).
    library: Arc<Mutex<LibraryCache>>,
}

/// (object id, grasps asked, batch) → (the object's pose when synthesized, its library grasps).
type LibraryCache = HashMap<(u16, usize, usize), (ScenePose, Vec<LibGrasp>)>;

/// Largest motion of an object (m, and rad) under which its library grasps are reused: they
/// were synthesized among at least the neighbours now there (removals only take obstacles
/// away), with the bin floor where it was, and every use re-checks the clearance in the
/// current scene.
const REUSE_MOVE_M: f64 = 0.001;
const REUSE_TURN_RAD: f64 = 0.0175;

/// Whether `a` and `b` are within [`REUSE_MOVE_M`] and [`REUSE_TURN_RAD`] of each other.
fn same_pose(a: &ScenePose, b: &ScenePose) -> bool {
    let turn = crate::math::log_so3(&(a.r().transpose() * b.r())).norm();
    (a.t() - b.t()).norm() <= REUSE_MOVE_M && turn <= REUSE_TURN_RAD
}

pub use crate::plan::planner::Mode;

/// Everything the planner is configured with.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerConfig {
    /// Model-free perception.
    pub perceive: PerceiveParams,
    /// Pose fitting of model-based perception.
    pub fit: FitParams,
    pub gt: GtParams,
    pub plan: PlanParams,
    /// The bin's physics when objects settle after a removal (default: scene generation's).
    pub physics: BinPhysics,
}

impl SceneState {
    /// Load the objects of a scene read from `dir`.
    pub fn load(scene: Scene, dir: &Path, cache: &ModelCache) -> Result<SceneState> {
        if scene.objects.is_empty() {
            return Err(Error::Scene(
                "the scene lists no objects (empty bin): nothing to plan".into(),
            ));
        }
        let objects = scene
            .objects
            .iter()
            .map(|o| {
                Ok(StateObject {
                    id: o.id,
                    name: o.name.clone(),
                    model: cache.get(&scene.object_path(dir, o))?,
                    pose: o.pose,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(SceneState {
            scene,
            objects,
            library: Default::default(),
        })
    }

    pub fn get(&self, id: u16) -> Option<&StateObject> {
        self.objects.iter().find(|o| o.id == id)
    }

    /// Every object at its current pose, as the renderers take them.
    pub fn placed(&self) -> Vec<Placed<'_>> {
        self.objects
            .iter()
            .map(|o| Placed {
                id: o.id,
                object: &o.model.object,
                pose: o.pose,
            })
            .collect()
    }

    /// Render what the camera sees now.
    pub fn render(&self) -> Render {
        render(&self.scene.camera, &self.scene.bin, &self.placed())
    }

    /// Every object as the planner's grasp synthesis and clearance checks take them.
    pub fn world_objects(&self) -> Vec<WorldObject<'_>> {
        self.objects
            .iter()
            .map(|o| WorldObject {
                id: o.id,
                object: &o.model.object,
                hold: &o.model.hold,
                sdf: &o.model.fit_model().sdf,
                pose: o.pose,
            })
            .collect()
    }

    /// Take an object out and let the others settle (rapier with `physics`, at most
    /// `settle_s` seconds); objects that leave the bin are dropped. Returns the ids that
    /// moved more than 1 cm.
    pub fn remove_and_settle(&mut self, id: u16, settle_s: f64, physics: &BinPhysics) -> Vec<u16> {
        self.objects.retain(|o| o.id != id);
        let mut world = PhysicsWorld::new();
        world.integration_parameters.dt = physics.dt;
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        insert_bin(&mut world, &self.scene.bin, physics.friction);
        let handles: Vec<RigidBodyHandle> = self
            .objects
            .iter()
            .map(|o| {
                world
                    .insert(
                        RigidBodyBuilder::dynamic().pose(rapier_pose(&o.pose)).ccd_enabled(true),
                        ColliderBuilder::new(o.model.body.shape.clone())
                            .mass(o.model.body.mass)
                            .friction(physics.friction),
                    )
                    .0
            })
            .collect();
        settle(&mut world, settle_s);
        let mut moved = Vec::new();
        let (hx, hy) = (
            self.scene.bin.inner[0] / 2.0 + 0.005,
            self.scene.bin.inner[1] / 2.0 + 0.005,
        );
        let mut keep = Vec::new();
        for (o, h) in self.objects.iter().zip(handles) {
            let mut o = o.clone();
            let np = body_pose(&world.bodies[h]);
            if (np.t() - o.pose.t()).norm() > 0.01 {
                moved.push(o.id);
            }
            o.pose = np;
            let c = world.bodies[h].center_of_mass();
            if c.x.abs() < hx && c.y.abs() < hy && c.z > -0.01 && np.translation.iter().all(|x| x.is_finite()) {
                keep.push(o);
            }
        }
        self.objects = keep;
        moved
    }
}

/// Read a scene's depth and instance images and check them against the scene.
pub fn read_observation(scene: &Scene, dir: &Path) -> Result<(Vec<u16>, Vec<u16>)> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let (dw, dh, depth) = read_png16(&dir.join(&scene.images.depth))?;
    let (iw, ih, inst) = read_png16(&dir.join(&scene.images.instances))?;
    if (dw, dh) != (w, h) || (iw, ih) != (w, h) {
        return Err(Error::Scene(format!(
            "images are {dw}×{dh} (depth) and {iw}×{ih} (instances); the camera says {w}×{h}"
        )));
    }
    Ok((depth, inst))
}

/// The graph of a scene: perception from `obs` (depth, instances) — model-based (the
/// instances' models fitted and the fitted scene rendered, [`fitted_graph`]) or model-free
/// ([`perceive`]) — or the oracle's from the 3D state.
pub fn infer_graph(
    state: &SceneState,
    obs: Option<(&[u16], &[u16])>,
    mode: Mode,
    cfg: &PlannerConfig,
) -> Result<Graph> {
    match (mode, obs) {
        (Mode::Oracle, _) => Ok(graph_from_render(&state.render(), &cfg.gt)),
        (Mode::Perception, Some((depth, inst))) => Ok(fitted_graph(state, depth, inst, cfg)?.0),
        (Mode::ModelFree, Some((depth, inst))) => {
            let areas: BTreeMap<u16, f64> = state.objects.iter().map(|o| (o.id, o.model.prior_area())).collect();
            let obs = Observation {
                camera: &state.scene.camera,
                depth_mm: depth,
                instances: inst,
            };
            Ok(perceive(&obs, &|id| areas.get(&id).copied(), &cfg.perceive)?.graph)
        }
        (_, None) => Err(Error::Scene(format!("{mode} mode needs depth and instance images"))),
    }
}

/// The instance ids an instance image shows (0, the background, left out), ascending.
pub fn instance_ids(inst: &[u16]) -> Vec<u16> {
    let mut ids: Vec<u16> = inst.iter().copied().filter(|&i| i != 0).collect();
    ids.sort_unstable();
    ids.dedup();
    ids
}

/// Model-based perception: every instance the masks show is fitted with its model
/// ([`fit_scene`]), the fitted objects are rendered with the bin ([`render_raster`]) and the
/// graph is the ground truth's rule ([`graph_from_render`]) on that render, with the observed
/// masks for where two objects' visible masks meet. Ids in the masks that the scene does not list are an
/// error. Returns the graph and the fitted poses.
pub fn fitted_graph(
    state: &SceneState,
    depth: &[u16],
    inst: &[u16],
    cfg: &PlannerConfig,
) -> Result<(Graph, Vec<FittedPose>)> {
    let scene = &state.scene;
    check_images(&scene.camera, depth, inst)?;
    let seen = instance_ids(inst);
    let unknown: Vec<u16> = seen.iter().copied().filter(|&i| state.get(i).is_none()).collect();
    if !unknown.is_empty() {
        return Err(Error::Scene(format!(
            "instance ids {unknown:?} appear in the mask but the scene does not list them"
        )));
    }
    let view = View {
        camera: &scene.camera,
        bin: &scene.bin,
        depth_mm: depth,
        instances: inst,
    };
    let fitted = fit_scene(&view, &seen, &|id| state.get(id).map(|o| o.model.fit_model()), &cfg.fit)?;
    let placed: Vec<Placed> = fitted
        .iter()
        .filter_map(|f| {
            state.get(f.id).map(|o| Placed {
                id: f.id,
                object: &o.model.object,
                pose: f.pose,
            })
        })
        .collect();
    let mut r = render_raster(&scene.camera, &scene.bin, &placed);
    r.instances = inst.to_vec();
    Ok((graph_from_render(&r, &cfg.gt), fitted))
}

/// Plan for `target`. With `lib` = `None` no grasps are checked (every object counts as
/// graspable; steps carry no grasp) — used to time the graph part alone. `first_only`
/// plans just the next step (closed-loop execution re-plans after it).
pub fn plan_scene(
    state: &SceneState,
    obs: Option<(&[u16], &[u16])>,
    target: u16,
    mode: Mode,
    lib: Option<&GraspLibrary>,
    cfg: &PlannerConfig,
    first_only: bool,
) -> Result<Plan> {
    let t0 = Instant::now();
    let tobj = state
        .get(target)
        .ok_or_else(|| Error::Scene(format!("target {target} is not in the scene")))?;
    let graph = infer_graph(state, obs, mode, cfg)?;
    let graph_ms = t0.elapsed().as_secs_f64() * 1e3;
    let visible = graph.nodes.contains(&target);
    let mut timing = BTreeMap::from([("graph".to_string(), graph_ms)]);
    let names = |id: u16| state.get(id).map_or_else(|| format!("object {id}"), |o| o.name.clone());
    if !visible {
        return Ok(Plan {
            schema: PLAN_SCHEMA.into(),
            mode,
            target,
            target_name: tobj.name.clone(),
            target_visible: false,
            edges: vec![],
            paths: vec![],
            top_objects: vec![],
            k_min: 0,
            difficulty: None,
            steps: vec![],
            status: Status::TargetNotVisible,
            timing_ms: timing,
        });
    }
    let q = graph.query(target);
    // edges of the target's subgraph
    let anc = graph.ancestors(target);
    let edges: Vec<_> = graph
        .edges
        .iter()
        .filter(|e| anc.contains(&e.occluder) && (anc.contains(&e.occluded) || e.occluded == target))
        .cloned()
        .collect();
    let wobjs = state.world_objects();
    let mut grasp_ms = 0.0;
    // the first error of a grasp synthesis: the plan fails with it (an object without a
    // holding grasp is "blocked", an error is not)
    let mut failure: Option<Error> = None;
    let mut grasps = |id: u16, removed: &std::collections::BTreeSet<u16>| {
        let Some(lib) = lib else {
            // graph-only planning: every object counts as graspable
            return Some(crate::plan::planner::WorldGrasp {
                library_index: usize::MAX,
                wrist: ScenePose::new(&crate::math::M3::identity(), &crate::math::V3::zeros()),
                joints: vec![],
                quality: 0.0,
                hold: false,
                clearance_violation_mm: 0.0,
            });
        };
        let t = Instant::now();
        let me = wobjs.iter().find(|o| o.id == id)?;
        // synthesized once per object while it has not moved (this plan or an earlier one
        // of this state), among everything then in the bin; the clearance check then skips
        // what earlier steps removed
        let num = if id == target {
            cfg.plan.target_grasps
        } else {
            cfg.plan.library_grasps
        };
        let library = || state.library.lock().unwrap_or_else(|e| e.into_inner());
        let others: Vec<&WorldObject> = wobjs
            .iter()
            .filter(|o| o.id != id && !removed.contains(&o.id))
            .collect();
        // the target: further batches while no usable grasp of the earlier ones holds
        let rounds = if id == target { cfg.plan.target_rounds } else { 1 };
        let mut batch = |round: usize| {
            let known = library()
                .get(&(id, num, round))
                .filter(|(pose, _)| same_pose(pose, &me.pose))
                .map(|(_, g)| g.clone());
            if known.is_some() {
                return known;
            }
            let all: Vec<&WorldObject> = wobjs.iter().filter(|o| o.id != id).collect();
            match lib.scene_grasps(me, &all, &state.scene.bin, num, round) {
                Ok(g) => {
                    library().insert((id, num, round), (me.pose, g.clone()));
                    Some(g)
                }
                Err(e) => {
                    failure.get_or_insert(e);
                    None
                }
            }
        };
        let usable = |g: &[LibGrasp]| best_grasp(lib.hand(), g, me, &others, &state.scene.bin, cfg.plan.collision_tol);
        let r = best_over_rounds(rounds, &mut batch, &usable);
        grasp_ms += t.elapsed().as_secs_f64() * 1e3;
        r
    };
    let t1 = Instant::now();
    let (mut steps, blocked) = order_removals(
        &graph,
        target,
        &names,
        &mut grasps,
        &cfg.plan,
        if first_only { 1 } else { usize::MAX },
    );
    if let Some(e) = failure {
        return Err(e);
    }
    let order_ms = t1.elapsed().as_secs_f64() * 1e3 - grasp_ms;
    if lib.is_none() {
        for s in &mut steps {
            s.grasp = None;
        }
    }
    timing.insert("order".into(), order_ms);
    timing.insert("grasps".into(), grasp_ms);
    Ok(Plan {
        schema: PLAN_SCHEMA.into(),
        mode,
        target,
        target_name: tobj.name.clone(),
        target_visible: true,
        edges,
        paths: q.paths,
        top_objects: q.top_objects,
        k_min: q.k_min,
        difficulty: Some(q.difficulty),
        steps,
        status: if blocked { Status::Blocked } else { Status::Ok },
        timing_ms: timing,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{M3, V3, exp_so3};

    #[test]
    fn library_grasps_are_reused_only_while_the_object_stays_put() {
        let r = exp_so3(&V3::new(0.3, -0.2, 0.5));
        let a = ScenePose::new(&r, &V3::new(0.1, 0.02, 0.05));
        let moved = |dt: V3, turn: f64| ScenePose::new(&(r * exp_so3(&(V3::z() * turn))), &(a.t() + dt));
        assert!(same_pose(&a, &a));
        assert!(same_pose(&a, &moved(V3::new(0.0006, 0.0, 0.0), 0.0)));
        assert!(same_pose(&a, &moved(V3::zeros(), 0.017)));
        assert!(!same_pose(&a, &moved(V3::new(0.0, 0.0015, 0.0), 0.0)));
        assert!(!same_pose(&a, &moved(V3::zeros(), 0.018)));
        assert!(!same_pose(&a, &ScenePose::new(&M3::identity(), &a.t())));
    }
}
