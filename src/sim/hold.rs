//! The articulated hold test (rapier3d-f64): DexGraspBench's "fc" protocol with the hand as a
//! multibody on position-controlled joints.
//!
//! **The hand.** One rapier multibody: the wrist (palm colliders) is its root, a kinematic
//! body that follows the wrist pose of the stages; every DoF is a revolute joint (reduced
//! coordinates) named and ordered as in [`HandModel::dofs`] — a joint with several DoFs is a
//! chain of bodies at the same origin, `R = exp(θ₀a₀) exp(θ₁a₁) …` exactly as our
//! kinematics (checked against [`HandModel::fk`] by a test). Each DoF has a force-based
//! position motor — torque `τ = kp (θ* − θ) − kd θ̇`, clamped to ±`force_limit` N·m, solved
//! implicitly — with the same `kp`, damping, torque limit and armature as the exported MJCF
//! ([`ExportParams`]), so both simulators run the same hand. Link colliders are the model's
//! own capsules and rounded boxes at `density`. Hand links do not collide with each other.
//!
//! **The object** is one dynamic body with the object's own triangle meshes as colliders (no
//! convex decomposition: no hull sticks out of the surface), mass [`HoldParams::mass`]
//! (0.1 kg) and the inertia of the meshes' solid (a box of the bounding box when the mesh
//! encloses no volume), frame = the object frame, so grasps apply unchanged.
//!
//! **Protocol** (DexGraspBench `fc_mocap.py`, `../shared/ANCHORS.md` §7): no gravity,
//! `dt` 4 ms, friction μ 0.6 (rapier has no torsional friction), for each of ±x, ±y, ±z in
//! turn and a fresh world each time (run as one approach and squeeze whose world is copied
//! for each direction: the same result bit for bit, [`hold_test`]): start at the pregrasp (joints at the pregrasp angles,
//! motors targeting them); move the wrist and the motor targets linearly to the grasp
//! (`approach_steps`, 100), then to the squeeze (`squeeze_steps`, 100) — the wrist's rotation
//! by slerp; then push the object with `mass × accel` (1 N) along the direction for
//! `push_steps` (500, 2 s), checking every `check_every` (50) steps. Held when the object's
//! frame moved less than `max_displacement` (5 cm) and turned less than `max_rotation_deg`
//! (15°) at every check, in all six; `held_strict` uses `strict_displacement` (2 cm). A
//! pregrasp whose hand reaches deeper than `max_pregrasp_depth` (1 cm) into the object fails.
//!
//! Differences from the MuJoCo reference (`experiments/mujoco/hold.py`), measured there: the
//! wrist is kinematic (MuJoCo: a free joint welded to a mocap body, which yields ~0.03 mm per
//! N), its targets move every step (MuJoCo: every 10 steps), contacts are rapier's (soft
//! constraints; with [`HoldParams::length_unit`] 0.1 m a 0.5 mm allowed penetration and a 2 mm
//! prediction distance) on the exact mesh (MuJoCo: CoACD hulls), no torsional friction.
//! Agreement, grasp by grasp, on the YCB development objects: 85.9 % (the length unit was
//! chosen there, `experiments/README.md`); on the YCB test objects 80.5 %, 28.4 % held in
//! rapier against 36.5 % in MuJoCo.
//!
//! [`settle`] runs the approach and squeeze alone, with no push — the common prefix of the
//! six directions — and reports where the object ended up (the synthesis's settle check,
//! `eval::validate::synthesize_settled`).
//!
//! Deterministic: single-threaded stepping of fixed inputs; the six directions run in order.
use crate::error::{Error, Result};
use crate::hand::export::ExportParams;
use crate::hand::{HandModel, HandPose, Shape};
use crate::math::{M3, SIGNED_AXES, V3};
use crate::object::{Geometry, Object};
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};

/// Settings of the articulated hold test (module docs).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct HoldParams {
    /// Time step (s).
    pub dt: f64,
    /// Solver iterations per step.
    pub solver_iterations: usize,
    /// rapier's length unit (m): scales its allowed penetration (0.005 ×) and prediction
    /// distance (0.02 ×); hand-sized objects need far less than the 1 m default.
    pub length_unit: f64,
    /// Sliding friction of hand and object.
    pub friction: f64,
    /// Object mass (kg).
    pub mass: f64,
    /// Acceleration of the push (m/s²); the force is `mass × accel`.
    pub accel: f64,
    /// Steps from the pregrasp to the grasp.
    pub approach_steps: usize,
    /// Steps from the grasp to the squeeze.
    pub squeeze_steps: usize,
    /// Steps of the push.
    pub push_steps: usize,
    /// Steps between two checks of the object's motion during the push.
    pub check_every: usize,
    /// Largest displacement that still holds (m).
    pub max_displacement: f64,
    /// The stricter displacement threshold (m).
    pub strict_displacement: f64,
    /// Largest rotation that still holds (degrees).
    pub max_rotation_deg: f64,
    /// Deepest pregrasp penetration allowed (m).
    pub max_pregrasp_depth: f64,
    /// Actuators, masses and density (shared with the MJCF export).
    pub actuators: ExportParams,
}

impl Default for HoldParams {
    fn default() -> Self {
        HoldParams {
            dt: 0.004,
            solver_iterations: 4,
            length_unit: 0.1,
            friction: 0.6,
            mass: 0.1,
            accel: 10.0,
            approach_steps: 100,
            squeeze_steps: 100,
            push_steps: 500,
            check_every: 50,
            max_displacement: 0.05,
            strict_displacement: 0.02,
            max_rotation_deg: 15.0,
            max_pregrasp_depth: 0.01,
            actuators: ExportParams::default(),
        }
    }
}

