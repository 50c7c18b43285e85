//! Physics, one home for every simulation: the articulated hold test ([`hold`], the field's
//! measure of whether a grasp holds: `eval`/`bench` `sim_success_rate`, `grasp --validate`)
//! and the rigid legacy tests ([`rigid`]: a static hand, gravity; GraspTTA displacement,
//! DexGraspNet-style hold, still used by the planner's execution).
pub mod hold;
pub mod rigid;
