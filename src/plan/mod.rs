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
//! - [`perceive`]: the graph from depth + instance masks + camera only (model-free).
//! - [`fit`]: the known models' poses fitted to depth + masks (model-based perception).
//! - [`planner`]: grasp library, scene-aware grasps, removal order.
//! - [`world`]: a loaded scene, planning on it, removing objects.
//! - [`execute`]: closed-loop execution in simulation.
//! - [`bench`](mod@bench): the benchmark over scene folders.
//! - [`unobench`]: UNOBench's metrics and file formats.
/// An enum whose variants are written as fixed strings: the one table of its names, from
/// which come `name()`, `from_name()`, `ALL` (declaration order), `Display` and serde (a JSON
/// string; another string is an error listing the names).
macro_rules! named_enum {
    ($(#[$meta:meta])* $vis:vis enum $E:ident { $($(#[$vmeta:meta])* $V:ident = $s:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
        $vis enum $E {
            $($(#[$vmeta])* $V),+
        }
        impl $E {
            /// Every variant, in declaration order.
            pub const ALL: [$E; [$($s),+].len()] = [$($E::$V),+];
            /// The name as files and reports write it.
            pub const fn name(self) -> &'static str {
                match self {
                    $($E::$V => $s),+
                }
            }
            /// The variant written `name`.
            pub fn from_name(name: &str) -> Option<$E> {
                match name {
                    $($s => Some($E::$V),)+
                    _ => None,
                }
            }
        }
        impl std::fmt::Display for $E {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
        impl serde::Serialize for $E {
            fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }
        impl<'de> serde::Deserialize<'de> for $E {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<$E, D::Error> {
                let name = <String as serde::Deserialize>::deserialize(d)?;
                $E::from_name(&name).ok_or_else(|| serde::de::Error::unknown_variant(&name, &[$($s),+]))
            }
        }
    };
}

pub mod bench;
pub mod execute;
pub mod fit;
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