impl HoldParams {
    /// Reject settings that cannot run (non-positive steps, thresholds, masses).
    pub fn validate(&self) -> Result<()> {
        let pos = [
            ("dt", self.dt),
            ("length_unit", self.length_unit),
            ("mass", self.mass),
            ("max_displacement", self.max_displacement),
            ("strict_displacement", self.strict_displacement),
            ("max_rotation_deg", self.max_rotation_deg),
            ("actuators.kp", self.actuators.kp),
            ("actuators.force_limit", self.actuators.force_limit),
            ("actuators.armature", self.actuators.armature),
            ("actuators.density", self.actuators.density),
        ];
        for (k, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::Config(format!("hold.{k} must be finite and > 0 (got {v})")));
            }
        }
        let nonneg = [
            ("friction", self.friction),
            ("accel", self.accel),
            ("max_pregrasp_depth", self.max_pregrasp_depth),
            ("actuators.damping", self.actuators.damping),
        ];
        for (k, v) in nonneg {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::Config(format!("hold.{k} must be finite and >= 0 (got {v})")));
            }
        }
        if self.solver_iterations == 0 || self.check_every == 0 || self.push_steps == 0 {
            return Err(Error::Config(
                "hold.solver_iterations, check_every and push_steps must be > 0".into(),
            ));
        }
        if self.approach_steps + self.squeeze_steps + self.push_steps > 1_000_000 {
            return Err(Error::Config("hold: more than 10⁶ steps per direction".into()));
        }
        Ok(())
    }
}

/// The three stages of a grasp as the test runs them (each a wrist pose in the object frame
/// and joint angles).
#[derive(Debug, Clone, PartialEq)]
pub struct StagePoses {
    pub pregrasp: HandPose,
    pub grasp: HandPose,
    pub squeeze: HandPose,
}

impl StagePoses {
    /// A grasp without stages (older files): it starts at the grasp and does not squeeze.
    pub fn unstaged(grasp: &HandPose) -> StagePoses {
        StagePoses {
            pregrasp: grasp.clone(),
            grasp: grasp.clone(),
            squeeze: grasp.clone(),
        }
    }
}

/// Outcome of one grasp's hold test.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct HoldResult {
    /// Held in all six directions (5 cm / 15°) with an admissible pregrasp.
    pub held: bool,
    /// The same at the strict displacement threshold (2 cm).
    pub held_strict: bool,
    /// Largest displacement of the object per push direction +x, −x, +y, −y, +z, −z (m);
    /// `None` for the directions not run after the first failure.
    pub displacement_m: [Option<f64>; 6],
    /// Largest rotation over the directions run (degrees).
    pub max_rotation_deg: f64,
    /// Deepest point of the hand inside the object at the pregrasp (m, 0 if clear).
    pub pregrasp_depth_m: f64,
}

impl HoldResult {
    /// How many push directions, in the test's order (+x, −x, +y, −y, +z, −z), the object
    /// held before the first failure: 6 when it held, 0 when the pregrasp or +x failed.
    pub fn directions_held(&self) -> usize {
        if self.held {
            return SIGNED_AXES.len();
        }
        self.displacement_m
            .iter()
            .filter(|d| d.is_some())
            .count()
            .saturating_sub(1)
    }
}

/// The object as the hold test uses it: its meshes and mass properties.
#[derive(Clone)]
pub struct HoldObject {
    meshes: Vec<SharedShape>,
    mprops: MassProperties,
}

fn pv(v: &V3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}
fn vp(v: Vector) -> V3 {
    V3::new(v.x, v.y, v.z)
}

/// A rapier pose from a rotation matrix and a translation.
fn pose_of(r: &M3, t: &V3) -> Pose {
    let w = crate::math::log_so3(r);
    Pose::new(pv(t), pv(&w))
}

impl HoldObject {
    /// The object's meshes (clouds have no surface: use their ground-truth mesh).
    pub fn new(obj: &Object, p: &HoldParams) -> Result<HoldObject> {
        let Geometry::Mesh { components, .. } = &obj.geometry else {
            return Err(Error::Config(
                "the hold test needs a mesh object (point clouds: give a gt mesh)".into(),
            ));
        };
        if components.is_empty() {
            return Err(Error::Geometry("object has no mesh".into()));
        }
        let meshes = components.iter().map(|c| SharedShape::new(c.mesh.clone())).collect();
        let mut mprops = crate::object::mesh::solid_mass_properties(components, &obj.bbox);
        mprops.set_mass(p.mass, true);
        Ok(HoldObject { meshes, mprops })
    }

    /// A body from a closed, outward-wound triangle mesh (object frame, m) — e.g. the
    /// surface reconstructed from a point cloud's distance grid
    /// ([`crate::object::grid::Grid::surface_nets`]): one triangle-mesh collider, mass
    /// [`HoldParams::mass`], the inertia of the enclosed solid (of the box `bbox` when it
    /// encloses no volume).
    pub fn from_surface(vertices: &[V3], faces: Vec<[u32; 3]>, bbox: &(V3, V3), p: &HoldParams) -> Result<HoldObject> {
        if faces.is_empty() {
            return Err(Error::Geometry("the reconstructed surface has no triangles".into()));
        }
        let parts = vec![0; faces.len()];
        let c = crate::object::mesh::MeshComponent::new(vertices, faces, parts, true)
            .ok_or_else(|| Error::Geometry("the reconstructed surface is not a valid triangle mesh".into()))?;
        let mut mprops = crate::object::mesh::solid_mass_properties(std::slice::from_ref(&c), bbox);
        mprops.set_mass(p.mass, true);
        Ok(HoldObject {
            meshes: vec![SharedShape::new(c.mesh)],
            mprops,
        })
    }

