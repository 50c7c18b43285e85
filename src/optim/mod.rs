//! Grasp optimization: initialization around the target part, annealing with contact
//! switching and Metropolis acceptance, an L-BFGS polish, and the parallel batch driver.
pub mod anneal;
pub mod driver;
pub mod init;
pub mod polish;

pub use driver::{GraspResult, Synthesis, synthesize};
