//! numpy arrays: the `.npy` format, `.npz` archives (zip, stored or deflated), and the dense
//! [`NdArray`] that the pickle reader ([`super::pickle`]) also produces.
//!
//! Only what hand model files hold: numeric dtypes (`f4 f8 i1 i2 i4 i8 u1 u2 u4 u8 b1`, either
//! byte order), C or Fortran order; other dtypes (text, objects) are skipped in an `.npz` and an
//! error in an `.npy`. Every size read from a file is checked against the file's length.

/// A dense array of numbers, row-major (C order), converted to `f64` (integers up to 2⁵³
/// exactly).
#[derive(Debug, Clone, PartialEq)]
pub struct NdArray {
    pub shape: Vec<usize>,
    pub data: Vec<f64>,
}

impl NdArray {
    /// Decode raw array bytes of numpy type `descr` (`'<f8'`, `'|u1'`, `'>i4'` …).
    pub fn from_bytes(descr: &str, shape: Vec<usize>, fortran: bool, bytes: &[u8]) -> Result<NdArray, String> {
        let (order, code) = match descr.chars().next() {
            Some(c @ ('<' | '>' | '|' | '=')) => (c, &descr[1..]),
            _ => ('<', descr),
        };
        let big = order == '>';
        let (kind, size) = code.split_at(code.len().min(1));
        let size: usize = size.parse().map_err(|_| format!("dtype '{descr}' is not numeric"))?;
        if !matches!((kind, size), ("f", 4 | 8) | ("i" | "u", 1 | 2 | 4 | 8) | ("b", 1)) {
            return Err(format!("dtype '{descr}' is not a number type this reader knows"));
        }
        let n = shape
            .iter()
            .try_fold(1usize, |a, &d| a.checked_mul(d))
            .ok_or_else(|| format!("shape {shape:?} overflows"))?;
        if n.checked_mul(size) != Some(bytes.len()) {
            return Err(format!(
                "shape {shape:?} of '{descr}' needs {} bytes, the data has {}",
                n.saturating_mul(size),
                bytes.len()
            ));
        }
        let mut data = Vec::with_capacity(n);
        for c in bytes.chunks_exact(size) {
            let mut b = [0u8; 8];
            if big {
                for (i, x) in c.iter().rev().enumerate() {
                    b[i] = *x;
                }
            } else {
                b[..size].copy_from_slice(c);
            }
            let u = u64::from_le_bytes(b);
            let v = match (kind, size) {
                ("f", 4) => f32::from_bits(u as u32) as f64,
                ("f", _) => f64::from_bits(u),
                ("u" | "b", _) => u as f64,
                (_, 8) => u as i64 as f64,
                _ => {
                    // sign-extend
                    let sh = 64 - 8 * size as u32;
                    (((u << sh) as i64) >> sh) as f64
                }
            };
            data.push(v);
        }
        if fortran && shape.len() > 1 {
            // reverse the axes' order: element (i0..ik) sits at Σ i_a · Π_{b<a} d_b
            let mut c = vec![0.0; n];
            let mut idx = vec![0usize; shape.len()];
            for v in c.iter_mut() {
                let mut off = 0;
                let mut stride = 1;
                for (a, &i) in idx.iter().enumerate() {
                    off += i * stride;
                    stride *= shape[a];
                }
                *v = data[off];
                for a in (0..shape.len()).rev() {
                    idx[a] += 1;
                    if idx[a] < shape[a] {
                        break;
                    }
                    idx[a] = 0;
                }
            }
            data = c;
        }
        Ok(NdArray { shape, data })
    }

    /// Element count.
    pub fn len(&self) -> usize {
        self.data.len()
    }

    /// Whether the array has no elements.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
}

