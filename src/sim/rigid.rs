//! The rigid legacy tests with rapier3d-f64 (the articulated hold test is [`super::hold`]).
//!
//! The hand is static (fixed colliders: a capsule per phalanx, a rounded box for the palm,
//! at the grasp pose); the object is one dynamic body whose collider is a convex
//! decomposition of its mesh (V-HACD, resolution [`SimParams::vhacd_resolution`]), with mass
//! `ρ V` (ρ = [`SimParams::density`], V the enclosed volume, or 30 % of the bounding box
//! volume for open meshes) and its own inertia. Friction μ on every collider
//! ([`SimParams::friction`], combined by rapier's default rule, the average). All vectors in
//! the object frame; gravity directions are object-frame axes.
//!
//! - **Simulation displacement** (GraspTTA): gravity `g` along −z, `dt = 1/240 s`, 35 steps,
//!   distance the centre of mass moved (reported in cm). No squeeze.
//! - **Hold test** (DexGraspNet): the hand first closes: each link in contact (within 5 mm)
//!   moves along the inward object normal at its contact by its gap plus `squeeze` (1 mm),
//!   a rigid stand-in for DexGraspNet's controller squeeze; then, for each of the
//!   six gravity directions ±x, ±y, ±z, a fresh world is stepped for `hold_steps`
//!   (0.5 s); the grasp holds if the centre of mass moved less than `hold_threshold` (2 cm)
//!   in all six and the initial penetration was at most `max_penetration_mm`.
//!
//! Everything is deterministic: rapier is run single-threaded with fixed inputs.
use crate::error::{Error, Result};
use crate::hand::{Fk, HandModel, Shape};
use crate::math::{V3, log_so3};
use crate::object::{Geometry, Object};
use crate::validity::Contact;
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};

/// Physics constants (documented in the module docs).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct SimParams {
    /// Time step (s).
    pub dt: f64,
    /// Steps of the displacement test (GraspTTA: 35 at 1/240 s).
    pub displacement_steps: usize,
    /// Gravity magnitude (m/s²).
    pub gravity: f64,
    /// Object density (kg/m³).
    pub density: f64,
    /// Friction coefficient of hand and object (DexGraspNet uses 3.0 in its validation; we
    /// default to a more physical 1.0 and record the value).
    pub friction: f64,
    /// Squeeze of contacting links past first touch before the hold test (m).
    pub squeeze: f64,
    /// Steps of each hold direction.
    pub hold_steps: usize,
    /// Largest centre-of-mass motion that still counts as held (m).
    pub hold_threshold: f64,
    /// Largest initial penetration for a hold success (mm).
    pub max_penetration_mm: f64,
    /// V-HACD voxel resolution of the object's convex decomposition.
    pub vhacd_resolution: u32,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            dt: 1.0 / 240.0,
            displacement_steps: 35,
            gravity: 9.8,
            density: 500.0,
            friction: 1.0,
            squeeze: 0.001,
            hold_steps: 120,
            hold_threshold: 0.02,
            max_penetration_mm: 5.0,
            vhacd_resolution: 32,
        }
    }
}

/// The object as a rigid body: a compound of convex pieces and its mass.
#[derive(Clone)]
pub struct SimObject {
    pub shape: SharedShape,
    /// Mass (kg).
    pub mass: f64,
    /// Number of convex pieces.
    pub pieces: usize,
}

