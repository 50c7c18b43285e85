//! The hand: model data, forward kinematics with exact Jacobians, link geometry,
//! posed meshes, MANO parameter export and MJCF / URDF export.
//!
//! The default hand ([`HandModel::default_hand`]) is `hand_models/dexhand.json`,
//! embedded in the binary and also loadable from disk with [`HandModel::load`].
pub mod check;
pub mod export;
pub mod geometry;
pub mod kinematics;
pub mod mano;
pub mod mano_model;
pub mod mesh;
pub mod mjcf;
pub mod model;
pub mod npy;
pub mod pickle;
pub(crate) mod tree;
pub mod urdf;

pub use kinematics::{Fk, GradAcc, HandPose};
pub use mano_model::{ManoInput, ManoModel, ManoOutput, Side};
pub use model::{ContactCandidate, Dof, Finger, HandModel, Joint, Link, Shape, Sphere};
