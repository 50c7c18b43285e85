//! Point-cloud files as ROS, PCL and Open3D write them: PCD (`DATA ascii`, `binary` and
//! `binary_compressed`) and plain-text XYZ.
//!
//! **PCD** (PCL's format, v0.6/0.7): a text header (`FIELDS`, `SIZE`, `TYPE` F/I/U,
//! `COUNT`, `WIDTH`, `HEIGHT`, `POINTS`, `DATA`), then the points. Read: `x y z` (required),
//! `normal_x normal_y normal_z` (optional), an integer `label` (optional; also a float one
//! with whole values). Other fields (`rgb`, `intensity`, `curvature`, multi-count
//! descriptors) are skipped. `binary` is point-major, little-endian; `binary_compressed` is
//! field-major (every point's first field, then the second, …) behind two u32 sizes and LZF
//! compression. Organized clouds (`HEIGHT` > 1, a depth camera's) mark pixels without a
//! measurement with NaN: points whose x, y or z is not finite are dropped here (counted in
//! [`RawCloud::non_finite_dropped`]; loading reports it as a warning); normals of the kept
//! points must be finite or absent.
//!
//! **XYZ**: one point per line, `x y z` or `x y z nx ny nz` (whitespace or commas), every
//! line the same; empty lines and lines starting with `#` or `//` are skipped.
//!
//! Bounds: `POINTS × record size` must fit in the file (binary), `WIDTH × HEIGHT = POINTS`,
//! the LZF output is limited to the header's uncompressed size, which must equal
//! `POINTS × record size`; a count is never trusted beyond the bytes present.
use super::io::RawCloud;
use crate::error::{Error, Result};
use crate::math::V3;
use std::path::Path;

/// A PCD field: name, byte size per element, type letter, element count.
#[derive(Debug, Clone)]
struct Field {
    name: String,
    size: usize,
    kind: u8,
    count: usize,
}

impl Field {
    fn bytes(&self) -> usize {
        self.size * self.count
    }
    /// Element `k` of this field from its bytes (little-endian).
    fn value(&self, b: &[u8], k: usize) -> f64 {
        let s = &b[k * self.size..(k + 1) * self.size];
        match (self.kind, self.size) {
            (b'F', 4) => f32::from_le_bytes([s[0], s[1], s[2], s[3]]) as f64,
            (b'F', 8) => f64::from_le_bytes(s.try_into().expect("8 bytes")),
            (b'U', 1) => s[0] as f64,
            (b'U', 2) => u16::from_le_bytes([s[0], s[1]]) as f64,
            (b'U', 4) => u32::from_le_bytes([s[0], s[1], s[2], s[3]]) as f64,
            (b'U', 8) => u64::from_le_bytes(s.try_into().expect("8 bytes")) as f64,
            (b'I', 1) => s[0] as i8 as f64,
            (b'I', 2) => i16::from_le_bytes([s[0], s[1]]) as f64,
            (b'I', 4) => i32::from_le_bytes([s[0], s[1], s[2], s[3]]) as f64,
            (b'I', 8) => i64::from_le_bytes(s.try_into().expect("8 bytes")) as f64,
            _ => unreachable!("checked when the header was read"),
        }
    }
}

