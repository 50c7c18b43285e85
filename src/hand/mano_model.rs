//! The real MANO model from the user's own file, and the grasping hand derived from it.
//!
//! ## Files
//! [`ManoModel::load`] reads `MANO_RIGHT.pkl` / `MANO_LEFT.pkl` as smplx's cleaning tool
//! (`tools/clean_ch.py`) writes them (chumpy-free: numpy arrays, `J_regressor` a scipy csc
//! matrix; any pickle protocol, read by [`super::pickle`], nothing executed) or an `.npz` with
//! the same arrays. Arrays used: `v_template` (V, 3), `shapedirs` (V, 3, B), `posedirs`
//! (V, 3, 9·15), `J_regressor` (16, V), `weights` (V, 16), `kintree_table` (2, 16), `f` (F, 3),
//! `hands_components` (K, 45), `hands_mean` (45). Other entries are ignored. MANO is
//! licensed: nothing of it is in this repository; the tests use synthetic files in its layout
//! (`scripts/synthetic_mano.py`).
//!
//! ## Linear blend skinning ([`ManoModel::forward`])
//! The convention of smplx's MANO layer, metres and radians, MANO's canonical frame:
//! - full pose `θ = [global_orient (3), hand_pose (45)]`, per joint an axis-angle vector;
//!   `hand_pose = c · hands_components[..K]` with PCA coefficients `c` (`use_pca`), plus
//!   `hands_mean` unless `flat_hand_mean`;
//! - `v_shaped = v_template + shapedirs · β`, rest joints `J = J_regressor · v_shaped`;
//! - `v_posed = v_shaped + posedirs · vec(R₁ − I, …, R₁₅ − I)` (row-major 3 × 3 blocks),
//!   `R_j = exp([θ_j]ₓ)`;
//! - world transforms along the tree: `G₀ = (R₀, J₀)`, `G_j = G_parent · (R_j, J_j − J_parent)`;
//! - vertex `v_i = Σ_j w_ij G_j (v_posed,i − J_j) + transl`, joint `j` at `G_j.t + transl`.
//!
//! ## The grasping hand ([`HandModel::from_mano`])
//! MANO's joint order is our open hand's (wrist, index1–3, middle1–3, pinky1–3, ring1–3,
//! thumb1–3) and both use MANO's canonical frame with identity rest rotations, so the
//! derived hand has MANO's rest skeleton `J(β)` as its joint origins and its kinematics equal
//! MANO's skeleton exactly: the exported `mano` parameters mean this hand. Geometry comes
//! from the mesh and its skinning weights: each finger joint gets a capsule along its bone
//! (to the child joint; for the last phalanx to the farthest vertex it moves) with the median
//! distance of the vertices it moves most as radius; the palm is the box of the vertices
//! the wrist moves most (5th–95th percentiles per axis). The DoFs (names, limits, open
//! angles) are the open hand's, their axes carried over by the rotation between the two
//! hands' bone frames (bone direction, palm normal); for a left hand that map is a
//! reflection and axes are carried as pseudovectors (`a' = −M a`), so positive flexion
//! still curls toward the palm. Contact candidates and collision spheres then follow the
//! open hand's documented rules on these shapes.
use super::model::{DEFAULT_HAND_JSON, HandModel, MIN_LINK_RADIUS};
use super::npy::NdArray;
use super::pickle::Value;
use crate::error::{Error, Result};
use crate::math::{M3, V3, exp_so3};
use std::path::Path;

/// Joints of MANO's skeleton.
pub const MANO_JOINTS: usize = 16;
/// Pose-corrective features: `9 · 15`.
pub const MANO_POSE_FEATURES: usize = 9 * (MANO_JOINTS - 1);

/// Which hand a MANO file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    Right,
    Left,
}

