//! The dataset format: safetensors files (one per dataset unit) plus JSON manifests.
//!
//! ## safetensors
//! The format of Hugging Face's `safetensors` (readable in Python with `safetensors.numpy.load_file`,
//! or with a few lines of plain Python: an 8-byte little-endian header length, a JSON header
//! `{name: {"dtype", "shape", "data_offsets": [begin, end]}, "__metadata__": {str: str}}`,
//! then the raw little-endian tensors). We write and read it here in plain Rust, so dataset
//! generation needs no libtorch; [`read_safetensors`] checks every offset and shape against
//! the file's size before allocating.
//!
//! ## A dataset unit (`units/uNNNNN.safetensors`)
//! One object at one random rotation `R` (uniform on SO(3)) and scale `s` (U[0.8, 1.2]),
//! with the holding grasps found for one part request. Frame: the **unit frame**,
//! `x_unit = R · x_object` where `x_object` is the object file's frame scaled by `s` (metres).
//!
//! | tensor | dtype | shape | meaning |
//! |---|---|---|---|
//! | `points` | F32 | [P, 3] | surface points (unit frame, m), farthest-point sampled |
//! | `normals` | F32 | [P, 3] | outward unit normals |
//! | `labels` | I32 | \[P\] | part index (into the `parts` metadata list) |
//! | `channel` | F32 | \[P\] | +1 on requested parts, −1 on avoided parts, 0 elsewhere |
//! | `{stage}_translation` | F64 | [G, 3] | wrist joint position (unit frame, m) |
//! | `{stage}_rotation` | F64 | [G, 3, 3] | row-major, canonical hand frame → unit frame |
//! | `{stage}_joints` | F64 | [G, D] | joint angles (rad), in `dofs` order |
//!
//! | `view_points`, `view_normals`, `view_labels`, `view_channel` | as above | [V, 3], \[V\] | optional: the same grasps' object seen from one camera, as the `grasp` pipeline loads such a view (the observed points and the unseen side it models, [`crate::object::unseen`]), same frame and meaning |
//!
//! `stage` ∈ `grasp`, `pregrasp`, `squeeze` ([`STAGES`]). Metadata (`__metadata__`, all
//! strings, JSON-encoded where structured): `format` ([`UNIT_FORMAT`]), `object`, `source`,
//! `parts`, `target`, `avoid`, `scale`, `rotation` (R, row-major), `dofs`, `hand`, `seed`,
//! `tried`, `valid`, `held`, and with a view `view` (its camera, JSON:
//! [`crate::dataset::ViewRecord`]).
use crate::error::{Error, Result};
use crate::hand::HandPose;
use crate::math::{M3, V3};
use std::collections::BTreeMap;
use std::path::Path;

/// Format tag of a dataset unit file.
pub const UNIT_FORMAT: &str = "dexgrasp.dataset.unit/1";
/// The three stages stored per grasp, in this order.
pub const STAGES: [&str; 3] = ["grasp", "pregrasp", "squeeze"];
/// A cloud's tensors (a view's with the prefix `view_`).
pub const CLOUD_TENSORS: [&str; 4] = ["points", "normals", "labels", "channel"];
/// A stage's tensors, `{stage}_{name}`.
pub const POSE_TENSORS: [&str; 3] = ["translation", "rotation", "joints"];

/// A tensor's values (row-major) and shape.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    F32(Vec<f32>),
    F64(Vec<f64>),
    I32(Vec<i32>),
}

impl Values {
    fn dtype(&self) -> &'static str {
        match self {
            Values::F32(_) => "F32",
            Values::F64(_) => "F64",
            Values::I32(_) => "I32",
        }
    }
    fn len(&self) -> usize {
        match self {
            Values::F32(v) => v.len(),
            Values::F64(v) => v.len(),
            Values::I32(v) => v.len(),
        }
    }
    fn bytes(&self) -> Vec<u8> {
        match self {
            Values::F32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::F64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::I32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
        }
    }
}

/// A named tensor.
#[derive(Debug, Clone, PartialEq)]
pub struct Array {
    pub shape: Vec<usize>,
    pub values: Values,
}