/// Read one `.npy` file's bytes. `Ok(None)` for a dtype this reader does not decode
/// (text, objects).
pub fn parse_npy(b: &[u8]) -> Result<Option<NdArray>, String> {
    if b.len() < 10 || &b[..6] != b"\x93NUMPY" {
        return Err("not an .npy array (magic)".into());
    }
    let (hlen, start) = match b[6] {
        1 => (u16::from_le_bytes([b[8], b[9]]) as usize, 10usize),
        2 | 3 => {
            if b.len() < 12 {
                return Err(".npy header cut short".into());
            }
            (u32::from_le_bytes([b[8], b[9], b[10], b[11]]) as usize, 12)
        }
        v => return Err(format!(".npy version {v}")),
    };
    let header = b
        .get(start..start.saturating_add(hlen))
        .ok_or(".npy header longer than the file")?;
    let header = std::str::from_utf8(header).map_err(|_| ".npy header is not text")?;
    let field = |k: &str| -> Result<&str, String> {
        let i = header
            .find(&format!("'{k}'"))
            .ok_or(format!(".npy header without '{k}'"))?;
        let rest = header[i + k.len() + 2..].trim_start();
        Ok(rest
            .strip_prefix(':')
            .ok_or(format!(".npy header: '{k}' without a value"))?
            .trim_start())
    };
    let descr = field("descr")?;
    let descr = descr
        .strip_prefix('\'')
        .and_then(|d| d.split('\'').next())
        .ok_or(".npy descr is not a string (a structured dtype?)")?;
    let fortran = field("fortran_order")?.starts_with("True");
    let shape = field("shape")?;
    let shape = shape
        .strip_prefix('(')
        .and_then(|s| s.split(')').next())
        .ok_or(".npy shape is not a tuple")?;
    let shape = shape
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.trim_end_matches('L')
                .parse::<usize>()
                .map_err(|_| format!(".npy shape entry '{s}'"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let data = &b[start + hlen..];
    let code = descr.trim_start_matches(['<', '>', '|', '=']);
    if code.starts_with('U') || code.starts_with('S') || code.starts_with('O') {
        return Ok(None);
    }
    NdArray::from_bytes(descr, shape, fortran, data).map(Some)
}

fn le(b: &[u8], at: usize, n: usize) -> Result<u64, String> {
    let s = b.get(at..at + n).ok_or("zip record beyond the end of the file")?;
    Ok(s.iter().rev().fold(0u64, |a, &x| (a << 8) | x as u64))
}

/// The numeric arrays of an `.npz` archive, by name (without `.npy`), in archive order.
pub fn parse_npz(b: &[u8]) -> Result<Vec<(String, NdArray)>, String> {
    // end of central directory: the last PK\5\6 within 64 KiB + 22 bytes of the end
    let lo = b.len().saturating_sub(65_557);
    let eocd = (lo..b.len().saturating_sub(21))
        .rev()
        .find(|&i| b[i..i + 4] == [0x50, 0x4b, 0x05, 0x06])
        .ok_or("not a zip archive (no end of central directory)")?;
    let mut count = le(b, eocd + 10, 2)?;
    let mut off = le(b, eocd + 16, 4)?;
    if (count == 0xffff || off == 0xffff_ffff) && eocd >= 20 && b[eocd - 20..eocd - 16] == [0x50, 0x4b, 0x06, 0x07] {
        let z = le(b, eocd - 12, 8)? as usize;
        if b.get(z..z + 4) != Some(&[0x50, 0x4b, 0x06, 0x06][..]) {
            return Err("zip64 end of central directory not found".into());
        }
        count = le(b, z + 32, 8)?;
        off = le(b, z + 48, 8)?;
    }
    if count > b.len() as u64 / 46 {
        return Err(format!("zip claims {count} entries, more than the file can hold"));
    }
    let mut out = Vec::new();
    let mut p = off as usize;
    for _ in 0..count {
        if b.get(p..p + 4) != Some(&[0x50, 0x4b, 0x01, 0x02][..]) {
            return Err("zip central directory entry not found".into());
        }
        let method = le(b, p + 10, 2)?;
        let mut csize = le(b, p + 20, 4)?;
        let mut usize_ = le(b, p + 24, 4)?;
        let nlen = le(b, p + 28, 2)? as usize;
        let elen = le(b, p + 30, 2)? as usize;
        let clen = le(b, p + 32, 2)? as usize;
        let mut local = le(b, p + 42, 4)?;
        let name = b.get(p + 46..p + 46 + nlen).ok_or("zip entry name beyond the file")?;
        let name = String::from_utf8_lossy(name).into_owned();
        // zip64 extra field: the sizes and offset that are 0xffffffff above, in this order
        let mut e = p + 46 + nlen;
        let eend = e + elen;
        while e + 4 <= eend {
            let id = le(b, e, 2)?;
            let sz = le(b, e + 2, 2)? as usize;
            if id == 1 {
                let mut q = e + 4;
                for f in [&mut usize_, &mut csize, &mut local] {
                    if *f == 0xffff_ffff {
                        *f = le(b, q, 8)?;
                        q += 8;
                    }
                }
            }
            e += 4 + sz;
        }
        p = eend + clen;
        let l = local as usize;
        if b.get(l..l + 4) != Some(&[0x50, 0x4b, 0x03, 0x04][..]) {
            return Err(format!("zip entry '{name}': local header not found"));
        }
        let start = l + 30 + le(b, l + 26, 2)? as usize + le(b, l + 28, 2)? as usize;
        let raw = b
            .get(start..start.saturating_add(csize as usize))
            .ok_or(format!("zip entry '{name}' runs past the end of the file"))?;
        let data = match method {
            0 => raw.to_vec(),
            8 => {
                // the stated size bounds the output: deflate's ratio is at most 1032:1
                let cap = (usize_ as usize).min(raw.len().saturating_mul(1032));
                miniz_oxide::inflate::decompress_to_vec_with_limit(raw, cap)
                    .map_err(|e| format!("zip entry '{name}': deflate data is corrupt ({e:?})"))?
            }
            m => {
                return Err(format!(
                    "zip entry '{name}': compression method {m} (only stored and deflate)"
                ));
            }
        };
        if data.len() as u64 != usize_ {
            return Err(format!(
                "zip entry '{name}': {} bytes, the directory says {usize_}",
                data.len()
            ));
        }
        let key = name.strip_suffix(".npy").unwrap_or(&name).to_string();
        if let Some(a) = parse_npy(&data).map_err(|m| format!("zip entry '{name}': {m}"))? {
            out.push((key, a));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn npy(descr: &str, fortran: bool, shape: &str, data: &[u8]) -> Vec<u8> {
        let h = format!(
            "{{'descr': '{descr}', 'fortran_order': {}, 'shape': {shape}, }}\n",
            if fortran { "True" } else { "False" }
        );
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        b.extend_from_slice(&(h.len() as u16).to_le_bytes());
        b.extend_from_slice(h.as_bytes());
        b.extend_from_slice(data);
        b
    }

    #[test]
    fn npy_dtypes_orders_and_errors() {
        let d: Vec<u8> = [1i32, -2, 3, 4, 5, 6].iter().flat_map(|x| x.to_le_bytes()).collect();
        let a = parse_npy(&npy("<i4", false, "(2, 3)", &d)).unwrap().unwrap();
        assert_eq!(a.data, vec![1.0, -2.0, 3.0, 4.0, 5.0, 6.0]);
        // Fortran order: memory holds columns
        let a = parse_npy(&npy("<i4", true, "(2, 3)", &d)).unwrap().unwrap();
        assert_eq!(a.data, vec![1.0, 3.0, 5.0, -2.0, 4.0, 6.0]);
        let d: Vec<u8> = [0.5f64, -1.25].iter().flat_map(|x| x.to_be_bytes()).collect();
        assert_eq!(
            parse_npy(&npy(">f8", false, "(2,)", &d)).unwrap().unwrap().data,
            vec![0.5, -1.25]
        );
        assert!(
            parse_npy(&npy("<f8", false, "(3,)", &d))
                .unwrap_err()
                .contains("needs 24 bytes")
        );
        assert!(
            parse_npy(&npy("<U3", false, "()", b"l\0\0\0b\0\0\0s\0\0\0"))
                .unwrap()
                .is_none()
        );
        assert!(parse_npy(b"\x93NUMPY\x01\x00\xff\xff{").is_err());
        assert!(parse_npz(b"PK\x03\x04 not really").is_err());
    }
}
