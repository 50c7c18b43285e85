//! A depth image straight from a camera as a point cloud: 16-bit PNG depth, OpenCV pinhole
//! intrinsics, an optional instance mask and an optional camera pose.
//!
//! Conventions (OpenCV): camera frame x right, y down, z forward (m); pixel (u, v) = (column,
//! row) with integer coordinates at pixel centres, so the point of pixel (u, v) at depth z is
//! `((u − c_x) z / f_x, (v − c_y) z / f_y, z)`, `z = depth · depth_scale` (default 0.001:
//! millimetres, as RealSense, Azure Kinect and ROS `16UC1` images store them); 0 = no
//! measurement. With a camera pose (camera → object frame, `p_obj = R p_cam + t`) the cloud
//! is in the object frame and the camera sits at `t`; without one it is in the camera frame
//! and the camera at the origin.
//!
//! Normals: PCA of the [`NORMAL_NEIGHBOURS`] nearest points, each turned to face the camera
//! (`n · (c − p) > 0`): a camera sees only surfaces that face it, which settles the
//! orientation that ray parity cannot on a one-sided cloud. They are passed on as supplied
//! normals.
//!
//! Files: intrinsics JSON `{"width", "height", "fx", "fy", "cx", "cy"[, "depth_scale"]}`,
//! camera pose JSON `{"translation": [x, y, z], "rotation": [[…], […], […]]}` (row-major);
//! unknown keys are rejected. The mask is an 8- or 16-bit grey PNG of the depth image's size:
//! with `mask_id` the pixels equal to it, without it every non-zero pixel.
//!
//! Errors (each names the file): a depth image whose size is not the intrinsics', a mask of
//! another size, a mask that selects no pixel, a depth image without a valid pixel (inside
//! the mask), non-finite or non-positive focal lengths, a rotation that is not one.
use super::io::RawCloud;
use super::kdtree::KdTree;
use crate::error::{Error, Result};
use crate::math::{M3, V3};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub use super::cloud::NORMAL_NEIGHBOURS;

/// OpenCV pinhole intrinsics of a depth image.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Intrinsics {
    /// Image size (pixels).
    pub width: u32,
    pub height: u32,
    /// Focal lengths (pixels).
    pub fx: f64,
    pub fy: f64,
    /// Principal point (pixels, OpenCV: integer coordinates at pixel centres).
    pub cx: f64,
    pub cy: f64,
    /// Metres per depth unit.
    #[serde(default = "default_depth_scale")]
    pub depth_scale: f64,
}

fn default_depth_scale() -> f64 {
    0.001
}

/// Camera → object frame: `p_obj = R p_cam + t` (m).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CameraPose {
    pub translation: [f64; 3],
    /// R, row-major.
    pub rotation: [[f64; 3]; 3],
}

/// A depth image to load (module docs).
#[derive(Debug, Clone, Default)]
pub struct DepthInput {
    pub depth: PathBuf,
    pub intrinsics: PathBuf,
    pub mask: Option<PathBuf>,
    pub mask_id: Option<u16>,
    pub camera_pose: Option<PathBuf>,
}

/// Grey pixels to encode as PNG, row-major.
pub enum Grey<'a> {
    Sixteen(&'a [u16]),
    Eight(&'a [u8]),
}

/// Encode a grey PNG (8 or 16 bit; [`read_png_grey`] reads it back).
pub fn encode_grey(w: u32, h: u32, data: Grey) -> std::result::Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Grayscale);
        let bytes: Vec<u8> = match data {
            Grey::Sixteen(d) => {
                enc.set_depth(png::BitDepth::Sixteen);
                d.iter().flat_map(|x| x.to_be_bytes()).collect()
            }
            Grey::Eight(d) => {
                enc.set_depth(png::BitDepth::Eight);
                d.to_vec()
            }
        };
        enc.write_header()?.write_image_data(&bytes)?;
    }
    Ok(out)
}

/// A grey PNG (8 or 16 bit) as values: (width, height, values).
pub fn read_png_grey(path: &Path) -> Result<(u32, u32, Vec<u16>, u8)> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let bad = |m: String| Error::malformed("grey PNG", path, m);
    let mut dec = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .map_err(|e| bad(e.to_string()))?;
    let info = dec.info().clone();
    let bits = match (info.color_type, info.bit_depth) {
        (png::ColorType::Grayscale, png::BitDepth::Sixteen) => 16,
        (png::ColorType::Grayscale, png::BitDepth::Eight) => 8,
        (c, b) => return Err(bad(format!("expected 8- or 16-bit greyscale, found {c:?} {b:?}"))),
    };
    // the header's size is a count read from the file: deflate expands at most 1032:1, so a
    // file of n bytes cannot hold more than about 1032 n bytes of pixels
    let need = dec.output_buffer_size().ok_or_else(|| bad("image too large".into()))?;
    let len = std::fs::metadata(path).map_err(|e| Error::io(path, e))?.len() as usize;
    if need > len.saturating_mul(1032).saturating_add(1 << 16) {
        return Err(bad(format!(
            "header says {} × {} pixels ({need} bytes), more than a file of {len} bytes can hold",
            info.width, info.height
        )));
    }
    let mut buf = vec![0u8; need];
    let frame = dec.next_frame(&mut buf).map_err(|e| bad(e.to_string()))?;
    let data = &buf[..frame.buffer_size()];
    let values = if bits == 16 {
        data.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])).collect()
    } else {
        data.iter().map(|&c| c as u16).collect()
    };
    Ok((info.width, info.height, values, bits))
}

