//! Typed errors of the library. The binary maps them to messages and exit codes.
use std::path::PathBuf;

/// Everything that can go wrong in the library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("cannot access {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file was read but its content is not valid.
    #[error("malformed {what} in {path}: {msg}")]
    Malformed {
        what: &'static str,
        path: PathBuf,
        msg: String,
    },
    /// The file extension or layout is not one we read.
    #[error("unsupported input {path}: {msg}")]
    Unsupported { path: PathBuf, msg: String },
    /// Geometry is unusable (NaN, empty, degenerate).
    #[error("invalid geometry: {0}")]
    Geometry(String),
    /// The object is implausibly large or small for a hand: probably millimetres vs metres.
    #[error(
        "object size {size_m:.4} m (bounding-box diagonal) is outside [{min_m} m, {max_m} m]; \
         is it in millimetres? try --scale {suggest}"
    )]
    Scale {
        size_m: f64,
        min_m: f64,
        max_m: f64,
        suggest: f64,
    },
    /// A part name that the object does not have.
    #[error("unknown part '{name}'; this object has parts: {known}")]
    UnknownPart { name: String, known: String },
    /// A prompt we could not map to a part request.
    #[error("cannot interpret prompt '{prompt}': {why}")]
    Prompt { prompt: String, why: String },
    /// A configuration value is invalid.
    #[error("invalid configuration: {0}")]
    Config(String),
    /// A plot could not be drawn or written.
    #[error("plot: {0}")]
    Plot(String),
    /// Visualization (rerun) failed.
    #[error("rerun: {0}")]
    Viz(String),
    /// A hand model file is invalid.
    #[error("invalid hand model: {0}")]
    Hand(String),
    /// A scene, its images or a planning request is invalid.
    #[error("scene: {0}")]
    Scene(String),
}

/// Library result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
    pub(crate) fn malformed(what: &'static str, path: impl Into<PathBuf>, msg: impl Into<String>) -> Self {
        Error::Malformed {
            what,
            path: path.into(),
            msg: msg.into(),
        }
    }
}
