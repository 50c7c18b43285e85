//! Object set files (`experiments/sets/*.txt`): one object per line, `<path> [part]`,
//! paths relative to the set file; `#` starts a comment; part `-` (or none) = whole object.
//! An optional third field `gt=<mesh path>` names a ground-truth mesh (for point clouds):
//! the bench then computes every metric against that mesh instead of the cloud.
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// One entry of a set.
#[derive(Debug, Clone, PartialEq)]
pub struct SetEntry {
    pub path: PathBuf,
    pub part: Option<String>,
    /// Display name: the path as written in the set file.
    pub name: String,
    /// Ground-truth mesh used for metrics.
    pub gt: Option<PathBuf>,
}

/// Read a set file.
pub fn read_set(path: &Path) -> Result<Vec<SetEntry>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let mut it = line.split_whitespace();
        let p = it.next().unwrap_or("");
        let part = it.next().filter(|s| *s != "-").map(String::from);
        let gt = match it.next() {
            None => None,
            Some(g) => match g.strip_prefix("gt=") {
                Some(g) => Some(base.join(g)),
                None => {
                    return Err(Error::malformed(
                        "set file",
                        path,
                        format!("line {}: third field must be gt=<mesh>", i + 1),
                    ));
                }
            },
        };
        if it.next().is_some() {
            return Err(Error::malformed(
                "set file",
                path,
                format!("line {}: expected '<path> [part] [gt=<mesh>]'", i + 1),
            ));
        }
        out.push(SetEntry {
            path: base.join(p),
            part,
            name: p.to_string(),
            gt,
        });
    }
    if out.is_empty() {
        return Err(Error::malformed("set file", path, "no objects listed"));
    }
    Ok(out)
}

/// A shard `(k, n)` of a run's items: the items whose index `% n == k − 1` (1 ≤ k ≤ n).
/// `bench --shard` and `dataset generate --shard` split by it.
pub type Shard = (usize, usize);

/// An error unless 1 ≤ k ≤ n.
pub fn check_shard((k, n): Shard) -> Result<()> {
    if n == 0 || k == 0 || k > n {
        return Err(Error::Config(format!("shard {k}/{n}: need 1 ≤ K ≤ N")));
    }
    Ok(())
}

/// Whether item `index` belongs to shard `(k, n)` (checked by [`check_shard`]).
pub fn in_shard(index: usize, (k, n): Shard) -> bool {
    index % n == k - 1
}

/// FNV-1a (64 bit) start value.
pub const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a (64 bit) of `bytes`, continuing from `h` (resume keys; not cryptographic).
pub fn fnv1a(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

impl SetEntry {
    /// Every file the object is read from: the file, its `<stem>.parts.json` and
    /// `<stem>.camera.json`, or every
    /// file of a part folder in name order; then the `gt=` mesh.
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files = Vec::new();
        if self.path.is_dir() {
            let mut names: Vec<_> = std::fs::read_dir(&self.path)
                .map(|d| d.filter_map(|f| f.ok().map(|f| f.path())).collect())
                .unwrap_or_default();
            names.sort();
            files.extend(names);
        } else {
            files.push(self.path.clone());
            for kind in [crate::object::PARTS_SIDECAR, crate::object::CAMERA_SIDECAR] {
                files.push(crate::object::sidecar_path(&self.path, kind));
            }
        }
        files.extend(self.gt.clone());
        files
    }

    /// `h` continued with the names and bytes of [`SetEntry::files`], so that a resume key
    /// changes when the object does (an unreadable file adds its name only: loading it
    /// fails anyway).
    pub fn content_hash(&self, mut h: u64) -> u64 {
        for f in self.files() {
            h = fnv1a(h, f.to_string_lossy().as_bytes());
            h = fnv1a(h, &std::fs::read(&f).unwrap_or_default());
        }
        h
    }
}