/// A MANO model's arrays (see the module docs), validated.
#[derive(Debug, Clone)]
pub struct ManoModel {
    /// Right or left: from the file name (`…LEFT…` / `…RIGHT…`), else from the geometry
    /// (the thumb's base lies on the palm side of the wrist–index–pinky plane).
    pub side: Side,
    /// Rest vertices (m), V of them.
    pub v_template: Vec<V3>,
    /// Triangles (vertex indices).
    pub faces: Vec<[u32; 3]>,
    /// Shape directions, `[v][axis][k]`, `n_betas` per vertex axis.
    pub shapedirs: Vec<f64>,
    pub n_betas: usize,
    /// Pose correctives, `[v][axis][k]`, [`MANO_POSE_FEATURES`] per vertex axis.
    pub posedirs: Vec<f64>,
    /// Joint regressor, dense, `[joint][v]`.
    pub j_regressor: Vec<f64>,
    /// Skinning weights, `[v][joint]`.
    pub weights: Vec<f64>,
    /// Parent of each joint (`None` for the wrist); parents come before children.
    pub parents: Vec<Option<usize>>,
    /// PCA pose basis, `[component][45]`.
    pub hands_components: Vec<f64>,
    pub n_components: usize,
    /// Mean hand pose (45), added unless `flat_hand_mean`.
    pub hands_mean: Vec<f64>,
}

/// How a MANO pose is given.
#[derive(Debug, Clone, PartialEq)]
pub struct ManoInput {
    /// Shape coefficients (up to the file's count; missing ones are 0).
    pub betas: Vec<f64>,
    /// Wrist axis-angle (rad).
    pub global_orient: [f64; 3],
    /// 45 axis-angle values, or PCA coefficients when `use_pca`.
    pub hand_pose: Vec<f64>,
    pub use_pca: bool,
    /// `false`: `hands_mean` is added to the hand pose (smplx's default).
    pub flat_hand_mean: bool,
    /// Translation (m).
    pub transl: [f64; 3],
}

/// Posed MANO: the 16 joints and the vertices (m).
#[derive(Debug, Clone)]
pub struct ManoOutput {
    pub joints: Vec<V3>,
    pub vertices: Vec<V3>,
}

/// Offset of vertex `i` by blend directions `dirs` (`[v][axis][k]`, `n` per vertex axis)
/// weighted by `coeffs` (the first `coeffs.len()` of them).
fn blend(dirs: &[f64], n: usize, i: usize, coeffs: &[f64]) -> V3 {
    V3::from_fn(|c, _| {
        let row = &dirs[(i * 3 + c) * n..(i * 3 + c + 1) * n];
        row.iter().zip(coeffs).map(|(a, b)| a * b).sum::<f64>()
    })
}

fn bad(path: &Path, m: impl Into<String>) -> Error {
    Error::malformed("MANO model", path, m)
}

