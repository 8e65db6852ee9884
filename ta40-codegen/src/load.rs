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
    let text = read_capped(&abs_path).map_err(|e| {
        DescError::new(
            file,
            format!("cannot read the description: {e} (the path is relative to the directory of the crate's Cargo.toml)"),
        )
    })?;
    load_text(source, &text, abs_path)
}

/// Largest description file read (a URDF of a few hundred links is well under 1 MiB).
pub const MAX_DESCRIPTION_BYTES: u64 = 64 << 20;

/// Deepest bracket or indentation nesting accepted in a DH YAML table (a table nests 3 deep):
/// the YAML parser's time grows faster than quadratically with the depth.
pub const MAX_DH_NESTING: usize = 64;

/// The file as UTF-8 text, at most [`MAX_DESCRIPTION_BYTES`] (`/dev/zero` or a huge file is an
/// error, not an unbounded read).
fn read_capped(path: &Path) -> std::io::Result<String> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(MAX_DESCRIPTION_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_DESCRIPTION_BYTES {
        return Err(std::io::Error::other(format!(
            "larger than {} MiB",
            MAX_DESCRIPTION_BYTES >> 20
        )));
    }
    String::from_utf8(bytes)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error()))
}

/// Refuses DH YAML nested deeper than [`MAX_DH_NESTING`]: every `[`/`{` counts (quoted or not,
/// so no quote can hide one), and so does each indentation step of two columns.
fn check_dh_nesting(file: &str, text: &str) -> Result<(), DescError> {
    let mut depth = 0usize;
    for (i, line) in text.lines().enumerate() {
        let indent = line.len() - line.trim_start_matches([' ', '\t', '-']).len();
        for c in line.chars() {
            match c {
                '[' | '{' => depth += 1,
                ']' | '}' => depth = depth.saturating_sub(1),
                _ => {}
            }
            if depth > MAX_DH_NESTING || indent / 2 > MAX_DH_NESTING {
                return Err(DescError::new(
                    file,
                    format!(
                        "line {}: nested more than {MAX_DH_NESTING} levels deep (a DH table \
                         nests 3)",
                        i + 1
                    ),
                ));
            }
        }
    }
    Ok(())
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
            check_dh_nesting(file, text)?;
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
