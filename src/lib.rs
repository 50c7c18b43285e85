//! # dexgrasp
//!
//! Dexterous grasp synthesis for a MANO-style hand: load an object (mesh, part
//! folder or labelled point cloud), ask for a part ("the handle"), and get
//! grasps from an energy optimizer (DexGraspNet-style annealing with contact
//! switching, then an L-BFGS polish).
//!
//! ## Conventions
//! - Units: metres and radians everywhere.
//! - Frames are right-handed. The **object frame** is the frame of the object
//!   file as loaded (after `--scale`). Every wrist pose, contact and exported
//!   mesh is in the object frame unless a doc comment says otherwise.
//! - The **hand canonical frame** is MANO's right-hand rest frame: wrist joint at
//!   the origin, fingers along −x, palm facing −y, thumb toward +z.
//! - Geometry types: our own math is `nalgebra` (`f64`); parry3d-f64 and rapier3d-f64 work
//!   in glam `DVec3`. Conversions sit at the boundaries: [`object::mesh`], [`eval::sim`] and
//!   the scene code in [`plan`] (rendering, dropping, settling).
//! - The **world frame** of scenes ([`plan::scene`]): z up, bin floor at z = 0; object poses
//!   map object frame → world; cameras follow OpenCV (x right, y down, z forward).
//!
//! ## Use from Rust
//! ```
//! use dexgrasp::hand::{HandModel, HandPose};
//! use dexgrasp::math::{M3, V3};
//!
//! let hand = HandModel::default_hand();
//! let pose = HandPose { translation: V3::new(0.0, 0.0, 0.1), rotation: M3::identity(), joints: hand.open_pose() };
//! let fk = hand.fk(&pose); // world (object-frame) pose of every joint
//! assert_eq!(fk.pos.len(), 16); // MANO's 16 joints
//! let mano = hand.mano_params(&pose);
//! assert_eq!(mano.hand_pose.len(), 45);
//! ```
//! A whole synthesis: [`object::Object::load`], [`object::parts::resolve`],
//! [`energy::EnergyModel::new`], then [`optim::synthesize`] (see `src/cli/grasp.rs`).
//!
//! ## Layout
//! - [`hand`]: hand model (data file), forward kinematics, Jacobians, MANO export, posed meshes.
//! - [`object`]: mesh / cloud loading, exact signed distance, sampled distance grids, parts,
//!   procedural objects, part requests and prompts.
//! - [`energy`]: one file per energy term, each with value and exact gradient.
//! - [`optim`]: initialization, annealing, quasi-Newton polish, the batch driver.
//! - [`output`]: the versioned `grasps.json` schema.
//! - [`plan`]: cluttered scenes, obstruction graphs from images, removal planning,
//!   closed-loop execution, UNOBench metrics.
pub mod config;
pub mod energy;
pub mod error;
pub mod eval;
pub mod hand;
pub mod math;
pub mod metrics;
pub mod object;
pub mod optim;
pub mod output;
pub mod plan;
#[cfg(feature = "viz")]
pub mod viz;

pub use error::{Error, Result};
