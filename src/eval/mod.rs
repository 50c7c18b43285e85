//! Evaluation: object sets and the `bench` runner.
pub mod bench;
pub mod set;
