//! Physics: the articulated hold test ([`hold`]), the field's measure of whether a grasp holds.
//! The rigid legacy tests (static hand, gravity) stay in [`crate::eval::sim`].
pub mod hold;