impl Array {
    pub fn new(shape: Vec<usize>, values: Values) -> Array {
        debug_assert_eq!(shape.iter().product::<usize>(), values.len());
        Array { shape, values }
    }
    /// The values as f32 (converting F64 and I32).
    pub fn to_f32(&self) -> Vec<f32> {
        match &self.values {
            Values::F32(v) => v.clone(),
            Values::F64(v) => v.iter().map(|&x| x as f32).collect(),
            Values::I32(v) => v.iter().map(|&x| x as f32).collect(),
        }
    }
    /// The values as f64 (converting F32 and I32).
    pub fn to_f64(&self) -> Vec<f64> {
        match &self.values {
            Values::F32(v) => v.iter().map(|&x| x as f64).collect(),
            Values::F64(v) => v.clone(),
            Values::I32(v) => v.iter().map(|&x| x as f64).collect(),
        }
    }
}

/// Encode tensors and string metadata as safetensors bytes (tensors in name order).
pub fn safetensors_bytes(tensors: &BTreeMap<String, Array>, metadata: &BTreeMap<String, String>) -> Vec<u8> {
    let mut header = serde_json::Map::new();
    if !metadata.is_empty() {
        header.insert(
            "__metadata__".into(),
            serde_json::to_value(metadata).unwrap_or_default(),
        );
    }
    let mut offset = 0usize;
    let mut body = Vec::new();
    for (name, a) in tensors {
        let b = a.values.bytes();
        header.insert(
            name.clone(),
            serde_json::json!({
                "dtype": a.values.dtype(),
                "shape": a.shape,
                "data_offsets": [offset, offset + b.len()],
            }),
        );
        offset += b.len();
        body.extend_from_slice(&b);
    }
    let mut h = serde_json::Value::Object(header).to_string().into_bytes();
    while !h.len().is_multiple_of(8) {
        h.push(b' ');
    }
    let mut out = Vec::with_capacity(8 + h.len() + body.len());
    out.extend_from_slice(&(h.len() as u64).to_le_bytes());
    out.extend_from_slice(&h);
    out.extend_from_slice(&body);
    out
}

/// Write a safetensors file atomically (temporary file, then rename).
pub fn write_safetensors(
    path: &Path,
    tensors: &BTreeMap<String, Array>,
    metadata: &BTreeMap<String, String>,
) -> Result<()> {
    crate::output::write_atomic(path, &safetensors_bytes(tensors, metadata))
}

/// Tensors and metadata of a safetensors file.
pub type SafeTensors = (BTreeMap<String, Array>, BTreeMap<String, String>);

/// Parse safetensors bytes; `path` names the file in errors. Every count and offset is
/// checked against the buffer's length before anything is allocated.
pub fn parse_safetensors(bytes: &[u8], path: &Path) -> Result<SafeTensors> {
    let bad = |msg: String| Error::malformed("safetensors file", path, msg);
    if bytes.len() < 8 {
        return Err(bad("shorter than its 8-byte header length".into()));
    }
    let hlen = u64::from_le_bytes(bytes[..8].try_into().unwrap_or([0; 8]));
    if hlen > (bytes.len() - 8) as u64 {
        return Err(bad(format!(
            "header length {hlen} exceeds the file ({} bytes)",
            bytes.len()
        )));
    }
    let hlen = hlen as usize;
    let body = &bytes[8 + hlen..];
    let header: serde_json::Map<String, serde_json::Value> =
        serde_json::from_slice(&bytes[8..8 + hlen]).map_err(|e| bad(format!("header: {e}")))?;
    let mut meta = BTreeMap::new();
    let mut out = BTreeMap::new();
    for (name, v) in header {
        if name == "__metadata__" {
            meta = serde_json::from_value(v).map_err(|e| bad(format!("__metadata__: {e}")))?;
            continue;
        }
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Entry {
            dtype: String,
            shape: Vec<usize>,
            data_offsets: [usize; 2],
        }
        let e: Entry = serde_json::from_value(v).map_err(|e| bad(format!("tensor '{name}': {e}")))?;
        let [b, en] = e.data_offsets;
        if b > en || en > body.len() {
            return Err(bad(format!(
                "tensor '{name}': offsets {b}..{en} outside the data ({} bytes)",
                body.len()
            )));
        }
        let size = match e.dtype.as_str() {
            "F32" | "I32" => 4,
            "F64" => 8,
            d => return Err(bad(format!("tensor '{name}': unsupported dtype {d}"))),
        };
        let count = e
            .shape
            .iter()
            .try_fold(1usize, |a, &d| a.checked_mul(d))
            .ok_or_else(|| bad(format!("tensor '{name}': shape {:?} overflows", e.shape)))?;
        if count.checked_mul(size) != Some(en - b) {
            return Err(bad(format!(
                "tensor '{name}': shape {:?} ({count} values) does not match its {} bytes",
                e.shape,
                en - b
            )));
        }
        let raw = &body[b..en];
        let values = match e.dtype.as_str() {
            "F32" => Values::F32(
                raw.chunks_exact(4)
                    .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                    .collect(),
            ),
            "I32" => Values::I32(
                raw.chunks_exact(4)
                    .map(|c| i32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                    .collect(),
            ),
            _ => Values::F64(
                raw.chunks_exact(8)
                    .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
                    .collect(),
            ),
        };
        out.insert(name, Array { shape: e.shape, values });
    }
    Ok((out, meta))
}

/// Read a safetensors file ([`parse_safetensors`]).
pub fn read_safetensors(path: &Path) -> Result<SafeTensors> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    parse_safetensors(&bytes, path)
}