/// A camera pose JSON file (module docs) as `(R, t)`: camera → object frame, the camera at
/// `t`. An error names the file for unknown keys, non-finite numbers or a matrix that is not a
/// rotation.
pub fn read_camera_pose(path: &Path) -> Result<(M3, V3)> {
    let p: CameraPose = read_json(path, "camera pose")?;
    let r = crate::math::from_rows(&p.rotation);
    let t = V3::from(p.translation);
    let ok = t.iter().all(|x| x.is_finite()) && crate::math::is_rotation(&r);
    if !ok {
        return Err(Error::malformed(
            "camera pose",
            path,
            "rotation must be a rotation matrix and all numbers finite".to_string(),
        ));
    }
    Ok((r, t))
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path, what: &'static str) -> Result<T> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    serde_json::from_str(&text).map_err(|e| Error::malformed(what, path, e.to_string()))
}

/// The cloud of a depth image (module docs) and the camera position in its frame.
pub fn depth_cloud(input: &DepthInput) -> Result<(RawCloud, V3)> {
    let k: Intrinsics = read_json(&input.intrinsics, "intrinsics")?;
    let kbad = |m: String| Error::malformed("intrinsics", &input.intrinsics, m);
    if !([k.fx, k.fy, k.depth_scale].iter().all(|x| x.is_finite() && *x > 0.0) && k.cx.is_finite() && k.cy.is_finite())
    {
        return Err(kbad(
            "fx, fy and depth_scale must be positive numbers, cx and cy finite".into(),
        ));
    }
    let (w, h, depth, bits) = read_png_grey(&input.depth)?;
    if bits != 16 {
        return Err(Error::malformed(
            "depth image",
            &input.depth,
            "8-bit; a depth image is 16-bit (depth units of depth_scale m)".to_string(),
        ));
    }
    if (w, h) != (k.width, k.height) {
        return Err(Error::malformed(
            "depth image",
            &input.depth,
            format!(
                "{w} × {h} pixels, the intrinsics ({}) say {} × {}",
                input.intrinsics.display(),
                k.width,
                k.height
            ),
        ));
    }
    let keep: Vec<bool> = match &input.mask {
        None => vec![true; depth.len()],
        Some(mp) => {
            let (mw, mh, m, _) = read_png_grey(mp)?;
            if (mw, mh) != (w, h) {
                return Err(Error::malformed(
                    "mask",
                    mp,
                    format!("{mw} × {mh} pixels, the depth image is {w} × {h}"),
                ));
            }
            let sel: Vec<bool> = m
                .iter()
                .map(|&x| match input.mask_id {
                    Some(id) => x == id,
                    None => x != 0,
                })
                .collect();
            if !sel.iter().any(|&s| s) {
                let what = input
                    .mask_id
                    .map_or("no non-zero pixel".to_string(), |id| format!("no pixel with id {id}"));
                return Err(Error::malformed(
                    "mask",
                    mp,
                    format!("{what}: the mask selects nothing"),
                ));
            }
            sel
        }
    };
    let (r, t) = match &input.camera_pose {
        None => (M3::identity(), V3::zeros()),
        Some(pp) => read_camera_pose(pp)?,
    };
    let points = backproject(&depth, &keep, &k, &r, &t);
    if points.is_empty() {
        let inside = if input.mask.is_some() { " inside the mask" } else { "" };
        return Err(Error::malformed(
            "depth image",
            &input.depth,
            format!("no pixel with a depth{inside} (all zero)"),
        ));
    }
    let normals = camera_facing_normals(&points, &t);
    Ok((
        RawCloud {
            points,
            normals: Some(normals),
            labels: None,
            non_finite_dropped: 0,
        },
        t,
    ))
}

