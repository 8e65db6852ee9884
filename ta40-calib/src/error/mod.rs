//! The crate's error type: every fallible function returns `Result<_, Error>` (user data never
//! causes a panic).

pub mod data;
pub mod rank;
pub mod rows;
pub mod setting;

use data::DataError;
use rank::RankDeficiency;
pub use setting::{Fix, Setting};
use std::path::{Path, PathBuf};

/// Why a calibration step failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// Malformed measurement data (with the line or sample concerned).
    #[error("{}{source}", path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Data {
        /// The file, when the data came from one.
        path: Option<PathBuf>,
        /// What is wrong, and where.
        source: DataError,
    },
    /// A YAML file that does not parse or does not have the expected fields.
    #[error("{}: {message}", path.display())]
    Yaml {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// An output path that already exists (outputs never replace files unless asked).
    #[error("{}: already exists; refusing to overwrite it (choose a new path)", .0.display())]
    OutputExists(PathBuf),
    /// An output folder that already has something in it.
    #[error("{}: the output folder exists and is not empty; choose a new one (nothing is overwritten)", .0.display())]
    OutputDirNotEmpty(PathBuf),
    /// Too few measurement rows to identify the parameters with any redundancy.
    #[error("{0}")]
    TooFewRows(#[from] rows::TooFewRows),
    /// A problem with the content of a model or ground-truth file, with the line when known.
    #[error("{}: {}{source}", path.display(), line.map(|l| format!("line {l}: ")).unwrap_or_default())]
    InFile {
        /// The file.
        path: PathBuf,
        /// The 1-based line, when known.
        line: Option<u64>,
        /// The problem.
        source: Box<Error>,
    },
    /// The data cannot determine every parameter.
    #[error(transparent)]
    RankDeficient(#[from] RankDeficiency),
    /// Full-pose identification asked of a position-only set, and the like.
    #[error("the measurements are {available} data, but {requested} identification was asked for")]
    KindMismatch {
        /// The kind asked for.
        requested: &'static str,
        /// The kind the data is.
        available: &'static str,
    },
    /// A calibrated model or ground-truth file that belongs to another robot or model variant.
    #[error("{what}: the file has {found}, the robot {robot} has {expected}")]
    ModelMismatch {
        /// The robot's name.
        robot: &'static str,
        /// What differs (robot name, parameter names, …).
        what: &'static str,
        /// What the robot has.
        expected: String,
        /// What the file has.
        found: String,
    },
    /// A rigid registration that the points cannot determine.
    #[error("registration: {0}")]
    Registration(String),
    /// An option out of range.
    #[error("invalid {option}: {reason}")]
    InvalidOption {
        /// The option.
        option: &'static str,
        /// Why it is invalid.
        reason: String,
    },
    /// The computation produced NaN or infinity (diverging iteration, extreme data).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// Data the nominal model cannot explain with small geometric errors (wrong units, frame,
    /// joint values): what is likely wrong ([`crate::solve::plausibility`]).
    #[error("implausible data: {message}")]
    Implausible {
        /// What is wrong, in the library's words.
        message: String,
        /// The setting that would fix it, when the check can tell.
        fix: Option<Fix>,
    },
    /// A setting with a value that cannot be used, or that must change for the data.
    #[error("{}", setting.message(reason, setting.name()))]
    Setting {
        /// The setting.
        setting: Setting,
        /// Why, in the library's words.
        reason: String,
    },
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

    pub(crate) fn setting(setting: Setting, reason: impl Into<String>) -> Self {
        Error::Setting {
            setting,
            reason: reason.into(),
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