/// A labelled point cloud as a model sees it (unit or object frame, metres).
#[derive(Debug, Clone, PartialEq)]
pub struct Cloud {
    pub points: Vec<V3>,
    pub normals: Vec<V3>,
    /// Part index per point.
    pub labels: Vec<usize>,
    /// +1 requested, −1 avoided, 0 other, per point.
    pub channel: Vec<f32>,
}

/// One grasp's three stages.
#[derive(Debug, Clone, PartialEq)]
pub struct StagedGrasp {
    pub grasp: HandPose,
    pub pregrasp: HandPose,
    pub squeeze: HandPose,
}

/// One dataset unit in memory (see the module docs for its file layout).
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    pub cloud: Cloud,
    /// The object seen from one camera (the `view_*` tensors), when the unit has one.
    pub view: Option<Cloud>,
    pub grasps: Vec<StagedGrasp>,
    /// DoF names, the order of every `joints` row.
    pub dofs: Vec<String>,
    /// Everything else (object, request, rotation, scale, counts), as strings.
    pub metadata: BTreeMap<String, String>,
}

fn v3_rows(v: &[V3]) -> Vec<f32> {
    v.iter().flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]).collect()
}

/// A cloud's four tensors, named `{prefix}points` … `{prefix}channel`.
fn insert_cloud(t: &mut BTreeMap<String, Array>, prefix: &str, c: &Cloud) {
    let p = c.points.len();
    t.insert(
        format!("{prefix}{}", CLOUD_TENSORS[0]),
        Array::new(vec![p, 3], Values::F32(v3_rows(&c.points))),
    );
    t.insert(
        format!("{prefix}{}", CLOUD_TENSORS[1]),
        Array::new(vec![p, 3], Values::F32(v3_rows(&c.normals))),
    );
    t.insert(
        format!("{prefix}{}", CLOUD_TENSORS[2]),
        Array::new(vec![p], Values::I32(c.labels.iter().map(|&l| l as i32).collect())),
    );
    t.insert(
        format!("{prefix}{}", CLOUD_TENSORS[3]),
        Array::new(vec![p], Values::F32(c.channel.clone())),
    );
}