fn pv(v: &V3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

impl SimObject {
    /// Convex decomposition of a mesh object (clouds have no surface to decompose: use a
    /// ground-truth mesh).
    pub fn new(obj: &Object, p: &SimParams) -> Result<SimObject> {
        let Geometry::Mesh { components, .. } = &obj.geometry else {
            return Err(Error::Config(
                "physics needs a mesh object (point clouds: give a gt mesh)".into(),
            ));
        };
        let params = parry3d_f64::transformation::vhacd::VHACDParameters {
            resolution: p.vhacd_resolution,
            ..Default::default()
        };
        let mut pieces: Vec<(Pose, SharedShape)> = Vec::new();
        for c in components {
            let v: Vec<Vector> = c.mesh.vertices().to_vec();
            let idx: Vec<[u32; 3]> = c.mesh.indices().to_vec();
            let s = SharedShape::convex_decomposition_with_params(&v, &idx, &params);
            match s.as_compound() {
                Some(cmp) => pieces.extend(cmp.shapes().iter().cloned()),
                None => pieces.push((Pose::identity(), s.clone())),
            }
        }
        if pieces.is_empty() {
            return Err(Error::Geometry("convex decomposition produced no pieces".into()));
        }
        let ext = obj.bbox.1 - obj.bbox.0;
        let volume = obj.volume.unwrap_or(0.3 * ext.x * ext.y * ext.z);
        let n = pieces.len();
        Ok(SimObject {
            shape: SharedShape::compound(pieces),
            mass: p.density * volume,
            pieces: n,
        })
    }
}

/// Static hand colliders at a pose; links listed in `shifts` (link index, displacement in
/// m) are translated by it.
pub fn hand_colliders(hand: &HandModel, fk: &Fk, shifts: &[(usize, V3)]) -> Vec<(SharedShape, Pose)> {
    let mut out = Vec::new();
    for (li, l) in hand.links.iter().enumerate() {
        let shift = shifts
            .iter()
            .find(|(i, _)| *i == li)
            .map(|(_, d)| *d)
            .unwrap_or_else(V3::zeros);
        match &l.shape {
            Shape::Capsule { a, b, radius } => {
                let pa = fk.point(l.joint, a) + shift;
                let pb = fk.point(l.joint, b) + shift;
                out.push((SharedShape::capsule(pv(&pa), pv(&pb), *radius), Pose::identity()));
            }
            Shape::RoundedBox { center, half, radius } => {
                let c = fk.point(l.joint, center) + shift;
                let w = log_so3(&fk.rot[l.joint]);
                out.push((
                    SharedShape::round_cuboid(half.x, half.y, half.z, *radius),
                    Pose::new(pv(&c), pv(&w)),
                ));
            }
        }
    }
    out
}

/// Closing motions from a grasp's contacts: each contacting link moves along the inward
/// normal (minus the object normal) by its gap (distance, if positive) plus `squeeze`.
pub fn squeeze_from_contacts(contacts: &[Contact], squeeze: f64) -> Vec<(usize, V3)> {
    contacts
        .iter()
        .map(|c| {
            let gap = (c.distance_mm * 1e-3).max(0.0);
            (
                c.link,
                -V3::new(c.normal[0], c.normal[1], c.normal[2]) * (gap + squeeze),
            )
        })
        .collect()
}

/// Step a world with the object free and `statics` fixed, gravity `g` (m/s², object frame),
/// for `steps`; returns the centre-of-mass displacement (m).
pub fn com_displacement(obj: &SimObject, statics: &[(SharedShape, Pose)], g: V3, steps: usize, p: &SimParams) -> f64 {
    let mut world = PhysicsWorld::new();
    world.gravity = pv(&g);
    world.integration_parameters.dt = p.dt;
    for (s, pose) in statics {
        world.insert_collider(
            ColliderBuilder::new(s.clone()).position(*pose).friction(p.friction),
            None,
        );
    }
    let (body, _) = world.insert(
        RigidBodyBuilder::dynamic(),
        ColliderBuilder::new(obj.shape.clone())
            .mass(obj.mass)
            .friction(p.friction),
    );
    let start = world.bodies[body].center_of_mass();
    for _ in 0..steps {
        world.step();
    }
    let end = world.bodies[body].center_of_mass();
    let d = (end - start).length();
    if d.is_finite() { d } else { f64::INFINITY }
}

/// Result of the physics checks of one grasp.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SimResult {
    /// GraspTTA simulation displacement (cm).
    pub displacement_cm: f64,
    /// Hold-test displacement per gravity direction +x, −x, +y, −y, +z, −z (cm).
    pub hold_displacement_cm: [f64; 6],
    /// Holds in all six directions and initial penetration within the threshold.
    pub hold_success: bool,
}

/// The six gravity directions of the hold test, in order.
pub const DIRECTIONS: [[f64; 3]; 6] = crate::math::SIGNED_AXES;

/// Displacement and hold tests of one grasp.
pub fn simulate_grasp(
    obj: &SimObject,
    hand: &HandModel,
    fk: &Fk,
    contacts: &[Contact],
    max_penetration_mm: f64,
    p: &SimParams,
) -> SimResult {
    let plain = hand_colliders(hand, fk, &[]);
    let sd = com_displacement(obj, &plain, V3::new(0.0, 0.0, -p.gravity), p.displacement_steps, p);
    let squeezed = hand_colliders(hand, fk, &squeeze_from_contacts(contacts, p.squeeze));
    let mut hold = [0.0; 6];
    for (k, d) in DIRECTIONS.iter().enumerate() {
        let g = V3::new(d[0], d[1], d[2]) * p.gravity;
        hold[k] = com_displacement(obj, &squeezed, g, p.hold_steps, p) * 100.0;
    }
    let hold_success = max_penetration_mm <= p.max_penetration_mm && hold.iter().all(|h| *h < p.hold_threshold * 100.0);
    SimResult {
        displacement_cm: sd * 100.0,
        hold_displacement_cm: hold,
        hold_success,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(half: f64, p: &SimParams) -> SimObject {
        SimObject {
            shape: SharedShape::cuboid(half, half, half),
            mass: p.density * (2.0 * half).powi(3),
            pieces: 1,
        }
    }

    /// Two plates pressing a 4 cm cube from ±x with 1 mm overlap each.
    fn plates(half: f64, overlap: f64) -> Vec<(SharedShape, Pose)> {
        let t = 0.005;
        [-1.0, 1.0]
            .iter()
            .map(|s| {
                (
                    SharedShape::cuboid(t, 0.05, 0.05),
                    Pose::from_translation(Vector::new(s * (half + t - overlap), 0.0, 0.0)),
                )
            })
            .collect()
    }

    #[test]
    fn pinched_box_holds_with_friction_and_slips_without() {
        let p = SimParams::default();
        let obj = cube(0.02, &p);
        let g = V3::new(0.0, 0.0, -9.8);
        let held = com_displacement(&obj, &plates(0.02, 0.001), g, 120, &p);
        assert!(held < 0.005, "held box moved {held} m");
        let slippery = SimParams {
            friction: 0.0,
            ..SimParams::default()
        };
        let slipped = com_displacement(&obj, &plates(0.02, 0.001), g, 120, &slippery);
        // free fall for 0.5 s is 1.2 m; a frictionless pinch cannot hold
        assert!(slipped > 0.5, "frictionless box moved only {slipped} m");
    }

    #[test]
    fn object_without_contacts_falls() {
        let p = SimParams::default();
        let obj = cube(0.02, &p);
        let d = com_displacement(&obj, &[], V3::new(0.0, 0.0, -9.8), 35, &p);
        // ½ g t² with t = 35/240 s
        let expect = 0.5 * 9.8 * (35.0f64 / 240.0).powi(2);
        assert!((d - expect).abs() < 0.1 * expect, "{d} vs {expect}");
    }
}
