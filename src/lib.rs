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
//!   in glam `DVec3`. Conversions sit at the boundaries: [`object::mesh`], [`sim`] and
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
//! ## Every loop that input can reach is bounded
//! No input file makes a command spin: each iterative procedure has a documented cap.
//! - Cloud normals ([`object::cloud`]): PCA eigen-decomposition capped at
//!   [`object::cloud::EIGEN_MAX_SWEEPS`] sweeps; ray-parity marching at most
//!   `⌈2 · diagonal / ρ_min⌉ + 1 ≤ 10⁴ + 1` steps per ray (ρ floored at a quarter of the median
//!   spacing); orientation spreading at most n · k heap pops; isolated points dropped first.
//! - Grasp-matrix rank term ([`energy::rank`]): 6×6 eigen-decomposition capped at
//!   [`energy::rank::EIGEN_MAX_SWEEPS`].
//! - L-BFGS polish ([`optim::polish`]): `polish.iterations` iterations and an evaluation
//!   budget that also caps argmin's More–Thuente line search (which has none of its own).
//! - Annealing: `anneal.iterations` steps per candidate; the driver tries at most
//!   `validity.max_candidates_factor × num` candidates (`max_candidates_factor_hold_check × num`
//!   with the hold check, [`optim::candidate_budget`]); truncated-normal joint sampling ([`optim::init`]) at most 65 draws.
//! - k-NN / nearest queries ([`object::kdtree`]): each node visited at most once.
//! - Cloud sampling ([`object::sample_cloud`]): at most 50 tries per requested point.
//! - PCD / XYZ / depth input ([`object::pcd`], [`object::depth`]): one pass over the data;
//!   counts from a header are checked against the bytes present before use; LZF decompression
//!   consumes at least one input byte per step and stops at the header's output size.
//! - Physics ([`sim`], [`plan`]): fixed step counts from the protocol settings.
//! - K-means ([`eval::metrics::kmeans`]): `iters` Lloyd rounds; Hungarian matching
//!   ([`plan::unobench::hungarian`]): at most n + 1 passes per row; cycle removal in obstruction
//!   graphs drops one edge per pass; execution at most `max_steps` removals.
//!
//! ## Layout
//! - [`hand`]: hand model (data file), forward kinematics, Jacobians, MANO export, posed meshes.
//! - [`object`]: mesh / cloud loading (PLY, NPY, PCD, XYZ, depth images), exact signed distance, sampled distance grids, parts,
//!   procedural objects, part requests and prompts.
//! - [`energy`]: one file per energy term, each with value and exact gradient.
//! - [`optim`]: initialization, annealing, quasi-Newton polish, the batch driver.
//! - [`validity`]: the quick per-candidate checks from exact distances (penetration both
//!   ways, contacts, digits, part share) that decide a candidate's validity.
//! - [`output`]: the versioned `grasps.json` schema.
//! - [`atomic`]: every file written whole or not at all (temporary file, then rename).
//! - [`fuzzing`]: every file reader fed raw bytes — the fuzz targets' one table.
//! - [`sim`]: physics — the articulated hold test (DexGraspBench protocol) and the rigid
//!   legacy tests.
//! - [`eval`]: object sets, the field's metrics, `bench`.
//! - [`plan`]: cluttered scenes, obstruction graphs from images, removal planning,
//!   closed-loop execution, UNOBench metrics.
//! - [`learn`]: learned proposers — the dataset format, the grasp vector, the [`learn::Proposer`]
//!   interface; with feature `learn` (default; tch + libtorch) the PointNet encoder, the CVAE
//!   and the diffusion model, training and the bundled checkpoints.
//! - [`dataset`]: `dataset generate` — holding grasps (three stages) with their clouds over
//!   random rotations and scales of the development objects; sharded, resumable.
#![forbid(unsafe_code)]
pub mod atomic;
pub mod config;
pub mod dataset;
pub mod energy;
pub mod error;
pub mod eval;
pub mod fuzzing;
pub mod hand;
pub mod learn;
pub mod math;
pub mod object;
pub mod optim;
pub mod output;
pub mod plan;
pub mod sim;
pub mod validity;
#[cfg(feature = "viz")]
pub mod viz;

pub use error::{Error, Result};
