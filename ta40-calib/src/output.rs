//! Output files: created new, never silently overwritten.
//!
//! Every writer of this crate takes an [`Overwrite`] and opens its file through [`create`]: with
//! [`Overwrite::Never`] (the default) an existing path is an [`Error::OutputExists`] and the file
//! on disk is left untouched, so a calibration run cannot destroy its own inputs.

use crate::Error;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::Path;

/// Whether a writer may replace an existing file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Overwrite {
    /// Fail with [`Error::OutputExists`] when the path exists (the default).
    #[default]
    Never,
    /// Replace an existing file.
    Allow,
}

/// Opens `path` for writing according to `overwrite` (atomically refusing an existing file).
pub fn create(path: &Path, overwrite: Overwrite) -> Result<BufWriter<File>, Error> {
    let mut o = OpenOptions::new();
    o.write(true);
    match overwrite {
        Overwrite::Never => o.create_new(true),
        Overwrite::Allow => o.create(true).truncate(true),
    };
    match o.open(path) {
        Ok(f) => Ok(BufWriter::new(f)),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            Err(Error::OutputExists(path.to_path_buf()))
        }
        Err(e) => Err(Error::io(path, e)),
    }
}

/// Creates `path` (see [`create`]), lets `write` fill it and flushes it.
pub fn write_with(
    path: &Path,
    overwrite: Overwrite,
    write: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), Error> {
    let mut w = create(path, overwrite)?;
    write(&mut w)
        .and_then(|_| w.flush())
        .map_err(|e| Error::io(path, e))
}

/// Writes `value` as YAML to a new file.
pub(crate) fn write_yaml<T: serde::Serialize>(
    path: &Path,
    value: &T,
    overwrite: Overwrite,
) -> Result<(), Error> {
    let text = to_yaml(value);
    write_with(path, overwrite, |w| w.write_all(text.as_bytes()))
}

/// `value` as YAML text.
pub(crate) fn to_yaml<T: serde::Serialize>(value: &T) -> String {
    serde_yaml::to_string(value).expect("plain data serialises to YAML")
}

/// Parses YAML `text` read from `path` (named in the error).
pub(crate) fn parse_yaml<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &Path,
) -> Result<T, Error> {
    serde_yaml::from_str(text).map_err(|e| Error::Yaml {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Reads a YAML file.
pub(crate) fn read_yaml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_yaml(&text, path)
}