/// Read a PCD file (module docs).
pub fn read_pcd(path: &Path) -> Result<RawCloud> {
    let b = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let bad = |m: String| Error::malformed("PCD", path, m);
    // the header: text lines up to and including DATA
    let mut pos = 0usize;
    let mut fields: Vec<String> = Vec::new();
    let (mut sizes, mut types, mut counts): (Vec<usize>, Vec<u8>, Vec<usize>) = (vec![], vec![], vec![]);
    let (mut width, mut height, mut points) = (None::<usize>, None::<usize>, None::<usize>);
    let mut data = None::<String>;
    while pos < b.len() {
        let end = b[pos..].iter().position(|&c| c == b'\n').map_or(b.len(), |k| pos + k);
        let line = String::from_utf8_lossy(&b[pos..end]).trim().to_string();
        pos = (end + 1).min(b.len());
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut t = line.split_whitespace();
        let key = t.next().unwrap_or("").to_ascii_uppercase();
        let rest: Vec<&str> = t.collect();
        let nums = |what: &str| -> Result<Vec<usize>> {
            rest.iter()
                .map(|s| {
                    s.parse::<usize>()
                        .map_err(|_| bad(format!("{what}: {s:?} is not a count")))
                })
                .collect()
        };
        let one = |what: &str| -> Result<usize> {
            match nums(what)?.as_slice() {
                [n] => Ok(*n),
                _ => Err(bad(format!("{what} needs one number"))),
            }
        };
        match key.as_str() {
            "VERSION" | "VIEWPOINT" => {}
            "FIELDS" | "COLUMNS" => fields = rest.iter().map(|s| s.to_string()).collect(),
            "SIZE" => sizes = nums("SIZE")?,
            "TYPE" => {
                types = rest
                    .iter()
                    .map(|s| match s.as_bytes() {
                        [c @ (b'F' | b'I' | b'U')] => Ok(*c),
                        _ => Err(bad(format!("TYPE {s:?}: expected F, I or U"))),
                    })
                    .collect::<Result<_>>()?
            }
            "COUNT" => counts = nums("COUNT")?,
            "WIDTH" => width = Some(one("WIDTH")?),
            "HEIGHT" => height = Some(one("HEIGHT")?),
            "POINTS" => points = Some(one("POINTS")?),
            "DATA" => {
                data = Some(rest.first().unwrap_or(&"").to_ascii_lowercase());
                break;
            }
            other => return Err(bad(format!("unknown header line {other:?}"))),
        }
    }
    let data = data.ok_or_else(|| bad("no DATA line".into()))?;
    if fields.is_empty() {
        return Err(bad("no FIELDS line".into()));
    }
    if counts.is_empty() {
        counts = vec![1; fields.len()];
    }
    if sizes.len() != fields.len() || types.len() != fields.len() || counts.len() != fields.len() {
        return Err(bad(format!(
            "{} FIELDS but {} SIZE, {} TYPE and {} COUNT entries",
            fields.len(),
            sizes.len(),
            types.len(),
            counts.len()
        )));
    }
    let fields: Vec<Field> = (0..fields.len())
        .map(|i| {
            let ok = match types[i] {
                b'F' => matches!(sizes[i], 4 | 8),
                _ => matches!(sizes[i], 1 | 2 | 4 | 8),
            };
            if !ok || counts[i] == 0 {
                return Err(bad(format!(
                    "field {}: TYPE {} with SIZE {} and COUNT {}",
                    fields[i], types[i] as char, sizes[i], counts[i]
                )));
            }
            Ok(Field {
                name: fields[i].clone(),
                size: sizes[i],
                kind: types[i],
                count: counts[i],
            })
        })
        .collect::<Result<_>>()?;
    let (w, h) = (width.ok_or_else(|| bad("no WIDTH".into()))?, height.unwrap_or(1));
    let n = points.unwrap_or(w.saturating_mul(h));
    if w.checked_mul(h) != Some(n) {
        return Err(bad(format!("WIDTH {w} × HEIGHT {h} is not POINTS {n}")));
    }
    let col = |name: &str| fields.iter().position(|f| f.name == name);
    let (ix, iy, iz) = match (col("x"), col("y"), col("z")) {
        (Some(x), Some(y), Some(z)) => (x, y, z),
        _ => return Err(bad("FIELDS need x, y and z".into())),
    };
    let normal_cols = match (col("normal_x"), col("normal_y"), col("normal_z")) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        _ => None,
    };
    let label_col = col("label");
    let record: usize = fields.iter().map(Field::bytes).sum();
    let body = &b[pos..];
    // every field's first element for every point, as f64: values[field][point]
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); fields.len()];
    let wanted: Vec<usize> = [Some(ix), Some(iy), Some(iz), label_col]
        .into_iter()
        .flatten()
        .chain(normal_cols.into_iter().flatten())
        .collect();
    match data.as_str() {
        "ascii" => {
            let text = String::from_utf8_lossy(body);
            let per_point: usize = fields.iter().map(|f| f.count).sum();
            // each element is at least 2 bytes ("0 "), so n is bounded by the body's size
            if n > body.len() / 2 + 1 {
                return Err(bad(format!(
                    "POINTS {n} cannot fit in {} bytes of ASCII data",
                    body.len()
                )));
            }
            let mut toks = text.split_whitespace();
            for p in 0..n {
                for (fi, f) in fields.iter().enumerate() {
                    for k in 0..f.count {
                        let t = toks
                            .next()
                            .ok_or_else(|| bad(format!("point {p}: data ends ({per_point} values per point)")))?;
                        if k == 0 && wanted.contains(&fi) {
                            let v = if t.eq_ignore_ascii_case("nan") {
                                f64::NAN
                            } else {
                                t.parse::<f64>()
                                    .map_err(|_| bad(format!("point {p}, field {}: {t:?} is not a number", f.name)))?
                            };
                            values[fi].push(v);
                        }
                    }
                }
            }
        }
        "binary" => {
            let need = n
                .checked_mul(record)
                .ok_or_else(|| bad("POINTS × record size overflows".into()))?;
            if body.len() < need {
                return Err(bad(format!(
                    "POINTS {n} × {record} bytes need {need} bytes of binary data, the file has {}",
                    body.len()
                )));
            }
            for p in 0..n {
                let mut off = p * record;
                for (fi, f) in fields.iter().enumerate() {
                    if wanted.contains(&fi) {
                        values[fi].push(f.value(&body[off..off + f.bytes()], 0));
                    }
                    off += f.bytes();
                }
            }
        }
        "binary_compressed" => {
            if body.len() < 8 {
                return Err(bad("binary_compressed data without its two sizes".into()));
            }
            let csize = u32::from_le_bytes(body[0..4].try_into().expect("4 bytes")) as usize;
            let usize_ = u32::from_le_bytes(body[4..8].try_into().expect("4 bytes")) as usize;
            let need = n
                .checked_mul(record)
                .ok_or_else(|| bad("POINTS × record size overflows".into()))?;
            if usize_ != need {
                return Err(bad(format!(
                    "uncompressed size {usize_} is not POINTS {n} × {record} bytes"
                )));
            }
            if body.len() < 8 + csize {
                return Err(bad(format!(
                    "compressed size {csize} but {} bytes follow",
                    body.len() - 8
                )));
            }
            let raw = lzf_decompress(&body[8..8 + csize], usize_).map_err(|m| bad(format!("LZF: {m}")))?;
            let mut off = 0;
            for (fi, f) in fields.iter().enumerate() {
                if wanted.contains(&fi) {
                    values[fi] = (0..n)
                        .map(|p| f.value(&raw[off + p * f.bytes()..off + (p + 1) * f.bytes()], 0))
                        .collect();
                }
                off += n * f.bytes();
            }
        }
        other => {
            return Err(bad(format!(
                "DATA {other:?}: expected ascii, binary or binary_compressed"
            )));
        }
    }
    let mut cloud = RawCloud::default();
    let mut normals = Vec::new();
    let mut labels = Vec::new();
    let mut dropped = 0;
    let at = |field: usize, p: usize| values[field][p];
    for p in 0..n {
        let x = V3::new(at(ix, p), at(iy, p), at(iz, p));
        if !x.iter().all(|c| c.is_finite()) {
            dropped += 1;
            continue;
        }
        cloud.points.push(x);
        if let Some([a, b2, c]) = normal_cols {
            normals.push(V3::new(at(a, p), at(b2, p), at(c, p)));
        }
        if let Some(l) = label_col {
            let v = at(l, p);
            if !(v.is_finite() && v.fract() == 0.0) {
                return Err(bad(format!("point {p}: label {v} is not a whole number")));
            }
            labels.push(v as i64);
        }
    }
    cloud.normals = normal_cols.map(|_| normals);
    cloud.labels = label_col.map(|_| labels);
    cloud.non_finite_dropped = dropped;
    Ok(cloud)
}