impl Unit {
    /// The unit as tensors + metadata (the file's content).
    pub fn to_tensors(&self) -> SafeTensors {
        let g = self.grasps.len();
        let d = self.dofs.len();
        let mut t = BTreeMap::new();
        insert_cloud(&mut t, "", &self.cloud);
        if let Some(v) = &self.view {
            insert_cloud(&mut t, "view_", v);
        }
        for (si, stage) in STAGES.iter().enumerate() {
            let pose = |gr: &StagedGrasp| -> HandPose {
                match si {
                    0 => gr.grasp.clone(),
                    1 => gr.pregrasp.clone(),
                    _ => gr.squeeze.clone(),
                }
            };
            let poses: Vec<HandPose> = self.grasps.iter().map(pose).collect();
            t.insert(
                format!("{stage}_{}", POSE_TENSORS[0]),
                Array::new(
                    vec![g, 3],
                    Values::F64(
                        poses
                            .iter()
                            .flat_map(|q| [q.translation.x, q.translation.y, q.translation.z])
                            .collect(),
                    ),
                ),
            );
            t.insert(
                format!("{stage}_{}", POSE_TENSORS[1]),
                Array::new(
                    vec![g, 3, 3],
                    Values::F64(
                        poses
                            .iter()
                            .flat_map(|q| (0..3).flat_map(move |r| (0..3).map(move |c| q.rotation[(r, c)])))
                            .collect(),
                    ),
                ),
            );
            t.insert(
                format!("{stage}_{}", POSE_TENSORS[2]),
                Array::new(
                    vec![g, d],
                    Values::F64(poses.iter().flat_map(|q| q.joints.clone()).collect()),
                ),
            );
        }
        let mut meta = self.metadata.clone();
        meta.insert("format".into(), UNIT_FORMAT.into());
        meta.insert("dofs".into(), serde_json::to_string(&self.dofs).unwrap_or_default());
        (t, meta)
    }

    /// Write the unit file atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let (t, m) = self.to_tensors();
        write_safetensors(path, &t, &m)
    }

    /// Read a unit file, checking its format tag, tensor names and shapes.
    pub fn read(path: &Path) -> Result<Unit> {
        let (t, meta) = read_safetensors(path)?;
        let bad = |msg: String| Error::malformed("dataset unit", path, msg);
        if meta.get("format").map(String::as_str) != Some(UNIT_FORMAT) {
            return Err(bad(format!(
                "format is {:?}, expected {UNIT_FORMAT}",
                meta.get("format")
            )));
        }
        let dofs: Vec<String> = serde_json::from_str(meta.get("dofs").map(String::as_str).unwrap_or(""))
            .map_err(|e| bad(format!("dofs: {e}")))?;
        let get = |name: &str, shape: &[Option<usize>]| -> Result<&Array> {
            let a = t.get(name).ok_or_else(|| bad(format!("tensor '{name}' missing")))?;
            let ok = a.shape.len() == shape.len() && a.shape.iter().zip(shape).all(|(&s, w)| w.is_none_or(|w| w == s));
            if !ok {
                return Err(bad(format!(
                    "tensor '{name}' has shape {:?}, expected {shape:?}",
                    a.shape
                )));
            }
            Ok(a)
        };
        let to_v3 = |a: &Array| -> Vec<V3> { a.to_f64().chunks_exact(3).map(|c| V3::new(c[0], c[1], c[2])).collect() };
        let cloud_of = |prefix: &str| -> Result<Cloud> {
            let name = |i: usize| format!("{prefix}{}", CLOUD_TENSORS[i]);
            let pts = get(&name(0), &[None, Some(3)])?;
            let p = pts.shape[0];
            let normals = get(&name(1), &[Some(p), Some(3)])?;
            let labels = get(&name(2), &[Some(p)])?;
            let channel = get(&name(3), &[Some(p)])?;
            let labels: Vec<usize> = match &labels.values {
                Values::I32(v) if v.iter().all(|&l| l >= 0) => v.iter().map(|&l| l as usize).collect(),
                _ => return Err(bad(format!("{prefix}labels must be non-negative I32"))),
            };
            Ok(Cloud {
                points: to_v3(pts),
                normals: to_v3(normals),
                labels,
                channel: channel.to_f32(),
            })
        };
        let cloud = cloud_of("")?;
        let view = match t.contains_key(&format!("view_{}", CLOUD_TENSORS[0])) {
            true => Some(cloud_of("view_")?),
            false => None,
        };
        let g = get("grasp_translation", &[None, Some(3)])?.shape[0];
        let d = dofs.len();
        let mut stages: Vec<Vec<HandPose>> = Vec::new();
        for stage in STAGES {
            let tr = get(&format!("{stage}_{}", POSE_TENSORS[0]), &[Some(g), Some(3)])?.to_f64();
            let ro = get(&format!("{stage}_{}", POSE_TENSORS[1]), &[Some(g), Some(3), Some(3)])?.to_f64();
            let jo = get(&format!("{stage}_{}", POSE_TENSORS[2]), &[Some(g), Some(d)])?.to_f64();
            stages.push(
                (0..g)
                    .map(|i| HandPose {
                        translation: V3::new(tr[3 * i], tr[3 * i + 1], tr[3 * i + 2]),
                        rotation: M3::from_row_slice(&ro[9 * i..9 * i + 9]),
                        joints: jo[d * i..d * (i + 1)].to_vec(),
                    })
                    .collect(),
            );
        }
        let grasps = (0..g)
            .map(|i| StagedGrasp {
                grasp: stages[0][i].clone(),
                pregrasp: stages[1][i].clone(),
                squeeze: stages[2][i].clone(),
            })
            .collect();
        let mut metadata = meta;
        metadata.remove("format");
        metadata.remove("dofs");
        // every tensor is one of ours (an unknown name is a file of another format)
        let known: Vec<String> = ["", "view_"]
            .iter()
            .flat_map(|pre| CLOUD_TENSORS.iter().map(move |n| format!("{pre}{n}")))
            .chain(
                STAGES
                    .iter()
                    .flat_map(|st| POSE_TENSORS.iter().map(move |n| format!("{st}_{n}"))),
            )
            .collect();
        if let Some(n) = t.keys().find(|n| !known.contains(n)) {
            return Err(bad(format!("unknown tensor '{n}'")));
        }
        Ok(Unit {
            cloud,
            view,
            grasps,
            dofs,
            metadata,
        })
    }
}