    /// Mass (kg).
    pub fn mass(&self) -> f64 {
        self.mprops.mass()
    }
}

/// Collision groups: the hand (group 1) collides with the object (group 2) only.
fn hand_groups() -> InteractionGroups {
    InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And)
}
fn object_groups() -> InteractionGroups {
    InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And)
}

/// The hand in a world: the wrist bodies and, per DoF, the multibody joint that drives it.
struct SimHand {
    /// Kinematic bodies at the wrist pose: the palm's, then one root per digit chain.
    roots: Vec<RigidBodyHandle>,
    dof_joints: Vec<MultibodyJointHandle>,
    /// Rigid body that carries each hand joint's links.
    carriers: Vec<RigidBodyHandle>,
}

/// Build the hand at `pose` (joint angles set, motors targeting them).
///
/// With the wrist kinematic, the digits do not interact through it (and hand links do not
/// collide with each other), so each chain hanging from the wrist is its own multibody on its
/// own kinematic root at the wrist pose: the same dynamics as one multibody for the hand, with
/// mass matrices of a digit's 3–5 DoFs instead of all of them (rapier's contact solver works
/// with dense multibody Jacobians, so this is ~10× faster).
fn build_hand(world: &mut PhysicsWorld, hand: &HandModel, pose: &HandPose, p: &HoldParams) -> Result<SimHand> {
    let a = &p.actuators;
    let wrist_pose = pose_of(&pose.rotation, &pose.translation);
    let kinematic = |world: &mut PhysicsWorld| {
        world.insert_body(
            RigidBodyBuilder::kinematic_position_based()
                .pose(wrist_pose)
                .can_sleep(false),
        )
    };
    let palm = kinematic(world);
    let mut roots = vec![palm];
    let mut carriers = vec![palm; hand.joints.len()];
    let mut dof_joints = Vec::with_capacity(hand.dofs.len());
    // light mass of a DoF body without links (the armature carries the joint's inertia)
    let filler = MassProperties::new(Vector::ZERO, 1e-4, Vector::splat(1e-9));
    for (j, joint) in hand.joints.iter().enumerate() {
        let Some(parent) = joint.parent else { continue };
        let mut prev = if parent == 0 {
            let r = kinematic(world);
            roots.push(r);
            r
        } else {
            carriers[parent]
        };
        let mut anchor = pv(&joint.origin);
        if joint.dofs.is_empty() {
            let b = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .additional_mass_properties(filler)
                    .can_sleep(false),
            );
            let fixed = FixedJointBuilder::new().local_anchor1(anchor).build();
            world
                .multibody_joints
                .insert(prev, b, fixed, true)
                .ok_or_else(|| Error::Geometry(format!("hand joint {} cannot join the multibody", joint.name)))?;
            carriers[j] = b;
            continue;
        }
        for d in joint.dofs.clone() {
            let dof = &hand.dofs[d];
            let b = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .additional_mass_properties(filler)
                    .can_sleep(false),
            );
            let mut rj = RevoluteJointBuilder::new(pv(&dof.axis))
                .local_anchor1(anchor)
                .local_anchor2(Vector::ZERO)
                .limits([dof.lo, dof.hi])
                .build();
            rj.data.set_motor_model(JointAxis::AngX, MotorModel::ForceBased);
            rj.data
                .set_motor_position(JointAxis::AngX, pose.joints[d], a.kp, a.damping);
            rj.data.set_motor_max_force(JointAxis::AngX, a.force_limit);
            let h = world
                .multibody_joints
                .insert(prev, b, rj, true)
                .ok_or_else(|| Error::Geometry(format!("DoF {} cannot join the multibody", dof.name)))?;
            dof_joints.push(h);
            prev = b;
            anchor = Vector::ZERO;
        }
        carriers[j] = prev;
    }
    for l in &hand.links {
        let (shape, local) = match &l.shape {
            Shape::Capsule { a, b, radius } => (SharedShape::capsule(pv(a), pv(b), *radius), Pose::IDENTITY),
            Shape::RoundedBox { center, half, radius } => (
                SharedShape::round_cuboid(half.x, half.y, half.z, *radius),
                Pose::from_translation(pv(center)),
            ),
        };
        world.insert_collider(
            ColliderBuilder::new(shape)
                .position(local)
                .density(a.density)
                .friction(p.friction)
                .collision_groups(hand_groups()),
            Some(carriers[l.joint]),
        );
    }
    // joint angles and armature of the generalized coordinates
    for (d, h) in dof_joints.iter().enumerate() {
        let (mb, id) = world.multibody_joints.get_mut(*h).expect("inserted");
        let Some(link) = mb.link_mut(id) else { continue };
        link.joint.apply_displacement(&[pose.joints[d]]);
        let k = link.assembly_id();
        mb.armature_mut()[k] = a.armature;
    }
    for h in &dof_joints {
        let (mb, _) = world.multibody_joints.get_mut(*h).expect("inserted");
        mb.forward_kinematics(&world.bodies, true);
        mb.update_rigid_bodies(&mut world.bodies, true);
    }
    Ok(SimHand {
        roots,
        dof_joints,
        carriers,
    })
}

