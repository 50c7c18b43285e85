//! Readers for OBJ, STL (ASCII and binary), PLY (ASCII and binary little/big endian)
//! and NumPy `.npy` arrays; PCD and XYZ clouds in [`super::pcd`]. Readers return raw data; checks happen in [`super::Object`].
use crate::error::{Error, Result};
use crate::math::V3;
use std::collections::HashMap;
use std::path::Path;

/// Raw triangle soup / indexed mesh as read from a file.
#[derive(Debug, Clone, Default)]
pub struct RawMesh {
    pub vertices: Vec<V3>,
    pub faces: Vec<[u32; 3]>,
}

/// Raw point cloud as read from a file.
#[derive(Debug, Clone, Default)]
pub struct RawCloud {
    pub points: Vec<V3>,
    pub normals: Option<Vec<V3>>,
    pub labels: Option<Vec<i64>>,
    /// Points the reader dropped because a coordinate was not finite (an organized PCD's
    /// pixels without a measurement); 0 for formats that keep them (they are then an error).
    pub non_finite_dropped: usize,
}

fn read(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| Error::io(path, e))
}

/// Read a mesh by extension (`.obj`, `.stl`, `.ply`).
pub fn read_mesh(path: &Path) -> Result<RawMesh> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "obj" => read_obj(path),
        "stl" => read_stl(path),
        "ply" => read_ply(path)?.into_mesh(path),
        _ => Err(Error::Unsupported {
            path: path.into(),
            msg: "mesh must be .obj, .stl or .ply".into(),
        }),
    }
}

/// What an object file holds.
pub enum RawObject {
    Mesh(RawMesh),
    Cloud(RawCloud),
}

/// Read a mesh or a point cloud, parsing the file once: `.npy`, `.pcd`, `.xyz` and PLY files
/// without faces are clouds; everything else goes to [`read_mesh`].
pub fn read_object(path: &Path) -> Result<RawObject> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "npy" | "pcd" | "xyz" => Ok(RawObject::Cloud(read_cloud(path)?)),
        "ply" => {
            let ply = read_ply(path)?;
            if ply.faces.is_empty() {
                Ok(RawObject::Cloud(ply.into_cloud(path)?))
            } else {
                Ok(RawObject::Mesh(ply.into_mesh(path)?))
            }
        }
        _ => Ok(RawObject::Mesh(read_mesh(path)?)),
    }
}

