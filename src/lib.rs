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
//! - Geometry types: our own math is `nalgebra` (`f64`); parry3d-f64 works in
//!   glam `DVec3`. The conversion lives only in [`object::mesh`], at the boundary.
//!
//! ## Layout
//! - [`hand`]: hand model (data file), forward kinematics, Jacobians, MANO export, posed meshes.
//! - [`object`]: mesh / cloud loading, exact signed distance, sampled distance grids, parts,
//!   procedural objects, part requests and prompts.
//! - [`energy`]: one file per energy term, each with value and exact gradient.
//! - [`optim`]: initialization, annealing, quasi-Newton polish, the batch driver.
//! - [`output`]: the versioned `grasps.json` schema.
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
#[cfg(feature = "viz")]
pub mod viz;

pub use error::{Error, Result};