impl ManoModel {
    /// Read a MANO `.pkl` or `.npz` (see the module docs). Errors name the file and the array.
    pub fn load(path: &Path) -> Result<ManoModel> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let is_npz = bytes.starts_with(b"PK");
        let arrays: Vec<(String, NdArray)> = if is_npz {
            super::npy::parse_npz(&bytes).map_err(|m| bad(path, m))?
        } else {
            let v = super::pickle::load(&bytes).map_err(|e| bad(path, e.0))?;
            let Value::Dict(d) = &v else {
                return Err(bad(path, "the pickle is not a dict of arrays"));
            };
            let mut out = Vec::new();
            for (k, x) in d {
                let k = match k {
                    Value::Str(s) => s.clone(),
                    Value::Bytes(b) => String::from_utf8_lossy(b).into_owned(),
                    _ => continue,
                };
                match x.to_array() {
                    Some(a) => out.push((k.clone(), a.map_err(|e| bad(path, format!("'{k}': {}", e.0)))?)),
                    None if matches!(x, Value::Object { module, .. } if module.starts_with("chumpy")) => {
                        return Err(bad(
                            path,
                            format!("'{k}' is a chumpy object: clean the file with smplx's tools/clean_ch.py"),
                        ));
                    }
                    None => {}
                }
            }
            out
        };
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        let side = if name.contains("left") {
            Some(Side::Left)
        } else if name.contains("right") {
            Some(Side::Right)
        } else {
            None
        };
        Self::from_arrays(&arrays, side).map_err(|m| bad(path, m))
    }

    /// Build from named arrays; `side` `None`: decided from the geometry.
    pub fn from_arrays(arrays: &[(String, NdArray)], side: Option<Side>) -> std::result::Result<ManoModel, String> {
        let get = |k: &str| -> std::result::Result<&NdArray, String> {
            arrays
                .iter()
                .find(|(n, _)| n == k)
                .map(|(_, a)| a)
                .ok_or(format!("no array '{k}'"))
        };
        let shape = |k: &str, a: &NdArray, want: &[Option<usize>]| -> std::result::Result<(), String> {
            let ok = a.shape.len() == want.len() && a.shape.iter().zip(want).all(|(&s, w)| w.is_none_or(|w| w == s));
            if ok {
                Ok(())
            } else {
                Err(format!(
                    "'{k}' has shape {:?}, expected {:?} (None: any)",
                    a.shape, want
                ))
            }
        };
        let vt = get("v_template")?;
        shape("v_template", vt, &[None, Some(3)])?;
        let nv = vt.shape[0];
        if nv == 0 {
            return Err("'v_template' has no vertices".into());
        }
        let w = get("weights")?;
        shape("weights", w, &[Some(nv), Some(MANO_JOINTS)])?;
        let jr = get("J_regressor")?;
        shape("J_regressor", jr, &[Some(MANO_JOINTS), Some(nv)])?;
        let sd = get("shapedirs")?;
        shape("shapedirs", sd, &[Some(nv), Some(3), None])?;
        let pd = get("posedirs")?;
        shape("posedirs", pd, &[Some(nv), Some(3), Some(MANO_POSE_FEATURES)])?;
        let kt = get("kintree_table")?;
        shape("kintree_table", kt, &[Some(2), Some(MANO_JOINTS)])?;
        let f = get("f")?;
        shape("f", f, &[None, Some(3)])?;
        let hc = get("hands_components")?;
        shape("hands_components", hc, &[None, Some(45)])?;
        let hm = get("hands_mean")?;
        shape("hands_mean", hm, &[Some(45)])?;
        for (k, a) in [
            ("v_template", vt),
            ("weights", w),
            ("J_regressor", jr),
            ("shapedirs", sd),
            ("posedirs", pd),
        ] {
            if a.data.iter().any(|x| !x.is_finite()) {
                return Err(format!("'{k}' holds a non-finite number"));
            }
        }
        let mut parents = Vec::with_capacity(MANO_JOINTS);
        for j in 0..MANO_JOINTS {
            let id = kt.data[MANO_JOINTS + j];
            if id != j as f64 {
                return Err(format!(
                    "kintree_table: joint {j} is listed as {id} (expected 0..16 in order)"
                ));
            }
            let p = kt.data[j];
            if j == 0 {
                parents.push(None);
            } else if p >= 0.0 && p < j as f64 && p.fract() == 0.0 {
                parents.push(Some(p as usize));
            } else {
                return Err(format!(
                    "kintree_table: joint {j} has parent {p} (a parent must come before it)"
                ));
            }
        }
        let faces = f
            .data
            .chunks_exact(3)
            .map(|t| {
                let ok = t.iter().all(|&x| x >= 0.0 && x < nv as f64 && x.fract() == 0.0);
                ok.then(|| [t[0] as u32, t[1] as u32, t[2] as u32])
                    .ok_or_else(|| format!("'f' holds a vertex index outside 0..{nv}"))
            })
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let mut m = ManoModel {
            side: Side::Right,
            v_template: vt.data.chunks_exact(3).map(|c| V3::new(c[0], c[1], c[2])).collect(),
            faces,
            shapedirs: sd.data.clone(),
            n_betas: sd.shape[2],
            posedirs: pd.data.clone(),
            j_regressor: jr.data.clone(),
            weights: w.data.clone(),
            parents,
            hands_components: hc.data.clone(),
            n_components: hc.shape[0],
            hands_mean: hm.data.clone(),
        };
        m.side = match side {
            Some(s) => s,
            None => {
                let j = m.rest_joints(&m.v_template);
                let n = (j[1] - j[0]).cross(&(j[7] - j[0]));
                if (j[13] - j[0]).dot(&n) >= 0.0 {
                    Side::Right
                } else {
                    Side::Left
                }
            }
        };
        Ok(m)
    }

    /// Vertex count.
    pub fn n_vertices(&self) -> usize {
        self.v_template.len()
    }

    /// `v_template + shapedirs · β` (β beyond the file's count is an error).
    pub fn shaped(&self, betas: &[f64]) -> Result<Vec<V3>> {
        if betas.len() > self.n_betas {
            return Err(Error::Hand(format!(
                "{} betas given, the MANO file has {}",
                betas.len(),
                self.n_betas
            )));
        }
        Ok(self
            .v_template
            .iter()
            .enumerate()
            .map(|(i, v)| v + blend(&self.shapedirs, self.n_betas, i, betas))
            .collect())
    }

    /// Rest joints `J = J_regressor · v`.
    pub fn rest_joints(&self, v: &[V3]) -> Vec<V3> {
        let nv = self.n_vertices();
        (0..MANO_JOINTS)
            .map(|j| {
                let row = &self.j_regressor[j * nv..(j + 1) * nv];
                row.iter().zip(v).fold(V3::zeros(), |a, (w, p)| a + p * *w)
            })
            .collect()
    }

    /// The 45 hand-pose axis-angle values that an input means (PCA and mean resolved).
    pub fn full_hand_pose(&self, input: &ManoInput) -> Result<Vec<f64>> {
        let mut hp = if input.use_pca {
            if input.hand_pose.len() > self.n_components {
                return Err(Error::Hand(format!(
                    "{} PCA coefficients given, the MANO file has {} components",
                    input.hand_pose.len(),
                    self.n_components
                )));
            }
            let mut hp = vec![0.0; 45];
            for (k, c) in input.hand_pose.iter().enumerate() {
                for (i, h) in hp.iter_mut().enumerate() {
                    *h += c * self.hands_components[k * 45 + i];
                }
            }
            hp
        } else {
            if input.hand_pose.len() != 45 {
                return Err(Error::Hand(format!(
                    "hand_pose has {} values, not 45",
                    input.hand_pose.len()
                )));
            }
            input.hand_pose.clone()
        };
        if !input.flat_hand_mean {
            hp.iter_mut().zip(&self.hands_mean).for_each(|(h, m)| *h += m);
        }
        Ok(hp)
    }

    /// Pose MANO (see the module docs for the formulas).
    pub fn forward(&self, input: &ManoInput) -> Result<ManoOutput> {
        let hp = self.full_hand_pose(input)?;
        let go = V3::from(input.global_orient);
        let rots: Vec<M3> = std::iter::once(exp_so3(&go))
            .chain(hp.chunks_exact(3).map(|w| exp_so3(&V3::new(w[0], w[1], w[2]))))
            .collect();
        Ok(self.pose_with(&self.shaped(&input.betas)?, &rots, V3::from(input.transl)))
    }

    /// Skin shaped vertices `v_shaped` with per-joint local rotations `rots` (16) and a
    /// translation.
    pub fn pose_with(&self, v_shaped: &[V3], rots: &[M3], transl: V3) -> ManoOutput {
        let j = self.rest_joints(v_shaped);
        let mut pf = [0.0; MANO_POSE_FEATURES];
        for (k, r) in rots[1..MANO_JOINTS].iter().enumerate() {
            for a in 0..3 {
                for b in 0..3 {
                    pf[k * 9 + a * 3 + b] = r[(a, b)] - if a == b { 1.0 } else { 0.0 };
                }
            }
        }
        let mut g_rot = Vec::with_capacity(MANO_JOINTS);
        let mut g_pos: Vec<V3> = Vec::with_capacity(MANO_JOINTS);
        for (k, p) in self.parents.iter().enumerate() {
            match *p {
                None => {
                    g_rot.push(rots[0]);
                    g_pos.push(j[0]);
                }
                Some(p) => {
                    let rp: M3 = g_rot[p];
                    g_pos.push(g_pos[p] + rp * (j[k] - j[p]));
                    g_rot.push(rp * rots[k]);
                }
            }
        }
        let vertices = v_shaped
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let vp = v + blend(&self.posedirs, MANO_POSE_FEATURES, i, &pf);
                let w = &self.weights[i * MANO_JOINTS..(i + 1) * MANO_JOINTS];
                let mut rot = M3::zeros();
                let mut t = V3::zeros();
                for (k, &wk) in w.iter().enumerate() {
                    rot += g_rot[k] * wk;
                    t += (g_pos[k] - g_rot[k] * j[k]) * wk;
                }
                rot * vp + t + transl
            })
            .collect();
        ManoOutput {
            joints: g_pos.iter().map(|p| p + transl).collect(),
            vertices,
        }
    }
}