fn read_obj(path: &Path) -> Result<RawMesh> {
    let bytes = read(path)?;
    let text = String::from_utf8_lossy(&bytes);
    let mut m = RawMesh::default();
    for (ln, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it
                    .take(3)
                    .map(|s| s.parse::<f64>())
                    .collect::<std::result::Result<_, _>>()
                    .map_err(|e| Error::malformed("OBJ", path, format!("line {}: {e}", ln + 1)))?;
                if c.len() != 3 {
                    return Err(Error::malformed(
                        "OBJ",
                        path,
                        format!("line {}: vertex needs 3 numbers", ln + 1),
                    ));
                }
                m.vertices.push(V3::new(c[0], c[1], c[2]));
            }
            Some("f") => {
                let mut idx = Vec::new();
                for tok in it {
                    let first = tok.split('/').next().unwrap_or("");
                    let i: i64 = first
                        .parse()
                        .map_err(|e| Error::malformed("OBJ", path, format!("line {}: {e}", ln + 1)))?;
                    let n = m.vertices.len() as i64;
                    let i = if i < 0 { n + i } else { i - 1 };
                    if i < 0 || i >= n {
                        return Err(Error::malformed(
                            "OBJ",
                            path,
                            format!("line {}: index out of range", ln + 1),
                        ));
                    }
                    idx.push(i as u32);
                }
                if idx.len() < 3 {
                    return Err(Error::malformed(
                        "OBJ",
                        path,
                        format!("line {}: face needs 3 vertices", ln + 1),
                    ));
                }
                for k in 1..idx.len() - 1 {
                    m.faces.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    Ok(m)
}

fn read_stl(path: &Path) -> Result<RawMesh> {
    let b = read(path)?;
    let ascii = b.starts_with(b"solid") && String::from_utf8_lossy(&b[..b.len().min(1000)]).contains("facet");
    let mut tris: Vec<[V3; 3]> = Vec::new();
    if ascii {
        let text = String::from_utf8_lossy(&b);
        let mut cur = Vec::new();
        for line in text.lines() {
            let mut it = line.split_whitespace();
            if it.next() == Some("vertex") {
                let c: Vec<f64> = it
                    .map(|s| s.parse::<f64>())
                    .collect::<std::result::Result<_, _>>()
                    .map_err(|e| Error::malformed("STL", path, e.to_string()))?;
                if c.len() != 3 {
                    return Err(Error::malformed("STL", path, "vertex needs 3 numbers"));
                }
                cur.push(V3::new(c[0], c[1], c[2]));
                if cur.len() == 3 {
                    tris.push([cur[0], cur[1], cur[2]]);
                    cur.clear();
                }
            }
        }
    } else {
        if b.len() < 84 {
            return Err(Error::malformed("STL", path, "file too short"));
        }
        let n = u32::from_le_bytes([b[80], b[81], b[82], b[83]]) as usize;
        if b.len() < 84 + n * 50 {
            return Err(Error::malformed(
                "STL",
                path,
                format!("header says {n} triangles, file is too short"),
            ));
        }
        for t in 0..n {
            let base = 84 + t * 50 + 12;
            let f = |k: usize| {
                let o = base + 4 * k;
                f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]) as f64
            };
            tris.push([
                V3::new(f(0), f(1), f(2)),
                V3::new(f(3), f(4), f(5)),
                V3::new(f(6), f(7), f(8)),
            ]);
        }
    }
    // weld identical vertices (STL stores each triangle's corners separately)
    let mut m = RawMesh::default();
    let mut map: HashMap<[u64; 3], u32> = HashMap::new();
    for t in tris {
        let mut f = [0u32; 3];
        for (k, v) in t.iter().enumerate() {
            let key = [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
            f[k] = *map.entry(key).or_insert_with(|| {
                m.vertices.push(*v);
                (m.vertices.len() - 1) as u32
            });
        }
        m.faces.push(f);
    }
    Ok(m)
}

/// A parsed PLY file: vertex properties by name, and faces (triangulated).
#[derive(Debug, Default)]
pub struct Ply {
    pub props: HashMap<String, Vec<f64>>,
    pub nvert: usize,
    pub faces: Vec<[u32; 3]>,
}

impl Ply {
    fn col(&self, name: &str) -> Option<&Vec<f64>> {
        self.props.get(name)
    }
    /// As a mesh (needs faces).
    pub fn into_mesh(self, path: &Path) -> Result<RawMesh> {
        if self.faces.is_empty() {
            return Err(Error::malformed("PLY mesh", path, "no faces (is it a point cloud?)"));
        }
        Ok(RawMesh {
            vertices: self.xyz(path)?,
            faces: self.faces,
        })
    }

    /// As a point cloud: x, y, z, optional nx, ny, nz and integer `label`.
    pub fn into_cloud(self, path: &Path) -> Result<RawCloud> {
        let points = self.xyz(path)?;
        let normals = match (self.col("nx"), self.col("ny"), self.col("nz")) {
            (Some(x), Some(y), Some(z)) => Some((0..self.nvert).map(|i| V3::new(x[i], y[i], z[i])).collect()),
            _ => None,
        };
        let labels = self.col("label").map(|l| l.iter().map(|&x| x as i64).collect());
        Ok(RawCloud {
            points,
            normals,
            labels,
            non_finite_dropped: 0,
        })
    }

    /// Vertex positions.
    pub fn xyz(&self, path: &Path) -> Result<Vec<V3>> {
        let (x, y, z) = match (self.col("x"), self.col("y"), self.col("z")) {
            (Some(x), Some(y), Some(z)) => (x, y, z),
            _ => return Err(Error::malformed("PLY", path, "vertex element needs x, y, z")),
        };
        Ok((0..self.nvert).map(|i| V3::new(x[i], y[i], z[i])).collect())
    }
}

#[derive(Clone, Copy)]
enum Ty {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}
fn ty(s: &str) -> Option<Ty> {
    Some(match s {
        "char" | "int8" => Ty::I8,
        "uchar" | "uint8" => Ty::U8,
        "short" | "int16" => Ty::I16,
        "ushort" | "uint16" => Ty::U16,
        "int" | "int32" => Ty::I32,
        "uint" | "uint32" => Ty::U32,
        "float" | "float32" => Ty::F32,
        "double" | "float64" => Ty::F64,
        _ => return None,
    })
}
fn size(t: Ty) -> usize {
    match t {
        Ty::I8 | Ty::U8 => 1,
        Ty::I16 | Ty::U16 => 2,
        Ty::I32 | Ty::U32 | Ty::F32 => 4,
        Ty::F64 => 8,
    }
}

enum Prop {
    Scalar(String, Ty),
    List(String, Ty, Ty),
}
struct Elem {
    name: String,
    count: usize,
    props: Vec<Prop>,
}

/// Read a PLY file (ASCII, binary little- or big-endian).
pub fn read_ply(path: &Path) -> Result<Ply> {
    let b = read(path)?;
    let bad = |m: &str| Error::malformed("PLY", path, m.to_string());
    let end = b
        .windows(10)
        .position(|w| w == b"end_header")
        .ok_or_else(|| bad("no end_header"))?;
    let header = String::from_utf8_lossy(&b[..end]).to_string();
    let mut body = end + 10;
    while body < b.len() && (b[body] == b'\r' || b[body] == b'\n') {
        body += 1;
        if b[body - 1] == b'\n' {
            break;
        }
    }
    let mut lines = header.lines();
    if lines.next().map(|l| l.trim()) != Some("ply") {
        return Err(bad("missing 'ply' magic"));
    }
    let mut format = String::new();
    let mut elems: Vec<Elem> = Vec::new();
    for line in lines {
        let t: Vec<&str> = line.split_whitespace().collect();
        match t.first().copied() {
            Some("format") => format = t.get(1).unwrap_or(&"").to_string(),
            Some("element") => {
                let count = t
                    .get(2)
                    .and_then(|c| c.parse().ok())
                    .ok_or_else(|| bad("bad element line"))?;
                elems.push(Elem {
                    name: t.get(1).unwrap_or(&"").to_string(),
                    count,
                    props: vec![],
                });
            }
            Some("property") => {
                let e = elems.last_mut().ok_or_else(|| bad("property before element"))?;
                if t.get(1) == Some(&"list") {
                    let (c, i) = (
                        t.get(2).and_then(|s| ty(s)).ok_or_else(|| bad("bad list type"))?,
                        t.get(3).and_then(|s| ty(s)).ok_or_else(|| bad("bad list type"))?,
                    );
                    e.props.push(Prop::List(t.get(4).unwrap_or(&"").to_string(), c, i));
                } else {
                    let tt = t.get(1).and_then(|s| ty(s)).ok_or_else(|| bad("bad property type"))?;
                    e.props.push(Prop::Scalar(t.get(2).unwrap_or(&"").to_string(), tt));
                }
            }
            _ => {}
        }
    }
    let mut ply = Ply::default();
    let data = &b[body..];
    let mut pos = 0usize;
    let ascii = format == "ascii";
    let be = format == "binary_big_endian";
    if !ascii && !be && format != "binary_little_endian" {
        return Err(bad("unknown format"));
    }
    let text = if ascii {
        String::from_utf8_lossy(data).to_string()
    } else {
        String::new()
    };
    let mut toks = text.split_whitespace();
    let mut next_val = |t: Ty, pos: &mut usize| -> Result<f64> {
        if ascii {
            return toks
                .next()
                .ok_or_else(|| bad("unexpected end of data"))?
                .parse::<f64>()
                .map_err(|e| bad(&e.to_string()));
        }
        let s = size(t);
        if *pos + s > data.len() {
            return Err(bad("unexpected end of data"));
        }
        let mut buf = [0u8; 8];
        buf[..s].copy_from_slice(&data[*pos..*pos + s]);
        if be {
            buf[..s].reverse();
        }
        *pos += s;
        Ok(match t {
            Ty::I8 => buf[0] as i8 as f64,
            Ty::U8 => buf[0] as f64,
            Ty::I16 => i16::from_le_bytes([buf[0], buf[1]]) as f64,
            Ty::U16 => u16::from_le_bytes([buf[0], buf[1]]) as f64,
            Ty::I32 => i32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
            Ty::U32 => u32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
            Ty::F32 => f32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
            Ty::F64 => f64::from_le_bytes(buf),
        })
    };
    // one vertex element, and no property twice in an element: the columns then all have
    // the vertex count's length
    if elems.iter().filter(|e| e.name == "vertex").count() > 1 {
        return Err(bad("more than one vertex element"));
    }
    for e in &elems {
        let mut seen = std::collections::HashSet::new();
        for p in &e.props {
            let name = match p {
                Prop::Scalar(n, _) | Prop::List(n, _, _) => n,
            };
            if !seen.insert(name.as_str()) {
                return Err(bad(&format!("element '{}' has property '{name}' twice", e.name)));
            }
        }
    }
    for e in &elems {
        let is_v = e.name == "vertex";
        let is_f = e.name == "face";
        if is_v {
            ply.nvert = e.count;
        }
        for _ in 0..e.count {
            for p in &e.props {
                match p {
                    Prop::Scalar(name, t) => {
                        let x = next_val(*t, &mut pos)?;
                        if is_v {
                            ply.props.entry(name.clone()).or_default().push(x);
                        }
                    }
                    Prop::List(name, ct, it) => {
                        let n = next_val(*ct, &mut pos)? as usize;
                        // a count read from the file: no allocation beyond the bytes there are
                        let mut idx = Vec::with_capacity(n.min(data.len()));
                        for _ in 0..n {
                            idx.push(next_val(*it, &mut pos)?);
                        }
                        if is_f && (name == "vertex_indices" || name == "vertex_index") {
                            if n < 3 {
                                return Err(bad("face with fewer than 3 vertices"));
                            }
                            for k in 1..n - 1 {
                                let f = [idx[0], idx[k], idx[k + 1]];
                                if f.iter().any(|&i| i < 0.0 || i as usize >= ply.nvert) {
                                    return Err(bad("face index out of range"));
                                }
                                ply.faces.push([f[0] as u32, f[1] as u32, f[2] as u32]);
                            }
                        }
                    }
                }
            }
        }
    }
    Ok(ply)
}

/// Read a point cloud: PLY (x, y, z, optional nx, ny, nz, optional integer `label`),
/// `.npy` (N×3 positions or N×4 positions + label, float32/float64/int), PCD or XYZ
/// ([`super::pcd`]).
pub fn read_cloud(path: &Path) -> Result<RawCloud> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "ply" => read_ply(path)?.into_cloud(path),
        "pcd" => super::pcd::read_pcd(path),
        "xyz" => super::pcd::read_xyz(path),
        "npy" => {
            let (shape, vals) = read_npy(path)?;
            if shape.len() != 2 || !(shape[1] == 3 || shape[1] == 4) {
                return Err(Error::malformed(
                    "npy",
                    path,
                    format!("shape {shape:?}; expected N×3 or N×4"),
                ));
            }
            let c = shape[1];
            let points = (0..shape[0])
                .map(|i| V3::new(vals[i * c], vals[i * c + 1], vals[i * c + 2]))
                .collect();
            let labels = (c == 4).then(|| (0..shape[0]).map(|i| vals[i * c + 3] as i64).collect());
            Ok(RawCloud {
                points,
                normals: None,
                labels,
                non_finite_dropped: 0,
            })
        }
        _ => Err(Error::Unsupported {
            path: path.into(),
            msg: "point cloud must be .ply, .npy, .pcd or .xyz".into(),
        }),
    }
}

