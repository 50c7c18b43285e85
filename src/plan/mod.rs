//! Obstruction planning in clutter (UNOBench-compatible).
//!
//! - [`scene`]: the `scene.json` format (objects with world poses, bin, pinhole camera).
//! - [`generate`]: bins filled by dropping objects with rapier3d, rendered by ray casting,
//!   with ground-truth occlusion, supports, paths and difficulty.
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
pub mod perceive;
pub mod planner;
pub mod render;
pub mod scene;
pub mod unobench;
pub mod world;
