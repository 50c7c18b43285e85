//! Grasp optimization: initialization around the target part, annealing with contact
//! switching and Metropolis acceptance, an L-BFGS polish, the parallel batch driver, and the
//! pregrasp / squeeze stages of every returned grasp.
pub mod anneal;
pub mod driver;
pub mod init;
pub mod polish;
pub mod stages;

pub use driver::{
    Accept, GraspResult, Options, Screen, Screened, Start, Synthesis, candidate_budget, synthesize,
    synthesize_accepting, synthesize_with,
};
