//! The scene file (`scene.json`, schema `dexgrasp.scene/1`): objects with world poses, a
//! bin, and a pinhole camera.
//!
//! **World frame**: right-handed, z up, metres; the bin's inner floor is the plane z = 0 and
//! the bin is centred on the z axis. An object's pose maps its own frame (the frame of its
//! file) to the world: `p_world = R p_object + t`.
//!
//! **Camera**: OpenCV pinhole convention: camera axes x right, y down, z forward (optical
//! axis); pixel `(u, v)` (column, row; pixel centres at integer + 0.5) sees the camera-frame
//! direction `((u − cx)/fx, (v − cy)/fy, 1)`. `rotation` is the camera-to-world rotation
//! (its columns are the camera axes in the world), `position` the optical centre in the
//! world. Depth images store the camera-frame z of the first hit, in millimetres.
//!
//! ```json
//! {"schema": "dexgrasp.scene/1",
//!  "bin": {"inner": [0.32, 0.24], "height": 0.12, "wall": 0.01},
//!  "camera": {"width": 320, "height": 240, "fx": 600, "fy": 600, "cx": 160, "cy": 120,
//!             "position": [0, 0, 0.8], "rotation": [[1,0,0],[0,-1,0],[0,0,-1]]},
//!  "objects": [{"id": 1, "name": "025_mug", "path": "../../objects/ycb/025_mug.stl",
//!               "translation": [0.01, 0.02, 0.04], "rotation": [[1,0,0],[0,1,0],[0,0,1]]}],
//!  "images": {"depth": "depth.png", "instances": "instances.png", "amodal": "amodal"}}
//! ```
//! Object paths are relative to the folder of `scene.json` (or absolute); ids are ≥ 1
//! (0 is background in `instances.png`).
use crate::error::{Error, Result};
use crate::math::{M3, V3};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Schema tag of `scene.json`.
pub const SCENE_SCHEMA: &str = "dexgrasp.scene/1";

/// An open box: inner floor `inner[0] × inner[1]` (x × y, m) at z = 0, walls of height
/// `height` and thickness `wall` outside the inner area, floor slab of thickness `wall` below.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Bin {
    pub inner: [f64; 2],
    pub height: f64,
    pub wall: f64,
}

impl Default for Bin {
    fn default() -> Self {
        Bin {
            inner: [0.32, 0.24],
            height: 0.12,
            wall: 0.01,
        }
    }
}

impl Bin {
    /// The bin as boxes (centre, half extents), world frame: floor, then the four walls.
    pub fn boxes(&self) -> Vec<(V3, V3)> {
        let (hx, hy, w, h) = (self.inner[0] / 2.0, self.inner[1] / 2.0, self.wall, self.height);
        vec![
            (V3::new(0.0, 0.0, -w / 2.0), V3::new(hx + w, hy + w, w / 2.0)),
            (V3::new(hx + w / 2.0, 0.0, h / 2.0), V3::new(w / 2.0, hy + w, h / 2.0)),
            (V3::new(-hx - w / 2.0, 0.0, h / 2.0), V3::new(w / 2.0, hy + w, h / 2.0)),
            (V3::new(0.0, hy + w / 2.0, h / 2.0), V3::new(hx, w / 2.0, h / 2.0)),
            (V3::new(0.0, -hy - w / 2.0, h / 2.0), V3::new(hx, w / 2.0, h / 2.0)),
        ]
    }

    /// Signed distance (m) from a world point to the bin's solid parts (negative inside a wall
    /// or the floor).
    pub fn sdf(&self, p: &V3) -> f64 {
        self.boxes()
            .iter()
            .map(|(c, h)| box_sdf(&(p - c), h))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Signed distance to an axis-aligned box with half extents `h` centred at the origin.
pub fn box_sdf(p: &V3, h: &V3) -> f64 {
    let q = p.abs() - h;
    let outside = q.sup(&V3::zeros()).norm();
    outside + q.max().min(0.0)
}

/// Pinhole camera (see the module docs for the conventions).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    pub width: u32,
    pub height: u32,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    /// Optical centre in the world (m).
    pub position: [f64; 3],
    /// Camera-to-world rotation, row-major.
    pub rotation: [[f64; 3]; 3],
}

impl Default for Camera {
    /// Top-down at 0.8 m above the bin floor, 320 × 240 pixels, 600 px focal length
    /// (0.43 m × 0.32 m field of view at the floor).
    fn default() -> Self {
        Camera {
            width: 320,
            height: 240,
            fx: 600.0,
            fy: 600.0,
            cx: 160.0,
            cy: 120.0,
            position: [0.0, 0.0, 0.8],
            rotation: [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]],
        }
    }
}

