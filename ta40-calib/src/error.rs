//! The crate's error type: every fallible function returns `Result<_, Error>` (user data never
//! causes a panic).

use crate::data::DataError;
use crate::diagnostics::RankDeficiency;
use std::path::{Path, PathBuf};

/// Why a calibration step failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Malformed measurement data (with the line or sample concerned).
    #[error("{}{source}", path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Data {
        path: Option<PathBuf>,
        source: DataError,
    },
    /// A YAML file that does not parse or does not have the expected fields.
    #[error("{}: {message}", path.display())]
    Yaml { path: PathBuf, message: String },
    /// An output path that already exists (outputs never replace files unless asked).
    #[error("{}: already exists; refusing to overwrite it (choose a new path)", .0.display())]
    OutputExists(PathBuf),
    /// An output folder that already has something in it.
    #[error("{}: the output folder exists and is not empty; choose a new one (nothing is overwritten)", .0.display())]
    OutputDirNotEmpty(PathBuf),
    /// Too few measurement rows to identify the parameters with any redundancy.
    #[error("{0}")]
    TooFewRows(#[from] crate::redundancy::TooFewRows),
    /// A problem with the content of a model or ground-truth file, with the line when known.
    #[error("{}: {}{source}", path.display(), line.map(|l| format!("line {l}: ")).unwrap_or_default())]
    InFile {
        path: PathBuf,
        line: Option<u64>,
        source: Box<Error>,
    },
    /// The data cannot determine every parameter.
    #[error(transparent)]
    RankDeficient(#[from] RankDeficiency),
    /// Full-pose identification asked of a position-only set, and the like.
    #[error("the measurements are {available} data, but {requested} identification was asked for")]
    KindMismatch {
        requested: &'static str,
        available: &'static str,
    },
    /// A calibrated model or ground-truth file that belongs to another robot or model variant.
    #[error("{what}: the file has {found}, the robot {robot} has {expected}")]
    ModelMismatch {
        robot: &'static str,
        what: &'static str,
        expected: String,
        found: String,
    },
    /// A rigid registration that the points cannot determine.
    #[error("registration: {0}")]
    Registration(String),
    /// An option out of range.
    #[error("invalid {option}: {reason}")]
    InvalidOption {
        option: &'static str,
        reason: String,
    },
    /// The computation produced NaN or infinity (diverging iteration, extreme data).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// Data the nominal model cannot explain with small geometric errors (wrong units, frame,
    /// joint values): what is likely wrong and the fix ([`crate::plausibility`]).
    #[error("implausible data: {0}")]
    Implausible(String),
    /// The calibrated URDF cannot be written (a description the exporter cannot edit).
    #[error("URDF export: {0}")]
    Urdf(String),
}

impl Error {
    /// The error itself, without the [`Error::InFile`] wrappers that say where it is.
    pub fn root(&self) -> &Error {
        match self {
            Error::InFile { source, .. } => source.root(),
            e => e,
        }
    }

    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    pub(crate) fn invalid(option: &'static str, reason: impl Into<String>) -> Self {
        Error::InvalidOption {
            option,
            reason: reason.into(),
        }
    }
}

impl From<DataError> for Error {
    fn from(source: DataError) -> Self {
        Error::Data { path: None, source }
    }
}