/// LZF decompression (liblzf's format, as PCL's `binary_compressed` uses it) into exactly
/// `out_len` bytes; an error when the input is malformed or would write past `out_len`.
pub fn lzf_decompress(input: &[u8], out_len: usize) -> std::result::Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(out_len);
    let mut ip = 0usize;
    while ip < input.len() {
        let ctrl = input[ip] as usize;
        ip += 1;
        if ctrl < 32 {
            // a literal run of ctrl + 1 bytes
            let len = ctrl + 1;
            if ip + len > input.len() {
                return Err("literal run past the end of the input".into());
            }
            if out.len() + len > out_len {
                return Err("output larger than the header says".into());
            }
            out.extend_from_slice(&input[ip..ip + len]);
            ip += len;
        } else {
            // a back reference: length (ctrl >> 5) + 2, offset from the low bits and a byte
            let mut len = ctrl >> 5;
            if len == 7 {
                len += *input.get(ip).ok_or("back reference past the end of the input")? as usize;
                ip += 1;
            }
            let low = *input.get(ip).ok_or("back reference past the end of the input")? as usize;
            ip += 1;
            let back = ((ctrl & 0x1f) << 8) + low + 1;
            if back > out.len() {
                return Err("back reference before the start of the output".into());
            }
            len += 2;
            if out.len() + len > out_len {
                return Err("output larger than the header says".into());
            }
            let start = out.len() - back;
            for k in 0..len {
                let c = out[start + k];
                out.push(c);
            }
        }
    }
    if out.len() != out_len {
        return Err(format!("{} bytes decompressed, the header says {out_len}", out.len()));
    }
    Ok(out)
}

