//! Obstruction planning in clutter (UNOBench-compatible).
//!
//! - [`scene`]: the `scene.json` format (objects with world poses, bin, pinhole camera).
//! - [`models`]: the objects of scenes, loaded once (mesh, rigid body, hold-test body).
//! - [`physics`]: the bin's rapier3d world (drop and settling), poses both ways.
//! - [`truth`]: ground-truth occlusion, supports, edges and queries of a rendered scene.
//! - [`generate`]: bins filled by dropping objects, rendered by ray casting, written with
//!   their ground truth; resumable.
//! - [`render`]: the ray-cast renderer and PNG input/output.
//! - [`graph`]: target-centric obstruction graphs, paths, top-level sets, difficulty.
//! - [`perceive`]: the graph from depth + instance masks + camera only.
//! - [`planner`]: grasp library, scene-aware grasps, removal order.
//! - [`world`]: a loaded scene, planning on it, removing objects.
//! - [`execute`]: closed-loop execution in simulation.
//! - [`bench`](mod@bench): the benchmark over scene folders.
//! - [`unobench`]: UNOBench's metrics and file formats.
pub mod bench;
pub mod execute;
pub mod generate;
pub mod graph;
pub mod models;
pub mod perceive;
pub mod physics;
pub mod planner;
pub mod render;
pub mod scene;
pub mod truth;
pub mod unobench;
pub mod world;
