//! Reads the description the attribute names, relative to the invoking crate's manifest directory.

use crate::attr::Source;
use crate::chain::Chain;
use crate::convert::{chain_to_dh_exact, SnappedPair};
use crate::dh::DhModel;
use crate::error::DescError;
use crate::parse::{dh_yaml::parse_dh_yaml, urdf::parse_urdf, urdf::ChainSelection};
use std::path::{Path, PathBuf};

/// A parsed, converted description.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The DH model.
    pub model: DhModel,
    /// The URDF chain the model came from (None for a DH table).
    pub chain: Option<Chain>,
    /// Absolute path, for `include_str!` so that cargo rebuilds when the file changes.
    pub abs_path: PathBuf,
    /// Consecutive URDF axes the conversion took as parallel ([`crate::convert`]; their
    /// residual `K_i` is in the model's rows); empty for a DH table.
    pub snapped: Vec<SnappedPair>,
}

/// Loads `source` with paths taken relative to `manifest_dir`.
pub fn load(source: &Source, manifest_dir: &Path) -> Result<Loaded, DescError> {
    let file = source.path();
    let abs_path = manifest_dir.join(file);
    let text = std::fs::read_to_string(&abs_path).map_err(|e| {
        DescError::new(
            file,
            format!("cannot read the description: {e} (the path is relative to the directory of the crate's Cargo.toml)"),
        )
    })?;
    load_text(source, &text, abs_path)
}

/// Same as [`load`] on text already read.
pub fn load_text(source: &Source, text: &str, abs_path: PathBuf) -> Result<Loaded, DescError> {
    let file = source.path();
    match source {
        Source::Urdf { base, tip, .. } => {
            let sel = ChainSelection {
                base: base.clone(),
                tip: tip.clone(),
            };
            let chain = parse_urdf(file, text, &sel)?;
            let conv = chain_to_dh_exact(file, &chain)?;
            Ok(Loaded {
                model: conv.model,
                chain: Some(chain),
                abs_path,
                snapped: conv.snapped,
            })
        }
        Source::Dh { .. } => {
            let model = parse_dh_yaml(file, text)?;
            Ok(Loaded {
                model,
                chain: None,
                abs_path,
                snapped: Vec::new(),
            })
        }
    }
}

/// The manifest directory of the crate being compiled, read at expansion time.
pub fn manifest_dir() -> Result<PathBuf, DescError> {
    std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .ok_or_else(|| DescError::new("", "CARGO_MANIFEST_DIR is not set; build with cargo"))
}