/// The model's cloud of an object: `n` farthest-point samples of its surface samples (the
/// first sample seeds the sampling, so it is deterministic), with the request's channel.
pub fn object_cloud(obj: &crate::object::Object, req: &crate::object::parts::PartRequest, n: usize) -> Cloud {
    let pts: Vec<V3> = obj.samples.iter().map(|s| s.0).collect();
    let idx = crate::object::sample::farthest_point_sampling(&pts, n.min(pts.len()));
    let target = req.target_mask(obj);
    let avoid = req.avoid_mask(obj);
    let partial = req.is_partial(obj);
    Cloud {
        points: idx.iter().map(|&i| obj.samples[i].0).collect(),
        normals: idx.iter().map(|&i| obj.samples[i].1).collect(),
        labels: idx.iter().map(|&i| obj.samples[i].2).collect(),
        channel: idx
            .iter()
            .map(|&i| {
                let l = obj.samples[i].2;
                if avoid[l] {
                    -1.0
                } else if partial && target[l] {
                    1.0
                } else {
                    0.0
                }
            })
            .collect(),
    }
}

/// Rotate a cloud: `x ↦ R x` for points and normals.
pub fn rotate_cloud(c: &Cloud, r: &M3) -> Cloud {
    Cloud {
        points: c.points.iter().map(|p| r * p).collect(),
        normals: c.normals.iter().map(|n| r * n).collect(),
        labels: c.labels.clone(),
        channel: c.channel.clone(),
    }
}

/// Rotate a hand pose's frame: wrist `t ↦ R t`, rotation `Q ↦ R Q`, joints unchanged.
pub fn rotate_pose(p: &HandPose, r: &M3) -> HandPose {
    HandPose {
        translation: r * p.translation,
        rotation: r * p.rotation,
        joints: p.joints.clone(),
    }
}