/// A MANO hand in use: the model and its shape, kept on the [`HandModel`] made from it.
#[derive(Debug, Clone)]
pub struct ManoHand {
    pub model: ManoModel,
    /// The shape used (padded with zeros to the file's count).
    pub betas: Vec<f64>,
    /// Shaped rest vertices (m).
    pub v_shaped: Vec<V3>,
    /// Rest joints `J(β)` (m).
    pub rest_joints: Vec<V3>,
}

fn percentile(mut x: Vec<f64>, q: f64) -> f64 {
    x.sort_by(f64::total_cmp);
    let i = ((x.len() - 1) as f64 * q).round() as usize;
    x[i]
}

/// Orthonormal bone frame `[b, p, s · b × p]` (columns): bone direction, the palm normal made
/// orthogonal to it, and their cross product (negated for a mirrored hand).
fn bone_frame(bone: V3, palm: V3, s: f64) -> M3 {
    let b = bone.normalize();
    let p = (palm - b * b.dot(&palm)).normalize();
    M3::from_columns(&[b, p, b.cross(&p) * s])
}

impl HandModel {
    /// The grasping hand of a MANO model with shape `betas` (see the module docs). Its name
    /// is `mano-<side>-<file stem>`, plus `-b<hash>` of the betas when they are not all 0.
    pub fn from_mano(model: ManoModel, betas: &[f64], stem: &str) -> Result<HandModel> {
        let v = model.shaped(betas)?;
        let j = model.rest_joints(&v);
        let open = HandModel::default_hand();
        let mut raw: serde_json::Value =
            serde_json::from_str(DEFAULT_HAND_JSON).map_err(|e| Error::Hand(e.to_string()))?;
        // children and the vertices each joint moves most
        let nj = MANO_JOINTS;
        let child = |k: usize| (0..nj).find(|&c| model.parents[c] == Some(k));
        let mut owned: Vec<Vec<usize>> = vec![Vec::new(); nj];
        for i in 0..v.len() {
            let w = &model.weights[i * nj..(i + 1) * nj];
            let k = (0..nj).max_by(|&a, &b| w[a].total_cmp(&w[b])).unwrap_or(0);
            owned[k].push(i);
        }
        if let Some(k) = (0..nj).find(|&k| owned[k].is_empty()) {
            return Err(Error::Hand(format!(
                "MANO joint {k} moves no vertex most: no geometry to fit"
            )));
        }
        // palm normal (toward the palm) of both hands
        let palm_of = |p: &[V3]| -> V3 { (p[1] - p[0]).cross(&(p[7] - p[0])).normalize() };
        let open_fk = open.fk(&super::HandPose {
            translation: V3::zeros(),
            rotation: M3::identity(),
            joints: vec![0.0; open.ndof()],
        });
        let n_open = palm_of(&open_fk.pos);
        let s = if model.side == Side::Right { 1.0 } else { -1.0 };
        let n_mano = palm_of(&j) * s;
        let bone_of = |p: &[V3], k: usize| -> V3 {
            match child(k) {
                Some(c) => p[c] - p[k],
                None => p[k] - p[model.parents[k].unwrap_or(0)],
            }
        };
        // the map of each joint's frame: M_k = F_mano F_open^T (a reflection for a left hand)
        let maps: Vec<M3> = (0..nj)
            .map(|k| {
                if k == 0 {
                    let fo = bone_frame(open_fk.pos[4], n_open, 1.0);
                    let fm = bone_frame(j[4] - j[0], n_mano, s);
                    fm * fo.transpose()
                } else {
                    let fo = bone_frame(bone_of(&open_fk.pos, k), n_open, 1.0);
                    let fm = bone_frame(bone_of(&j, k), n_mano, s);
                    fm * fo.transpose()
                }
            })
            .collect();
        let arr = |x: V3| serde_json::json!([x.x, x.y, x.z]);
        // the shape is part of the name, so a grasps file made with other betas is refused
        let shape_tag = if betas.iter().any(|b| *b != 0.0) {
            let h = betas.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
                b.to_bits()
                    .to_le_bytes()
                    .iter()
                    .fold(h, |h, &x| (h ^ x as u64).wrapping_mul(0x100_0000_01b3))
            });
            format!("-b{:08x}", h as u32)
        } else {
            String::new()
        };
        raw["name"] = format!("mano-{}-{stem}{shape_tag}", if s > 0.0 { "right" } else { "left" }).into();
        raw["side"] = (if s > 0.0 { "right" } else { "left" }).into();
        raw["licence"] = "derived at run time from the user's MANO file (not distributed)".into();
        let joints = raw["joints"]
            .as_array_mut()
            .ok_or(Error::Hand("open hand has no joints".into()))?;
        if joints.len() != nj {
            return Err(Error::Hand("the open hand's tree is not MANO's".into()));
        }
        for (k, rj) in joints.iter_mut().enumerate() {
            let origin = match model.parents[k] {
                None => V3::zeros(),
                Some(p) => j[k] - j[p],
            };
            rj["origin"] = arr(origin);
            for d in rj["dofs"].as_array_mut().into_iter().flatten() {
                let a = &d["axis"];
                let a = V3::new(
                    a[0].as_f64().unwrap_or(0.0),
                    a[1].as_f64().unwrap_or(0.0),
                    a[2].as_f64().unwrap_or(0.0),
                );
                d["axis"] = arr(maps[k] * a * s);
            }
        }
        let links = raw["links"]
            .as_array_mut()
            .ok_or(Error::Hand("open hand has no links".into()))?;
        for (li, rl) in links.iter_mut().enumerate() {
            let k = open.links[li].joint;
            let pal = maps[k] * open.links[li].palmar;
            let pts: Vec<V3> = owned[k].iter().map(|&i| v[i] - j[k]).collect();
            if k == 0 {
                // axis-aligned box of the palm vertices, the palmar axis snapped to the nearest
                // canonical axis (MANO's palm faces −y)
                let lo = V3::from_fn(|a, _| percentile(pts.iter().map(|p| p[a]).collect(), 0.05));
                let hi = V3::from_fn(|a, _| percentile(pts.iter().map(|p| p[a]).collect(), 0.95));
                let half = (hi - lo) * 0.5;
                let r = (half.min() * 0.6).clamp(MIN_LINK_RADIUS, 0.01);
                let ax = pal.iamax();
                let mut palmar = V3::zeros();
                palmar[ax] = pal[ax].signum();
                rl["shape"] = serde_json::json!({"rounded_box": {
                    "center": arr((lo + hi) * 0.5),
                    "half_extents": arr(half.map(|h| (h - r).max(0.0))),
                    "radius": r}});
                rl["palmar"] = arr(palmar);
            } else {
                let bone = bone_of(&j, k);
                let dir = bone.normalize();
                // distance of each owned vertex to the bone's line, and its reach along it
                let radius = percentile(pts.iter().map(|p| (p - dir * p.dot(&dir)).norm()).collect(), 0.5)
                    .clamp(MIN_LINK_RADIUS, 0.03);
                let (len, tip) = match child(k) {
                    Some(_) => (bone.norm(), None),
                    None => {
                        let reach = percentile(pts.iter().map(|p| p.dot(&dir)).collect(), 0.98);
                        (reach.max(radius * 1.5) - radius, Some(dir * reach.max(radius * 1.5)))
                    }
                };
                rl["shape"] = serde_json::json!({"capsule": {"a": [0, 0, 0], "b": arr(dir * len), "radius": radius}});
                rl["palmar"] = arr(pal);
                rl["tip"] = match tip {
                    Some(t) => arr(t),
                    None => serde_json::Value::Null,
                };
            }
        }
        let mut hand = HandModel::from_json_str(&raw.to_string())?;
        let mut b = betas.to_vec();
        b.resize(model.n_betas, 0.0);
        hand.mano = Some(std::sync::Arc::new(ManoHand {
            v_shaped: v,
            rest_joints: j,
            betas: b,
            model,
        }));
        Ok(hand)
    }

    /// The MANO hand from a file (`.pkl` / `.npz`) with shape `betas`.
    pub fn load_mano(path: &Path, betas: &[f64]) -> Result<HandModel> {
        let model = ManoModel::load(path)?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Self::from_mano(model, betas, &stem).map_err(|e| match e {
            Error::Hand(m) => bad(path, m),
            other => other,
        })
    }
}

impl HandModel {
    /// The skinned MANO mesh of a pose, for a hand made from a MANO file (`None` otherwise):
    /// each joint's local rotation is the product of its DoF rotations, as in
    /// [`HandModel::mano_params`], so this is smplx's mesh for the exported parameters.
    pub fn mano_mesh(&self, pose: &super::HandPose) -> Option<super::mesh::TriMeshData> {
        let m = self.mano.as_ref()?;
        let mut rots = Vec::with_capacity(MANO_JOINTS);
        rots.push(pose.rotation);
        for j in 1..MANO_JOINTS {
            rots.push(self.joint_local_rotation(j, &pose.joints));
        }
        let out = m
            .model
            .pose_with(&m.v_shaped, &rots, pose.translation - m.rest_joints[0]);
        Some(super::mesh::TriMeshData {
            vertices: out.vertices,
            faces: m.model.faces.clone(),
        })
    }
}