impl SimHand {
    /// Angle of every DoF (rad), model order.
    fn angles(&self, world: &PhysicsWorld) -> Vec<f64> {
        self.dof_joints
            .iter()
            .map(|h| {
                let (mb, id) = world.multibody_joints.get(*h).expect("inserted");
                mb.link(id).map(|l| l.joint.coords()[3]).unwrap_or(0.0)
            })
            .collect()
    }

    /// Set the wrist's next pose and the motor targets.
    fn drive(&self, world: &mut PhysicsWorld, t: &V3, r: &M3, targets: &[f64], p: &HoldParams) {
        // The multibody overwrites a kinematic root's next position with its own root pose
        // and reads the root from the body's current position at the start of each step, so
        // the wrist is placed directly (its velocity reads zero to the contact solver).
        let pose = pose_of(r, t);
        for b in &self.roots {
            world.bodies[*b].set_position(pose, true);
        }
        for (h, q) in self.dof_joints.iter().zip(targets) {
            let (mb, id) = world.multibody_joints.get_mut(*h).expect("inserted");
            if let Some(l) = mb.link_mut(id) {
                l.joint
                    .data
                    .set_motor_position(JointAxis::AngX, *q, p.actuators.kp, p.actuators.damping);
            }
        }
    }
}

fn slerp(a: &M3, b: &M3, s: f64) -> M3 {
    let d = crate::math::log_so3(&(a.transpose() * b));
    a * crate::math::exp_so3(&(d * s))
}

fn lerp(a: &[f64], b: &[f64], s: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + (y - x) * s).collect()
}

/// A fresh world with the object at its frame and the hand at the pregrasp.
fn world_at(
    obj: &HoldObject,
    hand: &HandModel,
    pre: &HandPose,
    p: &HoldParams,
) -> Result<(PhysicsWorld, SimHand, RigidBodyHandle)> {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = p.dt;
    world.integration_parameters.num_solver_iterations = p.solver_iterations;
    world.integration_parameters.length_unit = p.length_unit;
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(obj.mprops)
            .can_sleep(false),
    );
    for m in &obj.meshes {
        world.insert_collider(
            ColliderBuilder::new(m.clone())
                .density(0.0)
                .friction(p.friction)
                .collision_groups(object_groups()),
            Some(body),
        );
    }
    let sh = build_hand(&mut world, hand, pre, p)?;
    Ok((world, sh, body))
}

/// Deepest point of the hand inside the object (m, ≥ 0), from the object's exact signed
/// distance at the hand's spheres.
pub fn penetration_depth(hand: &HandModel, pose: &HandPose, obj: &Object) -> f64 {
    (-crate::validity::hand_clearance(hand, pose, obj)).max(0.0)
}

/// Move the hand from the pregrasp to the grasp (`approach_steps`) and on to the squeeze
/// (`squeeze_steps`): wrist translation and motor targets linearly, the wrist's rotation by
/// slerp, one world step each; `each(world, step, targets)` after every step (steps from 1).
fn drive_stages(
    world: &mut PhysicsWorld,
    sh: &SimHand,
    st: &StagePoses,
    p: &HoldParams,
    mut each: impl FnMut(&PhysicsWorld, usize, &[f64]),
) {
    let mut step = 0;
    for (a, b, n) in [
        (&st.pregrasp, &st.grasp, p.approach_steps),
        (&st.grasp, &st.squeeze, p.squeeze_steps),
    ] {
        for k in 1..=n {
            let s = k as f64 / n as f64;
            let t = a.translation + (b.translation - a.translation) * s;
            let q = lerp(&a.joints, &b.joints, s);
            sh.drive(world, &t, &slerp(&a.rotation, &b.rotation, s), &q, p);
            world.step();
            step += 1;
            each(world, step, &q);
        }
    }
}

/// The object's displacement from rest (m) and rotation from rest (degrees); both infinite
/// when the simulation blew up.
fn object_motion(world: &PhysicsWorld, body: RigidBodyHandle) -> (f64, f64) {
    let pos = world.bodies[body].position();
    let d = vp(pos.translation).norm();
    let ang = (2.0 * pos.rotation.w.abs().min(1.0).acos()).to_degrees();
    if d.is_finite() && ang.is_finite() {
        (d, ang)
    } else {
        (f64::INFINITY, f64::INFINITY)
    }
}

/// Run one push direction; returns (largest displacement m, largest rotation degrees). The
/// push stops early once the object has moved `max_displacement` or turned
/// `max_rotation_deg` (the direction has failed and the maximum can only grow).
#[cfg(test)]
fn run_direction(obj: &HoldObject, hand: &HandModel, st: &StagePoses, dir: V3, p: &HoldParams) -> Result<(f64, f64)> {
    let (world, body) = squeezed(obj, hand, st, p)?;
    Ok(push(world, body, dir, p))
}

/// A copy of `w`'s state (bodies, colliders, joints, contacts, islands, broad phase) with
/// fresh pipelines.
fn copy_world(w: &PhysicsWorld) -> PhysicsWorld {
    let mut c = PhysicsWorld::new();
    c.gravity = w.gravity;
    c.integration_parameters = w.integration_parameters;
    c.islands = w.islands.clone();
    c.broad_phase = w.broad_phase.clone();
    c.narrow_phase = w.narrow_phase.clone();
    c.bodies = w.bodies.clone();
    c.colliders = w.colliders.clone();
    c.impulse_joints = w.impulse_joints.clone();
    c.multibody_joints = w.multibody_joints.clone();
    c.soft_bodies = w.soft_bodies.clone();
    c.ccd_solver = w.ccd_solver.clone();
    c
}