impl Camera {
    /// Camera-to-world rotation.
    pub fn r_wc(&self) -> M3 {
        crate::math::from_rows(&self.rotation)
    }
    pub fn origin(&self) -> V3 {
        V3::from(self.position)
    }
    /// Unit world direction of the ray through the centre of pixel (u, v), and the
    /// camera-frame z of a unit step along it (depth = distance × that factor).
    pub fn ray(&self, u: u32, v: u32) -> (V3, f64) {
        let d = V3::new(
            (u as f64 + 0.5 - self.cx) / self.fx,
            (v as f64 + 0.5 - self.cy) / self.fy,
            1.0,
        );
        let n = d.norm();
        (self.r_wc() * d / n, 1.0 / n)
    }
    /// Camera-frame point of pixel (u, v) at depth z (m).
    pub fn backproject(&self, u: f64, v: f64, z: f64) -> V3 {
        V3::new((u + 0.5 - self.cx) / self.fx * z, (v + 0.5 - self.cy) / self.fy * z, z)
    }
    fn check(&self) -> Result<()> {
        let r = self.r_wc();
        let ok = self.width > 0
            && self.height > 0
            && self.width <= 4096
            && self.height <= 4096
            && [self.fx, self.fy, self.cx, self.cy].iter().all(|x| x.is_finite())
            && self.fx > 0.0
            && self.fy > 0.0
            && self.position.iter().all(|x| x.is_finite())
            && crate::math::is_rotation(&r);
        if ok {
            Ok(())
        } else {
            Err(Error::Scene(
                "camera needs positive size (≤ 4096), positive focal lengths and a rotation matrix".into(),
            ))
        }
    }
}

/// A rigid pose, object frame → world frame.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenePose {
    /// t (m).
    pub translation: [f64; 3],
    /// R, row-major.
    pub rotation: [[f64; 3]; 3],
}

impl ScenePose {
    pub fn new(r: &M3, t: &V3) -> ScenePose {
        ScenePose {
            translation: [t.x, t.y, t.z],
            rotation: crate::math::to_rows(r),
        }
    }
    pub fn r(&self) -> M3 {
        crate::math::from_rows(&self.rotation)
    }
    pub fn t(&self) -> V3 {
        V3::from(self.translation)
    }
    /// World point of an object-frame point.
    pub fn apply(&self, p: &V3) -> V3 {
        self.r() * p + self.t()
    }
    /// Object-frame point of a world point.
    pub fn inverse_apply(&self, p: &V3) -> V3 {
        self.r().transpose() * (p - self.t())
    }
}

/// One object of a scene.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(from = "RawSceneObject")]
pub struct SceneObject {
    /// Instance id, ≥ 1 (the value of its pixels in `instances.png`).
    pub id: u16,
    /// Display name (the object file's stem unless given); `--target` resolves against it.
    pub name: String,
    /// Object file or part folder, relative to the scene folder or absolute.
    pub path: String,
    #[serde(flatten)]
    pub pose: ScenePose,
}

/// [`SceneObject`] as read: the pose's fields beside the others, unknown keys rejected
/// (serde cannot reject them through `flatten`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSceneObject {
    id: u16,
    name: String,
    path: String,
    translation: [f64; 3],
    rotation: [[f64; 3]; 3],
}

impl From<RawSceneObject> for SceneObject {
    fn from(r: RawSceneObject) -> Self {
        SceneObject {
            id: r.id,
            name: r.name,
            path: r.path,
            pose: ScenePose {
                translation: r.translation,
                rotation: r.rotation,
            },
        }
    }
}