/// Minimal `.npy` reader (C order; `<f4`, `<f8`, `<i4`, `<i8`). Returns shape and values.
pub fn read_npy(path: &Path) -> Result<(Vec<usize>, Vec<f64>)> {
    let b = read(path)?;
    let bad = |m: &str| Error::malformed("npy", path, m.to_string());
    if b.len() < 10 || &b[..6] != b"\x93NUMPY" {
        return Err(bad("missing NUMPY magic"));
    }
    let major = b[6];
    let (hlen, off) = if major == 1 {
        (u16::from_le_bytes([b[8], b[9]]) as usize, 10)
    } else {
        if b.len() < 12 {
            return Err(bad("truncated header"));
        }
        (u32::from_le_bytes([b[8], b[9], b[10], b[11]]) as usize, 12)
    };
    if b.len() < off + hlen {
        return Err(bad("truncated header"));
    }
    let header = String::from_utf8_lossy(&b[off..off + hlen]).to_string();
    let field = |k: &str| -> Option<String> {
        let i = header.find(k)? + k.len();
        let rest = header[i..].trim_start_matches([' ', ':', '\'', '"']);
        Some(rest.to_string())
    };
    let descr = field("descr").ok_or_else(|| bad("no descr"))?;
    let dt = descr.get(..3).unwrap_or("").to_string();
    if field("fortran_order").is_some_and(|s| s.starts_with("True")) {
        return Err(bad("fortran_order arrays are not supported"));
    }
    let shp = field("shape").ok_or_else(|| bad("no shape"))?;
    let inner = shp.trim_start_matches('(');
    let inner = &inner[..inner.find(')').ok_or_else(|| bad("bad shape"))?];
    let shape: Vec<usize> = inner
        .split(',')
        .map(|s| s.trim())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<usize>().map_err(|_| bad("bad shape")))
        .collect::<Result<_>>()?;
    let n: usize = shape.iter().product();
    let data = &b[off + hlen..];
    let sz = match dt.as_str() {
        "<f4" | "<i4" => 4,
        "<f8" | "<i8" => 8,
        _ => return Err(bad(&format!("dtype {dt} not supported (use <f4, <f8, <i4 or <i8)"))),
    };
    if data.len() < n * sz {
        return Err(bad("data shorter than shape"));
    }
    let vals = (0..n)
        .map(|i| {
            let s = &data[i * sz..(i + 1) * sz];
            match dt.as_str() {
                "<f4" => f32::from_le_bytes([s[0], s[1], s[2], s[3]]) as f64,
                "<i4" => i32::from_le_bytes([s[0], s[1], s[2], s[3]]) as f64,
                "<i8" => i64::from_le_bytes([s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]]) as f64,
                _ => f64::from_le_bytes([s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]]),
            }
        })
        .collect();
    Ok((shape, vals))
}