/// The hold test of one grasp (module docs). `obj` is the object the stages were made for
/// (its signed distance judges the pregrasp), `sim` its rapier body. Directions run in order
/// and stop at the first that fails (the rest read `None`); a pregrasp that penetrates too
/// deep runs none. The protocol resets the world and repeats the approach and squeeze for
/// every direction; the simulation is deterministic, so this runs them once and pushes a copy
/// of the world after them in each direction — the same result bit for bit (checked against
/// the fresh-world version in the tests), for `200 + 6 · 500` steps instead of `6 · 700`.
pub fn hold_test(
    sim: &HoldObject,
    obj: &Object,
    hand: &HandModel,
    st: &StagePoses,
    p: &HoldParams,
) -> Result<HoldResult> {
    hold_test_from(sim, obj, hand, st, p, None)
}

/// [`hold_test`] pushing copies of `base` (the world at the end of the approach and squeeze
/// of these stages, from [`squeezed`]) when given; otherwise it is made on the first direction
/// that runs.
fn hold_test_from(
    sim: &HoldObject,
    obj: &Object,
    hand: &HandModel,
    st: &StagePoses,
    p: &HoldParams,
    mut base: Option<(PhysicsWorld, RigidBodyHandle)>,
) -> Result<HoldResult> {
    directions(hand, obj, st, p, |dir| {
        let (world, body) = match base.take() {
            Some(b) => b,
            None => squeezed(sim, hand, st, p)?,
        };
        let r = push(copy_world(&world), body, dir, p);
        base = Some((world, body));
        Ok(r)
    })
}

/// The world after the approach and squeeze of `st`, and the object's body in it.
fn squeezed(
    sim: &HoldObject,
    hand: &HandModel,
    st: &StagePoses,
    p: &HoldParams,
) -> Result<(PhysicsWorld, RigidBodyHandle)> {
    let (mut world, sh, body) = world_at(sim, hand, &st.pregrasp, p)?;
    drive_stages(&mut world, &sh, st, p, |_, _, _| {});
    Ok((world, body))
}

/// The protocol's bookkeeping around `run` (one direction's push: largest displacement m,
/// rotation degrees): the pregrasp depth check, the directions in order, stopping at the
/// first that fails.
fn directions(
    hand: &HandModel,
    obj: &Object,
    st: &StagePoses,
    p: &HoldParams,
    mut run: impl FnMut(V3) -> Result<(f64, f64)>,
) -> Result<HoldResult> {
    let depth = penetration_depth(hand, &st.pregrasp, obj);
    let mut disp = [None; 6];
    let mut rot = 0.0f64;
    let mut held = depth <= p.max_pregrasp_depth;
    let mut strict = held;
    for (k, d) in SIGNED_AXES.iter().enumerate() {
        if !held {
            break;
        }
        let (dk, ak) = run(V3::new(d[0], d[1], d[2]))?;
        disp[k] = Some(dk);
        rot = rot.max(ak);
        held = dk < p.max_displacement && ak < p.max_rotation_deg;
        strict = strict && held && dk < p.strict_displacement;
    }
    Ok(HoldResult {
        held,
        held_strict: strict,
        displacement_m: disp,
        max_rotation_deg: rot,
        pregrasp_depth_m: depth,
    })
}

/// The push of one direction on a world at the end of the squeeze.
fn push(mut world: PhysicsWorld, body: RigidBodyHandle, dir: V3, p: &HoldParams) -> (f64, f64) {
    world.bodies[body].add_force(pv(&(dir * p.mass * p.accel)), true);
    let (mut worst_d, mut worst_a) = (0.0f64, 0.0f64);
    let mut k = 0;
    while k < p.push_steps {
        let n = p.check_every.min(p.push_steps - k);
        for _ in 0..n {
            world.step();
        }
        k += n;
        let (d, ang) = object_motion(&world, body);
        worst_d = worst_d.max(d);
        worst_a = worst_a.max(ang);
        if worst_d >= p.max_displacement || worst_a >= p.max_rotation_deg {
            break;
        }
    }
    (worst_d, worst_a)
}

/// How far the object has moved by the end of the squeeze, before any load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Settle {
    /// Displacement of the object's frame from rest (m).
    pub displacement_m: f64,
    /// Rotation of the object from rest (degrees).
    pub rotation_deg: f64,
}

/// The object's pose at the end of the approach and squeeze, with no push: the common prefix
/// of every direction of [`hold_test`] (each direction starts from the same approach and
/// squeeze before its force is applied), so it costs `(approach + squeeze) / (approach +
/// squeeze + 6 push)` of a full test that holds (1/16 at the defaults). A grasp whose squeeze
/// already turns the object past the test's 15° cannot hold.
pub fn settle(obj: &HoldObject, hand: &HandModel, st: &StagePoses, p: &HoldParams) -> Result<Settle> {
    let (world, body) = squeezed(obj, hand, st, p)?;
    Ok(settle_of(&world, body))
}

fn settle_of(world: &PhysicsWorld, body: RigidBodyHandle) -> Settle {
    let (displacement_m, rotation_deg) = object_motion(world, body);
    Settle {
        displacement_m,
        rotation_deg,
    }
}