/// File names of the rendered images, relative to the scene folder.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneImages {
    /// 16-bit grey PNG, camera-frame depth in millimetres, 0 = no return.
    pub depth: String,
    /// 16-bit grey PNG, instance id per pixel, 0 = background (bin, floor, nothing).
    pub instances: String,
    /// Folder of amodal masks `<id>.png` (8-bit, 255 = the object's full silhouette).
    pub amodal: String,
}

impl Default for SceneImages {
    fn default() -> Self {
        SceneImages {
            depth: "depth.png".into(),
            instances: "instances.png".into(),
            amodal: "amodal".into(),
        }
    }
}

/// `scene.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub schema: String,
    #[serde(default)]
    pub bin: Bin,
    #[serde(default)]
    pub camera: Camera,
    pub objects: Vec<SceneObject>,
    #[serde(default)]
    pub images: SceneImages,
}

impl Scene {
    /// Read and check `DIR/scene.json` (or a path to the file itself).
    pub fn read(path: &Path) -> Result<(Scene, PathBuf)> {
        let file = if path.is_dir() {
            path.join("scene.json")
        } else {
            path.to_path_buf()
        };
        let dir = file.parent().unwrap_or(Path::new(".")).to_path_buf();
        let text = std::fs::read_to_string(&file).map_err(|e| Error::io(&file, e))?;
        let scene: Scene =
            serde_json::from_str(&text).map_err(|e| Error::malformed("scene file", &file, e.to_string()))?;
        if scene.schema != SCENE_SCHEMA {
            return Err(Error::malformed(
                "scene file",
                &file,
                format!("schema '{}', expected '{SCENE_SCHEMA}'", scene.schema),
            ));
        }
        scene
            .check()
            .map_err(|e| Error::malformed("scene file", &file, e.to_string()))?;
        Ok((scene, dir))
    }

    /// Consistency checks: ids unique and ≥ 1, finite rigid poses, sane bin and camera.
    pub fn check(&self) -> Result<()> {
        self.camera.check()?;
        let b = &self.bin;
        if !(b.inner.iter().all(|x| x.is_finite() && *x > 0.0) && b.height > 0.0 && b.wall > 0.0) {
            return Err(Error::Scene("bin sizes must be positive".into()));
        }
        let mut seen = std::collections::BTreeSet::new();
        for o in &self.objects {
            if o.id == 0 || !seen.insert(o.id) {
                return Err(Error::Scene(format!("object id {} is 0 or repeated", o.id)));
            }
            let finite = o.pose.translation.iter().all(|x| x.is_finite());
            if !finite || !crate::math::is_rotation(&o.pose.r()) {
                return Err(Error::Scene(format!(
                    "object {} ('{}'): pose must be finite with a rotation matrix",
                    o.id, o.name
                )));
            }
        }
        Ok(())
    }

    pub fn object(&self, id: u16) -> Option<&SceneObject> {
        self.objects.iter().find(|o| o.id == id)
    }

    /// Resolve `--target`: an id, or a name. Names match case-insensitively after dropping
    /// a leading article ("the", "a", "an") and treating `_`/`-` as spaces: an exact name
    /// match wins, else every object whose name contains all the words (also without their
    /// YCB number prefix). No match or several matches are errors listing the candidates.
    pub fn resolve_target(&self, query: &str) -> Result<u16> {
        let q = query.trim();
        if let Ok(id) = q.parse::<u16>() {
            return match self.object(id) {
                Some(_) => Ok(id),
                None => Err(Error::Scene(format!(
                    "no object with id {id}; the scene has: {}",
                    self.listing(self.objects.iter())
                ))),
            };
        }
        let norm = |s: &str| s.to_lowercase().replace(['_', '-'], " ");
        let mut words: Vec<String> = norm(q).split_whitespace().map(String::from).collect();
        if words.first().is_some_and(|w| ["the", "a", "an"].contains(&w.as_str())) {
            words.remove(0);
        }
        if words.is_empty() {
            return Err(Error::Scene("empty --target".into()));
        }
        let joined = words.join(" ");
        let exact: Vec<&SceneObject> = self.objects.iter().filter(|o| norm(&o.name) == joined).collect();
        let hits: Vec<&SceneObject> = if exact.is_empty() {
            self.objects
                .iter()
                .filter(|o| {
                    let name = norm(&o.name);
                    let toks: Vec<&str> = name.split_whitespace().collect();
                    words.iter().all(|w| {
                        toks.iter()
                            .any(|t| t == w || t.trim_end_matches('s') == w.trim_end_matches('s'))
                    })
                })
                .collect()
        } else {
            exact
        };
        match hits.len() {
            1 => Ok(hits[0].id),
            0 => Err(Error::Scene(format!(
                "no object matches '{q}'; the scene has: {}",
                self.listing(self.objects.iter())
            ))),
            _ => Err(Error::Scene(format!(
                "'{q}' is ambiguous; candidates: {} (give an id)",
                self.listing(hits.into_iter())
            ))),
        }
    }