/// Read an XYZ text cloud (module docs).
pub fn read_xyz(path: &Path) -> Result<RawCloud> {
    let b = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let text = String::from_utf8_lossy(&b);
    let bad = |m: String| Error::malformed("XYZ", path, m);
    let mut cloud = RawCloud::default();
    let mut normals = Vec::new();
    let mut width = None;
    for (ln, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("//") {
            continue;
        }
        let v: Vec<f64> = line
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .map(|s| s.parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| bad(format!("line {}: {e}", ln + 1)))?;
        if !(v.len() == 3 || v.len() == 6) {
            return Err(bad(format!(
                "line {}: {} numbers; expected x y z or x y z nx ny nz",
                ln + 1,
                v.len()
            )));
        }
        if *width.get_or_insert(v.len()) != v.len() {
            return Err(bad(format!(
                "line {}: {} numbers, earlier lines {}",
                ln + 1,
                v.len(),
                width.unwrap_or(0)
            )));
        }
        cloud.points.push(V3::new(v[0], v[1], v[2]));
        if v.len() == 6 {
            normals.push(V3::new(v[3], v[4], v[5]));
        }
    }
    cloud.normals = (width == Some(6)).then_some(normals);
    Ok(cloud)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("dexgrasp_pcd_{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    const HEADER: &str = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";

    #[test]
    fn ascii_binary_and_compressed_read_the_same_points() {
        let pts = [
            [0.0f32, 0.1, 0.2],
            [1.0, -1.0, 0.5],
            [f32::NAN, 0.0, 0.0],
            [0.25, 0.5, 0.75],
        ];
        let labels = [3u8, 4, 5, 6];
        let rgb = [7.0f32; 4];
        let fields = "FIELDS x y z rgb label\nSIZE 4 4 4 4 1\nTYPE F F F F U\nCOUNT 1 1 1 1 1\n";
        let dims = "WIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\n";
        let mut ascii = format!("{HEADER}{fields}{dims}DATA ascii\n");
        for (p, l) in pts.iter().zip(labels) {
            ascii += &format!("{} {} {} 7 {l}\n", p[0], p[1], p[2]);
        }
        let mut bin = format!("{HEADER}{fields}{dims}DATA binary\n").into_bytes();
        for (p, l) in pts.iter().zip(labels) {
            for c in p.iter().chain(&[7.0]) {
                bin.extend_from_slice(&c.to_le_bytes());
            }
            bin.push(l);
        }
        // field-major and stored as LZF literal runs (≤ 32 bytes each)
        let mut planar = Vec::new();
        for k in 0..3 {
            pts.iter().for_each(|p| planar.extend_from_slice(&p[k].to_le_bytes()));
        }
        rgb.iter().for_each(|c| planar.extend_from_slice(&c.to_le_bytes()));
        planar.extend_from_slice(&labels);
        let mut lzf = Vec::new();
        for chunk in planar.chunks(32) {
            lzf.push((chunk.len() - 1) as u8);
            lzf.extend_from_slice(chunk);
        }
        let mut comp = format!("{HEADER}{fields}{dims}DATA binary_compressed\n").into_bytes();
        comp.extend_from_slice(&(lzf.len() as u32).to_le_bytes());
        comp.extend_from_slice(&(planar.len() as u32).to_le_bytes());
        comp.extend_from_slice(&lzf);
        for (name, bytes) in [("a.pcd", ascii.into_bytes()), ("b.pcd", bin), ("c.pcd", comp)] {
            let r = read_pcd(&tmp(name, &bytes)).unwrap();
            assert_eq!(r.non_finite_dropped, 1, "{name}");
            assert_eq!(r.points.len(), 3, "{name}");
            assert!((r.points[1] - V3::new(1.0, -1.0, 0.5)).norm() < 1e-7, "{name}");
            assert_eq!(r.labels.as_deref(), Some(&[3i64, 4, 6][..]), "{name}");
            assert!(r.normals.is_none());
        }
    }

    #[test]
    fn lzf_back_references_repeat_earlier_bytes() {
        // "abc" literal, then a back reference of length 6 at distance 3: "abcabcabc"
        let input = [2u8, b'a', b'b', b'c', (4 << 5) as u8, 2];
        assert_eq!(lzf_decompress(&input, 9).unwrap(), b"abcabcabc");
        assert!(lzf_decompress(&input, 8).is_err(), "writes past the stated size");
        assert!(
            lzf_decompress(&[(1 << 5) as u8, 0], 3).is_err(),
            "refers before the start"
        );
        assert!(lzf_decompress(&[5u8, 1, 2], 6).is_err(), "literal run past the end");
    }

    #[test]
    fn bad_pcd_headers_and_sizes_are_errors() {
        let ok_fields = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
        let cases = [
            (
                format!("{HEADER}{ok_fields}WIDTH 1000000\nHEIGHT 1\nPOINTS 1000000\nDATA binary\n"),
                "need",
            ),
            (
                format!("{HEADER}{ok_fields}WIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n"),
                "WIDTH",
            ),
            (
                format!("{HEADER}FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n0 0\n"),
                "x, y and z",
            ),
            (
                format!("{HEADER}{ok_fields}WIDTH 1\nPOINTS 1\nBOGUS 3\nDATA ascii\n0 0 0\n"),
                "unknown header",
            ),
            (
                format!("{HEADER}FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n0 0 0\n"),
                "SIZE 3",
            ),
            (
                format!("{HEADER}{ok_fields}WIDTH 2\nPOINTS 2\nDATA ascii\n0 0 0\n1 1\n"),
                "data ends",
            ),
            (
                format!("{HEADER}{ok_fields}WIDTH 1\nPOINTS 1\nDATA binary_compressed\n\x05\0\0\0\x0c\0\0\0"),
                "compressed size",
            ),
            (format!("{HEADER}{ok_fields}WIDTH 1\nPOINTS 1\n"), "no DATA"),
        ];
        for (i, (text, want)) in cases.iter().enumerate() {
            let e = read_pcd(&tmp(&format!("bad{i}.pcd"), text.as_bytes()))
                .err()
                .unwrap()
                .to_string();
            assert!(e.contains(want) && e.contains(&format!("bad{i}.pcd")), "case {i}: {e}");
        }
    }

    #[test]
    fn xyz_reads_positions_and_normals_and_rejects_ragged_lines() {
        let p = tmp("a.xyz", b"# header\n0 0 0\n1,2,3\n\n0.5 0.5 0.5\n");
        let c = read_xyz(&p).unwrap();
        assert_eq!(c.points.len(), 3);
        assert!(c.normals.is_none());
        let c = read_xyz(&tmp("n.xyz", b"0 0 0 0 0 1\n1 0 0 0 0 1\n")).unwrap();
        assert_eq!(c.normals.unwrap()[1], V3::z());
        for (name, text) in [
            ("r.xyz", "0 0 0\n1 0 0 0 0 1\n"),
            ("s.xyz", "0 0\n"),
            ("t.xyz", "0 0 x\n"),
        ] {
            let e = read_xyz(&tmp(name, text.as_bytes())).err().unwrap().to_string();
            assert!(e.contains(name) && e.contains("line"), "{e}");
        }
    }
}