/// [`settle`], then [`hold_test`] from the same squeezed world when `then_test` says so
/// (e.g. the object settled): the same two results as calling both, for one approach and
/// squeeze instead of two. The hold test's own error (rapier refusing the hand) is its
/// `Err`, beside the settle.
pub fn settle_then_hold_test(
    sim: &HoldObject,
    obj: &Object,
    hand: &HandModel,
    st: &StagePoses,
    p: &HoldParams,
    then_test: impl FnOnce(&Settle) -> bool,
) -> Result<(Settle, Option<Result<HoldResult>>)> {
    let (world, body) = squeezed(sim, hand, st, p)?;
    let s = settle_of(&world, body);
    let held = then_test(&s).then(|| hold_test_from(sim, obj, hand, st, p, Some((world, body))));
    Ok((s, held))
}

/// [`hold_test`] as the protocol states it: a fresh world, approach and squeeze for every
/// direction (the reference the shared squeeze is checked against).
#[cfg(test)]
fn hold_test_fresh(
    sim: &HoldObject,
    obj: &Object,
    hand: &HandModel,
    st: &StagePoses,
    p: &HoldParams,
) -> Result<HoldResult> {
    directions(hand, obj, st, p, |dir| run_direction(sim, hand, st, dir, p))
}

/// World position of the point `local` (joint frame) of every hand joint, and the DoF
/// angles, after building the multibody at `pose` (for tests: they must equal
/// [`HandModel::fk`]'s `point(j, local)` and the pose's joints).
pub fn multibody_joint_points(
    hand: &HandModel,
    pose: &HandPose,
    local: &V3,
    p: &HoldParams,
) -> Result<(Vec<V3>, Vec<f64>)> {
    let mut world = PhysicsWorld::new();
    let sh = build_hand(&mut world, hand, pose, p)?;
    let pos = sh
        .carriers
        .iter()
        .map(|b| vp(*world.bodies[*b].position() * pv(local)))
        .collect();
    Ok((pos, sh.angles(&world)))
}

/// One sample of [`trace_direction`].
#[derive(Debug, Clone, PartialEq)]
pub struct TraceRow {
    /// Step index from the start at the pregrasp.
    pub step: usize,
    /// Object frame origin (m, object frame at rest).
    pub object: V3,
    /// Object rotation from rest (degrees).
    pub rotation_deg: f64,
    /// Largest |θ − θ*| over the DoFs (rad; θ* the current motor target).
    pub max_joint_error: f64,
    /// Collider pairs hand–object in contact.
    pub contact_pairs: usize,
    /// Σ over those pairs of |total contact force| (N): each link's push on the object.
    pub contact_force: f64,
}

