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
