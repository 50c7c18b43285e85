//! Entry points of the fuzz targets: every reader of a file format the program takes, fed
//! raw bytes. [`TARGETS`] is the one table of them; `fuzz/` (cargo-fuzz, libFuzzer, run by
//! `experiments/fuzz/run.sh`) has one target per row, and `tests/fuzz_smoke.rs` runs each
//! row on its seed corpus (`fuzz/corpus/<name>/`) and seeded mutations of it. A reader may
//! return any error; it must not panic, abort or allocate beyond what the input can hold.
//!
//! Readers that take a path get the bytes written to a file with the format's name in a
//! per-process, per-thread temporary folder (they choose the format by the extension).
use std::path::{Path, PathBuf};

/// One fuzz target: its name (also the corpus folder) and its entry point, which returns
/// whether the reader accepted the input.
pub struct Target {
    pub name: &'static str,
    pub run: fn(&[u8]) -> bool,
}

/// Every reader, by format.
pub const TARGETS: [Target; 15] = [
    Target {
        name: "ply",
        run: |b| mesh_or_cloud("ply", b),
    },
    Target {
        name: "obj",
        run: |b| mesh_or_cloud("obj", b),
    },
    Target {
        name: "stl",
        run: |b| mesh_or_cloud("stl", b),
    },
    Target {
        name: "npy",
        run: |b| mesh_or_cloud("npy", b),
    },
    Target {
        name: "pcd",
        run: |b| mesh_or_cloud("pcd", b),
    },
    Target {
        name: "xyz",
        run: |b| mesh_or_cloud("xyz", b),
    },
    Target {
        name: "parts",
        run: parts,
    },
    Target {
        name: "hand",
        run: hand,
    },
    Target {
        name: "scene",
        run: scene,
    },
    Target { name: "gt", run: gt },
    Target {
        name: "config",
        run: config,
    },
    Target {
        name: "grasps",
        run: grasps,
    },
    Target { name: "png", run: png },
    Target {
        name: "safetensors",
        run: safetensors,
    },
    Target { name: "set", run: set },
];

/// The target named `name`.
pub fn target(name: &str) -> Option<&'static Target> {
    TARGETS.iter().find(|t| t.name == name)
}

/// A folder of this process and thread for the input files.
fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "dexgrasp_fuzz_{}_{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    let _ = std::fs::create_dir_all(&d);
    d
}

/// `bytes` written as `name` in the scratch folder.
fn file(name: &str, bytes: &[u8]) -> PathBuf {
    let p = scratch().join(name);
    let _ = std::fs::write(&p, bytes);
    p
}

/// Meshes and clouds: the reader picks the format by the extension.
fn mesh_or_cloud(ext: &str, bytes: &[u8]) -> bool {
    crate::object::io::read_object(&file(&format!("input.{ext}"), bytes)).is_ok()
}

fn parts(bytes: &[u8]) -> bool {
    file("labelled.parts.json", bytes);
    crate::object::read_parts_sidecar(&scratch().join("labelled.ply")).is_ok()
}

fn hand(bytes: &[u8]) -> bool {
    let Ok(h) = crate::hand::HandModel::from_json_str(&String::from_utf8_lossy(bytes)) else {
        return false;
    };
    // a hand that loads must also pose: forward kinematics at its open pose, every link's
    // box, the posed mesh
    let pose = crate::hand::HandPose {
        translation: crate::math::V3::zeros(),
        rotation: crate::math::M3::identity(),
        joints: h.open_pose(),
    };
    let fk = h.fk(&pose);
    for l in &h.links {
        let _ = crate::hand::geometry::link_aabb(&fk, l, 0.0);
    }
    let _ = h.posed_mesh(&fk, 4);
    true
}

fn scene_dir(json: &str, bytes: &[u8]) -> PathBuf {
    let d = scratch().join("scene");
    let _ = std::fs::create_dir_all(&d);
    let _ = std::fs::write(d.join(json), bytes);
    d
}

fn scene(bytes: &[u8]) -> bool {
    crate::plan::scene::Scene::read(&scene_dir("scene.json", bytes)).is_ok()
}

fn gt(bytes: &[u8]) -> bool {
    crate::plan::generate::read_gt(&scene_dir("gt.json", bytes)).is_ok()
}

fn config(bytes: &[u8]) -> bool {
    crate::config::Config::load(&file("config.json", bytes)).is_ok()
}

fn grasps(bytes: &[u8]) -> bool {
    crate::output::GraspFile::read(&file("grasps.json", bytes)).is_ok()
}

fn png(bytes: &[u8]) -> bool {
    let p = file("image.png", bytes);
    let grey = crate::object::depth::read_png_grey(&p).is_ok();
    crate::plan::render::read_png16(&p).is_ok() || grey
}

fn safetensors(bytes: &[u8]) -> bool {
    crate::learn::data::parse_safetensors(bytes, Path::new("input.safetensors")).is_ok()
}

fn set(bytes: &[u8]) -> bool {
    crate::eval::set::read_set(&file("set.txt", bytes)).is_ok()
}