/// The course of one push direction, sampled every 10 steps of the approach and squeeze and
/// every 50 of the push (a debugging aid: `examples/hold_debug.rs` prints it).
pub fn trace_direction(
    obj: &HoldObject,
    hand: &HandModel,
    st: &StagePoses,
    dir: [f64; 3],
    p: &HoldParams,
) -> Result<Vec<TraceRow>> {
    let (mut world, sh, body) = world_at(obj, hand, &st.pregrasp, p)?;
    let mut rows = Vec::new();
    let sample = |world: &PhysicsWorld, step: usize, target: &[f64]| TraceRow {
        step,
        object: vp(world.bodies[body].position().translation),
        rotation_deg: (2.0 * world.bodies[body].position().rotation.w.abs().min(1.0).acos()).to_degrees(),
        max_joint_error: sh
            .angles(world)
            .iter()
            .zip(target)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max),
        contact_pairs: world
            .narrow_phase
            .contact_pairs()
            .filter(|c| c.has_any_active_contact())
            .count(),
        contact_force: world
            .narrow_phase
            .contact_pairs()
            .map(|c| c.total_impulse_magnitude())
            .sum::<f64>()
            / p.dt,
    };
    drive_stages(&mut world, &sh, st, p, |w, step, q| {
        if step.is_multiple_of(10) {
            rows.push(sample(w, step, q));
        }
    });
    let mut step = p.approach_steps + p.squeeze_steps;
    world.bodies[body].add_force(Vector::new(dir[0], dir[1], dir[2]) * (p.mass * p.accel), true);
    for _ in 0..p.push_steps {
        world.step();
        step += 1;
        if step.is_multiple_of(50) {
            rows.push(sample(&world, step, &st.squeeze.joints));
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::object::procedural::{cuboid, cylinder};

    /// A two-finger gripper: a palm and two one-DoF fingers closing along ∓z about y.
    pub(super) const GRIPPER: &str = r#"{
      "name": "gripper", "side": "right", "units": "metre, radian", "frame": "test", "licence": "CC0-1.0",
      "joints": [
        {"name": "wrist", "parent": null, "origin": [0, 0, 0], "dofs": []},
        {"name": "a1", "parent": "wrist", "origin": [-0.015, 0, 0.035],
         "dofs": [{"name": "a", "axis": [0, 1, 0], "limits": [-0.6, 0.6], "open": 0.1}]},
        {"name": "b1", "parent": "wrist", "origin": [-0.015, 0, -0.035],
         "dofs": [{"name": "b", "axis": [0, 1, 0], "limits": [-0.6, 0.6], "open": -0.1}]}
      ],
      "links": [
        {"joint": "wrist", "finger": "palm", "shape": {"rounded_box": {"center": [0, 0, 0], "half_extents": [0.01, 0.03, 0.04], "radius": 0.005}}, "palmar": [-1, 0, 0], "tip": null},
        {"joint": "a1", "finger": "thumb", "shape": {"capsule": {"a": [0, 0, 0], "b": [-0.07, 0, 0], "radius": 0.008}}, "palmar": [0, 0, -1], "tip": [-0.078, 0, 0]},
        {"joint": "b1", "finger": "index", "shape": {"capsule": {"a": [0, 0, 0], "b": [-0.07, 0, 0], "radius": 0.008}}, "palmar": [0, 0, 1], "tip": [-0.078, 0, 0]}
      ],
      "contact_rule": {"doc": "", "axial_fractions": [0.5], "angles_deg": [0.0], "palm_grid": [1, 1]},
      "sphere_rule": {"doc": "", "self_radius_factor": 0.85, "palm_grid": [3, 3]}
    }"#;

    fn object(m: crate::object::io::RawMesh) -> Object {
        Object::from_part_meshes("test", std::path::Path::new("<test>"), [("body", &m)]).unwrap()
    }

    fn pose(a: f64, b: f64) -> HandPose {
        HandPose {
            translation: V3::zeros(),
            rotation: M3::identity(),
            joints: vec![a, b],
        }
    }

    /// The torque origin of the energy is the solid's centre of mass, the point the hold test
    /// pushes — not the surface centroid: a 4 cm cube and an 8 × 8 × 0.2 cm plate 10 cm away
    /// have their volume-weighted centre at x = 12.8 · 10 / 76.8 ≈ 1.67 cm and their
    /// area-weighted one at 134.4 · 10 / 230.4 ≈ 5.83 cm.
    #[test]
    fn the_torque_origin_is_the_pushed_centre_of_mass() {
        let cube = cuboid(V3::zeros(), V3::repeat(0.02));
        let plate = cuboid(V3::new(0.1, 0.0, 0.0), V3::new(0.001, 0.04, 0.04));
        let obj = Object::from_part_meshes(
            "two",
            std::path::Path::new("<test>"),
            [("cube", &cube), ("plate", &plate)],
        )
        .unwrap();
        let com = V3::new(0.128 / 7.68, 0.0, 0.0);
        assert!((obj.mass_center - com).norm() < 1e-9, "{:?}", obj.mass_center);
        assert!((obj.center.x - 1.344 / 23.04).abs() < 2e-3, "{:?}", obj.center);
        let held = HoldObject::new(&obj, &HoldParams::default()).unwrap();
        assert!((vp(held.mprops.local_com) - obj.mass_center).norm() < 1e-12);
        assert!((held.mass() - 0.1).abs() < 1e-12);
        let req = crate::object::parts::resolve(&obj, &["cube".into()], &[], None).unwrap();
        let m =
            crate::energy::EnergyModel::new(HandModel::default_hand(), &obj, &req, crate::config::Config::default())
                .unwrap();
        assert_eq!(m.center, obj.mass_center);
    }

    /// Open 0.15 rad, touching with the fingers parallel (the objects are 5.4 cm thick, the
    /// fingers' inner sides 5.4 cm apart), squeeze 0.1 rad past the touch.
    fn pinch() -> StagePoses {
        StagePoses {
            pregrasp: pose(0.15, -0.15),
            grasp: pose(0.0, 0.0),
            squeeze: pose(-0.1, 0.1),
        }
    }

    fn run(obj: &Object, friction: f64) -> HoldResult {
        let hand = HandModel::from_json_str(GRIPPER).unwrap();
        let p = HoldParams {
            friction,
            ..HoldParams::default()
        };
        let sim = HoldObject::new(obj, &p).unwrap();
        assert!((sim.mass() - 0.1).abs() < 1e-12);
        hold_test(&sim, obj, &hand, &pinch(), &p).unwrap()
    }

    /// The squeeze run once and copied per direction gives the protocol's result (a fresh
    /// world per direction) bit for bit: the gripper's pinch that holds and the one that
    /// slips, and the default hand's grasps on the demo mug.
    #[test]
    fn one_shared_squeeze_gives_the_fresh_worlds_result_bit_for_bit() {
        let gripper = HandModel::from_json_str(GRIPPER).unwrap();
        let obj = object(cuboid(V3::new(-0.055, 0.0, 0.0), V3::new(0.025, 0.02, 0.027)));
        for friction in [0.6, 0.0] {
            let p = HoldParams {
                friction,
                ..HoldParams::default()
            };
            let sim = HoldObject::new(&obj, &p).unwrap();
            let fresh = hold_test_fresh(&sim, &obj, &gripper, &pinch(), &p).unwrap();
            let shared = hold_test(&sim, &obj, &gripper, &pinch(), &p).unwrap();
            assert_eq!(fresh, shared, "μ {friction}");
        }
        let mug = crate::object::procedural::demo_object().unwrap();
        let req = crate::object::parts::resolve(&mug, &["handle".to_string()], &[], None).unwrap();
        let hand = HandModel::default_hand();
        let m = crate::energy::EnergyModel::new(hand.clone(), &mug, &req, crate::config::Config::default()).unwrap();
        let syn = crate::optim::synthesize(&m, &mug, &req, 3, 1, 0, &|_, _| {}).unwrap();
        let p = HoldParams::default();
        let sim = HoldObject::new(&mug, &p).unwrap();
        let mut pushes = 0;
        for g in &syn.grasps {
            let st = crate::eval::bench::stage_poses(g);
            let fresh = hold_test_fresh(&sim, &mug, &hand, &st, &p).unwrap();
            let shared = hold_test(&sim, &mug, &hand, &st, &p).unwrap();
            assert_eq!(fresh, shared, "candidate {}", g.candidate);
            let (s, then) = settle_then_hold_test(&sim, &mug, &hand, &st, &p, |_| true).unwrap();
            assert_eq!(s, settle(&sim, &hand, &st, &p).unwrap());
            assert_eq!(then.unwrap().unwrap(), fresh, "candidate {}", g.candidate);
            pushes += fresh.displacement_m.iter().flatten().count();
        }
        assert!(pushes >= 3, "{pushes} pushes compared");
    }

    #[test]
    fn pinched_box_holds_with_friction_and_slips_without() {
        let obj = object(cuboid(V3::new(-0.055, 0.0, 0.0), V3::new(0.025, 0.02, 0.027)));
        let held = run(&obj, 0.6);
        assert!(held.held && held.held_strict, "{held:?}");
        assert!(held.displacement_m.iter().all(|d| d.unwrap() < 0.005), "{held:?}");
        let slipped = run(&obj, 0.0);
        assert!(!slipped.held, "a frictionless pinch held: {slipped:?}");
        // the first push (+x, toward the palm) already moves it by more than 2 cm
        assert!(slipped.displacement_m[0].unwrap() > 0.02, "{slipped:?}");
        assert_eq!(held.directions_held(), 6);
        // the directions run before the failing one
        let run = slipped.displacement_m.iter().flatten().count();
        assert_eq!(slipped.directions_held(), run - 1, "{slipped:?}");
        // a failure at the third direction (+y) leaves two held
        let third = HoldResult {
            held: false,
            displacement_m: [Some(0.001), Some(0.002), Some(0.07), None, None, None],
            ..held
        };
        assert_eq!(third.directions_held(), 2);
    }

    #[test]
    fn power_grasp_on_a_cylinder_holds_in_every_direction() {
        let obj = object(cylinder(V3::new(-0.05, -0.02, 0.0), V3::new(-0.05, 0.02, 0.0), 0.027));
        let r = run(&obj, 0.6);
        assert!(r.held, "{r:?}");
        assert!(r.displacement_m.iter().all(|d| d.is_some()));
        // without the squeeze (stages all at the touching grasp) nothing presses: it slips
        let hand = HandModel::from_json_str(GRIPPER).unwrap();
        let p = HoldParams::default();
        let sim = HoldObject::new(&obj, &p).unwrap();
        let loose = StagePoses::unstaged(&pose(0.05, -0.05));
        let r = hold_test(&sim, &obj, &hand, &loose, &p).unwrap();
        assert!(!r.held, "an open hand held: {r:?}");
    }

    /// The symmetric pinch leaves the box where it was; a squeeze that moves the wrist with
    /// one finger open shoves it before any load.
    #[test]
    fn settle_sees_a_squeeze_that_shoves_the_object() {
        let obj = object(cuboid(V3::new(-0.055, 0.0, 0.0), V3::new(0.025, 0.02, 0.027)));
        let hand = HandModel::from_json_str(GRIPPER).unwrap();
        let p = HoldParams::default();
        let sim = HoldObject::new(&obj, &p).unwrap();
        let still = settle(&sim, &hand, &pinch(), &p).unwrap();
        assert!(still.displacement_m < 1e-3 && still.rotation_deg < 1.0, "{still:?}");
        // the squeeze opens the thumb and moves the wrist 1 cm along +z: the index pushes
        let mut shove = pose(0.4, 0.0);
        shove.translation.z = 0.01;
        let one_sided = StagePoses {
            pregrasp: pose(0.15, -0.15),
            grasp: pose(0.0, 0.0),
            squeeze: shove,
        };
        let shoved = settle(&sim, &hand, &one_sided, &p).unwrap();
        // past the default settle threshold (validity.max_settle_mm, 5 mm)
        assert!(shoved.displacement_m > 5e-3, "{shoved:?}");
    }

    #[test]
    fn deep_pregrasp_fails_without_simulating() {
        let obj = object(cuboid(V3::new(-0.055, 0.0, 0.0), V3::new(0.025, 0.02, 0.027)));
        let hand = HandModel::from_json_str(GRIPPER).unwrap();
        let p = HoldParams::default();
        let sim = HoldObject::new(&obj, &p).unwrap();
        let mut st = pinch();
        st.pregrasp.translation = V3::new(-0.045, 0.0, 0.0); // the palm inside the box
        let r = hold_test(&sim, &obj, &hand, &st, &p).unwrap();
        assert!(r.pregrasp_depth_m > 0.01 && !r.held, "{r:?}");
        assert!(r.displacement_m.iter().all(|d| d.is_none()));
    }

    #[test]
    fn multibody_matches_our_kinematics() {
        use rand::{RngExt, SeedableRng};
        let hand = HandModel::default_hand();
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        for _ in 0..5 {
            let joints: Vec<f64> = hand.dofs.iter().map(|d| rng.random_range(d.lo..d.hi)).collect();
            let w = V3::new(
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
            );
            let pose = HandPose {
                translation: V3::new(0.1, -0.05, 0.2),
                rotation: crate::math::exp_so3(&w),
                joints: joints.clone(),
            };
            let fk = hand.fk(&pose);
            // the joint origin and an off-axis point: positions and rotations of every joint
            for local in [V3::zeros(), V3::new(0.01, -0.02, 0.03)] {
                let (pos, angles) = multibody_joint_points(&hand, &pose, &local, &HoldParams::default()).unwrap();
                for (j, p) in pos.iter().enumerate() {
                    let want = fk.point(j, &local);
                    assert!((p - want).norm() < 1e-9, "joint {j}: {p} vs {want}");
                }
                for (a, q) in angles.iter().zip(&joints) {
                    assert!((a - q).abs() < 1e-12);
                }
            }
        }
    }
}