/// Every unit file of a dataset folder (`DIR/units/*.safetensors`), sorted by name; the
/// temporary file a killed writer may leave (`.<pid>.tmp.<name>`) is not one.
pub fn unit_files(dir: &Path) -> Result<Vec<std::path::PathBuf>> {
    let units = dir.join("units");
    let mut v: Vec<std::path::PathBuf> = std::fs::read_dir(&units)
        .map_err(|e| Error::io(&units, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "safetensors"))
        // not the temporary file of a write cut short (`.<pid>.tmp.<name>`, crate::atomic)
        .filter(|p| !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')))
        .collect();
    v.sort();
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_files_skip_a_killed_writers_temporary_file() {
        let d = std::env::temp_dir().join(format!("dexgrasp_unit_files_{}", std::process::id()));
        std::fs::create_dir_all(d.join("units")).unwrap();
        for n in [
            "u00001.safetensors",
            "u00000.safetensors",
            ".4242.tmp.u00002.safetensors",
            "notes.txt",
        ] {
            std::fs::write(d.join("units").join(n), b"x").unwrap();
        }
        let names: Vec<String> = unit_files(&d)
            .unwrap()
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().to_string())
            .collect();
        assert_eq!(names, ["u00000.safetensors", "u00001.safetensors"]);
        let _ = std::fs::remove_dir_all(&d);
    }

    /// A unit with a one-view cloud reads back as written (the view included, the same bytes
    /// when written again); one without reads back without; an unknown tensor is refused.
    #[test]
    fn a_unit_with_a_view_round_trips_and_unknown_tensors_are_refused() {
        let cloud = |k: f64, n: usize| Cloud {
            points: (0..n).map(|i| V3::new(i as f64 * 0.25, k, 0.0)).collect(),
            normals: (0..n).map(|_| V3::z()).collect(),
            labels: (0..n).map(|i| i % 2).collect(),
            channel: (0..n).map(|i| (i % 2) as f32).collect(),
        };
        let pose = HandPose {
            translation: V3::new(0.1, 0.0, 0.0),
            rotation: M3::identity(),
            joints: vec![0.5, -0.25],
        };
        let staged = StagedGrasp {
            grasp: pose.clone(),
            pregrasp: pose.clone(),
            squeeze: pose,
        };
        let mut unit = Unit {
            cloud: cloud(0.0, 8),
            view: Some(cloud(0.5, 6)),
            grasps: vec![staged],
            dofs: vec!["a".into(), "b".into()],
            metadata: BTreeMap::from([("object".to_string(), "o".to_string())]),
        };
        let d = std::env::temp_dir().join(format!("dexgrasp_view_unit_{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let f = d.join("u.safetensors");
        unit.write(&f).unwrap();
        let back = Unit::read(&f).unwrap();
        assert_eq!(back.view, unit.view);
        assert_eq!(back.cloud, unit.cloud);
        back.write(&d.join("v.safetensors")).unwrap();
        assert_eq!(
            std::fs::read(&f).unwrap(),
            std::fs::read(d.join("v.safetensors")).unwrap()
        );
        unit.view = None;
        unit.write(&f).unwrap();
        assert_eq!(Unit::read(&f).unwrap().view, None);
        let (mut t, m) = unit.to_tensors();
        t.insert("view_colour".into(), Array::new(vec![1], Values::F32(vec![0.0])));
        write_safetensors(&f, &t, &m).unwrap();
        let e = Unit::read(&f).unwrap_err().to_string();
        assert!(e.contains("unknown tensor 'view_colour'"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn safetensors_round_trip_and_bounds() {
        let mut t = BTreeMap::new();
        t.insert(
            "a".to_string(),
            Array::new(vec![2, 2], Values::F32(vec![1.0, 2.0, 3.0, -4.5])),
        );
        t.insert("b".to_string(), Array::new(vec![3], Values::I32(vec![7, -1, 0])));
        t.insert("c".to_string(), Array::new(vec![1], Values::F64(vec![0.1])));
        let mut m = BTreeMap::new();
        m.insert("k".to_string(), "v".to_string());
        let bytes = safetensors_bytes(&t, &m);
        assert_eq!((u64::from_le_bytes(bytes[..8].try_into().unwrap()) % 8), 0);
        let (t2, m2) = parse_safetensors(&bytes, Path::new("x")).unwrap();
        assert_eq!(t, t2);
        assert_eq!(m, m2);
        // a header length past the end, and a shape that disagrees with its bytes
        let mut bad = bytes.clone();
        bad[..8].copy_from_slice(&(1u64 << 40).to_le_bytes());
        assert!(parse_safetensors(&bad, Path::new("x")).is_err());
        let text = String::from_utf8_lossy(&bytes).replace("[2,2]", "[9,9]");
        assert!(parse_safetensors(text.as_bytes(), Path::new("x")).is_err());
        assert!(parse_safetensors(&bytes[..5], Path::new("x")).is_err());
    }
}
