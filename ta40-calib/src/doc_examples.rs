//! The repository's Markdown pages as doctests: every Rust block in them is compiled and run
//! (`cargo test -p ta40-calib --doc`), so the examples a reader copies stay true. Compiled only
//! under `cfg(doctest)`; nothing here is part of the API.

/// The workspace README.
#[doc = include_str!("../../README.md")]
pub struct WorkspaceReadme;

/// This crate's README.
#[doc = include_str!("../README.md")]
pub struct CrateReadme;

/// The robot descriptions page (derives models from files in `urdf/`).
#[doc = include_str!("../../docs/descriptions.md")]
pub struct Descriptions;
