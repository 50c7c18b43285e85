//! Bin physics shared by scene generation (the drop) and execution (settling after a
//! removal): rapier3d worlds with the bin's boxes, poses both ways, settling.
use crate::math::{M3, V3, exp_so3, log_so3};
use crate::plan::scene::{Bin, ScenePose};
use rand::RngExt;
use rand::rngs::StdRng;
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};

/// Integration step and friction of a bin's world (objects, bin walls and floor).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct BinPhysics {
    /// Time step (s).
    pub dt: f64,
    /// Coulomb friction of every collider.
    pub friction: f64,
}

impl Default for BinPhysics {
    fn default() -> Self {
        BinPhysics {
            dt: 1.0 / 120.0,
            friction: 0.5,
        }
    }
}

fn pv(v: &V3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// Pose of a rapier body as a [`ScenePose`].
pub fn body_pose(b: &RigidBody) -> ScenePose {
    let p = b.position();
    let w = p.rotation.to_scaled_axis();
    let t = p.translation;
    ScenePose::new(&exp_so3(&V3::new(w.x, w.y, w.z)), &V3::new(t.x, t.y, t.z))
}

/// A rapier pose from a [`ScenePose`].
pub fn rapier_pose(p: &ScenePose) -> Pose {
    Pose::new(pv(&p.t()), pv(&log_so3(&p.r())))
}

/// Insert the bin's boxes as fixed colliders.
pub fn insert_bin(world: &mut PhysicsWorld, bin: &Bin, friction: f64) {
    for (c, h) in bin.boxes() {
        world.insert_collider(
            ColliderBuilder::cuboid(h.x, h.y, h.z)
                .translation(pv(&c))
                .friction(friction),
            None,
        );
    }
}

/// Uniformly random rotation (Shoemake's quaternion method).
pub fn random_rotation(rng: &mut StdRng) -> M3 {
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    ));
    *q.to_rotation_matrix().matrix()
}

/// Run a world until its dynamic bodies rest (linear < 5 mm/s, angular < 0.05 rad/s) or
/// `max_s` seconds passed.
pub fn settle(world: &mut PhysicsWorld, max_s: f64) {
    let steps = (max_s / world.integration_parameters.dt).ceil() as usize;
    for k in 0..steps {
        world.step();
        if k % 30 == 29 {
            let moving = world
                .bodies
                .iter()
                .filter(|(_, b)| b.is_dynamic())
                .any(|(_, b)| b.linvel().length() > 0.005 || b.angvel().length() > 0.05);
            if !moving {
                break;
            }
        }
    }
}
