//! Evaluation: object sets and the `bench` runner.
pub mod bench;
pub mod evaluate;
pub mod metrics;
pub mod plots;
pub mod set;
pub mod validate;
/// The rigid legacy tests, kept here under their old path (they live in [`crate::sim::rigid`]).
pub use crate::sim::rigid as sim;