/// Write a mesh as ASCII OBJ (atomically).
pub fn write_obj(path: &Path, m: &RawMesh) -> Result<()> {
    let mut s = String::from("# dexgrasp procedural object, metres\n");
    for v in &m.vertices {
        s.push_str(&format!("v {:.6} {:.6} {:.6}\n", v.x, v.y, v.z));
    }
    for f in &m.faces {
        s.push_str(&format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
    }
    crate::output::write_atomic(path, s.as_bytes())
}

/// Write a labelled point cloud as ASCII PLY (x, y, z, nx, ny, nz, label), atomically.
pub fn write_cloud_ply(path: &Path, pts: &[V3], normals: &[V3], labels: &[i64]) -> Result<()> {
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\nproperty int label\nend_header\n",
        pts.len()
    );
    for i in 0..pts.len() {
        let (p, n) = (pts[i], normals[i]);
        s.push_str(&format!(
            "{:.6} {:.6} {:.6} {:.4} {:.4} {:.4} {}\n",
            p.x, p.y, p.z, n.x, n.y, n.z, labels[i]
        ));
    }
    crate::output::write_atomic(path, s.as_bytes())
}

/// Write a labelled point cloud without normals as ASCII PLY (x, y, z, label), atomically.
pub fn write_cloud_ply_no_normals(path: &Path, pts: &[V3], labels: &[i64]) -> Result<()> {
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         property int label\nend_header\n",
        pts.len()
    );
    for (p, l) in pts.iter().zip(labels) {
        s.push_str(&format!("{:.6} {:.6} {:.6} {}\n", p.x, p.y, p.z, l));
    }
    crate::output::write_atomic(path, s.as_bytes())
}