    fn listing<'a>(&self, it: impl Iterator<Item = &'a SceneObject>) -> String {
        it.map(|o| format!("{} ({})", o.id, o.name))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Absolute path of an object file.
    pub fn object_path(&self, dir: &Path, o: &SceneObject) -> PathBuf {
        let p = Path::new(&o.path);
        if p.is_absolute() { p.to_path_buf() } else { dir.join(p) }
    }
}

/// Relative path from folder `from` to `to` (both made absolute); falls back to `to`.
pub fn relative_path(from: &Path, to: &Path) -> String {
    let (Ok(a), Ok(b)) = (from.canonicalize(), to.canonicalize()) else {
        return to.display().to_string();
    };
    let ac: Vec<_> = a.components().collect();
    let bc: Vec<_> = b.components().collect();
    let common = ac.iter().zip(&bc).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..ac.len() {
        out.push("..");
    }
    for c in &bc[common..] {
        out.push(c);
    }
    out.display().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(names: &[&str]) -> Scene {
        Scene {
            schema: SCENE_SCHEMA.into(),
            bin: Bin::default(),
            camera: Camera::default(),
            objects: names
                .iter()
                .enumerate()
                .map(|(i, n)| SceneObject {
                    id: i as u16 + 1,
                    name: n.to_string(),
                    path: format!("{n}.stl"),
                    pose: ScenePose::new(&M3::identity(), &V3::zeros()),
                })
                .collect(),
            images: SceneImages::default(),
        }
    }

    #[test]
    fn targets_resolve_by_id_name_and_words() {
        let s = scene(&["025_mug", "mug_04", "048_hammer", "004_sugar_box"]);
        assert_eq!(s.resolve_target("3").unwrap(), 3);
        assert_eq!(s.resolve_target("the hammer").unwrap(), 3);
        assert_eq!(s.resolve_target("sugar box").unwrap(), 4);
        assert_eq!(s.resolve_target("mug_04").unwrap(), 2);
        let e = s.resolve_target("the mug").unwrap_err().to_string();
        assert!(
            e.contains("ambiguous") && e.contains("1 (025_mug)") && e.contains("2 (mug_04)"),
            "{e}"
        );
        let e = s.resolve_target("banana").unwrap_err().to_string();
        assert!(e.contains("no object matches") && e.contains("048_hammer"), "{e}");
        assert!(s.resolve_target("9").is_err());
    }

    #[test]
    fn camera_ray_hits_the_principal_point_straight_down() {
        let c = Camera::default();
        let (d, k) = c.ray(160, 120);
        assert!((d - V3::new(0.0, 0.0, -1.0)).norm() < 0.01);
        assert!(k > 0.99);
        // a pixel to the right of centre looks toward +x, one below toward −y
        assert!(c.ray(300, 120).0.x > 0.0 && c.ray(160, 230).0.y < 0.0);
    }

    #[test]
    fn bin_sdf_is_negative_in_walls_and_positive_inside() {
        let b = Bin::default();
        assert!(b.sdf(&V3::new(0.0, 0.0, 0.05)) > 0.0);
        assert!(b.sdf(&V3::new(0.165, 0.0, 0.05)) < 0.0);
        assert!(b.sdf(&V3::new(0.0, 0.0, -0.005)) < 0.0);
        assert!((b.sdf(&V3::new(0.0, 0.0, 0.03)) - 0.03).abs() < 1e-12);
    }
}
