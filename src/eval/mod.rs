//! Evaluation: object sets and the `bench` runner.
pub mod bench;
pub mod evaluate;
pub mod metrics;
pub mod plots;
pub mod set;
pub mod sim;