/// The points of a row-major depth image (`k.width × k.height`, depth units of
/// `k.depth_scale` m, 0 = none) at its `keep` pixels, in the frame of the camera pose
/// `p = R p_cam + t` (module docs: OpenCV pinhole, pixel centres at integer coordinates), in
/// pixel order.
pub fn backproject(depth: &[u16], keep: &[bool], k: &Intrinsics, r: &M3, t: &V3) -> Vec<V3> {
    let (w, h) = (k.width as usize, k.height as usize);
    let mut points = Vec::new();
    for v in 0..h {
        for u in 0..w {
            let i = v * w + u;
            if !keep[i] || depth[i] == 0 {
                continue;
            }
            let z = depth[i] as f64 * k.depth_scale;
            let pc = V3::new((u as f64 - k.cx) * z / k.fx, (v as f64 - k.cy) * z / k.fy, z);
            points.push(r * pc + t);
        }
    }
    points
}

/// PCA normals of [`NORMAL_NEIGHBOURS`] neighbours, turned toward `camera` (module docs).
pub fn camera_facing_normals(points: &[V3], camera: &V3) -> Vec<V3> {
    use rayon::prelude::*;
    let tree = KdTree::new(points);
    let k = NORMAL_NEIGHBOURS.min(points.len());
    points
        .par_iter()
        .map(|p| {
            let n = super::cloud::pca_normal(points, &tree.knn(p, k));
            if n.dot(&(camera - p)) < 0.0 { -n } else { n }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir() -> PathBuf {
        let d = std::env::temp_dir().join(format!("dexgrasp_depth_{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// CRC-32 (PNG's chunk checksum), bitwise.
    fn crc32(bytes: &[u8]) -> u32 {
        let mut c = !0u32;
        for &b in bytes {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
            }
        }
        !c
    }

    #[test]
    fn a_header_larger_than_the_file_can_hold_is_an_error() {
        // what libFuzzer found (fuzz/regressions/png/, there with a CRC the fuzz build does not
        // check): a tiny PNG whose header says 262 144 × 131 075 pixels — it used to ask for
        // the 68 GB before reading a pixel. Here a real 4 × 2 image with that header, CRC fixed.
        let mut b = encode_grey(4, 2, Grey::Sixteen(&[0; 8])).unwrap();
        b[16..20].copy_from_slice(&262_144u32.to_be_bytes());
        b[20..24].copy_from_slice(&131_075u32.to_be_bytes());
        let crc = crc32(&b[12..29]);
        b[29..33].copy_from_slice(&crc.to_be_bytes());
        let p = dir().join("huge_header.png");
        std::fs::write(&p, &b).unwrap();
        let e = read_png_grey(&p).unwrap_err().to_string();
        assert!(e.contains("262144 × 131075") && e.contains("can hold"), "{e}");
        // a real image far larger than its file still reads: 600 × 500 zeros compress well
        let d = dir().join("zeros.png");
        png(&d, 600, 500, &vec![0; 600 * 500], true);
        assert_eq!(read_png_grey(&d).unwrap().2.len(), 600 * 500);
    }

    fn png(path: &Path, w: u32, h: u32, v: &[u16], sixteen: bool) {
        let eight: Vec<u8> = v.iter().map(|&x| x as u8).collect();
        let data = if sixteen { Grey::Sixteen(v) } else { Grey::Eight(&eight) };
        std::fs::write(path, encode_grey(w, h, data).unwrap()).unwrap();
    }

    /// A 40 × 30 image of a plane 0.5 m in front of the camera tilted about y, with a 10 × 10
    /// patch labelled 7 in the mask.
    fn scene(d: &Path) -> DepthInput {
        let (w, h) = (40u32, 30u32);
        let k = Intrinsics {
            width: w,
            height: h,
            fx: 50.0,
            fy: 50.0,
            cx: 19.5,
            cy: 14.5,
            depth_scale: 0.001,
        };
        std::fs::write(d.join("k.json"), serde_json::to_string(&k).unwrap()).unwrap();
        let mut depth = vec![0u16; (w * h) as usize];
        let mut mask = vec![0u16; (w * h) as usize];
        for v in 0..h as usize {
            for u in 0..w as usize {
                // z = 0.5 + 0.2 x on the ray: z (1 − 0.2 (u − cx)/fx) = 0.5
                let z = 0.5 / (1.0 - 0.2 * (u as f64 - k.cx) / k.fx);
                depth[v * w as usize + u] = (z * 1000.0).round() as u16;
                if (10..20).contains(&u) && (10..20).contains(&v) {
                    mask[v * w as usize + u] = 7;
                } else if u < 3 {
                    mask[v * w as usize + u] = 2;
                }
            }
        }
        depth[0] = 0; // one pixel without a measurement
        png(&d.join("depth.png"), w, h, &depth, true);
        png(&d.join("mask.png"), w, h, &mask, false);
        DepthInput {
            depth: d.join("depth.png"),
            intrinsics: d.join("k.json"),
            ..DepthInput::default()
        }
    }

    #[test]
    fn backprojects_with_opencv_conventions_and_faces_the_camera() {
        let d = dir().join("ok");
        std::fs::create_dir_all(&d).unwrap();
        let input = scene(&d);
        let (c, cam) = depth_cloud(&input).unwrap();
        assert_eq!(c.points.len(), 40 * 30 - 1);
        assert_eq!(cam, V3::zeros());
        // every point on the plane z = 0.5 + 0.2 x (to the millimetre rounding of the depth)
        for p in &c.points {
            assert!((p.z - 0.5 - 0.2 * p.x).abs() < 1e-3, "{p}");
        }
        // the plane's normal ∝ (−0.2, 0, 1) up to sign: toward the camera means −z
        let want = V3::new(0.2, 0.0, -1.0).normalize();
        for n in c.normals.as_ref().unwrap() {
            assert!(n.dot(&want) > 0.99, "{n}");
        }
        // the mask with id 7 keeps its 10 × 10 patch; a camera pose moves points and camera
        let pose = CameraPose {
            translation: [0.1, 0.2, 0.3],
            rotation: [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
        };
        std::fs::write(d.join("pose.json"), serde_json::to_string(&pose).unwrap()).unwrap();
        let masked = DepthInput {
            mask: Some(d.join("mask.png")),
            mask_id: Some(7),
            camera_pose: Some(d.join("pose.json")),
            ..input.clone()
        };
        let (m, cam) = depth_cloud(&masked).unwrap();
        assert_eq!(m.points.len(), 100);
        assert_eq!(cam, V3::new(0.1, 0.2, 0.3));
        for (p, n) in m.points.iter().zip(m.normals.as_ref().unwrap()) {
            assert!(n.dot(&(cam - p)) > 0.0);
        }
        // without an id every non-zero mask pixel: the patch and three columns
        let any = DepthInput {
            mask: Some(d.join("mask.png")),
            ..input.clone()
        };
        assert_eq!(depth_cloud(&any).unwrap().0.points.len(), 100 + 3 * 30 - 1);
    }

    #[test]
    fn bad_depth_inputs_are_clear_errors() {
        let d = dir().join("bad");
        std::fs::create_dir_all(&d).unwrap();
        let input = scene(&d);
        let err = |i: &DepthInput| depth_cloud(i).err().unwrap().to_string();
        // intrinsics of another size
        std::fs::write(
            d.join("k2.json"),
            r#"{"width": 64, "height": 48, "fx": 50, "fy": 50, "cx": 32, "cy": 24}"#,
        )
        .unwrap();
        let e = err(&DepthInput {
            intrinsics: d.join("k2.json"),
            ..input.clone()
        });
        assert!(e.contains("depth.png") && e.contains("64 × 48"), "{e}");
        // unknown key in the intrinsics
        std::fs::write(
            d.join("k3.json"),
            r#"{"width": 40, "height": 30, "fx": 50, "fy": 50, "cx": 20, "cy": 15, "k1": 0.1}"#,
        )
        .unwrap();
        let e = err(&DepthInput {
            intrinsics: d.join("k3.json"),
            ..input.clone()
        });
        assert!(e.contains("k3.json") && e.contains("k1"), "{e}");
        // a mask id no pixel has
        let e = err(&DepthInput {
            mask: Some(d.join("mask.png")),
            mask_id: Some(9),
            ..input.clone()
        });
        assert!(e.contains("mask.png") && e.contains("selects nothing"), "{e}");
        // all-zero depth
        png(&d.join("zero.png"), 40, 30, &[0; 1200], true);
        let e = err(&DepthInput {
            depth: d.join("zero.png"),
            ..input.clone()
        });
        assert!(e.contains("zero.png") && e.contains("all zero"), "{e}");
        // an 8-bit depth image, a mask of another size, a pose that is not a rotation
        png(&d.join("eight.png"), 40, 30, &[5; 1200], false);
        let e = err(&DepthInput {
            depth: d.join("eight.png"),
            ..input.clone()
        });
        assert!(e.contains("eight.png") && e.contains("16-bit"), "{e}");
        png(&d.join("small.png"), 20, 30, &[1; 600], false);
        let e = err(&DepthInput {
            mask: Some(d.join("small.png")),
            ..input.clone()
        });
        assert!(e.contains("small.png") && e.contains("20 × 30"), "{e}");
        std::fs::write(
            d.join("p.json"),
            r#"{"translation": [0, 0, 0], "rotation": [[2, 0, 0], [0, 1, 0], [0, 0, 1]]}"#,
        )
        .unwrap();
        let e = err(&DepthInput {
            camera_pose: Some(d.join("p.json")),
            ..input.clone()
        });
        assert!(e.contains("p.json") && e.contains("rotation"), "{e}");
    }
}
